// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_TRIANGULATE_DOMAIN_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_TRIANGULATE_DOMAIN_H

#include <CGAL/Cross_field_quad_meshing/Planar_domain.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/parameters.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/intersections.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

namespace internal {

// "(x, y)" with a fixed, short format (messages must be deterministic and one line).
inline std::string format_xy(double x, double y)
{
  char buf[80];
  std::snprintf(buf, sizeof(buf), "(%.9g, %.9g)", x, y);
  return buf;
}

inline std::string format_number(double x)
{
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", x);
  return buf;
}

// A pair of segments that share more than an endpoint: either their interiors cross at one point
// (`overlap == false`), or they are collinear and share a piece of positive length (`overlap == true`).
// `x, y` is the crossing point, or the middle of the shared piece.
struct Segment_conflict
{
  std::size_t first, second;
  bool overlap;
  double x, y;
};

// Classifies the pair of segments (a, b), (c, d). Segments that touch only at an endpoint, or whose
// endpoint lies on the other one (a T-junction), are allowed: the triangulation splits the constraint there.
template <class K>
bool segments_conflict(const typename K::Point_2& a, const typename K::Point_2& b,
                       const typename K::Point_2& c, const typename K::Point_2& d,
                       bool& overlap, double& x, double& y)
{
  typedef typename K::Point_2 Point_2;
  const CGAL::Orientation o1 = CGAL::orientation(a, b, c), o2 = CGAL::orientation(a, b, d);
  if(o1 == CGAL::COLLINEAR && o2 == CGAL::COLLINEAR)
  {
    // four collinear points: compare the two intervals in the lexicographic (x, y) order
    const Point_2& lo1 = CGAL::compare_xy(a, b) == CGAL::SMALLER ? a : b;
    const Point_2& hi1 = CGAL::compare_xy(a, b) == CGAL::SMALLER ? b : a;
    const Point_2& lo2 = CGAL::compare_xy(c, d) == CGAL::SMALLER ? c : d;
    const Point_2& hi2 = CGAL::compare_xy(c, d) == CGAL::SMALLER ? d : c;
    const Point_2& lo = CGAL::compare_xy(lo1, lo2) == CGAL::SMALLER ? lo2 : lo1;
    const Point_2& hi = CGAL::compare_xy(hi1, hi2) == CGAL::SMALLER ? hi1 : hi2;
    if(CGAL::compare_xy(lo, hi) != CGAL::SMALLER)
      return false;
    overlap = true;
    x = 0.5 * (CGAL::to_double(lo.x()) + CGAL::to_double(hi.x()));
    y = 0.5 * (CGAL::to_double(lo.y()) + CGAL::to_double(hi.y()));
    return true;
  }
  if(o1 == CGAL::COLLINEAR || o2 == CGAL::COLLINEAR || o1 == o2)
    return false;
  const CGAL::Orientation o3 = CGAL::orientation(c, d, a), o4 = CGAL::orientation(c, d, b);
  if(o3 == CGAL::COLLINEAR || o4 == CGAL::COLLINEAR || o3 == o4)
    return false;
  // proper crossing: a + t (b - a) with t = ((c - a) x (d - c)) / ((b - a) x (d - c))
  const double ax = CGAL::to_double(a.x()), ay = CGAL::to_double(a.y());
  const double bx = CGAL::to_double(b.x()) - ax, by = CGAL::to_double(b.y()) - ay;
  const double cx = CGAL::to_double(c.x()) - ax, cy = CGAL::to_double(c.y()) - ay;
  const double dx = CGAL::to_double(d.x()) - CGAL::to_double(c.x());
  const double dy = CGAL::to_double(d.y()) - CGAL::to_double(c.y());
  const double t = (cx * dy - cy * dx) / (bx * dy - by * dx);
  overlap = false;
  x = ax + t * bx;
  y = ay + t * by;
  return true;
}

// Finds the conflicting pair of segments with the smallest indices (lexicographically), if any.
// Candidate pairs come from CGAL::box_self_intersection_d on the segments' bounding boxes
// (O(n log^2 n + k) for k candidate pairs).
template <class K>
std::optional<Segment_conflict>
find_segment_conflict(const std::vector<typename K::Point_2>& points,
                      const std::vector<std::array<std::size_t, 2> >& segments)
{
  typedef CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t> Box;
  std::vector<Box> boxes;
  boxes.reserve(segments.size());
  for(std::size_t i = 0; i < segments.size(); ++i)
    boxes.push_back(Box(points[segments[i][0]].bbox() + points[segments[i][1]].bbox(), i));

  std::optional<Segment_conflict> best;
  auto callback = [&](const Box& ba, const Box& bb)
  {
    std::size_t i = ba.info(), j = bb.info();
    if(i > j) std::swap(i, j);
    if(best && (i > best->first || (i == best->first && j >= best->second)))
      return;
    const auto& s = segments[i];
    const auto& t = segments[j];
    bool overlap = false;
    double x = 0, y = 0;
    if(segments_conflict<K>(points[s[0]], points[s[1]], points[t[0]], points[t[1]], overlap, x, y))
      best = Segment_conflict{i, j, overlap, x, y};
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), callback);
  return best;
}

// For each segment, the input points that lie in its interior (T-junctions), sorted from its first to its
// second endpoint. The segments are split at these points before they are subdivided, so that the rounded
// subdivision points never move a segment off a point that lies exactly on it.
template <class K>
std::vector<std::vector<std::size_t> >
points_inside_segments(const std::vector<typename K::Point_2>& points,
                       const std::vector<std::array<std::size_t, 2> >& segments)
{
  // one box type for both sets: info 2i is segment i, info 2j+1 is point j
  typedef CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t> Box;
  std::vector<Box> segment_boxes, point_boxes;
  segment_boxes.reserve(segments.size());
  point_boxes.reserve(points.size());
  for(std::size_t i = 0; i < segments.size(); ++i)
    segment_boxes.push_back(Box(points[segments[i][0]].bbox() + points[segments[i][1]].bbox(), 2 * i));
  for(std::size_t j = 0; j < points.size(); ++j)
    point_boxes.push_back(Box(points[j].bbox(), 2 * j + 1));

  std::vector<std::vector<std::size_t> > inside(segments.size());
  auto callback = [&](const Box& x, const Box& y)
  {
    const std::size_t si = (x.info() % 2 == 0 ? x.info() : y.info()) / 2;
    const std::size_t pj = (x.info() % 2 == 1 ? x.info() : y.info()) / 2;
    const typename K::Point_2 &a = points[segments[si][0]], &b = points[segments[si][1]], &p = points[pj];
    if(CGAL::collinear(a, p, b) && CGAL::collinear_are_strictly_ordered_along_line(a, p, b))
      inside[si].push_back(pj);
  };
  CGAL::box_intersection_d(segment_boxes.begin(), segment_boxes.end(), point_boxes.begin(), point_boxes.end(), callback);
  for(std::size_t i = 0; i < segments.size(); ++i)
  {
    std::vector<std::size_t>& v = inside[i];
    const typename K::Point_2& a = points[segments[i][0]];
    std::sort(v.begin(), v.end(), [&](std::size_t p, std::size_t q)
              { return CGAL::compare_distance_to_point(a, points[p], points[q]) == CGAL::SMALLER ||
                       (points[p] == points[q] && p < q); });
    v.erase(std::unique(v.begin(), v.end(), [&](std::size_t p, std::size_t q) { return points[p] == points[q]; }), v.end());
  }
  return inside;
}

// A point strictly inside a simple polygon: the centroid of the largest triangle of the polygon's own
// constrained triangulation (a triangle inside the polygon has its centroid strictly inside it).
template <class K>
typename K::Point_2 point_strictly_inside(const CGAL::Polygon_2<K>& polygon)
{
  typedef CGAL::Triangulation_vertex_base_2<K> Vb;
  typedef CGAL::Triangulation_face_base_with_info_2<int, K> Fbi;
  typedef CGAL::Constrained_triangulation_face_base_2<K, Fbi> Fb;
  typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
  typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag> CDT;

  CDT cdt;
  cdt.insert_constraint(polygon.vertices_begin(), polygon.vertices_end(), true);
  for(auto f : cdt.all_face_handles()) f->info() = 0;
  // flood fill from the infinite face across unconstrained edges: what it reaches is outside
  std::vector<typename CDT::Face_handle> stack(1, cdt.infinite_face());
  cdt.infinite_face()->info() = 1;
  while(!stack.empty())
  {
    typename CDT::Face_handle f = stack.back();
    stack.pop_back();
    for(int i = 0; i < 3; ++i)
      if(!cdt.is_constrained(std::make_pair(f, i)) && f->neighbor(i)->info() == 0)
      {
        f->neighbor(i)->info() = 1;
        stack.push_back(f->neighbor(i));
      }
  }
  double best_area = -1;
  typename K::Point_2 best = *polygon.vertices_begin();
  for(auto f : cdt.finite_face_handles())
  {
    if(f->info() != 0) continue;
    const double a = CGAL::to_double(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
    if(a > best_area)
    {
      best_area = a;
      best = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    }
  }
  return best;
}

// CGAL's Polygon_2::is_simple(); g++ 12 at -O2/-O3 reports a spurious -Wmaybe-uninitialized inside
// CGAL's sweep (Polygon_2_algorithms_impl.h), silenced here at the call.
template <class K, class Container>
bool is_simple_polygon(const CGAL::Polygon_2<K, Container>& polygon)
{
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  const bool simple = polygon.is_simple();
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  return simple;
}

template <class Point_2>
bool is_finite_point(const Point_2& p)
{
  return std::isfinite(CGAL::to_double(p.x())) && std::isfinite(CGAL::to_double(p.y()));
}

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief what `triangulate_planar_domain()` does with the sharp corners of the domain (named parameter
 * `sharp_corner_truncation`).
 *
 * A quad at a corner of interior angle \f$ \theta \f$ has \f$ \eta \le \theta / 90^\circ \f$ (eq. 19): below about
 * 42 degrees no quad mesh that keeps the tip reaches the paper's floor \f$ \eta_{min} \ge 0.47 \f$. Cutting the tip
 * off by a short segment at distance `depth` from it, perpendicular to the corner's bisector, replaces it by two
 * corners of \f$ 90^\circ + \theta/2 \f$, one quad each: the strip of quads along the corner then has corners of
 * \f$ 90^\circ \pm \theta/2 \f$ (\f$ \eta = 1 - \theta/180^\circ \f$), and the +1/4 singularity that the cross field puts near
 * a sharp tip (the tip and that singularity have the index of the two new corners together) is gone. The domain loses
 * the tip's triangle, whose points are within `depth` of the input boundary: `cfqm mesh` cuts at 0.08 times the quad
 * size, inside the h/10 that boundary fidelity allows.
 */
struct Sharp_corner_truncation
{
  double max_angle = 0.; ///< corners whose interior angle (degrees) is below this are cut; 0: none
  double depth = 0.;     ///< distance from the tip to the cut (capped at 45 % of the tip's shorter edge piece)
  /// if not null, receives one (x, y, interior angle in degrees) per corner cut, in the order of the input points
  std::vector<std::array<double, 3> >* cut = nullptr;
};

namespace internal {

// Cuts off the sharp corners of a constrained triangulation whose faces are marked in or out of the domain
// (Sharp_corner_truncation): a tip is an input point with exactly two constrained edges, to a and b, whose domain
// faces make a wedge of angle below t.max_angle, the other side being out of the domain (domain and not-domain
// change only across constraints, so both kinds of faces around it mean one wedge of each). Its constraints give way
// to a -> p1 -> p2 -> b with p1, p2 on them at the same distance from the tip, and the tip is removed. A tip is kept
// when another vertex lies in the triangle it would lose (an input point, a dangling segment's end) or when its
// neighbour along a constraint was itself cut. Returns whether anything was cut: the caller marks the domain again
// (the lost triangle joins the region outside).
template <class CDT>
bool truncate_sharp_corners(CDT& cdt, const std::vector<typename CDT::Vertex_handle>& input,
                            const Sharp_corner_truncation& t)
{
  typedef typename CDT::Vertex_handle Vertex_handle;
  typedef typename CDT::Face_handle Face_handle;
  typedef typename CDT::Point Point;
  auto xy = [](const Point& p) { return std::array<double, 2>{{CGAL::to_double(p.x()), CGAL::to_double(p.y())}}; };
  struct Tip { Vertex_handle v, a, b; double angle; };
  std::vector<Tip> tips;
  std::set<Vertex_handle> listed; // membership only: the tips come in input order
  for(const Vertex_handle v : input)
  {
    if(!listed.insert(v).second) continue; // a repeated input point
    std::vector<Vertex_handle> ends;
    typename CDT::Edge_circulator ec = cdt.incident_edges(v), edone = ec;
    do
      if(cdt.is_constrained(*ec))
      {
        const Vertex_handle o = ec->first->vertex(CDT::cw(ec->second)) == v ? ec->first->vertex(CDT::ccw(ec->second))
                                                                            : ec->first->vertex(CDT::cw(ec->second));
        ends.push_back(o);
      }
    while(++ec != edone);
    if(ends.size() != 2) continue;
    double inside = 0.;
    bool outside = false;
    typename CDT::Face_circulator fc = cdt.incident_faces(v), fdone = fc;
    do
    {
      const Face_handle f = fc;
      if(cdt.is_infinite(f) || !f->is_in_domain()) { outside = true; continue; }
      const int k = f->index(v);
      const std::array<double, 2> c = xy(v->point()), p = xy(f->vertex(CDT::ccw(k))->point()),
                                  q = xy(f->vertex(CDT::cw(k))->point());
      const double ux = p[0] - c[0], uy = p[1] - c[1], wx = q[0] - c[0], wy = q[1] - c[1];
      inside += std::atan2(std::abs(ux * wy - uy * wx), ux * wx + uy * wy);
    }
    while(++fc != fdone);
    const double degrees = inside * 180. / CGAL_PI;
    if(outside && inside > 0. && degrees < t.max_angle) tips.push_back(Tip{v, ends[0], ends[1], degrees});
  }
  std::vector<Vertex_handle> removed;
  bool changed = false;
  for(const Tip& tip : tips)
  {
    if(std::find(removed.begin(), removed.end(), tip.a) != removed.end() ||
       std::find(removed.begin(), removed.end(), tip.b) != removed.end())
      continue;
    const std::array<double, 2> c = xy(tip.v->point()), a = xy(tip.a->point()), b = xy(tip.b->point());
    const double la = std::hypot(a[0] - c[0], a[1] - c[1]), lb = std::hypot(b[0] - c[0], b[1] - c[1]);
    // at distance s along both edges the cut is t.depth from the tip
    const double s = (std::min)({t.depth / std::cos(0.5 * tip.angle * CGAL_PI / 180.), 0.45 * la, 0.45 * lb});
    const Point p1(c[0] + s * (a[0] - c[0]) / la, c[1] + s * (a[1] - c[1]) / la);
    const Point p2(c[0] + s * (b[0] - c[0]) / lb, c[1] + s * (b[1] - c[1]) / lb);
    // another vertex in the triangle the tip would lose: search the faces that meet it, from the tip's fan outwards
    // (the triangle is small: a few faces, not the whole triangulation)
    const typename CDT::Geom_traits::Triangle_2 lost(tip.v->point(), p1, p2);
    bool blocked = false;
    std::set<Face_handle> seen;
    std::vector<Face_handle> todo;
    typename CDT::Face_circulator fc = cdt.incident_faces(tip.v), fdone = fc;
    do if(!cdt.is_infinite(fc)) { seen.insert(fc); todo.push_back(fc); } while(++fc != fdone);
    while(!todo.empty() && !blocked)
    {
      const Face_handle f = todo.back();
      todo.pop_back();
      for(int i = 0; i < 3; ++i)
      {
        const Vertex_handle w = f->vertex(i);
        if(w != tip.v && !lost.has_on_unbounded_side(w->point())) { blocked = true; break; }
        const Face_handle nb = f->neighbor(i);
        if(cdt.is_infinite(nb) || seen.count(nb)) continue;
        if(CGAL::do_intersect(lost, cdt.triangle(nb))) { seen.insert(nb); todo.push_back(nb); }
      }
    }
    if(blocked) continue;
    Face_handle f;
    int i;
    if(cdt.is_edge(tip.v, tip.a, f, i)) cdt.remove_constrained_edge(f, i);
    if(cdt.is_edge(tip.v, tip.b, f, i)) cdt.remove_constrained_edge(f, i);
    cdt.remove(tip.v);
    removed.push_back(tip.v);
    const Vertex_handle w1 = cdt.insert(p1), w2 = cdt.insert(p2);
    cdt.insert_constraint(tip.a, w1);
    cdt.insert_constraint(w1, w2);
    cdt.insert_constraint(w2, tip.b);
    if(t.cut) t.cut->push_back(std::array<double, 3>{{c[0], c[1], tip.angle}});
    changed = true;
  }
  return changed;
}

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 *
 * \brief triangulates a planar domain given as a planar straight-line graph with a refined constrained
 * Delaunay triangulation (CGAL Mesh_2), and writes the triangles that cover the domain to `out`.
 *
 * <b>Which regions form the domain.</b> The segments cut the plane into regions (connected sets of
 * triangles that are not separated by a segment).
 * - When `domain.hole_seeds` is not empty, Triangle's rule applies: the domain is every bounded region
 *   (every region that is not connected to infinity), minus the regions that contain a hole seed.
 * - When there is no hole seed, the nesting parity decides: a region is inside when one has to cross an odd
 *   number of boundaries to reach it from infinity (a flood fill from the unbounded region that counts
 *   the segments crossed). Nested loops then alternate between boundary and hole, as for `fish.poly`.
 *
 * Segments that have the same region on both sides (dangling segments) and isolated points are kept:
 * they become edges and vertices of the triangulation if they lie in the domain, and disappear otherwise.
 *
 * <b>Mesh.</b> Segments are first split at the input points that lie on them (T-junctions), then into pieces
 * of equal length no longer than the target edge length, so that boundary edges come out close to it. The
 * regions are marked as above, and Mesh_2 (`refine_Delaunay_mesh_2()` with these marks as the domain) refines the
 * triangulation until every triangle's longest edge is at most `target_edge_length`
 * and its smallest angle is at least `minimum_angle` (triangles at input angles smaller than that may
 * keep smaller angles). Every input point stays a vertex of the result.
 *
 * <b>Output.</b> `out` is cleared, then receives one vertex per used triangulation vertex, at
 * `(x, y, 0)`, and the triangles of the domain, oriented counterclockwise (normal +z). It has no
 * isolated vertex. A point where two parts of the domain touch only at that point becomes several
 * vertices (one per fan of triangles), so `out` is always a valid 2-manifold with boundary.
 *
 * \tparam K a CGAL kernel with exact predicates (e.g. `CGAL::Exact_predicates_inexact_constructions_kernel`)
 * \tparam TriangleMesh a model of `MutableFaceGraph` whose internal vertex point map holds 3D points
 * \tparam NamedParameters a sequence of \ref bgl_namedparameters "Named Parameters"
 *
 * \param domain the points, segments (pairs of 0-based indices into `points`) and hole seeds
 * \param out the output triangle mesh
 * \param np an optional sequence of \ref bgl_namedparameters "Named Parameters" among the ones listed below
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{target_edge_length}
 *     \cgalParamDescription{the largest edge length of the triangles}
 *     \cgalParamType{double}
 *     \cgalParamDefault{1/50 of the diagonal of the bounding box of `domain.points`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{minimum_angle}
 *     \cgalParamDescription{the smallest triangle angle wanted, in degrees}
 *     \cgalParamType{double}
 *     \cgalParamDefault{20.7}
 *     \cgalParamExtra{values above 20.7 degrees are clamped to it, the largest bound for which Mesh_2
 *                     guarantees termination (a bound of 0.125 on the squared sine of the smallest angle)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{sharp_corner_truncation}
 *     \cgalParamDescription{which sharp corners of the domain to cut off, and how deep (`Sharp_corner_truncation`):
 *                           an input point with exactly two segments whose domain side is one wedge of angle below
 *                           `max_angle`, with nothing else of the input within the cut-off triangle, is replaced
 *                           by two points on its segments; that input point is then no vertex of the result}
 *     \cgalParamType{`Sharp_corner_truncation`}
 *     \cgalParamDefault{no corner is cut}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \throw Invalid_input (the message is one line and starts with `domain.source` when it is not empty) when
 * - there are fewer than 3 points, or a point or a hole seed has a NaN or infinite coordinate;
 * - a segment uses a point index out of range, or has zero length;
 * - two segments cross at a point interior to both, or overlap along a piece (the message names both
 *   segments by index and the point);
 * - the segments enclose no bounded region (`"unclosed polygon: no bounded region"`), or every bounded
 *   region contains a hole seed (`"empty domain"`);
 * - a hole seed lies in the unbounded region or on a segment (a seed outside every region is an error, not a
 *   warning: it means that a hole was lost);
 * - `target_edge_length` is not positive, not finite, or larger than the diagonal of the bounding box
 *   (`"size larger than the domain's bounding box"`), or `minimum_angle` is not finite.
 */
template <class K, class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void triangulate_planar_domain(const Planar_domain<K>& domain,
                               TriangleMesh& out,
                               const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename K::Point_2 Point_2;

  const std::string& src = domain.source;
  auto fail = [&src](const std::string& message) { throw Invalid_input(internal::located_message(src, 0, message)); };

  // ---- validation of the graph --------------------------------------------------------------
  const std::vector<Point_2>& pts = domain.points;
  if(pts.size() < 3)
    fail("fewer than 3 points (" + std::to_string(pts.size()) + ")");
  for(std::size_t i = 0; i < pts.size(); ++i)
    if(!internal::is_finite_point(pts[i]))
      fail("point " + std::to_string(i) + " has a NaN or infinite coordinate");
  for(std::size_t i = 0; i < domain.hole_seeds.size(); ++i)
    if(!internal::is_finite_point(domain.hole_seeds[i]))
      fail("hole seed " + std::to_string(i) + " has a NaN or infinite coordinate");
  for(std::size_t i = 0; i < domain.segments.size(); ++i)
  {
    const std::array<std::size_t, 2>& s = domain.segments[i];
    for(std::size_t k = 0; k < 2; ++k)
      if(s[k] >= pts.size())
        fail("segment " + std::to_string(i) + " uses point " + std::to_string(s[k]) +
             ", out of range 0.." + std::to_string(pts.size() - 1));
    if(pts[s[0]] == pts[s[1]])
      fail("segment " + std::to_string(i) + " has zero length (both ends at " +
           internal::format_xy(CGAL::to_double(pts[s[0]].x()), CGAL::to_double(pts[s[0]].y())) + ")");
  }
  if(domain.segments.empty())
    fail("unclosed polygon: no bounded region (no segment)");
  if(std::optional<internal::Segment_conflict> c = internal::find_segment_conflict<K>(pts, domain.segments))
    fail("segments " + std::to_string(c->first) + " and " + std::to_string(c->second) +
         (c->overlap ? " overlap around " : " cross at ") + internal::format_xy(c->x, c->y));

  // ---- parameters ---------------------------------------------------------------------------
  CGAL::Bbox_2 bbox = pts[0].bbox();
  for(const Point_2& p : pts) bbox += p.bbox();
  const double diagonal = std::sqrt(CGAL::square(bbox.xmax() - bbox.xmin()) + CGAL::square(bbox.ymax() - bbox.ymin()));
  const double h = choose_parameter(get_parameter(np, internal_np::target_edge_length), diagonal / 50.);
  if(!(h > 0) || !std::isfinite(h))
    fail("target edge length " + internal::format_number(h) + ": size must be positive and finite");
  if(h > diagonal)
    fail("target edge length " + internal::format_number(h) + ": size larger than the domain's bounding box (diagonal " +
         internal::format_number(diagonal) + ")");
  const double min_angle = choose_parameter(get_parameter(np, internal_np::minimum_angle), 20.7);
  if(!std::isfinite(min_angle))
    fail("minimum angle " + internal::format_number(min_angle) + " is not finite");
  // Mesh_2 bounds the squared sine of the smallest angle; 0.125 (20.7 degrees) is the largest bound
  // for which refinement is guaranteed to terminate.
  constexpr double largest_terminating_aspect_bound = 0.125;
  const double s = std::sin(std::max(0., std::min(min_angle, 90.)) * CGAL_PI / 180.);
  const double aspect_bound = std::min(s * s, largest_terminating_aspect_bound);

  // ---- constrained triangulation ------------------------------------------------------------
  // Exact_predicates_tag: the input has no crossing (checked above), but the points that split long
  // segments are rounded and may miss a point lying exactly on the segment; such near-crossings are
  // then resolved by the triangulation instead of throwing.
  typedef CGAL::Triangulation_vertex_base_2<K> Vb;
  typedef CGAL::Triangulation_face_base_with_info_2<int, K> Fbi;
  typedef CGAL::Constrained_triangulation_face_base_2<K, Fbi> Cfb;
  typedef CGAL::Delaunay_mesh_face_base_2<K, Cfb> Fb;
  typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
  typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag> CDT;
  typedef typename CDT::Vertex_handle Vertex_handle;
  typedef typename CDT::Face_handle Face_handle;

  CDT cdt;
  std::vector<Vertex_handle> vh(pts.size());
  for(std::size_t i = 0; i < pts.size(); ++i)
    vh[i] = (i == 0) ? cdt.insert(pts[i]) : cdt.insert(pts[i], vh[i - 1]->face());
  // Each segment, split at the input points that lie on it, becomes a chain of pieces of equal length
  // (ceil(length / h) pieces per part; the small slack avoids an extra piece from rounding).
  const std::vector<std::vector<std::size_t> > on_segment = internal::points_inside_segments<K>(pts, domain.segments);
  for(std::size_t i = 0; i < domain.segments.size(); ++i)
  {
    std::vector<std::size_t> chain(1, domain.segments[i][0]);
    chain.insert(chain.end(), on_segment[i].begin(), on_segment[i].end());
    chain.push_back(domain.segments[i][1]);
    for(std::size_t c = 0; c + 1 < chain.size(); ++c)
    {
      const Point_2& a = pts[chain[c]];
      const Point_2& b = pts[chain[c + 1]];
      const double length = std::sqrt(CGAL::to_double(CGAL::squared_distance(a, b)));
      const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / h - 1e-9)));
      Vertex_handle prev = vh[chain[c]];
      for(std::size_t k = 1; k <= n; ++k)
      {
        Vertex_handle next;
        if(k == n)
          next = vh[chain[c + 1]];
        else
        {
          const double t = double(k) / double(n);
          next = cdt.insert(Point_2((1 - t) * CGAL::to_double(a.x()) + t * CGAL::to_double(b.x()),
                                    (1 - t) * CGAL::to_double(a.y()) + t * CGAL::to_double(b.y())), prev->face());
        }
        if(next != prev)
          cdt.insert_constraint(prev, next);
        prev = next;
      }
    }
  }
  if(cdt.dimension() < 2)
    fail("unclosed polygon: no bounded region (all points are collinear)");

  // ---- domain marking -----------------------------------------------------------------------
  // (a lambda: it runs again after sharp corners are cut)
  auto mark_domain = [&]() {
    // Regions: connected components of faces across unconstrained edges (face info = region id).
    for(Face_handle f : cdt.all_face_handles()) f->info() = -1;
    int n_regions = 0;
    {
      std::vector<Face_handle> stack;
      for(Face_handle f : cdt.all_face_handles())
      {
        if(f->info() >= 0) continue;
        f->info() = n_regions;
        stack.push_back(f);
        while(!stack.empty())
        {
          Face_handle g = stack.back();
          stack.pop_back();
          for(int i = 0; i < 3; ++i)
          {
            Face_handle nb = g->neighbor(i);
            if(nb->info() < 0 && !g->is_constrained(i))
            {
              nb->info() = n_regions;
              stack.push_back(nb);
            }
          }
        }
        ++n_regions;
      }
    }
    const int outer_region = cdt.infinite_face()->info();
    std::vector<char> region_in_domain(n_regions, 0);
    if(!domain.hole_seeds.empty())
    {
      // Triangle's rule: every bounded region, minus the regions of the seeds
      std::fill(region_in_domain.begin(), region_in_domain.end(), 1);
      region_in_domain[outer_region] = 0;
      for(std::size_t i = 0; i < domain.hole_seeds.size(); ++i)
      {
        const Point_2& p = domain.hole_seeds[i];
        typename CDT::Locate_type lt;
        int li;
        Face_handle f = cdt.locate(p, lt, li);
        const std::string where = "hole seed " + std::to_string(i) + " at " +
                                  internal::format_xy(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
        if(lt == CDT::VERTEX || (lt == CDT::EDGE && f->is_constrained(li)))
          fail(where + " lies on a segment or an input point");
        if(cdt.is_infinite(f) || f->info() == outer_region)
          fail(where + " lies outside every region");
        region_in_domain[f->info()] = 0;
      }
    }
    else
    {
      // nesting parity: breadth-first search over regions, one level per boundary crossed
      std::vector<std::vector<int> > adjacent(n_regions);
      for(Face_handle f : cdt.all_face_handles())
        for(int i = 0; i < 3; ++i)
          if(f->is_constrained(i) && f->neighbor(i)->info() != f->info())
            adjacent[f->info()].push_back(f->neighbor(i)->info());
      std::vector<int> level(n_regions, -1);
      std::deque<int> queue(1, outer_region);
      level[outer_region] = 0;
      while(!queue.empty())
      {
        const int r = queue.front();
        queue.pop_front();
        for(int q : adjacent[r])
          if(level[q] < 0)
          {
            level[q] = level[r] + 1;
            queue.push_back(q);
          }
      }
      for(int r = 0; r < n_regions; ++r)
        region_in_domain[r] = (level[r] % 2 == 1) ? 1 : 0;
    }
    bool any_in_domain = false;
    for(Face_handle f : cdt.all_face_handles())
    {
      const bool in = !cdt.is_infinite(f) && region_in_domain[f->info()] != 0;
      f->set_in_domain(in);
      any_in_domain = any_in_domain || in;
    }
    if(!any_in_domain)
    {
      bool bounded_region = false;
      for(Face_handle f : cdt.finite_face_handles())
        bounded_region = bounded_region || f->info() != outer_region;
      if(bounded_region && !domain.hole_seeds.empty())
        fail("empty domain: every bounded region contains a hole seed");
      fail("unclosed polygon: no bounded region");
    }

  };
  mark_domain();

  // ---- sharp corners cut off (Sharp_corner_truncation) ----------------------------------------
  const Sharp_corner_truncation truncation =
    choose_parameter(get_parameter(np, internal_np::sharp_corner_truncation), Sharp_corner_truncation());
  if(truncation.max_angle > 0. && truncation.depth > 0. &&
     internal::truncate_sharp_corners(cdt, vh, truncation))
    mark_domain();

  // ---- refinement (keeps the marks: new faces inherit the mark of the face they split) --------
  CGAL::refine_Delaunay_mesh_2(cdt, CGAL::Delaunay_mesh_size_criteria_2<CDT>(aspect_bound, h), true);

  // ---- output -------------------------------------------------------------------------------
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point_3;

  CGAL::clear(out);
  VPM vpm = get(CGAL::vertex_point, out);
  int n_faces = 0;
  for(Face_handle f : cdt.all_face_handles())
    f->info() = f->is_in_domain() ? n_faces++ : -1;
  std::vector<std::array<vertex_descriptor, 3> > corner(n_faces);

  // One output vertex per fan of domain faces around a triangulation vertex (a vertex where parts of
  // the domain touch has several fans, and gets several output vertices).
  for(Vertex_handle v : cdt.finite_vertex_handles())
  {
    std::vector<std::pair<Face_handle, int> > ring;   // incident faces, counterclockwise, with v's index
    typename CDT::Face_circulator fc = cdt.incident_faces(v), done = fc;
    do { ring.push_back(std::make_pair(Face_handle(fc), fc->index(v))); } while(++fc != done);
    const std::size_t k = ring.size();
    std::size_t start = k;   // a face out of the domain, if any
    for(std::size_t i = 0; i < k; ++i)
      if(ring[i].first->info() < 0) { start = i; break; }
    vertex_descriptor current = GT::null_vertex();
    bool in_fan = false;
    for(std::size_t step = 0; step < k; ++step)
    {
      const std::pair<Face_handle, int>& fi = ring[(start == k ? step : start + step) % k];
      if(fi.first->info() < 0) { in_fan = false; continue; }
      if(!in_fan)
      {
        current = add_vertex(out);
        put(vpm, current, Point_3(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()), 0));
        in_fan = true;
      }
      corner[fi.first->info()][fi.second] = current;
    }
  }
  for(Face_handle f : cdt.finite_face_handles())
  {
    if(f->info() < 0) continue;
    const std::array<vertex_descriptor, 3>& c = corner[f->info()];
    const typename GT::face_descriptor added = CGAL::Euler::add_face(c, out);
    CGAL_assertion(added != GT::null_face());
    (void)added;
  }
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 *
 * \brief triangulates the interior of a polygon with holes (see the `Planar_domain` overload for the mesh).
 *
 * The outer boundary and each hole become closed loops of segments, and each hole gets a seed strictly
 * inside it (the centroid of the largest triangle of the hole's own constrained triangulation). Loops may
 * be oriented either way.
 *
 * \tparam K a CGAL kernel with exact predicates
 * \tparam TriangleMesh a model of `MutableFaceGraph`
 * \tparam NamedParameters a sequence of \ref bgl_namedparameters "Named Parameters"
 *
 * \param polygon the domain
 * \param out the output triangle mesh (cleared first)
 * \param np the named parameters `target_edge_length` and `minimum_angle` of the `Planar_domain` overload
 *
 * \throw Invalid_input (messages start with `"polygon with holes: "`) when the outer boundary or a hole has fewer
 * than 3 vertices, a NaN or infinite coordinate, or is not simple (not closed, or self-intersecting: checked with
 * `Polygon_2::is_simple()`); when a hole crosses the outer boundary or lies outside it; when two holes overlap
 * (their boundaries cross or share a piece, or one lies inside the other; the message names the holes by their
 * 0-based index); and in the cases of the `Planar_domain` overload (sizes).
 */
template <class K, class Container, class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void triangulate_planar_domain(const CGAL::Polygon_with_holes_2<K, Container>& polygon,
                               TriangleMesh& out,
                               const NamedParameters& np = parameters::default_values())
{
  typedef CGAL::Polygon_2<K, Container> Polygon_2;
  const std::string src = "polygon with holes";
  auto fail = [&src](const std::string& message) { throw Invalid_input(internal::located_message(src, 0, message)); };

  std::vector<const Polygon_2*> loops(1, &polygon.outer_boundary());
  for(auto it = polygon.holes_begin(); it != polygon.holes_end(); ++it)
    loops.push_back(&*it);
  auto loop_name = [](std::size_t i) { return i == 0 ? std::string("outer boundary") : "hole " + std::to_string(i - 1); };

  Planar_domain<K> domain;
  domain.source = src;
  std::vector<std::size_t> loop_of_segment;
  for(std::size_t l = 0; l < loops.size(); ++l)
  {
    const Polygon_2& p = *loops[l];
    if(p.size() < 3)
      fail(loop_name(l) + " has fewer than 3 vertices");
    for(auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
      if(!internal::is_finite_point(*v))
        fail(loop_name(l) + " has a NaN or infinite coordinate");
    if(!internal::is_simple_polygon(p))
      fail(loop_name(l) + " is not a simple polygon (it repeats a vertex or intersects itself)");
    const std::size_t first = domain.points.size();
    domain.points.insert(domain.points.end(), p.vertices_begin(), p.vertices_end());
    for(std::size_t i = 0; i < p.size(); ++i)
    {
      domain.segments.push_back({{first + i, first + (i + 1) % p.size()}});
      loop_of_segment.push_back(l);
    }
  }
  if(std::optional<internal::Segment_conflict> c = internal::find_segment_conflict<K>(domain.points, domain.segments))
  {
    const std::size_t a = loop_of_segment[c->first], b = loop_of_segment[c->second];
    const std::string where = internal::format_xy(c->x, c->y);
    if(a == 0)
      fail(loop_name(b) + " crosses the outer boundary at " + where);
    fail("holes " + std::to_string(a - 1) + " and " + std::to_string(b - 1) + " overlap (their boundaries " +
         (c->overlap ? "share a piece around " : "cross at ") + where + ")");
  }
  // No two loops cross now, so one vertex that is not on the other loop tells whether a loop lies inside it.
  auto inside = [](const Polygon_2& a, const Polygon_2& b) -> CGAL::Bounded_side   // where a lies w.r.t. b
  {
    for(auto v = a.vertices_begin(); v != a.vertices_end(); ++v)
    {
      const CGAL::Bounded_side side = b.bounded_side(*v);
      if(side != CGAL::ON_BOUNDARY) return side;
    }
    return CGAL::ON_BOUNDARY;
  };
  for(std::size_t l = 1; l < loops.size(); ++l)
    if(inside(*loops[l], *loops[0]) != CGAL::ON_BOUNDED_SIDE)
      fail(loop_name(l) + " lies outside the outer boundary");
  for(std::size_t a = 1; a < loops.size(); ++a)
    for(std::size_t b = 1; b < loops.size(); ++b)
      if(a != b && inside(*loops[b], *loops[a]) != CGAL::ON_UNBOUNDED_SIDE)
        fail("holes " + std::to_string(std::min(a, b) - 1) + " and " + std::to_string(std::max(a, b) - 1) +
             " overlap (hole " + std::to_string(b - 1) + " lies inside hole " + std::to_string(a - 1) + ")");
  for(std::size_t l = 1; l < loops.size(); ++l)
    domain.hole_seeds.push_back(internal::point_strictly_inside(*loops[l]));

  triangulate_planar_domain(domain, out, np);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 *
 * \brief triangulates the region bounded by closed polylines (see the `Planar_domain` overload for the mesh).
 *
 * Each polyline is a closed loop (the last point may repeat the first one). Nesting is decided by
 * containment: a loop inside an even number of other loops is an outer boundary, inside an odd number a
 * hole; this is the nesting-parity rule of the `Planar_domain` overload, so islands inside holes are kept.
 *
 * \tparam Point_2 the point type of a CGAL kernel with exact predicates
 * \tparam TriangleMesh a model of `MutableFaceGraph`
 * \tparam NamedParameters a sequence of \ref bgl_namedparameters "Named Parameters"
 *
 * \param polylines the loops
 * \param out the output triangle mesh (cleared first)
 * \param np the named parameters `target_edge_length` and `minimum_angle` of the `Planar_domain` overload
 *
 * \throw Invalid_input (messages start with `"polylines: "`) when there is no loop, a loop has fewer than 3
 * distinct points or a NaN or infinite coordinate or is not simple, two loops cross or overlap (the message
 * names both by their 0-based index), and in the cases of the `Planar_domain` overload (sizes).
 */
template <class Point_2, class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void triangulate_planar_domain(const std::vector<std::vector<Point_2> >& polylines,
                               TriangleMesh& out,
                               const NamedParameters& np = parameters::default_values())
{
  typedef typename CGAL::Kernel_traits<Point_2>::Kernel K;
  const std::string src = "polylines";
  auto fail = [&src](const std::string& message) { throw Invalid_input(internal::located_message(src, 0, message)); };
  if(polylines.empty())
    fail("no polyline");

  Planar_domain<K> domain;
  domain.source = src;
  std::vector<std::size_t> loop_of_segment;
  for(std::size_t l = 0; l < polylines.size(); ++l)
  {
    std::vector<Point_2> loop = polylines[l];
    if(loop.size() > 1 && loop.front() == loop.back())
      loop.pop_back();
    const std::string name = "polyline " + std::to_string(l);
    if(loop.size() < 3)
      fail(name + " has fewer than 3 distinct points");
    for(const Point_2& p : loop)
      if(!internal::is_finite_point(p))
        fail(name + " has a NaN or infinite coordinate");
    if(!internal::is_simple_polygon(CGAL::Polygon_2<K>(loop.begin(), loop.end())))
      fail(name + " is not a simple closed polyline (it repeats a point or intersects itself)");
    const std::size_t first = domain.points.size();
    domain.points.insert(domain.points.end(), loop.begin(), loop.end());
    for(std::size_t i = 0; i < loop.size(); ++i)
    {
      domain.segments.push_back({{first + i, first + (i + 1) % loop.size()}});
      loop_of_segment.push_back(l);
    }
  }
  if(std::optional<internal::Segment_conflict> c = internal::find_segment_conflict<K>(domain.points, domain.segments))
    fail("polylines " + std::to_string(loop_of_segment[c->first]) + " and " + std::to_string(loop_of_segment[c->second]) +
         " overlap (they " + (c->overlap ? "share a piece around " : "cross at ") + internal::format_xy(c->x, c->y) + ")");

  triangulate_planar_domain(domain, out, np);
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_TRIANGULATE_DOMAIN_H
