// Tests of the planar-domain stage: triangulate_planar_domain() (Planar_domain, Polygon_with_holes_2 and
// polyline inputs), analyze_domain(), detect_plane() / transform_to_plane() / transform_from_plane(), and
// the SVG picture writer.
//
// The bench domains are rebuilt by hand from their .geo descriptions (circles and ellipses as polygons whose
// edges are about as long as the target edge length), so the expected areas and lengths are known exactly.
// Each check is printed; the program fails (assert + exit status) if any check failed.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/IO/svg.h>

#include <cassert>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef K::Vector_3 Vector_3;
typedef CGAL::Polygon_2<K> Polygon_2;
typedef CGAL::Polygon_with_holes_2<K> Polygon_with_holes_2;
typedef CGAL::Surface_mesh<Point_3> Mesh;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace QMP = CGAL::Cross_field_quad_meshing::parameters;

namespace {

int checks = 0, failures = 0;

void check(bool ok, const std::string& what)
{
  ++checks;
  if(!ok) ++failures;
  std::cout << (ok ? "  ok    " : "  FAIL  ") << what << std::endl;
}

std::string fmt(double x)
{
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

bool close_rel(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

// ---- geometry builders -------------------------------------------------------------------------

Polygon_2 rectangle(double x0, double y0, double x1, double y1)
{
  Polygon_2 p;
  p.push_back(Point_2(x0, y0)); p.push_back(Point_2(x1, y0));
  p.push_back(Point_2(x1, y1)); p.push_back(Point_2(x0, y1));
  return p;
}

// ellipse with semi-axes a (x) and b (y), counterclockwise, edges about h long
Polygon_2 ellipse(double cx, double cy, double a, double b, double h)
{
  const double perimeter = CGAL_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));   // Ramanujan
  const int n = std::max(16, int(std::ceil(perimeter / h)));
  Polygon_2 p;
  for(int k = 0; k < n; ++k)
  {
    const double t = 2 * CGAL_PI * k / n;
    p.push_back(Point_2(cx + a * std::cos(t), cy + b * std::sin(t)));
  }
  return p;
}

Polygon_2 circle(double cx, double cy, double r, double h) { return ellipse(cx, cy, r, r, h); }

double perimeter(const Polygon_2& p)
{
  double s = 0;
  for(auto e = p.edges_begin(); e != p.edges_end(); ++e) s += std::sqrt(e->squared_length());
  return s;
}

struct Bench_domain
{
  std::string name;
  Polygon_with_holes_2 polygon;
  double exact_area, exact_boundary_length;
  int euler_characteristic;
  std::size_t loops;
  int corners_90, corners_270;
};

std::vector<Bench_domain> bench_domains()
{
  std::vector<Bench_domain> v;
  auto h_of = [](double w, double hgt) { return std::sqrt(w * w + hgt * hgt) / 50; };   // default target size
  auto ell_length = [](double a, double b) { return CGAL_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b))); };

  v.push_back({"square", Polygon_with_holes_2(rectangle(0, 0, 1, 1)), 1., 4., 1, 1, 4, 0});
  {
    Polygon_2 l;
    for(auto xy : std::vector<std::pair<double, double> >{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})
      l.push_back(Point_2(xy.first, xy.second));
    v.push_back({"lshape", Polygon_with_holes_2(l), 3., 8., 1, 1, 5, 1});
  }
  v.push_back({"disk", Polygon_with_holes_2(circle(0, 0, 1, h_of(2, 2))), CGAL_PI, 2 * CGAL_PI, 1, 1, 0, 0});
  for(double e : {0.71, 0.95})
  {
    const double b = std::sqrt(1 - e * e);
    v.push_back({e == 0.71 ? "ellipse_e071" : "ellipse_e095", Polygon_with_holes_2(ellipse(0, 0, 1, b, h_of(2, 2 * b))),
                 CGAL_PI * b, ell_length(1, b), 1, 1, 0, 0});
  }
  {
    Polygon_with_holes_2 p(rectangle(-1, -1, 1, 1));
    p.add_hole(circle(0, 0, 0.4, h_of(2, 2)));
    v.push_back({"square_hole", p, 4 - CGAL_PI * 0.16, 8 + 2 * CGAL_PI * 0.4, 0, 2, 4, 0});
  }
  {
    const double h = h_of(4, 2);
    const std::vector<std::array<double, 3> > disks = {{{0.80, 0.70, 0.30}}, {{1.90, 1.25, 0.40}}, {{2.95, 0.60, 0.25}}, {{3.30, 1.40, 0.30}}};
    Polygon_with_holes_2 p(rectangle(0, 0, 4, 2));
    double area = 8, length = 12;
    for(const auto& d : disks) { p.add_hole(circle(d[0], d[1], d[2], h)); area -= CGAL_PI * d[2] * d[2]; length += 2 * CGAL_PI * d[2]; }
    v.push_back({"plate4holes", p, area, length, -3, 5, 4, 0});
  }
  {
    const double h = h_of(6, 3);
    const std::vector<std::array<double, 3> > disks = {{{0.80, 0.80, 0.35}}, {{0.90, 2.15, 0.30}}, {{2.10, 1.40, 0.45}}, {{3.30, 0.65, 0.30}},
                                                       {{3.40, 2.30, 0.35}}, {{4.60, 1.50, 0.40}}, {{5.40, 0.55, 0.25}}};
    Polygon_with_holes_2 p(rectangle(0, 0, 6, 3));
    double area = 18, length = 18;
    for(const auto& d : disks) { p.add_hole(circle(d[0], d[1], d[2], h)); area -= CGAL_PI * d[2] * d[2]; length += 2 * CGAL_PI * d[2]; }
    v.push_back({"plate7holes", p, area, length, -6, 8, 4, 0});
  }
  return v;
}

// ---- mesh measurements -------------------------------------------------------------------------

double signed_area_2(const Mesh& m, Mesh::Face_index f)
{
  const auto h = m.halfedge(f);
  const Point_3& a = m.point(m.source(h));
  const Point_3& b = m.point(m.target(h));
  const Point_3& c = m.point(m.target(m.next(h)));
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

double min_angle_degrees(const Mesh& m, Mesh::Face_index f)
{
  std::vector<Point_3> p;
  for(auto v : m.vertices_around_face(m.halfedge(f))) p.push_back(m.point(v));
  double best = 180;
  for(int i = 0; i < 3; ++i)
  {
    const Vector_3 u = p[(i + 1) % 3] - p[i], w = p[(i + 2) % 3] - p[i];
    best = std::min(best, std::atan2(std::sqrt(CGAL::cross_product(u, w).squared_length()), u * w) * 180 / CGAL_PI);
  }
  return best;
}

double max_boundary_edge(const Mesh& m)
{
  double longest = 0;
  for(auto e : m.edges())
    if(m.is_border(e))
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1)))));
  return longest;
}

std::size_t isolated_vertices(const Mesh& m)
{
  std::size_t n = 0;
  for(auto v : m.vertices()) if(m.is_isolated(v)) ++n;
  return n;
}

std::set<std::pair<double, double> > vertex_set(const Mesh& m)
{
  std::set<std::pair<double, double> > s;
  for(auto v : m.vertices()) s.insert(std::make_pair(m.point(v).x(), m.point(v).y()));
  return s;
}

// counts the corners of a given interior angle (within 1e-6 degrees) and ideal valence
int count_corners(const CFQM::Domain_analysis<Mesh>& a, double angle, int valence)
{
  int n = 0;
  for(const auto& c : a.corners)
    if(std::abs(c.angle_degrees - angle) < 1e-6 && c.ideal_valence == valence) ++n;
  return n;
}

// runs `f`, expects Invalid_input whose one-line message contains every substring in `parts`
void expect_invalid(const std::string& what, const std::function<void()>& f, const std::vector<std::string>& parts)
{
  std::string message;
  bool thrown = false;
  try { f(); }
  catch(const CFQM::Invalid_input& e) { thrown = true; message = e.what(); }
  bool ok = thrown && message.find('\n') == std::string::npos;
  for(const std::string& p : parts) ok = ok && message.find(p) != std::string::npos;
  check(ok, what + " -> Invalid_input \"" + message + "\"");
}

CFQM::Planar_domain<K> pslg(const std::vector<Point_2>& points, const std::vector<std::array<std::size_t, 2> >& segments,
                            const std::vector<Point_2>& seeds = {})
{
  CFQM::Planar_domain<K> d;
  d.points = points;
  d.segments = segments;
  d.hole_seeds = seeds;
  return d;
}

// appends a closed loop of points to a PSLG
void add_loop(CFQM::Planar_domain<K>& d, const Polygon_2& p)
{
  const std::size_t first = d.points.size();
  d.points.insert(d.points.end(), p.vertices_begin(), p.vertices_end());
  for(std::size_t i = 0; i < p.size(); ++i)
    d.segments.push_back({{first + i, first + (i + 1) % p.size()}});
}

// value of `"key": N` in the "small" section of an info.json (no JSON library needed for these files)
bool info_value(const std::string& file, const std::string& key, long& value)
{
  std::ifstream is(file);
  if(!is) return false;
  std::stringstream ss;
  ss << is.rdbuf();
  const std::string s = ss.str();
  std::size_t pos = s.find("\"small\"");
  if(pos == std::string::npos) return false;
  pos = s.find("\"" + key + "\":", pos);
  if(pos == std::string::npos) return false;
  value = std::strtol(s.c_str() + pos + key.size() + 3, nullptr, 10);
  return true;
}

std::string shared_dir()
{
#ifdef CFQM_SHARED_DIR
  return CFQM_SHARED_DIR;
#else
  return "";
#endif
}

// ---- test sections -----------------------------------------------------------------------------

void test_bench_triangulations()
{
  std::cout << "== triangulate_planar_domain on the bench domains (Polygon_with_holes_2)" << std::endl;
  for(const Bench_domain& b : bench_domains())
  {
    std::cout << "-- " << b.name << std::endl;
    const CGAL::Bbox_2 box = b.polygon.outer_boundary().bbox();
    const double h = std::hypot(box.xmax() - box.xmin(), box.ymax() - box.ymin()) / 50;   // the default size
    Mesh m;
    CFQM::triangulate_planar_domain(b.polygon, m);
    const CFQM::Domain_analysis<Mesh> a = CFQM::analyze_domain(m);

    double polygon_area = b.polygon.outer_boundary().area(), polygon_length = perimeter(b.polygon.outer_boundary());
    for(auto hole = b.polygon.holes_begin(); hole != b.polygon.holes_end(); ++hole)
    {
      polygon_area -= std::abs(hole->area());
      polygon_length += perimeter(*hole);
    }
    check(m.is_valid(false) && CGAL::is_triangle_mesh(m), b.name + ": valid triangle mesh (" + std::to_string(m.number_of_faces()) + " triangles)");
    check(close_rel(a.area, polygon_area, 1e-9), b.name + ": area " + fmt(a.area) + " = polygon area " + fmt(polygon_area));
    check(close_rel(a.area, b.exact_area, 5e-3), b.name + ": area close to the exact " + fmt(b.exact_area));
    check(close_rel(a.boundary_length, polygon_length, 1e-9), b.name + ": boundary length " + fmt(a.boundary_length) + " = polygon perimeter");
    check(close_rel(a.boundary_length, b.exact_boundary_length, 5e-3), b.name + ": boundary length close to the exact " + fmt(b.exact_boundary_length));
    check(a.boundary_loops == b.loops, b.name + ": " + std::to_string(a.boundary_loops) + " boundary loops (expected " + std::to_string(b.loops) + ")");
    check(a.euler_characteristic == b.euler_characteristic, b.name + ": Euler characteristic " + std::to_string(a.euler_characteristic));
    check(a.connected_components == 1, b.name + ": one connected component");
    check(count_corners(a, 90, 1) == b.corners_90 && count_corners(a, 270, 3) == b.corners_270 &&
          a.corners.size() == std::size_t(b.corners_90 + b.corners_270),
          b.name + ": corners " + std::to_string(a.corners.size()) + " (" + std::to_string(b.corners_90) + " of 90 deg, " +
          std::to_string(b.corners_270) + " of 270 deg)");
    check(a.corner_index_quarters() == b.corners_90 - b.corners_270, b.name + ": corner index " + std::to_string(a.corner_index_quarters()) + "/4");
    const double longest = max_boundary_edge(m);
    check(longest <= 1.5 * h, b.name + ": longest boundary edge " + fmt(longest / h) + " h <= 1.5 h");
    double smallest = 180;
    bool ccw = true;
    for(auto f : m.faces())
    {
      smallest = std::min(smallest, min_angle_degrees(m, f));
      ccw = ccw && signed_area_2(m, f) > 0;
    }
    check(smallest >= 20.7 - 0.1, b.name + ": smallest triangle angle " + fmt(smallest) + " deg >= 20.7");
    check(ccw, b.name + ": all faces counterclockwise");
    bool z0 = true;
    for(auto v : m.vertices()) z0 = z0 && m.point(v).z() == 0;
    check(z0 && isolated_vertices(m) == 0, b.name + ": z = 0 and no isolated vertex");
    const std::set<std::pair<double, double> > vs = vertex_set(m);
    bool corners_kept = true;
    auto keep = [&](const Polygon_2& p) { for(auto q = p.vertices_begin(); q != p.vertices_end(); ++q) corners_kept = corners_kept && vs.count({q->x(), q->y()}); };
    keep(b.polygon.outer_boundary());
    for(auto hole = b.polygon.holes_begin(); hole != b.polygon.holes_end(); ++hole) keep(*hole);
    check(corners_kept, b.name + ": every input point is a vertex");

    if(b.name == "square_hole")
    {
      // the same domain as a .poly-style PSLG, with a hole seed, and without it (nesting parity)
      CFQM::Planar_domain<K> d;
      add_loop(d, b.polygon.outer_boundary());
      add_loop(d, *b.polygon.holes_begin());
      d.hole_seeds.push_back(Point_2(0, 0));
      Mesh m2, m3;
      CFQM::triangulate_planar_domain(d, m2);
      d.hole_seeds.clear();
      CFQM::triangulate_planar_domain(d, m3);
      const double a2 = CFQM::analyze_domain(m2).area, a3 = CFQM::analyze_domain(m3).area;
      check(close_rel(a2, a.area, 1e-12), "square_hole: PSLG with a hole seed gives the same area " + fmt(a2));
      check(close_rel(a3, a.area, 1e-12), "square_hole: PSLG without seed (nesting parity) gives the same area " + fmt(a3));
    }
    if(b.name == "lshape")
    {
      // explicit size and minimum angle; a smaller angle bound does not need more triangles
      Mesh fine, loose;
      CFQM::triangulate_planar_domain(b.polygon, fine, QMP::target_edge_length(0.05));
      CFQM::triangulate_planar_domain(b.polygon, loose, QMP::target_edge_length(0.05).minimum_angle(5.));
      double longest_edge = 0;
      for(auto e : fine.edges())
        longest_edge = std::max(longest_edge, std::sqrt(CGAL::squared_distance(fine.point(fine.vertex(e, 0)), fine.point(fine.vertex(e, 1)))));
      check(longest_edge <= 0.05 * (1 + 1e-9), "lshape: target_edge_length(0.05): longest edge " + fmt(longest_edge));
      check(loose.number_of_faces() <= fine.number_of_faces(), "lshape: minimum_angle(5) gives no more triangles (" +
            std::to_string(loose.number_of_faces()) + " <= " + std::to_string(fine.number_of_faces()) + ")");
      Mesh again;
      CFQM::triangulate_planar_domain(b.polygon, again, QMP::target_edge_length(0.05));
      bool same = again.number_of_vertices() == fine.number_of_vertices() && again.number_of_faces() == fine.number_of_faces();
      for(auto v : fine.vertices()) same = same && fine.point(v) == again.point(v);
      check(same, "lshape: deterministic (same mesh twice)");
    }
  }
}

void test_pslg_features()
{
  std::cout << "== PSLG features: nesting parity, polylines, dangling segments, isolated points, .poly files" << std::endl;
  {
    // three nested squares without seeds: outer boundary, hole, island
    CFQM::Planar_domain<K> d;
    add_loop(d, rectangle(0, 0, 10, 10));
    add_loop(d, rectangle(2, 2, 8, 8));
    add_loop(d, rectangle(4, 4, 6, 6));
    Mesh m;
    CFQM::triangulate_planar_domain(d, m);
    const auto a = CFQM::analyze_domain(m);
    check(close_rel(a.area, 100 - 36 + 4, 1e-12), "nested squares (parity): area " + fmt(a.area) + " = 68");
    check(a.boundary_loops == 3 && a.connected_components == 2 && a.euler_characteristic == 1,
          "nested squares: 3 loops, 2 components, chi 1");
    const std::vector<std::vector<Point_2> > loops = {
      {Point_2(0, 0), Point_2(10, 0), Point_2(10, 10), Point_2(0, 10), Point_2(0, 0)},   // closed explicitly
      {Point_2(4, 4), Point_2(4, 6), Point_2(6, 6), Point_2(6, 4)},                      // clockwise island
      {Point_2(2, 2), Point_2(8, 2), Point_2(8, 8), Point_2(2, 8)}};
    Mesh mp;
    CFQM::triangulate_planar_domain(loops, mp);
    check(close_rel(CFQM::analyze_domain(mp).area, 68, 1e-12), "nested squares as polylines: area 68");
  }
  {
    // a dangling segment and an isolated point inside a square
    CFQM::Planar_domain<K> d;
    add_loop(d, rectangle(0, 0, 1, 1));
    d.points.push_back(Point_2(0.2, 0.5));
    d.points.push_back(Point_2(0.6, 0.5));
    d.points.push_back(Point_2(0.8, 0.8));
    d.segments.push_back({{4, 5}});
    Mesh m;
    CFQM::triangulate_planar_domain(d, m, QMP::target_edge_length(0.07));
    const auto a = CFQM::analyze_domain(m);
    const std::set<std::pair<double, double> > vs = vertex_set(m);
    check(vs.count({0.2, 0.5}) && vs.count({0.6, 0.5}) && vs.count({0.8, 0.8}), "dangling segment ends and isolated point are vertices");
    double on_segment = 0;
    for(auto e : m.edges())
    {
      const Point_3 &p = m.point(m.vertex(e, 0)), &q = m.point(m.vertex(e, 1));
      if(std::abs(p.y() - 0.5) < 1e-12 && std::abs(q.y() - 0.5) < 1e-12 && std::min(p.x(), q.x()) >= 0.2 - 1e-12 &&
         std::max(p.x(), q.x()) <= 0.6 + 1e-12)
        on_segment += std::abs(p.x() - q.x());
    }
    check(std::abs(on_segment - 0.4) < 1e-9, "dangling segment is a chain of edges (length " + fmt(on_segment) + ")");
    check(close_rel(a.area, 1, 1e-12) && a.euler_characteristic == 1 && a.boundary_loops == 1,
          "square with a dangling segment: area 1, chi 1, one loop");
  }
  {
    // T-junction: a segment ends in the interior of a slanted boundary segment, whose rounded subdivision
    // points do not lie on it exactly
    CFQM::Planar_domain<K> d = pslg({Point_2(0, 0), Point_2(3, 1), Point_2(0, 2), Point_2(1.5, 0.5), Point_2(1.5, 1.0)},
                                    {{{0, 1}}, {{1, 2}}, {{2, 0}}, {{3, 4}}});
    Mesh m;
    CFQM::triangulate_planar_domain(d, m, QMP::target_edge_length(0.07));
    const auto a = CFQM::analyze_domain(m);
    const std::set<std::pair<double, double> > vs = vertex_set(m);
    check(m.is_valid(false) && close_rel(a.area, 3, 1e-12) && a.boundary_loops == 1 && a.euler_characteristic == 1 &&
          vs.count({1.5, 0.5}) && vs.count({1.5, 1.0}), "T-junction on a slanted segment: the point stays on the boundary, area 3");
  }
  {
    // face.poly (Triangle's example): 3 holes with seeds, 2 dangling segments, 2 isolated points
    const std::string file = "data/public/face.poly";
    if(!std::ifstream(file))
      std::cout << "  skip  " << file << " not found" << std::endl;
    else
    {
      const CFQM::Planar_domain<K> d = CFQM::IO::read_poly<K>(file);
      Mesh m;
      CFQM::triangulate_planar_domain(d, m);
      const auto a = CFQM::analyze_domain(m);
      // outer octagon minus the mouth and the two eyes, from the file's own loops (points 0-7, 8-11, 12-15, 16-19)
      auto loop_area = [&d](std::size_t first) { Polygon_2 p(d.points.begin() + first, d.points.begin() + first + (first == 0 ? 8 : 4)); return std::abs(p.area()); };
      const double expected = loop_area(0) - loop_area(8) - loop_area(12) - loop_area(16);
      check(close_rel(a.area, expected, 1e-9), "face.poly: area " + fmt(a.area) + " = " + fmt(expected));
      check(a.boundary_loops == 4 && a.euler_characteristic == -2, "face.poly: 4 loops, chi -2");
      const std::set<std::pair<double, double> > vs = vertex_set(m);
      bool kept = true;
      for(const Point_2& p : d.points) kept = kept && vs.count({p.x(), p.y()});
      check(kept, "face.poly: every input point (dimples and nostrils included) is a vertex");
    }
  }
  {
    const std::string file = "data/public/double_hex3.poly";
    if(std::ifstream(file))
    {
      const CFQM::Planar_domain<K> d = CFQM::IO::read_poly<K>(file);
      Mesh m;
      CFQM::triangulate_planar_domain(d, m);
      const auto a = CFQM::analyze_domain(m);
      check(a.boundary_loops == 3 && a.euler_characteristic == -1 && a.corners.size() == 16,
            "double_hex3.poly: 3 loops, chi -1, 16 corners (" + std::to_string(a.corners.size()) + ")");
    }
  }
  {
    const std::string file = shared_dir() + "/data/public/planar/cgal/fish.poly";
    if(shared_dir().empty() || !std::ifstream(file))
      std::cout << "  skip  fish.poly (team folder absent)" << std::endl;
    else
    {
      // no hole seed: nesting parity. Body (with an eye hole) and tail touch at point 0.
      const CFQM::Planar_domain<K> d = CFQM::IO::read_poly<K>(file);
      Mesh m;
      CFQM::triangulate_planar_domain(d, m);
      const auto a = CFQM::analyze_domain(m);
      auto area_of = [&d](std::vector<std::size_t> ids) { Polygon_2 p; for(std::size_t i : ids) p.push_back(d.points[i]); return std::abs(p.area()); };
      const double expected = area_of({0, 1, 3, 5, 7, 6, 4, 2}) - area_of({8, 9, 11, 10}) + area_of({0, 12, 14, 13});
      check(close_rel(a.area, expected, 1e-9), "fish.poly (parity): area " + fmt(a.area) + " = " + fmt(expected));
      check(m.is_valid(false) && a.boundary_loops == 3 && a.connected_components == 2,
            "fish.poly: valid mesh, 3 loops, body and tail split at their common point (2 components)");
    }
  }
}

// Sharp_corner_truncation: a kite with a 30-degree tip (cut) and a 56-degree one (kept), around a triangular hole
// whose 20-degree tip points into the domain (a 340-degree corner of the domain: kept).
void test_sharp_corner_truncation()
{
  std::cout << "== triangulate_planar_domain: sharp corners cut off" << std::endl;
  const double t15 = std::tan(15. * CGAL_PI / 180.);
  CFQM::Planar_domain<K> d;
  d.points = {Point_2(0, 0), Point_2(2, -2 * t15), Point_2(3, 0), Point_2(2, 2 * t15),
              Point_2(1.2, 0), Point_2(1.8, -0.1), Point_2(1.8, 0.1)};
  d.segments = {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 0}}, {{4, 5}}, {{5, 6}}, {{6, 4}}};
  Polygon_2 kite, hole;
  for(std::size_t i = 0; i < 4; ++i) kite.push_back(d.points[i]);
  for(std::size_t i = 4; i < 7; ++i) hole.push_back(d.points[i]);
  const double area = std::abs(kite.area()) - std::abs(hole.area());
  const double depth = 0.02;
  auto has_vertex_at = [](const Mesh& m, double x, double y) {
    for(auto v : m.vertices())
      if(std::abs(m.point(v).x() - x) < 1e-12 && std::abs(m.point(v).y() - y) < 1e-12) return true;
    return false;
  };

  Mesh kept;
  CFQM::triangulate_planar_domain(d, kept, QMP::target_edge_length(0.05));
  check(has_vertex_at(kept, 0, 0) && close_rel(CFQM::analyze_domain(kept).area, area, 1e-12),
        "without the parameter the 30-degree tip is a vertex and the area is the polygon's");

  std::vector<std::array<double, 3> > cut;
  CFQM::Sharp_corner_truncation truncation;
  truncation.max_angle = 42.;
  truncation.depth = depth;
  truncation.cut = &cut;
  Mesh m;
  CFQM::triangulate_planar_domain(d, m, QMP::target_edge_length(0.05).sharp_corner_truncation(truncation));
  check(cut.size() == 1 && std::abs(cut[0][0]) < 1e-15 && std::abs(cut[0][1]) < 1e-15 && std::abs(cut[0][2] - 30.) < 1e-9,
        "one corner cut: the 30-degree tip at (0, 0) (" + std::to_string(cut.size()) + " cut)");
  check(!has_vertex_at(m, 0, 0) && has_vertex_at(m, 3, 0) && has_vertex_at(m, 1.2, 0),
        "the tip is gone; the 56-degree corner and the hole's 20-degree tip (340 degrees of domain) stay");
  double min_x = 1e300;
  for(auto v : m.vertices()) min_x = (std::min)(min_x, m.point(v).x());
  check(std::abs(min_x - depth) < 1e-12, "the cut is perpendicular to the bisector at the depth: min x " + fmt(min_x));
  const auto a = CFQM::analyze_domain(m);
  // the lost triangle: base 2 depth tan(15), height depth
  check(close_rel(a.area, area - depth * depth * t15, 1e-9) && a.boundary_loops == 2 && a.euler_characteristic == 0,
        "area = polygon's minus the tip triangle " + fmt(a.area) + "; 2 loops, chi 0");
  int new_corners = 0;
  for(const auto& c : a.corners)
    if(std::abs(c.position.x() - depth) < 1e-12 && std::abs(std::abs(c.position.y()) - depth * t15) < 1e-12 &&
       std::abs(c.angle_degrees - 105.) < 1e-6 && c.ideal_valence == 1)
      ++new_corners;
  check(new_corners == 2, "two corners of 90 + 30/2 = 105 degrees, one quad each, at the ends of the cut (" +
                             std::to_string(new_corners) + ")");
  {
    // an input point inside the triangle the tip would lose (an isolated point at 0.01 from it): the tip stays
    CFQM::Planar_domain<K> dp = d;
    dp.points.push_back(Point_2(0.01, 0.));
    std::vector<std::array<double, 3> > none;
    CFQM::Sharp_corner_truncation tp = truncation;
    tp.cut = &none;
    Mesh mp;
    CFQM::triangulate_planar_domain(dp, mp, QMP::target_edge_length(0.05).sharp_corner_truncation(tp));
    check(none.empty() && has_vertex_at(mp, 0, 0) && has_vertex_at(mp, 0.01, 0),
          "a point inside the tip's triangle keeps the tip (" + std::to_string(none.size()) + " cut)");
  }
  Mesh again;
  CFQM::triangulate_planar_domain(d, again, QMP::target_edge_length(0.05).sharp_corner_truncation(truncation));
  check(again.number_of_vertices() == m.number_of_vertices() && again.number_of_faces() == m.number_of_faces() &&
        cut.size() == 2, "deterministic: the same mesh again (and the same corner reported)");
}

void test_bench_meshes()
{
  std::cout << "== analyze_domain on the bench small meshes" << std::endl;
  const std::vector<std::pair<std::string, std::pair<int, int> > > corners = {   // (90 deg, 270 deg)
    {"square", {4, 0}}, {"lshape", {5, 1}}, {"disk", {0, 0}}, {"ellipse_e071", {0, 0}}, {"ellipse_e095", {0, 0}},
    {"square_hole", {4, 0}}, {"plate4holes", {4, 0}}, {"plate7holes", {4, 0}}};
  for(const auto& c : corners)
  {
    const std::string local = "data/bench/planar/" + c.first + "/";
    std::string off = local + "small.off";
    if(!std::ifstream(off)) off = shared_dir() + "/data/bench/planar/" + c.first + "/small.off";
    Mesh m;
    if(!std::ifstream(off) || !CGAL::IO::read_polygon_mesh(off, m))
    {
      std::cout << "  skip  " << c.first << ": small.off not found" << std::endl;
      continue;
    }
    long chi = 0, loops = 0;
    const bool have_info = info_value(local + "info.json", "euler_characteristic", chi) &&
                           info_value(local + "info.json", "boundary_loops", loops);
    const auto a = CFQM::analyze_domain(m, QMP::feature_angle(30.));
    if(have_info)
      check(a.euler_characteristic == chi && long(a.boundary_loops) == loops,
            c.first + " small.off: chi " + std::to_string(a.euler_characteristic) + ", " + std::to_string(a.boundary_loops) +
            " loops, as info.json");
    check(count_corners(a, 90, 1) == c.second.first && count_corners(a, 270, 3) == c.second.second &&
          a.corners.size() == std::size_t(c.second.first + c.second.second),
          c.first + " small.off: " + std::to_string(a.corners.size()) + " corners as expected");
  }
}

void test_invalid_inputs()
{
  std::cout << "== invalid inputs" << std::endl;
  const std::vector<Point_2> sq = {Point_2(0, 0), Point_2(1, 0), Point_2(1, 1), Point_2(0, 1)};
  const std::vector<std::array<std::size_t, 2> > sq_segments = {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 0}}};
  Mesh m;
  expect_invalid("crossing segments (bowtie)", [&] {
    CFQM::triangulate_planar_domain(pslg({Point_2(0, 0), Point_2(1, 1), Point_2(1, 0), Point_2(0, 1)}, sq_segments), m);
  }, {"segments 0 and 2 cross at (0.5, 0.5)"});
  expect_invalid("overlapping segments", [&] {
    std::vector<Point_2> p = sq;
    p.push_back(Point_2(0.2, 0));
    p.push_back(Point_2(0.8, 0));
    std::vector<std::array<std::size_t, 2> > s = sq_segments;
    s.push_back({{4, 5}});
    CFQM::triangulate_planar_domain(pslg(p, s), m);
  }, {"segments 0 and 4 overlap"});
  expect_invalid("unclosed polygon", [&] {
    CFQM::triangulate_planar_domain(pslg({Point_2(0, 0), Point_2(1, 0), Point_2(1, 1)}, {{{0, 1}}, {{1, 2}}}), m);
  }, {"unclosed polygon: no bounded region"});
  expect_invalid("zero-length segment (same index)", [&] {
    std::vector<std::array<std::size_t, 2> > s = sq_segments;
    s.push_back({{2, 2}});
    CFQM::triangulate_planar_domain(pslg(sq, s), m);
  }, {"segment 4", "zero length"});
  expect_invalid("zero-length segment (duplicate point)", [&] {
    std::vector<Point_2> p = sq;
    p.push_back(Point_2(1, 1));
    std::vector<std::array<std::size_t, 2> > s = sq_segments;
    s.push_back({{2, 4}});
    CFQM::triangulate_planar_domain(pslg(p, s), m);
  }, {"zero length"});
  expect_invalid("fewer than 3 points", [&] { CFQM::triangulate_planar_domain(pslg({Point_2(0, 0), Point_2(1, 0)}, {{{0, 1}}}), m); },
                 {"fewer than 3 points"});
  expect_invalid("NaN coordinate", [&] {
    std::vector<Point_2> p = sq;
    p[2] = Point_2(std::numeric_limits<double>::quiet_NaN(), 1);
    CFQM::triangulate_planar_domain(pslg(p, sq_segments), m);
  }, {"point 2", "NaN"});
  expect_invalid("segment index out of range", [&] {
    std::vector<std::array<std::size_t, 2> > s = sq_segments;
    s[3][1] = 7;
    CFQM::triangulate_planar_domain(pslg(sq, s), m);
  }, {"segment 3", "point 7", "out of range"});
  expect_invalid("hole seed outside", [&] { CFQM::triangulate_planar_domain(pslg(sq, sq_segments, {Point_2(5, 5)}), m); },
                 {"hole seed 0", "outside"});
  expect_invalid("hole seed on a segment", [&] { CFQM::triangulate_planar_domain(pslg(sq, sq_segments, {Point_2(0.3, 0)}), m); },
                 {"hole seed 0", "lies on a segment"});
  expect_invalid("hole seed in the only region", [&] { CFQM::triangulate_planar_domain(pslg(sq, sq_segments, {Point_2(0.5, 0.5)}), m); },
                 {"empty domain"});
  expect_invalid("message names the source file", [&] {
    CFQM::Planar_domain<K> d = pslg({Point_2(0, 0), Point_2(1, 1), Point_2(1, 0), Point_2(0, 1)}, sq_segments);
    d.source = "bad.poly";
    CFQM::triangulate_planar_domain(d, m);
  }, {"bad.poly: segments 0 and 2 cross"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for(double size : {0., -1., nan})
    expect_invalid("target_edge_length " + fmt(size), [&] {
      CFQM::triangulate_planar_domain(pslg(sq, sq_segments), m, QMP::target_edge_length(size));
    }, {"size must be positive"});
  expect_invalid("target_edge_length 100 on the unit square", [&] {
    CFQM::triangulate_planar_domain(pslg(sq, sq_segments), m, QMP::target_edge_length(100.));
  }, {"size larger than the domain's bounding box"});

  // Polygon_with_holes_2
  expect_invalid("overlapping holes", [&] {
    Polygon_with_holes_2 p(rectangle(0, 0, 10, 10));
    p.add_hole(rectangle(1, 1, 4, 4));
    p.add_hole(rectangle(3, 3, 6, 6));
    CFQM::triangulate_planar_domain(p, m);
  }, {"holes 0 and 1 overlap", "cross at"});
  expect_invalid("nested holes", [&] {
    Polygon_with_holes_2 p(rectangle(0, 0, 10, 10));
    p.add_hole(rectangle(1, 1, 8, 8));
    p.add_hole(rectangle(2, 2, 3, 3));
    CFQM::triangulate_planar_domain(p, m);
  }, {"holes 0 and 1 overlap", "hole 1 lies inside hole 0"});
  expect_invalid("hole outside the outer boundary", [&] {
    Polygon_with_holes_2 p(rectangle(0, 0, 1, 1));
    p.add_hole(rectangle(0.2, 0.2, 0.4, 0.4));
    p.add_hole(rectangle(2, 2, 3, 3));
    CFQM::triangulate_planar_domain(p, m);
  }, {"hole 1 lies outside the outer boundary"});
  expect_invalid("hole crossing the outer boundary", [&] {
    Polygon_with_holes_2 p(rectangle(0, 0, 1, 1));
    p.add_hole(rectangle(0.5, 0.2, 1.5, 0.4));
    CFQM::triangulate_planar_domain(p, m);
  }, {"hole 0 crosses the outer boundary"});
  expect_invalid("self-intersecting outer boundary", [&] {
    Polygon_2 bowtie;
    for(const Point_2& q : {Point_2(0, 0), Point_2(1, 1), Point_2(1, 0), Point_2(0, 1)}) bowtie.push_back(q);
    CFQM::triangulate_planar_domain(Polygon_with_holes_2(bowtie), m);
  }, {"outer boundary is not a simple polygon"});
  expect_invalid("polylines crossing", [&] {
    const std::vector<std::vector<Point_2> > loops = {{Point_2(0, 0), Point_2(2, 0), Point_2(2, 2), Point_2(0, 2)},
                                                      {Point_2(1, 1), Point_2(3, 1), Point_2(3, 3), Point_2(1, 3)}};
    CFQM::triangulate_planar_domain(loops, m);
  }, {"polylines 0 and 1 overlap"});
}

void test_detect_plane()
{
  std::cout << "== detect_plane, transform_to_plane, transform_from_plane" << std::endl;
  Mesh square;
  CFQM::triangulate_planar_domain(Polygon_with_holes_2(rectangle(0, 0, 1, 1)), square, QMP::target_edge_length(0.1));
  {
    const auto frame = CFQM::detect_plane(square);
    bool identity = bool(frame);
    if(frame)
      for(auto v : square.vertices()) identity = identity && frame->to_plane(square.point(v)) == square.point(v);
    check(identity, "z = 0 counterclockwise mesh: plane found, to_plane is the identity");
  }
  // rotate into an oblique plane and translate
  const Vector_3 axis = Vector_3(1, 2, 3) / std::sqrt(14.);
  const double angle = 0.7, c = std::cos(angle), s = std::sin(angle);
  auto rotate = [&](const Point_3& p) {   // Rodrigues' formula, then a translation
    const Vector_3 x = p - CGAL::ORIGIN;
    const Vector_3 r = x * c + CGAL::cross_product(axis, x) * s + axis * ((axis * x) * (1 - c));
    return CGAL::ORIGIN + r + Vector_3(10, -5, 3);
  };
  Mesh oblique = square;
  for(auto v : oblique.vertices()) oblique.point(v) = rotate(square.point(v));
  const Vector_3 rotated_z = rotate(Point_3(0, 0, 1)) - rotate(Point_3(0, 0, 0));
  const auto frame = CFQM::detect_plane<K>(oblique, oblique.points());
  check(bool(frame), "rotated, translated square: plane detected");
  if(!frame) return;
  check(std::abs(frame->normal * rotated_z - 1) < 1e-12, "normal is the rotated +z (faces counterclockwise in (u, v))");
  check(std::abs(frame->u * frame->v) < 1e-15 && std::abs(frame->u.squared_length() - 1) < 1e-15 &&
        std::abs(frame->v.squared_length() - 1) < 1e-15, "(u, v) orthonormal");
  Mesh flat = oblique;
  CFQM::transform_to_plane(flat, *frame);
  bool z0 = true, ccw = true;
  for(auto v : flat.vertices()) z0 = z0 && flat.point(v).z() == 0;
  for(auto f : flat.faces()) ccw = ccw && signed_area_2(flat, f) > 0;
  check(z0 && ccw, "in the plane: z = 0, faces counterclockwise");
  check(close_rel(CFQM::analyze_domain(flat).area, 1, 1e-12), "in the plane: area 1");
  CFQM::transform_from_plane(flat, *frame);
  double worst = 0;
  for(auto v : flat.vertices()) worst = std::max(worst, std::sqrt(CGAL::squared_distance(flat.point(v), oblique.point(v))));
  check(worst < 1e-13, "to the plane and back: positions within " + fmt(worst) + " (< 1e-13, coordinates ~10)");

  // a hemisphere is not planar
  Mesh hemi;
  const int rings = 12, sectors = 32;
  std::vector<std::vector<Mesh::Vertex_index> > ring(rings + 1);
  const Mesh::Vertex_index pole = hemi.add_vertex(Point_3(0, 0, 1));
  for(int k = 1; k <= rings; ++k)
    for(int j = 0; j < sectors; ++j)
    {
      const double t = 0.5 * CGAL_PI * k / rings, p = 2 * CGAL_PI * j / sectors;
      ring[k].push_back(hemi.add_vertex(Point_3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t))));
    }
  for(int j = 0; j < sectors; ++j)
  {
    const int j1 = (j + 1) % sectors;
    hemi.add_face(pole, ring[1][j], ring[1][j1]);
    for(int k = 1; k < rings; ++k)
    {
      hemi.add_face(ring[k][j], ring[k + 1][j], ring[k + 1][j1]);
      hemi.add_face(ring[k][j], ring[k + 1][j1], ring[k][j1]);
    }
  }
  check(!CFQM::detect_plane(hemi, hemi.points()), "hemisphere: no plane");
  const auto a = CFQM::analyze_domain(hemi);
  check(a.euler_characteristic == 1 && a.boundary_loops == 1 && a.corners.empty(),
        "hemisphere: chi 1, one loop, no corner (face angles sum to 180 deg along the equator)");
}

void test_svg()
{
  std::cout << "== SVG picture" << std::endl;
  Polygon_2 l;
  for(auto xy : std::vector<std::pair<double, double> >{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})
    l.push_back(Point_2(xy.first, xy.second));
  Mesh m;
  CFQM::triangulate_planar_domain(Polygon_with_holes_2(l), m, QMP::target_edge_length(0.2));
  const auto a = CFQM::analyze_domain(m);

  CFQM::IO::Svg_picture svg;
  svg.add_triangulation(m);
  svg.add_boundary(m);
  svg.add_corners(m, a.corners);
  svg.add_cross(0.5, 0.5, 0.3, 0.1);
  svg.add_singularity(0.4, 1.5, 1);
  svg.add_singularity(1.5, 0.4, -1);
  svg.add_singularity(0.6, 0.6, 2);
  svg.add_polyline(std::vector<Point_2>{Point_2(0, 1), Point_2(1, 1)}, "#33a02c", "separatrices");
  svg.add_polygon(std::vector<Point_2>{Point_2(0, 0), Point_2(1, 0), Point_2(1, 1), Point_2(0, 1)}, 3);
  svg.add_marked_point(1, 1);

  const std::string text = svg.to_string();
  check(text == svg.to_string(), "deterministic output");
  const std::string file = "test_domain_picture.svg";
  std::remove(file.c_str());
  bool saved = true;
  try { svg.save(file); } catch(const std::exception&) { saved = false; }
  std::ifstream is(file);
  std::stringstream ss;
  ss << is.rdbuf();
  std::string content = ss.str();
  while(!content.empty() && std::isspace(static_cast<unsigned char>(content.back()))) content.pop_back();
  check(saved && is.good() && content + "\n" == text, "saved file exists and holds the picture");
  check(content.compare(0, 4, "<svg") == 0 && content.size() > 6 && content.compare(content.size() - 6, 6, "</svg>") == 0,
        "starts with <svg and ends with </svg>");
  check(content.find("viewBox=") != std::string::npos && content.find("Legend") != std::string::npos,
        "has a viewBox and a legend");
  bool layers = true;
  for(const char* name : {"triangulation", "boundary", "corner, valence 1", "corner, valence 3", "cross field",
                          "singularity +1/4", "singularity -1/4", "singularity, other index", "separatrices", "blocks",
                          "irregular vertices"})
    layers = layers && content.find(std::string(">") + name) != std::string::npos;
  check(layers, "the legend lists every layer drawn");
  std::size_t open = 0, close = 0;
  for(std::size_t p = content.find("<g"); p != std::string::npos; p = content.find("<g", p + 1)) ++open;
  for(std::size_t p = content.find("</g>"); p != std::string::npos; p = content.find("</g>", p + 1)) ++close;
  check(open == close && open > 0, "groups are balanced (" + std::to_string(open) + ")");
  bool leftover = false;
  for(const auto& entry : std::filesystem::directory_iterator("."))
    leftover = leftover || entry.path().filename().string().find(file + ".tmp") != std::string::npos;
  check(!leftover, "no temporary file left after saving");
  std::remove(file.c_str());

  const std::string bad = "no_such_folder_for_test_domain/picture.svg";
  bool thrown = false;
  try { svg.save(bad); } catch(const CFQM::Invalid_input& e) { thrown = std::string(e.what()).find("no_such_folder") != std::string::npos; }
  check(thrown && !std::filesystem::exists(bad) && !std::filesystem::exists("no_such_folder_for_test_domain"),
        "save into a missing folder throws Invalid_input naming it, and leaves nothing");
}

} // namespace

int main()
{
  test_bench_triangulations();
  test_pslg_features();
  test_sharp_corner_truncation();
  test_bench_meshes();
  test_invalid_inputs();
  test_detect_plane();
  test_svg();
  std::cout << checks - failures << " of " << checks << " checks passed" << std::endl;
  assert(failures == 0);
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
