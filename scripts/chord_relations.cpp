// Why a decomposition has no positive subdivision: prints its chords and the T-junction relations between them,
// and the chords that every solution of the opposite-side equations sets to 0 (exact LP). Built and run by
// scripts/chord_relations.sh; a diagnostic, not part of the library.
//
// A chord is a class of curves forced equal by blocks whose two opposite sides are single curves (union-find).
// A block side made of several curves (a T-junction on it) gives a relation: sum of the chords on one side = sum
// on the other. If following the relations brings a chord back to itself plus more chords (K1 = K17 + K5,
// K17 = K18 + K11, K10 = K18 + K11, K10 = K1 + K2), those extra chords are 0 in every solution: the decomposition
// forces it, and compute_subdivision() cannot succeed.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/QP_models.h>
#include <CGAL/QP_functions.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>
#include <iostream>
#include <map>
#include <numeric>
#include <set>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace CFQM = CGAL::Cross_field_quad_meshing;

struct Union_find
{
  std::vector<std::size_t> parent;
  explicit Union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t(0)); }
  std::size_t find(std::size_t x) { while(parent[x] != x) x = parent[x] = parent[parent[x]]; return x; }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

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

  Union_find uf(nc);
  struct Relation { std::size_t block; int pair; std::vector<std::size_t> a, b; };
  std::vector<Relation> relations;
  for(std::size_t i = 0; i < bd.blocks.size(); ++i)
    for(int p = 0; p < 2; ++p)
    {
      const auto& s = bd.blocks[i].sides;
      if(s[p].size() == 1 && s[p + 2].size() == 1) { uf.join(s[p][0].curve, s[p + 2][0].curve); continue; }
      Relation r{i, p, {}, {}};
      for(const auto& sc : s[p]) r.a.push_back(sc.curve);
      for(const auto& sc : s[p + 2]) r.b.push_back(sc.curve);
      relations.push_back(r);
    }
  std::map<std::size_t, int> chord;  // union-find root -> chord number
  std::vector<int> size;
  for(std::size_t c = 0; c < nc; ++c)
    if(chord.emplace(uf.find(c), int(chord.size())).second) size.push_back(0);
  for(std::size_t c = 0; c < nc; ++c) ++size[std::size_t(chord[uf.find(c)])];
  auto K_of = [&](std::size_t c) { return chord[uf.find(c)]; };
  std::cout << chord.size() << " chords, " << relations.size() << " relations:\n";

  // the separatrix ending at a T-junction node of a block side (the stem), and whether it is a cut limit cycle
  auto stem = [&](std::size_t node, const std::vector<std::size_t>& side) {
    for(std::size_t c = 0; c < nc; ++c)
      if((bd.curves[c].source == node || bd.curves[c].target == node) &&
         std::find(side.begin(), side.end(), c) == side.end()) return bd.curves[c].separatrix;
    return -1;
  };
  for(const Relation& r : relations)
  {
    std::cout << "  block " << r.block << ":";
    for(std::size_t k = 0; k < r.a.size(); ++k) std::cout << (k ? " +" : "") << " K" << K_of(r.a[k]);
    std::cout << " =";
    for(std::size_t k = 0; k < r.b.size(); ++k) std::cout << (k ? " +" : "") << " K" << K_of(r.b[k]);
    for(std::size_t t : bd.blocks[r.block].t_junctions)
    {
      const int s = stem(t, r.a.size() > 1 ? r.a : r.b);
      std::cout << "  (T node " << t << ", stem separatrix " << s;
      if(s >= 0) std::cout << " from singularity " << seps.separatrices[std::size_t(s)].start_index
                           << (seps.separatrices[std::size_t(s)].limit_cycle ? ", a cut limit cycle" : "");
      std::cout << ")";
    }
    std::cout << "\n";
  }

  // chords that can be positive: repeatedly maximise the sum of the others over {A x = 0, 0 <= x <= 1}
  typedef CGAL::Quadratic_program<int> Program;
  std::set<int> positive;
  for(bool grew = true; grew;)
  {
    grew = false;
    Program lp(CGAL::EQUAL, true, 0, true, 1);
    for(std::size_t i = 0; i < relations.size(); ++i)
    {
      std::map<int, int> row;
      for(std::size_t c : relations[i].a) row[K_of(c)] += 1;
      for(std::size_t c : relations[i].b) row[K_of(c)] -= 1;
      for(const auto& t : row) lp.set_a(t.first, int(i), t.second);
      lp.set_b(int(i), 0);
    }
    for(int k = 0; k < int(chord.size()); ++k) { lp.set_u(k, true, 1); lp.set_c(k, positive.count(k) ? 0 : -1); }
    const auto sol = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
    int k = 0;
    for(auto it = sol.variable_values_begin(); it != sol.variable_values_end(); ++it, ++k)
      if(CGAL::to_double(*it) > 0 && positive.insert(k).second) grew = true;
  }
  std::size_t zero_curves = 0;
  std::cout << "chords 0 in every solution:";
  for(int k = 0; k < int(chord.size()); ++k)
    if(!positive.count(k)) { std::cout << " K" << k << " (" << size[std::size_t(k)] << " curves)"; zero_curves += std::size_t(size[std::size_t(k)]); }
  std::cout << (positive.size() == chord.size() ? " none: a positive subdivision exists" : "") << "\n"
            << zero_curves << " of " << nc << " curves forced to 0\n";
  return positive.size() == chord.size() ? 0 : 1;
}
