// Tests of the quad-meshing stage of planar domains: compute_subdivision() (opposite-side counts),
// mesh_blocks() (TFI per block, gluing), winslow_smoothing(), optimize_corner_angles(), quality, and the
// one-call pipeline quad_mesh_planar_domain().
//
// Domains are built in code and triangulated with triangulate_planar_domain(). Each check is printed; the
// program fails (assert + exit status) if any fails. With CFQM_QUAD_SVG=<folder> in the environment, each
// quad mesh is drawn there.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/border.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>
#include <CGAL/Cross_field_quad_meshing/IO/svg.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cassert>
#include <chrono>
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
#include <vector>

#include <unistd.h>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace CFQMP = CGAL::Cross_field_quad_meshing::parameters;
namespace fs = std::filesystem;

static int failures = 0;
static void check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  [ok]   " : "  [FAIL] ") << what << std::endl;
  if(!ok) ++failures;
}
static std::string num(double x, int prec = 4)
{
  std::ostringstream os;
  os.precision(prec);
  os << x;
  return os.str();
}

#include "test_domains.h"

typedef std::vector<std::vector<Point_2> > Loops;

static std::vector<Point_2> circle(double cx, double cy, double rx, double ry, int n, bool clockwise = false)
{
  return cfqm_test::circle<Point_2>(cx, cy, rx, ry, n, clockwise);
}
static std::vector<Point_2> rectangle(double x0, double y0, double x1, double y1)
{
  return cfqm_test::rectangle<Point_2>(x0, y0, x1, y1);
}
static Mesh make_mesh(const Loops& loops, double h)
{
  Mesh m;
  CFQM::triangulate_planar_domain(loops, m, CFQMP::target_edge_length(h));
  return m;
}
static Mesh rotated(const Mesh& m, double angle, double tx, double ty)
{
  Mesh r = m;
  const double c = std::cos(angle), s = std::sin(angle);
  for(auto v : r.vertices())
  {
    const Point_3 p = r.point(v);
    r.point(v) = Point_3(c * p.x() - s * p.y() + tx, s * p.x() + c * p.y() + ty, 0.);
  }
  return r;
}

static double mesh_area(const Mesh& m)
{
  double a = 0.;
  for(auto f : m.faces())
  {
    std::vector<Point_3> p;
    for(auto v : vertices_around_face(m.halfedge(f), m)) p.push_back(m.point(v));
    for(std::size_t k = 0; k < p.size(); ++k)
      a += 0.5 * (p[k].x() * p[(k + 1) % p.size()].y() - p[(k + 1) % p.size()].x() * p[k].y());
  }
  return a;
}

struct Segment2 { double ax, ay, bx, by; };
static std::vector<Segment2> border_segments(const Mesh& m)
{
  std::vector<Segment2> s;
  for(auto h : m.halfedges())
    if(m.is_border(h))
    {
      const Point_3 &a = m.point(m.source(h)), &b = m.point(m.target(h));
      s.push_back(Segment2{a.x(), a.y(), b.x(), b.y()});
    }
  return s;
}
static double distance_to(const std::vector<Segment2>& segs, double x, double y)
{
  double best = std::numeric_limits<double>::infinity();
  for(const auto& s : segs)
  {
    const double dx = s.bx - s.ax, dy = s.by - s.ay, l2 = dx * dx + dy * dy;
    double t = l2 > 0. ? ((x - s.ax) * dx + (y - s.ay) * dy) / l2 : 0.;
    t = std::max(0., std::min(1., t));
    best = std::min(best, std::hypot(s.ax + t * dx - x, s.ay + t * dy - y));
  }
  return best;
}
static std::size_t border_cycles(const Mesh& m)
{
  std::set<Mesh::Halfedge_index> seen;
  std::size_t n = 0;
  for(auto h : m.halfedges())
  {
    if(!m.is_border(h) || seen.count(h)) continue;
    ++n;
    for(auto g = h; !seen.count(g); g = m.next(g)) seen.insert(g);
  }
  return n;
}
static double border_length(const Mesh& m)
{
  double l = 0.;
  for(const auto& s : border_segments(m)) l += std::hypot(s.bx - s.ax, s.by - s.ay);
  return l;
}

typedef CFQM::Quad_mesh_result<Mesh> Result;

static void dump_svg(const std::string& name, const Result& r)
{
  const char* dir = std::getenv("CFQM_QUAD_SVG");
  if(!dir) return;
  CFQM::IO::Svg_picture svg;
  for(std::size_t q = 0; q < r.mesh.quads.size(); ++q)
  {
    std::vector<Point_2> p;
    for(std::size_t v : r.mesh.quads[q]) p.push_back(Point_2(r.mesh.points[v][0], r.mesh.points[v][1]));
    svg.add_polygon(p, r.mesh.quad_block[q], "blocks");
    p.push_back(p.front());
    svg.add_polyline(p, "#333333", "quad edges");
  }
  for(const auto& iv : r.irregular_vertices)
    svg.add_marked_point(r.mesh.points[iv.vertex][0], r.mesh.points[iv.vertex][1]);
  std::string f = std::string(dir) + "/" + name + ".svg";
  for(char& c : f) if(c == ' ') c = '_';
  svg.save(f);
}

// The paper's Table 1 floor (eta_min 0.47, mean 0.93, eta_0.9 80 %) is asserted on the final mesh (Winslow, then
// the corner-angle optimisation). Winslow alone is only asserted valid with eta_min >= 0.47: on these block
// decompositions its mean and eta_0.9 stay below the paper's (the numbers are printed).
struct Expect
{
  double winslow_min = 0.47;
  double final_min = 0.47, final_mean = 0.93, final_09 = 0.80;
};

// all the checks of one pipeline result
static Result run(const std::string& name, const Mesh& tm, double h, const Expect& ex = Expect())
{
  std::cout << "== " << name << " (h = " << h << ", " << tm.number_of_faces() << " triangles)" << std::endl;
  Mesh qm;
  Result r = CFQM::quad_mesh_planar_domain(tm, qm, CFQMP::target_edge_length(h));
  dump_svg(name, r);
  const auto& t = r.timings;
  std::cout << "  " << qm.number_of_faces() << " quads, " << r.decomposition.blocks.size() << " blocks, "
            << r.interior_singularities << " interior singularities, " << r.irregular_interior_vertices
            << " irregular interior vertices, " << r.irregular_boundary_vertices << " irregular boundary vertices\n"
            << "  eta min/mean/>0.9: TFI " << num(r.summary_tfi.min) << " / " << num(r.summary_tfi.mean) << " / "
            << num(r.summary_tfi.fraction_above_0_9) << ", Winslow " << num(r.summary_winslow.min) << " / "
            << num(r.summary_winslow.mean) << " / " << num(r.summary_winslow.fraction_above_0_9) << ", final "
            << num(r.summary.min) << " / " << num(r.summary.mean) << " / " << num(r.summary.fraction_above_0_9) << "\n"
            << "  Winslow: " << r.winslow.iterations << " iterations, converged " << r.winslow.converged << ", "
            << r.winslow.relaxed_steps << " relaxed, invalid before/after " << r.winslow.invalid_before << "/"
            << r.winslow.invalid_after << "; finishing " << r.finishing.sweeps << " sweeps, " << r.finishing.moves << " moves\n"
            << "  subdivision: " << r.subdivision.free_variables << " free unknowns, max deviation "
            << num(r.subdivision.max_relative_deviation) << "\n"
            << "  time (s): field " << num(t.cross_field, 3) << ", singularities " << num(t.singularities, 3) << ", separatrices "
            << num(t.separatrices, 3) << ", blocks " << num(t.blocks, 3) << ", meshing " << num(t.meshing, 3) << ", smoothing "
            << num(t.smoothing, 3) << ", finishing " << num(t.finishing, 3) << ", total " << num(t.total, 3) << std::endl;

  // all quads, conforming
  bool all_quads = qm.number_of_faces() == r.mesh.quads.size() && qm.number_of_faces() > 0;
  for(auto f : qm.faces()) if(CGAL::halfedges_around_face(qm.halfedge(f), qm).size() != 4) all_quads = false;
  check(all_quads, name + ": all " + std::to_string(qm.number_of_faces()) + " faces are quads");
  check(CGAL::is_valid_polygon_mesh(qm), name + ": valid Surface_mesh (every interior edge shared by exactly two quads)");
  bool isolated = false;
  for(auto v : qm.vertices()) if(qm.is_isolated(v)) isolated = true;
  check(!isolated, name + ": no isolated vertex");
  const std::size_t loops_q = border_cycles(qm), loops_t = border_cycles(tm);
  check(loops_q == loops_t, name + ": " + std::to_string(loops_q) + " boundary loops, as the domain");
  const double lq = border_length(qm), lt = border_length(tm);
  check(std::abs(lq - lt) <= 2e-3 * lt, name + ": boundary length " + num(lq, 7) + " vs domain " + num(lt, 7));
  const double aq = mesh_area(qm), at = mesh_area(tm);
  check(std::abs(aq - at) <= 1e-3 * at, name + ": area " + num(aq, 7) + " vs domain " + num(at, 7));

  // validity of every quad
  std::size_t bad = 0;
  for(auto f : qm.faces())
  {
    std::vector<Point_3> p;
    for(auto v : vertices_around_face(qm.halfedge(f), qm)) p.push_back(qm.point(v));
    for(std::size_t k = 0; k < 4; ++k)
    {
      const Point_3 &a = p[k], &n = p[(k + 1) % 4], &b = p[(k + 3) % 4];
      const double cr = (n.x() - a.x()) * (b.y() - a.y()) - (n.y() - a.y()) * (b.x() - a.x());
      if(!(cr > 1e-14 * h * h)) { ++bad; break; }
    }
  }
  check(bad == 0, name + ": no inverted or degenerate quad (every corner has a positive cross product), " + std::to_string(bad) + " bad");

  // boundary vertices on the input boundary, Hausdorff distance of the boundaries
  const std::vector<Segment2> in_border = border_segments(tm), out_border = border_segments(qm);
  double worst_on = 0.;
  for(auto h2 : qm.halfedges())
    if(qm.is_border(h2)) worst_on = std::max(worst_on, distance_to(in_border, qm.point(qm.source(h2)).x(), qm.point(qm.source(h2)).y()));
  check(worst_on < 1e-9, name + ": every boundary vertex on the input boundary (max distance " + num(worst_on) + ")");
  double haus = 0.;
  for(const auto& s : in_border)
    for(int k = 0; k < 4; ++k)
    {
      const double a = k / 4.;
      haus = std::max(haus, distance_to(out_border, s.ax + a * (s.bx - s.ax), s.ay + a * (s.by - s.ay)));
    }
  check(haus <= h / 10., name + ": boundary Hausdorff distance " + num(haus) + " <= h/10");

  // irregular vertices: interior ones are the singularities, boundary ones the corners
  const std::vector<int> val = r.mesh.valences();
  bool sing_ok = true;
  std::size_t sing_nodes = 0;
  for(std::size_t n = 0; n < r.decomposition.nodes.size(); ++n)
  {
    const int s = r.decomposition.nodes[n].singularity;
    if(s < 0 || r.singularities[std::size_t(s)].on_boundary) continue;
    ++sing_nodes;
    const std::size_t v = r.mesh.node_vertex[n];
    const int want = 4 - r.singularities[std::size_t(s)].index_quarters;
    if(v == CFQM::Planar_quad_mesh::npos || r.mesh.fixed[v] || val[v] != want) sing_ok = false;
  }
  check(sing_ok && sing_nodes == r.interior_singularities,
        name + ": every interior singularity is a vertex of valence 4 - 4 index at its node (" + std::to_string(sing_nodes) + ")");
  bool only_sing = r.irregular_interior_vertices == r.interior_singularities;
  for(const auto& iv : r.irregular_vertices) if(!iv.on_boundary && iv.singularity < 0) only_sing = false;
  check(only_sing, name + ": interior irregular vertices (" + std::to_string(r.irregular_interior_vertices) +
        ") are exactly the singularities (" + std::to_string(r.interior_singularities) + ")");
  bool corners_ok = true;
  std::size_t corner_vertices = 0;
  for(std::size_t v = 0; v < r.mesh.points.size(); ++v)
  {
    if(!r.mesh.fixed[v] || val[v] == 2) continue;
    bool at_corner = false;
    for(const auto& c : r.analysis.corners)
    {
      const Point_3& p = tm.point(c.vertex);
      if(std::hypot(p.x() - r.mesh.points[v][0], p.y() - r.mesh.points[v][1]) < 1e-12)
      {
        at_corner = true;
        if(val[v] != c.ideal_valence) corners_ok = false;
      }
    }
    if(!at_corner) corners_ok = false;
    ++corner_vertices;
  }
  check(corners_ok, name + ": boundary vertices of valence != 2 (" + std::to_string(corner_vertices) +
        ") are domain corners, with their ideal valence");

  // opposite-side counts
  bool counts = true;
  for(const auto& B : r.decomposition.blocks)
  {
    int s[4] = {0, 0, 0, 0};
    for(int k = 0; k < 4; ++k) for(const auto& sc : B.sides[k]) s[k] += r.subdivision.segments[sc.curve];
    if(s[0] != s[2] || s[1] != s[3]) counts = false;
  }
  std::size_t grid_quads = 0;
  for(const auto& G : r.mesh.blocks) grid_quads += G.n * G.m;
  check(counts && grid_quads == r.mesh.quads.size(), name + ": opposite sides of every block have equal counts");
  bool seg_ok = true;
  for(std::size_t c = 0; c < r.subdivision.segments.size(); ++c)
    if(r.subdivision.segments[c] < 1 || std::abs(r.subdivision.segments[c] - r.subdivision.targets[c]) > 0.5 * r.subdivision.targets[c] + 1.)
      seg_ok = false;
  check(seg_ok, name + ": every curve count n_c >= 1 and within 50% (+1) of L_c / h");

  // quality
  const auto& w = r.summary_winslow;
  check(w.min >= ex.winslow_min && r.winslow.invalid_after == 0,
        name + ": after Winslow every quad valid and eta_min " + num(w.min) + " >= " + num(ex.winslow_min));
  const auto& f = r.summary;
  const bool same = r.summary_tfi.min > 1. - 1e-9 && f.min > 1. - 1e-9; // a grid of rectangles cannot improve
  check(same || (f.mean > r.summary_tfi.mean && f.fraction_above_0_9 > r.summary_tfi.fraction_above_0_9 && f.min > r.summary_tfi.min),
        name + ": final mesh better than TFI alone (min " + num(f.min) + " > " + num(r.summary_tfi.min) + ", mean " +
        num(f.mean) + " > " + num(r.summary_tfi.mean) + ", eta_0.9 " + num(f.fraction_above_0_9) + " > " +
        num(r.summary_tfi.fraction_above_0_9) + ")");
  check(f.min >= ex.final_min && f.mean >= ex.final_mean && f.fraction_above_0_9 >= ex.final_09 && f.min >= w.min - 1e-12,
        name + ": final eta_min " + num(f.min) + " >= " + num(ex.final_min) + ", mean " + num(f.mean) + " >= " +
        num(ex.final_mean) + ", eta_0.9 " + num(f.fraction_above_0_9) + " >= " + num(ex.final_09) + ", min not below Winslow's");
  const std::vector<double> eta = CFQM::quad_qualities(qm);
  double diff = 0.;
  for(std::size_t q = 0; q < eta.size(); ++q) diff = std::max(diff, std::abs(eta[q] - r.quality[q]));
  check(eta.size() == r.quality.size() && diff < 1e-12, name + ": quad_qualities() on the output agrees with the result");
  return r;
}

static bool throws_invalid(const Mesh& tm, double h)
{
  Mesh qm;
  try { CFQM::quad_mesh_planar_domain(tm, qm, CFQMP::target_edge_length(h)); }
  catch(const CFQM::Invalid_input&) { return true; }
  catch(...) { return false; }
  return false;
}

// quadcheck.py on the .msh of a result: all quads, valence identity, no inversion, one component, same eta
static void quadcheck(const std::string& name, const Mesh& tm, double h)
{
#ifdef CFQM_SHARED_DIR
  const char* env = std::getenv("CFQM_SHARED_DIR");
  const std::string shared = env ? env : CFQM_SHARED_DIR;
  const std::string tool = shared + "/tools/quadcheck.py";
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if(!fs::exists(tool) || std::system((python + " -c pass > /dev/null 2>&1").c_str()) != 0)
  {
    std::cout << "  skip  quadcheck.py on " << name << " (no python3 or no " << tool << ")" << std::endl;
    return;
  }
  Mesh qm;
  const Result r = CFQM::quad_mesh_planar_domain(tm, qm, CFQMP::target_edge_length(h));
  const fs::path dir = fs::temp_directory_path() / ("cfqm_test_quad_mesh_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string msh = (dir / (name + ".msh")).string(), js = (dir / (name + ".json")).string();
  CFQM::IO::Mesh_attachments att;
  att.face_entity = r.quad_block;
  att.face_scalars.push_back({"quality", r.quality});
  CFQM::IO::write_mesh(msh, qm, att);
  const bool ran = std::system((python + " " + tool + " " + msh + " --json " + js + " > /dev/null 2>&1").c_str()) == 0;
  check(ran, "quadcheck " + name + ": ran");
  if(ran)
  {
    std::ifstream in(js);
    const nlohmann::json j = nlohmann::json::parse(in);
    std::function<const nlohmann::json*(const nlohmann::json&, const std::string&)> find =
      [&](const nlohmann::json& o, const std::string& key) -> const nlohmann::json* {
        if(!o.is_object()) return nullptr;
        if(o.contains(key)) return &o.at(key);
        for(const auto& it : o.items()) { const nlohmann::json* f = find(it.value(), key); if(f) return f; }
        return nullptr;
      };
    auto get = [&](const std::string& key) { const nlohmann::json* p = find(j, key); return p ? *p : nlohmann::json(); };
    const nlohmann::json eta = get("eta"), vi = get("valence_identity");
    check(get("all_quad") == true, "quadcheck " + name + ": all_quad");
    check(vi.is_object() && vi["holds"] == true, "quadcheck " + name + ": valence identity holds");
    check(get("inverted_faces") == 0 && get("bad_quads") == 0, "quadcheck " + name + ": 0 inverted, 0 bad quads");
    check(get("orientation_consistent") == true, "quadcheck " + name + ": orientation consistent");
    check(get("components") == 1, "quadcheck " + name + ": one component");
    const bool eta_ok = eta.is_object() && std::abs(eta["min"].get<double>() - r.summary.min) < 1e-6 &&
                        std::abs(eta["mean"].get<double>() - r.summary.mean) < 1e-6 &&
                        std::abs(eta["frac_gt_0_9"].get<double>() - r.summary.fraction_above_0_9) < 1e-9;
    check(eta_ok, "quadcheck " + name + ": its eta summary agrees with ours (" +
          (eta.is_object() ? num(eta["min"].get<double>()) + " / " + num(eta["mean"].get<double>()) + " / " +
                             num(eta["frac_gt_0_9"].get<double>()) : std::string("missing")) + ")");
    const nlohmann::json irr = get("interior_irregular");
    check(irr.is_number() && irr.get<std::size_t>() == r.irregular_interior_vertices,
          "quadcheck " + name + ": interior irregular vertices " + (irr.is_number() ? irr.dump() : "?") + " = ours");
  }
  fs::remove_all(dir);
#else
  (void)name; (void)tm; (void)h;
#endif
}

int main()
{
  std::cout << std::boolalpha;
  const auto t_start = std::chrono::steady_clock::now();

  const Mesh square = make_mesh({ rectangle(0, 0, 1, 1) }, 0.07);
  run("square", square, 0.1);

  const Mesh lshape = make_mesh({ { Point_2(0, 0), Point_2(2, 0), Point_2(2, 1), Point_2(1, 1), Point_2(1, 2), Point_2(0, 2) } }, 0.12);
  run("L-shape", lshape, 0.1);

  const Mesh disk = make_mesh({ circle(0, 0, 1, 1, 160) }, 0.08);
  Expect disk_ex;
  disk_ex.final_min = 0.6;
  const Result d1 = run("disk", disk, 0.06, disk_ex);

  for(double e : { 0.71, 0.95 })
  {
    const double b = std::sqrt(1. - e * e);
    const double ht = 0.08 * (e > 0.9 ? 0.6 : 1.);
    const Mesh ell = make_mesh({ circle(0, 0, 1, b, 160) }, ht);
    run("ellipse e=" + num(e, 2), ell, e > 0.9 ? 0.03 : 0.05);
  }

  const Mesh sqh = make_mesh({ rectangle(0, 0, 1, 1), circle(0.5, 0.5, 0.2, 0.2, 48, true) }, 0.05);
  run("square with hole", sqh, 0.04);

  const Mesh plate = make_mesh({ rectangle(0, 0, 4, 2), circle(0.80, 0.70, 0.30, 0.30, 40, true), circle(1.90, 1.25, 0.40, 0.40, 48, true),
                                 circle(2.95, 0.60, 0.25, 0.25, 36, true), circle(3.30, 1.40, 0.30, 0.30, 40, true) }, 0.1);
  run("plate4holes", plate, 0.05);

  // rotated and translated copy of the disk: same numbers of quads and blocks, similar quality
  {
    const Result d2 = run("disk rotated", rotated(disk, 0.7, 3., -1.), 0.06, disk_ex);
    check(d2.mesh.quads.size() == d1.mesh.quads.size() && d2.decomposition.blocks.size() == d1.decomposition.blocks.size(),
          "disk rotated: same numbers of quads (" + std::to_string(d2.mesh.quads.size()) + ") and blocks as the disk");
    check(std::abs(d2.summary.mean - d1.summary.mean) < 0.01, "disk rotated: mean quality within 0.01 of the disk's");
  }

  // determinism
  {
    Mesh q1, q2;
    const Result a = CFQM::quad_mesh_planar_domain(lshape, q1, CFQMP::target_edge_length(0.1));
    const Result b = CFQM::quad_mesh_planar_domain(lshape, q2, CFQMP::target_edge_length(0.1));
    check(a.mesh.points == b.mesh.points && a.mesh.quads == b.mesh.quads && a.quality == b.quality,
          "deterministic: two runs give identical meshes");
  }

  // stage functions one by one: TFI alone (no smoothing) keeps the block grids
  {
    Mesh qm;
    const Result r = CFQM::quad_mesh_planar_domain(square, qm, CFQMP::target_edge_length(0.1).smoothing_iterations(0).finishing_sweeps(0));
    check(r.quality == r.quality_tfi && r.winslow.iterations == 0, "smoothing_iterations(0), finishing_sweeps(0): the TFI mesh is returned");
    check(r.summary.min > 0.999 && r.mesh.quads.size() == 100, "square: TFI gives the 10 x 10 grid of squares");
  }

  // bad requests
  check(throws_invalid(square, 0.), "h = 0: Invalid_input");
  check(throws_invalid(square, -0.1), "h < 0: Invalid_input");
  check(throws_invalid(square, std::numeric_limits<double>::quiet_NaN()), "h = NaN: Invalid_input");
  check(throws_invalid(square, 10.), "h larger than the domain: Invalid_input");
  {
    bool ok = false;
    try { CFQM::compute_subdivision(d1.decomposition, -1.); } catch(const CFQM::Invalid_input&) { ok = true; }
    check(ok, "compute_subdivision with h < 0: Invalid_input");
  }

  quadcheck("disk", disk, 0.06);
  quadcheck("plate4holes", plate, 0.05);

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "total time " << secs << " s" << std::endl;
  if(failures) std::cout << failures << " check(s) FAILED" << std::endl;
  else std::cout << "all checks passed" << std::endl;
  assert(failures == 0);
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
