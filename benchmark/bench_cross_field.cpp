// Benchmark of compute_cross_field() (not a test): for a disk and the 4-hole plate meshed with
// CGAL Mesh_2 at several sizes, prints one line per mesh with the time and peak memory of the
// Ginzburg-Landau field, and the time of ONE sparse Cholesky factorisation + solve of the same
// mesh's real CR Laplacian (interior edges; the floor the field is compared with).
//
// usage: bench_cross_field [max_triangles [min_triangles [domain [verbose]]]]
//   max_triangles  default 150000: larger targets are skipped; min_triangles (default 0): smaller ones too
//   domain         "all" (default), "disk" or "plate4holes"; verbose: any fourth argument prints the solver's log
// environment: CFQM_BENCH_TARGET=N runs only meshes of about N triangles (e.g. 30000 for quick experiments).
//              CFQM_BENCH_DUMP=FILE appends each field's energy and singularities (index, position) to FILE, full
//              precision, to compare two builds' minimisers.
//              CFQM_BENCH_CONTINUATION="min_faces=N edge_ratio=R min_coarsening=C smooth=0|1 fine_start=0|1" overrides the
//              options of the coarse-mesh continuation stages (internal::Planar_continuation_options), e.g.
//              "min_faces=1000000000" for stages on the input mesh only; for curved surfaces complex_start=0|1,
//              surface_min_faces=N (1000000000: no settling stage), surface_tolerance=T, surface_budget=B,
//              surface_coarse=0|1 (the settling stage on a remeshed copy), surface_iterations=I (of the remeshing).
// usage: bench_cross_field --mesh FILE [repeats [verbose]]: the field of a triangle mesh (OFF file) (e.g. the small
//   bench meshes), repeats times (default 5), the median process CPU time; also dumps (CFQM_BENCH_DUMP).
// Wall times suffer when other processes share the cores: the cpu columns (process CPU time, std::clock)
// and their ratio are the steadier comparison then.

#include "bench_domains.h"

#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace CFQMP = CGAL::Cross_field_quad_meshing::parameters;
using cfqm_bench::disk;
using cfqm_bench::plate4holes;

long status_kib(const char* key)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k(key);
  while(std::getline(in, line))
    if(line.compare(0, k.size(), k) == 0) return std::atol(line.c_str() + k.size() + 1);
  return -1;
}

// resets VmHWM to the current RSS (Linux: write 5 to clear_refs)
void reset_peak()
{
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double cpu_seconds_since(std::clock_t c0) { return double(std::clock() - c0) / CLOCKS_PER_SEC; }

double floor_cpu_s = 0.; // CPU time of the last floor_time()

// one factorisation + solve of the real CR Laplacian restricted to interior edges
double floor_time(const Mesh& m)
{
  const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
  const CFQM::internal::Sp_matrix Kfull = CFQM::internal::cr_laplacian(d);
  std::vector<int> free_of(d.n_edges, -1);
  int nf = 0;
  for(std::size_t e = 0; e < d.n_edges; ++e) if(!d.edge_on_border[e]) free_of[e] = nf++;
  std::vector<Eigen::Triplet<double> > t;
  for(int c = 0; c < Kfull.outerSize(); ++c)
    for(CFQM::internal::Sp_matrix::InnerIterator it(Kfull, c); it; ++it)
      if(free_of[it.row()] >= 0 && free_of[c] >= 0) t.emplace_back(free_of[it.row()], free_of[c], it.value());
  CFQM::internal::Sp_matrix Kf(nf, nf);
  Kf.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(nf);
  Eigen::VectorXd x;
  CFQM::internal::Sparse_spd_solver solver;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const bool ok = solver.solve_once(Kf, b, x);
  const double s = seconds_since(t0);
  floor_cpu_s = cpu_seconds_since(c0);
  if(!ok) std::cerr << "floor: factorisation failed\n";
  return s;
}

// compute_cross_field() with the continuation options of $CFQM_BENCH_CONTINUATION (if set)
template <class Field, class NP>
CFQM::Cross_field_result field_of(const Mesh& m, Field field, const NP& np)
{
  CFQM::internal::Planar_continuation_options o;
  if(const char* env = std::getenv("CFQM_BENCH_CONTINUATION"))
  {
    std::istringstream in(env);
    std::string kv;
    while(in >> kv)
    {
      const std::size_t eq = kv.find('=');
      if(eq == std::string::npos) continue;
      const std::string k = kv.substr(0, eq);
      const double v = std::atof(kv.c_str() + eq + 1);
      if(k == "min_faces") o.min_faces = std::size_t(v);
      else if(k == "edge_ratio") o.edge_ratio = v;
      else if(k == "min_coarsening") o.min_coarsening = v;
      else if(k == "smooth") o.smooth_transferred = v != 0.;
      else if(k == "fine_start") o.fine_start = v != 0.;
      else if(k == "complex_start") o.complex_start = v != 0.;
      else if(k == "surface_min_faces") o.surface_settle_min_faces = std::size_t(v);
      else if(k == "surface_tolerance") o.surface_settle_tolerance = v;
      else if(k == "surface_budget") o.surface_settle_budget = int(v);
      else if(k == "surface_coarse") o.surface_coarse = v != 0.;
      else if(k == "surface_iterations") o.surface_remesh_iterations = int(v);
      else std::cerr << "CFQM_BENCH_CONTINUATION: unknown option " << k << "\n";
    }
  }
  return CFQM::internal::compute_cross_field_impl(m, field, np, o);
}

// appends the energy and the singularities of a field to $CFQM_BENCH_DUMP (if set)
template <class Sing>
void dump(const std::string& name, const CFQM::Cross_field_result& r, const Sing& sing)
{
  const char* file = std::getenv("CFQM_BENCH_DUMP");
  if(!file) return;
  std::ofstream out(file, std::ios::app);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s energy %.17g newton %d residual %.3e singularities %zu\n", name.c_str(), r.energy,
                r.newton_iterations, r.residual, sing.size());
  out << buf;
  for(const auto& s : sing)
  {
    std::snprintf(buf, sizeof buf, "  %d %.17g %.17g %.17g\n", s.index_quarters, s.position.x(), s.position.y(),
                  s.position.z());
    out << buf;
  }
}

int mesh_file_mode(int argc, char** argv)
{
  Mesh m;
  std::ifstream in(argv[2]); // OFF
  if(!(in >> m) || num_faces(m) == 0) { std::cerr << "cannot read " << argv[2] << "\n"; return EXIT_FAILURE; }
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const bool verbose = argc > 4;
  std::vector<double> cpu;
  CFQM::Cross_field_result r;
  auto field = m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
  for(int i = 0; i < repeats; ++i)
  {
    const std::clock_t c0 = std::clock();
    r = field_of(m, field, CFQMP::max_newton_iterations(200).verbose(verbose && i == 0));
    cpu.push_back(cpu_seconds_since(c0));
  }
  std::sort(cpu.begin(), cpu.end());
  const auto sing = CFQM::detect_singularities(m, field);
  std::printf("%s faces %zu newton %d conv %s energy %.15g cpu_median %.4f cpu_min %.4f singular %zu\n", argv[2],
              std::size_t(num_faces(m)), r.newton_iterations, r.converged ? "yes" : "no", r.energy, cpu[cpu.size() / 2],
              cpu[0], sing.size());
  dump(argv[2], r, sing);
  return EXIT_SUCCESS;
}

int main(int argc, char** argv)
{
  if(argc > 2 && std::string(argv[1]) == "--mesh") return mesh_file_mode(argc, argv);
  const long max_triangles = argc > 1 ? std::atol(argv[1]) : 150000;
  const long min_triangles = argc > 2 ? std::atol(argv[2]) : 0;
  const std::string only = argc > 3 ? argv[3] : "all";
  const bool verbose = argc > 4;
  std::cout << "# backend: " << CFQM::internal::Sparse_spd_solver::backend_name() << "\n";
  std::cout << "# domain      triangles  edges     newton  conv  field_s   floor_s  ratio   cpu_s     fl_cpu_s cpu_ratio  peak_MiB  KiB/tri  singular\n";
  struct Case { std::string name; double faces_per_inv_h2; };
  // Mesh_2 with the size bound h gives about c / h^2 triangles (c measured on these domains)
  const Case cases[] = { { "disk", 15.75 }, { "plate4holes", 33.8 } };
  std::vector<long> targets = { 10000L, 100000L, 1000000L };
  if(std::getenv("CFQM_BENCH_TARGET")) targets = { std::atol(std::getenv("CFQM_BENCH_TARGET")) };
  for(long target : targets)
  {
    if(target > max_triangles || target < min_triangles) continue;
    for(const Case& c : cases)
    {
      if(only != "all" && only != c.name) continue;
      const double h = std::sqrt(c.faces_per_inv_h2 / double(target));
      Mesh m = c.name == "disk" ? disk(h) : plate4holes(h);
      const double floor_s = floor_time(m);
      auto field = m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
      reset_peak();
      const long rss0 = status_kib("VmRSS:");
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      const CFQM::Cross_field_result r = field_of(m, field, CFQMP::max_newton_iterations(200).verbose(verbose));
      const double field_s = seconds_since(t0), field_cpu_s = cpu_seconds_since(c0);
      const long peak = status_kib("VmHWM:") - rss0;
      const auto sing = CFQM::detect_singularities(m, field);
      char line[320];
      std::snprintf(line, sizeof line, "%-13s %9zu  %8zu  %6d  %4s  %8.2f  %7.3f  %6.1f  %8.2f  %7.3f  %8.1f  %8.1f  %7.2f  %zu\n",
                    c.name.c_str(), std::size_t(num_faces(m)), std::size_t(num_edges(m)), r.newton_iterations,
                    r.converged ? "yes" : "no", field_s, floor_s, field_s / floor_s, field_cpu_s, floor_cpu_s,
                    field_cpu_s / floor_cpu_s, peak / 1024.,
                    double(peak) / double(num_faces(m)), sing.size());
      std::cout << line << std::flush;
      dump(c.name + "_" + std::to_string(target), r, sing);
    }
  }
  return EXIT_SUCCESS;
}
