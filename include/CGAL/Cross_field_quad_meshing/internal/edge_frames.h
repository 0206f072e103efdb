// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_EDGE_FRAMES_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_EDGE_FRAMES_H

// Geometry of the Crouzeix-Raviart (CR) discretisation of a cross field on a triangle mesh.
//
// Conventions (shared by cross_field.h and singularities.h):
// * the frame of edge e is the direction of halfedge(e); the stored unknown u_e = exp(4 i theta)
//   measures a cross branch from that direction;
// * the frame of face f (`face_frame()`): x = direction of halfedge(f), z = unit normal, y = z x x;
// * the local edges of f are e0 = edge(h0), e1 = edge(next(h0)), e2 = edge(next(next(h0))) for
//   h0 = halfedge(f), and the local vertices v0 = source(h0), v1 = target(h0), v2 = target(next(h0))
//   (the order of PMP::locate's barycentric coordinates). e_k is opposite to v_{k+2 mod 3};
// * the value of u_e in the frame of f is U_e^f = u_e exp(4 i phi_e^f), phi_e^f the angle of the
//   frame direction of e in the frame of f: that factor is the discrete Levi-Civita connection.

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>

#include <Eigen/Core>
#include <Eigen/Geometry> // cross()

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

typedef Eigen::Vector3d Vec3;

template <class Point>
Vec3 to_vec3(const Point& p)
{
  return Vec3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}

// Orthonormal frame of a face: x along halfedge(f), z the unit normal.
struct Frame3
{
  Vec3 x, y, n;
  // angle of a tangent vector d in this frame
  double angle(const Vec3& d) const { return std::atan2(d.dot(y), d.dot(x)); }
};

template <class TM, class VPM>
Frame3 face_frame_3(const TM& tm, typename boost::graph_traits<TM>::face_descriptor f, const VPM& vpm)
{
  const auto h0 = halfedge(f, tm);
  const Vec3 p0 = to_vec3(get(vpm, source(h0, tm)));
  const Vec3 p1 = to_vec3(get(vpm, target(h0, tm)));
  const Vec3 p2 = to_vec3(get(vpm, target(next(h0, tm), tm)));
  Frame3 fr;
  fr.x = (p1 - p0).normalized();
  fr.n = (p1 - p0).cross(p2 - p0).normalized();
  fr.y = fr.n.cross(fr.x);
  return fr;
}

// Everything the energy needs, in dense indices (edges 0..n_edges-1, faces 0..n_faces-1).
// The unknown of edge e is handled internally in a *gauge* frame: w_e = u_e exp(4 i psi_e), psi_e
// being the angle of the edge direction in that gauge frame. On a curved surface the gauge frame
// is the edge frame itself (psi_e = 0). On a planar mesh every face and every edge uses one global
// frame, the connection is then trivial and the operator is the real CR Laplacian (fast path).
struct Cr_mesh_data
{
  std::size_t n_edges = 0, n_faces = 0;
  bool planar = false;
  Vec3 plane_normal = Vec3::Zero();
  std::vector<std::array<std::size_t, 3> > face_edges;   // e0, e1, e2
  std::vector<std::array<double, 3> > face_cot;          // cot of the corner angle at v0, v1, v2
  // exp(4 i angle of the gauge direction of e_k in the face frame); empty on a planar mesh, where every
  // face and edge share one frame and the connection is 1 (the field's peak memory counts every array here)
  std::vector<std::array<std::complex<double>, 3> > face_connection;
  std::vector<double> face_area;
  std::vector<double> edge_length, edge_mass;            // m_e = sum of |f|/3 over the faces of e
  std::vector<double> edge_gauge_angle;                  // psi_e
  std::vector<char> edge_on_border;
  double mean_edge_length = 0.;
  double total_area = 0.;
};

// CR stiffness of one face: int_f grad N_a . grad N_b = 4 (P1 cotan stiffness between the vertices
// opposite to a and b). Off-diagonal: -2 cot(angle at the vertex the two edges share); diagonal:
// 2 (cot at the two endpoints of the edge). Returns the 3x3 matrix in the local edge order.
inline Eigen::Matrix3d cr_face_stiffness(const std::array<double, 3>& cot)
{
  // e0 = (v0,v1), e1 = (v1,v2), e2 = (v2,v0): e0,e1 share v1; e1,e2 share v2; e2,e0 share v0
  Eigen::Matrix3d K;
  K(0, 0) = 2. * (cot[0] + cot[1]);
  K(1, 1) = 2. * (cot[1] + cot[2]);
  K(2, 2) = 2. * (cot[2] + cot[0]);
  K(0, 1) = K(1, 0) = -2. * cot[1];
  K(1, 2) = K(2, 1) = -2. * cot[2];
  K(2, 0) = K(0, 2) = -2. * cot[0];
  return K;
}

template <class TM, class VPM, class EdgeIndex, class FaceIndex>
Cr_mesh_data build_cr_mesh_data(const TM& tm, const VPM& vpm,
                                const std::vector<typename boost::graph_traits<TM>::edge_descriptor>& edges_v,
                                const std::vector<typename boost::graph_traits<TM>::face_descriptor>& faces_v,
                                const EdgeIndex& eidx, const FaceIndex& /*fidx*/)
{
  Cr_mesh_data d;
  d.n_edges = edges_v.size();
  d.n_faces = faces_v.size();
  d.face_edges.resize(d.n_faces);
  d.face_cot.resize(d.n_faces);
  d.face_area.resize(d.n_faces);
  d.edge_length.assign(d.n_edges, 0.);
  d.edge_mass.assign(d.n_edges, 0.);
  d.edge_gauge_angle.assign(d.n_edges, 0.);
  d.edge_on_border.assign(d.n_edges, 0);

  std::vector<Vec3> edge_dir(d.n_edges);
  double sum_len = 0.;
  for(std::size_t i = 0; i < d.n_edges; ++i)
  {
    const auto h = halfedge(edges_v[i], tm);
    const Vec3 v = to_vec3(get(vpm, target(h, tm))) - to_vec3(get(vpm, source(h, tm)));
    d.edge_length[i] = v.norm();
    edge_dir[i] = v / d.edge_length[i];
    sum_len += d.edge_length[i];
    d.edge_on_border[i] = (is_border(h, tm) || is_border(opposite(h, tm), tm)) ? 1 : 0;
  }
  d.mean_edge_length = d.n_edges > 0 ? sum_len / double(d.n_edges) : 0.;

  // planar: one normal for all faces (up to rounding), that of the first face
  d.planar = d.n_faces > 0;
  for(std::size_t i = 0; i < d.n_faces; ++i)
  {
    const auto f = faces_v[i];
    const auto h0 = halfedge(f, tm);
    const auto h1 = next(h0, tm);
    const auto h2 = next(h1, tm);
    const Vec3 p[3] = { to_vec3(get(vpm, source(h0, tm))), to_vec3(get(vpm, target(h0, tm))),
                        to_vec3(get(vpm, target(h1, tm))) };
    d.face_edges[i] = { get(eidx, edge(h0, tm)), get(eidx, edge(h1, tm)), get(eidx, edge(h2, tm)) };
    const Vec3 c = (p[1] - p[0]).cross(p[2] - p[0]);
    const double two_area = c.norm();
    d.face_area[i] = 0.5 * two_area;
    d.total_area += d.face_area[i];
    const Vec3 normal = two_area > 0. ? Vec3(c / two_area) : Vec3::Zero();
    if(i == 0) d.plane_normal = normal;
    if(d.planar && !(normal.dot(d.plane_normal) > 1. - 1e-10)) d.planar = false;
    for(int k = 0; k < 3; ++k)
    {
      const Vec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      // cot = cos/sin = a.b / |a x b|; a degenerate face contributes nothing
      d.face_cot[i][k] = two_area > 0. ? a.dot(b) / two_area : 0.;
    }
    for(int k = 0; k < 3; ++k)
      d.edge_mass[d.face_edges[i][k]] += d.face_area[i] / 3.;
  }

  if(d.planar)
  {
    // one global frame: X = the world axis least aligned with the normal, projected
    const Vec3 n = d.plane_normal;
    Vec3 axis = Vec3::UnitX();
    if(std::abs(n.x()) > 0.9) axis = Vec3::UnitY();
    Frame3 g;
    g.n = n;
    g.x = (axis - axis.dot(n) * n).normalized();
    g.y = n.cross(g.x);
    for(std::size_t i = 0; i < d.n_edges; ++i)
      d.edge_gauge_angle[i] = g.angle(edge_dir[i]);
  }
  else
  {
    d.face_connection.resize(d.n_faces);
    for(std::size_t i = 0; i < d.n_faces; ++i)
    {
      const Frame3 frame = face_frame_3(tm, faces_v[i], vpm);
      for(int k = 0; k < 3; ++k)
        d.face_connection[i][k] = std::polar(1., 4. * frame.angle(edge_dir[d.face_edges[i][k]]));
    }
  }
  return d;
}

// The same with dense indices in the order of edges(tm) and faces(tm), for callers that keep no descriptors of
// their own (the cross-field benchmark's floor, tests of the solver).
template <class TM, class VPM>
Cr_mesh_data build_cr_mesh_data(const TM& tm, const VPM& vpm)
{
  const std::vector<typename boost::graph_traits<TM>::edge_descriptor> ev(edges(tm).begin(), edges(tm).end());
  const std::vector<typename boost::graph_traits<TM>::face_descriptor> fv(faces(tm).begin(), faces(tm).end());
  auto eidx = get(CGAL::dynamic_edge_property_t<std::size_t>(), tm);
  auto fidx = get(CGAL::dynamic_face_property_t<std::size_t>(), tm);
  for(std::size_t i = 0; i < ev.size(); ++i) put(eidx, ev[i], i);
  for(std::size_t i = 0; i < fv.size(); ++i) put(fidx, fv[i], i);
  return build_cr_mesh_data(tm, vpm, ev, fv, eidx, fidx);
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_EDGE_FRAMES_H
