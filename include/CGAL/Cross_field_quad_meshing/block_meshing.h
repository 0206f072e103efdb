// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_MESHING_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_MESHING_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/subdivision.h>
#include <CGAL/Cross_field_quad_meshing/internal/tfi.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <array>
#include <cstddef>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief a planar all-quad mesh as plain arrays, with its block structure, as built by `mesh_blocks()` and
 * improved by `winslow_smoothing()` and `optimize_corner_angles()`.
 *
 * Quads are counterclockwise. `fixed` marks the vertices on the boundary of the mesh (on an edge used by one quad).
 */
struct Planar_quad_mesh
{
  static constexpr std::size_t npos = (std::numeric_limits<std::size_t>::max)();
  /// the structured grid of one block: `vertices[j * (n + 1) + i]`, \f$ 0 \le i \le n \f$, \f$ 0 \le j \le m \f$;
  /// \f$ i \f$ runs along side 0 (from corner 0 to corner 1), \f$ j \f$ along side 3 reversed (from corner 0 to corner 3)
  struct Block_grid
  {
    std::size_t n = 0, m = 0;
    std::vector<std::size_t> vertices;
  };

  std::vector<std::array<double, 2> > points;        ///< vertex positions (x, y)
  double z = 0.;                                      ///< the z of the plane
  std::vector<std::array<std::size_t, 4> > quads;    ///< vertex indices, counterclockwise
  std::vector<int> quad_block;                        ///< block of each quad
  std::vector<char> fixed;                            ///< vertex on the boundary of the mesh
  std::vector<int> vertex_node;                       ///< node of the block graph at the vertex, or -1
  std::vector<std::size_t> node_vertex;               ///< vertex of each node of the block graph, or `npos` (unused node)
  std::vector<std::vector<std::size_t> > curve_vertices; ///< the \f$ n_c + 1 \f$ vertices of each curve, source to target
  std::vector<Block_grid> blocks;                     ///< one grid per block

  /// number of quads incident to each vertex
  std::vector<int> valences() const
  {
    std::vector<int> val(points.size(), 0);
    for(const auto& q : quads) for(std::size_t v : q) ++val[v];
    return val;
  }
};

namespace internal {
namespace block_meshing {

// marks the vertices on edges used by a single quad
inline void mark_boundary(Planar_quad_mesh& m)
{
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for(const auto& q : m.quads)
    for(int k = 0; k < 4; ++k)
    {
      std::size_t a = q[k], b = q[(k + 1) % 4];
      if(a > b) std::swap(a, b);
      ++uses[std::make_pair(a, b)];
    }
  m.fixed.assign(m.points.size(), 0);
  for(const auto& e : uses)
    if(e.second == 1) m.fixed[e.first.first] = m.fixed[e.first.second] = 1;
}

} // namespace block_meshing
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief meshes every block of `bd` with a structured grid by transfinite interpolation (paper eq. 16) and
 * glues the grids into one conforming quad mesh.
 *
 * Each curve of the block graph is discretised once, by arc length along its polyline, with
 * `sub.segments[c]` segments; the two blocks on either side of a curve use the same vertices, and the nodes of
 * the graph are shared by all blocks meeting there, so the mesh is conforming. Curves of the boundary are
 * resampled on the boundary polyline itself, so boundary vertices lie on the input boundary (a sample within half
 * a step of a vertex of the input polygon moves onto it, so a coarse polygon keeps its vertices). Inside a block the
 * grid is the discrete TFI of its four sides (a side may be a chain of curves at T-junctions), with parameters
 * that blend the arc-length fractions of opposite sides. TFI can fold non-convex blocks; `winslow_smoothing()`
 * repairs that.
 *
 * \throws std::runtime_error if a block is not four-sided or its opposite sides have different counts
 */
template <class TriangleMesh>
Planar_quad_mesh mesh_blocks(const Block_decomposition<TriangleMesh>& bd, const Subdivision& sub)
{
  typedef internal::tfi::P2 P2;
  Planar_quad_mesh m;
  if(sub.segments.size() != bd.curves.size())
    throw std::runtime_error("block meshing: the subdivision does not match the decomposition");
  m.z = bd.nodes.empty() ? 0. : CGAL::to_double(bd.nodes.front().position.z());
  m.node_vertex.assign(bd.nodes.size(), Planar_quad_mesh::npos);
  m.curve_vertices.assign(bd.curves.size(), std::vector<std::size_t>());
  auto new_vertex = [&m](const P2& p, int node) {
    m.points.push_back(p);
    m.vertex_node.push_back(node);
    return m.points.size() - 1;
  };
  auto node_vertex = [&](std::size_t n) {
    if(m.node_vertex[n] == Planar_quad_mesh::npos)
    {
      const auto& p = bd.nodes[n].position;
      m.node_vertex[n] = new_vertex(P2{{CGAL::to_double(p.x()), CGAL::to_double(p.y())}}, int(n));
    }
    return m.node_vertex[n];
  };
  auto curve_vertices = [&](std::size_t c) -> const std::vector<std::size_t>& {
    std::vector<std::size_t>& ids = m.curve_vertices[c];
    if(!ids.empty()) return ids;
    const auto& C = bd.curves[c];
    std::vector<P2> poly;
    for(const auto& p : C.points) poly.push_back(P2{{CGAL::to_double(p.x()), CGAL::to_double(p.y())}});
    const std::vector<P2> pts = C.boundary_loop >= 0 ? internal::tfi::resample_on_vertices(poly, sub.segments[c])
                                                     : internal::tfi::resample(poly, sub.segments[c]);
    ids.push_back(node_vertex(C.source));
    for(std::size_t k = 1; k + 1 < pts.size(); ++k) ids.push_back(new_vertex(pts[k], -1));
    ids.push_back(node_vertex(C.target));
    return ids;
  };

  m.blocks.resize(bd.blocks.size());
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    const auto& B = bd.blocks[b];
    if(!B.is_valid())
      throw std::runtime_error("block meshing: block " + std::to_string(b) + " is not a four-sided disk");
    std::array<std::vector<std::size_t>, 4> side;
    for(int s = 0; s < 4; ++s)
    {
      for(const auto& sc : B.sides[s])
      {
        const std::vector<std::size_t>& ids = curve_vertices(sc.curve);
        const std::size_t n = ids.size();
        for(std::size_t k = 0; k < n; ++k)
        {
          const std::size_t v = sc.forward ? ids[k] : ids[n - 1 - k];
          if(side[s].empty() || side[s].back() != v) side[s].push_back(v);
        }
      }
      if(side[s].size() < 2)
        throw std::runtime_error("block meshing: side " + std::to_string(s) + " of block " + std::to_string(b) + " is empty");
    }
    const std::size_t N = side[0].size() - 1, M = side[1].size() - 1;
    if(side[2].size() != N + 1 || side[3].size() != M + 1)
      throw std::runtime_error("block meshing: opposite sides of block " + std::to_string(b) + " have different counts");
    // grid order: bottom = side 0, right = side 1, top = side 2 reversed, left = side 3 reversed
    std::vector<std::size_t> bottom = side[0], right = side[1], top(side[2].rbegin(), side[2].rend()),
                             left(side[3].rbegin(), side[3].rend());
    if(bottom.back() != right.front() || right.back() != top.back() || top.front() != left.back() || left.front() != bottom.front())
      throw std::runtime_error("block meshing: the sides of block " + std::to_string(b) + " do not form a cycle");
    auto pts = [&m](const std::vector<std::size_t>& ids) {
      std::vector<P2> p;
      for(std::size_t v : ids) p.push_back(m.points[v]);
      return p;
    };
    const std::vector<P2> X = internal::tfi::interpolate(pts(bottom), pts(right), pts(top), pts(left));
    Planar_quad_mesh::Block_grid& G = m.blocks[b];
    G.n = N; G.m = M;
    G.vertices.assign((N + 1) * (M + 1), Planar_quad_mesh::npos);
    for(std::size_t j = 0; j <= M; ++j)
      for(std::size_t i = 0; i <= N; ++i)
      {
        std::size_t& v = G.vertices[j * (N + 1) + i];
        if(j == 0) v = bottom[i];
        else if(j == M) v = top[i];
        else if(i == 0) v = left[j];
        else if(i == N) v = right[j];
        else v = new_vertex(X[j * (N + 1) + i], -1);
      }
    for(std::size_t j = 0; j < M; ++j)
      for(std::size_t i = 0; i < N; ++i)
      {
        m.quads.push_back({{G.vertices[j * (N + 1) + i], G.vertices[j * (N + 1) + i + 1],
                            G.vertices[(j + 1) * (N + 1) + i + 1], G.vertices[(j + 1) * (N + 1) + i]}});
        m.quad_block.push_back(int(b));
      }
  }
  internal::block_meshing::mark_boundary(m);
  return m;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief copies `m` into `out` (cleared first): one vertex per point (at height `m.z`), one face per quad,
 * in the same orders.
 *
 * \tparam QuadMesh a model of `MutableFaceGraph` whose vertex points are constructible from three doubles
 * \throws std::runtime_error if a quad cannot be added (the quads do not form a manifold)
 */
template <class QuadMesh>
void copy_to_quad_mesh(const Planar_quad_mesh& m, QuadMesh& out)
{
  typedef typename boost::graph_traits<QuadMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::property_map<QuadMesh, CGAL::vertex_point_t>::type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point;
  CGAL::clear(out);
  VPM vpm = get(CGAL::vertex_point, out);
  std::vector<vertex_descriptor> vs;
  vs.reserve(m.points.size());
  for(const auto& p : m.points)
  {
    const vertex_descriptor v = add_vertex(out);
    put(vpm, v, Point(p[0], p[1], m.z));
    vs.push_back(v);
  }
  for(std::size_t q = 0; q < m.quads.size(); ++q)
  {
    const std::array<vertex_descriptor, 4> f = {{vs[m.quads[q][0]], vs[m.quads[q][1]], vs[m.quads[q][2]], vs[m.quads[q][3]]}};
    if(CGAL::Euler::add_face(f, out) == boost::graph_traits<QuadMesh>::null_face())
      throw std::runtime_error("quad mesh: quad " + std::to_string(q) + " cannot be added (non-manifold)");
  }
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_MESHING_H
