// Tests of the readers and writers of Cross_field_quad_meshing (IO/*.h).
// Run from test/Cross_field_quad_meshing (or a copy of it): data/ is read by relative path.
// Checks that need the team folder (CFQM_SHARED_DIR), python3, quadcheck.py or the gmsh
// python module are skipped, with a message, when those are missing.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace CIO = CGAL::Cross_field_quad_meshing::IO;
namespace fs = std::filesystem;

#ifndef CFQM_SHARED_DIR
#define CFQM_SHARED_DIR ""
#endif

static int failures = 0;
static int checks = 0;

static void check(bool ok, const std::string& what)
{
  ++checks;
  if(ok)
    std::cout << "  ok    " << what << "\n";
  else
  {
    std::cout << "  FAIL  " << what << "\n";
    ++failures;
  }
}

// the team folder: compile-time default, overridable with the environment variable CFQM_SHARED_DIR
static std::string shared_dir()
{
  const char* env = std::getenv("CFQM_SHARED_DIR");
  return env ? std::string(env) : std::string(CFQM_SHARED_DIR);
}
static bool have_shared() { return !shared_dir().empty() && fs::is_directory(shared_dir()); }

static std::string read_text(const std::string& f)
{
  std::ifstream is(f, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

// Runs f, expects Invalid_input whose one-line message contains every string in `parts`.
static void expect_error(const std::string& what, const std::function<void()>& f, const std::vector<std::string>& parts)
{
  try
  {
    f();
    check(false, what + ": expected Invalid_input, nothing thrown");
  }
  catch(const CFQM::Invalid_input& e)
  {
    const std::string m = e.what();
    bool ok = m.find('\n') == std::string::npos;
    std::string missing;
    for(const std::string& p : parts)
      if(m.find(p) == std::string::npos) { ok = false; missing += " '" + p + "'"; }
    check(ok, what + " -> \"" + m + "\"" + (missing.empty() ? "" : " (missing" + missing + ")"));
  }
  catch(const std::exception& e)
  {
    check(false, what + ": wrong exception type: " + e.what());
  }
}

// "small": {... "triangles": N, "vertices": M ...} of an info.json
static bool small_counts(const std::string& info, std::size_t& nt, std::size_t& nv)
{
  const std::string s = read_text(info);
  const std::size_t p = s.find("\"small\"");
  if(p == std::string::npos) return false;
  const std::size_t pt = s.find("\"triangles\":", p), pv = s.find("\"vertices\":", p);
  if(pt == std::string::npos || pv == std::string::npos) return false;
  nt = std::strtoul(s.c_str() + pt + 12, nullptr, 10);
  nv = std::strtoul(s.c_str() + pv + 11, nullptr, 10);
  return true;
}

static bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// ------------------------------------------------------------------------------------------------
static void test_poly()
{
  std::cout << "== .poly reader\n";
  {
    const auto d = CIO::read_poly<K>("data/public/face.poly");
    check(d.points.size() == 26 && d.segments.size() == 22 && d.hole_seeds.size() == 3,
          "face.poly: 26 vertices, 22 segments, 3 holes");
    check(d.segments[0][0] == 0 && d.segments[0][1] == 1 && d.points[1] == K::Point_2(100, 50),
          "face.poly: 1-based ids converted to 0-based indices");
    check(d.hole_seeds[0] == K::Point_2(0, -50), "face.poly: hole seed with trailing comment");
    check(d.source == "data/public/face.poly", "source holds the file name");
  }
  {
    const auto d = CIO::read_poly<K>("data/public/double_hex3.poly");
    check(d.points.size() == 16 && d.segments.size() == 16 && d.hole_seeds.size() == 2,
          "double_hex3.poly: 16 vertices, 16 segments, 2 holes");
  }
  for(const char* f : {"data/handmade/square_hole_0based.poly", "data/handmade/square_hole_1based.poly"})
  {
    const auto d = CIO::read_poly<K>(f);
    bool ok = d.points.size() == 8 && d.segments.size() == 8 && d.hole_seeds.size() == 1;
    ok = ok && d.segments[0][0] == 0 && d.segments[0][1] == 1 && d.segments[7][0] == 7 && d.segments[7][1] == 4;
    ok = ok && d.points[4] == K::Point_2(0.25, 0.25) && d.hole_seeds[0] == K::Point_2(0.5, 0.5);
    check(ok, std::string(f) + ": 8 vertices, 8 segments (0-based 0-1 ... 7-4), 1 hole");
  }
  {
    std::istringstream is("# in memory\n3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n3 0\n0 0 1\n1 1 2\n2 2 0\n");
    const auto d = CIO::read_poly<K>(is, "memory.poly");
    check(d.points.size() == 3 && d.segments.size() == 3 && d.hole_seeds.empty() && d.source == "memory.poly",
          "stream overload, file without hole section");
  }
  const std::string fish = shared_dir() + "/data/public/planar/cgal/fish.poly";
  if(have_shared() && fs::exists(fish))
  {
    const auto d = CIO::read_poly<K>(fish);
    check(d.points.size() == 15 && d.segments.size() == 16 && d.hole_seeds.empty(),
          "fish.poly (no hole section): 15 vertices, 16 segments, 0 holes");
  }
  else
    std::cout << "  skip  fish.poly (no CFQM_SHARED_DIR)\n";
  const std::string apoly = shared_dir() + "/data/public/planar/triangle/A.poly";
  if(have_shared() && fs::exists(apoly))
  {
    const auto d = CIO::read_poly<K>(apoly);
    check(d.points.size() == 29 && d.segments.size() == 29 && d.hole_seeds.size() == 1,
          "A.poly (one attribute per vertex): 29 vertices, 29 segments, 1 hole");
  }

  auto bad = [](const std::string& file, const std::vector<std::string>& parts) {
    std::vector<std::string> p = parts;
    p.push_back(file);
    expect_error("read_poly(" + file + ")", [&]() { CIO::read_poly<K>(file); }, p);
  };
  bad("data/bad/does_not_exist.poly", {"cannot open"});
  bad("data/bad/empty.poly", {"empty file"});
  bad("data/bad/truncated.poly", {"truncated", "vertex 4 of 4"});
  bad("data/bad/truncated_segments.poly", {"truncated", "segment 2 of 3"});
  bad("data/bad/nonnumeric.poly", {"line 3", "non-numeric", "'abc'"});
  bad("data/bad/nan.poly", {"line 3", "non-finite", "nan"});
  bad("data/bad/inf.poly", {"line 4", "non-finite", "inf"});
  bad("data/bad/segment_out_of_range.poly", {"line 7", "segment 2 uses vertex 9, out of range 1..3"});
  bad("data/bad/segment_same_ends.poly", {"line 7", "segment 2 has both ends at vertex 2"});
  bad("data/bad/duplicate_vertex_id.poly", {"line 4", "duplicate vertex id 1"});
  bad("data/bad/dimension3.poly", {"line 1", "dimension is 3, expected 2"});
  bad("data/bad/node_file.poly", {"line 2", ".node file"});
  check(CIO::is_polygon_file<K>("a/b/x.POLY") && !CIO::is_polygon_file<K>("x.off") && !CIO::is_polygon_file("poly"),
        "is_polygon_file: .poly (any case) only");
}

// ------------------------------------------------------------------------------------------------
static void test_msh_reader()
{
  std::cout << "== .msh reader\n";
  for(const auto& entry : fs::directory_iterator("data/bench/planar"))
  {
    const std::string dir = entry.path().string();
    std::size_t nt = 0, nv = 0;
    if(!small_counts(dir + "/info.json", nt, nv))
    {
      check(false, dir + "/info.json has a \"small\" section");
      continue;
    }
    const auto soup = CIO::read_msh(dir + "/small.msh");
    check(soup.version == "4.1" && soup.triangles.size() == nt,
          dir + "/small.msh (4.1): " + std::to_string(soup.triangles.size()) + " triangles, info.json says " + std::to_string(nt));
    Mesh m;
    const auto warnings = CIO::read_triangle_mesh(dir + "/small.msh", m);
    check(m.number_of_vertices() == nv && m.number_of_faces() == nt && warnings.empty() && CGAL::is_valid_polygon_mesh(m),
          dir + "/small.msh as a mesh: V=" + std::to_string(m.number_of_vertices()) + " (expected " + std::to_string(nv)
          + "), F=" + std::to_string(m.number_of_faces()) + ", no warnings");
  }
  {
    const auto soup = CIO::read_msh("data/handmade/two_triangles_22.msh");
    check(soup.version == "2.2" && soup.points.size() == 5 && soup.triangles.size() == 2 && soup.node_tags[4] == 50
          && soup.element_tags[1] == 4 && soup.entity_tags[0] == 7 && soup.ignored_elements.at(15) == 2,
          "hand-made 2.2: 5 nodes, 2 triangles (tags 3, 4, elementary tag 7), 2 points and 1 line ignored");
    Mesh m;
    const auto w = CIO::read_triangle_mesh("data/handmade/two_triangles_22.msh", m);
    check(m.number_of_vertices() == 4 && m.number_of_faces() == 2 && w.size() == 1 && w[0].find("dropped 1") != std::string::npos,
          "hand-made 2.2 as a mesh: 4 vertices (unused node dropped, with a warning), 2 faces");
  }
  {
    const auto soup = CIO::read_msh("data/handmade/square_41_sparse_tags.msh");
    bool ok = soup.points.size() == 5 && soup.triangles.size() == 4 && soup.node_tags == std::vector<std::size_t>({2, 7, 9, 11, 90});
    ok = ok && soup.points[4][0] == 0.5 && soup.triangles[0] == std::array<std::size_t, 3>{{0, 1, 4}};
    ok = ok && soup.entity_tags == std::vector<int>({1, 1, 2, 2}) && soup.element_tags[3] == 12;
    check(ok, "hand-made 4.1: non-contiguous node tags over 3 blocks, 4 triangles in 2 entities, $Comments skipped");
    Mesh m;
    CIO::read_triangle_mesh("data/handmade/square_41_sparse_tags.msh", m);
    check(m.number_of_vertices() == 5 && m.number_of_faces() == 4, "hand-made 4.1 as a mesh: 5 vertices, 4 faces");
  }
  auto bad = [](const std::string& file, const std::vector<std::string>& parts) {
    std::vector<std::string> p = parts;
    p.push_back(file);
    expect_error("read_triangle_mesh(" + file + ")", [&]() { Mesh m; CIO::read_triangle_mesh(file, m); }, p);
  };
  bad("data/bad/binary.msh", {"binary .msh is not supported, save as ASCII"});
  bad("data/bad/truncated.msh", {"truncated", "$Nodes"});
  bad("data/bad/undefined_node.msh", {"element 1 uses node 9", "not defined"});
  bad("data/bad/nonnumeric.msh", {"line 7", "non-numeric", "'zero'"});
  bad("data/bad/duplicate_node.msh", {"duplicate node tag 2"});
  bad("data/bad/nan.msh", {"node 2", "non-finite"});
  bad("data/bad/no_triangles.msh", {"no triangles"});
  bad("data/bad/missing.msh", {"does not exist"});
}

// ------------------------------------------------------------------------------------------------
static double mesh_area(const Mesh& m)
{
  double area = 0;
  for(auto f : m.faces())
  {
    auto h = m.halfedge(f);
    area += std::sqrt(CGAL::to_double(CGAL::squared_area(m.point(m.source(h)), m.point(m.target(h)),
                                                         m.point(m.target(m.next(h))))));
  }
  return area;
}

static void test_surface_reader()
{
  std::cout << "== OFF/OBJ/PLY/STL reader and soup validation\n";
  for(const auto& entry : fs::directory_iterator("data/bench/surfaces"))
  {
    const std::string dir = entry.path().string();
    std::size_t nt = 0, nv = 0;
    if(!small_counts(dir + "/info.json", nt, nv)) { check(false, dir + "/info.json readable"); continue; }
    Mesh m;
    const auto warnings = CIO::read_triangle_mesh(dir + "/small.off", m);
    check(m.number_of_vertices() == nv && m.number_of_faces() == nt && warnings.empty(),
          dir + "/small.off: V=" + std::to_string(m.number_of_vertices()) + " F=" + std::to_string(m.number_of_faces())
          + " as in info.json, no warnings");
  }
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh("data/handmade/duplicated_vertices.off", m);
    check(m.number_of_vertices() == 4 && m.number_of_faces() == 2 && w.size() == 1
          && w[0].find("merged 2 duplicated vertices") != std::string::npos,
          "duplicated vertices merged with a warning: " + (w.empty() ? std::string() : w[0]));
  }
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh("data/handmade/inconsistent_orientation.off", m);
    bool consistent = true;
    for(auto h : m.halfedges())
      if(!m.is_border(h) && !m.is_border(m.opposite(h)) && m.face(h) == m.face(m.opposite(h))) consistent = false;
    check(m.number_of_faces() == 2 && CGAL::is_valid_polygon_mesh(m) && consistent && w.size() == 1
          && w[0].find("orientation was inconsistent") != std::string::npos,
          "inconsistent orientation fixed with a warning: " + (w.empty() ? std::string() : w[0]));
  }
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh("data/handmade/polygons.obj", m);
    const double area = mesh_area(m);
    check(m.number_of_faces() == 6 && m.number_of_vertices() == 8 && std::fabs(area - 4.0) < 1e-12 && w.size() == 1
          && w[0].find("triangulated 2 non-triangular faces") != std::string::npos,
          "OBJ with a non-convex hexagon and a quad: triangulated into 6 triangles of total area 4, warning");
  }
  for(const char* f : {"data/handmade/square.stl", "data/handmade/square.ply"})
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh(f, m);
    check(m.number_of_vertices() == 4 && m.number_of_faces() == 2 && w.empty(), std::string(f) + ": V=4, F=2, no warnings");
  }
  {
    Mesh m;
    CIO::read_triangle_mesh("data/handmade/square.ply", m);
    CIO::read_triangle_mesh("data/bench/surfaces/torus/small.off", m);
    check(m.number_of_faces() == 3482 && m.number_of_vertices() == 1741, "reading into a non-empty mesh replaces its content");
  }
  const std::string beetle = shared_dir() + "/data/public/surfaces/libigl-tutorial-data/beetle.off";
  if(have_shared() && fs::exists(beetle))
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh(beetle, m);
    check(m.number_of_faces() == 38656 && CGAL::is_valid_polygon_mesh(m),
          "beetle.off (2 coincident but distinct vertices): 38656 faces" + (w.empty() ? std::string() : ", warning: " + w[0]));
  }
  const std::string bob = shared_dir() + "/data/public/surfaces/geometry-central/bob_small.ply";
  if(have_shared() && fs::exists(bob))
  {
    Mesh m;
    CIO::read_triangle_mesh(bob, m);
    check(m.number_of_faces() == 500 && m.number_of_vertices() == 250, "bob_small.ply (binary PLY): V=250, F=500");
  }
  const std::string cat = shared_dir() + "/data/public/surfaces/geometry-central/cat_head.obj";
  if(have_shared() && fs::exists(cat))
  {
    Mesh m;
    CIO::read_triangle_mesh(cat, m);
    check(m.number_of_faces() == 248 && m.number_of_vertices() == 131, "cat_head.obj: V=131, F=248");
  }
  if(!have_shared()) std::cout << "  skip  public surfaces (no CFQM_SHARED_DIR)\n";

  auto bad = [](const std::string& file, const std::vector<std::string>& parts) {
    std::vector<std::string> p = parts;
    p.push_back(file);
    expect_error("read_triangle_mesh(" + file + ")", [&]() { Mesh m; CIO::read_triangle_mesh(file, m); }, p);
  };
  bad("data/bad/missing.off", {"cannot open", "does not exist"});
  bad("data/bad/empty.off", {"empty file"});
  bad("data/bad/truncated.off", {"cannot parse OFF", "truncated", "2 faces, found 1"});
  bad("data/bad/nan.off", {"line 4", "vertex 1 has a non-finite coordinate 'nan'"});
  bad("data/bad/face_out_of_range.off", {"line 6", "face 0 uses vertex 7, out of range 0..2"});
  bad("data/bad/repeated_vertex.off", {"face 0 uses vertex 1 twice"});
  bad("data/bad/degenerate.off", {"face 1 is degenerate (zero area)"});
  bad("data/bad/nonmanifold_edge.off", {"non-manifold edge between vertex 0 and vertex 1", "3 faces"});
  bad("data/bad/nonmanifold_vertex.off", {"non-manifold vertex 0", "2 separate fans"});
  bad("data/bad/two_components.off", {"2 connected components (sizes 1, 1", "split the mesh"});
  bad("data/bad/moebius.off", {"not orientable"});
  bad("data/bad/nonnumeric.obj", {"line 2", "non-numeric coordinate 'zero'"});
  bad("data/bad/truncated.ply", {"cannot parse PLY (malformed or truncated)"});
  bad("data/bad/truncated.stl", {"no faces read", "STL"});
  bad("data/bad/unknown_extension.xyz", {"unknown extension '.xyz'"});
  bad("data/handmade/square_hole_0based.poly", {"planar domain", "read_poly"});
}

// ------------------------------------------------------------------------------------------------
// minimal legacy-VTK parse: counts of points, cells, each cell type, and of each data array's values
struct Vtk_summary
{
  std::size_t points = 0, cells = 0, cell_data = 0, point_data = 0;
  std::map<int, std::size_t> types;
  std::map<std::string, std::size_t> array_values;  // name -> number of values
  std::vector<double> first_point;
};

static Vtk_summary parse_vtk(const std::string& file)
{
  Vtk_summary s;
  std::ifstream is(file);
  std::string w;
  std::string header;
  std::getline(is, header);
  while(is >> w)
  {
    if(w == "POINTS")
    {
      std::string type;
      is >> s.points >> type;
      for(std::size_t i = 0; i < 3 * s.points; ++i)
      {
        std::string v;
        is >> v;
        if(i < 3) s.first_point.push_back(std::strtod(v.c_str(), nullptr));
      }
    }
    else if(w == "CELLS")
    {
      std::size_t size;
      is >> s.cells >> size;
      for(std::size_t i = 0; i < size; ++i) is >> w;
    }
    else if(w == "CELL_TYPES")
    {
      std::size_t n;
      is >> n;
      for(std::size_t i = 0; i < n; ++i) { int t; is >> t; ++s.types[t]; }
    }
    else if(w == "CELL_DATA") is >> s.cell_data;
    else if(w == "POINT_DATA") is >> s.point_data;
    else if(w == "SCALARS" || w == "VECTORS")
    {
      const bool vec = (w == "VECTORS");
      std::string name, type, rest;
      is >> name >> type;
      if(!vec) { is >> rest; is >> rest; is >> rest; }  // "1" "LOOKUP_TABLE" "default"
      const std::size_t n = (s.point_data > 0 ? s.point_data : s.cell_data);
      for(std::size_t i = 0; i < (vec ? 3 : 1) * n; ++i) is >> rest;
      s.array_values[name] = n;
    }
  }
  return s;
}

static Mesh quad_grid(int nx, int ny)
{
  Mesh m;
  CGAL::make_grid(nx, ny, m, [](int i, int j) {
    return Point_3(std::sqrt(2.0) * i / 3.0, 0.1 * j + 1e-3 * std::sin(i * 1.0), 0.0);
  }, false);
  return m;
}

static bool run(const std::string& cmd) { return std::system(cmd.c_str()) == 0; }

static void test_writers(const fs::path& tmp)
{
  std::cout << "== writers\n";
  // --- .msh round trip on a triangle mesh: counts and bit-exact coordinates
  {
    Mesh m;
    CIO::read_triangle_mesh("data/bench/surfaces/sphere/small.off", m);
    const std::string out = (tmp / "sphere.msh").string();
    CIO::write_mesh(out, m);
    Mesh r;
    const auto w = CIO::read_triangle_mesh(out, r);
    bool exact = r.number_of_vertices() == m.number_of_vertices() && r.number_of_faces() == m.number_of_faces() && w.empty();
    auto it = r.vertices().begin();
    for(auto v : m.vertices())
    {
      if(!exact) break;
      const Point_3 &p = m.point(v), &q = r.point(*it++);
      exact = same_bits(p.x(), q.x()) && same_bits(p.y(), q.y()) && same_bits(p.z(), q.z());
    }
    check(exact, "write .msh (4.1) then read: same counts, bit-exact coordinates in the same order");
  }
  // --- quads with entities and data, .msh and .vtk
  Mesh q = quad_grid(6, 4);
  const std::size_t nf = q.number_of_faces(), nv = q.number_of_vertices();
  CIO::Mesh_attachments a;
  std::vector<double> quality, vvalue;
  std::vector<std::array<double, 3> > dirs;
  for(std::size_t i = 0; i < nf; ++i)
  {
    a.face_entity.push_back(i < nf / 2 ? 0 : 3);
    quality.push_back(i == 1 ? std::nan("") : 0.5 + 0.01 * i);
    dirs.push_back({{1.0, 0.1 * i, 0.0}});
  }
  for(std::size_t i = 0; i < nv; ++i) vvalue.push_back(std::sqrt(double(i)));
  a.face_scalars.push_back({"quality", quality});
  a.face_vectors.push_back({"cross field", dirs});
  a.vertex_scalars.push_back({"distance", vvalue});
  a.polylines.push_back({{{0, 0, 0}}, {{0.5, 0.1, 0}}, {{1, 0.2, 0}}});
  a.polylines.push_back({{{0, 0.3, 0}}, {{0.5, 0.3, 0}}});
  a.polyline_values = {1, 2};
  a.polyline_value_name = "separatrix";
  a.points = {{{0.2, 0.2, 0}}, {{0.4, 0.2, 0}}, {{0.6, 0.2, 0}}};
  a.point_values = {0.25, -0.25, 0.25};
  a.point_value_name = "singularity_index";

  const std::string qmsh = (tmp / "quads.msh").string();
  CIO::write_mesh(qmsh, q, a);
  {
    const std::string text = read_text(qmsh);
    check(text.find("$Entities\n0 0 2 0\n") != std::string::npos && text.find("$ElementData\n1\n\"quality\"") != std::string::npos
          && text.find("$NodeData\n1\n\"distance\"") != std::string::npos
          && text.find("\n2 1 3 12\n") != std::string::npos && text.find("\n2 4 3 12\n") != std::string::npos,
          "quads.msh: 2 surface entities (tags 0,3 shifted to 1,4), quad blocks, $ElementData and $NodeData views");
    const auto soup = CIO::read_msh(qmsh);
    check(soup.triangles.empty() && soup.ignored_elements.at(3) == nf && soup.points.size() == nv,
          "quads.msh read back: " + std::to_string(nv) + " nodes, " + std::to_string(nf) + " quads (type 3)");
  }
  // mixed triangles and quads
  {
    Mesh mixed;
    auto v0 = mixed.add_vertex(Point_3(0, 0, 0)), v1 = mixed.add_vertex(Point_3(1, 0, 0)),
         v2 = mixed.add_vertex(Point_3(1, 1, 0)), v3 = mixed.add_vertex(Point_3(0, 1, 0)),
         v4 = mixed.add_vertex(Point_3(2, 0.5, 0));
    mixed.add_face(v0, v1, v2, v3);
    mixed.add_face(v1, v4, v2);
    const std::string f = (tmp / "mixed.msh").string();
    CIO::write_mesh(f, mixed);
    const auto soup = CIO::read_msh(f);
    check(soup.triangles.size() == 1 && soup.ignored_elements.at(3) == 1 && soup.element_tags[0] == 2,
          "mixed.msh: one quad block and one triangle block, element tags follow faces(m)");
  }

  const std::string qvtk = (tmp / "quads.vtk").string();
  CIO::write_mesh(qvtk, q, a);
  {
    std::ostringstream msh_stream, vtk_stream;
    CIO::write_msh(msh_stream, q, a);
    CIO::write_vtk(vtk_stream, q, a);
    const std::string again = (tmp / "again.msh").string();
    CIO::write_msh(again, q, a);
    check(msh_stream.str() == read_text(qmsh) && vtk_stream.str() == read_text(qvtk) && read_text(again) == read_text(qmsh),
          "stream writers give the same bytes as write_mesh; writing twice gives identical files");
  }
  {
    Vtk_summary s = parse_vtk(qvtk);
    const std::size_t ncells = nf + 3 + 3;
    bool ok = s.points == nv + 5 + 3 && s.cells == ncells && s.types[9] == nf && s.types[3] == 3 && s.types[1] == 3;
    ok = ok && s.cell_data == ncells && s.point_data == nv + 8;
    for(const char* name : {"cell_kind", "block", "quality", "cross_field", "polyline_id", "separatrix", "singularity_index"})
      ok = ok && s.array_values.count(name) && s.array_values.at(name) == ncells;
    ok = ok && s.array_values.count("distance") && s.array_values.at("distance") == nv + 8;
    check(ok, "quads.vtk: points, cells (9 quads, 3 lines, 1 vertex), every cell array has one value per cell");
    check(read_text(qvtk).find("nan") != std::string::npos, "quads.vtk: NaN padding written as 'nan'");
  }
  // --- OFF / OBJ through CGAL
  for(const char* ext : {".off", ".obj"})
  {
    const std::string f = (tmp / (std::string("quads") + ext)).string();
    CIO::write_mesh(f, q, a);
    Mesh r;
    const bool ok = CGAL::IO::read_polygon_mesh(f, r);
    bool exact = ok && r.number_of_vertices() == nv && r.number_of_faces() == nf;
    auto it = r.vertices().begin();
    for(auto v : q.vertices())
    {
      if(!exact) break;
      exact = same_bits(q.point(v).x(), r.point(*it).x()) && same_bits(q.point(v).y(), r.point(*it).y());
      ++it;
    }
    check(exact, std::string("write ") + ext + " then CGAL read: same counts, bit-exact coordinates");
  }

  // --- external checkers
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const bool have_python = run(python + " -c \"import sys\" > /dev/null 2>&1");
  const std::string quadcheck = shared_dir() + "/tools/quadcheck.py";
  if(have_python && have_shared() && fs::exists(quadcheck))
  {
    for(const std::string& f : {qmsh, qvtk})
    {
      const std::string json = f + ".json";
      const bool ok = run(python + " " + quadcheck + " " + f + " --json " + json + " > /dev/null 2>&1");
      const std::string j = read_text(json);
      check(ok && j.find("\"quads\": " + std::to_string(nf)) != std::string::npos && j.find("\"count\": 2") != std::string::npos,
            "quadcheck.py reads " + fs::path(f).filename().string() + ": " + std::to_string(nf) + " quads, 2 blocks");
    }
  }
  else
    std::cout << "  skip  quadcheck.py (no python3 or no CFQM_SHARED_DIR)\n";
  if(have_python && run(python + " -c \"import gmsh\" > /dev/null 2>&1"))
  {
    const std::string script = (tmp / "open_in_gmsh.py").string();
    std::ofstream py(script);
    py << "import sys, gmsh\n"
          "gmsh.initialize(['gmsh', '-v', '0'])\n"
          "gmsh.open(sys.argv[1])\n"
          "types, tags, nodes = gmsh.model.mesh.getElements()\n"
          "n = {int(t): len(e) for t, e in zip(types, tags)}\n"
          "ntags, coords, _ = gmsh.model.mesh.getNodes()\n"
          "with open(sys.argv[2], 'w') as f:\n"
          "    f.write('%d %d %d %d %d %d %d\\n' % (n.get(2, 0), n.get(3, 0), n.get(1, 0), n.get(15, 0),\n"
          "            len(gmsh.model.getEntities(2)), len(ntags), len(gmsh.view.getTags())))\n"
          "gmsh.finalize()\n";
    py.close();
    for(const std::string& f : {qmsh, qvtk})
    {
      const std::string result = f + ".gmsh.txt";
      const bool ok = run(python + " " + script + " " + f + " " + result + " > /dev/null 2>&1");
      std::istringstream rs(read_text(result));
      std::size_t t = 9, quads = 0, lines = 0, points = 0, ent = 0, nodes = 0, views = 0;
      rs >> t >> quads >> lines >> points >> ent >> nodes >> views;
      const bool is_msh = (f == qmsh);
      // Gmsh reads the mesh of a legacy VTK file but not its data arrays
      check(ok && t == 0 && quads == nf && (is_msh ? (lines == 0 && points == 0 && ent == 2 && nodes == nv && views == 3)
                                                   : (lines == 3 && points == 3)),
            "Gmsh opens " + fs::path(f).filename().string() + ": " + std::to_string(quads) + " quads, " + std::to_string(lines)
            + " lines, " + std::to_string(points) + " points, " + std::to_string(ent) + " surfaces, " + std::to_string(nodes)
            + " nodes, " + std::to_string(views) + " views");
    }
    // files written by Gmsh itself: 2.2 ASCII and 4.1 binary
    const std::string convert = (tmp / "convert_with_gmsh.py").string();
    std::ofstream cv(convert);
    cv << "import sys, gmsh\n"
          "gmsh.initialize(['gmsh', '-v', '0'])\n"
          "gmsh.open(sys.argv[1])\n"
          "gmsh.option.setNumber('Mesh.MshFileVersion', 2.2)\n"
          "gmsh.write(sys.argv[2])\n"
          "gmsh.option.setNumber('Mesh.MshFileVersion', 4.1)\n"
          "gmsh.option.setNumber('Mesh.Binary', 1)\n"
          "gmsh.write(sys.argv[3])\n"
          "gmsh.finalize()\n";
    cv.close();
    const std::string src = "data/bench/planar/plate4holes/small.msh";
    const std::string v22 = (tmp / "gmsh22.msh").string(), bin = (tmp / "gmsh_binary.msh").string();
    if(run(python + " " + convert + " " + src + " " + v22 + " " + bin + " > /dev/null 2>&1"))
    {
      Mesh m41, m22;
      CIO::read_triangle_mesh(src, m41);
      const auto soup = CIO::read_msh(v22);
      CIO::read_triangle_mesh(v22, m22);
      bool same = soup.version == "2.2" && m22.number_of_vertices() == m41.number_of_vertices()
                  && m22.number_of_faces() == m41.number_of_faces();
      auto it = m22.vertices().begin();
      for(auto v : m41.vertices())
      {
        if(!same) break;
        same = m41.point(v) == m22.point(*it++);
      }
      check(same, "a 2.2 file written by Gmsh reads as the same mesh as its 4.1 source (" + std::to_string(m22.number_of_faces())
                  + " triangles)");
      expect_error("read_triangle_mesh(binary .msh written by Gmsh)", [&]() { Mesh b; CIO::read_triangle_mesh(bin, b); },
                   {bin, "binary .msh is not supported, save as ASCII"});
    }
    else
      check(false, "Gmsh converts " + src + " to 2.2 and binary");
  }
  else
    std::cout << "  skip  Gmsh check (python3 module gmsh not found)\n";

  // --- failed writes leave nothing behind
  auto no_leftovers = [&](const std::string& stem) {
    for(const auto& e : fs::directory_iterator(tmp))
      if(e.path().filename().string().find(stem) != std::string::npos) return false;
    return true;
  };
  expect_error("write_mesh into a missing folder", [&]() { CIO::write_mesh((tmp / "no_such_dir" / "x.msh").string(), q); },
               {"no_such_dir", "does not exist"});
  check(!fs::exists(tmp / "no_such_dir"), "  ... and no folder or file was created");
  const std::string unknown = (tmp / "out.xyz").string();
  expect_error("write_mesh with an unknown extension", [&]() { CIO::write_mesh(unknown, q); }, {unknown, "unknown extension '.xyz'"});
  check(no_leftovers("out.xyz"), "  ... no file and no temporary file left");
  {
    CIO::Mesh_attachments wrong;
    wrong.face_scalars.push_back({"short", std::vector<double>(3, 1.0)});
    const std::string f = (tmp / "wrong_size.vtk").string();
    expect_error("write_mesh with a wrong-size array", [&]() { CIO::write_mesh(f, q, wrong); }, {f, "'short' has 3 values"});
    check(no_leftovers("wrong_size"), "  ... no file and no temporary file left");
  }
  {
    Mesh penta;
    std::vector<Mesh::Vertex_index> vs;
    for(int i = 0; i < 5; ++i) vs.push_back(penta.add_vertex(Point_3(std::cos(i * 1.2566), std::sin(i * 1.2566), 0)));
    penta.add_face(vs);
    const std::string f = (tmp / "penta.msh").string();
    expect_error("write .msh with a pentagon", [&]() { CIO::write_mesh(f, penta); }, {f, "face 0 has 5 vertices"});
    check(no_leftovers("penta"), "  ... no file and no temporary file left");
    // a failing write over an existing file keeps the old content
    CIO::write_mesh(qmsh + ".copy.msh", q);
    const std::string before = read_text(qmsh + ".copy.msh");
    expect_error("overwrite with a failing write", [&]() { CIO::write_mesh(qmsh + ".copy.msh", penta); }, {"5 vertices"});
    check(read_text(qmsh + ".copy.msh") == before, "  ... the previous file is unchanged");
  }
  {
    const std::string f = (tmp / "generic.txt").string();
    expect_error("write_file_atomically with a throwing writer", [&]() {
      CIO::write_file_atomically(f, [](std::ostream& os) { os << "partial"; throw std::runtime_error("boom"); });
    }, {f, "boom"});
    check(no_leftovers("generic"), "  ... no file and no temporary file left");
    CIO::write_file_atomically(f, [](std::ostream& os) { os << "hello\n"; });
    check(read_text(f) == "hello\n" && no_leftovers(".generic.txt.tmp"), "write_file_atomically writes the content, no temporary left");
  }
}

// ------------------------------------------------------------------------------------------------
static void write_text(const fs::path& f, const std::string& text)
{
  std::ofstream os(f, std::ios::binary);
  os << text;
}

static void test_fem_readers(const fs::path& tmp)
{
  std::cout << "== MFEM .mesh and DOLFIN .xml readers\n";
  // an L of three unit squares, clockwise like MFEM's own mfem.mesh, with comments and a boundary section
  const std::string l_shape =
    "MFEM mesh v1.0\n# comment\n\ndimension\n2\n\nelements\n3\n"
    "1 3 0 3 4 1\n1 3 1 4 5 2\n1 3 3 6 7 4\n\nboundary\n2\n1 1 0 1\n1 1 1 2\n\n"
    "vertices\n8\n2\n0 0\n1 0\n2 0\n0 1\n1 1\n2 1\n0 2\n1 2\n";
  const fs::path lf = tmp / "l.mesh";
  write_text(lf, l_shape);
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh(lf.string(), m);
    check(m.number_of_faces() == 6 && m.number_of_vertices() == 8 && std::fabs(mesh_area(m) - 3.0) < 1e-12
          && CGAL::is_valid_polygon_mesh(m) && w.size() == 1 && w[0].find("triangulated 3 non-triangular") != std::string::npos,
          "MFEM L-shape of 3 quads: 6 triangles, area 3, one warning: " + (w.empty() ? std::string() : w[0]));
  }
  const fs::path tf = tmp / "t.mesh";
  write_text(tf, "MFEM mesh v1.1\ndimension\n2\nelements\n2\n1 2 0 1 2\n2 2 0 2 3\nboundary\n0\n"
                 "vertices\n4\n3\n0 0 0\n2 0 0\n2 1 0\n0 1 0\nmfem_mesh_end\n");
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh(tf.string(), m);
    check(m.number_of_faces() == 2 && std::fabs(mesh_area(m) - 2.0) < 1e-12 && w.empty(),
          "MFEM v1.1 triangles with 3D vertices and the end marker: 2 triangles, area 2, no warning");
  }
  auto bad_mfem = [&](const std::string& what, const std::string& text, const std::vector<std::string>& parts) {
    const fs::path f = tmp / "bad.mesh";
    write_text(f, text);
    std::vector<std::string> all = parts;
    all.push_back(f.string());
    expect_error(what, [&]() { Mesh m; CIO::read_triangle_mesh(f.string(), m); }, all);
  };
  bad_mfem("MFEM NURBS mesh", "MFEM NURBS mesh v1.0\ndimension\n2\n", {"line 1", "NURBS", "not supported"});
  bad_mfem("MFEM 3D mesh", "MFEM mesh v1.0\ndimension\n3\n", {"line 3", "dimension 3"});
  bad_mfem("MFEM tetrahedron", "MFEM mesh v1.0\ndimension\n2\nelements\n1\n1 4 0 1 2 3\n", {"line 6", "geometry 4"});
  bad_mfem("MFEM vertex out of range",
           "MFEM mesh v1.0\ndimension\n2\nelements\n1\n1 2 0 1 7\nvertices\n3\n2\n0 0\n1 0\n0 1\n",
           {"line 6", "element 0 uses vertex 7", "out of range"});
  bad_mfem("MFEM truncated vertices", "MFEM mesh v1.0\ndimension\n2\nelements\n1\n1 2 0 1 2\nvertices\n3\n2\n0 0\n1 0\n",
           {"truncated", "vertices"});
  bad_mfem("MFEM non-numeric coordinate",
           "MFEM mesh v1.0\ndimension\n2\nelements\n1\n1 2 0 1 2\nvertices\n3\n2\n0 0\n1 x\n0 1\n",
           {"line 11", "non-numeric value 'x'"});
  bad_mfem("not an MFEM file", "hello\n", {"line 1", "not a supported MFEM mesh"});

  const fs::path xf = tmp / "d.xml";
  write_text(xf, "<?xml version=\"1.0\"?>\n<dolfin xmlns:dolfin=\"http://www.fenicsproject.org\">\n"
                 "  <mesh celltype=\"triangle\" dim=\"2\">\n    <vertices size=\"4\">\n"
                 "      <vertex index=\"0\" x=\"0\" y=\"0\"/>\n      <vertex index=\"1\" x=\"3\" y=\"0\"/>\n"
                 "      <vertex index=\"2\" x=\"3\" y=\"1\"/>\n      <vertex index=\"3\" x=\"0\" y=\"1\"/>\n    </vertices>\n"
                 "    <cells size=\"2\">\n      <triangle index=\"0\" v0=\"0\" v1=\"1\" v2=\"2\"/>\n"
                 "      <triangle index=\"1\" v0=\"0\" v1=\"2\" v2=\"3\"/>\n    </cells>\n  </mesh>\n</dolfin>\n");
  {
    Mesh m;
    const auto w = CIO::read_triangle_mesh(xf.string(), m);
    check(m.number_of_faces() == 2 && m.number_of_vertices() == 4 && std::fabs(mesh_area(m) - 3.0) < 1e-12 && w.empty(),
          "DOLFIN XML: 2 triangles, area 3, no warning");
  }
  auto bad_xml = [&](const std::string& what, const std::string& body, const std::vector<std::string>& parts) {
    const fs::path f = tmp / "bad.xml";
    write_text(f, "<?xml version=\"1.0\"?>\n<dolfin>\n" + body + "</dolfin>\n");
    std::vector<std::string> all = parts;
    all.push_back(f.string());
    expect_error(what, [&]() { Mesh m; CIO::read_triangle_mesh(f.string(), m); }, all);
  };
  bad_xml("DOLFIN tetrahedra", "<mesh celltype=\"tetrahedron\" dim=\"3\">\n</mesh>\n", {"line 3", "tetrahedron"});
  bad_xml("DOLFIN missing y", "<mesh celltype=\"triangle\" dim=\"2\">\n<vertex index=\"0\" x=\"0\"/>\n</mesh>\n",
          {"line 4", "missing attribute y"});
  bad_xml("DOLFIN vertex out of range",
          "<mesh celltype=\"triangle\" dim=\"2\">\n<vertex index=\"0\" x=\"0\" y=\"0\"/>\n<vertex index=\"1\" x=\"1\" y=\"0\"/>\n"
          "<vertex index=\"2\" x=\"0\" y=\"1\"/>\n<triangle index=\"0\" v0=\"0\" v1=\"1\" v2=\"9\"/>\n</mesh>\n",
          {"line 7", "triangle 0 uses vertex 9"});
  bad_xml("DOLFIN no cells", "", {"no <mesh"});

  if(!have_shared()) { std::cout << "  skip  public MFEM/DOLFIN files (no team folder)\n"; return; }
  const std::string pub = shared_dir() + "/data/public/planar/";
  if(fs::exists(pub + "mfem/square-disc.mesh"))
  {
    Mesh m;
    CIO::read_triangle_mesh(pub + "mfem/square-disc.mesh", m);
    // unit square minus a 24-gon of radius 0.2 (MANIFEST: 101 vertices, 154 triangles)
    const double hole = 0.5 * 24 * 0.04 * std::sin(2 * M_PI / 24);
    check(m.number_of_faces() == 154 && m.number_of_vertices() == 101 && std::fabs(mesh_area(m) - (1.0 - hole)) < 1e-3,
          "square-disc.mesh: 154 triangles, 101 vertices, area of the square minus the 24-gon");
  }
  if(fs::exists(pub + "dolfin/doughnut.xml"))
  {
    Mesh m;
    CIO::read_triangle_mesh(pub + "dolfin/doughnut.xml", m);
    const double annulus = M_PI * (2.2222 * 2.2222 - 1.2222 * 1.2222);
    check(m.number_of_faces() == 676 && m.number_of_vertices() == 386 && std::fabs(mesh_area(m) / annulus - 1) < 0.01,
          "doughnut.xml: 676 triangles, 386 vertices, area of the annulus within 1%");
  }
  if(fs::exists(pub + "mfem/mfem.mesh"))
  {
    Mesh m;
    CIO::read_triangle_mesh(pub + "mfem/mfem.mesh", m);
    check(m.number_of_faces() == 320 && CGAL::is_valid_polygon_mesh(m), "mfem.mesh (160 clockwise quads): 320 triangles");
  }
  expect_error("disc-nurbs.mesh", [&]() { Mesh m; CIO::read_triangle_mesh(pub + "mfem/disc-nurbs.mesh", m); },
               {"disc-nurbs.mesh", "NURBS", "not supported"});
}

int main()
{
  std::cout << std::boolalpha;
  if(!fs::is_directory("data"))
  {
    std::cerr << "test_io: run me from test/Cross_field_quad_meshing (data/ not found)\n";
    return EXIT_FAILURE;
  }
  std::random_device rd;
  const fs::path tmp = fs::temp_directory_path() / ("cfqm_test_io_" + std::to_string(rd()));
  fs::create_directories(tmp);
  try
  {
    test_poly();
    test_msh_reader();
    test_surface_reader();
    test_fem_readers(tmp);
    test_writers(tmp);
  }
  catch(const std::exception& e)
  {
    std::cout << "  FAIL  unexpected exception: " << e.what() << "\n";
    ++failures;
  }
  std::error_code ec;
  if(!std::getenv("CFQM_KEEP_TEST_FILES")) fs::remove_all(tmp, ec); else std::cout << "kept " << tmp << "\n";
  std::cout << checks - failures << " of " << checks << " checks passed\n";
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
