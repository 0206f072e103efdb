// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_WINSLOW_OPERATOR_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_WINSLOW_OPERATOR_H

// Rings of quad-mesh vertices and the finite-difference stencils of the Winslow equations
// (paper Appendix A, eq. 22 for valence 4, eq. 23 for valence 3 (widened to 6 neighbours) and 5+).

#include <CGAL/number_utils.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {
namespace winslow {

// The ring of an interior vertex, counterclockwise: edge neighbour, diagonal neighbour, edge, diagonal, ...
// (2 * valence entries). Empty for a vertex whose quads do not close around it.
template <class QuadArray>
std::vector<std::vector<std::size_t> > rings(std::size_t nv, const QuadArray& quads)
{
  // the corners at each vertex (quad, corner), in compressed rows in the order of the quads; the corner of
  // v whose next vertex is w is the last of them with that next vertex
  std::vector<std::size_t> start(nv + 1, 0);
  for(std::size_t q = 0; q < quads.size(); ++q)
    for(int k = 0; k < 4; ++k) ++start[quads[q][k] + 1];
  for(std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::pair<std::size_t, int> > corners(start[nv]);
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for(std::size_t q = 0; q < quads.size(); ++q)
      for(int k = 0; k < 4; ++k) corners[next[quads[q][k]]++] = std::make_pair(q, k);
  }
  std::vector<std::vector<std::size_t> > R(nv);
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(start[v] == start[v + 1]) continue;
    const std::pair<std::size_t, int> first = corners[start[v + 1] - 1];
    std::pair<std::size_t, int> c = first;
    std::vector<std::size_t> r;
    bool closed = false;
    for(std::size_t guard = 0; guard < 64; ++guard)
    {
      const auto& q = quads[c.first];
      r.push_back(q[(c.second + 1) % 4]);
      r.push_back(q[(c.second + 2) % 4]);
      const std::size_t prev = q[(c.second + 3) % 4];
      std::size_t i = start[v + 1];
      while(i > start[v] && quads[corners[i - 1].first][(corners[i - 1].second + 1) % 4] != prev) --i;
      if(i == start[v]) break;
      c = corners[i - 1];
      if(c == first) { closed = true; break; }
    }
    if(closed) R[v] = r;
  }
  return R;
}

struct Stencil_entry
{
  std::size_t vertex;
  double xi, eta, xixi, xieta, etaeta; // weights of (x_m - x_n) in D_xi, D_eta, D_xixi, D_xieta, D_etaeta
};

// The stencil of a vertex from its ring (2 * valence entries, edge neighbours at even positions).
inline std::vector<Stencil_entry> stencil(const std::vector<std::size_t>& ring)
{
  std::vector<Stencil_entry> s;
  const std::size_t val = ring.size() / 2;
  const double two_pi = 2. * CGAL_PI;
  if(val == 4)
  {
    for(std::size_t m = 0; m < 4; ++m) // eq. 22
    {
      const double t = two_pi * double(m) / 4., th = two_pi * (double(m) + 0.5) / 4.;
      const double c = std::cos(t), sn = std::sin(t);
      s.push_back(Stencil_entry{ring[2 * m], 0.5 * c, 0.5 * sn, c * c, 0., sn * sn});
      s.push_back(Stencil_entry{ring[2 * m + 1], 0., 0., 0., 0.5 * std::cos(th) * std::sin(th), 0.});
    }
    return s;
  }
  std::vector<std::size_t> nb;
  if(val == 3) nb = ring;                                   // widened to the 6 edge and diagonal neighbours
  else for(std::size_t m = 0; m < val; ++m) nb.push_back(ring[2 * m]); // valence 5+: the edge neighbours
  const double vn = double(nb.size());
  for(std::size_t m = 0; m < nb.size(); ++m) // eq. 23
  {
    const double t = two_pi * double(m) / vn;
    const double c = std::cos(t), sn = std::sin(t);
    s.push_back(Stencil_entry{nb[m], 2. / vn * c, 2. / vn * sn, 2. / vn * (4. * c * c - 1.), 8. / vn * c * sn,
                              2. / vn * (4. * sn * sn - 1.)});
  }
  return s;
}

} // namespace winslow
} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_WINSLOW_OPERATOR_H
