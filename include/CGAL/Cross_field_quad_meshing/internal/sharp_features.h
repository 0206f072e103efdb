// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SHARP_FEATURES_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SHARP_FEATURES_H

// The sharp feature edges of a surface, shared by every stage so that they all see the same set: the cross
// field aligns with them like with the boundary, the separatrices stop on them like on the boundary, and the
// block graph has them as curves (blocks never straddle a feature, so quad edges follow it).

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/internal/edge_frames.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Dynamic_property_map.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <map>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

// unit normal of a triangle, computed as the cross field's frames do (edge_frames.h), so that the feature test
// below gives the same answer for the field and for the later stages
template <class TM, class VPM>
Vec3 sharp_feature_face_normal(const TM& tm, typename boost::graph_traits<TM>::face_descriptor f, const VPM& vpm)
{
  const auto h0 = halfedge(f, tm);
  const auto h1 = next(h0, tm);
  const Vec3 p0 = to_vec3(get(vpm, source(h0, tm))), p1 = to_vec3(get(vpm, target(h0, tm))),
             p2 = to_vec3(get(vpm, target(h1, tm)));
  const Vec3 c = (p1 - p0).cross(p2 - p0);
  const double two_area = c.norm();
  return two_area > 0. ? Vec3(c / two_area) : Vec3::Zero();
}

// Folded spurs. Where a crease fades out into a smooth surface, the dihedral test can follow a few edges of the
// fading zigzag that turn back along the crease: a dangling chain of feature edges (from a feature-curve end, a
// vertex with one feature edge) that leaves the crease at a vertex of two feature edges with a sector of less than
// 45 degrees between them (fandisk: 4 edges at 21.6 degrees from the crease, dihedral angles 61 to 76). No quad
// fits such a sector (its ideal number of quads, round(angle / 90 degrees), is 0): as a block corner it leaves a
// three-cornered wedge between the spur and the crease, and the vertex gets one quad more than its angle sum asks,
// an irregular vertex where the field has no singularity. The spur (the chain from the end to the fold) is dropped,
// and the crease ends at the fold; where both sides of a fold dangle, the shorter one goes. Only edges found by the
// dihedral test are dropped: the caller's own marks (`kept`) are left alone.
template <class TM, class VPM>
void drop_folded_feature_spurs(const TM& tm, const VPM& vpm, std::vector<char>& flag, const std::vector<char>& kept)
{
  typedef boost::graph_traits<TM> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  auto eidx = get(CGAL::dynamic_edge_property_t<std::size_t>(), tm);
  auto vidx = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm);
  std::size_t ne = 0, nv = 0;
  for(auto e : edges(tm)) put(eidx, e, ne++);
  std::vector<vertex_descriptor> vertex_of;
  for(auto v : vertices(tm)) { put(vidx, v, nv++); vertex_of.push_back(v); }
  auto is_flagged = [&](halfedge_descriptor h) { return flag[get(eidx, edge(h, tm))] != 0; };
  std::vector<int> degree(nv, 0);
  for(auto e : edges(tm))
    if(flag[get(eidx, e)]) { ++degree[get(vidx, source(halfedge(e, tm), tm))]; ++degree[get(vidx, target(halfedge(e, tm), tm))]; }
  auto point = [&](vertex_descriptor v) { return to_vec3(get(vpm, v)); };
  // the smaller of the two sectors (sums of face angles) between the feature edges at a vertex of two of them
  auto smaller_sector = [&](vertex_descriptor v) {
    double sector[2] = { 0., 0. };
    int side = -1;
    for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm), tm))
    {
      if(is_flagged(h)) ++side;
      if(side < 0 || is_border(h, tm)) continue; // before the first feature edge: counted once the turn comes back
      const Vec3 a = point(source(h, tm)) - point(v), b = point(target(next(h, tm), tm)) - point(v);
      sector[side % 2] += std::atan2(a.cross(b).norm(), a.dot(b));
    }
    // the faces before the first feature edge belong to the last sector
    for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm), tm))
    {
      if(is_flagged(h)) break;
      if(is_border(h, tm)) continue;
      const Vec3 a = point(source(h, tm)) - point(v), b = point(target(next(h, tm), tm)) - point(v);
      sector[1] += std::atan2(a.cross(b).norm(), a.dot(b));
    }
    return (std::min)(sector[0], sector[1]);
  };
  struct Spur { std::vector<std::size_t> edges; double length = 0.; bool user = false; };
  std::map<std::size_t, std::vector<Spur> > at_fold; // spurs by the vertex where they fold
  for(std::size_t t = 0; t < nv; ++t)
  {
    if(degree[t] != 1 || is_border(vertex_of[t], tm)) continue;
    Spur s;
    vertex_descriptor v = vertex_of[t];
    halfedge_descriptor from = GT::null_halfedge();
    for(std::size_t guard = 0; guard < ne; ++guard)
    {
      halfedge_descriptor out = GT::null_halfedge(); // the chain's next edge, out of v
      for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm), tm))
        if(is_flagged(h) && (from == GT::null_halfedge() || edge(h, tm) != edge(from, tm))) out = opposite(h, tm);
      if(out == GT::null_halfedge()) break;
      const std::size_t e = get(eidx, edge(out, tm));
      s.edges.push_back(e);
      s.user = s.user || (!kept.empty() && kept[e]);
      s.length += (point(target(out, tm)) - point(v)).norm();
      v = target(out, tm);
      from = out;
      const std::size_t vi = get(vidx, v);
      if(degree[vi] != 2 || is_border(v, tm)) break; // a branch, a corner of the border or the other end: no fold
      if(smaller_sector(v) < 0.25 * CGAL_PI) { if(!s.user) at_fold[vi].push_back(s); break; }
    }
  }
  for(auto& f : at_fold)
  {
    std::vector<Spur>& spurs = f.second;
    std::size_t drop = 0;
    for(std::size_t i = 1; i < spurs.size(); ++i) if(spurs[i].length < spurs[drop].length) drop = i;
    for(std::size_t e : spurs[drop].edges) flag[e] = 0;
  }
}

// One flag per edge, in the order of edges(tm): 1 for an interior edge marked by the caller's edge map, or, when
// `use_dihedral_angle` (curved surfaces), whose two faces' normals differ by more than `sharp_angle_degrees`
// (less the folded spurs, see drop_folded_feature_spurs()). Border edges are never flagged: they are the boundary
// already.
template <class TM, class VPM, class ECM>
std::vector<char> sharp_feature_edges(const TM& tm, const VPM& vpm, double sharp_angle_degrees, const ECM& ecm,
                                      bool use_dihedral_angle)
{
  const double cos_sharp = std::cos(sharp_angle_degrees * CGAL_PI / 180.);
  std::vector<char> out, marked;
  out.reserve(num_edges(tm));
  marked.reserve(num_edges(tm));
  for(auto e : edges(tm))
  {
    const auto h = halfedge(e, tm);
    marked.push_back(get(ecm, e) ? 1 : 0);
    if(is_border(h, tm) || is_border(opposite(h, tm), tm)) { out.push_back(0); continue; }
    if(get(ecm, e)) { out.push_back(1); continue; }
    if(!use_dihedral_angle) { out.push_back(0); continue; }
    const Vec3 n1 = sharp_feature_face_normal(tm, face(h, tm), vpm), n2 = sharp_feature_face_normal(tm, face(opposite(h, tm), tm), vpm);
    out.push_back(n1.dot(n2) < cos_sharp ? 1 : 0);
  }
  if(use_dihedral_angle) drop_folded_feature_spurs(tm, vpm, out, marked);
  return out;
}

// the feature edges of a curved surface from the named parameters `sharp_edge_angle` (degrees, default 60) and
// `edge_is_constrained_map`, as compute_cross_field() reads them
template <class TM, class VPM, class NP>
std::vector<char> sharp_feature_edges(const TM& tm, const VPM& vpm, const NP& np)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename boost::graph_traits<TM>::edge_descriptor edge_descriptor;
  const double angle = choose_parameter(get_parameter(np, internal_np::sharp_edge_angle), 60.);
  const auto ecm = choose_parameter(get_parameter(np, internal_np::edge_is_constrained),
                                    Static_boolean_property_map<edge_descriptor, false>());
  return sharp_feature_edges(tm, vpm, angle, ecm, true);
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SHARP_FEATURES_H
