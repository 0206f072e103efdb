// A triangulated surface -> a conforming all-quad mesh, one mean-value chart per block (paper section 9).
//
//   quad_mesh_surface [SURFACE.off|.obj|.ply|.stl|- [h [OUTPUT.off]]]
//
// Without an input file (or with "-") the example makes its own surface: a disk triangulated by CGAL Mesh_2 and lifted
// onto a sphere of radius 1.5 (a spherical cap: one boundary loop, chi = 1, so four +1/4 singularities).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace QMP = CGAL::Cross_field_quad_meshing::parameters;

// the unit disk (a 96-gon), triangulated, every vertex lifted to the sphere of radius R centred below it
void make_spherical_cap(Mesh& tm, double edge_length)
{
  std::vector<K::Point_2> circle;
  for(int k = 0; k < 96; ++k)
    circle.push_back(K::Point_2(std::cos(2 * CGAL_PI * k / 96), std::sin(2 * CGAL_PI * k / 96)));
  CFQM::triangulate_planar_domain(std::vector<std::vector<K::Point_2> >(1, circle), tm,
                                  QMP::target_edge_length(edge_length));
  const double R = 1.5;
  for(auto v : tm.vertices())
  {
    const K::Point_3 p = tm.point(v);
    const double r2 = p.x() * p.x() + p.y() * p.y();
    tm.point(v) = K::Point_3(p.x(), p.y(), std::sqrt(R * R - r2) - std::sqrt(R * R - 1.));
  }
}

int main(int argc, char** argv)
{
  const double h = (argc > 2) ? std::atof(argv[2]) : 0.05;
  const std::string output = (argc > 3) ? argv[3] : "quad_mesh_surface.off";

  Mesh triangles, quads;
  CFQM::Surface_quad_mesh_result<Mesh> r;
  try {
    if(argc > 1 && std::string(argv[1]) != "-")
    {
      if(!CGAL::IO::read_polygon_mesh(argv[1], triangles) || !CGAL::is_triangle_mesh(triangles))
      {
        std::cerr << "cannot read a triangle mesh from " << argv[1] << std::endl;
        return EXIT_FAILURE;
      }
    }
    else
      make_spherical_cap(triangles, 2. * h);
    r = CFQM::quad_mesh_surface(triangles, quads, QMP::target_edge_length(h));
  } catch(const CFQM::Invalid_input& e) {          // bad mesh, h out of range, a chart that folds
    std::cerr << "Invalid input: " << e.what() << std::endl;
    return EXIT_FAILURE;
  } catch(const std::runtime_error& e) {           // no valid block decomposition, no conforming counts
    std::cerr << "Meshing failed: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }

  std::cout << triangles.number_of_faces() << " triangles, chi = " << r.analysis.euler_characteristic << " -> "
            << r.singularities.size() << " singularities (Poincare-Hopf " << (r.poincare_hopf.holds ? "holds" : "FAILS")
            << "), " << r.decomposition.blocks.size() << " blocks -> " << quads.number_of_faces() << " quads\n"
            << "quality eta (eq. 19) min / mean / fraction above 0.9: " << r.summary.min << " / " << r.summary.mean
            << " / " << r.summary.fraction_above_0_9 << "\n"
            << "irregular vertices: " << r.irregular_interior_vertices << " interior (" << r.interior_singularities
            << " singularities), " << r.irregular_boundary_vertices << " on the boundary" << std::endl;

  if(!CGAL::IO::write_polygon_mesh(output, quads, CGAL::parameters::stream_precision(17)))
  {
    std::cerr << "cannot write " << output << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "wrote " << output << std::endl;
  return r.poincare_hopf.holds && r.irregular_interior_vertices == r.interior_singularities ? EXIT_SUCCESS : EXIT_FAILURE;
}
