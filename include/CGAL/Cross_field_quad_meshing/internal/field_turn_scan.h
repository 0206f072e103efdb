// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team
//
// The turn scan of a closed surface's cross field (opt-in: cfqm --turn-scan K; quad_mesh_surface()'s named
// parameter `turn_scan`).
//
// On a closed surface without border, sharp or constrained edges nothing fixes the field's global orientation:
// multiplying every edge value u_e by the same e^{4i alpha} leaves the Ginzburg-Landau energy unchanged, and the
// solver returns one member of that family. The singularities do not depend on alpha, the separatrices and the
// block decomposition do (the bench sphere: 10 to 240 blocks over a quarter turn). scan_field_turns() tries the K
// turns alpha_k = k * 90/K degrees (k = 0..K-1) of the solved field, ranks them by a criterion, and writes the
// best turn back into the field. The grid is fixed and ties go to the smallest k, so alpha = 0 (the solved field)
// wins every tie, and the result is deterministic.
//
// Criteria:
// - BLOCKS: the full decomposition (build_block_decomposition(), motorcycle retry included) of every turn; the
//   best is the valid one with the fewest blocks, a valid one whose blocks the polygon split rule did not split
//   (Block_decomposition::Stats::polygon_blocks_split == 0) before any that it did (TRACE does not look at this);
// - TRACE: only the separatrices are traced; the turns are ranked by (limit cycles, -singularity-to-singularity
//   connections), and the full decomposition is built in that order until one is valid.
// When no turn gives a valid decomposition the field is left as it is (k = 0). Given a Turn_scan_choice, the scan
// hands over the chosen turn's separatrices and decomposition (as trace_separatrices() and the in-place
// build_block_decomposition() return them), so that the caller need not build them again; `ranking` lists the turns
// best first, for a caller whose next stage fails on the chosen one (set_field_turn() writes another turn). (Ranking by the first try only,
// without the motorcycle retry, is not offered: the builder retries whenever Separatrix_set::trace_cut is set, and
// the cut rule of non-disk blocks needs it too.)

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_FIELD_TURN_SCAN_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_FIELD_TURN_SCAN_H

#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/internal/sharp_features.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>

#include <algorithm>
#include <complex>
#include <cstddef>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

using ::CGAL::Cross_field_quad_meshing::Turn_scan_criterion; // parameters.h

struct Turn_scan_entry
{
  std::size_t k = 0;
  double degrees = 0;
  std::size_t limit_cycles = 0, connections = 0; // from the traced separatrices
  bool built = false;                             // the full decomposition was built for this turn
  bool valid = false;
  std::size_t blocks = 0;
  std::size_t polygon_blocks_split = 0;           // blocks the polygon split rule split (a valid turn without ranks first)
};

struct Turn_scan_result
{
  bool applicable = false;      // a closed surface without sharp or constrained edges, K > 1
  std::size_t turns = 0;        // K
  std::size_t chosen = 0;       // k of the turn written back (0: the field is unchanged)
  double degrees = 0;           // chosen * 90 / K
  bool valid = false;           // the chosen turn's full decomposition is valid
  std::size_t blocks = 0;       // ... and its number of blocks
  std::size_t full_builds = 0;  // full decompositions built
  std::vector<Turn_scan_entry> entries;
  std::vector<std::size_t> ranking; // the turns k, best first by the criterion's key (valid or not, built or not)
};

// the chosen turn's separatrices and decomposition, handed over by scan_field_turns()
template <class TriangleMesh>
struct Turn_scan_choice
{
  bool kept = false;            // set: the two below are turn k's
  std::size_t k = 0;
  Separatrix_set<TriangleMesh> separatrices;
  Block_decomposition<TriangleMesh> decomposition;
};

// writes turn k of K into `field`: `base` (the field's values in the order of edges(tm)) times e^{4i k 90/K degrees},
// the same arithmetic as the scan's, so a turn written again traces as in the scan
template <class TriangleMesh, class EdgeCrossMap>
void set_field_turn(const TriangleMesh& tm, EdgeCrossMap& field, const std::vector<std::complex<double> >& base,
                    std::size_t k, std::size_t K)
{
  const double a = 4. * (double(k) * 90. / double(K)) * CGAL_PI / 180.;
  const std::complex<double> w = std::polar(1., a);
  std::size_t i = 0;
  for(auto e : edges(tm)) { put(field, e, base[i] * w); ++i; }
}

// a closed surface (no border halfedge) with no sharp (sharp_edge_angle, default 60 degrees) or constrained edge,
// and not planar (z-constant meshes are planar domains: they have a border)
template <class TriangleMesh, class NamedParameters>
bool is_closed_feature_free(const TriangleMesh& tm, const NamedParameters& np)
{
  for(auto h : halfedges(tm))
    if(is_border(h, tm)) return false;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = parameters::choose_parameter(parameters::get_parameter(np, internal_np::vertex_point),
                                               get_const_property_map(CGAL::vertex_point, tm));
  const std::vector<char> sharp = sharp_feature_edges(tm, vpm, np);
  return std::find(sharp.begin(), sharp.end(), char(1)) == sharp.end();
}

// singularity-to-singularity separatrices kept
template <class TriangleMesh>
std::size_t turn_scan_connections(const Separatrix_set<TriangleMesh>& seps)
{
  std::size_t n = 0;
  for(const auto& s : seps.separatrices)
    if(s.kept() && s.start_kind == Separatrix_end_kind::SINGULARITY && s.end_kind == Separatrix_end_kind::SINGULARITY) ++n;
  return n;
}

// tries the turns k * 90/K degrees of `field` (k = 0..K-1), keeps the best by `criterion` (see above) and writes
// it back into `field`; `np` as given to trace_separatrices() and build_block_decomposition(); `choice` (optional)
// receives the chosen turn's separatrices and decomposition (kept only when that decomposition is valid)
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters>
Turn_scan_result scan_field_turns(const TriangleMesh& tm, EdgeCrossMap& field, std::size_t K,
                                  const NamedParameters& np, Turn_scan_criterion criterion = Turn_scan_criterion::BLOCKS,
                                  Turn_scan_choice<TriangleMesh>* choice = nullptr)
{
  Turn_scan_result r;
  r.turns = K;
  if(K < 2 || !is_closed_feature_free(tm, np)) return r;
  r.applicable = true;

  std::vector<std::complex<double> > base;
  for(auto e : edges(tm)) base.push_back(get(field, e));
  auto turn = [&](std::size_t k) { set_field_turn(tm, field, base, k, K); };

  const auto analysis = analyze_domain(tm, np);
  // the singularities do not depend on the turn (the index is a sum of relative angles)
  const auto sings = detect_singularities(tm, field, np);

  // the traces of turn k (both criteria), then (BLOCKS, or the TRACE ranking's pick) its full decomposition
  auto trace = [&](std::size_t k, Turn_scan_entry& en) {
    turn(k);
    Separatrix_set<TriangleMesh> seps = trace_separatrices(tm, field, sings, analysis.corners, np);
    en.limit_cycles = seps.limit_cycles;
    en.connections = turn_scan_connections(seps);
    return seps;
  };
  // ranking keys, smaller first; the turn index last, so ties go to the smallest turn
  auto key = [&](const Turn_scan_entry& en) {
    if(criterion == Turn_scan_criterion::TRACE) // fewest limit cycles, then most connections
      return std::make_tuple(long(en.limit_cycles), -long(en.connections), 0L, en.k);
    // valid first; among valid ones those without split polygon blocks (split_polygonal_blocks), then fewest blocks
    return std::make_tuple(long(en.valid ? 0 : 1), long(en.polygon_blocks_split > 0 ? 1 : 0), long(en.blocks), en.k);
  };
  Turn_scan_entry kept_entry; // the entry of the pair in `choice`
  auto full = [&](std::size_t k, Turn_scan_entry& en) {
    Separatrix_set<TriangleMesh> seps = trace(k, en);
    Block_decomposition<TriangleMesh> bd = build_block_decomposition(tm, seps, sings, analysis.corners, np);
    en.built = true;
    en.valid = bd.valid;
    en.blocks = bd.blocks.size();
    en.polygon_blocks_split = bd.stats.polygon_blocks_split;
    ++r.full_builds;
    // the chosen turn is the valid built one of smallest key (BLOCKS: all are built; TRACE: built in key order
    // until one is valid), so keeping the best valid pair so far hands over the chosen one's
    if(choice && en.valid && (!choice->kept || key(en) < key(kept_entry)))
    {
      choice->kept = true;
      choice->k = k;
      choice->separatrices = std::move(seps);
      choice->decomposition = std::move(bd);
      kept_entry = en;
    }
  };

  for(std::size_t k = 0; k < K; ++k)
  {
    Turn_scan_entry en;
    en.k = k;
    en.degrees = double(k) * 90. / double(K);
    if(criterion == Turn_scan_criterion::BLOCKS) full(k, en);
    else trace(k, en);
    r.entries.push_back(en);
  }

  std::vector<std::size_t> order(K);
  for(std::size_t k = 0; k < K; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(r.entries[a]) < key(r.entries[b]); });
  r.ranking = order;

  // the best-ranked turn whose full decomposition is valid; none: the solved field (k = 0; every turn is built then)
  std::size_t chosen = 0;
  for(std::size_t k : order)
  {
    Turn_scan_entry& en = r.entries[k];
    if(!en.built) full(k, en);
    if(en.valid) { chosen = k; break; }
  }
  turn(chosen);
  if(choice && choice->kept && choice->k != chosen) choice->kept = false; // (not reached: see full())
  r.chosen = chosen;
  r.degrees = r.entries[chosen].degrees;
  r.valid = r.entries[chosen].valid;
  r.blocks = r.entries[chosen].blocks;
  return r;
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_FIELD_TURN_SCAN_H
