// Benchmark of the block decomposition (not a test): for the disk and the 4-hole plate of bench_domains.h at
// about 10k, 100k and 1M triangles, prints the time of the cross field (compute_cross_field), and beside it the
// time of the decomposition, split into the separatrix tracing (trace_separatrices, with its cleaning) and the
// block graph (build_block_decomposition, with its triangular-block repairs). Domain analysis and singularity
// detection are in neither. ratio = (tracing + graph) / field.
//
// usage: bench_blocks [max_triangles]   (default 150000; meshes above it are skipped)

#include "bench_domains.h"

#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>

#include <chrono>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace CFQM = CGAL::Cross_field_quad_meshing;
typedef cfqm_bench::Mesh Mesh;

static double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main(int argc, char** argv)
{
  const long max_triangles = argc > 1 ? std::atol(argv[1]) : 150000;
  std::cout << "# domain      triangles  field_s  tracing_s  graph_s  ratio   singular  separatrices  blocks  valid\n";
  for(long target : { 10000L, 100000L, 1000000L })
  {
    if(target > max_triangles) continue;
    for(const cfqm_bench::Domain_case& c : cfqm_bench::domain_cases())
    {
      Mesh m = cfqm_bench::make_domain(c, target);
      auto field = m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
      auto t0 = std::chrono::steady_clock::now();
      CFQM::compute_cross_field(m, field);
      const double field_s = seconds_since(t0);
      const auto sing = CFQM::detect_singularities(m, field);
      const auto dom = CFQM::analyze_domain(m);
      t0 = std::chrono::steady_clock::now();
      auto seps = CFQM::trace_separatrices(m, field, sing, dom.corners);
      const double trace_s = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      const auto bd = CFQM::build_block_decomposition(m, seps, sing, dom.corners);
      const double graph_s = seconds_since(t0);
      char line[256];
      std::snprintf(line, sizeof line, "%-13s %9zu  %7.2f  %9.3f  %7.3f  %5.3f  %8zu  %12zu  %6zu  %s\n",
                    c.name.c_str(), std::size_t(num_faces(m)), field_s, trace_s, graph_s, (trace_s + graph_s) / field_s,
                    sing.size(), seps.kept, bd.blocks.size(), bd.valid ? "yes" : "no");
      std::cout << line << std::flush;
    }
  }
  return EXIT_SUCCESS;
}
