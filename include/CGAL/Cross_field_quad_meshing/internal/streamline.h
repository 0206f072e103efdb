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
// location by walking from the last located face (an AABB tree, built on first need, when the walk leaves the
// mesh), branch evaluation, boundary segments (bucketed in a grid) and segment intersections.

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

// The zeros of g(phi) = wrap_{pi/2}(theta(phi) - phi) on a circle around a singularity of index k/4, with
// `expected` = 4 - k (equations 11-12): the start directions of its separatrices, planar and on surfaces. For
// k/4 < 1 g decreases by (4 - k) pi/2 along the circle and the separatrices are its downward zeros. The
// Crouzeix-Raviart field jumps slightly across edges, which can add a spurious pair of zeros next to a true one:
// only the zeros of the expected slope are kept, and those closer than a quarter of the ideal spacing are merged.
// g is sampled at 720 angles (returned in `samples` when given, for a fit of the ideal singularity), each sign
// change refined by 40 bisections.
template <class AngleFunction>
std::vector<double> radial_zeros(const AngleFunction& g, int expected, std::vector<double>* samples = nullptr)
{
  const int M = 720;
  std::vector<double> gv(M + 1);
  for(int j = 0; j <= M; ++j) gv[j] = g(2. * CGAL_PI * j / M);
  const int want = expected > 0 ? -1 : 1;
  std::vector<double> raw;
  for(int j = 0; j < M; ++j)
  {
    double a = 2. * CGAL_PI * j / M, b = 2. * CGAL_PI * (j + 1) / M;
    double ga = gv[j], gb = gv[j + 1];
    if(!((ga <= 0. && gb > 0.) || (ga >= 0. && gb < 0.))) continue;
    if(std::abs(ga - gb) > CGAL_PI / 4.) continue; // a wrap jump, not a zero
    if((gb > ga ? 1 : -1) != want) continue;
    for(int it = 0; it < 40; ++it)
    {
      const double m = 0.5 * (a + b), gm = g(m);
      if((gm < 0.) == (ga < 0.)) { a = m; ga = gm; } else { b = m; }
    }
    raw.push_back(0.5 * (a + b));
  }
  // clusters of zeros closer than the gap (the last one may wrap around to the first) become their midpoint
  const double gap = 0.25 * 2. * CGAL_PI / (std::max)(1, std::abs(expected));
  std::vector<std::vector<double> > clusters;
  for(double z : raw)
  {
    if(!clusters.empty() && z - clusters.back().back() < gap) clusters.back().push_back(z);
    else clusters.push_back(std::vector<double>(1, z));
  }
  if(clusters.size() > 1 && clusters.front().front() + 2. * CGAL_PI - clusters.back().back() < gap)
  {
    for(double z : clusters.front()) clusters.back().push_back(z + 2. * CGAL_PI);
    clusters.erase(clusters.begin());
  }
  std::vector<double> zeros;
  for(const auto& cl : clusters)
  {
    double z = 0.5 * (cl.front() + cl.back());
    if(z >= 2. * CGAL_PI) z -= 2. * CGAL_PI;
    zeros.push_back(z);
  }
  if(samples) samples->swap(gv);
  return zeros;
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
    build_boundary_grid(xmin, ymin, xmax, ymax);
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

  // the AABB tree of the faces, built on first need (only points outside the mesh, or walks that leave it, use it)
  const Tree& tree() const
  {
    if(!tree_built_)
    {
      CGAL::Polygon_mesh_processing::build_AABB_tree(tm, tree_, CGAL::parameters::vertex_point_map(vpm));
      tree_.accelerate_distance_queries();
      tree_built_ = true;
    }
    return tree_;
  }

  // the 2D corners of f in the order of the barycentric coordinates of PMP::locate(): source(halfedge(f)),
  // target(halfedge(f)), target(next(halfedge(f)))
  std::array<V2, 3> corners_of(face_descriptor f, std::array<halfedge_descriptor, 3>* hs = nullptr) const
  {
    const halfedge_descriptor h0 = halfedge(f, tm), h1 = next(h0, tm), h2 = next(h1, tm);
    if(hs) *hs = { h0, h1, h2 }; // h_k goes from corner k to corner k+1
    auto at = [&](vertex_descriptor v) { const Point_3& q = get(vpm, v); return V2(CGAL::to_double(q.x()), CGAL::to_double(q.y())); };
    return { at(source(h0, tm)), at(target(h0, tm)), at(target(h1, tm)) };
  }

  // Walks from the face `start` towards p, crossing the edge whose line separates the current face from p
  // (the one p is farthest outside of). Returns false if it meets the border or does not settle (then the caller
  // falls back on the AABB tree). Streamline steps are shorter than an edge, so a walk is one or two faces.
  bool walk_to(face_descriptor start, const V2& p, face_descriptor& f, std::array<double, 3>& w) const
  {
    f = start;
    for(int it = 0; it < 64; ++it)
    {
      std::array<halfedge_descriptor, 3> hs;
      const std::array<V2, 3> c = corners_of(f, &hs);
      const double area = cross(c[1] - c[0], c[2] - c[0]);
      if(!(area > 0.)) return false;
      // barycentric coordinates: w_k is the signed area opposite corner k
      w = { cross(c[2] - c[1], p - c[1]) / area, cross(c[0] - c[2], p - c[2]) / area, cross(c[1] - c[0], p - c[0]) / area };
      int worst = -1;
      double wmin = -1e-12;
      for(int k = 0; k < 3; ++k) if(w[k] < wmin) { wmin = w[k]; worst = k; }
      if(worst < 0)
      {
        double s = 0.;
        for(double& x : w) { if(!(x > 0.)) x = 0.; s += x; }
        for(double& x : w) x /= s;
        return true;
      }
      // the edge opposite corner k is h_{k+1}
      const halfedge_descriptor out = opposite(hs[(worst + 1) % 3], tm);
      if(is_border(out, tm)) return false;
      f = face(out, tm);
    }
    return false;
  }

  std::pair<face_descriptor, std::array<double, 3> > locate(const V2& p) const
  {
    if(hint_ != GT::null_face())
    {
      face_descriptor f;
      std::array<double, 3> w;
      if(walk_to(hint_, p, f, w)) { hint_ = f; return std::make_pair(f, w); }
    }
    auto loc = CGAL::Polygon_mesh_processing::locate_with_AABB_tree(point3(p), tree(), tm, CGAL::parameters::vertex_point_map(vpm));
    std::array<double, 3> w = { CGAL::to_double(loc.second[0]), CGAL::to_double(loc.second[1]), CGAL::to_double(loc.second[2]) };
    double s = 0.;
    for(double& x : w) { if(!(x > 0.)) x = 0.; s += x; }
    if(s > 0.) for(double& x : w) x /= s;
    else w = { 1. / 3., 1. / 3., 1. / 3. };
    hint_ = loc.first;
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
    if(walk_segment(p, q, hits)) return hits;
    hits.clear();
    typedef typename K::Segment_3 Segment_3;
    tree().all_intersected_primitives(Segment_3(point3(p), point3(q)), std::back_inserter(hits));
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

  // The faces crossed by [p, q], in order, by walking from the face of p across the edges the segment leaves each
  // face through. False when p or q is outside the mesh, the walk meets the border, or the segment runs through a
  // vertex (the caller then uses the AABB tree).
  bool walk_segment(const V2& p, const V2& q, std::vector<face_descriptor>& hits) const
  {
    const auto lp = locate(p);
    face_descriptor fq;
    std::array<double, 3> wq;
    if(!walk_to(lp.first, q, fq, wq)) return false;
    face_descriptor f = lp.first;
    hits.push_back(f);
    const V2 d = q - p;
    for(int it = 0; it < 100000 && f != fq; ++it)
    {
      std::array<halfedge_descriptor, 3> hs;
      const std::array<V2, 3> c = corners_of(f, &hs);
      // the edge (c_k, c_k+1) that [p, q] leaves f through: q strictly on its outer side, crossing inside the edge
      int exit = -1;
      for(int k = 0; k < 3; ++k)
      {
        const V2 a = c[k], b = c[(k + 1) % 3];
        if(!(cross(b - a, q - a) < 0.)) continue;
        const double den = cross(d, b - a);
        if(den == 0.) continue;
        const double u = cross(a - p, d) / den; // position along the edge
        if(u > 1e-12 && u < 1. - 1e-12) { exit = k; break; }
      }
      if(exit < 0) return false;
      const halfedge_descriptor out = opposite(hs[exit], tm);
      if(is_border(out, tm)) return false;
      f = face(out, tm);
      hits.push_back(f);
    }
    return f == fq;
  }

  // distance from p to the mesh (0 inside the domain)
  double distance_to_domain(const V2& p) const
  {
    if(hint_ != GT::null_face())
    {
      face_descriptor f;
      std::array<double, 3> w;
      if(walk_to(hint_, p, f, w) && w[0] > 0. && w[1] > 0. && w[2] > 0.) return 0.;
    }
    return std::sqrt(CGAL::to_double(tree().squared_distance(point3(p))));
  }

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
    // the boundary segments of the grid cells the box of [a, b] overlaps (all of them for a long segment)
    candidates_.clear();
    const long i0 = cell_x(bxmin), i1 = cell_x(bxmax), j0 = cell_y(bymin), j1 = cell_y(bymax);
    if((i1 - i0 + 1) * (j1 - j0 + 1) > 64)
      for(std::size_t i = 0; i < boundary.size(); ++i) candidates_.push_back(i);
    else
    {
      for(long j = j0; j <= j1; ++j)
        for(long i = i0; i <= i1; ++i)
          for(std::size_t k : grid_[std::size_t(j * grid_nx_ + i)]) candidates_.push_back(k);
      std::sort(candidates_.begin(), candidates_.end());
      candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
    }
    for(std::size_t i : candidates_)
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
  // a uniform grid over the bounding box with the boundary segments of each cell (cells of about 2 mean edge
  // lengths, at most ~ 4 boundary.size() cells): a step looks at the few segments near it, not at all of them
  void build_boundary_grid(double xmin, double ymin, double xmax, double ymax)
  {
    const double cell = (std::max)({ 2. * mean_edge_length, std::sqrt((xmax - xmin) * (ymax - ymin) / (4. * double(boundary.size()) + 1.)),
                                     1e-12 * (std::max)(1., diagonal) });
    gx0_ = xmin; gy0_ = ymin; gcell_ = cell;
    grid_nx_ = (std::max)(1L, long(std::ceil((xmax - xmin) / cell)) + 1);
    grid_ny_ = (std::max)(1L, long(std::ceil((ymax - ymin) / cell)) + 1);
    grid_.assign(std::size_t(grid_nx_ * grid_ny_), std::vector<std::size_t>());
    for(std::size_t k = 0; k < boundary.size(); ++k)
    {
      const Boundary_segment& s = boundary[k];
      for(long j = cell_y((std::min)(s.a.y, s.b.y)); j <= cell_y((std::max)(s.a.y, s.b.y)); ++j)
        for(long i = cell_x((std::min)(s.a.x, s.b.x)); i <= cell_x((std::max)(s.a.x, s.b.x)); ++i)
          grid_[std::size_t(j * grid_nx_ + i)].push_back(k);
    }
  }
  long cell_x(double x) const { return (std::min)(grid_nx_ - 1, (std::max)(0L, long(std::floor((x - gx0_) / gcell_)))); }
  long cell_y(double y) const { return (std::min)(grid_ny_ - 1, (std::max)(0L, long(std::floor((y - gy0_) / gcell_)))); }

  mutable Tree tree_;
  mutable bool tree_built_ = false;
  mutable face_descriptor hint_ = GT::null_face(); // the last located face, where the next walk starts
  double gx0_ = 0., gy0_ = 0., gcell_ = 1.;
  long grid_nx_ = 1, grid_ny_ = 1;
  std::vector<std::vector<std::size_t> > grid_;
  mutable std::vector<std::size_t> candidates_;
  typename boost::property_map<TM, CGAL::dynamic_face_property_t<double> >::const_type face_size_;
};

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_STREAMLINE_H
