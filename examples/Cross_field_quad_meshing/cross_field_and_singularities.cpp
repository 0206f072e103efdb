#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>

#include <complex>
#include <cstdlib>
#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace QMP = CGAL::Cross_field_quad_meshing::parameters;

int main(int argc, char** argv)
{
  const std::string filename = (argc > 1) ? argv[1] : "data/plate4holes.poly";

  Mesh tm;
  try {
    const CFQM::Planar_domain<K> domain = CFQM::IO::read_poly<K>(filename);
    CFQM::triangulate_planar_domain(domain, tm, QMP::target_edge_length(0.08));
  } catch(const CFQM::Invalid_input& e) {
    std::cerr << "Invalid input: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }

  auto cross = tm.add_property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
  const CFQM::Cross_field_result r = CFQM::compute_cross_field(tm, cross);
  std::cout << tm.number_of_faces() << " triangles; Newton: " << r.newton_iterations
            << " iterations, energy " << r.energy << ", residual " << r.residual << std::endl;

  const auto singularities = CFQM::detect_singularities(tm, cross);
  for(const auto& s : singularities)
    std::cout << "  index " << s.index() << " at " << s.position << std::endl;

  const CFQM::Domain_analysis<Mesh> a = CFQM::analyze_domain(tm);
  const CFQM::Poincare_hopf_check ph =
    CFQM::check_poincare_hopf(singularities, a.euler_characteristic, a.corner_index_quarters(),
                              CFQM::boundary_turning_quarters(tm, cross));
  std::cout << "Poincare-Hopf: indices sum to " << ph.sum_of_indices << ", expected " << ph.expected
            << (ph.holds ? " (holds)" : " (DOES NOT HOLD)") << std::endl;
  return ph.holds ? EXIT_SUCCESS : EXIT_FAILURE;
}
