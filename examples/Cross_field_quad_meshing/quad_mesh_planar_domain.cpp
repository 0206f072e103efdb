// The main job in one call: a planar polygon with holes -> a conforming all-quad mesh.
//
//   quad_mesh_planar_domain [DOMAIN.poly [h [OUTPUT.off]]]
//
// The domain is triangulated for the cross field (CGAL Mesh_2, edges of about 2h), then
// quad_mesh_planar_domain() runs every stage (field, singularities, separatrices, blocks, subdivision
// counts, TFI, Winslow, corner-angle finishing) and fills a Surface_mesh with quads of size about h.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>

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
  const double h = (argc > 2) ? std::atof(argv[2]) : 0.05;
  const std::string output = (argc > 3) ? argv[3] : "quad_mesh_planar_domain.off";

  Mesh triangles, quads;
  CFQM::Quad_mesh_result<Mesh> r;
  try {
    const CFQM::Planar_domain<K> domain = CFQM::IO::read_poly<K>(filename);
    // the field needs far fewer triangles than there will be quads: its singularities and separatrices
    // are resolved on edges of about twice the quad size
    CFQM::triangulate_planar_domain(domain, triangles, QMP::target_edge_length(2. * h));
    r = CFQM::quad_mesh_planar_domain(triangles, quads, QMP::target_edge_length(h));
  } catch(const CFQM::Invalid_input& e) {          // unreadable file, bad domain, h out of range
    std::cerr << "Invalid input: " << e.what() << std::endl;
    return EXIT_FAILURE;
  } catch(const std::runtime_error& e) {           // no valid block decomposition, no conforming counts
    std::cerr << "Meshing failed: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }

  std::cout << triangles.number_of_faces() << " triangles -> " << r.singularities.size() << " singularities, "
            << r.decomposition.blocks.size() << " blocks -> " << quads.number_of_faces() << " quads\n"
            << "quality eta (eq. 19) min / mean / fraction above 0.9: after TFI " << r.summary_tfi.min << " / "
            << r.summary_tfi.mean << " / " << r.summary_tfi.fraction_above_0_9 << ", final " << r.summary.min
            << " / " << r.summary.mean << " / " << r.summary.fraction_above_0_9 << "\n"
            << "irregular vertices: " << r.irregular_interior_vertices << " interior (" << r.interior_singularities
            << " singularities), " << r.irregular_boundary_vertices << " on the boundary\n"
            << "seconds: field " << r.timings.cross_field << ", blocks " << r.timings.separatrices + r.timings.blocks
            << ", smoothing " << r.timings.smoothing + r.timings.finishing << ", total " << r.timings.total << std::endl;

  if(!CGAL::IO::write_polygon_mesh(output, quads, CGAL::parameters::stream_precision(17)))
  {
    std::cerr << "cannot write " << output << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "wrote " << output << std::endl;
  // every interior irregular vertex of the quad mesh is one of the field's singularities
  return r.irregular_interior_vertices == r.interior_singularities ? EXIT_SUCCESS : EXIT_FAILURE;
}
