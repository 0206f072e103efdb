// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_STREAMLINE_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_STREAMLINE_H

// Streamline tracing in a cross field on a planar triangle mesh (all points at one z): point
// location with an AABB tree, branch evaluation, boundary segments and segment intersections.

#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

struct V2
{
  double x = 0., y = 0.;
  V2() {}
  V2(double a, double b) : x(a), y(b) {}
  V2 operator+(const V2& o) const { return V2(x + o.x, y + o.y); }
  V2 operator-(const V2& o) const { return V2(x - o.x, y - o.y); }
  V2 operator*(double s) const { return V2(x * s, y * s); }
  bool operator==(const V2& o) const { return x == o.x && y == o.y; }
  bool operator!=(const V2& o) const { return !(*this == o); }
};
inline double dot(const V2& a, const V2& b) { return a.x * b.x + a.y * b.y; }
inline double cross(const V2& a, const V2& b) { return a.x * b.y - a.y * b.x; }
inline double norm(const V2& a) { return std::sqrt(dot(a, a)); }
inline V2 unit(const V2& a) { const double n = norm(a); return n > 0. ? a * (1. / n) : V2(1., 0.); }
inline double angle_of(const V2& a) { return std::atan2(a.y, a.x); }

// distance from p to segment [a, b]
inline double point_segment_distance(const V2& p, const V2& a, const V2& b)
{
  const V2 d = b - a;
  const double l2 = dot(d, d);
  double t = l2 > 0. ? dot(p - a, d) / l2 : 0.;
  t = (std::min)(1., (std::max)(0., t));
  return norm(p - (a + d * t));
}

// proper or touching intersection of [a, b] and [c, d]: parameters t on [a,b], s on [c,d]
inline bool segment_intersection(const V2& a, const V2& b, const V2& c, const V2& d, double& t, double& s)
{
  const V2 r = b - a, q = d - c;
  const double den = cross(r, q);
  if(std::abs(den) <= 1e-300) return false;
  const V2 ac = c - a;
  t = cross(ac, q) / den;
  s = cross(ac, r) / den;
  return t >= 0. && t <= 1. && s >= 0. && s <= 1.;
}

// wraps an angle to (-pi/4, pi/4]
inline double wrap_quarter(double a)
{
  const double q = CGAL_PI / 2.;
  a = std::fmod(a, q);
  if(a > q / 2.) a -= q;
  if(a <= -q / 2.) a += q;
  return a;
}

struct Boundary_segment
{
  V2 a, b;
  std::size_t loop;
  std::size_t va, vb; // dense vertex indices
};

template <class TM, class FieldMap, class VPM>
class Streamline_tracer
{
public:
  typedef boost::graph_traits<TM> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename boost::property_traits<VPM>::value_type Point_3;
  typedef typename Kernel_traits<Point_3>::Kernel K;
  typedef CGAL::AABB_face_graph_triangle_primitive<TM, VPM> Primitive;
  typedef CGAL::AABB_traits<K, Primitive> Traits;
  typedef CGAL::AABB_tree<Traits> Tree;

  const TM& tm;
  FieldMap field;
  VPM vpm;
  Tree tree;
  double z0 = 0.;
  double mean_edge_length = 0.;
  double boundary_length = 0.;
  double diagonal = 0.;
  std::vector<Boundary_segment> boundary;
  std::size_t number_of_loops = 0;
  std::vector<V2> vertex_position;     // by dense index
  std::vector<vertex_descriptor> vertex_of_index;

  Streamline_tracer(const TM& m, FieldMap f, VPM p) : tm(m), field(f), vpm(p)
  {
    // planarity (z = constant) and sizes
    bool first = true;
    double zmin = 0., zmax = 0., xmin = 0., xmax = 0., ymin = 0., ymax = 0.;
    auto vidx = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm);
    for(vertex_descriptor v : vertices(tm))
    {
      const Point_3& q = get(vpm, v);
      const double x = CGAL::to_double(q.x()), y = CGAL::to_double(q.y()), z = CGAL::to_double(q.z());
      if(first) { zmin = zmax = z; xmin = xmax = x; ymin = ymax = y; first = false; }
      zmin = (std::min)(zmin, z); zmax = (std::max)(zmax, z);
      xmin = (std::min)(xmin, x); xmax = (std::max)(xmax, x);
      ymin = (std::min)(ymin, y); ymax = (std::max)(ymax, y);
      put(vidx, v, vertex_position.size());
      vertex_position.push_back(V2(x, y));
      vertex_of_index.push_back(v);
    }
    if(first || faces(tm).begin() == faces(tm).end())
      throw Invalid_input("separatrices: the mesh has no face");
    if(!CGAL::is_triangle_mesh(tm))
      throw Invalid_input("separatrices: the mesh is not a triangle mesh");
    diagonal = std::sqrt((xmax - xmin) * (xmax - xmin) + (ymax - ymin) * (ymax - ymin));
    if(zmax - zmin > 1e-9 * (std::max)(1., diagonal))
      throw Invalid_input("separatrices: only planar meshes in a plane z = constant are supported (surfaces are not yet)");
    z0 = zmin;

    std::size_t ne = 0;
    for(auto e : edges(tm))
    {
      const halfedge_descriptor h = halfedge(e, tm);
      mean_edge_length += norm(pos(target(h, tm), vidx) - pos(source(h, tm), vidx));
      ++ne;
    }
    mean_edge_length /= double((std::max)(std::size_t(1), ne));

    // boundary loops, walked along border halfedges
    std::vector<char> seen;
    auto hidx = get(CGAL::dynamic_halfedge_property_t<char>(), tm);
    for(halfedge_descriptor h : halfedges(tm)) put(hidx, h, 0);
    for(halfedge_descriptor h0 : halfedges(tm))
    {
      if(!is_border(h0, tm) || get(hidx, h0)) continue;
      halfedge_descriptor h = h0;
      do
      {
        put(hidx, h, 1);
        Boundary_segment s;
        s.va = get(vidx, source(h, tm));
        s.vb = get(vidx, target(h, tm));
        s.a = vertex_position[s.va];
        s.b = vertex_position[s.vb];
        s.loop = number_of_loops;
        boundary_length += norm(s.b - s.a);
        boundary.push_back(s);
        h = next(h, tm);
      }
      while(h != h0);
      ++number_of_loops;
    }
    CGAL::Polygon_mesh_processing::build_AABB_tree(tm, tree, CGAL::parameters::vertex_point_map(vpm));
    tree.accelerate_distance_queries();
    face_size_ = get(CGAL::dynamic_face_property_t<double>(), tm);
    for(face_descriptor fd : faces(tm))
    {
      double s = 0.;
      for(halfedge_descriptor h : halfedges_around_face(halfedge(fd, tm), tm))
        s += norm(pos(target(h, tm), vidx) - pos(source(h, tm), vidx));
      put(face_size_, fd, s / 3.);
    }
  }

  template <class VI>
  V2 pos(vertex_descriptor v, const VI&) const
  {
    const Point_3& q = get(vpm, v);
    return V2(CGAL::to_double(q.x()), CGAL::to_double(q.y()));
  }

  Point_3 point3(const V2& p) const { return Point_3(p.x, p.y, z0); }

  std::pair<face_descriptor, std::array<double, 3> > locate(const V2& p) const
  {
    auto loc = CGAL::Polygon_mesh_processing::locate_with_AABB_tree(point3(p), tree, tm, CGAL::parameters::vertex_point_map(vpm));
    std::array<double, 3> w = { CGAL::to_double(loc.second[0]), CGAL::to_double(loc.second[1]), CGAL::to_double(loc.second[2]) };
    double s = 0.;
    for(double& x : w) { if(!(x > 0.)) x = 0.; s += x; }
    if(s > 0.) for(double& x : w) x /= s;
    else w = { 1. / 3., 1. / 3., 1. / 3. };
    return std::make_pair(loc.first, w);
  }

  double local_size(const V2& p) const { return get(face_size_, locate(p).first); }
  double face_size(face_descriptor f) const { return get(face_size_, f); }

  // the four branch directions at p (2D, unit)
  std::array<V2, 4> branches(const V2& p, face_descriptor* fout = nullptr) const
  {
    const auto loc = locate(p);
    if(fout) *fout = loc.first;
    const auto d = cross_directions(tm, field, loc.first, loc.second, CGAL::parameters::vertex_point_map(vpm));
    std::array<V2, 4> out;
    for(int k = 0; k < 4; ++k) out[k] = unit(V2(CGAL::to_double(d[k].x()), CGAL::to_double(d[k].y())));
    return out;
  }

  // angle of the first branch at p
  double branch_angle(const V2& p) const { return angle_of(branches(p)[0]); }

  V2 closest_branch(const V2& p, const V2& dir, face_descriptor* fout = nullptr) const
  {
    const std::array<V2, 4> b = branches(p, fout);
    int best = 0;
    for(int k = 1; k < 4; ++k)
      if(dot(b[k], dir) > dot(b[best], dir)) best = k;
    return b[best];
  }

  // the faces met by the segment [p, q], ordered along it (by the projection of their centroids)
  std::vector<face_descriptor> faces_on_segment(const V2& p, const V2& q) const
  {
    std::vector<face_descriptor> hits;
    if(p == q) { hits.push_back(locate(p).first); return hits; }
    typedef typename K::Segment_3 Segment_3;
    tree.all_intersected_primitives(Segment_3(point3(p), point3(q)), std::back_inserter(hits));
    // order: the middle of the parameter interval of [p, q] clipped by the triangle (Cyrus-Beck)
    const V2 d = q - p;
    std::vector<std::pair<double, face_descriptor> > keyed;
    for(face_descriptor f : hits)
    {
      std::array<V2, 3> t;
      int k = 0;
      for(halfedge_descriptor h : halfedges_around_face(halfedge(f, tm), tm))
      {
        const Point_3& x = get(vpm, target(h, tm));
        if(k < 3) t[k] = V2(CGAL::to_double(x.x()), CGAL::to_double(x.y()));
        ++k;
      }
      const double orient = cross(t[1] - t[0], t[2] - t[0]) >= 0. ? 1. : -1.;
      double lo = 0., hi = 1.;
      for(int i = 0; i < 3; ++i)
      {
        const V2 a = t[i], b = t[(i + 1) % 3];
        // inside: orient * cross(b - a, x - a) >= 0, with x = p + s d
        const double c0 = orient * cross(b - a, p - a), c1 = orient * cross(b - a, d);
        if(c1 == 0.) { if(c0 < 0.) { lo = 1.; hi = 0.; } continue; }
        const double s0 = -c0 / c1;
        if(c1 > 0.) lo = (std::max)(lo, s0); else hi = (std::min)(hi, s0);
      }
      keyed.push_back(std::make_pair(lo <= hi ? 0.5 * (lo + hi) : 0.5 * (lo + hi), f));
    }
    std::sort(keyed.begin(), keyed.end(), [](const std::pair<double, face_descriptor>& a, const std::pair<double, face_descriptor>& b) { return a.first < b.first; });
    hits.clear();
    for(const auto& k : keyed) hits.push_back(k.second);
    return hits;
  }

  // squared distance from p to the mesh (0 inside the domain)
  double distance_to_domain(const V2& p) const { return std::sqrt(CGAL::to_double(tree.squared_distance(point3(p)))); }

  double distance_to_boundary(const V2& p) const
  {
    double d = std::numeric_limits<double>::infinity();
    for(const Boundary_segment& s : boundary) d = (std::min)(d, point_segment_distance(p, s.a, s.b));
    return d;
  }

  // first boundary segment crossed by [a, b] with parameter t > tmin on [a, b]
  bool first_boundary_hit(const V2& a, const V2& b, double tmin, double& t_hit, std::size_t& seg, double& s_hit) const
  {
    bool found = false;
    t_hit = std::numeric_limits<double>::infinity();
    const double bxmin = (std::min)(a.x, b.x), bxmax = (std::max)(a.x, b.x);
    const double bymin = (std::min)(a.y, b.y), bymax = (std::max)(a.y, b.y);
    for(std::size_t i = 0; i < boundary.size(); ++i)
    {
      const Boundary_segment& s = boundary[i];
      if((std::max)(s.a.x, s.b.x) < bxmin || (std::min)(s.a.x, s.b.x) > bxmax ||
         (std::max)(s.a.y, s.b.y) < bymin || (std::min)(s.a.y, s.b.y) > bymax)
        continue;
      double t, u;
      if(segment_intersection(a, b, s.a, s.b, t, u) && t > tmin && t < t_hit)
      {
        t_hit = t; seg = i; s_hit = u; found = true;
      }
    }
    return found;
  }

private:
  typename boost::property_map<TM, CGAL::dynamic_face_property_t<double> >::const_type face_size_;
};

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_STREAMLINE_H
