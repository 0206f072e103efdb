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
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/surface_block_meshing.h>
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
#include <map>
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
#include "test_surface_fixtures.h"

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

// The final mesh (Winslow, then the corner-angle smoothing and polish) must be well above the paper's Table 1 floor
// (eta_min 0.47, mean 0.93, eta_0.9 80 %): eta_min 0.6, mean 0.96, eta_0.9 93 % by default (the domains below reach
// 0.67-1 / 0.97-1 / 96-100 %; a valence-3 vertex caps eta at 2/3). Winslow alone is only asserted valid with
// eta_min >= 0.47: on these block decompositions its mean and eta_0.9 stay below the paper's (the numbers are printed).
struct Expect
{
  double winslow_min = 0.47;
  double final_min = 0.6, final_mean = 0.96, final_09 = 0.93;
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
            << r.winslow.invalid_after << "; corner-angle smoothing " << r.angle_smoothing.iterations << " steps ("
            << r.angle_smoothing.rejected << " rejected), then eta " << num(r.summary_angle_smoothing.min) << " / "
            << num(r.summary_angle_smoothing.mean) << " / " << num(r.summary_angle_smoothing.fraction_above_0_9)
            << "; polish " << r.finishing.sweeps << " sweeps, " << r.finishing.moves << " moves\n"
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
      const Point_3& p = (r.refined_mesh ? *r.refined_mesh : tm).point(c.vertex);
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
  // the solver alone (no lower bounds): counts close to L_c / h
  const CFQM::Subdivision plain = CFQM::compute_subdivision(r.decomposition, r.target_edge_length);
  bool seg_ok = true;
  for(std::size_t c = 0; c < plain.segments.size(); ++c)
    if(plain.segments[c] < 1 || std::abs(plain.segments[c] - plain.targets[c]) > 0.5 * plain.targets[c] + 1.)
      seg_ok = false;
  check(seg_ok, name + ": without boundary bounds, every curve count n_c >= 1 and within 50% (+1) of L_c / h");
  bool wrong_size_rejected = false;
  try { CFQM::compute_subdivision(r.decomposition, r.target_edge_length, std::vector<int>(plain.segments.size() + 1, 1)); }
  catch(const CFQM::Invalid_input&) { wrong_size_rejected = true; }
  check(wrong_size_rejected, name + ": lower bounds of the wrong size are an Invalid_input");
  // the pipeline's counts: at least the boundary bounds, and the straight boundary edges of the TFI mesh (equal
  // arc-length steps) cut slivers of at most 4e-4 of the area off the domain, each edge within h/20 of the boundary
  bool bound_ok = r.subdivision.minimum_segments.size() == r.subdivision.segments.size();
  double sliver = 0., deviation = 0.;
  for(std::size_t c = 0; bound_ok && c < r.subdivision.segments.size(); ++c)
  {
    if(r.subdivision.segments[c] < r.subdivision.minimum_segments[c]) bound_ok = false;
    if(r.decomposition.curves[c].boundary_loop < 0) continue;
    const auto e = CFQM::internal::subdivision::chord_error(r.decomposition.curves[c].points, r.subdivision.segments[c]);
    sliver += e.area;
    deviation = std::max(deviation, e.deviation);
  }
  check(bound_ok, name + ": boundary counts meet their bounds (" + std::to_string(r.subdivision.curves_refined) + " curves refined)");
  // the budget is met at the bounds themselves; the opposite-side equations may give some curves more segments,
  // which on a polyline changes the sliver area a little either way (it is not monotone in n): 25 % margin
  check(sliver <= 5e-4 * r.decomposition.area && deviation <= r.target_edge_length / 20.,
        name + ": TFI boundary slivers " + num(sliver / r.decomposition.area) + " of the area (budget 4e-4), edges within " +
        num(deviation / r.target_edge_length) + " h of the boundary");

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

// The shortcuts of the smoothers must not change what they compute. Winslow: the Picard systems after the first
// are solved by BiCGSTAB preconditioned by the first LU. On a perturbed 16 x 16 grid of a quarter annulus (a
// fixed point that is not the TFI grid) it must reach the same mesh as plain Picard iterations with a direct
// solve each (winslow_smoothing() called for one iteration at a time factorises every time).
// optimize_corner_angles(): the second sweep only revisits the vertices around a move; without sliding vertices
// that is exact, so 2 sweeps must give the same points, bit for bit, as 1 sweep twice (every vertex revisited).
static void check_smoothing_shortcuts()
{
  const int N = 16;
  const double h = 1. / N;
  CFQM::Planar_quad_mesh m;
  for(int j = 0; j <= N; ++j)
    for(int i = 0; i <= N; ++i)
    {
      const bool inside = i > 0 && i < N && j > 0 && j < N;
      const double u = i * h + (inside ? 0.3 * h * std::sin(12.9898 * i + 78.233 * j) : 0.);
      const double v = j * h + (inside ? 0.3 * h * std::cos(4.1414 * i + 17.17 * j) : 0.);
      const double r = 1. + v, t = 0.5 * CGAL_PI * u;
      m.points.push_back({{r * std::cos(t), r * std::sin(t)}});
    }
  for(int j = 0; j < N; ++j)
    for(int i = 0; i < N; ++i)
    {
      const std::size_t a = std::size_t(j * (N + 1) + i);
      m.quads.push_back({{a, a + N + 1, a + N + 2, a + 1}}); // counterclockwise: (u, v) -> polar reverses the orientation
    }
  const CFQM::Planar_quad_mesh perturbed = m;
  const CFQM::Winslow_result w = CFQM::winslow_smoothing(m, CFQM::parameters::smoothing_iterations(60).smoothing_tolerance(1e-8));
  CFQM::Planar_quad_mesh plain = perturbed;
  int plain_iterations = 0;
  for(; plain_iterations < 60; ++plain_iterations)
    if(CFQM::winslow_smoothing(plain, CFQM::parameters::smoothing_iterations(1).smoothing_tolerance(1e-8)).converged) break;
  double off = 0.;
  for(std::size_t k = 0; k < m.points.size(); ++k)
    off = std::max(off, std::hypot(m.points[k][0] - plain.points[k][0], m.points[k][1] - plain.points[k][1]));
  std::cout << "== smoothing shortcuts: Winslow " << w.iterations << " iterations, " << w.factorizations
            << " factorisation(s), " << w.krylov_iterations << " BiCGSTAB iterations; plain Picard " << plain_iterations
            << " iterations; largest difference " << num(off / h) << " h" << std::endl;
  check(w.converged && w.invalid_after == 0 && w.iterations >= 3 && w.factorizations < w.iterations && w.krylov_iterations > 0,
        "Winslow on a perturbed annulus grid: converged, valid, the first LU reused as preconditioner");
  check(off <= 1e-6 * h, "Winslow on a perturbed annulus grid: same mesh as plain Picard iterations (" + num(off / h) + " h apart)");

  CFQM::Planar_quad_mesh a = perturbed, b = perturbed;
  const CFQM::Angle_optimization_result ra = CFQM::optimize_corner_angles(a, 2);
  CFQM::Angle_optimization_result rb = CFQM::optimize_corner_angles(b, 1);
  const CFQM::Angle_optimization_result rb2 = CFQM::optimize_corner_angles(b, 1);
  rb.moves += rb2.moves;
  check(ra.moves > 0 && ra.moves == rb.moves && a.points == b.points,
        "optimize_corner_angles: 2 sweeps (the second around the moves only) = 1 sweep twice, bit for bit (" +
        std::to_string(ra.moves) + " / " + std::to_string(rb.moves) + " moves)");
}

// smooth_corner_angles() alone on a perturbed 8 x 8 grid of the unit square: interior vertices moved by up to 0.3 h,
// boundary vertices slid along their side by up to 0.3 h. The optimum of its energy is the uniform grid; it must
// come back close to right angles, keep every quad valid, the corners where they are and every boundary vertex on
// the square, and not touch the connectivity.
static void check_smooth_corner_angles()
{
  const int N = 8;
  const double h = 1. / N;
  CFQM::Planar_quad_mesh m;
  for(int j = 0; j <= N; ++j)
    for(int i = 0; i <= N; ++i)
    {
      double x = i * h, y = j * h;
      const double dx = 0.3 * h * std::sin(12.9898 * i + 78.233 * j), dy = 0.3 * h * std::cos(4.1414 * i + 17.17 * j);
      const bool bx = i == 0 || i == N, by = j == 0 || j == N;
      if(!bx) x += dx; // interior, or sliding along a horizontal side
      if(!by) y += dy; // interior, or sliding along a vertical side
      m.points.push_back({{x, y}});
    }
  for(int j = 0; j < N; ++j)
    for(int i = 0; i < N; ++i)
    {
      const std::size_t a = std::size_t(j * (N + 1) + i);
      m.quads.push_back({{a, a + 1, a + N + 2, a + N + 1}});
    }
  const auto quads = m.quads;
  auto eta_min = [&]() {
    double e = 1.;
    for(const auto& q : m.quads) e = std::min(e, CFQM::quad_quality({{m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]}}));
    return e;
  };
  const double before = eta_min();
  const std::vector<std::array<double, 2> > corners = {{{0., 0.}}, {{1., 0.}}, {{1., 1.}}, {{0., 1.}}};
  const CFQM::Angle_smoothing_result r = CFQM::smooth_corner_angles(m, 25, {corners}, corners);
  const double after = eta_min();
  double off = 0.;
  for(std::size_t v = 0; v < m.points.size(); ++v)
  {
    if(!m.fixed[v]) continue;
    const double x = m.points[v][0], y = m.points[v][1];
    off = std::max(off, std::min(std::min(std::abs(x), std::abs(1. - x)), std::min(std::abs(y), std::abs(1. - y))));
    off = std::max(off, std::max(std::max(-x, x - 1.), std::max(-y, y - 1.)));
  }
  bool corners_kept = true;
  for(const auto& c : corners)
  {
    bool found = false;
    for(const auto& p : m.points) if(p == c) found = true;
    corners_kept = corners_kept && found;
  }
  std::cout << "== smooth_corner_angles on a perturbed grid: eta_min " << num(before) << " -> " << num(after) << ", "
            << r.iterations << " steps, " << r.rejected << " rejected, E " << num(r.energy_before) << " -> "
            << num(r.energy_after, 3) << ", " << r.free_vertices << " free, " << r.sliding_vertices << " sliding" << std::endl;
  check(before < 0.8 && after > 0.99 && r.energy_after < 1e-3 * r.energy_before,
        "smooth_corner_angles: perturbed grid back to right angles (eta_min " + num(after) + ")");
  check(r.free_vertices == std::size_t((N - 1) * (N - 1)) && r.sliding_vertices == std::size_t(4 * (N - 1)),
        "smooth_corner_angles: interior vertices free, boundary vertices but the 4 corners sliding");
  check(off < 1e-12 && corners_kept, "smooth_corner_angles: boundary vertices on the square (" + num(off) + "), corners kept");
  check(m.quads == quads, "smooth_corner_angles: connectivity unchanged");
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

// ---------------------------------------------------------------------------------------------------------------
// Surfaces: mesh_surface_blocks() on decompositions filled from marked edges (test_surface_fixtures.h)

typedef CFQM::Block_decomposition<Mesh> Decomposition;

struct Surface_expect
{
  std::size_t quads = 0;              // 0: not checked
  std::size_t valence3 = 0, valence5 = 0; // interior irregular vertices expected (and no other)
  double eta_min = 0.3, eta_mean = 0.9;
  bool first_map_one_to_one = true;   // every block's first mean-value map is one-to-one (fixtures)
  // sharp edges: adjacent quads across a feature may have normals 90 degrees or more apart, so a fold is a quad
  // whose normal points against the input triangle nearest to its centroid instead
  bool sharp_edges = false;
};

// writes the quads to a .msh, runs quadcheck.py on it and checks what it says; skips without /work/shared
static void surface_quadcheck(const std::string& name, const Mesh& qm, const CFQM::Surface_block_meshing_result& r,
                              const CFQM::Quality_summary& q, bool sharp_edges = false)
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
  const fs::path dir = fs::temp_directory_path() / ("cfqm_test_surface_quads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string base = name;
  for(char& c : base) if(c == ' ') c = '_';
  const std::string msh = (dir / (base + ".msh")).string(), js = (dir / (base + ".json")).string();
  CFQM::IO::Mesh_attachments att;
  att.face_entity = r.mesh.quad_block;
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
    // quadcheck's normal flips are edges whose two quads' normals have a negative dot product: across a 90-degree
    // sharp edge that is rounding noise, so there our own fold test (check_surface_quads) replaces it
    if(sharp_edges)
    {
      check(get("bad_quads") == 0, "quadcheck " + name + ": 0 bad quads");
      std::cout << "         quadcheck " << name << ": normal flips " << get("normal_flips").dump() << " (across 90-degree edges)" << std::endl;
    }
    else check(get("bad_quads") == 0 && get("normal_flips") == 0, "quadcheck " + name + ": 0 bad quads, 0 normal flips");
    check(get("orientation_consistent") == true, "quadcheck " + name + ": orientation consistent");
    check(get("components") == 1, "quadcheck " + name + ": one component");
    const bool eta_ok = eta.is_object() && std::abs(eta["min"].get<double>() - q.min) < 1e-6 &&
                        std::abs(eta["mean"].get<double>() - q.mean) < 1e-6 &&
                        std::abs(eta["frac_gt_0_9"].get<double>() - q.fraction_above_0_9) < 1e-9;
    check(eta_ok, "quadcheck " + name + ": its eta agrees with quad_quality_3 (" +
          (eta.is_object() ? num(eta["min"].get<double>()) + " / " + num(eta["mean"].get<double>()) + " / " +
                             num(eta["frac_gt_0_9"].get<double>()) : std::string("missing")) + ")");
    const nlohmann::json irr = get("interior_irregular");
    std::cout << "         quadcheck " << name << ": interior irregular " << (irr.is_number() ? irr.dump() : "?") << std::endl;
  }
  fs::remove_all(dir);
#else
  (void)name; (void)qm; (void)r; (void)q; (void)sharp_edges;
#endif
}

// the checks of a surface quad mesh `r` of `tm` (h: the target size)
static void check_surface_quads(const std::string& name, const Mesh& tm, const CFQM::Surface_block_meshing_result& r,
                                std::size_t blocks, double h, const Surface_expect& ex)
{
  const CFQM::Surface_quad_mesh& m = r.mesh;
  Mesh qm;
  bool manifold = true;
  try { CFQM::copy_to_quad_mesh(m, qm); } catch(const std::runtime_error&) { manifold = false; }
  check(manifold && qm.is_valid(false), name + ": " + std::to_string(m.quads.size()) + " quads form a valid manifold mesh");
  if(ex.quads) check(m.quads.size() == ex.quads, name + ": " + std::to_string(ex.quads) + " quads expected");
  // charts
  std::size_t mvc = 0;
  for(const auto& c : r.charts) if(c.method == "mean_value" && c.mvc_bad_triangles == 0) ++mvc;
  if(ex.first_map_one_to_one) check(mvc == blocks, name + ": every block's mean-value map is one-to-one");
  else
    std::cout << "         " << name << ": " << blocks << " blocks, " << r.blocks_refined << " refined at chords, "
              << r.blocks_barycentric << " with the Tutte map" << std::endl;
  // conforming and consistently oriented: every directed edge once, an undirected edge at most twice, boundary
  // edges exactly on the input border
  std::map<std::pair<std::size_t, std::size_t>, int> directed;
  for(const auto& q : m.quads) for(int k = 0; k < 4; ++k) ++directed[std::make_pair(q[k], q[(k + 1) % 4])];
  bool oriented = true;
  std::size_t border_edges = 0;
  for(const auto& e : directed)
  {
    if(e.second != 1) oriented = false;
    if(!directed.count(std::make_pair(e.first.second, e.first.first))) ++border_edges;
  }
  check(oriented, name + ": conforming, consistently oriented (each directed edge used once)");
  check((border_edges == 0) == (CGAL::is_closed(tm)), name + ": " + std::to_string(border_edges) + " border edges, " +
        (CGAL::is_closed(tm) ? "closed input" : "open input"));
  // no folded quad: Newell normals of adjacent quads never opposed
  std::vector<std::array<double, 3> > nrm;
  for(const auto& q : m.quads)
  {
    std::array<double, 3> n = {{0., 0., 0.}};
    for(int k = 0; k < 4; ++k)
    {
      const auto& a = m.points[q[k]];
      const auto& b = m.points[q[(k + 1) % 4]];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]); n[1] += (a[2] - b[2]) * (a[0] + b[0]); n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    nrm.push_back(n);
  }
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> edge_quad;
  std::size_t opposed = 0;
  for(std::size_t qi = 0; qi < m.quads.size(); ++qi)
    for(int k = 0; k < 4; ++k)
    {
      const auto key = std::make_pair(m.quads[qi][(k + 1) % 4], m.quads[qi][k]);
      auto it = edge_quad.find(key);
      if(it != edge_quad.end())
      {
        const auto& a = nrm[qi]; const auto& b = nrm[it->second];
        if(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] <= 0.) ++opposed;
      }
      edge_quad[std::make_pair(m.quads[qi][k], m.quads[qi][(k + 1) % 4])] = qi;
    }
  if(!ex.sharp_edges) check(opposed == 0, name + ": no two adjacent quads with opposed normals");
  else
  {
    typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
    typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive> > Tree;
    Tree tree(faces(tm).first, faces(tm).second, tm);
    std::size_t against = 0;
    for(std::size_t qi = 0; qi < m.quads.size(); ++qi)
    {
      double c[3] = {0., 0., 0.};
      for(int k = 0; k < 4; ++k) for(int d = 0; d < 3; ++d) c[d] += 0.25 * m.points[m.quads[qi][k]][d];
      const auto f = tree.closest_point_and_primitive(Point_3(c[0], c[1], c[2])).second;
      const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, tm);
      if(n.x() * nrm[qi][0] + n.y() * nrm[qi][1] + n.z() * nrm[qi][2] <= 0.) ++against;
    }
    check(against == 0, name + ": every quad's normal agrees with the input's (" + std::to_string(against) + " folded)");
  }
  // every node on the input surface (within h/10)
  {
    typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
    typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive> > Tree;
    Tree tree(faces(tm).first, faces(tm).second, tm);
    double worst = 0.;
    for(const auto& p : m.points) worst = std::max(worst, std::sqrt(tree.squared_distance(Point_3(p[0], p[1], p[2]))));
    check(worst <= h / 10., name + ": every node within h/10 of the input (max distance " + num(worst) + ")");
  }
  // Euler characteristic
  const long chi_in = long(tm.number_of_vertices()) - long(tm.number_of_edges()) + long(tm.number_of_faces());
  const long chi_q = long(qm.number_of_vertices()) - long(qm.number_of_edges()) + long(qm.number_of_faces());
  check(chi_q == chi_in, name + ": Euler characteristic " + std::to_string(chi_q) + " = input's " + std::to_string(chi_in));
  // interior irregular vertices are exactly the expected ones, and at graph nodes
  const std::vector<int> val = m.valences();
  std::size_t v3 = 0, v5 = 0, other = 0, off_node = 0;
  for(std::size_t v = 0; v < val.size(); ++v)
  {
    if(m.fixed[v] || val[v] == 4) continue;
    if(val[v] == 3) ++v3; else if(val[v] == 5) ++v5; else ++other;
    if(m.vertex_node[v] < 0) ++off_node;
  }
  check(v3 == ex.valence3 && v5 == ex.valence5 && other == 0 && off_node == 0,
        name + ": interior irregular vertices " + std::to_string(v3) + " of valence 3, " + std::to_string(v5) + " of valence 5, " +
        std::to_string(other) + " other, all at graph nodes (expected " + std::to_string(ex.valence3) + ", " + std::to_string(ex.valence5) + ")");
  // quality (3D)
  const CFQM::Quality_summary qt = CFQM::summarize_quality(r.quality_tfi), q = CFQM::summarize_quality(r.quality);
  const CFQM::Quality_summary qw = CFQM::summarize_quality(r.quality_winslow_parameter);
  std::cout << "         eta TFI min " << num(qt.min) << " mean " << num(qt.mean) << " >0.9 " << num(qt.fraction_above_0_9)
            << " | Winslow (uv) min " << num(qw.min) << " mean " << num(qw.mean) << " >0.9 " << num(qw.fraction_above_0_9)
            << " | final min " << num(q.min) << " mean " << num(q.mean) << " >0.9 " << num(q.fraction_above_0_9)
            << " | Winslow iterations uv " << r.winslow_iterations << ", surface " << r.surface_winslow_iterations
            << " | seconds: charts " << num(r.time_parameterization, 2) << ", TFI " << num(r.time_meshing, 2)
            << ", smoothing " << num(r.time_smoothing, 2) << ", mapping " << num(r.time_mapping, 2) << std::endl;
  check(q.min >= ex.eta_min && q.mean >= ex.eta_mean,
        name + ": eta_min " + num(q.min) + " >= " + num(ex.eta_min) + ", eta_mean " + num(q.mean) + " >= " + num(ex.eta_mean));
  // the corner-angle finishing only accepts moves that keep the smallest eta of the quads around the vertex
  const CFQM::Quality_summary qs = CFQM::summarize_quality(r.quality_surface_winslow);
  std::cout << "         eta before the finishing min " << num(qs.min) << " mean " << num(qs.mean) << " >0.9 "
            << num(qs.fraction_above_0_9) << " | " << r.finishing_moves << " moves, " << num(r.time_finishing, 2) << " s" << std::endl;
  check(q.min >= qs.min - 1e-12, name + ": the finishing does not lower eta_min (" + num(qs.min) + " -> " + num(q.min) + ")");
  check(CFQM::quad_qualities_3(m) == r.quality, name + ": quality is quad_quality_3 of the final quads");
  surface_quadcheck(name, qm, r, q, ex.sharp_edges);
}

static CFQM::Surface_block_meshing_result surface_run(const std::string& name, const Mesh& tm, const std::vector<char>& marked,
                                                      double h, const Surface_expect& ex)
{
  std::cout << name << " (surface blocks)" << std::endl;
  const Decomposition bd = cfqm_test::decomposition_from_marked_edges(tm, marked);
  check(bd.valid, name + ": the fixture decomposition is valid (" + std::to_string(bd.blocks.size()) + " four-sided blocks)");
  const CFQM::Surface_block_meshing_result r = CFQM::mesh_surface_blocks(bd, CFQM::compute_subdivision(bd, h));
  check_surface_quads(name, tm, r, bd.blocks.size(), h, ex);
  return r;
}

// the whole pipeline, quad_mesh_surface(), on bench surfaces (copies in data/bench/surfaces; the team folder when
// the copy is absent): valid blocks, and all the checks of check_surface_quads(), the irregular vertices being
// the interior singularities (valence 3 for +1/4, 5 for -1/4); the cylinder has no singularity, its blocks come
// from the cut rule of build_block_decomposition() (field lines across its annulus)
static void surface_pipeline_tests()
{
  fs::path bench = "data/bench/surfaces";
#ifdef CFQM_SHARED_DIR
  if(!fs::is_directory(bench)) bench = fs::path(CFQM_SHARED_DIR) / "data" / "bench" / "surfaces";
#endif
  for(const std::string name : {"hemisphere", "sphere", "torus", "cylinder"})
  {
    const fs::path f = bench / name / "small.off";
    if(!fs::exists(f)) { std::cout << "  skip  " << f << " (absent)" << std::endl; continue; }
    std::cout << "bench " << name << " (quad_mesh_surface)" << std::endl;
    Mesh tm, qm;
    check(CGAL::IO::read_polygon_mesh(f.string(), tm) && !tm.is_empty(), "bench " + name + ": read");
    CFQM::Surface_quad_mesh_result<Mesh> r;
    bool ok = true;
    try { r = CFQM::quad_mesh_surface(tm, qm); }
    catch(const std::exception& e) { ok = false; std::cout << "         " << e.what() << std::endl; }
    check(ok && r.decomposition.valid, "bench " + name + ": meshed (" + std::to_string(r.decomposition.blocks.size()) + " valid blocks)");
    if(!ok) continue;
    Surface_expect ex;
    ex.first_map_one_to_one = false; // the re-triangulation along separatrices can leave chords: refined
    for(const auto& sg : r.singularities)
      if(!sg.on_boundary) { if(sg.index() > 0) ++ex.valence3; else ++ex.valence5; }
    check(r.irregular_interior_vertices == r.interior_singularities && r.irregular_boundary_vertices == 0,
          "bench " + name + ": " + std::to_string(r.irregular_interior_vertices) + " irregular interior vertices = the interior singularities, none on the boundary");
    check(qm.number_of_faces() == r.blocks.mesh.quads.size(), "bench " + name + ": out has the quads of the result");
    check_surface_quads("bench " + name, tm, r.blocks, r.decomposition.blocks.size(), r.target_edge_length, ex);
  }
}

// quad_mesh_surface() with the turn scan (named parameter turn_scan, K = 12) on the bench sphere, a closed surface
// without sharp edges whose field's global orientation is free: the scan applies, the mesh is of the chosen turn's
// decomposition (the scan's own, not built again: the same block count as the scan's entry), is valid and conforming
// with the singularities as its only irregular vertices (check_surface_quads()), has no more blocks than the run
// without the scan, and two runs give the same mesh bit for bit. Then the rescue scan (turn_scan_rescue) on eight.off.
static void surface_turn_scan_test()
{
  fs::path bench = "data/bench/surfaces";
#ifdef CFQM_SHARED_DIR
  if(!fs::is_directory(bench)) bench = fs::path(CFQM_SHARED_DIR) / "data" / "bench" / "surfaces";
#endif
  const fs::path f = bench / "sphere" / "small.off";
  if(!fs::exists(f)) { std::cout << "  skip  " << f << " (absent)" << std::endl; return; }
  std::cout << "bench sphere (quad_mesh_surface, turn scan K = 12)" << std::endl;
  Mesh tm;
  check(CGAL::IO::read_polygon_mesh(f.string(), tm) && !tm.is_empty(), "turn scan, sphere: read");
  Mesh q0, q1, q2;
  CFQM::Surface_quad_mesh_result<Mesh> r0, r1, r2;
  bool ok = true;
  try
  {
    r0 = CFQM::quad_mesh_surface(tm, q0, CFQMP::turn_scan(0));
    r1 = CFQM::quad_mesh_surface(tm, q1, CFQMP::turn_scan(12));
    r2 = CFQM::quad_mesh_surface(tm, q2, CFQMP::turn_scan(12));
  }
  catch(const std::exception& e) { ok = false; std::cout << "         " << e.what() << std::endl; }
  check(ok, "turn scan, sphere: meshed with and without the scan");
  if(!ok) return;
  const auto& ts = r1.turn_scan;
  std::cout << "  without the scan " << r0.decomposition.blocks.size() << " blocks, " << q0.number_of_faces()
            << " quads; kept turn " << ts.degrees << " degrees: " << r1.decomposition.blocks.size() << " blocks, "
            << q1.number_of_faces() << " quads, eta min " << r1.summary.min << " mean " << r1.summary.mean << std::endl;
  check(!r0.turn_scan.applicable && ts.applicable && ts.turns == 12 && ts.entries.size() == 12 && ts.valid,
        "turn scan, sphere: off with turn_scan(0), applicable with 12 turns, the kept one valid");
  check(r1.decomposition.valid && r1.decomposition.blocks.size() == ts.entries[ts.chosen].blocks && r1.turn_scan_fallbacks == 0,
        "turn scan, sphere: the mesh is of the chosen turn's decomposition (" + std::to_string(r1.decomposition.blocks.size()) + " blocks)");
  check(r1.decomposition.blocks.size() <= r0.decomposition.blocks.size(),
        "turn scan, sphere: no more blocks than without the scan (" + std::to_string(r1.decomposition.blocks.size()) +
        " <= " + std::to_string(r0.decomposition.blocks.size()) + ")");
  check(ts.entries[0].blocks == r0.decomposition.blocks.size(), "turn scan, sphere: turn 0 is the unscanned decomposition");
  check(r1.irregular_interior_vertices == r1.interior_singularities && r1.irregular_boundary_vertices == 0,
        "turn scan, sphere: " + std::to_string(r1.irregular_interior_vertices) + " irregular vertices = the singularities");
  Surface_expect ex;
  ex.first_map_one_to_one = false;
  for(const auto& sg : r1.singularities)
    if(!sg.on_boundary) { if(sg.index() > 0) ++ex.valence3; else ++ex.valence5; }
  check_surface_quads("turn scan, sphere", tm, r1.blocks, r1.decomposition.blocks.size(), r1.target_edge_length, ex);
  check(r1.blocks.mesh.points == r2.blocks.mesh.points && r1.blocks.mesh.quads == r2.blocks.mesh.quads &&
        ts.chosen == r2.turn_scan.chosen, "turn scan, sphere: two runs give the same mesh bit for bit");
  check(!r0.turn_scan_rescue && r0.turn_scan.turns == 0, "turn scan, sphere: no rescue scan when the solved field meshes");

#ifdef CFQM_SHARED_DIR
  // the rescue (turn_scan_rescue, default 6): eight.off's solved field decomposes validly but its cut limit cycles
  // force chords to 0 segments, so it cannot be meshed unturned; the default run scans and meshes another turn
  const fs::path eight = fs::path(CFQM_SHARED_DIR) / "data" / "public" / "surfaces" / "geometry-processing-package" / "eight.off";
  Mesh em, eq;
  if(!fs::exists(eight) || !CGAL::IO::read_polygon_mesh(eight.string(), em) || em.is_empty())
  { std::cout << "  skip  eight.off (no team data folder)" << std::endl; return; }
  std::cout << "eight.off (quad_mesh_surface, rescue turn scan)" << std::endl;
  CFQM::Surface_quad_mesh_result<Mesh> re;
  bool eok = true;
  try { re = CFQM::quad_mesh_surface(em, eq); }
  catch(const std::exception& e) { eok = false; std::cout << "         " << e.what() << std::endl; }
  check(eok && re.turn_scan_rescue && re.turn_scan.applicable && re.turn_scan.chosen != 0 && re.decomposition.valid,
        "turn scan, eight.off: meshed by the rescue scan (turn " + std::to_string(re.turn_scan.degrees) + " degrees, " +
        std::to_string(re.decomposition.blocks.size()) + " blocks)");
  if(!eok) return;
  check(re.irregular_interior_vertices == re.interior_singularities, "turn scan, eight.off: " +
        std::to_string(re.irregular_interior_vertices) + " irregular vertices = the singularities");
  bool threw = false;
  try { Mesh q; CFQM::quad_mesh_surface(em, q, CFQMP::turn_scan_rescue(0)); }
  catch(const std::exception&) { threw = true; }
  check(threw, "turn scan, eight.off: without the rescue, the solved field's error");
#endif
}

// Polyhedra with sharp edges (quad_mesh_surface() with the default sharp_edge_angle, 60 degrees): their edges
// (dihedral angle 90 degrees) align the field, stop the separatrices and bound the blocks. The cube: the 6 faces,
// no separatrix, its 8 corners the only irregular vertices (valence 3). The L-shaped prism: the two concave
// corners (270 degrees on the top and bottom faces) each start 2 separatrices splitting the L into 3 squares,
// so 3 + 3 + 6 side blocks; its 10 convex corners have valence 3, the 2 concave ones valence 5. On both, every
// quad lies in one axis-aligned plane: quad edges follow the sharp edges.
static void sharp_feature_run(const std::string& name, const Mesh& tm, std::size_t blocks, std::size_t curves,
                              std::size_t separatrices, std::size_t valence3, std::size_t valence5)
{
  std::cout << name << " (quad_mesh_surface, sharp edges)" << std::endl;
  Mesh qm;
  CFQM::Surface_quad_mesh_result<Mesh> r;
  bool ok = true;
  try { r = CFQM::quad_mesh_surface(tm, qm); }
  catch(const std::exception& e) { ok = false; std::cout << "         " << e.what() << std::endl; }
  check(ok && r.decomposition.valid && r.decomposition.blocks.size() == blocks,
        name + ": " + std::to_string(blocks) + " valid blocks (" + std::to_string(r.decomposition.blocks.size()) + ")");
  if(!ok) return;
  std::size_t feature_curves = 0;
  for(const auto& c : r.decomposition.curves) if(c.sharp_feature) ++feature_curves;
  check(feature_curves == curves && r.separatrices.kept == separatrices,
        name + ": " + std::to_string(curves) + " curves along sharp edges (" + std::to_string(feature_curves) + "), " +
        std::to_string(separatrices) + " separatrices (" + std::to_string(r.separatrices.kept) + ")");
  check(r.irregular_interior_vertices == valence3 + valence5 && r.interior_singularities == valence3 + valence5,
        name + ": " + std::to_string(r.irregular_interior_vertices) + " irregular vertices, the " +
        std::to_string(r.interior_singularities) + " corner singularities");
  std::size_t straddling = 0;
  for(const auto& q : r.blocks.mesh.quads)
  {
    bool planar = false;
    for(int d = 0; d < 3; ++d)
    {
      bool same = true;
      for(int k = 1; k < 4; ++k) same = same && std::abs(r.blocks.mesh.points[q[k]][d] - r.blocks.mesh.points[q[0]][d]) < 1e-9;
      planar = planar || same;
    }
    if(!planar) ++straddling;
  }
  check(straddling == 0, name + ": every quad in one face plane (" + std::to_string(straddling) + " straddle a sharp edge)");
  Surface_expect ex;
  ex.valence3 = valence3;
  ex.valence5 = valence5;
  ex.eta_min = 0.99; // flat rectangles of integer sizes: structured grids
  ex.sharp_edges = true;
  ex.first_map_one_to_one = false; // separatrices ending on a feature leave chords: such blocks are refined
  check_surface_quads(name, tm, r.blocks, r.decomposition.blocks.size(), r.target_edge_length, ex);
}

static void sharp_feature_tests()
{
  std::vector<char> unused;
  // grid sizes that are powers of two: exact coordinates, so quadcheck's normal flips (a negative dot product of
  // adjacent normals) are not rounding errors across the 90-degree edges
  sharp_feature_run("cube", cfqm_test::cube_sphere<Mesh>(16, unused, false), 6, 12, 0, 8, 0);
  // 18 sharp edges; the 4 separatrices end on sharp edges (T-junctions), which splits 4 of them in two
  sharp_feature_run("L-prism", cfqm_test::l_prism<Mesh>(8), 12, 22, 4, 10, 2);
}

static void surface_tests()
{
  // cube-sphere: 6 blocks, 8 valence-3 corners, 12 great-circle arcs of 12 segments -> 6 x 12 x 12 quads
  std::vector<char> cube_edges;
  const Mesh sphere = cfqm_test::cube_sphere<Mesh>(24, cube_edges);
  Surface_expect sx;
  sx.quads = 6 * 12 * 12;
  sx.valence3 = 8;
  const auto rs = surface_run("cube-sphere", sphere, cube_edges, 2. * std::asin(1. / std::sqrt(3.)) / 12., sx);
  {
    // deterministic
    const Decomposition bd = cfqm_test::decomposition_from_marked_edges(sphere, cube_edges);
    const auto r2 = CFQM::mesh_surface_blocks(bd, CFQM::compute_subdivision(bd, 2. * std::asin(1. / std::sqrt(3.)) / 12.));
    check(r2.mesh.points == rs.mesh.points && r2.mesh.quads == rs.mesh.quads, "cube-sphere: two runs give identical meshes");
  }

  // cube-sphere with one cube face cut in two by a line through the midpoints of two opposite edges: the two
  // midpoints are corners of the two halves and T-junctions of the neighbouring blocks (a side of two curves)
  {
    std::vector<char> marked;
    const Mesh sph = cfqm_test::cube_sphere<Mesh>(24, marked);
    // the face z = +1: grid points with projected z = max; the cut is x = 0
    std::size_t added = 0;
    for(auto e : sph.edges())
    {
      const Point_3 a = sph.point(sph.vertex(e, 0)), b = sph.point(sph.vertex(e, 1));
      if(std::abs(a.x()) < 1e-12 && std::abs(b.x()) < 1e-12 && a.z() > 0.5 && b.z() > 0.5 &&
         a.z() * a.z() >= a.y() * a.y() - 1e-12 && b.z() * b.z() >= b.y() * b.y() - 1e-12)
      { marked[e.idx()] = 1; ++added; }
    }
    Surface_expect tx;
    tx.valence3 = 8;
    const Decomposition bd = cfqm_test::decomposition_from_marked_edges(sph, marked);
    std::size_t tj = 0;
    for(const auto& B : bd.blocks) tj += B.t_junctions.size();
    check(added == 24 && bd.blocks.size() == 7 && tj == 2, "cube-sphere with a split face: 7 blocks, 2 T-junctions (cut of " +
          std::to_string(added) + " edges)");
    surface_run("cube-sphere, split face", sph, marked, 0.12, tx);
  }

  // open cylinder r = 1, height 2, cut into 4 blocks by 4 vertical lines: no irregular vertex, chi = 0
  const int nu = 64, nv = 20;
  auto cyl = [](double u, double v) { return Point_3(std::cos(2. * CGAL_PI * u), std::sin(2. * CGAL_PI * u), 2. * v); };
  const Mesh cylinder = cfqm_test::param_grid<Mesh>(nu, nv, true, false, cyl);
  {
    std::vector<char> marked;
    for(int k = 0; k < 4; ++k) cfqm_test::mark_grid_line(cylinder, nu, nv, true, false, true, k * nu / 4, marked);
    surface_run("open cylinder, 4 blocks", cylinder, marked, 0.1, Surface_expect());
  }
  // the same cylinder cut once: one block whose two vertical sides are the same curve, and whose two other
  // sides are closed curves (the boundary loops)
  {
    std::vector<char> marked;
    cfqm_test::mark_grid_line(cylinder, nu, nv, true, false, true, 0, marked);
    Surface_expect cx;
    cx.quads = std::size_t(std::lround(2. * CGAL_PI / 0.1)) * 20;
    surface_run("open cylinder, 1 self-adjacent block", cylinder, marked, 0.1, cx);
  }
  // torus R = 2, r = 0.7, cut along one meridian and one parallel: one block, its 4 corners at one node
  {
    const int tu = 72, tv = 30;
    const Mesh torus = cfqm_test::param_grid<Mesh>(tu, tv, true, true, [](double u, double v) {
      const double a = 2. * CGAL_PI * u, b = 2. * CGAL_PI * v;
      return Point_3((2. + 0.7 * std::cos(b)) * std::cos(a), (2. + 0.7 * std::cos(b)) * std::sin(a), 0.7 * std::sin(b));
    });
    std::vector<char> marked;
    cfqm_test::mark_grid_line(torus, tu, tv, true, true, true, 0, marked);
    cfqm_test::mark_grid_line(torus, tu, tv, true, true, false, 0, marked);
    Surface_expect tx;
    tx.eta_mean = 0.85; // one chart for the whole torus: the inner and outer equators have different lengths
    surface_run("torus, 1 block", torus, marked, 0.15, tx);
  }

  // a block whose mean-value map is not one-to-one: a gently curved square whose bottom side bulges out at one
  // vertex, with an interior edge (a chord) joining the two bottom vertices around it. In any map with the
  // square border, the triangle between the chord and the side is flat. It must be detected, refined and meshed.
  {
    const int n = 8;
    Mesh patch;
    typedef Mesh::Vertex_index V;
    for(int j = 0; j <= n; ++j)
      for(int i = 0; i <= n; ++i)
      {
        const double u = double(i) / n, v = double(j) / n;
        patch.add_vertex(i == 4 && j == 0 ? Point_3(0.5, -0.1, 0.) : Point_3(u, v, 0.15 * std::sin(CGAL_PI * u) * std::sin(CGAL_PI * v)));
      }
    auto at = [&](int i, int j) { return V(Mesh::size_type(j * (n + 1) + i)); };
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i)
      {
        if(j == 0 && (i == 3 || i == 4)) continue;
        patch.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        patch.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    // vertex (4, 0) pushed out of the bottom side; the chord (3,0)-(5,0) and the ear (3,0),(4,0),(5,0) below it
    patch.add_face(at(3, 0), at(4, 0), at(5, 0));
    patch.add_face(at(3, 0), at(5, 0), at(4, 1));
    patch.add_face(at(3, 0), at(4, 1), at(3, 1));
    patch.add_face(at(5, 0), at(5, 1), at(4, 1));
    check(CGAL::is_valid_polygon_mesh(patch) && CGAL::is_triangle_mesh(patch), "folding fixture: valid triangle patch");
    const Decomposition bd = cfqm_test::decomposition_from_marked_edges(patch, std::vector<char>(),
                                                                        {at(0, 0), at(n, 0), at(n, n), at(0, n)});
    check(bd.valid && bd.blocks.size() == 1, "folding fixture: one four-sided block");
    const auto r = CFQM::mesh_surface_blocks(bd, CFQM::compute_subdivision(bd, 0.1));
    const auto& c = r.charts.at(0);
    check(c.mvc_bad_triangles >= 1 && c.chords_split >= 1 && c.method != "mean_value" && r.blocks_refined == 1,
          "folding fixture: the flat triangle is detected (" + std::to_string(c.mvc_bad_triangles) + " bad), " +
          std::to_string(c.chords_split) + " chord(s) split, map used: " + c.method);
    const CFQM::Quality_summary q = CFQM::summarize_quality(r.quality);
    check(r.mesh.quads.size() == 100 && q.invalid == 0 && q.min > 0.3,
          "folding fixture: meshed, 100 valid quads (eta_min " + num(q.min) + ")");
  }
  // quad_mesh_surface(): bad requests
  {
    auto invalid = [&](const Mesh& m, double h) {
      Mesh qm;
      try { CFQM::quad_mesh_surface(m, qm, CFQMP::target_edge_length(h)); }
      catch(const CFQM::Invalid_input&) { return true; }
      catch(...) { return false; }
      return false;
    };
    check(invalid(Mesh(), 0.1), "quad_mesh_surface on an empty mesh: Invalid_input");
    check(invalid(cylinder, 0.) && invalid(cylinder, -1.) && invalid(cylinder, std::numeric_limits<double>::quiet_NaN()),
          "quad_mesh_surface with h <= 0 or NaN: Invalid_input");
    check(invalid(cylinder, 10.), "quad_mesh_surface with h larger than the surface: Invalid_input");
  }
  // a block that is no disk (an annulus declared four-sided) is reported, naming the block
  {
    Decomposition bd = cfqm_test::decomposition_from_marked_edges(cylinder, std::vector<char>());
    check(bd.blocks.size() == 1 && !bd.valid, "annulus fixture: one block, not a disk");
    // make the block claim four sides (the two loops, each between two copies of its loop point)
    auto& B = bd.blocks[0];
    B.is_disk = true;
    B.corners = {0, 0, 1, 1};
    B.sides[0] = {Decomposition::Side_curve{0, true}};
    B.sides[1] = {};
    B.sides[2] = {Decomposition::Side_curve{1, false}};
    B.sides[3] = {};
    bool named = false;
    try
    {
      CFQM::Subdivision sub;
      sub.segments.assign(bd.curves.size(), 8);
      CFQM::mesh_surface_blocks(bd, sub);
    }
    catch(const CFQM::Invalid_input& e) { named = std::string(e.what()).find("block 0") != std::string::npos; std::cout << "         " << e.what() << std::endl; }
    catch(const std::exception& e) { std::cout << "         other error: " << e.what() << std::endl; }
    check(named, "annulus fixture: Invalid_input naming block 0");
  }
}

// check_no_folded_quads(), the last check of mesh_surface_blocks(), on a hand-built mesh of two quads in space:
// block 0 a unit square tilted out of the plane z = 0 (valid), block 1 a dart whose third corner is pushed inside
// the quad (reflex: its turn is against the Newell normal, eta = 0, as a block side folding back on itself
// leaves it). With both, the folded quad is counted in block 1 only and the Invalid_input names block 1, not block
// 0; with only the good quad, nothing is counted and nothing thrown.
static void check_folded_quad_detection()
{
  const double t = 0.3; // tilt: z = t * y
  CFQM::Surface_quad_mesh m;
  m.points = {{0., 0., 0.}, {1., 0., 0.}, {1., 1., t}, {0., 1., t},                  // block 0: square
              {3., 0., 0.}, {5., 0., 0.}, {3.5, 0.5, 0.5 * t}, {3., 2., 2. * t}};   // block 1: dart, reflex at 6
  m.quads = {{{0, 1, 2, 3}}, {{4, 5, 6, 7}}};
  m.quad_block = {0, 1};
  const std::vector<double> eta = CFQM::quad_qualities_3(m);
  check(eta.size() == 2 && eta[0] > 0.99 && eta[1] == 0.,
        "folded-quad fixture: eta of the square " + num(eta.at(0)) + ", of the dart " + num(eta.at(1)));

  std::vector<CFQM::Block_chart_report> charts(2);
  std::string what;
  try { CFQM::check_no_folded_quads(m, eta, charts); }
  catch(const CFQM::Invalid_input& e) { what = e.what(); std::cout << "         " << what << std::endl; }
  check(!what.empty() && what.find("block 1: 1") != std::string::npos && what.find("block 0") == std::string::npos,
        "folded-quad fixture: Invalid_input naming block 1 (1 quad), not block 0");
  check(charts[0].folded_quads == 0 && charts[1].folded_quads == 1,
        "folded-quad fixture: folded_quads " + std::to_string(charts[0].folded_quads) + " in block 0, " +
        std::to_string(charts[1].folded_quads) + " in block 1");

  // the good quad alone
  CFQM::Surface_quad_mesh g = m;
  g.points.resize(4);
  g.quads.resize(1);
  g.quad_block.resize(1);
  std::vector<CFQM::Block_chart_report> one(1);
  bool thrown = false;
  try { CFQM::check_no_folded_quads(g, CFQM::quad_qualities_3(g), one); }
  catch(const std::exception&) { thrown = true; }
  check(!thrown && one[0].folded_quads == 0, "folded-quad fixture: the square alone passes, no folded quad counted");
}

// compute_subdivision() on hand-made decompositions with one T-junction: block 0 has sides c0 | c1 + c2 (a
// T-junction on its side, the end of separatrix 7, curve c3), block 1 sides c1 | c0, so c0 = c1 = c1 + c2: chord
// K(c2) is 0 in every solution and the error must say so (which chord, which relation, which T-junction), not only
// "curve 2 would get 0 segments". With block 1's side c4 instead of c0 the relation c0 = c1 + c2 has positive
// solutions: no chord is forced and the subdivision succeeds.
static void check_forced_chords()
{
  auto make = [](bool closed) {
    Decomposition bd;
    bd.nodes.resize(10);
    for(std::size_t c = 0; c < 9; ++c)
    {
      Decomposition::Curve cv;
      cv.points = { Point_3(double(c), 0, 0), Point_3(double(c), 1, 0) };
      cv.source = c; cv.target = c + 1;
      cv.separatrix = c == 3 ? 7 : -1;
      bd.curves.push_back(cv);
    }
    bd.curves[3].source = 9;
    auto side = [](std::initializer_list<std::size_t> cs) {
      std::vector<Decomposition::Side_curve> v;
      for(std::size_t c : cs) { Decomposition::Side_curve sc; sc.curve = c; v.push_back(sc); }
      return v;
    };
    Decomposition::Block a, b;
    a.sides = {{ side({ 0 }), side({ 5 }), side({ 1, 2 }), side({ 6 }) }};
    a.t_junctions = { 9 };
    b.sides = {{ side({ 1 }), side({ 7 }), side({ closed ? std::size_t(0) : std::size_t(4) }), side({ 8 }) }};
    for(Decomposition::Block* B : { &a, &b }) { B->corners = { 0, 1, 2, 3 }; B->is_disk = true; B->boundary_cycles = 1; }
    bd.blocks = { a, b };
    bd.valid = true;
    return bd;
  };
  const Decomposition forced = make(true), open = make(false);
  const auto A = CFQM::internal::analyze_chords(forced), B = CFQM::internal::analyze_chords(open);
  const int k2 = A.chord_of_curve[2];
  check(A.relations.size() == 1 && A.forced_zero[std::size_t(k2)] && A.forced_zero_curves == 1 && A.chord_of_curve[0] == A.chord_of_curve[1],
        "chords: c0 = c1 = c1 + c2 forces c2's chord (and only it) to 0");
  check(B.relations.size() == 1 && B.consistent(), "chords: c0 = c1 + c2 alone forces nothing");
  std::string what;
  try { CFQM::compute_subdivision(forced, 0.5); } catch(const std::runtime_error& e) { what = e.what(); }
  const std::string K = "K" + std::to_string(k2);
  check(what.find("curve 2 is in chord " + K) != std::string::npos && what.find("forces it to 0") != std::string::npos &&
        what.find("(block 0, T-junction at node 9: end of separatrix 7)") != std::string::npos,
        "compute_subdivision names the forced chord, its relation and T-junction: " + what.substr(0, 300));
  bool solved = false;
  try { solved = CFQM::compute_subdivision(open, 0.5).segments[2] >= 1; } catch(const std::exception&) {}
  check(solved, "compute_subdivision solves the consistent one");
}

// split_triangles_1_to_4() keeps the domain: on the bench plate with 4 holes (a shipped planar mesh), the same
// area, boundary length, boundary loops and Euler characteristic, every vertex of the input at its place and first,
// four times the faces, each inside its parent face, and the same orientation
static void check_split_1_to_4()
{
  fs::path f = "data/bench/planar/plate4holes/small.off";
#ifdef CFQM_SHARED_DIR
  if(!fs::exists(f)) f = fs::path(CFQM_SHARED_DIR) / "data" / "bench" / "planar" / "plate4holes" / "small.off";
#endif
  Mesh tm;
  if(!fs::exists(f) || !CGAL::IO::read_polygon_mesh(f.string(), tm) || tm.is_empty())
  { std::cout << "  skip  split_triangles_1_to_4 (no " << f << ")" << std::endl; return; }
  Mesh split;
  std::map<Mesh::Face_index, Mesh::Face_index> parent;
  std::map<Mesh::Vertex_index, Mesh::Vertex_index> same;
  CFQM::split_triangles_1_to_4(tm, split, &parent, &same);
  auto chi = [](const Mesh& m) { return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces()); };
  const double a0 = mesh_area(tm), a1 = mesh_area(split), l0 = border_length(tm), l1 = border_length(split);
  check(split.number_of_faces() == 4 * tm.number_of_faces() && chi(split) == chi(tm) &&
        border_cycles(split) == border_cycles(tm) && std::abs(a1 - a0) <= 1e-12 * a0 && std::abs(l1 - l0) <= 1e-12 * l0 &&
        CGAL::is_valid_polygon_mesh(split),
        "split_triangles_1_to_4 on plate4holes: " + std::to_string(split.number_of_faces()) + " = 4 x " +
        std::to_string(tm.number_of_faces()) + " faces, chi " + std::to_string(chi(split)) + " = " + std::to_string(chi(tm)) +
        ", area " + num(a1, 10) + " = " + num(a0, 10) + ", boundary length " + num(l1, 10) + " = " + num(l0, 10));
  bool kept = same.size() == tm.number_of_vertices(), inside = parent.size() == split.number_of_faces(), ccw = true;
  for(const auto& vv : same) if(split.point(vv.first) != tm.point(vv.second) || vv.first != vv.second) kept = false;
  auto area2 = [](const Mesh& m, Mesh::Face_index g) {
    std::vector<Point_3> p;
    for(auto v : vertices_around_face(m.halfedge(g), m)) p.push_back(m.point(v));
    return (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[1].y() - p[0].y()) * (p[2].x() - p[0].x());
  };
  for(const auto& ff : parent)
  {
    if((area2(split, ff.first) > 0.) != (area2(tm, ff.second) > 0.)) ccw = false;
    std::vector<Point_3> q;
    for(auto v : vertices_around_face(tm.halfedge(ff.second), tm)) q.push_back(tm.point(v));
    for(auto v : vertices_around_face(split.halfedge(ff.first), split))
    {
      const Point_3& x = split.point(v);
      const double s = area2(tm, ff.second) > 0. ? 1. : -1.;
      for(int k = 0; k < 3; ++k)
      {
        const Point_3 &a = q[std::size_t(k)], &b = q[std::size_t((k + 1) % 3)];
        if(s * ((b.x() - a.x()) * (x.y() - a.y()) - (b.y() - a.y()) * (x.x() - a.x())) < -1e-12 * l0 * l0) inside = false;
      }
    }
  }
  check(kept && inside && ccw, "split_triangles_1_to_4: the input vertices first and in place, every new face inside its "
        "parent face with its orientation");
}

// Directional's flatmesh.off (issue 5, team folder only): its first decomposition is not valid (a cancelled dipole
// of the discrete field at the bottom hole, a corner and connections that miss), the one on the 1-to-4 split copy is
// (72 four-sided blocks). quad_mesh_planar_domain() keeps that one: the quads are all-quad and valid, the interior
// irregular vertices are exactly the singularities, the boundary ones only at domain corners (the 210-degree corner
// keeps valence 3), the boundary within h/10 of the input's
static void check_refined_retry()
{
#ifdef CFQM_SHARED_DIR
  const char* env = std::getenv("CFQM_SHARED_DIR");
  const fs::path f = fs::path(env ? env : CFQM_SHARED_DIR) / "data" / "public" / "planar" / "Directional" / "flatmesh.off";
  Mesh tm;
  if(!fs::exists(f) || !CGAL::IO::read_polygon_mesh(f.string(), tm) || tm.is_empty())
  { std::cout << "  skip  flatmesh.off (no " << f << ")" << std::endl; return; }
  const auto frame = CFQM::detect_plane<K>(tm, tm.points(), 1e-5); // z noise of 1.6e-6 of its diagonal
  check(bool(frame), "flatmesh.off: planar");
  if(!frame) return;
  CFQM::transform_to_plane(tm, *frame);
  std::cout << "== flatmesh.off (" << tm.number_of_faces() << " triangles, default h)" << std::endl;
  Mesh qm;
  Result r;
  bool ok = true;
  try { r = CFQM::quad_mesh_planar_domain(tm, qm); }
  catch(const std::exception& e) { ok = false; std::cout << "         " << e.what() << std::endl; }
  check(ok && r.decomposition.valid && r.decomposition.stats.refined_retry && r.refined_mesh &&
        r.refined_mesh->number_of_faces() == 4 * tm.number_of_faces() && !r.decomposition.stats.boundary_node_retry,
        "flatmesh.off: meshed from the decomposition of the 1-to-4 split copy (" + std::to_string(r.decomposition.blocks.size()) +
        " valid blocks, " + std::to_string(r.mesh.quads.size()) + " quads)");
  if(!ok) return;
  bool faces_ok = r.refined_face_parent.size() == r.refined_mesh->number_of_faces();
  for(const auto& s : r.singularities) if(!r.refined_face_parent.count(s.face)) faces_ok = false;
  check(faces_ok, "flatmesh.off: the singularities' faces are faces of the split copy, each with its parent face");
  bool all_quads = qm.number_of_faces() == r.mesh.quads.size() && qm.number_of_faces() > 0 && r.summary.invalid == 0 && r.summary.min > 0.5;
  for(auto g : qm.faces()) if(CGAL::halfedges_around_face(qm.halfedge(g), qm).size() != 4) all_quads = false;
  check(all_quads, "flatmesh.off: all quads, none invalid, eta min / mean / >0.9 " + num(r.summary.min) + " / " +
        num(r.summary.mean) + " / " + num(r.summary.fraction_above_0_9));
  bool interior_ok = r.irregular_interior_vertices == r.interior_singularities, boundary_ok = true;
  for(const auto& iv : r.irregular_vertices)
  {
    if(!iv.on_boundary) { if(iv.singularity < 0) interior_ok = false; continue; }
    bool at_corner = false;
    for(const auto& c : r.analysis.corners)
    {
      const Point_3& p = r.refined_mesh->point(c.vertex);
      if(std::hypot(p.x() - r.mesh.points[iv.vertex][0], p.y() - r.mesh.points[iv.vertex][1]) < 1e-12) at_corner = true;
    }
    if(!at_corner) boundary_ok = false;
  }
  check(interior_ok && boundary_ok, "flatmesh.off: interior irregular vertices (" + std::to_string(r.irregular_interior_vertices) +
        ") are the singularities (" + std::to_string(r.interior_singularities) + "), the " +
        std::to_string(r.irregular_boundary_vertices) + " irregular boundary vertices domain corners");
  const std::vector<Segment2> in_border = border_segments(tm), out_border = border_segments(qm);
  double haus = 0.;
  for(const auto& s : in_border)
    for(int k = 0; k < 4; ++k)
      haus = std::max(haus, distance_to(out_border, s.ax + k / 4. * (s.bx - s.ax), s.ay + k / 4. * (s.by - s.ay)));
  for(const auto& s : out_border) haus = std::max(haus, distance_to(in_border, s.ax, s.ay));
  const double aq = mesh_area(qm), at = mesh_area(tm);
  check(haus <= r.target_edge_length / 10. && border_cycles(qm) == border_cycles(tm) && std::abs(aq - at) <= 1e-3 * std::abs(at),
        "flatmesh.off: boundary Hausdorff distance " + num(haus) + " <= h/10, " + std::to_string(border_cycles(qm)) +
        " boundary loops, area " + num(aq, 7) + " vs " + num(at, 7));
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
  Expect disk_ex; // at 1100 quads: 0.667 / 0.975 / 98.5 %
  disk_ex.final_min = 0.65;
  disk_ex.final_09 = 0.96;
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

  // several connected components (issue 5, CGAL's fish.poly): a square and a rectangle that touch at one point (the
  // triangulation gives each its own vertex there) and a disk apart. Each is meshed on its own (a cross field, its
  // singularities and blocks per component) and the quad meshes are joined: run() checks the joined result as one
  // (its node -> singularity -> vertex numbering included); here, that it is made of the three
  {
    CFQM::Planar_domain<K> dom;
    dom.points = { Point_2(0, 0), Point_2(1, 0), Point_2(1, 1), Point_2(0, 1), Point_2(2.4, 1), Point_2(2.4, 1.6), Point_2(1, 1.6) };
    dom.segments = { {{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 0}}, {{2, 4}}, {{4, 5}}, {{5, 6}}, {{6, 2}} };
    const std::size_t first = dom.points.size();
    for(const Point_2& p : circle(4.5, 0.3, 1.5, 1.5, 200)) dom.points.push_back(p);
    for(std::size_t k = 0; k < 200; ++k) dom.segments.push_back({{first + k, first + (k + 1) % 200}});
    Mesh parts;
    CFQM::triangulate_planar_domain(dom, parts, CFQMP::target_edge_length(0.08));
    const Result r = run("three components (two touching at a point)", parts, 0.1);
    std::size_t quads = 0, blocks = 0, sings = 0;
    bool inside = true; // every quad of component i lies in shape i
    for(std::size_t i = 0; i < r.components.size(); ++i)
    {
      const Result& c = r.components[i];
      for(std::size_t q = 0; q < c.mesh.quads.size(); ++q)
        for(std::size_t v : r.mesh.quads[quads + q])
        {
          const double x = r.mesh.points[v][0], y = r.mesh.points[v][1], e = 1e-9;
          const bool in_shape[3] = { x <= 1 + e && y <= 1 + e, x >= 1 - e && x <= 2.4 + e && y >= 1 - e,
                                     std::hypot(x - 4.5, y - 0.3) <= 1.5 + e };
          if(!in_shape[i] || r.quad_block[quads + q] != c.quad_block[q] + int(blocks)) inside = false;
        }
      quads += c.mesh.quads.size();
      blocks += c.decomposition.blocks.size();
      sings += c.singularities.size();
    }
    check(r.components.size() == 3 && quads == r.mesh.quads.size() && blocks == r.decomposition.blocks.size() &&
          sings == r.singularities.size() && inside,
          "three components: meshed one by one (" + std::to_string(r.components.size()) + " results), quads, blocks and "
          "singularities joined in order, each component's quads in its own shape");
    std::size_t at_pinch = 0;
    for(const auto& p : r.mesh.points) if(std::hypot(p[0] - 1, p[1] - 1) < 1e-12) ++at_pinch;
    check(at_pinch == 2 && r.components.size() == 3 && r.components[2].interior_singularities == 4 &&
          r.interior_singularities == 4 && r.decomposition.valid,
          "three components: the touching point is a vertex of each part (" + std::to_string(at_pinch) +
          "), the disk's 4 singularities are the joined result's");
  }

  // rotated and translated copy of the disk: same numbers of quads and blocks, similar quality
  {
    const Result d2 = run("disk rotated", rotated(disk, 0.7, 3., -1.), 0.06, disk_ex);
    check(d2.mesh.quads.size() == d1.mesh.quads.size() && d2.decomposition.blocks.size() == d1.decomposition.blocks.size(),
          "disk rotated: same numbers of quads (" + std::to_string(d2.mesh.quads.size()) + ") and blocks as the disk");
    check(std::abs(d2.summary.mean - d1.summary.mean) < 0.01, "disk rotated: mean quality within 0.01 of the disk's");
  }

  // determinism
  {
    Mesh q1, q2, q3, q4;
    const Result a = CFQM::quad_mesh_planar_domain(lshape, q1, CFQMP::target_edge_length(0.1));
    const Result b = CFQM::quad_mesh_planar_domain(lshape, q2, CFQMP::target_edge_length(0.1));
    check(a.mesh.points == b.mesh.points && a.mesh.quads == b.mesh.quads && a.quality == b.quality,
          "deterministic: two runs give identical meshes");
    // with a curved boundary, so that the corner-angle smoothing and the polish both move vertices
    const Result c = CFQM::quad_mesh_planar_domain(sqh, q3, CFQMP::target_edge_length(0.04));
    const Result d = CFQM::quad_mesh_planar_domain(sqh, q4, CFQMP::target_edge_length(0.04));
    check(c.angle_smoothing.iterations > 0 && c.finishing.moves > 0 && c.mesh.points == d.mesh.points &&
          c.mesh.quads == d.mesh.quads && c.quality == d.quality,
          "deterministic: square with hole, two runs give identical meshes (" + std::to_string(c.angle_smoothing.iterations) +
          " smoothing steps, " + std::to_string(c.finishing.moves) + " polish moves)");
  }

  // stage functions one by one: TFI alone (no smoothing) keeps the block grids
  {
    Mesh qm;
    const Result r = CFQM::quad_mesh_planar_domain(square, qm, CFQMP::target_edge_length(0.1).smoothing_iterations(0).finishing_iterations(0).finishing_sweeps(0));
    check(r.quality == r.quality_tfi && r.winslow.iterations == 0 && r.angle_smoothing.iterations == 0,
          "smoothing_iterations(0), finishing_iterations(0), finishing_sweeps(0): the TFI mesh is returned");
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
  check_forced_chords();

  check_smooth_corner_angles();
  check_smoothing_shortcuts();

  quadcheck("disk", disk, 0.06);
  quadcheck("plate4holes", plate, 0.05);
  check_split_1_to_4();
  check_refined_retry();

  surface_tests();
  check_folded_quad_detection();
  surface_pipeline_tests();
  surface_turn_scan_test();
  sharp_feature_tests();

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "total time " << secs << " s" << std::endl;
  if(failures) std::cout << failures << " check(s) FAILED" << std::endl;
  else std::cout << "all checks passed" << std::endl;
  assert(failures == 0);
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
