// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_PLANAR_CUT_RULE_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_PLANAR_CUT_RULE_H

// The cut rule of build_block_decomposition() on planar domains (beyond the paper): a block that is not a disk is cut
// by field lines. The typical case is an annulus whose cross field has no singularity (the field turns with the
// boundary, every index is 0): no separatrix starts anywhere and the whole domain is one ring-shaped block. Included by
// block_decomposition.h after the definition of `Block_decomposition`: do not include it directly.

#include <array>
#include <cstddef>
#include <map>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

// Where to start the field lines that cut block `b` of `bd` (a planar decomposition): on the longest cycle of the
// block's boundary (its edges in `bd.triangulation` that have the block on their left), at a quarter and at three
// quarters of the cycle's length, heading into the block (the left normal of the edge). Two lines, not one, so that
// no piece of an annulus is glued to itself along the cut. Each start is (x, y, dx, dy).
template <class BD>
std::vector<std::array<double, 4> > planar_cut_starts(const BD& bd, std::size_t b)
{
  typedef typename BD::Mesh Mesh;
  typedef typename Mesh::Halfedge_index Halfedge;
  const Mesh& m = bd.triangulation;
  auto block_of = [&](Halfedge h) -> int {
    return m.is_border(h) ? -1 : bd.face_block[m.face(h).idx()];
  };
  // the block's boundary halfedges, by source vertex (the block is on their left: Surface_mesh faces are ccw)
  std::map<std::size_t, std::vector<Halfedge> > out_of;
  std::size_t count = 0;
  for(Halfedge h : m.halfedges())
    if(block_of(h) == int(b) && block_of(m.opposite(h)) != int(b)) { out_of[m.source(h).idx()].push_back(h); ++count; }
  // chain them into cycles (at a pinched vertex any continuation closes some cycle; the longest one is used)
  std::map<std::size_t, char> used;
  std::vector<Halfedge> best;
  double best_length = 0.;
  for(const auto& entry : out_of)
    for(Halfedge first : entry.second)
    {
      if(used[first.idx()]) continue;
      std::vector<Halfedge> cycle;
      double length = 0.;
      Halfedge h = first;
      while(!used[h.idx()] && cycle.size() <= count)
      {
        used[h.idx()] = 1;
        cycle.push_back(h);
        length += std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)))));
        auto it = out_of.find(m.target(h).idx());
        if(it == out_of.end()) break;
        Halfedge next = it->second.front();
        for(Halfedge c : it->second) if(!used[c.idx()]) { next = c; break; }
        h = next;
      }
      if(length > best_length) { best_length = length; best = cycle; }
    }
  std::vector<std::array<double, 4> > starts;
  if(best.empty()) return starts;
  for(double fraction : {0.25, 0.75})
  {
    const double target = fraction * best_length;
    double walked = 0.;
    for(Halfedge h : best)
    {
      const auto& p = m.point(m.source(h));
      const auto& q = m.point(m.target(h));
      const double dx = CGAL::to_double(q.x() - p.x()), dy = CGAL::to_double(q.y() - p.y());
      const double l = std::sqrt(dx * dx + dy * dy);
      if(walked + l < target || l == 0.) { walked += l; continue; }
      // the middle of the edge that holds that arc length: away from the nodes at its ends
      starts.push_back({{CGAL::to_double(p.x()) + 0.5 * dx, CGAL::to_double(p.y()) + 0.5 * dy, -dy / l, dx / l}});
      break;
    }
  }
  return starts;
}

// The cut rule on the graph `bd` just built: for every block with several boundary cycles, adds the field lines of
// planar_cut_starts() that reach the domain boundary to `separatrices` (as `cut` separatrices). A line that would end
// at a singularity or run into the length bound is not added: it would give that singularity a curve too many.
// Returns the number of lines added (the caller rebuilds the graph when it is not 0).
template <class BD, class TriangleMesh>
std::size_t add_planar_cuts(const BD& bd, Separatrix_set<TriangleMesh>& separatrices)
{
  if(!separatrices.trace_planar_cut) return 0;
  std::size_t added = 0;
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    if(bd.blocks[b].boundary_cycles < 2) continue; // a disk, or pinched (not something a cut mends)
    for(const auto& st : planar_cut_starts(bd, b))
    {
      Separatrix<TriangleMesh> cut;
      if(!separatrices.trace_planar_cut(st[0], st[1], st[2], st[3], cut)) continue;
      cut.id = separatrices.separatrices.size();
      separatrices.separatrices.push_back(cut);
      ++added;
    }
  }
  if(added > 0)
  {
    separatrices.traced = separatrices.separatrices.size();
    separatrices.update_counts();
  }
  return added;
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_PLANAR_CUT_RULE_H
