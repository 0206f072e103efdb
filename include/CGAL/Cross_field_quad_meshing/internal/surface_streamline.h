// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_STREAMLINE_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_STREAMLINE_H

// Separatrices of a cross field on a curved triangle mesh (open or closed, any genus). Included by
// separatrices.h after the definition of `Separatrix_set`: do not include it directly.
//
// A point on the surface is a face and barycentric coordinates in it (ordered like `PMP::locate()`).
// Streamlines are traced by walking: inside a face a step is a straight segment in the face's plane;
// when it reaches an edge, the neighbour face is unfolded about that edge (the direction keeps its
// angle with the edge: the discrete Levi-Civita transport, the same one that relates the
// Crouzeix-Raviart edge unknowns of the two faces). Every polyline point where the walk crosses an
// edge is recorded with a barycentric coordinate exactly 0, so consecutive points always share a face
// (`Separatrix::segment_faces`) and the polyline lies on the surface.

#include <CGAL/Cross_field_quad_meshing/internal/streamline.h>
#include <CGAL/Cross_field_quad_meshing/internal/edge_frames.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

// true if every vertex has the same z (within 1e-9 of the bounding-box diagonal): the planar code path
template <class TM, class VPM>
bool is_z_constant_mesh(const TM& tm, const VPM& vpm)
{
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin, d2 = 0.;
  double lo[3] = { zmin, zmin, zmin }, hi[3] = { zmax, zmax, zmax };
  for(auto v : vertices(tm))
  {
    const Vec3 p = to_vec3(get(vpm, v));
    for(int k = 0; k < 3; ++k) { lo[k] = (std::min)(lo[k], p[k]); hi[k] = (std::max)(hi[k], p[k]); }
  }
  if(!(hi[2] >= lo[2])) return true; // empty: let the planar code report it
  for(int k = 0; k < 3; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  zmin = lo[2]; zmax = hi[2];
  return zmax - zmin <= 1e-9 * (std::max)(1., std::sqrt(d2));
}

inline V2 rotate2(const V2& d, double a)
{
  const double c = std::cos(a), s = std::sin(a);
  return V2(c * d.x - s * d.y, s * d.x + c * d.y);
}

// a point of a traced polyline: face and barycentric coordinates in it
struct Surface_point
{
  std::size_t f = 0;
  std::array<double, 3> w = {{ 1. / 3., 1. / 3., 1. / 3. }};
};

// A traced polyline before conversion: points, and the face of each segment (seg[i] holds pts[i], pts[i+1]).
struct Surface_trace
{
  std::vector<Surface_point> pts;
  std::vector<std::size_t> seg;
  Separatrix_end_kind start_kind = Separatrix_end_kind::SINGULARITY, end_kind = Separatrix_end_kind::LENGTH_BOUND;
  std::size_t start_index = 0, end_index = 0;
  int start_zero = -1, end_zero = -1; // which start direction of the singularity it leaves / arrives along
  bool failed = false; // the walk could not reach the singularity it was captured by
  // where the tracing stood when it was captured (the points from `resume_points` on are the walk to the
  // singularity): the slot resolution of trace_surface_separatrices() resumes a refused capture from there
  std::size_t resume_points = 0, resume_f = 0;
  std::array<double, 3> resume_w = {{ 1. / 3., 1. / 3., 1. / 3. }};
  V2 resume_dir;
};

template <class TM, class FieldMap, class VPM>
class Surface_tracer
{
public:
  typedef boost::graph_traits<TM> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::edge_descriptor edge_descriptor;

  // everything a walk needs about one face, in its frame (x along halfedge(f), origin at its source)
  struct Face_data
  {
    std::array<Vec3, 3> p;                   // corners: source(h0), target(h0), target(next(h0))
    Frame3 frame;
    std::array<V2, 3> q;                     // corners in the frame
    std::array<V2, 3> grad;                  // gradients of the barycentric coordinates
    std::array<std::complex<double>, 3> U;   // edge values in the frame (CR interpolation)
    std::array<halfedge_descriptor, 3> he;   // he[k] goes from corner k to corner k+1
    std::array<std::size_t, 3> v;            // dense vertex indices of the corners
    std::array<std::size_t, 3> e;            // dense edge indices of he[k]
    std::array<long, 3> nb;                  // dense index of the face across he[k], -1 on the border
    std::array<int, 3> nb_side;              // index of the opposite halfedge in that face
    double size = 0.;                        // mean edge length
  };

  const TM& tm;
  VPM vpm;
  std::vector<Face_data> fd;
  std::vector<face_descriptor> face_of;
  std::vector<vertex_descriptor> vertex_of;
  std::vector<edge_descriptor> edge_of;
  std::vector<Vec3> vpos;
  std::vector<long> border_loop;    // by dense edge index: loop of a border edge (or feature curve), -1 inside
  std::size_t number_of_loops = 0;  // border loops, then connected sets of sharp feature edges
  std::size_t number_of_border_loops = 0;
  std::vector<char> feature_edge;   // by dense edge index: a sharp feature edge (sharp_features.h); empty: none
  double mean_edge_length = 0., boundary_length = 0., area = 0., diagonal = 0.;

  // `features`: one flag per edge in the order of edges(tm), the sharp feature edges (empty: none). A walk treats
  // a feature edge like a border edge: field lines stop on it, so the features become curves of the block graph.
  Surface_tracer(const TM& m, const FieldMap& field, VPM p, bool with_field, const std::vector<char>& features = std::vector<char>())
    : tm(m), vpm(p), feature_edge(features)
  {
    if(!feature_edge.empty() && feature_edge.size() != num_edges(tm))
      throw Invalid_input("separatrices: the sharp feature flags do not match the mesh's edges");
    auto vidx = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm);
    auto eidx = get(CGAL::dynamic_edge_property_t<std::size_t>(), tm);
    auto fidx = get(CGAL::dynamic_face_property_t<std::size_t>(), tm);
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for(vertex_descriptor v : vertices(tm))
    {
      put(vidx, v, vertex_of.size());
      vertex_of.push_back(v);
      vpos.push_back(to_vec3(get(vpm, v)));
      for(int k = 0; k < 3; ++k) { lo[k] = (std::min)(lo[k], vpos.back()[k]); hi[k] = (std::max)(hi[k], vpos.back()[k]); }
    }
    if(vertex_of.empty() || faces(tm).begin() == faces(tm).end()) throw Invalid_input("separatrices: the mesh has no face");
    if(!CGAL::is_triangle_mesh(tm)) throw Invalid_input("separatrices: the mesh is not a triangle mesh");
    diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
    for(edge_descriptor e : edges(tm))
    {
      put(eidx, e, edge_of.size());
      edge_of.push_back(e);
      const halfedge_descriptor h = halfedge(e, tm);
      mean_edge_length += (vpos[get(vidx, target(h, tm))] - vpos[get(vidx, source(h, tm))]).norm();
    }
    mean_edge_length /= double((std::max)(std::size_t(1), edge_of.size()));
    for(face_descriptor f : faces(tm)) { put(fidx, f, face_of.size()); face_of.push_back(f); }
    fd.resize(face_of.size());
    for(std::size_t i = 0; i < face_of.size(); ++i)
    {
      Face_data& D = fd[i];
      const face_descriptor f = face_of[i];
      halfedge_descriptor h = halfedge(f, tm);
      for(int k = 0; k < 3; ++k, h = next(h, tm))
      {
        D.he[k] = h;
        D.v[k] = get(vidx, source(h, tm));
        D.p[k] = vpos[D.v[k]];
        D.e[k] = get(eidx, edge(h, tm));
        const halfedge_descriptor o = opposite(h, tm);
        D.nb[k] = (is_border(o, tm) || is_feature(D.e[k])) ? -1 : long(get(fidx, face(o, tm)));
      }
      D.frame = face_frame_3(tm, f, vpm);
      for(int k = 0; k < 3; ++k)
      {
        const Vec3 d = D.p[k] - D.p[0];
        D.q[k] = V2(d.dot(D.frame.x), d.dot(D.frame.y));
      }
      const double a2 = cross(D.q[1] - D.q[0], D.q[2] - D.q[0]);
      for(int k = 0; k < 3; ++k)
      {
        const V2 s = D.q[(k + 2) % 3] - D.q[(k + 1) % 3];
        D.grad[k] = V2(-s.y, s.x) * (1. / a2);
      }
      area += 0.5 * std::abs(a2);
      D.size = ((D.p[1] - D.p[0]).norm() + (D.p[2] - D.p[1]).norm() + (D.p[0] - D.p[2]).norm()) / 3.;
      if constexpr(!std::is_same<FieldMap, int>::value) { if(with_field) D.U = field_in_face_frame(tm, field, f, vpm); }
      else { (void)field; (void)with_field; }
    }
    for(std::size_t i = 0; i < fd.size(); ++i)
      for(int k = 0; k < 3; ++k)
      {
        fd[i].nb_side[k] = -1;
        if(fd[i].nb[k] < 0) continue;
        const halfedge_descriptor o = opposite(fd[i].he[k], tm);
        for(int j = 0; j < 3; ++j) if(fd[std::size_t(fd[i].nb[k])].he[j] == o) fd[i].nb_side[k] = j;
      }
    // border loops
    border_loop.assign(edge_of.size(), -1);
    for(halfedge_descriptor h0 : halfedges(tm))
    {
      if(!is_border(h0, tm) || border_loop[get(eidx, edge(h0, tm))] >= 0) continue;
      halfedge_descriptor h = h0;
      do
      {
        border_loop[get(eidx, edge(h, tm))] = long(number_of_loops);
        boundary_length += (vpos[get(vidx, target(h, tm))] - vpos[get(vidx, source(h, tm))]).norm();
        h = next(h, tm);
      } while(h != h0);
      ++number_of_loops;
    }
    number_of_border_loops = number_of_loops;
    add_feature_loops(vidx);
    dense_face_ = fidx;
    dense_vertex_ = vidx;
    dense_edge_ = eidx;
  }

  bool is_feature(std::size_t e) const { return !feature_edge.empty() && feature_edge[e] != 0; }

  // Each connected set of feature edges (joined at shared vertices) gets a "loop" index after the border loops:
  // a separatrix that stops on a feature ends on that loop, as one that stops on the border ends on its loop.
  template <class VIdx>
  void add_feature_loops(const VIdx& vidx)
  {
    if(feature_edge.empty()) return;
    std::vector<std::size_t> parent(vpos.size());
    for(std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto find = [&parent](std::size_t i) { while(parent[i] != i) i = parent[i] = parent[parent[i]]; return i; };
    for(std::size_t e = 0; e < edge_of.size(); ++e)
      if(is_feature(e))
      {
        const halfedge_descriptor h = halfedge(edge_of[e], tm);
        parent[find(get(vidx, source(h, tm)))] = find(get(vidx, target(h, tm)));
      }
    std::vector<long> loop_of_root(vpos.size(), -1);
    for(std::size_t e = 0; e < edge_of.size(); ++e)
      if(is_feature(e))
      {
        const halfedge_descriptor h = halfedge(edge_of[e], tm);
        const std::size_t r = find(get(vidx, source(h, tm)));
        if(loop_of_root[r] < 0) loop_of_root[r] = long(number_of_loops++);
        border_loop[e] = loop_of_root[r];
      }
  }

  std::size_t face_index(face_descriptor f) const { return get(dense_face_, f); }
  std::size_t vertex_index(vertex_descriptor v) const { return get(dense_vertex_, v); }
  std::size_t edge_index(edge_descriptor e) const { return get(dense_edge_, e); }

  V2 point2(std::size_t f, const std::array<double, 3>& w) const
  {
    const Face_data& D = fd[f];
    return D.q[0] * w[0] + D.q[1] * w[1] + D.q[2] * w[2];
  }
  Vec3 point3(std::size_t f, const std::array<double, 3>& w) const
  {
    const Face_data& D = fd[f];
    return w[0] * D.p[0] + w[1] * D.p[1] + w[2] * D.p[2];
  }
  Vec3 point3(const Surface_point& s) const { return point3(s.f, s.w); }
  // a 3D point of (or next to) face f in its frame
  V2 to_face(std::size_t f, const Vec3& p) const
  {
    const Face_data& D = fd[f];
    const Vec3 d = p - D.p[0];
    return V2(d.dot(D.frame.x), d.dot(D.frame.y));
  }
  std::array<double, 3> bary(std::size_t f, const V2& x) const
  {
    const Face_data& D = fd[f];
    std::array<double, 3> w;
    for(int k = 0; k < 3; ++k) w[k] = dot(D.grad[k], x - D.q[(k + 1) % 3]);
    return w;
  }
  Vec3 to_3d_dir(std::size_t f, const V2& d) const { return d.x * fd[f].frame.x + d.y * fd[f].frame.y; }

  // cross branch angle at a point, in the face frame
  double branch_angle(std::size_t f, const std::array<double, 3>& w) const
  {
    return std::arg(cr_interpolate(fd[f].U, w)) / 4.;
  }
  V2 closest_branch(std::size_t f, const std::array<double, 3>& w, const V2& dir) const
  {
    const double t = branch_angle(f, w);
    V2 best(1., 0.);
    double bd = -2.;
    for(int k = 0; k < 4; ++k)
    {
      const double a = t + k * CGAL_PI / 2.;
      const V2 b(std::cos(a), std::sin(a));
      if(dot(b, dir) > bd) { bd = dot(b, dir); best = b; }
    }
    return best;
  }

  enum Walk_status { INSIDE, BORDER, STUCK };
  // Walks from (f, w) along the unit direction d (face frame) for a length s, unfolding across edges.
  // Every edge crossing is appended to `out` (with `seg`, the face of the segment that ends there), and
  // the end point too if `record_end`. On return (f, w, d) is the end, d transported there. At a border edge
  // the walk stops on it (BORDER, `border_side` is the side of f it stopped on). `max_edges` bounds the number
  // of crossings (STUCK beyond).
  Walk_status walk(std::size_t& f, std::array<double, 3>& w, V2& d, double s, Surface_trace* out, bool record_end,
                   int& border_side, std::size_t max_edges = 100000) const
  {
    for(std::size_t crossings = 0;; ++crossings)
    {
      const Face_data& D = fd[f];
      std::array<double, 3> mu;
      for(int k = 0; k < 3; ++k) mu[k] = dot(D.grad[k], d);
      double s_exit = std::numeric_limits<double>::infinity();
      int k_exit = -1;
      for(int k = 0; k < 3; ++k)
        if(mu[k] < 0.)
        {
          const double sk = -(std::max)(0., w[k]) / mu[k];
          if(sk < s_exit) { s_exit = sk; k_exit = k; }
        }
      if(k_exit < 0 || s_exit >= s)
      {
        for(int k = 0; k < 3; ++k) w[k] += s * mu[k];
        normalise(w);
        if(out && record_end) { out->seg.push_back(f); Surface_point sp; sp.f = f; sp.w = w; out->pts.push_back(sp); }
        return INSIDE;
      }
      for(int k = 0; k < 3; ++k) w[k] += s_exit * mu[k];
      w[k_exit] = 0.;
      const int a = (k_exit + 1) % 3, b = (k_exit + 2) % 3; // the exit edge: side a, from corner a to corner b
      double wa = (std::max)(0., w[a]), wb = (std::max)(0., w[b]);
      const double sum = wa + wb;
      wa = sum > 0. ? wa / sum : 0.5; wb = 1. - wa;
      // never leave through a vertex: the next face would be ambiguous
      const double nudge = 1e-6;
      if(wa < nudge) { wa = nudge; wb = 1. - nudge; }
      if(wb < nudge) { wb = nudge; wa = 1. - nudge; }
      w[a] = wa; w[b] = wb;
      s -= s_exit;
      if(out) { out->seg.push_back(f); Surface_point sp; sp.f = f; sp.w = w; out->pts.push_back(sp); }
      if(D.nb[a] < 0) { border_side = a; return BORDER; }
      const std::size_t g = std::size_t(D.nb[a]);
      const int j = D.nb_side[a]; // in g, he[j] goes from our corner b to our corner a
      const Face_data& G = fd[g];
      const V2 E = D.q[b] - D.q[a];
      const double alpha = std::atan2(cross(E, d), dot(E, d));
      const V2 Eg = G.q[j] - G.q[(j + 1) % 3];
      d = rotate2(unit(Eg), alpha);
      std::array<double, 3> wg;
      wg[j] = wb; wg[(j + 1) % 3] = wa; wg[(j + 2) % 3] = 0.;
      f = g; w = wg;
      if(crossings >= max_edges) return STUCK;
    }
  }

  static void normalise(std::array<double, 3>& w)
  {
    for(int k = 0; k < 3; ++k) w[k] = (std::max)(0., w[k]);
    const double s = w[0] + w[1] + w[2];
    for(int k = 0; k < 3; ++k) w[k] = s > 0. ? w[k] / s : 1. / 3.;
  }

  // Walks from (f, w) to the point t = (tf, tw), re-aiming at it in every face; appends the crossings and t.
  bool walk_to(std::size_t f, std::array<double, 3> w, const Surface_point& t, Surface_trace& out) const
  {
    const Vec3 T = point3(t);
    for(int it = 0; it < 200; ++it)
    {
      if(f == t.f) { out.seg.push_back(f); out.pts.push_back(t); return true; }
      const V2 x = point2(f, w), y = to_face(f, T);
      const double dist = norm(y - x);
      if(!(dist > 0.)) { out.seg.push_back(f); out.pts.push_back(t); return true; }
      V2 d = unit(y - x);
      int side = -1;
      const std::size_t before = out.pts.size();
      const Walk_status st = walk(f, w, d, 2. * dist + fd[f].size, &out, false, side, 0);
      if(st == BORDER) return false;
      if(st == INSIDE) // went past without reaching t's face: try again from there
      {
        if(out.pts.size() == before) { Surface_point sp; sp.f = f; sp.w = w; out.seg.push_back(f); out.pts.push_back(sp); }
      }
    }
    return false;
  }

  // geodesic polar point at distance r in direction phi (frame of f) from (f, w); the radial direction there
  void polar(std::size_t f, std::array<double, 3> w, double phi, double r, std::size_t& of, std::array<double, 3>& ow, V2& radial,
             Surface_trace* out) const
  {
    V2 d(std::cos(phi), std::sin(phi));
    int side = -1;
    walk(f, w, d, r, out, true, side);
    of = f; ow = w; radial = d;
  }

private:
  typename boost::property_map<TM, CGAL::dynamic_face_property_t<std::size_t> >::const_type dense_face_;
  typename boost::property_map<TM, CGAL::dynamic_vertex_property_t<std::size_t> >::const_type dense_vertex_;
  typename boost::property_map<TM, CGAL::dynamic_edge_property_t<std::size_t> >::const_type dense_edge_;
};

// what the tracer needs besides the mesh and the field
struct Surface_tracing_data
{
  double fixed_step = 0., length_bound = 0.;
  std::vector<Surface_point> sing;   // singularity locations (nudged into their face)
  std::vector<Vec3> spos;
  std::vector<double> capture;
  std::vector<char> active;
  std::vector<std::vector<double> > zeros; // start angles of the separatrices of each singularity (frame of its face)
  // slot_closed[k][j]: no streamline may be captured by singularity k along its start direction j (empty: all
  // open). Set by the slot resolution of trace_surface_separatrices() for the slots another separatrix holds.
  std::vector<std::vector<char> > slot_closed;
  bool slot_open(std::size_t k, int j) const
  { return slot_closed.empty() || j < 0 || std::size_t(j) >= slot_closed[k].size() || !slot_closed[k][std::size_t(j)]; }
  std::vector<long> corner_vertex;   // dense vertex index of each corner (the domain's, then the feature corners)
  std::size_t feature_corner_count = 0;
  std::vector<Vec3> cpos;
  // the separatrices a corner starts (concave sectors): per corner, the 3D unit direction each leaves along and
  // its start point (the corner vertex in the face it leaves through), for the capture of streamlines that come
  // in along one of them (see corner_arrival())
  // the border snapping below sees the corners [0, snap_corner_limit) only: as when each start was traced as soon
  // as it was set up, the singularities' separatrices snap to the domain's corners, a feature corner's to the
  // domain's and the earlier feature corners (all of them once every start is traced)
  std::size_t snap_corner_limit = (std::numeric_limits<std::size_t>::max)();
  std::vector<Vec3> corner_slot_pos;
  std::vector<std::vector<Vec3> > corner_slot_dir;
  std::vector<std::vector<Surface_point> > corner_slot_point;
  std::vector<double> corner_capture;
};

inline double point_segment_distance3(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  double t = l2 > 0. ? (p - a).dot(d) / l2 : 0.;
  t = (std::min)(1., (std::max)(0., t));
  return (p - (a + t * d)).norm();
}

// A streamline that enters the critical patch of singularity k is captured only if it comes in along one of
// the singularity's separatrices: the point of segment [a, b] closest to the singularity is in the direction of
// one of its start angles: the step starts in the direction of a start angle (within a quarter of their
// spacing, at most 25 degrees, measured in the frame of the singularity's face) and heads for the singularity
// (within 35 degrees). A streamline that only passes by (the
// hyperbolic sectors between the separatrices) goes on: capturing it would give the singularity more than
// 4 - k curves, and no block decomposition could have it as a corner of 4 - k blocks.
template <class Tracer>
int arrives_along_separatrix(const Tracer& tr, const Surface_tracing_data& D, std::size_t k, const Vec3& a, const Vec3& b)
{
  const Vec3& S = D.spos[k];
  const Vec3 d = b - a, r = a - S;
  if(!(d.norm() > 0.) || r.norm() < 1e-12 * (1. + S.norm())) return -1;
  // heading for the singularity (within 35 degrees)
  if(d.dot(-r) < std::cos(35. * CGAL_PI / 180.) * d.norm() * r.norm()) return -1;
  const auto& fr = tr.fd[D.sing[k].f].frame;
  const double phi = std::atan2(r.dot(fr.y), r.dot(fr.x));
  const std::vector<double>& z = D.zeros[k];
  const double tol = z.empty() ? 0. : (std::min)(25. * CGAL_PI / 180., 0.25 * 2. * CGAL_PI / double(z.size()));
  for(std::size_t j = 0; j < z.size(); ++j)
  {
    double dphi = std::fmod(std::abs(phi - z[j]), 2. * CGAL_PI);
    if(dphi > CGAL_PI) dphi = 2. * CGAL_PI - dphi;
    if(dphi < tol) return int(j);
  }
  return -1;
}

// A streamline whose step [a, b] passes corner c closer than the corner's capture radius (half its local edge
// length), with the corner ahead of a and heading the opposite way (within 25 degrees) of one of the separatrices
// the corner starts, arrives along that separatrix: it is the same curve traced from its other end and ends at the
// corner. Left to go on, it runs past the corner a fraction of an edge away, and the corner, whose own separatrix
// then runs beside it, has a curve too few while the next corner or edge it reaches has one too many (fandisk: a
// separatrix from one 270-degree corner of a stepped face passed the next 270-degree corner 0.02 edges away, along
// its crease, and ended at a 90-degree corner: valences 4 and 4 where the corners ask 5 and 3). The direction is the
// step's own (not the one from the corner to a), so that a streamline grazing the corner side-on is captured too.
// Returns the slot, or -1.
inline int corner_arrival(const Surface_tracing_data& D, std::size_t c, const Vec3& a, const Vec3& b)
{
  if(c >= D.corner_slot_dir.size() || D.corner_slot_dir[c].empty()) return -1;
  const Vec3& C = D.corner_slot_pos[c];
  const Vec3 d = b - a;
  const double l = d.norm();
  if(!(l > 0.) || !((C - a).dot(d) > 0.) || !(point_segment_distance3(C, a, b) < D.corner_capture[c])) return -1;
  const std::vector<Vec3>& dirs = D.corner_slot_dir[c];
  int best = -1; double best_cos = std::cos(25. * CGAL_PI / 180.);
  for(std::size_t j = 0; j < dirs.size(); ++j)
  {
    const double cj = -d.dot(dirs[j]) / l;
    if(cj >= best_cos) { best_cos = cj; best = int(j); }
  }
  return best;
}

// Traces from the last point of T, (f, w), in the branch closest to dir until a stop (Heun's scheme, eq. 13-15):
// u1 the branch closest to the previous direction, P' = P + h u1 (walked on the surface), u2 the branch at P'
// closest to u1 transported there, and the step direction is u1 turned by half the angle from u1 to u2.
// `stop`, if given, is called after every step with the index of the first point the step added; it returns true
// (after truncating T to where it stops and setting its end) when the streamline must end there (the cut rule's
// crossings, see trace_surface_cut()).
template <class Tracer>
void trace_surface_streamline(const Tracer& tr, const Surface_tracing_data& D, Surface_trace& T, std::size_t f,
                              std::array<double, 3> w, V2 dir, int own_singularity,
                              const std::function<bool(Surface_trace&, std::size_t)>* stop = nullptr)
{
  double len = 0.;
  for(std::size_t i = 1; i < T.pts.size(); ++i) len += (tr.point3(T.pts[i]) - tr.point3(T.pts[i - 1])).norm();
  const Vec3 origin = own_singularity >= 0 ? D.spos[std::size_t(own_singularity)] : tr.point3(T.pts.front());
  bool left_own = own_singularity < 0;
  for(;;)
  {
    const double h = D.fixed_step > 0. ? D.fixed_step : 0.5 * tr.fd[f].size;
    const V2 u1 = tr.closest_branch(f, w, dir);
    V2 d = u1;
    {
      std::size_t pf = f; std::array<double, 3> pw = w; V2 pd = u1; int side = -1;
      if(tr.walk(pf, pw, pd, h, nullptr, false, side) == Tracer::INSIDE)
      {
        const V2 u2 = tr.closest_branch(pf, pw, pd);
        d = rotate2(u1, 0.5 * std::atan2(cross(pd, u2), dot(pd, u2)));
      }
    }
    const Vec3 P = tr.point3(f, w);
    const std::size_t before = T.pts.size();
    int side = -1;
    std::size_t nf = f; std::array<double, 3> nw = w; V2 nd = d;
    const auto st = tr.walk(nf, nw, nd, h, &T, true, side);
    if(stop && (*stop)(T, before)) return;
    // singularities: the step passes closer than the capture radius
    int hit = -1, hit_zero = -1; double best = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k < D.spos.size(); ++k)
    {
      if(!D.active[k]) continue;
      if(int(k) == own_singularity && !left_own) continue;
      if((D.spos[k] - P).norm() > D.capture[k] + 2. * h) continue;
      Vec3 a = P;
      for(std::size_t i = before; i < T.pts.size(); ++i)
      {
        const Vec3 b = tr.point3(T.pts[i]);
        const double dk = point_segment_distance3(D.spos[k], a, b);
        if(dk < D.capture[k] && dk < best)
        {
          const int z = arrives_along_separatrix(tr, D, k, a, b);
          if(z >= 0 && D.slot_open(k, z)) { best = dk; hit = int(k); hit_zero = z; }
        }
        a = b;
      }
    }
    // corners: a streamline coming in along a separatrix the corner starts (not its own corner's)
    if(hit < 0)
    {
      long corner_hit = -1; int corner_slot = -1; best = std::numeric_limits<double>::infinity();
      for(std::size_t c = 0; c < D.corner_slot_dir.size(); ++c)
      {
        if(D.corner_slot_dir[c].empty() || (T.start_kind == Separatrix_end_kind::CORNER && T.start_index == c)) continue;
        if((D.corner_slot_pos[c] - P).norm() > D.corner_capture[c] + 2. * h) continue;
        Vec3 a = P;
        for(std::size_t i = before; i < T.pts.size(); ++i)
        {
          const Vec3 b = tr.point3(T.pts[i]);
          const int z = corner_arrival(D, c, a, b);
          const double dc = point_segment_distance3(D.corner_slot_pos[c], a, b);
          if(z >= 0 && dc < best) { best = dc; corner_hit = long(c); corner_slot = z; }
          a = b;
        }
      }
      if(corner_hit >= 0)
      {
        Surface_trace W = T;
        W.pts.resize(before); W.seg.resize(before - 1);
        if(tr.walk_to(f, w, D.corner_slot_point[std::size_t(corner_hit)][std::size_t(corner_slot)], W))
        {
          T = W;
          T.end_kind = Separatrix_end_kind::CORNER;
          T.end_index = std::size_t(corner_hit);
          return;
        }
      }
    }
    if(hit >= 0)
    {
      T.pts.resize(before); T.seg.resize(before - 1);
      T.resume_points = before; T.resume_f = f; T.resume_w = w; T.resume_dir = dir;
      if(!tr.walk_to(f, w, D.sing[std::size_t(hit)], T)) { T.failed = true; }
      T.end_kind = Separatrix_end_kind::SINGULARITY;
      T.end_index = std::size_t(hit);
      T.end_zero = hit_zero;
      return;
    }
    if(st == Tracer::BORDER)
    {
      const auto& FD = tr.fd[nf];
      T.end_kind = Separatrix_end_kind::BOUNDARY;
      T.end_index = std::size_t(tr.border_loop[FD.e[side]]);
      // Snap to a corner at an end of the border edge when the end point is the edge's closer end to it and lies
      // within half the local edge length. Left a T-junction, the point would cut a curve of less than half an
      // edge between it and the corner, which no mesh at the input's resolution can hold: its chord is forced to 0
      // segments (fandisk: a separatrix from one 270-degree corner of a stepped face ending 0.3 edges from the next
      // one, whose own separatrix runs back beside it).
      const Vec3 X = tr.point3(nf, nw);
      for(int c = 0; c < 2; ++c)
      {
        const int corner = (side + c) % 3, other = (side + 1 - c) % 3;
        const double d = (X - FD.p[corner]).norm();
        if(!(d < 0.5 * FD.size && d <= (X - FD.p[other]).norm())) continue;
        for(std::size_t ci = 0; ci < (std::min)(D.corner_vertex.size(), D.snap_corner_limit); ++ci)
          if(D.corner_vertex[ci] == long(FD.v[corner]))
          {
            std::array<double, 3> cw = {{ 0., 0., 0. }};
            cw[corner] = 1.;
            T.pts.back().w = cw;
            T.end_kind = Separatrix_end_kind::CORNER;
            T.end_index = ci;
          }
      }
      return;
    }
    if(st == Tracer::STUCK) { T.end_kind = Separatrix_end_kind::LENGTH_BOUND; return; }
    for(std::size_t i = before; i < T.pts.size(); ++i) len += (tr.point3(T.pts[i]) - tr.point3(T.pts[i - 1])).norm();
    if(own_singularity >= 0 && !left_own && (tr.point3(nf, nw) - origin).norm() > 2. * D.capture[std::size_t(own_singularity)]) left_own = true;
    if(len > D.length_bound) { T.end_kind = Separatrix_end_kind::LENGTH_BOUND; return; }
    f = nf; w = nw; dir = nd;
  }
}

// 2D segment of trace T (segment i) in the frame of its face
template <class Tracer>
void surface_segment(const Tracer& tr, const Surface_trace& T, std::size_t i, V2& a, V2& b)
{
  const std::size_t f = T.seg[i];
  a = tr.to_face(f, tr.point3(T.pts[i]));
  b = tr.to_face(f, tr.point3(T.pts[i + 1]));
}

template <class Tracer>
struct Surface_tracing_context
{
  Tracer tr;
  Surface_tracing_data D;
  template <class TM, class FM, class VPM>
  Surface_tracing_context(const TM& tm, const FM& f, VPM vpm, const std::vector<char>& features) : tr(tm, f, vpm, true, features) {}
};

template <class Tracer, class Sep>
void fill_surface_separatrix(const Tracer& tr, Sep& s, const Surface_trace& T)
{
  typedef typename Sep::Point_3 Point_3;
  s.points.clear(); s.faces.clear(); s.crossed_faces.clear(); s.barycentric.clear(); s.segment_faces.clear(); s.length = 0.;
  for(std::size_t i = 0; i < T.pts.size(); ++i)
  {
    const Vec3 p = tr.point3(T.pts[i]);
    s.points.push_back(Point_3(p.x(), p.y(), p.z()));
    s.faces.push_back(tr.face_of[T.pts[i].f]);
    s.barycentric.push_back(T.pts[i].w);
    if(i > 0) s.length += (p - tr.point3(T.pts[i - 1])).norm();
  }
  for(std::size_t i = 0; i < T.seg.size(); ++i)
  {
    s.segment_faces.push_back(tr.face_of[T.seg[i]]);
    if(s.crossed_faces.empty() || s.crossed_faces.back() != tr.face_of[T.seg[i]]) s.crossed_faces.push_back(tr.face_of[T.seg[i]]);
  }
  if(T.seg.empty()) s.crossed_faces = s.faces;
}

// drops repeated points (and the segment between them)
inline void dedupe_surface_trace(Surface_trace& T)
{
  Surface_trace R = T;
  R.pts.clear(); R.seg.clear();
  R.resume_points = 0;
  for(std::size_t i = 0; i < T.pts.size(); ++i)
  {
    if(i > 0 && T.pts[i].f == R.pts.back().f && T.pts[i].w == R.pts.back().w) continue;
    if(i > 0) R.seg.push_back(T.seg[i - 1]);
    R.pts.push_back(T.pts[i]);
    if(i < T.resume_points) R.resume_points = R.pts.size();
  }
  T = R;
}

// ---- The cut rule (beyond the paper, see build_surface_block_decomposition()): a block that is not a disk (an
// annulus, a piece of torus) is cut by extra field lines until it is.
struct Surface_cut_result
{
  long hit = -1;              // index into the obstacles of the polyline the cut ends on, -2 itself, -1 none
  std::size_t hit_segment = 0; // the segment of that polyline the end point lies in
  bool closed = false;        // an interior start: the field line came back to its start and was closed there
};

// Traces a field line from (f, w) along the cross branch closest to dir3 until it reaches the boundary or a corner,
// or crosses (transversally) a polyline of `obstacles` or its own earlier part: then the crossing is its last point
// (a T-junction) and `R` tells where it lies, so that the caller can insert it into that polyline too. A start on an
// obstacle (the start point lies on it) does not count as a crossing. With `interior_start` (a block without any
// boundary, e.g. a torus field without singularity), the line may also come back within two face sizes of its start
// heading the way it left: it is closed there (a walk back to the start point) into a loop. Returns false, with T
// unusable, if it reaches the length bound, is captured by a singularity or, from an interior start, does not close.
template <class Tracer, class Sep>
bool trace_surface_cut(const Tracer& tr, const Surface_tracing_data& D, std::size_t f, std::array<double, 3> w, const Vec3& dir3,
                       const std::vector<const Sep*>& obstacles, bool interior_start, Surface_trace& T, Surface_cut_result& R)
{
  struct Oseg { std::size_t k, b; V2 a, c; };
  std::map<std::size_t, std::vector<Oseg> > by_face;
  for(std::size_t k = 0; k < obstacles.size(); ++k)
  {
    const Sep& o = *obstacles[k];
    for(std::size_t b = 0; b < o.segment_faces.size() && b + 1 < o.points.size(); ++b)
    {
      const std::size_t g = tr.face_index(o.segment_faces[b]);
      by_face[g].push_back(Oseg{ k, b, tr.to_face(g, to_vec3(o.points[b])), tr.to_face(g, to_vec3(o.points[b + 1])) });
    }
  }
  // w is used as it is (no normalisation): the caller puts the same point into the polyline the cut starts on
  T = Surface_trace();
  R = Surface_cut_result();
  Surface_point s0; s0.f = f; s0.w = w;
  T.pts.push_back(s0);
  const V2 d0 = tr.closest_branch(f, w, V2(dir3.dot(tr.fd[f].frame.x), dir3.dot(tr.fd[f].frame.y)));
  const Vec3 start = tr.point3(f, w), start_dir = tr.to_3d_dir(f, d0);
  const double close_tol = 2. * tr.fd[f].size;
  double travelled = 0.;
  bool closing = false;
  std::map<std::size_t, std::vector<std::size_t> > own; // own segments by face
  const std::function<bool(Surface_trace&, std::size_t)> stop = [&](Surface_trace& X, std::size_t before) {
    for(std::size_t i = before - 1; i < X.seg.size(); ++i)
    {
      const std::size_t g = X.seg[i];
      V2 A, B;
      surface_segment(tr, X, i, A, B);
      double best = 2.; long hit = -1; std::size_t hb = 0;
      auto it = by_face.find(g);
      if(it != by_face.end())
        for(const Oseg& o : it->second)
        {
          double t, u;
          if(!segment_intersection(A, B, o.a, o.c, t, u)) continue;
          if(i == 0 && t < 1e-6) continue; // the start point, on its curve
          if(t < best) { best = t; hit = long(o.k); hb = o.b; }
        }
      auto io = own.find(g);
      if(io != own.end())
        for(std::size_t j : io->second)
        {
          if(j + 1 >= i) continue; // not the previous segment
          V2 C, E;
          surface_segment(tr, X, j, C, E);
          double t, u;
          if(!segment_intersection(A, B, C, E, t, u)) continue;
          if(j == 0 && u < 1e-6) continue;
          if(t < best) { best = t; hit = -2; hb = j; }
        }
      if(hit != -1)
      {
        Surface_point P; P.f = g; P.w = tr.bary(g, A + (B - A) * best);
        Tracer::normalise(P.w);
        X.pts.resize(i + 1); X.seg.resize(i);
        X.pts.push_back(P); X.seg.push_back(g);
        if(hit == -2) { X.pts.insert(X.pts.begin() + long(hb) + 1, P); X.seg.insert(X.seg.begin() + long(hb), g); }
        X.end_kind = Separatrix_end_kind::T_JUNCTION;
        R.hit = hit; R.hit_segment = hb;
        return true;
      }
      own[g].push_back(i);
      const Vec3 a3 = tr.point3(X.pts[i]), b3 = tr.point3(X.pts[i + 1]);
      travelled += (b3 - a3).norm();
      if(interior_start && travelled > 4. * close_tol && point_segment_distance3(start, a3, b3) < close_tol &&
         (b3 - a3).dot(start_dir) > 0.7 * (b3 - a3).norm())
      {
        X.pts.resize(i + 2); X.seg.resize(i + 1);
        closing = true;
        return true;
      }
    }
    return false;
  };
  trace_surface_streamline(tr, D, T, f, w, d0, -1, &stop);
  if(closing)
  {
    const Surface_point last = T.pts.back();
    if(!tr.walk_to(last.f, last.w, s0, T)) return false;
    T.end_kind = Separatrix_end_kind::T_JUNCTION;
    R.closed = true;
    R.hit = -2; R.hit_segment = 0;
  }
  if(T.failed || T.end_kind == Separatrix_end_kind::LENGTH_BOUND || T.end_kind == Separatrix_end_kind::SINGULARITY) return false;
  if(interior_start && !R.closed) return false;
  dedupe_surface_trace(T);
  return T.pts.size() >= 2;
}

// Start angles of a singularity of index k/4 whose sampled zeros are not 4 - k (a coarse or strongly curved
// neighbourhood: the field on the sampling circle is far from the ideal one, and a wrong number of separatrices
// can never make the singularity a corner of exactly 4 - k blocks). Around an ideal singularity the angle from the
// radial direction to the cross, g(phi) = wrap_quarter(theta(phi) - phi), is theta0 + (k/4 - 1) phi modulo pi/2 (eq. 11-12),
// so theta0 is the circular mean, with period pi/2, of g(phi) + (1 - k/4) phi over the M + 1 samples `gv` (at
// phi = 2 pi j / M), and the zeros are phi_j = 4 (theta0 + j pi/2) / (4 - k), j = 0 .. 3 - k, 2 pi / (4 - k) apart.
// Each of them is replaced by the closest sampled zero (`found`) within a quarter of the spacing, if any, so the
// directions the field does show are kept.
inline std::vector<double> ideal_start_angles(const std::vector<double>& gv, int index_quarters, const std::vector<double>& found)
{
  const int n = 4 - index_quarters;
  const std::size_t M = gv.size() - 1;
  double c = 0., s = 0.;
  for(std::size_t j = 0; j < M; ++j)
  {
    const double phi = 2. * CGAL_PI * double(j) / double(M);
    const double a = 4. * (gv[j] + (1. - index_quarters / 4.) * phi);
    c += std::cos(a); s += std::sin(a);
  }
  const double theta0 = 0.25 * std::atan2(s, c);
  const double spacing = 2. * CGAL_PI / n;
  std::vector<double> z;
  std::vector<char> used(found.size(), 0);
  for(int j = 0; j < n; ++j)
  {
    double phi = 4. * (theta0 + j * 0.5 * CGAL_PI) / n;
    phi = std::fmod(phi, 2. * CGAL_PI); if(phi < 0.) phi += 2. * CGAL_PI;
    long best = -1; double bd = 0.25 * spacing;
    for(std::size_t i = 0; i < found.size(); ++i)
    {
      if(used[i]) continue;
      double d = std::fmod(std::abs(found[i] - phi), 2. * CGAL_PI);
      if(d > CGAL_PI) d = 2. * CGAL_PI - d;
      if(d < bd) { bd = d; best = long(i); }
    }
    if(best >= 0) { used[std::size_t(best)] = 1; phi = found[std::size_t(best)]; }
    z.push_back(phi);
  }
  std::sort(z.begin(), z.end());
  return z;
}

// The slot resolution of trace_surface_separatrices() (see there): refuses the captures into slots that another
// kept trace holds and resumes those traces with the held slots closed. `dead` flags dropped traces (a failed
// capture is resumed, so its flag is cleared).
template <class Tracer, class SepSet>
void resolve_surface_slots(const Tracer& tr, Surface_tracing_data& D, std::vector<Surface_trace>& traces,
                           std::vector<char>& dead, SepSet& out)
{
  typedef std::pair<std::size_t, int> Slot;
  std::map<Slot, std::vector<std::size_t> > users; // the kept traces that leave or arrive along each slot
  std::vector<std::size_t> refused;
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(out.separatrices[i].redundant) continue;
    const Surface_trace& T = traces[i];
    if(T.failed && T.resume_points > 0) { refused.push_back(i); continue; }
    if(dead[i]) continue;
    if(T.start_kind == Separatrix_end_kind::SINGULARITY && T.start_zero >= 0) users[Slot(T.start_index, T.start_zero)].push_back(i);
    if(T.end_kind == Separatrix_end_kind::SINGULARITY && T.end_zero >= 0) users[Slot(T.end_index, T.end_zero)].push_back(i);
  }
  D.slot_closed.assign(D.zeros.size(), std::vector<char>());
  for(std::size_t k = 0; k < D.zeros.size(); ++k) D.slot_closed[k].assign(D.zeros[k].size(), 0);
  for(const auto& su : users)
  {
    D.slot_closed[su.first.first][std::size_t(su.first.second)] = 1;
    if(su.second.size() < 2) continue;
    long holder = -1;
    for(std::size_t i : su.second)
    {
      const Surface_trace& T = traces[i];
      if(T.start_kind == Separatrix_end_kind::SINGULARITY && T.start_index == su.first.first && T.start_zero == su.first.second) holder = long(i);
    }
    if(holder < 0)
      for(std::size_t i : su.second)
        if(holder < 0 || out.separatrices[i].length < out.separatrices[std::size_t(holder)].length) holder = long(i);
    for(std::size_t i : su.second) if(long(i) != holder && traces[i].resume_points > 0) refused.push_back(i);
  }
  std::sort(refused.begin(), refused.end());
  refused.erase(std::unique(refused.begin(), refused.end()), refused.end());
  for(std::size_t i : refused)
  {
    Surface_trace& T = traces[i];
    if(!T.failed) ++out.captures_refused;
    T.pts.resize(T.resume_points);
    T.seg.resize(T.resume_points - 1);
    T.failed = false;
    T.end_kind = Separatrix_end_kind::LENGTH_BOUND; T.end_zero = -1;
    const std::size_t f = T.resume_f; const std::array<double, 3> w = T.resume_w; const V2 dir = T.resume_dir;
    T.resume_points = 0;
    trace_surface_streamline(tr, D, T, f, w, dir, -1);
    dedupe_surface_trace(T);
    dead[i] = T.failed ? 1 : 0;
    if(T.failed) out.warnings.push_back("separatrix " + std::to_string(i) + " could not reach the singularity that captured it: removed");
    if(!T.failed && T.end_kind == Separatrix_end_kind::SINGULARITY && T.end_zero >= 0)
      D.slot_closed[T.end_index][std::size_t(T.end_zero)] = 1;
    auto& s = out.separatrices[i];
    fill_surface_separatrix(tr, s, T);
    s.end_kind = T.end_kind; s.end_index = T.end_index;
    s.removed = dead[i] != 0;
  }
  // the repair's continuations (continue_tracing) capture as before
  D.slot_closed.clear();
}

// A fan: the faces around a vertex between two barriers (border or sharp feature edges), as (face, slot of the
// vertex), walked from the side (slot + 2) to the side slot of each face, with the angles of its faces there.
struct Surface_fan
{
  std::vector<std::pair<std::size_t, int> > faces;
  std::vector<double> angles;
  double total = 0.;
};

// h points to the vertex v (dense index), in the fan's first face; the walk crosses the edges out of v until
// `stop(the halfedge of the current face leaving v)`
template <class Tracer, class Halfedge, class Stop>
Surface_fan surface_fan(const Tracer& tr, Halfedge h, std::size_t v, const Stop& stop)
{
  Surface_fan fan;
  for(int guard = 0; guard < 1000; ++guard)
  {
    const std::size_t f = tr.face_index(face(h, tr.tm));
    int slot = 0;
    for(int k = 0; k < 3; ++k) if(tr.fd[f].v[k] == v) slot = k;
    const auto& F = tr.fd[f];
    const V2 a = F.q[(slot + 1) % 3] - F.q[slot], b = F.q[(slot + 2) % 3] - F.q[slot];
    fan.faces.push_back(std::make_pair(f, slot));
    fan.angles.push_back(std::atan2(std::abs(cross(a, b)), dot(a, b)));
    fan.total += fan.angles.back();
    const Halfedge n = next(h, tr.tm); // leaves v
    if(stop(n)) break;
    h = opposite(n, tr.tm);
  }
  return fan;
}

// The sectors of the vertices inside the surface that sharp feature edges cut: for each, its fan (from a feature
// edge to the next one) and the vertex's number of feature edges.
struct Surface_feature_sector
{
  std::size_t vertex = 0;
  Surface_fan fan;
  int feature_degree = 0;
  // a sector far from flat is a corner of the blocks on that side; one feature edge only: a feature curve ends there
  bool is_corner(double feature_angle_degrees) const
  { return feature_degree == 1 || std::abs(180. - fan.total * 180. / CGAL_PI) > feature_angle_degrees; }
};

template <class Tracer>
std::vector<Surface_feature_sector> surface_feature_sectors(const Tracer& tr)
{
  std::vector<Surface_feature_sector> out;
  if(tr.feature_edge.empty()) return out;
  const auto& tm = tr.tm;
  std::vector<int> feature_degree(tr.vpos.size(), 0);
  for(std::size_t e = 0; e < tr.edge_of.size(); ++e)
    if(tr.is_feature(e))
    {
      const auto h = halfedge(tr.edge_of[e], tm);
      ++feature_degree[tr.vertex_index(source(h, tm))];
      ++feature_degree[tr.vertex_index(target(h, tm))];
    }
  auto feature = [&](decltype(halfedge(tr.edge_of[0], tm)) h) { return tr.is_feature(tr.edge_index(edge(h, tm))); };
  for(std::size_t v = 0; v < tr.vpos.size(); ++v)
  {
    if(feature_degree[v] == 0 || bool(is_border(tr.vertex_of[v], tm))) continue;
    for(auto h : halfedges_around_target(halfedge(tr.vertex_of[v], tm), tm))
    {
      if(!feature(h)) continue;
      Surface_feature_sector s;
      s.vertex = v; s.feature_degree = feature_degree[v];
      s.fan = surface_fan(tr, h, v, feature);
      out.push_back(s);
    }
  }
  return out;
}

// the vertices where some feature sector is a corner (see Surface_feature_sector::is_corner), in increasing order
inline std::vector<std::size_t> surface_feature_corners(const std::vector<Surface_feature_sector>& sectors, double feature_angle_degrees)
{
  std::vector<std::size_t> out;
  for(const auto& s : sectors)
    if(s.is_corner(feature_angle_degrees) && (out.empty() || out.back() != s.vertex)) out.push_back(s.vertex);
  return out;
}

template <class Tracer>
std::vector<std::size_t> surface_feature_corners(const Tracer& tr, double feature_angle_degrees)
{
  return surface_feature_corners(surface_feature_sectors(tr), feature_angle_degrees);
}

// The surface version of `trace_separatrices()`, see there.
template <class TriangleMesh, class EdgeCrossMap, class VPM>
Separatrix_set<TriangleMesh>
trace_surface_separatrices(const TriangleMesh& tm, const EdgeCrossMap& field,
                           const std::vector<Singularity<TriangleMesh> >& singularities,
                           const std::vector<Domain_corner<TriangleMesh> >& corners,
                           const VPM& vpm, double fixed_step, double fixed_patch, double length_bound_in,
                           const std::vector<char>& features = std::vector<char>(), double feature_angle = 30.)
{
  typedef Surface_tracer<TriangleMesh, EdgeCrossMap, VPM> Tracer;
  typedef Separatrix<TriangleMesh> Sep;

  auto ctx = std::make_shared<Surface_tracing_context<Tracer> >(tm, field, vpm, features);
  const Tracer& tr = ctx->tr;
  Surface_tracing_data& D = ctx->D;
  // the default bound: three boundary lengths, and at least four times the square root of the area (a closed
  // surface has no boundary; a separatrix longer than that winds around it)
  const double length_bound = length_bound_in > 0. ? length_bound_in
                                                   : (std::max)(3. * tr.boundary_length, 4. * std::sqrt(tr.area));
  if(!(fixed_step >= 0.) || !(fixed_patch >= 0.) || !(length_bound > 0.))
    throw Invalid_input("separatrices: tracing_step, patch_radius and max_separatrix_length must be positive");
  Separatrix_set<TriangleMesh> out;
  out.step = fixed_step;
  out.length_bound = length_bound;
  D.fixed_step = fixed_step;
  D.length_bound = length_bound;

  // singularities: nudged 1e-3 into the interior of their face (a point on an edge would be a vertex of one
  // face only once the separatrices are inserted)
  // a singularity within its critical patch of a sharp feature corner is that corner's (on a CAD part the field's
  // index of a corner is measured in a face next to it): the corner's sectors start what the corner needs, as a
  // singularity next to a boundary corner is merged with it on planar domains
  const std::vector<Surface_feature_sector> sectors = surface_feature_sectors(tr);
  const std::vector<std::size_t> feature_corners = surface_feature_corners(sectors, feature_angle);
  for(const auto& s : singularities)
  {
    const std::size_t f = tr.face_index(s.face);
    Surface_point sp;
    sp.f = f;
    sp.w = tr.bary(f, tr.to_face(f, to_vec3(s.position)));
    for(int k = 0; k < 3; ++k) sp.w[k] = (std::max)(1e-3, sp.w[k]);
    Tracer::normalise(sp.w);
    D.sing.push_back(sp);
    D.spos.push_back(tr.point3(sp));
    const double r = fixed_patch > 0. ? fixed_patch : 1.5 * tr.fd[f].size;
    D.capture.push_back(r);
    // a singularity measured at a border vertex is not traced from (as on planar domains)
    bool near_border = false;
    for(int k = 0; k < 3; ++k)
      if(tr.fd[f].nb[k] < 0 &&
         point_segment_distance3(D.spos.back(), tr.fd[f].p[k], tr.fd[f].p[(k + 1) % 3]) < 1e-3 * tr.fd[f].size) near_border = true;
    for(std::size_t v : feature_corners) if((tr.vpos[v] - D.spos.back()).norm() < r) near_border = true;
    D.active.push_back(!near_border);
  }
  out.patch_radius = D.capture;
  // the singularities separatrices start from (not those measured on the border): corners of 4 - k blocks, and the
  // interior irregular vertices the quad-mesh stage counts (Separatrix_set::singularity_interior)
  out.singularity_interior = D.active;
  for(const auto& c : corners)
  {
    D.corner_vertex.push_back(long(tr.vertex_index(c.vertex)));
    D.cpos.push_back(to_vec3(c.position));
  }

  std::vector<Surface_trace> traces;
  // Every start is set up first and traced after all of them are known, so that every streamline sees every
  // corner's separatrices (corner_arrival()) and every corner (the snapping at border and feature edges),
  // whichever was started first.
  struct Pending_start { Surface_trace T; std::size_t f; std::array<double, 3> w; V2 dir; int own; std::size_t snap_corners; };
  std::vector<Pending_start> pending;
  // ---- starts at singularities: zeros of wrap(theta(phi) - phi) on a geodesic circle of radius r (eq. 11-12)
  D.zeros.assign(singularities.size(), std::vector<double>());
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    if(!D.active[k]) continue;
    const auto& S = singularities[k];
    const Surface_point c = D.sing[k];
    const double r = D.capture[k];
    auto g = [&](double phi) {
      std::size_t of; std::array<double, 3> ow; V2 rad;
      tr.polar(c.f, c.w, phi, r, of, ow, rad, nullptr);
      return wrap_quarter(tr.branch_angle(of, ow) - angle_of(rad));
    };
    const int expected = 4 - S.index_quarters;
    std::vector<double> gv; // the samples of g, for the fit of the ideal singularity
    std::vector<double> zeros = radial_zeros(g, expected, &gv);
    if(int(zeros.size()) != expected)
    {
      ++out.start_anomalies;
      out.warnings.push_back("singularity " + std::to_string(k) + " of index " + std::to_string(S.index_quarters) +
                             "/4: " + std::to_string(zeros.size()) + " radial branches found, " +
                             std::to_string(expected) + " expected (the " + std::to_string(expected) +
                             " directions of the fitted ideal singularity are used)");
      if(expected > 0) zeros = ideal_start_angles(gv, S.index_quarters, zeros);
    }
    D.zeros[k] = zeros;
  }
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    if(!D.active[k]) continue;
    const Surface_point c = D.sing[k];
    const double r = D.capture[k];
    for(std::size_t zi = 0; zi < D.zeros[k].size(); ++zi)
    {
      const double phi = D.zeros[k][zi];
      Surface_trace T;
      T.start_zero = int(zi);
      T.pts.push_back(c);
      T.start_kind = Separatrix_end_kind::SINGULARITY;
      T.start_index = k;
      std::size_t of; std::array<double, 3> ow; V2 rad;
      tr.polar(c.f, c.w, phi, r, of, ow, rad, &T);
      pending.push_back(Pending_start{ T, of, ow, rad, int(k), corners.size() });
    }
  }

  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
  // a separatrix from the fan's vertex, along the branch closest to the direction at `angle` from the fan's first side
  auto start_in_fan = [&](const Surface_fan& fan, double angle, std::size_t corner_id) {
    if(fan.faces.empty()) return;
    double target = angle;
    std::size_t i = 0;
    while(i + 1 < fan.faces.size() && target > fan.angles[i]) { target -= fan.angles[i]; ++i; }
    const auto& F = tr.fd[fan.faces[i].first];
    const int s = fan.faces[i].second;
    // faces are counterclockwise: the fan turns from edge (s, s+2)... measure from the edge to corner s+1
    const V2 e1 = unit(F.q[(s + 1) % 3] - F.q[s]), e2 = unit(F.q[(s + 2) % 3] - F.q[s]);
    // the fan order walks from the side (s -> s+2) to (s -> s+1) or the reverse: pick the start side so that
    // the walk over the fan is consistent (the first face's barrier side)
    const bool from_e2 = (i == 0) ? (tr.fd[fan.faces[0].first].nb[(s + 2) % 3] < 0) : true;
    const V2 start = from_e2 ? e2 : e1;
    const double sign = from_e2 ? (cross(e2, e1) > 0. ? 1. : -1.) : (cross(e1, e2) > 0. ? 1. : -1.);
    const V2 ideal = rotate2(start, sign * target);
    std::array<double, 3> w = {{ 0., 0., 0. }};
    w[s] = 1.;
    // the branch closest to the ideal direction, taken a little inside the face
    std::array<double, 3> wi = w;
    for(int k = 0; k < 3; ++k) wi[k] = 0.8 * wi[k] + 0.2 / 3.;
    const V2 dir = tr.closest_branch(fan.faces[i].first, wi, ideal);
    Surface_trace T;
    Surface_point sp; sp.f = fan.faces[i].first; sp.w = w;
    T.pts.push_back(sp);
    T.start_kind = Separatrix_end_kind::CORNER;
    T.start_index = corner_id;
    pending.push_back(Pending_start{ T, fan.faces[i].first, w, dir, -1, (std::max)(corner_id, corners.size()) });
    if(D.corner_slot_dir.size() <= corner_id)
    {
      D.corner_slot_dir.resize(corner_id + 1); D.corner_slot_point.resize(corner_id + 1);
      D.corner_slot_pos.resize(corner_id + 1, Vec3(0., 0., 0.)); D.corner_capture.resize(corner_id + 1, 0.);
    }
    D.corner_slot_dir[corner_id].push_back(tr.to_3d_dir(fan.faces[i].first, dir).normalized());
    D.corner_slot_point[corner_id].push_back(sp);
    D.corner_slot_pos[corner_id] = tr.point3(sp);
    D.corner_capture[corner_id] = (std::max)(D.corner_capture[corner_id], 0.5 * F.size);
  };

  // ---- starts at concave corners: n - 1 directions splitting the corner's angle (sum of its face angles)
  for(std::size_t ci = 0; ci < corners.size(); ++ci)
  {
    const auto& C = corners[ci];
    if(C.ideal_valence < 2) continue;
    // the fan of faces around the corner, from the border: halfedges pointing to the vertex, interior side
    halfedge_descriptor hb = boost::graph_traits<TriangleMesh>::null_halfedge();
    for(auto h : halfedges_around_target(halfedge(C.vertex, tm), tm)) if(is_border(h, tm)) hb = h;
    if(hb == boost::graph_traits<TriangleMesh>::null_halfedge())
    { out.warnings.push_back("corner " + std::to_string(ci) + " is not on the border: skipped"); continue; }
    // next(hb) is a border halfedge leaving the corner; its opposite lies in the first face of the fan
    const Surface_fan fan = surface_fan(tr, opposite(next(hb, tm), tm), tr.vertex_index(C.vertex),
                             [&](halfedge_descriptor n) { return is_border(opposite(n, tm), tm); });
    const int n = C.ideal_valence;
    for(int j = 1; j < n; ++j) start_in_fan(fan, fan.total * j / n, ci);
  }

  // ---- starts at sharp feature corners inside the surface. The feature edges cut the fan of a vertex into
  // sectors; a sector whose angle is far from 180 degrees (more than `feature_angle`) is a corner of the blocks on
  // that side, and a concave one (about 270 degrees: ideal valence n = round(angle / 90) >= 2) gets n - 1
  // separatrices splitting it, as a concave boundary corner does. Where a feature curve ends inside the surface
  // (one feature edge at the vertex: its one sector is about 360 degrees), one separatrix continues the feature,
  // so that no block is slit. These corners are numbered after `corners` (start_index >= corners.size()).
  {
    for(std::size_t i = 0; i < sectors.size();)
    {
      const std::size_t v = sectors[i].vertex, corner_id = corners.size() + D.feature_corner_count;
      bool corner = false;
      for(; i < sectors.size() && sectors[i].vertex == v; ++i)
      {
        const auto& S = sectors[i];
        if(!S.is_corner(feature_angle)) continue;
        corner = true;
        if(S.feature_degree == 1) { start_in_fan(S.fan, 0.5 * S.fan.total, corner_id); continue; }
        const int n = (std::max)(1, int(std::lround(S.fan.total * 180. / CGAL_PI / 90.)));
        for(int j = 1; j < n; ++j) start_in_fan(S.fan, S.fan.total * j / n, corner_id);
      }
      if(!corner) continue;
      // a feature corner: separatrices ending next to it snap to it, as to a boundary corner
      D.corner_vertex.push_back(long(v));
      D.cpos.push_back(tr.vpos[v]);
      ++D.feature_corner_count;
    }
  }
  for(Pending_start& p : pending)
  {
    D.snap_corner_limit = p.snap_corners;
    trace_surface_streamline(tr, D, p.T, p.f, p.w, p.dir, p.own);
    traces.push_back(p.T);
  }
  D.snap_corner_limit = (std::numeric_limits<std::size_t>::max)();
  for(auto& T : traces) dedupe_surface_trace(T);

  std::vector<char> is_limit(traces.size(), 0), processed(traces.size(), 0), dead(traces.size(), 0);
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    is_limit[i] = traces[i].end_kind == Separatrix_end_kind::LENGTH_BOUND;
    if(traces[i].failed) { dead[i] = 1; out.warnings.push_back("separatrix " + std::to_string(i) + " could not reach the singularity that captured it: traced on past it"); }
  }
  // ---- conversion (the geometry is filled again after the limit cycles are cut)
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    Sep s;
    s.id = i;
    dedupe_surface_trace(traces[i]);
    fill_surface_separatrix(tr, s, traces[i]);
    s.start_kind = traces[i].start_kind; s.start_index = traces[i].start_index;
    s.end_kind = traces[i].end_kind; s.end_index = traces[i].end_index;
    s.limit_cycle = is_limit[i] != 0;
    s.removed = dead[i] != 0;
    out.separatrices.push_back(s);
  }
  out.traced = out.separatrices.size();

  // ---- cleaning (Algorithm 1): same end nodes, same set of crossed separatrices, close to each other. It runs
  // before the limit cycles are cut, so that no cut ends on a separatrix that is then removed as redundant.
  auto node_of = [](Separatrix_end_kind k, std::size_t idx) -> long {
    if(k == Separatrix_end_kind::SINGULARITY) return long(2 * idx);
    if(k == Separatrix_end_kind::CORNER) return long(2 * idx + 1);
    return -1;
  };
  std::map<std::pair<long, long>, std::vector<std::size_t> > groups;
  std::vector<long> group_of(traces.size(), -1);
  long gid = 0;
  std::map<std::pair<long, long>, long> group_id;
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(dead[i]) continue;
    const long a = node_of(traces[i].start_kind, traces[i].start_index), b = node_of(traces[i].end_kind, traces[i].end_index);
    std::pair<long, long> key = (a >= 0 && b >= 0) ? std::make_pair((std::min)(a, b), (std::max)(a, b)) : std::make_pair(-1L - long(i), -1L);
    auto it = group_id.find(key);
    if(it == group_id.end()) it = group_id.insert(std::make_pair(key, gid++)).first;
    group_of[i] = it->second;
    groups[key].push_back(i);
  }
  {
    std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t> > > by_face;
    for(std::size_t j = 0; j < traces.size(); ++j)
      if(!dead[j]) for(std::size_t b = 0; b < traces[j].seg.size(); ++b) by_face[traces[j].seg[b]].push_back(std::make_pair(j, b));
    std::vector<std::set<std::size_t> > crossed(traces.size());
    for(const auto& fl : by_face)
      for(std::size_t x = 0; x < fl.second.size(); ++x)
        for(std::size_t y = x + 1; y < fl.second.size(); ++y)
        {
          const std::size_t i = fl.second[x].first, j = fl.second[y].first;
          if(i == j) continue;
          V2 A, B, C, E;
          surface_segment(tr, traces[i], fl.second[x].second, A, B);
          surface_segment(tr, traces[j], fl.second[y].second, C, E);
          double t, s;
          if(!segment_intersection(A, B, C, E, t, s)) continue;
          // not at a shared end point (the start or end of either polyline)
          const bool ai = (fl.second[x].second == 0 && t < 1e-6) || (fl.second[x].second + 1 == traces[i].seg.size() && t > 1. - 1e-6);
          const bool aj = (fl.second[y].second == 0 && s < 1e-6) || (fl.second[y].second + 1 == traces[j].seg.size() && s > 1. - 1e-6);
          if(ai || aj) continue;
          crossed[i].insert(j); crossed[j].insert(i);
        }
    for(std::size_t i = 0; i < traces.size(); ++i) out.separatrices[i].crossed.assign(crossed[i].begin(), crossed[i].end());
  }
  auto hausdorff3 = [](const std::vector<typename Sep::Point_3>& a, const std::vector<typename Sep::Point_3>& b) {
    auto d1 = [](const std::vector<typename Sep::Point_3>& p, const std::vector<typename Sep::Point_3>& q) {
      double d = 0.;
      for(const auto& x : p)
      {
        double m = std::numeric_limits<double>::infinity();
        const Vec3 X = to_vec3(x);
        if(q.size() == 1) m = (X - to_vec3(q[0])).norm();
        for(std::size_t i = 0; i + 1 < q.size(); ++i) m = (std::min)(m, point_segment_distance3(X, to_vec3(q[i]), to_vec3(q[i + 1])));
        d = (std::max)(d, m);
      }
      return d;
    };
    return (std::max)(d1(a, b), d1(b, a));
  };
  for(auto& gr : groups)
  {
    const std::vector<std::size_t>& ids = gr.second;
    if(ids.size() < 2) continue;
    std::vector<std::set<std::size_t> > sets;
    for(std::size_t i : ids)
    {
      std::set<std::size_t> st;
      for(std::size_t j : out.separatrices[i].crossed) if(group_of[j] != group_of[i]) st.insert(j);
      sets.push_back(st);
    }
    for(std::size_t a = 0; a < ids.size(); ++a)
    {
      if(out.separatrices[ids[a]].redundant) continue;
      for(std::size_t b = a + 1; b < ids.size(); ++b)
      {
        if(out.separatrices[ids[b]].redundant) continue;
        // the same separatrix traced from both ends: each leaves its singularity along the direction the other
        // arrives along (their crossings may differ by numerical drift near the ends)
        const Surface_trace &A = traces[ids[a]], &B = traces[ids[b]];
        const bool reverse = A.end_kind == Separatrix_end_kind::SINGULARITY && B.end_kind == Separatrix_end_kind::SINGULARITY &&
                             A.start_kind == Separatrix_end_kind::SINGULARITY && B.start_kind == Separatrix_end_kind::SINGULARITY &&
                             A.start_index == B.end_index && A.end_index == B.start_index && A.start_zero >= 0 &&
                             A.start_zero == B.end_zero && B.start_zero == A.end_zero;
        if(reverse || (sets[a] == sets[b] &&
           hausdorff3(out.separatrices[ids[a]].points, out.separatrices[ids[b]].points) <
             (std::max)(3. * tr.mean_edge_length, 0.1 * (std::min)(out.separatrices[ids[a]].length, out.separatrices[ids[b]].length))))
          out.separatrices[ids[b]].redundant = true;
      }
    }
  }

  // a limit cycle that leaves singularity S along its start direction j while another separatrix arrives at S
  // along j is that separatrix traced the other way round, which failed to be captured at the far end (numerical
  // drift): it is redundant
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(dead[i] || out.separatrices[i].redundant || traces[i].end_kind != Separatrix_end_kind::SINGULARITY || traces[i].end_zero < 0) continue;
    for(std::size_t r = 0; r < traces.size(); ++r)
      if(r != i && is_limit[r] && !dead[r] && traces[r].start_kind == Separatrix_end_kind::SINGULARITY &&
         traces[r].start_index == traces[i].end_index && traces[r].start_zero == traces[i].end_zero)
        out.separatrices[r].redundant = true;
  }

  // Each start direction of a singularity (a slot) should carry one separatrix: its own, or one that arrives
  // along it. Drift over long separatrices (they wind around handles) can make two separatrices use one slot;
  // a separatrix whose both slots are used twice is then removed (the longest first), which frees both.
  {
    std::map<std::pair<std::size_t, int>, int> use;
    auto slots = [&](std::size_t i, std::vector<std::pair<std::size_t, int> >& out_slots) {
      out_slots.clear();
      const Surface_trace& T = traces[i];
      if(T.start_kind == Separatrix_end_kind::SINGULARITY && T.start_zero >= 0) out_slots.push_back(std::make_pair(T.start_index, T.start_zero));
      if(T.end_kind == Separatrix_end_kind::SINGULARITY && T.end_zero >= 0) out_slots.push_back(std::make_pair(T.end_index, T.end_zero));
    };
    std::vector<std::pair<std::size_t, int> > sl;
    for(std::size_t i = 0; i < traces.size(); ++i)
      if(!dead[i] && !out.separatrices[i].redundant) { slots(i, sl); for(const auto& x : sl) ++use[x]; }
    for(;;)
    {
      long victim = -1; double longest = -1.;
      for(std::size_t i = 0; i < traces.size(); ++i)
      {
        if(dead[i] || out.separatrices[i].redundant) continue;
        slots(i, sl);
        if(sl.size() != 2 || use[sl[0]] < 2 || use[sl[1]] < 2) continue;
        if(out.separatrices[i].length > longest) { longest = out.separatrices[i].length; victim = long(i); }
      }
      if(victim < 0) break;
      out.separatrices[std::size_t(victim)].redundant = true;
      slots(std::size_t(victim), sl);
      for(const auto& x : sl) --use[x];
    }
  }

  // ---- Slot resolution: every slot must end up with exactly one curve, or the singularity cannot be a corner of
  // 4 - k blocks (each extra curve in a slot makes a sliver with a zero angle there and leaves a block with a
  // wrong number of corners). A streamline captured along a slot that another kept curve holds only passed by
  // that singularity (a near miss through a hyperbolic sector, within the capture tolerances): its capture is
  // refused and its tracing resumes where it was captured, with every held slot closed, so that it ends in a free
  // slot, at the boundary, or at the length bound (a limit cycle, cut below at a crossing: a T-junction). A slot
  // is held by its own separatrix if that one is kept, else by its shortest kept arrival. A trace that could not
  // walk to the singularity that captured it resumes the same way instead of being dropped.
  resolve_surface_slots(tr, D, traces, dead, out);
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    is_limit[i] = !dead[i] && traces[i].end_kind == Separatrix_end_kind::LENGTH_BOUND;
    out.separatrices[i].limit_cycle = is_limit[i] != 0;
  }

  // ---- limit cycles: cut at the first crossing (after 10 steps) with a separatrix that is not a limit cycle,
  // an already cut one, or itself; the crossing becomes a T-junction (inserted into the other polyline)
  const double hmin = fixed_step > 0. ? fixed_step : 0.5 * tr.mean_edge_length;
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(!is_limit[i] || dead[i] || out.separatrices[i].redundant) continue;
    ++out.limit_cycles;
    // segments of the candidate separatrices, by face
    std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t> > > by_face;
    for(std::size_t j = 0; j < traces.size(); ++j)
    {
      if(dead[j] || out.separatrices[j].redundant) continue;
      if(j != i && is_limit[j] && !processed[j]) continue;
      for(std::size_t b = 0; b < traces[j].seg.size(); ++b) by_face[traces[j].seg[b]].push_back(std::make_pair(j, b));
    }
    Surface_trace& T = traces[i];
    double len = 0.;
    bool cut = false;
    for(std::size_t a = 0; a + 1 < T.pts.size() && !cut; ++a)
    {
      len += (tr.point3(T.pts[a + 1]) - tr.point3(T.pts[a])).norm();
      if(len < 10. * hmin) continue;
      auto it = by_face.find(T.seg[a]);
      if(it == by_face.end()) continue;
      V2 A, B;
      surface_segment(tr, T, a, A, B);
      double best_t = 2.; std::size_t best_j = 0, best_b = 0;
      for(const auto& jb : it->second)
      {
        const std::size_t j = jb.first, b = jb.second;
        if(j == i && b + 2 >= a) continue; // own earlier part only
        V2 C, E;
        surface_segment(tr, traces[j], b, C, E);
        double t, s;
        if(!segment_intersection(A, B, C, E, t, s)) continue;
        if(t <= 1e-9 || s <= 1e-9 || s >= 1. - 1e-9) continue;
        if(j != i && ((b == 0 && s < 1e-6) || (b + 1 == traces[j].seg.size() && s > 1. - 1e-6))) continue;
        if(t < best_t) { best_t = t; best_j = j; best_b = b; }
      }
      if(best_t <= 1.)
      {
        const std::size_t f = T.seg[a];
        Surface_point X;
        X.f = f;
        X.w = tr.bary(f, A + (B - A) * best_t);
        Tracer::normalise(X.w);
        if(best_j != i)
        {
          Surface_trace& Q = traces[best_j];
          Q.pts.insert(Q.pts.begin() + long(best_b) + 1, X);
          Q.seg.insert(Q.seg.begin() + long(best_b), f);
        }
        else
        {
          T.pts.insert(T.pts.begin() + long(best_b) + 1, X);
          T.seg.insert(T.seg.begin() + long(best_b), f);
          ++a; // the own crossing is before a
        }
        T.pts.resize(a + 1);
        T.seg.resize(a);
        T.pts.push_back(X);
        T.seg.push_back(f);
        T.end_kind = Separatrix_end_kind::T_JUNCTION;
        T.end_index = best_j;
        cut = true;
      }
    }
    processed[i] = 1;
    if(cut) ++out.limit_cycles_cut;
    else { ++out.limit_cycles_removed; dead[i] = 1; }
  }

  // ---- final geometry, with the cuts
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    Sep& sp = out.separatrices[i];
    dedupe_surface_trace(traces[i]);
    fill_surface_separatrix(tr, sp, traces[i]);
    sp.end_kind = traces[i].end_kind; sp.end_index = traces[i].end_index;
    sp.removed = dead[i] != 0;
  }
  out.update_counts();

  // continuation past a singularity end (used by the triangular-block repair)
  std::shared_ptr<Surface_tracing_context<Tracer> > keep = ctx;
  out.continue_tracing = [keep](Separatrix<TriangleMesh>& sp) -> bool
  {
    if(sp.end_kind != Separatrix_end_kind::SINGULARITY || sp.points.size() < 3 || sp.barycentric.size() != sp.points.size()) return false;
    const Tracer& t = keep->tr;
    Surface_trace T;
    for(std::size_t i = 0; i + 1 < sp.points.size(); ++i)
    {
      Surface_point p; p.f = t.face_index(sp.faces[i]); p.w = sp.barycentric[i];
      T.pts.push_back(p);
      if(i + 1 < sp.points.size() - 1) T.seg.push_back(t.face_index(sp.segment_faces[i]));
    }
    // restart from the last point, in the face of the last segment, along that segment
    const std::size_t f = t.face_index(sp.segment_faces[sp.points.size() - 2]);
    const V2 a = t.to_face(f, to_vec3(sp.points[sp.points.size() - 2])), b = t.to_face(f, to_vec3(sp.points.back()));
    std::array<double, 3> w = t.bary(f, a);
    Tracer::normalise(w);
    T.start_kind = sp.start_kind; T.start_index = sp.start_index;
    trace_surface_streamline(t, keep->D, T, f, w, unit(b - a), int(sp.end_index));
    if(T.end_kind == Separatrix_end_kind::LENGTH_BOUND || T.failed) return false;
    dedupe_surface_trace(T);
    fill_surface_separatrix(t, sp, T);
    sp.end_kind = T.end_kind;
    sp.end_index = T.end_index;
    return true;
  };
  // the cut rule's field lines (used by build_block_decomposition() on surfaces)
  out.trace_cut = [keep](typename Sep::face_descriptor f, const std::array<double, 3>& w, const std::array<double, 3>& dir, bool interior,
                         const std::vector<const Sep*>& obstacles, Sep& cut, long& hit, std::size_t& hit_segment) -> bool
  {
    const Tracer& t = keep->tr;
    Surface_trace T;
    Surface_cut_result R;
    if(!trace_surface_cut(t, keep->D, t.face_index(f), w, Vec3(dir[0], dir[1], dir[2]), obstacles, interior, T, R)) return false;
    fill_surface_separatrix(t, cut, T);
    cut.end_kind = T.end_kind;
    cut.end_index = T.end_index;
    hit = R.hit;
    hit_segment = R.hit_segment;
    return true;
  };
  return out;
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_STREAMLINE_H
