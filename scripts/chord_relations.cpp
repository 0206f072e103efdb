// Why a decomposition has no positive subdivision: prints its chords and the T-junction relations between them
// (with the stem separatrix of each T-junction), and the chords that every solution of the opposite-side equations
// sets to 0, as computed by the library (internal/chords.h, also behind compute_subdivision()'s error and the
// `chords` section of `cfqm blocks`'s report). Built and run by scripts/chord_relations.sh; a diagnostic.
//
// A chord is a class of curves forced equal by blocks whose two opposite sides are single curves (union-find).
// A block side made of several curves (a T-junction on it) gives a relation: sum of the chords on one side = sum
// on the other. If following the relations brings a chord back to itself plus more chords (K1 = K17 + K5,
// K17 = K18 + K11, K10 = K18 + K11, K10 = K1 + K2), those extra chords are 0 in every solution: the decomposition
// forces it, and compute_subdivision() cannot succeed.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>
#include <iostream>
#include <set>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace CFQM = CGAL::Cross_field_quad_meshing;

int main(int argc, char** argv)
{
  if(argc < 2) { std::cerr << "usage: chord_relations SURFACE\n"; return 2; }
  Mesh tm;
  CFQM::IO::read_triangle_mesh(argv[1], tm);
  // the stages of quad_mesh_surface(), default parameters (the decomposition does not depend on the edge length)
  const auto np = CGAL::parameters::default_values();
  const auto analysis = CFQM::analyze_domain(tm, np);
  auto cross = get(CGAL::dynamic_edge_property_t<std::complex<double> >(), tm);
  CFQM::compute_cross_field(tm, cross, np);
  const auto sings = CFQM::detect_singularities(tm, cross, np);
  const auto seps = CFQM::trace_separatrices(tm, cross, sings, analysis.corners, np);
  const auto bd = CFQM::build_block_decomposition(tm, seps, sings, analysis.corners, np);
  const std::size_t nc = bd.curves.size();
  std::cout << bd.blocks.size() << " blocks, " << nc << " curves, valid " << bd.valid << ", " << bd.stats.t_junctions
            << " T-junctions, " << bd.stats.limit_cycles << " limit cycles\n";

  // the library's analysis (internal/chords.h): chords, relations, chords forced to 0
  const auto A = CFQM::internal::analyze_chords(bd);
  std::cout << A.chord_curves.size() << " chords, " << A.relations.size() << " relations:\n";
  // the separatrix ending at a T-junction node of a block side (the stem), and whether it is a cut limit cycle
  auto stem = [&](std::size_t node, std::size_t block) {
    std::set<std::size_t> side;
    for(const auto& sd : bd.blocks[block].sides) for(const auto& sc : sd) side.insert(sc.curve);
    for(std::size_t c = 0; c < nc; ++c)
      if((bd.curves[c].source == node || bd.curves[c].target == node) && !side.count(c)) return bd.curves[c].separatrix;
    return -1;
  };
  for(const auto& r : A.relations)
  {
    std::cout << "  block " << r.block << ": " << CFQM::internal::relation_text(r);
    for(std::size_t t : r.t_junctions)
    {
      const int s = stem(t, r.block);
      std::cout << "  (T node " << t << ", stem separatrix " << s;
      if(s >= 0) std::cout << " from singularity " << seps.separatrices[std::size_t(s)].start_index
                           << (seps.separatrices[std::size_t(s)].limit_cycle ? ", a cut limit cycle" : "");
      std::cout << ")";
    }
    std::cout << (A.forcing(r) ? "  *" : "") << "\n";
  }
  std::cout << "chords 0 in every solution:";
  for(std::size_t k = 0; k < A.forced_zero.size(); ++k)
    if(A.forced_zero[k]) std::cout << " K" << k << " (" << A.chord_curves[k] << " curves)";
  std::cout << (A.consistent() ? " none: a positive subdivision exists" : "") << "\n"
            << A.forced_zero_curves << " of " << nc << " curves forced to 0\n";
  return A.consistent() ? 0 : 1;
}
