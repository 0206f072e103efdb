#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Polygon_2<K> Polygon_2;
typedef CGAL::Polygon_with_holes_2<K> Polygon_with_holes_2;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace QMP = CGAL::Cross_field_quad_meshing::parameters;

int main()
{
  Polygon_2 outer;
  outer.push_back(K::Point_2(0, 0));
  outer.push_back(K::Point_2(4, 0));
  outer.push_back(K::Point_2(4, 2));
  outer.push_back(K::Point_2(0, 2));

  Polygon_2 hole;
  for(int k = 0; k < 64; ++k)
    hole.push_back(K::Point_2(2 + 0.5 * std::cos(-2 * CGAL_PI * k / 64), 1 + 0.5 * std::sin(-2 * CGAL_PI * k / 64)));

  Polygon_with_holes_2 domain(outer);
  domain.add_hole(hole);

  Mesh tm;
  try {
    CFQM::triangulate_planar_domain(domain, tm, QMP::target_edge_length(0.1));
  } catch(const CFQM::Invalid_input& e) {
    std::cerr << "Invalid domain: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }

  const CFQM::Domain_analysis<Mesh> a = CFQM::analyze_domain(tm, QMP::feature_angle(30.0));
  std::cout << tm.number_of_faces() << " triangles, " << a.boundary_loops << " boundary loops, chi = "
            << a.euler_characteristic << ", " << a.corners.size() << " corners, area " << a.area << std::endl;
  return EXIT_SUCCESS;
}
