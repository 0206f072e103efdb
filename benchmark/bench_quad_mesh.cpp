// bench_quad_mesh: runs quad_mesh_planar_domain() on one of the paper's planar domains (built in code) and
// prints one JSON object with the numbers of the benchmark table (scripts/benchmark_quad_mesh.sh).
//
//   bench_quad_mesh DOMAIN H [--tri-size T] [--iterations N] [--lm L] [--sweeps S] [--msh FILE] [--svg FILE]
//
// DOMAIN: disk, ellipse_e071, ellipse_e095, plate4holes, plate7holes, square, lshape, square_hole.
// The domain is triangulated at size T (default H; boundary polygons with edges of at most min(H, T)/4), then
// quad-meshed at H.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>
#include <CGAL/Cross_field_quad_meshing/IO/svg.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace CFQMP = CGAL::Cross_field_quad_meshing::parameters;
typedef std::vector<std::vector<Point_2> > Loops;

static std::vector<Point_2> ellipse(double cx, double cy, double rx, double ry, double h, bool cw)
{
  const int n = std::max(32, int(std::ceil(2. * CGAL_PI * std::max(rx, ry) / (h / 4.))));
  std::vector<Point_2> p;
  for(int i = 0; i < n; ++i)
  {
    const double t = (cw ? -1. : 1.) * 2. * CGAL_PI * i / n;
    p.push_back(Point_2(cx + rx * std::cos(t), cy + ry * std::sin(t)));
  }
  return p;
}
static std::vector<Point_2> rectangle(double x0, double y0, double x1, double y1)
{
  return {Point_2(x0, y0), Point_2(x1, y0), Point_2(x1, y1), Point_2(x0, y1)};
}

static Loops domain(const std::string& name, double h)
{
  if(name == "disk") return {ellipse(0, 0, 1, 1, h, false)};
  if(name == "ellipse_e071") return {ellipse(0, 0, 1, std::sqrt(1. - 0.71 * 0.71), h, false)};
  if(name == "ellipse_e095") return {ellipse(0, 0, 1, std::sqrt(1. - 0.95 * 0.95), h, false)};
  if(name == "square") return {rectangle(0, 0, 1, 1)};
  if(name == "lshape") return {{Point_2(0, 0), Point_2(2, 0), Point_2(2, 1), Point_2(1, 1), Point_2(1, 2), Point_2(0, 2)}};
  if(name == "square_hole") return {rectangle(0, 0, 1, 1), ellipse(0.5, 0.5, 0.2, 0.2, h, true)};
  if(name == "plate4holes")
    return {rectangle(0, 0, 4, 2), ellipse(0.80, 0.70, 0.30, 0.30, h, true), ellipse(1.90, 1.25, 0.40, 0.40, h, true),
            ellipse(2.95, 0.60, 0.25, 0.25, h, true), ellipse(3.30, 1.40, 0.30, 0.30, h, true)};
  if(name == "plate7holes")
    return {rectangle(0, 0, 6, 3), ellipse(0.80, 0.80, 0.35, 0.35, h, true), ellipse(0.90, 2.15, 0.30, 0.30, h, true),
            ellipse(2.10, 1.40, 0.45, 0.45, h, true), ellipse(3.30, 0.65, 0.30, 0.30, h, true),
            ellipse(3.40, 2.30, 0.35, 0.35, h, true), ellipse(4.60, 1.50, 0.40, 0.40, h, true),
            ellipse(5.40, 0.55, 0.25, 0.25, h, true)};
  std::cerr << "bench_quad_mesh: unknown domain " << name << "\n";
  std::exit(2);
}

static std::string summary(const CFQM::Quality_summary& s)
{
  return "{\"min\": " + std::to_string(s.min) + ", \"mean\": " + std::to_string(s.mean) +
         ", \"frac_gt_0_9\": " + std::to_string(s.fraction_above_0_9) + "}";
}

int main(int argc, char** argv)
{
  if(argc < 3) { std::cerr << "usage: bench_quad_mesh DOMAIN H [--iterations N] [--lm L] [--sweeps S] [--msh FILE] [--svg FILE]\n"; return 2; }
  const std::string name = argv[1];
  const double h = std::atof(argv[2]);
  int iterations = 30, sweeps = 2, lm = 25; // the defaults of quad_mesh_planar_domain()
  std::string msh, svg;
  double tri = h;
  for(int i = 3; i + 1 < argc; i += 2)
  {
    const std::string a = argv[i];
    if(a == "--iterations") iterations = std::atoi(argv[i + 1]);
    else if(a == "--sweeps") sweeps = std::atoi(argv[i + 1]);
    else if(a == "--lm") lm = std::atoi(argv[i + 1]);
    else if(a == "--msh") msh = argv[i + 1];
    else if(a == "--svg") svg = argv[i + 1];
    else if(a == "--tri-size") tri = std::atof(argv[i + 1]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock(); // CPU time: the wall-clock timings are noisy on a shared machine
  Mesh tm;
  CFQM::triangulate_planar_domain(domain(name, std::min(h, tri)), tm, CFQMP::target_edge_length(tri));
  const double t_tri = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Mesh qm;
  std::cout << "{\"domain\": \"" << name << "\", \"h\": " << h << ", \"triangles\": " << tm.number_of_faces()
            << ", \"triangulate_s\": " << t_tri;
  try
  {
    const CFQM::Quad_mesh_result<Mesh> r =
      CFQM::quad_mesh_planar_domain(tm, qm, CFQMP::target_edge_length(h).smoothing_iterations(iterations).finishing_sweeps(sweeps).finishing_iterations(lm));
    const auto& t = r.timings;
    std::cout << ", \"ok\": true, \"quads\": " << qm.number_of_faces() << ", \"blocks\": " << r.decomposition.blocks.size()
              << ", \"singularities\": " << r.interior_singularities
              << ", \"irregular_interior\": " << r.irregular_interior_vertices
              << ", \"irregular_boundary\": " << r.irregular_boundary_vertices
              << ", \"eta_tfi\": " << summary(r.summary_tfi) << ", \"eta_winslow\": " << summary(r.summary_winslow)
              << ", \"eta_angles\": " << summary(r.summary_angle_smoothing)
              << ", \"eta\": " << summary(r.summary) << ", \"winslow_iterations\": " << r.winslow.iterations
              << ", \"winslow_factorizations\": " << r.winslow.factorizations << ", \"winslow_krylov_iterations\": " << r.winslow.krylov_iterations
              << ", \"lm_iterations\": " << r.angle_smoothing.iterations << ", \"lm_rejected\": " << r.angle_smoothing.rejected
              << ", \"lm_factorizations\": " << r.angle_smoothing.factorizations
              << ", \"time\": {\"cross_field\": " << t.cross_field << ", \"singularities\": " << t.singularities
              << ", \"separatrices\": " << t.separatrices << ", \"blocks\": " << t.blocks << ", \"meshing\": " << t.meshing
              << ", \"smoothing\": " << t.smoothing << ", \"angle_smoothing\": " << t.angle_smoothing << ", \"finishing\": " << t.finishing << ", \"total\": " << t.total
              << ", \"process_cpu\": " << double(std::clock() - c0) / CLOCKS_PER_SEC << "}";
    if(!msh.empty())
    {
      CFQM::IO::Mesh_attachments att;
      att.face_entity = r.quad_block;
      att.face_scalars.push_back({"quality", r.quality});
      CFQM::IO::write_mesh(msh, qm, att);
    }
    if(!svg.empty())
    {
      CFQM::IO::Svg_picture pic;
      for(std::size_t q = 0; q < r.mesh.quads.size(); ++q)
      {
        std::vector<Point_2> p;
        for(std::size_t v : r.mesh.quads[q]) p.push_back(Point_2(r.mesh.points[v][0], r.mesh.points[v][1]));
        pic.add_polygon(p, r.quad_block[q], "blocks");
        p.push_back(p.front());
        pic.add_polyline(p, r.quality[q] < 0.75 ? "#e31a1c" : "#333333", r.quality[q] < 0.75 ? "eta < 0.75" : "quad edges");
      }
      for(const auto& iv : r.irregular_vertices) pic.add_marked_point(r.mesh.points[iv.vertex][0], r.mesh.points[iv.vertex][1]);
      pic.save(svg);
    }
  }
  catch(const std::exception& e)
  {
    std::string m = e.what();
    for(char& c : m) if(c == '"' || c == '\\') c = '\'';
    std::cout << ", \"ok\": false, \"error\": \"" << m << "\"";
  }
  std::cout << "}" << std::endl;
  return 0;
}
