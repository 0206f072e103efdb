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
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>

#include <cmath>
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

// One flag per edge, in the order of edges(tm): 1 for an interior edge marked by the caller's edge map, or, when
// `use_dihedral_angle` (curved surfaces), whose two faces' normals differ by more than `sharp_angle_degrees`.
// Border edges are never flagged: they are the boundary already.
template <class TM, class VPM, class ECM>
std::vector<char> sharp_feature_edges(const TM& tm, const VPM& vpm, double sharp_angle_degrees, const ECM& ecm,
                                      bool use_dihedral_angle)
{
  const double cos_sharp = std::cos(sharp_angle_degrees * CGAL_PI / 180.);
  std::vector<char> out;
  out.reserve(num_edges(tm));
  for(auto e : edges(tm))
  {
    const auto h = halfedge(e, tm);
    if(is_border(h, tm) || is_border(opposite(h, tm), tm)) { out.push_back(0); continue; }
    if(get(ecm, e)) { out.push_back(1); continue; }
    if(!use_dihedral_angle) { out.push_back(0); continue; }
    const Vec3 n1 = sharp_feature_face_normal(tm, face(h, tm), vpm), n2 = sharp_feature_face_normal(tm, face(opposite(h, tm), tm), vpm);
    out.push_back(n1.dot(n2) < cos_sharp ? 1 : 0);
  }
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
