// Tests of the separatrices and of the multi-block decomposition of planar domains:
// trace_separatrices() (starts, Heun tracing, stopping, limit cycles, cleaning) and
// build_block_decomposition() (planar graph, blocks, corners, sides, triangular-block repair).
//
// Domains are built in code and triangulated with triangulate_planar_domain(); fields come from
// compute_cross_field(). Each check is printed; the program fails (assert + exit status) if any fails.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/locate.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/internal/field_turn_scan.h>
#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>

#include <cassert>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
typedef Mesh::Edge_index Edge_index;
typedef Mesh::Property_map<Edge_index, std::complex<double> > Field_map;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace PMP = CGAL::Polygon_mesh_processing;

static int failures = 0;
static void check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  [ok]   " : "  [FAIL] ") << what << std::endl;
  if(!ok) ++failures;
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

static double mesh_area(const Mesh& m)
{
  double a = 0.;
  for(auto f : m.faces())
  {
    auto h = m.halfedge(f);
    const Point_3 &p = m.point(m.source(h)), &q = m.point(m.target(h)), &r = m.point(m.target(m.next(h)));
    a += 0.5 * std::abs((q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x()));
  }
  return a;
}

struct Summary
{
  std::size_t singularities = 0, traced = 0, kept = 0, blocks = 0, limit_cycles = 0, repairs = 0, continued = 0, redundant = 0, anomalies = 0;
  std::size_t merged = 0; // singularities merged with a corner
  std::size_t blended = 0; // connections traced from both ends kept as their blend
  std::size_t on_tile = 0; // singularities whose start directions came from their tile contour
  std::size_t corner_twins = 0; // pairs of separatrices leaving one corner within 45 degrees of each other (one line traced twice)
  bool all_valid = false;
};

typedef CFQM::Block_decomposition<Mesh> BD;

// the structural checks that hold for every decomposition
static void check_structure(const std::string& name, const Mesh& mesh, const BD& bd, bool expect_valid)
{
  const double area = mesh_area(mesh);
  check(std::abs(bd.area - area) <= 1e-9 * area, name + ": sum of block areas " + std::to_string(bd.area) + " = domain area " + std::to_string(area));
  bool tiled = bd.face_block.size() == bd.triangulation.number_of_faces();
  for(auto f : bd.triangulation.faces())
    if(bd.face_block[f.idx()] < 0 || bd.face_block[f.idx()] >= int(bd.blocks.size())) tiled = false;
  double tri_area = 0.;
  for(const auto& b : bd.blocks) tri_area += b.area;
  check(tiled && !bd.triangulation.is_empty(), name + ": every triangle of the block triangulation (" +
        std::to_string(bd.triangulation.number_of_faces()) + ") is in exactly one block");
  bool chains = true;
  for(const auto& c : bd.curves)
  {
    if(c.vertices.size() != c.points.size() || c.vertices.size() < 2) { chains = false; continue; }
    for(std::size_t i = 0; i < c.vertices.size(); ++i)
    {
      const Mesh::Vertex_index v(std::uint32_t(c.vertices[i]));
      if(bd.triangulation.point(v) != c.points[i]) chains = false;
      if(i + 1 < c.vertices.size() && bd.triangulation.halfedge(v, Mesh::Vertex_index(std::uint32_t(c.vertices[i + 1]))) == Mesh::null_halfedge()) chains = false;
    }
    if(c.vertices.front() != bd.nodes[c.source].vertex || c.vertices.back() != bd.nodes[c.target].vertex) chains = false;
  }
  check(chains, name + ": every curve is a chain of triangulation edges through its recorded vertices, node to node");
  check(bd.euler_relation_holds(), name + ": Euler V - E + (B + 1 + holes) = 1 + c: " + std::to_string(bd.nodes.size()) + " - " +
        std::to_string(bd.curves.size()) + " + (" + std::to_string(bd.blocks.size()) + " + 1 + " + std::to_string(bd.holes) +
        ") = 1 + " + std::to_string(bd.graph_components));
  if(expect_valid)
  {
    bool four = true;
    for(const auto& b : bd.blocks) if(!b.is_valid()) four = false;
    check(four, name + ": every block is a four-sided disk" + (four ? std::string() : " (" + bd.message + ")"));
    check(bd.valid, name + ": decomposition valid, no singularity strictly inside a block");
    bool sides = true;
    for(const auto& b : bd.blocks)
      for(int s = 0; s < 4; ++s)
      {
        if(b.sides[s].empty()) { sides = false; continue; }
        const auto& c0 = bd.curves[b.sides[s].front().curve];
        const auto& c1 = bd.curves[b.sides[s].back().curve];
        const std::size_t from = b.sides[s].front().forward ? c0.source : c0.target;
        const std::size_t to = b.sides[s].back().forward ? c1.target : c1.source;
        if(from != b.corners[s] || to != b.corners[(s + 1) % 4]) sides = false;
      }
    check(sides, name + ": block sides are curve chains from corner to corner");
  }
}


// With CFQM_BLOCKS_SVG=<folder> in the environment, draws each decomposition (blocks, curves, nodes) there.
template <class Sings>
static void dump_svg(const std::string& name, const BD& bd, const Sings& sings)
{
  const char* dir = std::getenv("CFQM_BLOCKS_SVG");
  if(!dir) return;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for(auto v : bd.triangulation.vertices())
  {
    const Point_3& p = bd.triangulation.point(v);
    xmin = std::min(xmin, p.x()); xmax = std::max(xmax, p.x()); ymin = std::min(ymin, p.y()); ymax = std::max(ymax, p.y());
  }
  const double W = 900., sc = W / std::max(xmax - xmin, ymax - ymin);
  auto X = [&](double x) { return 10. + (x - xmin) * sc; };
  auto Y = [&](double y) { return 10. + (ymax - y) * sc; };
  std::string f = std::string(dir) + "/" + name + ".svg";
  for(char& c : f) if(c == ' ') c = '_';
  std::ofstream os(f);
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W + 20 << "' height='" << (ymax - ymin) * sc + 20 << "'>\n";
  const char* pal[] = { "#a6cee3", "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6", "#ffff99", "#8dd3c7", "#bebada", "#fb8072", "#80b1d3", "#fdb462", "#b3de69" };
  for(auto fc : bd.triangulation.faces())
  {
    const int b = bd.face_block[fc.idx()];
    const bool ok = b >= 0 && bd.blocks[b].is_valid();
    os << "<polygon fill='" << (ok ? pal[b % 12] : "#ff0000") << "' stroke='none' points='";
    for(auto v : vertices_around_face(bd.triangulation.halfedge(fc), bd.triangulation))
      os << X(bd.triangulation.point(v).x()) << "," << Y(bd.triangulation.point(v).y()) << " ";
    os << "'/>\n";
  }
  for(const auto& c : bd.curves)
  {
    os << "<polyline fill='none' stroke='" << (c.separatrix >= 0 ? "#006400" : "#000000") << "' stroke-width='1.5' points='";
    for(const auto& p : c.points) os << X(p.x()) << "," << Y(p.y()) << " ";
    os << "'/>\n";
  }
  for(const auto& c : bd.curves)
    if(c.separatrix >= 0)
    {
      const auto& p = c.points[c.points.size() / 2];
      os << "<text x='" << X(p.x()) << "' y='" << Y(p.y()) << "' font-size='8' fill='#004400'>s" << c.separatrix << "</text>\n";
    }
  for(const auto& n : bd.nodes)
    os << "<circle cx='" << X(n.position.x()) << "' cy='" << Y(n.position.y()) << "' r='3' fill='#555555'/>\n";
  for(const auto& s : sings)
    os << "<circle cx='" << X(s.position.x()) << "' cy='" << Y(s.position.y()) << "' r='5' fill='" << (s.index_quarters > 0 ? "#e41a1c" : "#377eb8") << "'/>\n";
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
    for(std::size_t k = 0; k < bd.blocks[b].boundary_nodes.size(); ++k)
      if(!bd.blocks[b].is_valid())
      {
        const auto& p = bd.nodes[bd.blocks[b].boundary_nodes[k]].position;
        os << "<text x='" << X(p.x()) << "' y='" << Y(p.y()) << "' font-size='10'>" << int(bd.blocks[b].node_angles_degrees[k]) << "</text>\n";
      }
  os << "</svg>\n";
}

static Summary run(const std::string& name, const Mesh& mesh, int expected_blocks, int expected_singularities,
                   int expected_kept, bool expect_valid = true, bool verbose = true)
{
  const auto t0 = std::chrono::steady_clock::now();
  Mesh m = mesh;
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
  CFQM::compute_cross_field(m, field);
  const auto sings = CFQM::detect_singularities(m, field);
  const auto dom = CFQM::analyze_domain(m);
  auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
  const auto seps_before = seps;
  BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
  if(std::getenv("CFQM_BLOCKS_SVG") && bd.stats.triangular_blocks_repaired > 0)
  {
    auto copy = seps_before;
    dump_svg(name + "_before_repair", CFQM::build_block_decomposition(m, copy, sings, dom.corners,
                                                                       CFQM::parameters::repair_triangular_blocks(false)), sings);
    std::cout << "    removed for repair:";
    for(std::size_t id : bd.removed_for_repair)
    {
      const auto& sp = seps.separatrices[id];
      std::cout << " " << id << " (start kind " << int(sp.start_kind) << " #" << sp.start_index << ", end kind " << int(sp.end_kind) << " #" << sp.end_index << ")";
    }
    std::cout << std::endl;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dump_svg(name, bd, sings);
  Summary s;
  s.singularities = sings.size();
  s.traced = seps.traced; s.kept = seps.kept; s.blocks = bd.blocks.size();
  s.limit_cycles = seps.limit_cycles; s.repairs = bd.stats.triangular_blocks_repaired; s.continued = bd.stats.separatrices_continued;
  s.redundant = seps.redundant_removed; s.anomalies = seps.start_anomalies; s.blended = seps.connections_blended;
  s.on_tile = seps.starts_on_tile;
  s.all_valid = bd.valid;
  for(int c : seps.singularity_corner) if(c >= 0) ++s.merged;
  for(const auto& a : seps_before.separatrices)
    for(const auto& b : seps_before.separatrices)
      if(a.id < b.id && a.start_kind == CFQM::Separatrix_end_kind::CORNER && b.start_kind == CFQM::Separatrix_end_kind::CORNER &&
         a.start_index == b.start_index && !a.cut && !b.cut && a.points.size() >= 2 && b.points.size() >= 2)
      {
        // a corner merged with a singularity starts along the singularity's own directions, from a point next to
        // it: their directions are those seen from the singularity (the two straight first steps of woody.obj's
        // crotch corner, which keeps valence 3, head for two of them and look alike from the corner)
        auto origin = a.points[0];
        for(std::size_t k = 0; k < sings.size() && k < seps_before.singularity_corner.size(); ++k)
          if(seps_before.singularity_corner[k] == int(a.start_index)) origin = sings[k].position;
        const auto da = a.points[1] - origin, db = b.points[1] - origin;
        if(da * db > std::cos(CGAL_PI / 4.) * std::sqrt(da.squared_length() * db.squared_length())) ++s.corner_twins;
      }
  if(verbose)
  {
    std::cout << name << ": " << m.number_of_faces() << " triangles, " << sings.size() << " singularities, "
              << dom.corners.size() << " corners, " << seps.traced << " separatrices traced, " << seps.redundant_removed
              << " redundant, " << seps.kept << " kept, " << seps.limit_cycles << " limit cycles, " << bd.blocks.size()
              << " blocks, " << bd.nodes.size() << " nodes, " << bd.curves.size() << " curves, "
              << bd.stats.triangular_blocks_repaired << " triangular repairs (" << bd.stats.separatrices_continued << " by continuation), " << bd.stats.t_junctions << " T-junctions, "
              << secs << " s" << (bd.valid ? "" : ", invalid: " + bd.message) << std::endl;
    for(const auto& w : seps.warnings) std::cout << "    warning: " << w << std::endl;
  }
  {
    bool faces_ok = true;
    for(const auto& sp : seps.separatrices)
    {
      if(sp.crossed_faces.empty() || sp.faces.size() != sp.points.size()) { faces_ok = false; continue; }
      const std::set<Mesh::Face_index> cs(sp.crossed_faces.begin(), sp.crossed_faces.end());
      for(std::size_t i = 0; i < sp.faces.size(); ++i)
        if(!cs.count(sp.faces[i]))
        {
          if(faces_ok)
            std::cout << "    separatrix " << sp.id << ": face " << sp.faces[i] << " of point " << i << " / " << sp.points.size()
                      << " (" << sp.points[i] << ") not among the crossed faces" << std::endl;
          faces_ok = false;
        }
      for(std::size_t i = 1; i < sp.crossed_faces.size(); ++i)
      {
        std::set<Mesh::Vertex_index> a, b;
        for(auto v : vertices_around_face(m.halfedge(sp.crossed_faces[i - 1]), m)) a.insert(v);
        bool shared = false;
        for(auto v : vertices_around_face(m.halfedge(sp.crossed_faces[i]), m)) if(a.count(v)) shared = true;
        if(!shared)
        {
          if(faces_ok)
            std::cout << "    separatrix " << sp.id << " (start kind " << int(sp.start_kind) << ", end kind " << int(sp.end_kind)
                      << "): faces " << sp.crossed_faces[i - 1] << " and " << sp.crossed_faces[i] << " are not adjacent" << std::endl;
          faces_ok = false;
        }
      }
    }
    check(faces_ok, name + ": separatrix polylines record the faces they cross (consecutive ones adjacent)");
  }
  if(expected_singularities >= 0)
    check(int(sings.size()) == expected_singularities, name + ": " + std::to_string(sings.size()) + " singularities, expected " + std::to_string(expected_singularities));
  if(expected_kept >= 0)
    check(int(seps.kept) == expected_kept, name + ": " + std::to_string(seps.kept) + " separatrices after cleaning, expected " + std::to_string(expected_kept));
  if(expected_blocks >= 0)
    check(int(bd.blocks.size()) == expected_blocks, name + ": " + std::to_string(bd.blocks.size()) + " blocks, expected " + std::to_string(expected_blocks));
  check_structure(name, m, bd, expect_valid);
  return s;
}

static Mesh make_mesh(const Loops& loops, double h)
{
  Mesh m;
  CFQM::triangulate_planar_domain(loops, m, CFQM::parameters::target_edge_length(h));
  return m;
}

static Mesh transformed(const Mesh& m, double angle, double scale, double tx, double ty)
{
  Mesh r = m;
  const double c = std::cos(angle), s = std::sin(angle);
  for(auto v : r.vertices())
  {
    const Point_3 p = r.point(v);
    r.point(v) = Point_3(scale * (c * p.x() - s * p.y()) + tx, scale * (s * p.x() + c * p.y()) + ty, 0.);
  }
  return r;
}


// ---------------------------------------------------------------- surfaces
static double surface_area(const Mesh& m)
{
  double a = 0.;
  for(auto f : m.faces())
  {
    auto h = m.halfedge(f);
    a += std::sqrt(CGAL::squared_area(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h)))));
  }
  return a;
}

struct Surface_summary
{
  std::size_t singularities = 0, blocks = 0, nodes = 0, curves = 0, limit_cycles = 0, kept = 0, cuts = 0;
  bool valid = false;
};

// A cross field without singularity on a surface of revolution about the z axis: one branch along the parallels
// (-y, x, 0). The edge unknown is exp(4 i theta), theta the angle from the direction of halfedge(e) to that branch,
// counterclockwise about the normal (internal/edge_frames.h).
static void parallel_field(Mesh& m, Field_map& field)
{
  typedef K::Vector_3 V;
  for(auto e : m.edges())
  {
    const auto h = m.halfedge(e);
    V n = CGAL::NULL_VECTOR;
    for(auto g : { h, m.opposite(h) })
      if(!m.is_border(g)) n = n + CGAL::cross_product(m.point(m.target(g)) - m.point(m.source(g)), m.point(m.target(m.next(g))) - m.point(m.target(g)));
    n = n / std::sqrt(n.squared_length());
    const Point_3 mid = CGAL::midpoint(m.point(m.source(h)), m.point(m.target(h)));
    V u(-mid.y(), mid.x(), 0.);
    u = u - (u * n) * n;
    const V d = m.point(m.target(h)) - m.point(m.source(h));
    const double theta = std::atan2(CGAL::cross_product(d, u) * n, d * u);
    field[e] = std::polar(1., 4. * theta);
  }
}

// The checks that hold for every decomposition of a surface, and the ones of a valid one.
static Surface_summary run_surface(const std::string& name, const Mesh& mesh, bool expect_valid,
                                   void (*given_field)(Mesh&, Field_map&) = nullptr)
{
  const auto t0 = std::chrono::steady_clock::now();
  Mesh m = mesh;
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
  if(given_field) given_field(m, field);
  else CFQM::compute_cross_field(m, field);
  const auto sings = CFQM::detect_singularities(m, field);
  const auto dom = CFQM::analyze_domain(m);
  auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
  // every polyline lies on the surface: consecutive points are in the face of their segment
  bool on_surface = true;
  for(const auto& s : seps.separatrices)
  {
    if(s.barycentric.size() != s.points.size() || s.segment_faces.size() + 1 != s.points.size()) { on_surface = false; continue; }
    for(std::size_t i = 0; i < s.points.size(); ++i)
    {
      auto loc = PMP::locate_in_face(s.points[i], s.faces[i], m);
      for(int k = 0; k < 3; ++k) if(std::abs(loc.second[k] - s.barycentric[i][k]) > 1e-6) on_surface = false;
    }
  }
  check(on_surface, name + ": every separatrix point is on the surface at its recorded barycentric coordinates");
  // the singularities the separatrices start from are recorded (the quad-mesh stage counts them as irregular vertices)
  bool recorded = seps.singularity_interior.size() == sings.size();
  for(std::size_t k = 0; k < sings.size() && recorded; ++k)
  {
    std::size_t starts = 0;
    for(const auto& s : seps.separatrices) if(s.start_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.start_index == k) ++starts;
    recorded = (seps.singularity_interior[k] != 0) == (starts > 0);
  }
  check(recorded, name + ": singularity_interior marks exactly the singularities separatrices start from");
  std::size_t lc_ok = 0;
  for(const auto& s : seps.separatrices)
    if(s.limit_cycle && s.end_kind == CFQM::Separatrix_end_kind::T_JUNCTION)
    {
      // a cut limit cycle ends exactly on the separatrix it was cut at
      const auto& o = seps.separatrices[s.end_index];
      bool found = false;
      for(const auto& q : o.points) if(q == s.points.back()) found = true;
      if(found) ++lc_ok;
    }
  check(seps.limit_cycles == seps.limit_cycles_cut + seps.limit_cycles_removed && lc_ok == seps.limit_cycles_cut,
        name + ": " + std::to_string(seps.limit_cycles) + " limit cycles, " + std::to_string(seps.limit_cycles_cut) +
        " cut at a T-junction that lies on the other separatrix, " + std::to_string(seps.limit_cycles_removed) + " removed");
  BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "  " << name << ": " << sings.size() << " singularities, " << seps.traced << " traced, " << seps.kept << " kept, "
            << seps.limit_cycles << " limit cycles, " << bd.stats.non_disk_cuts << " cuts, " << bd.blocks.size() << " blocks, " << bd.nodes.size() << " nodes, "
            << bd.curves.size() << " curves, valid " << bd.valid << (bd.valid ? "" : " (" + bd.message + ")") << ", " << secs << " s" << std::endl;
  const double area = surface_area(m);
  check(bd.surface && std::abs(bd.area - area) <= 1e-9 * area && std::abs(surface_area(bd.triangulation) - area) <= 1e-9 * area,
        name + ": block areas sum to the surface area " + std::to_string(area));
  bool tiled = bd.face_block.size() == bd.triangulation.number_of_faces() && bd.triangulation.is_valid(false);
  for(auto f : bd.triangulation.faces()) if(bd.face_block[f.idx()] < 0 || bd.face_block[f.idx()] >= int(bd.blocks.size())) tiled = false;
  check(tiled && !bd.triangulation.is_empty(), name + ": every triangle of the cut surface (" + std::to_string(bd.triangulation.number_of_faces()) + ") is in exactly one block");
  const int chi = int(m.number_of_vertices()) - int(m.number_of_edges()) + int(m.number_of_faces());
  bool disks = true;
  for(const auto& b : bd.blocks) if(!b.is_disk) disks = false;
  // the relation of a cell decomposition: it holds when every block is a disk (an annulus block has chi = 0)
  check(bd.euler_characteristic == chi && (!disks || bd.euler_relation_holds()) && (disks || !bd.valid),
        name + ": Euler nodes - curves + blocks = chi when the blocks are disks: " + std::to_string(bd.nodes.size()) + " - " +
        std::to_string(bd.curves.size()) + " + " + std::to_string(bd.blocks.size()) + " = " + std::to_string(chi) + (disks ? "" : " (not all disks)"));
  // curves are chains of edges of the triangulation, through the vertices they record; block faces adjacent
  // across a curve edge belong to different blocks or to the same block only through a curve
  bool chains = true;
  for(const auto& c : bd.curves)
  {
    if(c.vertices.size() != c.points.size() || c.vertices.size() < 2) { chains = false; continue; }
    for(std::size_t i = 0; i < c.vertices.size(); ++i)
    {
      const Mesh::Vertex_index v(std::uint32_t(c.vertices[i]));
      if(bd.triangulation.point(v) != c.points[i]) chains = false;
      if(i + 1 < c.vertices.size() && bd.triangulation.halfedge(v, Mesh::Vertex_index(std::uint32_t(c.vertices[i + 1]))) == Mesh::null_halfedge()) chains = false;
    }
    if(c.vertices.front() != bd.nodes[c.source].vertex || c.vertices.back() != bd.nodes[c.target].vertex) chains = false;
  }
  check(chains, name + ": every curve is a chain of triangulation edges from its source node to its target node");
  bool separated = true;
  std::set<std::pair<std::size_t, std::size_t> > curve_edges;
  for(const auto& c : bd.curves) for(std::size_t i = 0; i + 1 < c.vertices.size(); ++i)
    curve_edges.insert(std::minmax(c.vertices[i], c.vertices[i + 1]));
  for(auto e : bd.triangulation.edges())
  {
    if(bd.triangulation.is_border(e)) continue;
    const auto h = bd.triangulation.halfedge(e);
    const bool on_curve = curve_edges.count(std::minmax(std::size_t(bd.triangulation.source(h).idx()), std::size_t(bd.triangulation.target(h).idx()))) > 0;
    if(!on_curve && bd.face_block[bd.triangulation.face(h).idx()] != bd.face_block[bd.triangulation.face(bd.triangulation.opposite(h)).idx()]) separated = false;
  }
  check(separated, name + ": blocks meet only along curves");
  // validity is what the blocks say
  bool all_four = !bd.blocks.empty();
  for(const auto& b : bd.blocks) if(!b.is_valid()) all_four = false;
  std::size_t corner_count_ok = 0, interior = 0;
  for(std::size_t k = 0; k < sings.size(); ++k)
  {
    std::size_t corners_of = 0, node = bd.nodes.size();
    for(std::size_t n = 0; n < bd.nodes.size(); ++n) if(bd.nodes[n].singularity == int(k)) node = n;
    if(node == bd.nodes.size()) continue;
    ++interior;
    for(const auto& b : bd.blocks) corners_of += std::size_t(std::count(b.corners.begin(), b.corners.end(), node));
    if(int(corners_of) == 4 - sings[k].index_quarters) ++corner_count_ok;
  }
  check(bd.valid == (all_four && corner_count_ok == sings.size() && interior == sings.size() && bd.euler_relation_holds()) && (bd.valid || !bd.message.empty()),
        name + ": valid (" + std::to_string(bd.valid) + ") exactly when every block is a four-sided disk and each k/4 singularity is a corner of 4 - k blocks; otherwise a message");
  if(expect_valid)
  {
    check(bd.valid, name + ": decomposition valid" + (bd.valid ? std::string() : " (" + bd.message + ")"));
    bool sides = bd.valid;
    for(const auto& b : bd.blocks)
      for(int s = 0; s < 4 && bd.valid; ++s)
      {
        if(b.sides[s].empty()) { sides = false; continue; }
        // a side is a walkable vertex chain from corner s to corner s+1
        std::size_t at = bd.nodes[b.corners[s]].vertex;
        for(const auto& sc : b.sides[s])
        {
          const auto& c = bd.curves[sc.curve];
          const std::size_t from = sc.forward ? c.vertices.front() : c.vertices.back();
          if(from != at) sides = false;
          at = sc.forward ? c.vertices.back() : c.vertices.front();
        }
        if(at != bd.nodes[b.corners[(s + 1) % 4]].vertex) sides = false;
      }
    check(sides, name + ": block sides are vertex chains from corner to corner");
  }
  Surface_summary out;
  out.singularities = sings.size(); out.blocks = bd.blocks.size(); out.nodes = bd.nodes.size(); out.curves = bd.curves.size();
  out.limit_cycles = seps.limit_cycles; out.kept = seps.kept; out.valid = bd.valid; out.cuts = bd.stats.non_disk_cuts;
  // the cut rule's field lines: each end is on the boundary (a zero barycentric coordinate on a border edge) or
  // exactly on a point of the polyline it is a T-junction with
  std::size_t cut_lines = 0, cut_ends_ok = 0;
  auto on_polyline = [&](const CFQM::Separatrix<Mesh>& o, const Point_3& p) {
    for(const auto& q : o.points) if(q == p) return true;
    return false;
  };
  auto on_border = [&](const CFQM::Separatrix<Mesh>& c, std::size_t i) {
    for(auto h : CGAL::halfedges_around_face(m.halfedge(c.faces[i]), m))
      if(m.is_border(m.opposite(h)) && CGAL::squared_distance(K::Segment_3(m.point(m.source(h)), m.point(m.target(h))), c.points[i]) < 1e-20) return true;
    return false;
  };
  for(const auto& c : seps.separatrices)
  {
    if(!c.cut) continue;
    ++cut_lines;
    const bool start_ok = c.start_kind == CFQM::Separatrix_end_kind::BOUNDARY ? on_border(c, 0)
                        : c.start_kind == CFQM::Separatrix_end_kind::T_JUNCTION && on_polyline(seps.separatrices[c.start_index], c.points.front());
    const bool end_ok = c.end_kind == CFQM::Separatrix_end_kind::BOUNDARY ? on_border(c, c.points.size() - 1)
                      : c.end_kind == CFQM::Separatrix_end_kind::T_JUNCTION && on_polyline(seps.separatrices[c.end_index], c.points.back());
    if(start_ok && end_ok) ++cut_ends_ok;
  }
  check(cut_lines == bd.stats.non_disk_cuts && cut_ends_ok == cut_lines,
        name + ": " + std::to_string(cut_lines) + " cut lines, each starting and ending on the boundary or on the curve it meets");
  return out;
}

static Mesh moved(const Mesh& m)
{
  // a rotation about (1, 2, 2)/3 by 0.7 rad, scaling by 2.5 and a translation
  Mesh r = m;
  const double ang = 0.7, c = std::cos(ang), s = std::sin(ang);
  const double ux = 1. / 3., uy = 2. / 3., uz = 2. / 3.;
  for(auto v : r.vertices())
  {
    const Point_3 p = r.point(v);
    const double d = ux * p.x() + uy * p.y() + uz * p.z();
    const double cx = uy * p.z() - uz * p.y(), cy = uz * p.x() - ux * p.z(), cz = ux * p.y() - uy * p.x();
    const double x = p.x() * c + cx * s + ux * d * (1 - c), y = p.y() * c + cy * s + uy * d * (1 - c), z = p.z() * c + cz * s + uz * d * (1 - c);
    r.point(v) = Point_3(2.5 * x + 3., 2.5 * y - 1., 2.5 * z + 0.5);
  }
  return r;
}

// cancel_boundary_dipoles() on hand-made singularities: a +1/4 / -1/4 pair whose patches overlap with the -1/4 on
// the boundary (inactive) is cancelled; the same pair with both inside, a pair of equal indices, a pair too far
// apart and a pair with a merged singularity are not; each singularity is in one pair at most (closest first)
static void dipole_cancellation()
{
  std::cout << "== dipoles at the boundary (hand-made singularities)" << std::endl;
  typedef CFQM::Singularity<Mesh> S;
  std::vector<S> s(9);
  const int q[9] = { 1, -1, 1, -1, 1, 1, -1, 1, -1 };
  for(int i = 0; i < 9; ++i) s[std::size_t(i)].index_quarters = q[i];
  const std::vector<CFQM::internal::V2> pos = {
    { 0., 0. }, { 1., 0. },      // 0, 1: +1/4 inside, -1/4 on the boundary, 1 apart: cancelled
    { 5., 0. }, { 5.5, 0. },     // 2, 3: both inside: kept
    { 10., 0. }, { 10.5, 0. },   // 4, 5: +1/4 and +1/4 (5 on the boundary): kept
    { 20., 0. },                 // 6: -1/4 on the boundary, 4 away from 7: kept
    { 24., 0. },                 // 7: +1/4 inside
    { -0.8, 0. } };              // 8: -1/4 on the boundary, 0.8 from 0 (closer than 1): 0 pairs with 8, 1 is left
  const std::vector<double> capture(9, 0.6);
  std::vector<int> merged(9, -1);
  std::vector<char> active = { 1, 0, 1, 1, 1, 0, 0, 1, 0 };
  const auto pairs = CFQM::internal::cancel_boundary_dipoles(s, pos, capture, merged, active);
  check(pairs.size() == 1 && pairs[0] == std::make_pair(std::size_t(0), std::size_t(8)),
        "dipoles: only the closest +1/4 / boundary -1/4 pair with overlapping patches is cancelled");
  check(!active[0] && !active[8] && active[2] && active[3] && active[4] && active[7], "dipoles: the cancelled pair is inactive, the others as they were");
  merged[8] = 0; // merged with a corner: not a candidate, 0 pairs with 1 instead
  active = { 1, 0, 1, 1, 1, 0, 0, 1, 0 };
  const auto pairs2 = CFQM::internal::cancel_boundary_dipoles(s, pos, capture, merged, active);
  check(pairs2.size() == 1 && pairs2[0] == std::make_pair(std::size_t(0), std::size_t(1)), "dipoles: a singularity merged with a corner is not cancelled");
}

// drop_folded_feature_spurs() on hand-marked flags of a flat fan: center O, an inner ring of rays at 0, 20, 70, 120,
// ..., 320 degrees (lengths 1, 0.6 at 20 degrees, 0.8 at 70), an outer ring at radius 2 (the border). A crease from
// the border along 0 degrees to O with a spur back at 20 degrees: the spur goes, the crease stays; the same spur at
// 70 degrees (no fold: a sector above 45) stays; two dangling arms 20 degrees apart: the shorter goes; the caller's
// own marks are never dropped.
static void folded_feature_spurs()
{
  std::cout << "== folded feature spurs (hand-marked fan)" << std::endl;
  const std::vector<double> angle = { 0., 20., 70., 120., 170., 220., 270., 320. }, inner = { 1., 0.6, 0.8, 1., 1., 1., 1., 1. };
  Mesh m;
  const Mesh::Vertex_index o = m.add_vertex(Point_3(0., 0., 0.));
  std::vector<Mesh::Vertex_index> r, R;
  for(std::size_t i = 0; i < angle.size(); ++i)
  {
    const double a = angle[i] * CGAL_PI / 180.;
    r.push_back(m.add_vertex(Point_3(inner[i] * std::cos(a), inner[i] * std::sin(a), 0.)));
    R.push_back(m.add_vertex(Point_3(2. * std::cos(a), 2. * std::sin(a), 0.)));
  }
  const std::size_t n = angle.size();
  for(std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = (i + 1) % n;
    m.add_face(o, r[i], r[j]);
    m.add_face(r[i], R[i], R[j]);
    m.add_face(r[i], R[j], r[j]);
  }
  check(CGAL::is_valid_polygon_mesh(m) && m.number_of_faces() == 3 * n, "spurs: the fan is a valid mesh");
  auto edge_of = [&](Mesh::Vertex_index a, Mesh::Vertex_index b) { return m.edge(m.halfedge(a, b)).idx(); };
  auto marks = [&](const std::vector<std::pair<Mesh::Vertex_index, Mesh::Vertex_index> >& es) {
    std::vector<char> f(m.number_of_edges(), 0);
    for(const auto& e : es) f[edge_of(e.first, e.second)] = 1;
    return f;
  };
  const auto crease_and = [&](std::size_t spur) { return marks({ { R[0], r[0] }, { r[0], o }, { o, r[spur] } }); };
  std::vector<char> f = crease_and(1);
  CFQM::internal::drop_folded_feature_spurs(m, m.points(), f, std::vector<char>());
  check(!f[edge_of(o, r[1])] && f[edge_of(o, r[0])] && f[edge_of(r[0], R[0])], "spurs: a spur folded back at 20 degrees is dropped, the crease kept");
  f = crease_and(2);
  CFQM::internal::drop_folded_feature_spurs(m, m.points(), f, std::vector<char>());
  check(f == crease_and(2), "spurs: a branch at 70 degrees is no fold: kept");
  f = marks({ { o, r[0] }, { o, r[1] } });
  CFQM::internal::drop_folded_feature_spurs(m, m.points(), f, std::vector<char>());
  check(f[edge_of(o, r[0])] && !f[edge_of(o, r[1])], "spurs: of two dangling arms folded on each other the shorter one is dropped");
  f = crease_and(1);
  CFQM::internal::drop_folded_feature_spurs(m, m.points(), f, f);
  check(f == crease_and(1), "spurs: edges the caller marked are not dropped");
}

// face.poly triangulated at size 5.8 (as `cfqm blocks --size 5.8` does): the field puts a -1/4 singularity 5 below the
// 127-degree top corner, 1.25 coherence lengths (the mean edge length) but 1.5 of its own face's sizes (the mesh is
// finer at the corner), so it was not merged with the corner: its curves to the two walls beside the corner cut
// three-cornered blocks and it touched 4 blocks. The merge radius is 1.5 coherence lengths at least: the singularity
// is merged (the corner gets valence 2), and the pipeline's decomposition (first try, then the boundary-node retry)
// must be valid, every block four-sided, tiling the domain
static void face_top_corner_merge()
{
  std::cout << "== face.poly at size 5.8 (top corner's singularity)" << std::endl;
  Mesh m;
  CFQM::triangulate_planar_domain(CFQM::IO::read_poly<K>("data/public/face.poly"), m, CFQM::parameters::target_edge_length(5.8));
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
  CFQM::compute_cross_field(m, field);
  const auto sings = CFQM::detect_singularities(m, field);
  const auto dom = CFQM::analyze_domain(m);
  int top = -1;
  for(std::size_t c = 0; c < dom.corners.size(); ++c)
    if(std::abs(dom.corners[c].angle_degrees - 127.) < 2. && (top < 0 || dom.corners[c].position.y() > dom.corners[std::size_t(top)].position.y()))
      top = int(c);
  check(top >= 0, "face.poly 5.8: the 127-degree top corner is found");
  if(top < 0) return;
  auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
  BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
  CFQM::retry_with_boundary_nodes(m, field, sings, dom.corners, seps, bd);
  int near = -1; double dn = 0.;
  for(std::size_t k = 0; k < sings.size(); ++k)
  {
    if(sings[k].index_quarters != -1) continue;
    const double d = std::sqrt(CGAL::squared_distance(sings[k].position, dom.corners[std::size_t(top)].position));
    if(near < 0 || d < dn) { near = int(k); dn = d; }
  }
  check(near >= 0, "face.poly 5.8: a -1/4 singularity below the top corner");
  if(near < 0) return;
  std::cout << "    -1/4 singularity " << near << " at " << dn << " from the top corner (patch radius "
            << seps.patch_radius[std::size_t(near)] << "), corner valence " << seps.corner_valence[std::size_t(top)] << "; "
            << bd.blocks.size() << " blocks" << (bd.stats.boundary_node_retry ? " (second try)" : "") << (bd.valid ? ", valid" : ": " + bd.message) << std::endl;
  check(seps.singularity_corner[std::size_t(near)] == top && seps.corner_valence[std::size_t(top)] == 2,
        "face.poly 5.8: the -1/4 singularity below the top corner is merged with it (valence 2)");
  check_structure("face.poly 5.8", m, bd, true);
}

#ifdef CFQM_SHARED_DIR
// The pipeline's decomposition of a surface with the default parameters (field, singularities, separatrices, blocks)
static BD surface_blocks(Mesh& m, CFQM::Separatrix_set<Mesh>& seps)
{
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
  CFQM::compute_cross_field(m, field);
  const auto sings = CFQM::detect_singularities(m, field);
  const auto dom = CFQM::analyze_domain(m);
  seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
  return CFQM::build_block_decomposition(m, seps, sings, dom.corners);
}

// A public surface of the team folder (path under data/public/surfaces), read into m; false (and a note) without it
static bool read_public_surface(const std::string& path, const std::string& what, Mesh& m)
{
  const std::filesystem::path f = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "public" / "surfaces" / path;
  if(std::filesystem::exists(f)) CFQM::IO::read_triangle_mesh(f.string(), m);
  if(m.is_empty()) { std::cout << "(" << f.filename().string() << ": no team data folder, skipped)" << std::endl; return false; }
  std::cout << "== public surface " << f.filename().string() << " (" << what << ")" << std::endl;
  return true;
}
#endif

// A sharp feature chain that ends inside a surface (a crease fading out; geometry-central's coarse cat_head has two,
// read from the team folder when it is there) is not a curve of the graph past the last curve that meets it: its
// loose end was a node of degree 1 and the piece a slit that left its block a non-disk. No curve of the decomposition
// that follows a sharp feature ends at a node of degree 1 (cat_head: 18 blocks, 4 invalid, with the slits; 9 and 4
// without them, the invalid ones now from loose separatrix ends the repair's removals leave).
static void surface_loose_feature_ends()
{
#ifdef CFQM_SHARED_DIR
  Mesh m;
  if(!read_public_surface("geometry-central/cat_head.obj", "loose sharp-feature ends", m)) return;
  CFQM::Separatrix_set<Mesh> seps;
  const BD bd = surface_blocks(m, seps);
  std::size_t feature_curves = 0, loose = 0;
  for(const auto& c : bd.curves)
  {
    if(!c.sharp_feature) continue;
    ++feature_curves;
    for(std::size_t n : { c.source, c.target }) if(bd.nodes[n].degree == 1) ++loose;
  }
  double area = 0., surface = 0.;
  for(const auto& b : bd.blocks) area += b.area;
  for(auto f : m.faces())
  {
    const auto h = m.halfedge(f);
    surface += std::sqrt(CGAL::squared_area(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h)))));
  }
  check(feature_curves > 0 && loose == 0 && std::abs(area - surface) < 1e-9 * surface,
        "cat_head: " + std::to_string(feature_curves) + " curves along sharp features, " + std::to_string(loose) +
        " ends of them at a node of degree 1; " + std::to_string(bd.blocks.size()) + " blocks tile the surface");
#endif
}

// The repair's ride-on (build_surface_block_decomposition()): the triangular-block repair removes curves that others
// end on at T-junctions (motorcycle stops, cut limit cycles); each of those then hung free, a slit that left its
// block a non-disk (pinched, a loose end of degree 1). A try whose repair made such a block is built again with the
// loose curves riding on along the field to the next curve, and kept when it is better after the polygon split.
// face.off (geometry-processing-package, MIT; read from the team folder when it is there): 210 blocks, 14 invalid
// on 2bc0312 without the ride-on, 10 with it (the blocks tile the surface, Euler's relation holds).
static void surface_repair_ride_on()
{
#ifdef CFQM_SHARED_DIR
  Mesh m;
  if(!read_public_surface("geometry-processing-package/face.off", "curves left loose by the repair ride on", m)) return;
  CFQM::Separatrix_set<Mesh> seps;
  const BD bd = surface_blocks(m, seps);
  std::size_t invalid = 0;
  for(const auto& b : bd.blocks) if(!b.is_valid()) ++invalid;
  check(bd.euler_relation_holds() && invalid <= 10,
        "face.off: " + std::to_string(invalid) + " invalid blocks of " + std::to_string(bd.blocks.size()) +
        " (14 of 210 without the ride-on), Euler's relation " + (bd.euler_relation_holds() ? "holds" : "fails"));
#endif
}

// The cut rule on a surface with sharp features (the team's Directional "Chassis upright" CAD part, closed, genus 2,
// 2796 triangles, almost half its edges sharp; read from the team folder when it is there, no licence to ship it).
// A block that is not a disk is cut by field lines started in the middle of pieces of its boundary; a start on a
// sharp feature edge must lie on that edge (a T-junction on the feature piece), not a rounding residue inside the
// face beside it, where the cut's first point was a loose end (an END node) and the block it should cut stayed a
// non-disk: 37 such ends and 51 invalid blocks before, none and 26 after.
static void surface_cuts_start_on_features()
{
#ifdef CFQM_SHARED_DIR
  Mesh m;
  if(!read_public_surface("Directional/Chassis_-_upright_f_l-1_front_upright-1_B9-1.off", "cuts starting on sharp features", m)) return;
  CFQM::Separatrix_set<Mesh> seps;
  const BD bd = surface_blocks(m, seps);
  std::size_t cuts = 0, loose = 0, invalid = 0;
  for(const auto& s : seps.separatrices) if(s.kept() && s.cut) ++cuts;
  for(const auto& c : bd.curves)
  {
    if(c.separatrix < 0 || !seps.separatrices[std::size_t(c.separatrix)].cut) continue;
    for(std::size_t n : { c.source, c.target }) if(bd.nodes[n].kind == CFQM::Block_node_kind::END) ++loose;
  }
  for(const auto& b : bd.blocks) if(!b.is_valid()) ++invalid;
  check(cuts > 0 && loose == 0, "Chassis upright: " + std::to_string(cuts) + " cuts, " + std::to_string(loose) +
                                " of their ends loose (no node of the graph)");
  check(invalid < 40, "Chassis upright: " + std::to_string(invalid) + " invalid blocks of " + std::to_string(bd.blocks.size()) +
                      " (51 when the cuts started beside the features)");
#endif
}

// A border corner that no separatrix reaches is a block corner exactly when its ideal valence is 1 (under 135
// degrees), as the field and the tracing see it (libigl's face mask, read from the team folder when it is there: its
// noisy border has many corners of 135 to 150 degrees, valence 2, which the angle test alone took for block corners,
// leaving five-cornered blocks: 38 invalid blocks of 147 before, 30 after, with the two-cornered repair below).
static void surface_flat_border_corners()
{
#ifdef CFQM_SHARED_DIR
  Mesh m;
  if(!read_public_surface("geometry-processing-package/face.off", "border corners of valence 2", m)) return;
  CFQM::Separatrix_set<Mesh> seps;
  const BD bd = surface_blocks(m, seps);
  const auto dom = CFQM::analyze_domain(m);
  std::size_t seen = 0, wrong = 0, invalid = 0;
  for(const auto& b : bd.blocks)
  {
    if(!b.is_valid()) ++invalid;
    for(std::size_t n : b.boundary_nodes)
    {
      const auto& N = bd.nodes[n];
      if(N.kind != CFQM::Block_node_kind::CORNER || N.degree != 2 || N.corner < 0 || std::size_t(N.corner) >= dom.corners.size()) continue;
      ++seen;
      const bool corner = std::count(b.corners.begin(), b.corners.end(), n) > 0;
      if(corner != (dom.corners[std::size_t(N.corner)].ideal_valence == 1)) ++wrong;
    }
  }
  check(seen > 0 && wrong == 0, "face.off: " + std::to_string(seen) + " border corners without separatrix, " + std::to_string(wrong) +
                                " of them block corners against their ideal valence");
  check(invalid < 38, "face.off: " + std::to_string(invalid) + " invalid blocks of " + std::to_string(bd.blocks.size()) + " (38 before)");
#endif
}

// Two-cornered blocks between two separatrices (one field line traced twice, from a singularity and from a corner,
// touching itself at shared mesh vertices where no crossing test sees it) are repaired like triangular blocks
// (Directional's modular universal joint, read from the team folder when it is there: 9 such slivers between two
// curves, 12 invalid blocks of 64 before; none and 2 after).
static void surface_two_cornered_slivers()
{
#ifdef CFQM_SHARED_DIR
  Mesh m;
  if(!read_public_surface("Directional/modular_universal_joint.off", "two-cornered slivers", m)) return;
  CFQM::Separatrix_set<Mesh> seps;
  const BD bd = surface_blocks(m, seps);
  // the curves of each block's boundary: from the triangulation's edges that are curve edges
  auto key = [](std::size_t a, std::size_t b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); };
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> curve_of;
  for(std::size_t c = 0; c < bd.curves.size(); ++c)
    for(std::size_t i = 0; i + 1 < bd.curves[c].vertices.size(); ++i)
      curve_of[key(std::size_t(bd.curves[c].vertices[i]), std::size_t(bd.curves[c].vertices[i + 1]))] = c;
  std::vector<std::set<int> > seps_of(bd.blocks.size());
  std::vector<char> other(bd.blocks.size(), 0);
  const auto& M = bd.triangulation;
  for(auto f : M.faces())
    for(auto h : CGAL::halfedges_around_face(M.halfedge(f), M))
    {
      const auto it = curve_of.find(key(std::size_t(M.source(h).idx()), std::size_t(M.target(h).idx())));
      if(it == curve_of.end()) continue;
      const int s = bd.curves[it->second].separatrix;
      if(s >= 0) seps_of[std::size_t(bd.face_block[f.idx()])].insert(s);
      else other[std::size_t(bd.face_block[f.idx()])] = 1;
    }
  std::size_t slivers = 0, invalid = 0;
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    if(!bd.blocks[b].is_valid()) ++invalid;
    if(bd.blocks[b].is_disk && bd.blocks[b].corners.size() == 2 && !other[b] && seps_of[b].size() == 2) ++slivers;
  }
  check(slivers == 0, "modular_universal_joint: " + std::to_string(slivers) + " two-cornered blocks between two separatrices");
  check(invalid < 12, "modular_universal_joint: " + std::to_string(invalid) + " invalid blocks of " + std::to_string(bd.blocks.size()) + " (12 before)");
#endif
}

// The turn scan (internal/field_turn_scan.h, cfqm --turn-scan) on the bench sphere, a closed surface without sharp
// edges whose field's global orientation is free: the kept turn's decomposition is valid, has no more blocks than the
// solved field's, is written back into the field, and is found again from the field turned beforehand by a small
// angle (the scan does not depend on which member of the family the solver returned). Not applicable, and the field
// left as it is, on the hemisphere (it has a border).
static void turn_scan()
{
  std::filesystem::path bench = "data/bench/surfaces";
#ifdef CFQM_SHARED_DIR
  if(!std::filesystem::is_directory(bench)) bench = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "bench" / "surfaces";
#endif
  std::cout << "== turn scan: surface sphere/small.off" << std::endl;
  const auto np = CFQM::parameters::sharp_edge_angle(60.).feature_angle(30.);
  Mesh m;
  if(!CGAL::IO::read_polygon_mesh((bench / "sphere" / "small.off").string(), m) || m.is_empty()) { check(false, "turn scan: read the sphere"); return; }
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:turn_scan_field", std::complex<double>(0., 0.)).first;
  CFQM::compute_cross_field(m, field, np);
  std::vector<std::complex<double> > base;
  for(Edge_index e : edges(m)) base.push_back(field[e]);
  auto blocks_of = [&](bool& valid) {
    const auto an = CFQM::analyze_domain(m, np);
    const auto sg = CFQM::detect_singularities(m, field, np);
    CFQM::Separatrix_set<Mesh> sp = CFQM::trace_separatrices(m, field, sg, an.corners, np);
    const BD bd = CFQM::build_block_decomposition(m, sp, sg, an.corners, np);
    valid = bd.valid;
    return bd.blocks.size();
  };
  bool valid0 = false;
  const std::size_t blocks0 = blocks_of(valid0);
  const std::size_t K = 12;
  const CFQM::internal::Turn_scan_result r = CFQM::internal::scan_field_turns(m, field, K, np);
  std::cout << "  unturned " << blocks0 << " blocks (valid " << valid0 << "), kept turn " << r.degrees << " degrees: "
            << r.blocks << " blocks (valid " << r.valid << ")" << std::endl;
  check(r.applicable && r.entries.size() == K && r.valid, "turn scan, sphere: applicable, " + std::to_string(K) + " turns, the kept one valid");
  check(!valid0 || r.blocks <= blocks0, "turn scan, sphere: no more blocks than the unturned field (" + std::to_string(r.blocks) +
                                        " <= " + std::to_string(blocks0) + ")");
  bool valid_back = false;
  const std::size_t blocks_back = blocks_of(valid_back);
  check(blocks_back == r.blocks && valid_back == r.valid, "turn scan, sphere: the kept turn is written back into the field");
  const std::complex<double> w = std::polar(1., 4. * double(r.chosen) * 90. / double(K) * CGAL_PI / 180.);
  bool same = true;
  std::size_t i = 0;
  for(Edge_index e : edges(m)) same = same && std::abs(field[e] - base[i++] * w) < 1e-12;
  check(same, "turn scan, sphere: the field written back is the solved one turned by the kept angle");

  // the same scan from the field turned beforehand by 0.5 degree
  i = 0;
  for(Edge_index e : edges(m)) field[e] = base[i++] * std::polar(1., 4. * 0.5 * CGAL_PI / 180.);
  const CFQM::internal::Turn_scan_result r2 = CFQM::internal::scan_field_turns(m, field, K, np);
  check(r2.valid && r2.blocks == r.blocks, "turn scan, sphere: the same result from the field turned by 0.5 degree (" +
                                           std::to_string(r2.blocks) + " blocks at " + std::to_string(r2.degrees) + " degrees)");

  Mesh h;
  if(!CGAL::IO::read_polygon_mesh((bench / "hemisphere" / "small.off").string(), h) || h.is_empty()) { check(false, "turn scan: read the hemisphere"); return; }
  Field_map hf = h.add_property_map<Edge_index, std::complex<double> >("e:turn_scan_field", std::complex<double>(0.3, 0.4)).first;
  const CFQM::internal::Turn_scan_result rh = CFQM::internal::scan_field_turns(h, hf, K, np);
  bool untouched = true;
  for(Edge_index e : edges(h)) untouched = untouched && hf[e] == std::complex<double>(0.3, 0.4);
  check(!rh.applicable && rh.entries.empty() && untouched, "turn scan, hemisphere (a border): not applicable, the field left as it is");
}

// The polygon split rule (internal/polygon_block_split.h, named parameter split_polygonal_blocks) on geometry-central's
// cat_head (shipped in data/public): without it some blocks are disks with 3 corners; with it every block is a
// four-sided disk, the blocks tile the surface (areas, every triangle of the triangulation in one block), Euler's
// relation holds, one block split per n-cornered disk before, and each centre node ends n curves (n of its block).
static void surface_polygon_split()
{
  std::cout << "== polygon split rule: cat_head.obj" << std::endl;
  Mesh m;
  CFQM::IO::read_triangle_mesh("data/public/cat_head.obj", m);
  if(m.is_empty()) { check(false, "cat_head.obj: read"); return; }
  Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
  CFQM::compute_cross_field(m, field);
  const auto sings = CFQM::detect_singularities(m, field);
  const auto dom = CFQM::analyze_domain(m);
  const CFQM::Separatrix_set<Mesh> seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
  const BD off = CFQM::build_block_decomposition(m, seps, sings, dom.corners, CFQM::parameters::split_polygonal_blocks(false));
  const BD on = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
  std::multiset<std::size_t> polygons, three;
  for(const auto& b : off.blocks)
    if(b.is_disk && (b.corners.size() == 3 || (b.corners.size() >= 5 && b.corners.size() <= 8))) polygons.insert(b.corners.size());
  check(!off.valid && polygons.count(3) > 0 && off.stats.polygon_blocks_split == 0,
        "cat_head, rule off: " + std::to_string(polygons.count(3)) + " three-cornered disk blocks of " +
        std::to_string(off.blocks.size()) + ", invalid");
  bool all_four = !on.blocks.empty();
  for(const auto& b : on.blocks) all_four = all_four && b.is_valid() && b.sides[0].size() && b.sides[1].size() && b.sides[2].size() && b.sides[3].size();
  check(on.valid && all_four, "cat_head, rule on: valid, all " + std::to_string(on.blocks.size()) + " blocks four-sided disks (" + on.message + ")");
  check(on.stats.polygon_blocks_split == polygons.size() && on.blocks.size() == off.blocks.size() + [&] {
          std::size_t extra = 0; for(std::size_t n : polygons) extra += n - 1; return extra; }(),
        "cat_head: " + std::to_string(on.stats.polygon_blocks_split) + " blocks split, one per n-cornered disk, each into n");
  double surface = 0., sum = 0.;
  for(auto f : m.faces())
  {
    const auto h = m.halfedge(f);
    surface += std::sqrt(CGAL::squared_area(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h)))));
  }
  for(const auto& b : on.blocks) sum += b.area;
  std::vector<double> fa(on.blocks.size(), 0.);
  bool tiled = on.face_block.size() == on.triangulation.number_of_faces();
  const auto& T = on.triangulation;
  for(auto f : T.faces())
  {
    const int b = f.idx() < on.face_block.size() ? on.face_block[f.idx()] : -1;
    if(b < 0 || std::size_t(b) >= on.blocks.size()) { tiled = false; continue; }
    const auto h = T.halfedge(f);
    fa[std::size_t(b)] += std::sqrt(CGAL::squared_area(T.point(T.source(h)), T.point(T.target(h)), T.point(T.target(T.next(h)))));
  }
  for(std::size_t b = 0; b < on.blocks.size(); ++b) tiled = tiled && std::abs(fa[b] - on.blocks[b].area) <= 1e-9 * surface;
  check(tiled && std::abs(sum - surface) <= 1e-9 * surface && std::abs(on.area - surface) <= 1e-9 * surface,
        "cat_head: the blocks tile the surface (area " + std::to_string(sum) + " = " + std::to_string(surface) + ", each triangle in one block)");
  check(on.euler_relation_holds() && off.euler_relation_holds(), "cat_head: Euler's relation holds with and without the rule");
  std::multiset<std::size_t> centres;
  bool ends_ok = true;
  for(std::size_t n = 0; n < on.nodes.size(); ++n)
  {
    if(on.nodes[n].kind != CFQM::Block_node_kind::SPLIT_CENTRE) continue;
    std::size_t ends = 0;
    for(const auto& c : on.curves) ends += (c.source == n ? 1 : 0) + (c.target == n ? 1 : 0);
    ends_ok = ends_ok && ends == std::size_t(on.nodes[n].degree);
    centres.insert(ends);
  }
  check(ends_ok && centres == polygons, "cat_head: " + std::to_string(centres.size()) + " centre nodes, each ending n curves (n of its block)");
  // the curves are edge chains of the triangulation, the spokes neither separatrices nor boundary
  bool chains = true;
  for(const auto& c : on.curves)
  {
    chains = chains && c.vertices.size() == c.points.size() && c.vertices.size() >= 2 &&
             c.vertices.front() == on.nodes[c.source].vertex && c.vertices.back() == on.nodes[c.target].vertex;
    for(std::size_t i = 0; chains && i + 1 < c.vertices.size(); ++i)
      chains = T.halfedge(Mesh::Vertex_index(Mesh::size_type(c.vertices[i])), Mesh::Vertex_index(Mesh::size_type(c.vertices[i + 1]))) != Mesh::null_halfedge();
    if(on.nodes[c.source].kind == CFQM::Block_node_kind::SPLIT_CENTRE) chains = chains && c.separatrix < 0 && c.boundary_loop < 0;
  }
  check(chains, "cat_head: every curve a chain of triangulation edges between its nodes");
  const BD again = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
  bool same = again.blocks.size() == on.blocks.size() && again.curves.size() == on.curves.size() && again.face_block == on.face_block;
  for(std::size_t c = 0; same && c < on.curves.size(); ++c) same = again.curves[c].vertices == on.curves[c].vertices;
  check(same, "cat_head: the split is deterministic");
}

int main()
{
  std::cout << std::boolalpha;
  const auto t_start = std::chrono::steady_clock::now();
  dipole_cancellation();
  folded_feature_spurs();
  face_top_corner_merge();
  surface_cuts_start_on_features();
  surface_loose_feature_ends();
  surface_repair_ride_on();
  surface_flat_border_corners();
  surface_two_cornered_slivers();
  surface_polygon_split();

  // ---------------------------------------------------------------- basic domains
  std::cout << "== unit square" << std::endl;
  const Mesh square = make_mesh({ rectangle(0, 0, 1, 1) }, 0.07);
  run("square", square, 1, 0, 0);

  std::cout << "== L-shape [0,2]^2 minus [1,2]^2" << std::endl;
  const Mesh lshape = make_mesh({ { Point_2(0, 0), Point_2(2, 0), Point_2(2, 1), Point_2(1, 1), Point_2(1, 2), Point_2(0, 2) } }, 0.12);
  const Summary ls = run("L-shape", lshape, 3, 0, 2);

  std::cout << "== unit disk (160-gon)" << std::endl;
  const Mesh disk = make_mesh({ circle(0, 0, 1, 1, 160) }, 0.08);
  const Summary dk = run("disk", disk, 5, 4, 8);
  check(dk.traced == 12 && dk.redundant == 4, "disk: 12 separatrices traced (3 per +1/4 singularity), 4 redundant removed");

  for(double e : { 0.71, 0.95 })
  {
    std::cout << "== ellipse e = " << e << std::endl;
    const double b = std::sqrt(1. - e * e);
    const Mesh ell = make_mesh({ circle(0, 0, 1, b, 160) }, 0.08 * (e > 0.9 ? 0.6 : 1.));
    run("ellipse " + std::to_string(e), ell, -1, -1, -1);
  }

  std::cout << "== square with a hole" << std::endl;
  const Mesh sqh = make_mesh({ rectangle(0, 0, 1, 1), circle(0.5, 0.5, 0.2, 0.2, 48, true) }, 0.05);
  run("square with hole", sqh, -1, -1, -1);

  // an annulus: the field turns with the boundary and has no singularity, so no separatrix starts anywhere and the
  // domain is one ring-shaped block; the planar cut rule adds two field lines from the outer circle to the inner one
  std::cout << "== annulus (cut rule)" << std::endl;
  const Mesh ring = make_mesh({ circle(0, 0, 1, 1, 96), circle(0, 0, 0.5, 0.5, 48, true) }, 0.06);
  run("annulus", ring, 2, 0, 2);

  std::cout << "== plate with 4 holes" << std::endl;
  const Mesh plate = make_mesh({ rectangle(0, 0, 4, 2), circle(0.80, 0.70, 0.30, 0.30, 40, true), circle(1.90, 1.25, 0.40, 0.40, 48, true),
                                 circle(2.95, 0.60, 0.25, 0.25, 36, true), circle(3.30, 1.40, 0.30, 0.30, 40, true) }, 0.1);
  const Summary pl = run("plate4holes", plate, -1, 16, -1);

  // ---------------------------------------------------------------- invariance
  std::cout << "== rigid motions and scaling" << std::endl;
  {
    const Summary d2 = run("disk rotated/scaled/translated", transformed(disk, 0.7, 2.5, 3., -1.), int(dk.blocks), int(dk.singularities), int(dk.kept));
    check(d2.traced == dk.traced, "disk transformed: same number of traced separatrices");
    const Summary l2 = run("L-shape rotated/scaled/translated", transformed(lshape, -1.1, 0.3, -5., 2.), int(ls.blocks), 0, int(ls.kept));
    (void)l2;
    const Summary p2 = run("plate4holes rotated/scaled/translated", transformed(plate, 2.0, 1.7, 10., 4.), int(pl.blocks), int(pl.singularities), int(pl.kept));
    check(p2.traced == pl.traced && p2.redundant == pl.redundant, "plate4holes transformed: same traced and redundant counts");
  }

  // exploration only (CFQM_BLOCKS_SWEEP set): other mesh sizes, nothing asserted beyond the structure
  if(std::getenv("CFQM_BLOCKS_SWEEP"))
    for(double f : { 0.6, 0.8, 1.25, 1.5 })
    {
      run("sweep disk h x" + std::to_string(f), make_mesh({ circle(0, 0, 1, 1, 160) }, 0.08 * f), -1, -1, -1, false);
      run("sweep ellipse .95 h x" + std::to_string(f), make_mesh({ circle(0, 0, 1, std::sqrt(1 - 0.95 * 0.95), 160) }, 0.048 * f), -1, -1, -1, false);
      run("sweep square hole h x" + std::to_string(f), make_mesh({ rectangle(0, 0, 1, 1), circle(0.5, 0.5, 0.2, 0.2, 48, true) }, 0.05 * f), -1, -1, -1, false);
      run("sweep plate4holes h x" + std::to_string(f), make_mesh({ rectangle(0, 0, 4, 2), circle(0.80, 0.70, 0.30, 0.30, 40, true), circle(1.90, 1.25, 0.40, 0.40, 48, true),
                                 circle(2.95, 0.60, 0.25, 0.25, 36, true), circle(3.30, 1.40, 0.30, 0.30, 40, true) }, 0.1 * f), -1, -1, -1, false);
    }

  // ---------------------------------------------------------------- limit cycle
  // A synthetic field on [-2,2]^2 minus the disk of radius 0.5: the cross is the tangent of the circles
  // rotated by beta(r) = 0.5 (r - 1) (clamped to 0.6), so the counterclockwise streamlines spiral onto the
  // circle r = 1 and never reach a singularity or the boundary. A synthetic seed of index 0 at (1.5, 0)
  // starts 4 separatrices; the counterclockwise one is a limit cycle, cut where it crosses the inward one.
  std::cout << "== limit cycle (synthetic spiral field)" << std::endl;
  {
    Mesh ann = make_mesh({ rectangle(-2, -2, 2, 2), circle(0, 0, 0.5, 0.5, 48, true) }, 0.15);
    Field_map f = ann.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
    for(auto e : ann.edges())
    {
      const auto h = ann.halfedge(e);
      const Point_3 a = ann.point(ann.source(h)), b = ann.point(ann.target(h));
      const double mx = 0.5 * (a.x() + b.x()), my = 0.5 * (a.y() + b.y());
      const double r = std::sqrt(mx * mx + my * my), phi = std::atan2(my, mx);
      const double beta = std::max(-0.6, std::min(0.6, 0.5 * (r - 1.)));
      const double theta = phi + CGAL_PI / 2. + beta;
      const double alpha = std::atan2(b.y() - a.y(), b.x() - a.x());
      f[e] = std::polar(1., 4. * (theta - alpha));
    }
    CFQM::Singularity<Mesh> seed;
    seed.position = Point_3(1.5, 0., 0.);
    seed.index_quarters = 0;
    seed.face = PMP::locate(seed.position, ann).first;
    seed.critical_faces.push_back(seed.face);
    std::vector<CFQM::Singularity<Mesh> > seeds(1, seed);
    const auto dom = CFQM::analyze_domain(ann);
    auto seps = CFQM::trace_separatrices(ann, f, seeds, dom.corners);
    const CFQM::Separatrix_set<Mesh>& cseps = seps; // the overload that leaves the set unchanged
    BD bd = CFQM::build_block_decomposition(ann, cseps, seeds, dom.corners);
    dump_svg("limit_cycle", bd, seeds);
    std::cout << "limit cycle fixture: " << seps.traced << " traced, " << seps.limit_cycles << " limit cycles, "
              << seps.limit_cycles_cut << " cut, " << seps.limit_cycles_removed << " removed, " << bd.blocks.size() << " blocks, "
              << bd.stats.t_junctions << " T-junctions" << (bd.valid ? "" : ", not all blocks four-sided: " + bd.message) << std::endl;
    for(const auto& w : seps.warnings) std::cout << "    warning: " << w << std::endl;
    check(seps.traced == 4, "limit cycle: 4 separatrices from the index-0 seed");
    check(seps.limit_cycles >= 1, "limit cycle: detected (" + std::to_string(seps.limit_cycles) + ")");
    check(seps.limit_cycles_cut == seps.limit_cycles, "limit cycle: every limit cycle cut at a T-junction");
    bool ends_on_other = true;
    for(const auto& s : seps.separatrices)
      if(s.limit_cycle && s.end_kind != CFQM::Separatrix_end_kind::T_JUNCTION) ends_on_other = false;
    check(ends_on_other, "limit cycle: the cut separatrix ends at a T-junction");
    bool tnode = false;
    for(const auto& n : bd.nodes) if(n.kind == CFQM::Block_node_kind::T_JUNCTION) tnode = true;
    check(tnode && bd.stats.t_junctions >= 1, "limit cycle: the graph has a T-junction node");
    check_structure("limit cycle", ann, bd, false);
  }

  // ---------------------------------------------------------------- triangular block
  // A hand-made separatrix from (0, 0.5) to (0.5, 1) cuts a triangle off the unit square (45, 90 and 45
  // degree corners); the repair removes it and leaves the single square block.
  std::cout << "== triangular block (hand-made separatrix)" << std::endl;
  {
    CFQM::Separatrix_set<Mesh> tri;
    CFQM::Separatrix<Mesh> s;
    s.id = 0;
    for(int i = 0; i <= 10; ++i) s.points.push_back(Point_3(0.05 * i, 0.5 + 0.05 * i, 0.));
    s.start_kind = CFQM::Separatrix_end_kind::BOUNDARY;
    s.end_kind = CFQM::Separatrix_end_kind::BOUNDARY;
    tri.separatrices.push_back(s);
    tri.traced = 1;
    tri.update_counts();
    const auto dom = CFQM::analyze_domain(square);
    const std::vector<CFQM::Singularity<Mesh> > none;
    BD bd = CFQM::build_block_decomposition(square, tri, none, dom.corners);
    std::cout << "triangular fixture: " << bd.stats.triangular_blocks_repaired << " repairs, " << bd.blocks.size() << " blocks" << std::endl;
    check(bd.stats.triangular_blocks_repaired == 1, "triangular block: detected and repaired once");
    check(tri.separatrices[0].removed && tri.kept == 0, "triangular block: the separatrix was removed");
    check(bd.blocks.size() == 1, "triangular block: one block left");
    check_structure("triangular block", square, bd, true);
  }

  // ---------------------------------------------------------------- singularity on a block side
  // A +1/4 singularity at the centre of the unit square with hand-made separatrices to (0, 0.5), (1, 0.5) and
  // (0.5, 0): three four-sided blocks, but the singularity is a 180-degree point of the top block's side, not a
  // corner (the quad mesh would have a regular vertex there). The decomposition must be reported invalid.
  std::cout << "== singularity on a block side (hand-made separatrices)" << std::endl;
  {
    CFQM::Separatrix_set<Mesh> set;
    const Point_3 ends[3] = { Point_3(0., 0.5, 0.), Point_3(1., 0.5, 0.), Point_3(0.5, 0., 0.) };
    for(std::size_t k = 0; k < 3; ++k)
    {
      CFQM::Separatrix<Mesh> s;
      s.id = k;
      for(int i = 0; i <= 10; ++i)
        s.points.push_back(Point_3(0.5 + 0.1 * i * (ends[k].x() - 0.5), 0.5 + 0.1 * i * (ends[k].y() - 0.5), 0.));
      s.start_kind = CFQM::Separatrix_end_kind::SINGULARITY;
      s.end_kind = CFQM::Separatrix_end_kind::BOUNDARY;
      set.separatrices.push_back(s);
    }
    set.traced = 3;
    set.update_counts();
    CFQM::Singularity<Mesh> sg;
    sg.position = Point_3(0.5, 0.5, 0.);
    sg.index_quarters = 1;
    sg.face = PMP::locate(sg.position, square).first;
    sg.critical_faces.push_back(sg.face);
    const std::vector<CFQM::Singularity<Mesh> > sgs(1, sg);
    const auto dom = CFQM::analyze_domain(square);
    BD bd = CFQM::build_block_decomposition(square, set, sgs, dom.corners,
                                            CFQM::parameters::repair_triangular_blocks(false));
    std::size_t four = 0;
    for(const auto& b : bd.blocks) four += b.is_valid() ? 1 : 0;
    std::cout << "side fixture: " << bd.blocks.size() << " blocks, " << four << " four-sided; " << bd.message << std::endl;
    check(bd.blocks.size() == 3 && four == 3, "singularity on a side: three four-sided blocks");
    check(!bd.valid && bd.message.find("on a side") != std::string::npos,
          "singularity on a side: decomposition invalid (a singular node must be a corner of every block it touches)");
  }

  // ---------------------------------------------------------------- reflex turn on a block side
  // A chevron (0,0) (2,0) (2,2) (1,1) (0,2): four convex corners (90, 90, 45, 45 degrees) and a 270-degree one. With
  // no separatrix at all (what a repair that removes both separatrices of the concave corner leaves) the domain is a
  // single block with exactly four corners, but its boundary turns by -90 degrees at (1,1): no structured grid fits
  // it, the decomposition must be invalid and say where. The unit square alone stays a valid block.
  std::cout << "== reflex turn on a block side (no separatrices)" << std::endl;
  {
    const Mesh chevron = make_mesh(Loops{ { Point_2(0, 0), Point_2(2, 0), Point_2(2, 2), Point_2(1, 1), Point_2(0, 2) } }, 0.1);
    const auto dom = CFQM::analyze_domain(chevron);
    int concave = -1;
    for(std::size_t c = 0; c < dom.corners.size(); ++c) if(std::abs(dom.corners[c].angle_degrees - 270.) < 1e-6) concave = int(c);
    const std::vector<CFQM::Singularity<Mesh> > none;
    CFQM::Separatrix_set<Mesh> empty;
    BD bd = CFQM::build_block_decomposition(chevron, empty, none, dom.corners);
    std::cout << "reflex fixture: " << dom.corners.size() << " corners, " << bd.blocks.size() << " block(s); " << bd.message << std::endl;
    check(concave >= 0 && dom.corners.size() == 5, "reflex turn: the chevron has 5 corners, one of 270 degrees");
    check(bd.blocks.size() == 1 && bd.blocks[0].corners.size() == 4 && bd.blocks[0].is_disk,
          "reflex turn: one disk block with four corners");
    check(bd.blocks.size() == 1 && bd.blocks[0].reflex_nodes.size() == 1 &&
          bd.nodes[bd.blocks[0].reflex_nodes[0]].corner == concave, "reflex turn: the 270-degree corner is the block's reflex node");
    check(!bd.valid && !bd.blocks[0].is_valid() && bd.message.find("reflex turn of 270 degrees") != std::string::npos &&
          bd.message.find("(corner " + std::to_string(concave) + ")") != std::string::npos,
          "reflex turn: decomposition invalid, the message names the angle and the corner");
    check_structure("reflex turn", chevron, bd, false);
    CFQM::Separatrix_set<Mesh> empty2;
    const BD sq = CFQM::build_block_decomposition(square, empty2, none, CFQM::analyze_domain(square).corners);
    check(sq.valid && sq.blocks.size() == 1 && sq.blocks[0].reflex_nodes.empty(), "reflex turn: the unit square alone is one valid block");
  }

  // ---------------------------------------------------------------- two corners one edge apart
  // The L-shape [0,2]^2 minus [1,2]^2 with its concave corner cut by a chamfer of one edge, from (1 + e, 1) to
  // (1, 1 + e): two 225-degree corners that together turn like the 270-degree one. Hand-made separatrices leave them
  // as the concave corner's two would, down from (1 + e, 1) and left from (1, 1 + e). The middle block has 135
  // degrees at each end of the chamfer: counted apart, 5 corners (woody.obj's crotch, 270 + 214 degrees one edge
  // apart, made such a block); as one, 4, with the chamfer on a side (merge_corner_pairs() in internal/block_graph.h).
  std::cout << "== two corners one edge apart (chamfered L-shape, hand-made separatrices)" << std::endl;
  {
    const double e = 0.07;
    const Mesh cl = make_mesh(Loops{ { Point_2(0, 0), Point_2(2, 0), Point_2(2, 1), Point_2(1 + e, 1), Point_2(1, 1 + e),
                                       Point_2(1, 2), Point_2(0, 2) } }, 0.1);
    const auto dom = CFQM::analyze_domain(cl);
    int c_low = -1, c_high = -1;
    for(std::size_t c = 0; c < dom.corners.size(); ++c)
    {
      const Point_3& q = dom.corners[c].position;
      if(std::abs(q.x() - (1 + e)) < 1e-12 && std::abs(q.y() - 1) < 1e-12) c_low = int(c);
      if(std::abs(q.x() - 1) < 1e-12 && std::abs(q.y() - (1 + e)) < 1e-12) c_high = int(c);
    }
    check(c_low >= 0 && c_high >= 0, "corner pair: both chamfer ends are domain corners");
    CFQM::Separatrix_set<Mesh> set;
    for(int k = 0; k < 2; ++k)
    {
      CFQM::Separatrix<Mesh> s;
      s.id = std::size_t(k);
      for(int i = 0; i <= 10; ++i)
        s.points.push_back(k == 0 ? Point_3(1 + e, 1. - 0.1 * i, 0.) : Point_3(1. - 0.1 * i, 1 + e, 0.));
      s.start_kind = CFQM::Separatrix_end_kind::CORNER;
      s.start_index = std::size_t(k == 0 ? c_low : c_high);
      s.end_kind = CFQM::Separatrix_end_kind::BOUNDARY;
      set.separatrices.push_back(s);
    }
    set.traced = 2;
    set.update_counts();
    const std::vector<CFQM::Singularity<Mesh> > none;
    BD bd = CFQM::build_block_decomposition(cl, set, none, dom.corners, CFQM::parameters::repair_triangular_blocks(false));
    std::size_t middle = bd.blocks.size();
    for(std::size_t b = 0; b < bd.blocks.size(); ++b)
      for(std::size_t n : bd.blocks[b].boundary_nodes)
        if(bd.nodes[n].corner == c_low) for(std::size_t n2 : bd.blocks[b].boundary_nodes) if(bd.nodes[n2].corner == c_high) middle = b;
    std::cout << "corner pair fixture: " << bd.blocks.size() << " blocks" << (bd.valid ? "" : "; " + bd.message) << std::endl;
    check(bd.blocks.size() == 3 && middle < bd.blocks.size(), "corner pair: 3 blocks, one of them holds the chamfer");
    if(middle < bd.blocks.size())
    {
      const auto& B = bd.blocks[middle];
      std::size_t ends_as_corners = 0;
      for(std::size_t n : B.corners) if(bd.nodes[n].corner == c_low || bd.nodes[n].corner == c_high) ++ends_as_corners;
      check(B.corners.size() == 4 && ends_as_corners == 1, "corner pair: the middle block has 4 corners, one at the chamfer (" +
            std::to_string(B.corners.size()) + ", " + std::to_string(ends_as_corners) + ")");
    }
    check_structure("corner pair", cl, bd, true);
  }

  // ---------------------------------------------------------------- bench domains
  // The small meshes of the team's bench (copied into data/bench/planar; the team folder CFQM_SHARED_DIR is used
  // when the copy is absent): every decomposition valid. plate7holes is also the natural triangular-block case:
  // separatrices captured by a singularity at a grazing angle make triangular blocks, all repaired (some by
  // continuing the captured separatrix past the singularity, some by removing a separatrix).
  {
    std::filesystem::path bench = "data/bench/planar";
#ifdef CFQM_SHARED_DIR
    if(!std::filesystem::is_directory(bench)) bench = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "bench" / "planar";
#endif
    if(std::filesystem::is_directory(bench))
    {
      std::vector<std::filesystem::path> dirs;
      for(const auto& d : std::filesystem::directory_iterator(bench)) if(std::filesystem::exists(d.path() / "small.off")) dirs.push_back(d.path());
      std::sort(dirs.begin(), dirs.end());
      check(dirs.size() >= 8, "bench: " + std::to_string(dirs.size()) + " planar domains found in " + bench.string());
      for(const auto& d : dirs)
      {
        const std::string dn = d.filename().string();
        std::cout << "== bench " << dn << "/small.off" << std::endl;
        Mesh m;
        const bool read = CGAL::IO::read_polygon_mesh((d / "small.off").string(), m);
        check(read && !m.is_empty(), "bench " + dn + ": read");
        if(!read) continue;
        const Summary b = run("bench " + dn, m, -1, -1, -1, true);
        if(dn == "plate7holes")
          check(b.repairs >= 1 && b.continued >= 1 && b.all_valid, "bench plate7holes: triangular blocks detected and repaired (" + std::to_string(b.repairs) +
                ", " + std::to_string(b.continued) + " by continuing a separatrix past a singularity), decomposition valid");
        if(dn == "disk") check(b.blocks == 5 && b.kept == 8, "bench disk: 5 blocks, 8 separatrices");
        if(dn == "lshape") check(b.blocks == 3, "bench lshape: 3 blocks");
        if(dn == "square") check(b.blocks == 1, "bench square: 1 block");
      }
    }
    else std::cout << "(no bench folder: skipped)" << std::endl;
  }

  // The bench ellipse e071 meshed by Gmsh at lc 0.025 (data/gmsh): its four +1/4 singularities are joined pairwise by
  // connections traced from both ends, and every one of the eight field lines misses the singularity it heads for
  // by a little and is captured tangentially, on the wrong side of that singularity's own separatrix. Keeping the
  // lowest-id copy left the singularities on block sides (3 blocks, invalid). That field was not converged (the
  // default 50 Newton steps stopped at residual 1.6e-3 before the continuation ladder reached a tenth of the
  // domain): with the converged field the copies arrive along the start directions and no connection needs the
  // blend of its two copies (1cc9a33), which this fixture therefore no longer exercises. Expected: the paper's 5
  // blocks (a central one, 4 around it).
  {
    std::cout << "== Gmsh ellipse e071, lc 0.025" << std::endl;
    Mesh m;
    const bool read = CGAL::IO::read_polygon_mesh("data/gmsh/ellipse_e071_lc0.025.off", m);
    check(read && !m.is_empty(), "gmsh e071 lc 0.025: read");
    if(read)
    {
      const Summary e = run("gmsh e071 lc 0.025", m, 5, 4, 8, true);
      std::cout << "  gmsh e071 lc 0.025: " << e.blended << " connections kept as the blend of their two copies" << std::endl;
    }
  }


  // ---------------------------------------------------------------- surfaces
  // The small surfaces of the team's bench (copied into data/bench/surfaces). The separatrices are cut into the
  // surface mesh; the structural checks hold whatever the decomposition. Hemisphere, sphere (8 x +1/4, its
  // separatrices spiral: limit cycles cut at T-junctions) and torus (6 + 6 singularities, separatrices winding
  // around the handles) decompose into valid blocks; the cylinder has no singularity and no separatrix: its one
  // block is an annulus, made disks by the cut rule (field lines across it), as is the torus with a field without
  // singularity.
  {
    std::filesystem::path bench = "data/bench/surfaces";
#ifdef CFQM_SHARED_DIR
    if(!std::filesystem::is_directory(bench)) bench = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "bench" / "surfaces";
#endif
    for(const std::string dn : { "hemisphere", "sphere", "torus", "cylinder" })
    {
      Mesh m;
      if(!CGAL::IO::read_polygon_mesh((bench / dn / "small.off").string(), m) || m.is_empty()) { check(false, "surface " + dn + ": read"); continue; }
      std::cout << "== surface " << dn << "/small.off" << std::endl;
      const Surface_summary a = run_surface("surface " + dn, m, true);
      if(dn == "sphere") check(a.singularities == 8, "sphere: 8 singularities");
      if(dn == "torus")
      {
        check(a.singularities == 12, "torus: 12 singularities (6 + 6 pairs)");
        check(a.limit_cycles > 0, "torus: limit cycles are detected (" + std::to_string(a.limit_cycles) + "), cut, and the decomposition is valid");
      }
      if(dn == "cylinder")
        check(a.singularities == 0 && a.kept == a.cuts && a.cuts >= 2 && a.valid && a.blocks >= 2,
              "cylinder: no singularity, no separatrix: the annulus is cut by " + std::to_string(a.cuts) + " field lines into " +
              std::to_string(a.blocks) + " four-sided blocks");
      if(dn == "torus")
      {
        // the same torus with a field that has no singularity (along the parallels): one closed block, cut first
        // by a closed field line, then across the annulus that leaves
        std::cout << "== surface torus/small.off, singularity-free field" << std::endl;
        const Surface_summary t = run_surface("surface torus, parallel field", m, true, parallel_field);
        check(t.singularities == 0 && t.kept == t.cuts && t.cuts >= 3 && t.valid,
              "torus with a singularity-free field: " + std::to_string(t.cuts) + " cut lines, " + std::to_string(t.blocks) + " four-sided blocks");
      }
      if(dn == "hemisphere" || dn == "sphere")
      {
        const Surface_summary b = run_surface("surface " + dn + " moved", moved(m), true);
        check(a.singularities == b.singularities && a.blocks == b.blocks && a.nodes == b.nodes && a.curves == b.curves && a.valid == b.valid,
              "surface " + dn + ": same counts after rotation, scaling and translation (" + std::to_string(b.blocks) + " blocks)");
      }
    }
  }

  // ---------------------------------------------------------------- surface starts and repairs
  // Start directions when the sampled field does not show 4 - k radial branches: the fitted ideal singularity's
  // 4 - k directions, 2 pi / (4 - k) apart, keeping a sampled zero that is close to one of them.
  {
    const int M = 720;
    for(const int kq : { 1, -1, 2 })
    {
      const double theta0 = 0.3;
      std::vector<double> gv(M + 1);
      for(int j = 0; j <= M; ++j)
      {
        const double phi = 2. * CGAL_PI * j / M;
        gv[j] = CFQM::internal::wrap_quarter(theta0 + (kq / 4. - 1.) * phi + 0.15 * std::sin(7. * phi));
      }
      const int n = 4 - kq;
      const double ideal0 = 4. * theta0 / n, kept_zero = ideal0 + 2. * CGAL_PI / n + 0.05;
      const std::vector<double> z = CFQM::internal::ideal_start_angles(gv, kq, { kept_zero, ideal0 + 2.5 * 2. * CGAL_PI / n });
      bool spaced = int(z.size()) == n;
      for(int j = 0; j < n && spaced; ++j)
      {
        const double want = j == 1 ? kept_zero : std::fmod(ideal0 + 2. * CGAL_PI * j / n, 2. * CGAL_PI);
        bool found = false;
        for(double x : z) if(std::abs(x - want) < 1e-6) found = true;
        spaced = found;
      }
      check(spaced, "ideal start angles of a " + std::to_string(kq) + "/4 singularity: " + std::to_string(n) +
                    " directions 2 pi / " + std::to_string(n) + " apart, the close sampled zero kept, the stray one dropped");
    }
  }
  // A coarse public surface (geometry-central's cat_head, 248 triangles, read from the team folder when it is
  // there), where the sampled field shows 4 or 5 radial branches at +1/4 singularities: every interior singularity
  // still starts 4 - k separatrices, and the triangular-block repair never leaves more invalid blocks plus
  // misplaced singularities than it found (a removal takes a curve from a singularity; a worse round is undone).
#ifdef CFQM_SHARED_DIR
  {
    const std::filesystem::path cat = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "public" / "surfaces" / "geometry-central" / "cat_head.obj";
    Mesh m;
    if(std::filesystem::exists(cat)) CFQM::IO::read_triangle_mesh(cat.string(), m);
    if(!m.is_empty())
    {
      std::cout << "== public surface cat_head.obj" << std::endl;
      Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
      CFQM::compute_cross_field(m, field);
      const auto sings = CFQM::detect_singularities(m, field);
      const auto dom = CFQM::analyze_domain(m);
      const auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
      // (a singularity detected on the border, or merged with a sharp feature corner -- cat_head is coarse: some of
      // its edges are above the 60-degree sharp-edge angle -- is not traced from: singularity_interior is false)
      bool starts = seps.start_anomalies > 0;
      for(std::size_t k = 0; k < sings.size() && starts; ++k)
      {
        int count = 0;
        for(const auto& s : seps.separatrices)
          if(s.start_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.start_index == k) ++count;
        if(count != 4 - sings[k].index_quarters && !(count == 0 && (sings[k].on_boundary || !seps.singularity_interior[k]))) starts = false;
      }
      check(starts, "cat_head: " + std::to_string(seps.start_anomalies) + " singularities without 4 - k sampled radial branches, yet each starts 4 - k separatrices");
      auto defects = [](const BD& bd) {
        std::size_t d = bd.stats.singularities_misplaced;
        for(const auto& b : bd.blocks) if(!b.is_valid()) ++d;
        return d;
      };
      const BD raw = CFQM::build_block_decomposition(m, seps, sings, dom.corners, CFQM::parameters::repair_triangular_blocks(false));
      const BD rep = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
      check(defects(rep) <= defects(raw) && rep.stats.triangular_blocks_repaired > 0,
            "cat_head: the repair (" + std::to_string(rep.stats.triangular_blocks_repaired) + " triangular blocks) leaves " +
            std::to_string(defects(rep)) + " invalid blocks and misplaced singularities, it found " + std::to_string(defects(raw)));
    }
    else std::cout << "(cat_head.obj: no team data folder, skipped)" << std::endl;
  }
#endif

  // A public closed surface of genus 2 (the "eight", copied in data/public, MIT, see SOURCES.md): 20 singularities
  // close enough to each other that streamlines come within the capture tolerances of singularities they only pass
  // by, and several measured at mesh vertices. Each start direction (slot) of a singularity must end up with
  // exactly one curve: a capture into a slot that another separatrix holds is refused and the tracing goes on; and
  // a singularity at a vertex is the node its separatrices meet at (not the vertex next to it). The decomposition
  // is valid, with run_surface's checks, and every singularity is an end of exactly 4 - k kept separatrices.
  {
    Mesh m;
    if(!CGAL::IO::read_polygon_mesh("data/public/eight.off", m) || m.is_empty()) check(false, "eight.off: read");
    else
    {
      std::cout << "== public surface eight.off" << std::endl;
      const Surface_summary a = run_surface("public surface eight", m, true);
      Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
      CFQM::compute_cross_field(m, field);
      const auto sings = CFQM::detect_singularities(m, field);
      const auto seps = CFQM::trace_separatrices(m, field, sings, CFQM::analyze_domain(m).corners);
      std::size_t slots_ok = 0;
      for(std::size_t k = 0; k < sings.size(); ++k)
      {
        int ends = 0;
        for(const auto& s : seps.separatrices)
        {
          if(!s.kept()) continue;
          if(s.start_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.start_index == k) ++ends;
          if(s.end_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.end_index == k) ++ends;
        }
        if(ends == 4 - sings[k].index_quarters) ++slots_ok;
      }
      check(a.singularities == sings.size() && slots_ok == sings.size() && seps.captures_refused > 0,
            "eight: each of the " + std::to_string(sings.size()) + " singularities ends exactly 4 - k kept separatrices (" +
            std::to_string(slots_ok) + "), " + std::to_string(seps.captures_refused) + " captures into a held slot refused");
    }
  }

  // The motorcycle rule (build_block_decomposition() on surfaces, internal/surface_block_graph.h) on geometry-central's
  // "bob" (closed, genus 1, 500 triangles; copied in data/public, MIT, see SOURCES.md). Its full traces cross each other
  // hundreds of times: the first decomposition had 353 blocks (invalid). The rule stops each rider (a separatrix from
  // its start, a connection from both ends) at its first crossing with a curve still there, in order of arrival.
  // Checked on the rule's own output: every separatrix it stopped ends exactly at a point of a kept separatrix (its
  // end_index), every singularity keeps its number of separatrix ends, the output is the same on a second run; and
  // the decomposition keeps the retry (fewer invalid blocks plus misplaced singularities) with under 100 blocks.
  {
    Mesh m;
    if(!CGAL::IO::read_polygon_mesh("data/public/bob_small.ply", m) || m.is_empty()) check(false, "bob_small.ply: read");
    else
    {
      std::cout << "== public surface bob_small.ply (motorcycle rule)" << std::endl;
      Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
      CFQM::compute_cross_field(m, field);
      const auto sings = CFQM::detect_singularities(m, field);
      const auto corners = CFQM::analyze_domain(m).corners;
      const auto seps = CFQM::trace_separatrices(m, field, sings, corners);
      const CGAL::Cross_field_quad_meshing::internal::Surface_tracer<Mesh, int, decltype(get(CGAL::vertex_point, m))>
        tr(m, 0, get(CGAL::vertex_point, m), false);
      auto ends_at = [&](const std::vector<CFQM::Separatrix<Mesh> >& all) {
        std::vector<int> e(sings.size(), 0);
        for(const auto& s : all)
        {
          if(!s.kept()) continue;
          if(s.start_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.start_index < e.size()) ++e[s.start_index];
          if(s.end_kind == CFQM::Separatrix_end_kind::SINGULARITY && s.end_index < e.size()) ++e[s.end_index];
        }
        return e;
      };
      auto a = seps.separatrices, b = seps.separatrices;
      CGAL::Cross_field_quad_meshing::internal::Surface_motorcycle_stats ma, mb;
      const bool ok = CGAL::Cross_field_quad_meshing::internal::surface_motorcycle_rule(tr, a, ma);
      CGAL::Cross_field_quad_meshing::internal::surface_motorcycle_rule(tr, b, mb);
      std::size_t stopped = 0, on_host = 0;
      for(const auto& s : a)
      {
        if(!s.kept() || s.end_kind != CFQM::Separatrix_end_kind::T_JUNCTION) continue;
        ++stopped;
        if(s.end_index >= a.size() || !a[s.end_index].kept()) continue;
        for(const auto& q : a[s.end_index].points) if(q == s.points.back()) { ++on_host; break; }
      }
      bool same = a.size() == b.size();
      for(std::size_t i = 0; same && i < a.size(); ++i) same = a[i].points == b[i].points && a[i].end_index == b[i].end_index;
      check(ok && ma.cuts > 10 && stopped >= ma.cuts && on_host == stopped && ends_at(a) == ends_at(seps.separatrices) && same,
            "bob: the motorcycle rule stops " + std::to_string(ma.cuts) + " riders (" + std::to_string(ma.crossings) +
            " crossings, " + std::to_string(ma.same_family) + " of one family, " + std::to_string(ma.split) +
            " connections split); " + std::to_string(on_host) + " of " + std::to_string(stopped) +
            " T-junction ends lie on their kept host; singularity ends kept; deterministic");
      // the rule's output crosses itself only where two parts that must stay whole (hosts of cut limit cycles' ends,
      // there from the start) cross: running it again finds few crossings (45 of 437 when those hosts crossed freely)
      auto again = a;
      CGAL::Cross_field_quad_meshing::internal::Surface_motorcycle_stats m2;
      CGAL::Cross_field_quad_meshing::internal::surface_motorcycle_rule(tr, again, m2);
      check(m2.crossings < 15, "bob: the motorcycle rule's output has " + std::to_string(m2.crossings) + " crossings left (of " +
                               std::to_string(ma.crossings) + ")");
      // the retry's rule runs on the traces with the duplicate curves at nodes dropped
      auto dedup = seps.separatrices;
      CGAL::Cross_field_quad_meshing::internal::Surface_motorcycle_stats md;
      const std::size_t duplicates = CGAL::Cross_field_quad_meshing::internal::surface_drop_duplicate_curves(tr, dedup);
      CGAL::Cross_field_quad_meshing::internal::surface_motorcycle_rule(tr, dedup, md);
      auto seps2 = seps;
      const auto bd = CFQM::build_block_decomposition(m, seps2, sings, corners);
      std::size_t invalid = 0;
      for(const auto& b : bd.blocks) if(!b.is_valid()) ++invalid;
      const double area = surface_area(m);
      // the retry drops duplicate curves at nodes first (a connection arriving along a slot another separatrix of the
      // node leaves by), so no singularity has a curve too many: 12 invalid blocks and 6 misplaced singularities before
      check(bd.stats.motorcycle_retry && bd.blocks.size() < 100 && duplicates > 0 && bd.stats.motorcycle_stops == md.cuts && invalid <= 8 &&
              bd.stats.singularities_misplaced <= 2 && std::abs(bd.area - area) < 1e-9 * area,
            "bob: the decomposition keeps the motorcycle retry (" + std::to_string(duplicates) + " duplicate curves dropped): " + std::to_string(bd.blocks.size()) +
            " blocks (353 with the full traces), " + std::to_string(invalid) + " invalid, " +
            std::to_string(bd.stats.singularities_misplaced) + " singularities misplaced, block areas sum to the surface's, valid " +
            std::to_string(int(bd.valid)));
    }
  }

  // ---------------------------------------------------------------- sharp tips
  // A dart: a 28-degree tip at the origin (edges to (2, +-0.5)), then a 1 x 1 box. The field puts its +1/4
  // singularity on the tip vertex (the boundary-aligned cross cannot turn by the tip's angle). Left there it starts
  // nothing, and the blocks do not add up (one block of 3 corners; fish.poly's fins give a block of 5). The rule of
  // trace_separatrices(): it becomes a tip node, an interior node of 3 blocks on the tip's bisector, with straight
  // curves to the two edges and one along the field away from the tip. Checked: the precondition (one +1/4
  // singularity, on the tip), the node (interior, on the bisector inside the dart, within a few edges of the tip), a
  // valid decomposition of 3 blocks, the node a graph node, and the tip's block the kite of the tip, the two feet on
  // the edges and the node.
  {
    std::cout << "== sharp tips: a dart with a 28-degree tip" << std::endl;
    const double h = 0.1;
    Mesh m = make_mesh({ { Point_2(0, 0), Point_2(2, -0.5), Point_2(3, -0.5), Point_2(3, 0.5), Point_2(2, 0.5) } }, h);
    Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
    CFQM::compute_cross_field(m, field);
    const auto sings = CFQM::detect_singularities(m, field);
    const auto dom = CFQM::analyze_domain(m);
    int tip_corner = -1;
    for(std::size_t c = 0; c < dom.corners.size(); ++c)
      if(dom.corners[c].position == Point_3(0, 0, 0)) tip_corner = int(c);
    const bool at_tip = sings.size() == 1 && sings[0].index_quarters == 1 &&
                        std::hypot(sings[0].position.x(), sings[0].position.y()) < 1e-9;
    check(tip_corner >= 0 && dom.corners[std::size_t(tip_corner)].ideal_valence == 1 && at_tip,
          "dart: the tip is a corner of valence 1 and the field's one singularity (+1/4) is on it");
    const auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
    const BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
    std::cout << "    " << bd.blocks.size() << " blocks (" << (bd.valid ? "valid" : bd.message) << ")" << std::endl;
    const bool tip_node = at_tip && seps.singularity_tip_corner.size() == 1 && seps.singularity_tip_corner[0] == tip_corner &&
                          seps.singularity_interior.size() == 1 && seps.singularity_interior[0];
    const Point_3 P = seps.singularity_node.empty() ? Point_3(0, 0, 0) : seps.singularity_node[0];
    check(tip_node && std::abs(P.y()) < 1e-9 && P.x() > 0.5 * h && P.x() < 4. * h,
          "dart: the singularity is a tip node, interior, on the bisector at " + std::to_string(P.x()) + " from the tip");
    check(bd.valid && bd.blocks.size() == 3, "dart: valid decomposition into 3 blocks (" + std::to_string(bd.blocks.size()) + ")");
    int node = -1, tip_graph = -1;
    for(std::size_t n = 0; n < bd.nodes.size(); ++n)
    {
      if(bd.nodes[n].singularity == 0 && bd.nodes[n].position == P) node = int(n);
      if(bd.nodes[n].corner == tip_corner) tip_graph = int(n);
    }
    bool kite = false;
    for(const auto& b : bd.blocks)
    {
      if(b.corners.size() != 4 || std::find(b.corners.begin(), b.corners.end(), std::size_t(tip_graph)) == b.corners.end()) continue;
      std::size_t feet = 0; // the other two corners: on the dart's edges, within 4 edges of the tip
      for(std::size_t n : b.corners)
      {
        const auto& q = bd.nodes[n].position;
        if(int(n) == tip_graph || int(n) == node) continue;
        if(std::abs(std::abs(q.y()) - 0.25 * q.x()) < 1e-9 && q.x() > 0. && q.x() < 4. * h) ++feet;
      }
      kite = node >= 0 && std::find(b.corners.begin(), b.corners.end(), std::size_t(node)) != b.corners.end() && feet == 2;
    }
    check(node >= 0 && tip_graph >= 0 && kite, "dart: the tip node is a graph node and the tip's block is the kite tip - foot - node - foot");
    check_structure("dart", m, bd, true);
  }

  // ---------------------------------------------------------------- soft corners
  // soft_corner_near() (trace_separatrices()): a boundary vertex turning by more than half the feature angle, all at
  // once, within r of a point. A chevron's 208-degree vertex (turning 28 < 30) is one for a point 0.6 edges from it;
  // not with a feature angle of 25 (it is a real corner then), nor for a point farther than r. A 16-gon hole's
  // vertices turn by 22.5 > 15 degrees each but are a polygonised circle: their neighbours turn as much, no soft corner.
  {
    std::cout << "== soft corners" << std::endl;
    const double h = 0.05;
    const Mesh chevron = make_mesh({ { Point_2(-0.25, 0), Point_2(-0.5, -1), Point_2(1, -1), Point_2(1, 1), Point_2(-0.5, 1) } }, h);
    const Mesh holed = make_mesh({ rectangle(-1, -1, 1, 1), circle(0, 0, 0.3, 0.3, 16, true) }, 0.1);
    auto soft = [](const Mesh& m, double cx, double cy, double r, double feature, CFQM::internal::V2& X) {
      const auto vpm = get(CGAL::vertex_point, m);
      const CFQM::internal::Streamline_tracer<Mesh, int, decltype(vpm)> tr(m, 0, vpm);
      return CFQM::internal::soft_corner_near(tr, m, CFQM::internal::V2(cx, cy), r, feature, X);
    };
    CFQM::internal::V2 X;
    check(soft(chevron, -0.25 + 0.6 * h, 0., 1.5 * h, 30., X) && X == CFQM::internal::V2(-0.25, 0.),
          "soft corners: the chevron's 208-degree vertex, 0.6 edges away, feature angle 30");
    check(!soft(chevron, -0.25 + 0.6 * h, 0., 1.5 * h, 25., X), "soft corners: none with feature angle 25 (the vertex is a corner)");
    check(!soft(chevron, -0.25 + 2. * h, 0., 1.5 * h, 30., X), "soft corners: none for a point farther than r");
    check(!soft(holed, 0.3 + 0.05, 0., 0.15, 30., X), "soft corners: none at a vertex of a 16-gon hole (22.5-degree turns all around)");
  }

  // ---------------------------------------------------------------- boundary nodes
  // A square with a small round hole (radius 3 edges): the field puts four -1/4 singularities within an edge of the
  // hole (the hole meshes like a square hole with four concave corners). By default they stay inside (a ring of thin
  // blocks around the hole); with boundary_node_distance(1) each is moved onto the hole and becomes a node of 3
  // blocks with 2 separatrices into the domain, as a concave corner would (trace_separatrices()). Both must be valid;
  // the boundary nodes must lie on the hole, be graph nodes that are corners of each of their 3 blocks (the validity
  // check) and count as not interior (their quad-mesh vertex is on the boundary).
  {
    std::cout << "== boundary nodes: a square with a hole of 3 edges' radius" << std::endl;
    const Mesh holed = make_mesh({ rectangle(-1, -1, 1, 1), circle(0, 0, 0.3, 0.3, 16, true) }, 0.1);
    Mesh m = holed;
    Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
    CFQM::compute_cross_field(m, field);
    const auto sings = CFQM::detect_singularities(m, field);
    const auto dom = CFQM::analyze_domain(m);
    const auto plain_seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
    const BD plain = CFQM::build_block_decomposition(m, plain_seps, sings, dom.corners);
    auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners, CFQM::parameters::boundary_node_distance(1.));
    const BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
    std::size_t nodes = 0, on_hole = 0, interior = 0, graph_nodes = 0;
    for(std::size_t k = 0; k < sings.size(); ++k)
    {
      if(seps.singularity_interior[k]) ++interior;
      if(seps.singularity_boundary_blocks[k] == 0) continue;
      ++nodes;
      if(seps.singularity_boundary_blocks[k] == 3) // 180 degrees of boundary, index -1/4: 2 - (-1) blocks
      {
        const auto& p = seps.singularity_node[k];
        if(std::abs(std::hypot(p.x(), p.y()) - 0.3) < 0.3 * (1. - std::cos(CGAL_PI / 16.)) + 1e-12) ++on_hole; // on the 16-gon
      }
      for(const auto& n : bd.nodes) if(n.singularity == int(k) && n.position == seps.singularity_node[k]) ++graph_nodes;
    }
    std::cout << "    default: " << plain.blocks.size() << " blocks (" << (plain.valid ? "valid" : plain.message) << "); boundary nodes: "
              << bd.blocks.size() << " blocks (" << (bd.valid ? "valid" : bd.message) << "), " << nodes << " boundary nodes" << std::endl;
    check(sings.size() == 4 && plain.valid, "holed square: 4 singularities, valid blocks with them inside");
    check(bd.valid && nodes == 4 && on_hole == 4 && graph_nodes == 4 && interior == 0,
          "holed square, boundary_node_distance(1): valid blocks; the 4 singularities are nodes of 3 blocks on the hole (" +
          std::to_string(nodes) + " boundary nodes, " + std::to_string(on_hole) + " on the hole, " + std::to_string(graph_nodes) +
          " graph nodes, " + std::to_string(interior) + " interior)");
    check_structure("holed square with boundary nodes", m, bd, true);
    // the second try of the pipeline leaves a valid decomposition alone
    auto seps2 = plain_seps;
    BD bd2 = plain;
    check(!CFQM::retry_with_boundary_nodes(m, field, sings, dom.corners, seps2, bd2) && bd2.blocks.size() == plain.blocks.size(),
          "holed square: retry_with_boundary_nodes() keeps a valid decomposition");
  }

  // ---------------------------------------------------------------- public inputs
  // Real inputs whose corners lie between two multiples of 90 degrees (Triangle's double_hex3.poly: 240-degree hexagon
  // corners; face.poly: 127-, 224- and 333-degree corners): the field puts a singularity within the critical patch of
  // such a corner, which must be merged with it (the corner's valence changes by the index; no separatrix starts
  // from the singularity). double_hex3 must decompose into four-sided blocks; all must tile and satisfy Euler. Copied in data/public (LGPL-3.0, see SOURCES.md); A.poly (Triangle's own terms) and
  // woody.obj (no licence) are read from the team folder when it is there (their blocks tile the domain and satisfy
  // Euler's relation, but are not all four-sided yet). Triangulated like `cfqm mesh` does:
  // at 1/50 of the bounding-box diagonal; triangle meshes as they are (moved into their plane).
  {
    std::vector<std::pair<std::string, std::filesystem::path> > pub = {
      { "double_hex3.poly", "data/public/double_hex3.poly" }, { "face.poly", "data/public/face.poly" } };
#ifdef CFQM_SHARED_DIR
    const std::filesystem::path shared_pub = std::filesystem::path(CFQM_SHARED_DIR) / "data" / "public" / "planar";
    for(const char* f : { "triangle/A.poly", "common-3d-test-models/woody.obj", "Directional/flatmesh.off" })
      if(std::filesystem::exists(shared_pub / f)) pub.push_back(std::make_pair(std::filesystem::path(f).filename().string(), shared_pub / f));
      else std::cout << "(" << f << ": no team data folder, skipped)" << std::endl;
#endif
    for(const auto& in : pub)
    {
      std::cout << "== public " << in.first << std::endl;
      Mesh m;
      if(in.second.extension() == ".poly")
      {
        const auto pslg = CFQM::IO::read_poly<K>(in.second.string());
        CGAL::Bbox_2 bb;
        for(const auto& p : pslg.points) bb += p.bbox();
        CFQM::triangulate_planar_domain(pslg, m, CFQM::parameters::target_edge_length(std::hypot(bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin()) / 50.));
      }
      else
      {
        CFQM::IO::read_triangle_mesh(in.second.string(), m);
        const auto frame = CFQM::detect_plane<K>(m, m.points(), 1e-5); // flatmesh.off has z noise of 1.6e-6 of its diagonal
        check(bool(frame), "public " + in.first + ": planar");
        if(!frame) continue;
        CFQM::transform_to_plane(m, *frame);
      }
      // A.poly, woody.obj and flatmesh.off still get invalid blocks on the first try (e.g. a 5-sided block where a
      // corner's patch and a close singularity meet; see scripts/sweep_planar.sh): structure only for them
      const bool fixed = in.first == "double_hex3.poly" || in.first == "face.poly";
      const Summary r = run("public " + in.first, m, -1, -1, -1, fixed);
      std::cout << "    " << r.merged << " of " << r.singularities << " singularities merged with a corner, " << r.on_tile
                << " with their start directions from the tile contour" << std::endl;
      // flatmesh.off: singularities within a tenth of an edge of a hole, whose start circle (radius half that
      // distance) crosses one edge far from its midpoint, where the field jumps by 15-30 degrees: 4 directions
      // were found for index -1/4 on it; the tile contour, where the field is continuous, gives 5
      if(in.first == "flatmesh.off")
        check(r.anomalies == 0, "flatmesh: every singularity gets 4 - k start directions (" + std::to_string(r.anomalies) + " do not)");
      // woody.obj's 214-degree crotch corner, whose valence a merged -1/4 singularity raises to 3: both splitting
      // directions fell on one cross branch, which was traced twice (two copies of one line to the boundary).
      // A.poly is left out: one of its corners still has two first steps within 45 degrees, as before this check
      // (singularities next to its boundary, worked on separately)
      if(in.first != "A.poly")
        check(r.corner_twins == 0, "public " + in.first + ": no two separatrices leave a corner along one branch (" +
              std::to_string(r.corner_twins) + " pairs do)");
      if(in.first == "double_hex3.poly")
        check(r.merged == 4 && r.singularities == 4, "double_hex3: the 4 singularities next to 240-degree corners merged with them");
      // face.poly: a +1/4 singularity 0.8 edges from one of the eyes' 333-degree corners, merged with it (valence 4 -> 3).
      // With the Newton forcing-term floor (15a7b0b) the field falls into the mirror-image minimum, the singularity at
      // the left eye: the corner's two separatrices started along branches sampled next to the corner, 20-25 degrees
      // off the singularity's own lines, the connection from the 224-degree corner passed between the corner and the
      // singularity while two lines that circled the singularity ended at the corner, and the triangle repairs left
      // the eye's 270-degree corner without its separatrices (a reflex turn, invalid). The corner's separatrices now
      // start from the singularity's radial directions, and its ends are judged from the singularity (see
      // trace_separatrices()): every block four-sided (checked by run() above). The mirror-image minimum (the
      // singularity at the right eye) is checked below
      if(in.first == "face.poly")
      {
        Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
        CFQM::compute_cross_field(m, field);
        const auto sings = CFQM::detect_singularities(m, field);
        const auto dom = CFQM::analyze_domain(m);
        const auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
        std::size_t beside = 0, from_singularity = 0;
        for(std::size_t k = 0; k < sings.size(); ++k)
        {
          const int c = seps.singularity_corner[k];
          if(sings[k].index_quarters != 1 || c < 0 || !(dom.corners[std::size_t(c)].angle_degrees > 300.)) continue;
          const double d = std::sqrt(CGAL::squared_distance(sings[k].position, dom.corners[std::size_t(c)].position));
          if(!(d > 0. && d < seps.patch_radius[k])) continue;
          ++beside;
          // the corner's separatrices: straight from the corner to the point at half the patch radius from the
          // singularity along one of its radial directions (or at a quarter, an eighth... when that is outside), then
          // along the field
          std::size_t starts = 0, near = 0;
          for(const auto& sp : seps.separatrices)
          {
            if(sp.cut || sp.start_kind != CFQM::Separatrix_end_kind::CORNER || sp.start_index != std::size_t(c) || sp.points.size() < 2) continue;
            ++starts;
            const double ratio = std::sqrt(CGAL::squared_distance(sp.points[1], sings[k].position)) / (0.5 * seps.patch_radius[k]);
            for(double f = 1.; f > 0.1; f *= 0.5) if(std::abs(ratio - f) < 1e-9) { ++near; break; }
          }
          std::cout << "    +1/4 singularity " << k << " merged with corner " << c << " (" << dom.corners[std::size_t(c)].angle_degrees
                    << " degrees, valence " << seps.corner_valence[std::size_t(c)] << ") " << d << " from it; " << near << " of "
                    << starts << " corner separatrices start from its patch" << std::endl;
          if(starts == std::size_t(seps.corner_valence[std::size_t(c)] - 1) && near == starts) ++from_singularity;
        }
        check(beside == 1 && from_singularity == 1,
              "face.poly: the +1/4 singularity beside a 333-degree corner is merged with it, and the corner's separatrices "
              "start from the singularity's radial directions (" + std::to_string(from_singularity) + " of " + std::to_string(beside) + ")");
        // Both field minima, as the pipeline runs them (first try, then retry_with_boundary_nodes()): at the default
        // size (1/50 of the diagonal, 5.66) the field has the +1/4 singularity at the left eye's 333-degree corner; at
        // 5.3 it has the mirror image, at the right eye's (the minimum the solver found at the default size before the
        // forcing-term floor of 9ec5ee0; --epsilon 3.9 found it too until the factorised amplitude block of 5f23621).
        // With that minimum the first try's 127-degree top corner, merged with a -1/4 singularity 0.8 edges below it
        // (valence 2), can start its one separatrix along its own boundary edge: a sliver triangle that none of the
        // repair sequences searched makes four-sided (removing the line leaves a five-cornered block, the greedy
        // result). The second try starts that corner from the singularity's radial direction; it used to be kept only
        // when some singularity became a boundary node, none does here. Each must be valid, every block four-sided,
        // and every concave corner must get as many quads as its valence (the repairs did not strip it of separatrices)
        for(const double size : { 0., 5.3 })
        {
          const std::string tag = size > 0. ? "face.poly (size 5.3, right-eye minimum)" : "face.poly (default size, left-eye minimum)";
          Mesh m5;
          if(size > 0.) CFQM::triangulate_planar_domain(CFQM::IO::read_poly<K>(in.second.string()), m5, CFQM::parameters::target_edge_length(size));
          Mesh& mm = size > 0. ? m5 : m;
          const auto dom2 = CFQM::analyze_domain(mm);
          Field_map f2 = mm.add_property_map<Edge_index, std::complex<double> >("e:cross2", std::complex<double>(0., 0.)).first;
          CFQM::compute_cross_field(mm, f2);
          const auto s2 = CFQM::detect_singularities(mm, f2);
          auto sp2 = CFQM::trace_separatrices(mm, f2, s2, dom2.corners);
          BD bd2 = CFQM::build_block_decomposition(mm, sp2, s2, dom2.corners);
          CFQM::retry_with_boundary_nodes(mm, f2, s2, dom2.corners, sp2, bd2);
          int side = 0; // -1: the +1/4 singularity merged with the left eye's 333-degree corner, +1: the right eye's
          for(std::size_t k = 0; k < s2.size(); ++k)
          {
            const int c = sp2.singularity_corner[k];
            if(s2[k].index_quarters == 1 && c >= 0 && dom2.corners[std::size_t(c)].angle_degrees > 300.)
              side = dom2.corners[std::size_t(c)].position.x() < 0. ? -1 : 1;
          }
          std::size_t four = 0, concave = 0, concave_kept = 0;
          for(const auto& b : bd2.blocks) if(b.is_valid()) ++four;
          // the quads a concave corner's vertex gets: 1 from a block that has it as a corner, 2 from one whose side
          // passes through it (a T-junction: the left-eye corner keeps only the connection from the 224-degree corner,
          // one block has it on a side), 3 from a reflex turn
          std::vector<long> quads(bd2.nodes.size(), 0);
          for(const auto& b : bd2.blocks)
            for(std::size_t i = 0; i < b.boundary_nodes.size() && i < b.node_angles_degrees.size(); ++i)
              quads[b.boundary_nodes[i]] += b.node_angles_degrees[i] < 150. ? 1 : b.node_angles_degrees[i] > BD::reflex_angle_degrees ? 3 : 2;
          for(std::size_t n = 0; n < bd2.nodes.size(); ++n)
          {
            const int c = bd2.nodes[n].corner;
            if(c < 0 || !(dom2.corners[std::size_t(c)].angle_degrees > 180.)) continue;
            ++concave;
            if(quads[n] == sp2.corner_valence[std::size_t(c)]) ++concave_kept;
            else std::cout << "    concave corner " << c << " (" << dom2.corners[std::size_t(c)].angle_degrees << " degrees, valence "
                           << sp2.corner_valence[std::size_t(c)] << ") gets " << quads[n] << " quads" << std::endl;
          }
          std::cout << "    " << tag << ": " << bd2.blocks.size() << " blocks, " << four << " four-sided, " << concave_kept << " of "
                    << concave << " concave corners with as many quads as their valence, repairs " << bd2.stats.triangular_blocks_repaired
                    << (bd2.stats.boundary_node_retry ? ", second try with " + std::to_string(std::count_if(sp2.singularity_boundary_blocks.begin(),
                          sp2.singularity_boundary_blocks.end(), [](int n) { return n > 0; })) + " boundary nodes" : "") << (bd2.valid ? ", valid" : ": " + bd2.message) << std::endl;
          check(side == (size > 0. ? 1 : -1), tag + ": the +1/4 singularity is merged with the " + (size > 0. ? "right" : "left") + " eye's 333-degree corner");
          check(bd2.valid && four == bd2.blocks.size() && !bd2.blocks.empty(), tag + ": valid, every block four-sided (" + bd2.message + ")");
          check(concave > 0 && concave_kept == concave, tag + ": every concave corner gets as many quads as its valence, none lost its separatrices to the repairs (" +
                std::to_string(concave_kept) + " of " + std::to_string(concave) + ")");
          check_structure("public " + tag, mm, bd2, true);
        }
      }
      // A.poly (-1/4 singularities half an edge from its one-edge-thick serifs) and flatmesh.off (-1/4 singularities
      // on and next to its holes' walls): the second try with boundary nodes must leave fewer invalid blocks plus
      // misplaced singularities, and each boundary node must be a correctly placed node on the boundary (a corner
      // of each of its blocks: no message names it)
      if(in.first == "A.poly" || in.first == "flatmesh.off")
      {
        Field_map field = m.add_property_map<Edge_index, std::complex<double> >("e:cross", std::complex<double>(0., 0.)).first;
        CFQM::compute_cross_field(m, field);
        const auto sings = CFQM::detect_singularities(m, field);
        const auto dom = CFQM::analyze_domain(m);
        auto seps = CFQM::trace_separatrices(m, field, sings, dom.corners);
        BD bd = CFQM::build_block_decomposition(m, seps, sings, dom.corners);
        auto badness = [](const BD& b) { std::size_t n = b.stats.singularities_misplaced; for(const auto& x : b.blocks) if(!x.is_valid()) ++n; return n; };
        const std::size_t before = badness(bd);
        const bool retried = CFQM::retry_with_boundary_nodes(m, field, sings, dom.corners, seps, bd);
        std::size_t nodes = 0, placed = 0;
        for(std::size_t k = 0; k < sings.size(); ++k)
        {
          if(seps.singularity_boundary_blocks[k] == 0) continue;
          ++nodes;
          bool node = false;
          for(const auto& n : bd.nodes) if(n.singularity == int(k)) node = true;
          if(node && bd.message.find("singularity " + std::to_string(k) + " ") == std::string::npos) ++placed;
        }
        std::cout << "    retry with boundary nodes: " << before << " -> " << badness(bd) << " invalid blocks + misplaced singularities, "
                  << placed << " of " << nodes << " boundary nodes correctly placed" << (bd.valid ? ", valid" : ": " + bd.message) << std::endl;
        // flatmesh.off: with the missed-copy and kept-valence rules of trace_separatrices() the first try has 7
        // invalid blocks plus misplaced singularities and the retry 0 (valid, with boundary nodes off the corners,
        // which the quad mesh must not have: quad_mesh_planar_domain() keeps the 1-to-4 split copy's blocks first,
        // see test_quad_mesh); here the retry must only not be kept unless it is better
        if(in.first == "A.poly")
          check(retried && badness(bd) < before && nodes > 0 && placed + 1 >= nodes,
                "public " + in.first + ": the boundary-node retry leaves fewer invalid blocks plus misplaced singularities (" +
                std::to_string(before) + " -> " + std::to_string(badness(bd)) + "), " + std::to_string(placed) + " of " +
                std::to_string(nodes) + " boundary nodes correctly placed");
        else
          check(badness(bd) <= before && (!retried || badness(bd) < before),
                "public " + in.first + ": the boundary-node retry is kept only when it leaves fewer invalid blocks plus misplaced "
                "singularities (" + std::to_string(before) + " -> " + std::to_string(badness(bd)) + ")");
        check_structure("public " + in.first + " after the boundary-node retry", m, bd, false);
        // flatmesh.off: a -1/4 singularity on a hole's border and a +1/4 one 1.5 edges from it (a dipole of the
        // discrete field) made a two-cornered block between them; they are cancelled (opposite indices, one of
        // them on the boundary, neither a node). The 210-degree corner's separatrix, captured by the +1/4
        // singularity 14 along the slot of its own curve, made it touch 4 blocks; it now starts from the -1/4
        // singularity merged with the corner and passes 14 (before that, the slot resolution refused the
        // capture). Then the blocks are valid
        if(in.first == "flatmesh.off")
        {
          bool pairs_ok = !seps.cancelled_pairs.empty();
          for(const auto& pr : seps.cancelled_pairs)
          {
            pairs_ok = pairs_ok && sings[pr.first].index_quarters == 1 && sings[pr.second].index_quarters == -1 &&
                       !seps.singularity_interior[pr.first] && !seps.singularity_interior[pr.second] &&
                       seps.singularity_boundary_blocks[pr.first] == 0 && seps.singularity_boundary_blocks[pr.second] == 0;
            for(const auto& n : bd.nodes) if(n.singularity == int(pr.first) || n.singularity == int(pr.second)) pairs_ok = false;
          }
          std::cout << "    " << seps.cancelled_pairs.size() << " dipole(s) cancelled, " << seps.captures_refused
                    << " capture(s) refused" << std::endl;
          check(pairs_ok, "flatmesh: a +1/4 / -1/4 dipole at a hole is cancelled (no node, not interior)");
          check(bd.valid, "flatmesh: valid blocks after the boundary-node retry (" + bd.message + ")");
        }
        // A.poly: its 114-degree apex corner, merged with a -1/4 singularity an edge from it (valence 2), started
        // down along its own edge (the field turns fast there), cutting a triangle whose repair removed the line and
        // left a five-cornered apex block; it now starts along the singularity's radial direction. Then the blocks
        // are valid
        if(in.first == "A.poly")
          check(bd.valid, "A.poly: valid blocks after the boundary-node retry (" + bd.message + ")");
      }
    }
  }

  turn_scan();

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "total time " << secs << " s" << std::endl;
  if(failures) std::cout << failures << " check(s) FAILED" << std::endl;
  else std::cout << "all checks passed" << std::endl;
  assert(failures == 0);
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
