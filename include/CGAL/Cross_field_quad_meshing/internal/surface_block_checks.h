// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_CHECKS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_CHECKS_H

// The validity checks of a surface block decomposition, shared by build_surface_block_graph() and by the polygon
// split rule, which runs them again after its splits (internal/polygon_block_split.h). Each appends its findings to
// `bd.message` and clears `bd.valid` when it finds one.

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

// every block a four-sided disk (the first five that are not are named)
template <class BD>
void check_surface_blocks(BD& bd)
{
  std::size_t bad = 0;
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
    if(!bd.blocks[b].is_valid())
    {
      if(bad++ < 5)
        bd.message += "block " + std::to_string(b) + (bd.blocks[b].is_disk ? "" : " is not a disk and") + " has " +
                      std::to_string(bd.blocks[b].corners.size()) + " corners; ";
      bd.valid = false;
    }
}

// an interior singularity of index k/4 that is a node must be a corner of every block it touches and touch 4 - k of
// them (otherwise it lies on a block side, or a curve too many or too few ends at it, and the quad mesh cannot have
// its irregular vertex there); counted in `stats.singularities_misplaced`
template <class BD>
void check_surface_singular_nodes(BD& bd, const std::vector<char>& s_interior, const std::vector<int>& s_quarters)
{
  for(std::size_t n = 0; n < bd.nodes.size(); ++n)
  {
    const int k = bd.nodes[n].singularity;
    if(k < 0 || std::size_t(k) >= s_interior.size() || !s_interior[std::size_t(k)] || bd.nodes[n].degree == 0) continue;
    std::size_t touching = 0;
    bool on_side = false;
    for(std::size_t b = 0; b < bd.blocks.size(); ++b)
    {
      const auto& B = bd.blocks[b];
      const std::size_t occ = std::size_t(std::count(B.boundary_nodes.begin(), B.boundary_nodes.end(), n));
      if(occ == 0) continue;
      touching += occ;
      if(std::size_t(std::count(B.corners.begin(), B.corners.end(), n)) != occ)
      {
        on_side = true;
        bd.message += "singularity " + std::to_string(k) + " is on a side of block " + std::to_string(b) + ", not at a corner; ";
      }
    }
    const int expected = 4 - s_quarters[std::size_t(k)];
    if(on_side || (expected > 0 && int(touching) != expected)) { bd.valid = false; ++bd.stats.singularities_misplaced; }
    if(expected > 0 && int(touching) != expected)
      bd.message += "singularity " + std::to_string(k) + " of index " + std::to_string(s_quarters[std::size_t(k)]) + "/4 touches " +
                    std::to_string(touching) + " blocks, expected " + std::to_string(expected) + "; ";
  }
}

// the last checks: at least one block, the explanation of a surface no separatrix cuts, Euler's relation
template <class BD>
void check_surface_graph(BD& bd, bool no_separatrix)
{
  if(bd.blocks.empty()) { bd.valid = false; bd.message += "no block; "; }
  if(no_separatrix && !bd.valid)
    bd.message = "no separatrix cuts the surface (no singularity, no concave corner), so its one block is not a four-sided disk; " + bd.message;
  if(!bd.euler_relation_holds()) { bd.valid = false; bd.message += "Euler's relation does not hold; "; }
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_CHECKS_H
