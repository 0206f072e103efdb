// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_SEPARATRICES_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_SEPARATRICES_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/internal/streamline.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief how a separatrix starts or ends.
 */
enum class Separatrix_end_kind
{
  SINGULARITY,  ///< at a singularity (`index` into the singularity vector); an end is exactly at its node (`Separatrix_set::singularity_node`: its position, or the boundary point of a boundary node)
  CORNER,       ///< at a domain corner (`index` into the corner vector), exactly at its position
  BOUNDARY,     ///< on the boundary, exactly on the boundary edge it crosses (`index`: the boundary loop)
  T_JUNCTION,   ///< on another separatrix (`index`: its id): the cut of a limit cycle
  LENGTH_BOUND  ///< the length bound was reached (a limit cycle that could not be cut; such a separatrix is `removed`)
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief a traced separatrix: a polyline in the plane of the domain.
 */
template <class TriangleMesh>
struct Separatrix
{
  typedef typename boost::property_traits<typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type Point_3;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;

  std::size_t id = 0;                    ///< position in `Separatrix_set::separatrices`
  std::vector<Point_3> points;           ///< the polyline, from the start to the end
  std::vector<face_descriptor> faces;    ///< `faces[i]` is a face of the input mesh that contains `points[i]`
  std::vector<face_descriptor> crossed_faces; ///< every face of the input mesh the polyline meets, in order along it (no immediate repeats)
  Separatrix_end_kind start_kind = Separatrix_end_kind::SINGULARITY; ///< `SINGULARITY` or `CORNER`; for a `cut`, `BOUNDARY` or `T_JUNCTION`
  std::size_t start_index = 0;           ///< singularity or corner index
  Separatrix_end_kind end_kind = Separatrix_end_kind::BOUNDARY;
  std::size_t end_index = 0;             ///< singularity, corner, boundary loop or separatrix id, see `Separatrix_end_kind`
  double length = 0.;                    ///< length of the polyline
  bool limit_cycle = false;              ///< reached the length bound while tracing (then cut at a T-junction, or `removed`)
  bool redundant = false;                ///< removed by the cleaning (Algorithm 1): another separatrix has the same ends and crossings
  bool removed = false;                  ///< removed for another reason (an uncuttable limit cycle, or a triangular-block repair)
  /// not a separatrix but a field line added by the cut rule of `build_block_decomposition()`, so that
  /// a block that is not a disk (an annulus, a piece of torus) becomes disks (its ends are T-junctions or on the boundary)
  bool cut = false;
  std::vector<std::size_t> crossed;      ///< ids of the separatrices it crosses (computed for the cleaning)
  /// surfaces only (empty on planar meshes): barycentric coordinates of `points[i]` in `faces[i]`, ordered like
  /// `PMP::locate()`; a point where the polyline crosses an edge has the coordinate of the opposite corner exactly 0
  std::vector<std::array<double, 3> > barycentric;
  /// surfaces only: the segment from `points[i]` to `points[i+1]` is a straight segment of face `segment_faces[i]`
  /// (so the polyline lies on the surface)
  std::vector<face_descriptor> segment_faces;
  bool kept() const { return !redundant && !removed; } ///< part of the decomposition
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief the separatrices of a cross field, as returned by `trace_separatrices()`.
 */
template <class TriangleMesh>
struct Separatrix_set
{
  std::vector<Separatrix<TriangleMesh> > separatrices; ///< every traced separatrix, kept or not
  std::size_t traced = 0;             ///< number of traced separatrices
  std::size_t kept = 0;               ///< number of separatrices with `kept()`
  std::size_t redundant_removed = 0;  ///< removed by the cleaning
  std::size_t limit_cycles = 0;       ///< separatrices that reached the length bound
  std::size_t limit_cycles_cut = 0;   ///< ... and were cut at their first crossing with a separatrix (T-junction)
  std::size_t limit_cycles_removed = 0; ///< ... and were removed (no crossing to cut at)
  std::size_t start_anomalies = 0;    ///< singularities whose number of radial branches is not 4 - k
  std::size_t starts_on_tile = 0;     ///< singularities whose start directions were found on their tile contour, not the circle
  std::size_t connections_blended = 0; ///< connections traced from both ends kept as the blend of the two (see `trace_separatrices()`)
  std::size_t captures_refused = 0;    ///< captures into a slot another separatrix holds, refused (the tracing went on)
  std::size_t missed_copies_dropped = 0; ///< planar: free copies of a connection that missed its other end, dropped (see `trace_separatrices()`)
  std::vector<double> patch_radius;   ///< critical patch radius used for each singularity
  /// per singularity: 1 if it is strictly inside the domain and separatrices start from it (it must be a corner of
  /// 4 - k blocks and is an interior irregular vertex of the quad mesh), 0 if it is on the boundary or merged with a corner
  std::vector<char> singularity_interior;
  std::vector<int> singularity_corner; ///< per singularity: the domain corner it was merged with, or -1
  /// planar domains: pairs (i, j) of singularities of index +1/4 (i) and -1/4 (j), one of them on the boundary,
  /// whose critical patches overlap: a dipole of the discrete field, cancelled (neither starts nor captures
  /// separatrices, neither is `singularity_interior` nor a node; see `trace_separatrices()`)
  std::vector<std::pair<std::size_t, std::size_t> > cancelled_pairs;
  std::vector<int> corner_valence;     ///< per corner: the number of blocks meeting there (ideal valence minus the merged singularities' indices)
  /// planar domains, per singularity: the number of blocks meeting at it when it was made a boundary node (a negative
  /// index next to a smooth part of the boundary, moved onto it, see `trace_separatrices()`), 0 otherwise. Such a
  /// singularity is not `singularity_interior`: its quad-mesh vertex is an irregular boundary vertex
  std::vector<int> singularity_boundary_blocks;
  /// planar domains, per singularity: where its node is, its position or, for a boundary node, the boundary point it was moved to
  std::vector<typename Separatrix<TriangleMesh>::Point_3> singularity_node;
  /// planar domains, per singularity: the sharp corner (ideal valence 1) it was moved away from as a tip node (a
  /// +1/4 singularity at the corner, which cannot take it, see `trace_separatrices()`), or -1
  std::vector<int> singularity_tip_corner;
  std::vector<std::string> warnings;  ///< human-readable notes on anomalies
  double step = 0.;                   ///< tracing step used (0: relative to the local edge length)
  double length_bound = 0.;           ///< length bound used
  /// continues tracing a separatrix that ends at a singularity past that singularity (to its next stop); returns
  /// false (and leaves it unchanged) if it cannot. Set by `trace_separatrices()`; it refers to the mesh, which
  /// must outlive it. Used by the triangular-block repair of `build_block_decomposition()`.
  std::function<bool(Separatrix<TriangleMesh>&)> continue_tracing;
  /// surfaces: traces a field line from the point `(f, w)` (barycentric coordinates in face `f`) along the cross branch
  /// closest to the 3D direction `dir`, until the boundary or a transversal crossing with one of `obstacles` or with
  /// itself (then `hit` is the obstacle's position in `obstacles`, or -2 for itself, and `hit_segment` the segment of
  /// that polyline the end point lies in); with `interior` it must instead close up near its start. Fills `cut`'s
  /// geometry and end; returns false if there is no such line. Set by `trace_separatrices()` on surfaces; used by the
  /// cut rule of `build_block_decomposition()`.
  std::function<bool(typename Separatrix<TriangleMesh>::face_descriptor f, const std::array<double, 3>& w, const std::array<double, 3>& dir,
                     bool interior, const std::vector<const Separatrix<TriangleMesh>*>& obstacles, Separatrix<TriangleMesh>& cut,
                     long& hit, std::size_t& hit_segment)> trace_cut;
  /// planar domains: traces a field line from the point `(x, y)` on the boundary of a block (the domain boundary or
  /// a separatrix) along the cross branch closest to the direction `(dx, dy)`, until the domain boundary. Fills `cut`'s
  /// geometry and end; returns false if the line ends anywhere else (a singularity's patch, the length bound). Set by
  /// `trace_separatrices()` on planar domains; used by the cut rule of `build_block_decomposition()`.
  std::function<bool(double x, double y, double dx, double dy, Separatrix<TriangleMesh>& cut)> trace_planar_cut;

  /// counts `kept`
  void update_counts()
  {
    kept = 0; redundant_removed = 0;
    for(const auto& s : separatrices) { if(s.kept()) ++kept; if(s.redundant) ++redundant_removed; }
  }
};

namespace internal {

struct Box2
{
  double xmin, xmax, ymin, ymax;
  bool overlaps(const Box2& o) const { return !(o.xmin > xmax || o.xmax < xmin || o.ymin > ymax || o.ymax < ymin); }
};
inline Box2 box_of(const std::vector<V2>& p)
{
  Box2 b = { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for(const V2& q : p) { b.xmin = (std::min)(b.xmin, q.x); b.xmax = (std::max)(b.xmax, q.x);
                         b.ymin = (std::min)(b.ymin, q.y); b.ymax = (std::max)(b.ymax, q.y); }
  return b;
}
// the bounding box of segment [p, q] (no container: polylines_cross() asks it for every pair of segments)
inline Box2 segment_box(const V2& p, const V2& q)
{
  return { (std::min)(p.x, q.x), (std::max)(p.x, q.x), (std::min)(p.y, q.y), (std::max)(p.y, q.y) };
}

// true if polylines a and b cross at a point that is not an end point of both
inline bool polylines_cross(const std::vector<V2>& a, const std::vector<V2>& b, double tol)
{
  if(a.size() < 2 || b.size() < 2) return false;
  if(!box_of(a).overlaps(box_of(b))) return false;
  const V2 ends[4] = { a.front(), a.back(), b.front(), b.back() };
  for(std::size_t i = 0; i + 1 < a.size(); ++i)
  {
    const Box2 sa = segment_box(a[i], a[i + 1]);
    for(std::size_t j = 0; j + 1 < b.size(); ++j)
    {
      const Box2 sb = segment_box(b[j], b[j + 1]);
      if(!sa.overlaps(sb)) continue;
      double t, s;
      if(!segment_intersection(a[i], a[i + 1], b[j], b[j + 1], t, s)) continue;
      const V2 x = a[i] + (a[i + 1] - a[i]) * t;
      bool at_end = false;
      for(const V2& e : ends) if(norm(x - e) < tol) at_end = true;
      if(!at_end) return true;
    }
  }
  return false;
}

// distance from p to the polyline q
inline double point_polyline_distance(const V2& p, const std::vector<V2>& q)
{
  double d = std::numeric_limits<double>::infinity();
  if(q.size() == 1) return norm(p - q[0]);
  for(std::size_t i = 0; i + 1 < q.size(); ++i) d = (std::min)(d, point_segment_distance(p, q[i], q[i + 1]));
  return d;
}

// symmetric Hausdorff distance between two polylines, measured at their vertices
inline double hausdorff(const std::vector<V2>& a, const std::vector<V2>& b)
{
  double d = 0.;
  for(const V2& p : a) d = (std::max)(d, point_polyline_distance(p, b));
  for(const V2& p : b) d = (std::max)(d, point_polyline_distance(p, a));
  return d;
}

// A traced polyline before conversion.
struct Trace
{
  std::vector<V2> pts;
  std::vector<std::size_t> face_ids; // unused placeholder for symmetry
  Separatrix_end_kind start_kind = Separatrix_end_kind::SINGULARITY, end_kind = Separatrix_end_kind::LENGTH_BOUND;
  std::size_t start_index = 0, end_index = 0;
  int start_zero = -1, end_zero = -1; // the start direction (slot) of the start / end singularity it leaves / arrives along
  // a capture by a singularity: the number of points before it, and the point and direction to resume from
  std::size_t resume_points = 0;
  V2 resume_P, resume_dir;
};

// what the tracer needs besides the mesh and the field
struct Tracing_data
{
  double fixed_step = 0., length_bound = 0.;
  std::vector<V2> spos, cpos;
  std::vector<double> capture;
  std::vector<char> active;
  std::vector<int> merged_corner; // per singularity: the corner it is merged with, or -1
  // per corner: the directions of the separatrices that start from it (none for a corner of valence 1); empty: no
  // record, every corner accepts every end
  std::vector<std::vector<V2> > corner_dirs;
  std::vector<double> corner_tolerance; // per corner: the largest angle (radians) between an arrival and a start direction
  std::vector<double> corner_start, corner_alpha; // per corner: direction angle of the edge the interior sector starts from (ccw), its angle (0: unknown)
  // per singularity: the directions its separatrices leave along when it is a boundary node (empty otherwise), from
  // its own position `wall_origin`, and the largest angle between an arrival and one of them; `spos` is then the
  // boundary point
  std::vector<std::vector<V2> > wall_dirs;
  std::vector<V2> wall_origin;
  std::vector<double> wall_tolerance;
  std::vector<double> corner_capture; // per corner with start directions: radius of its capture patch (empty: none)
  // per corner: the point its start directions are seen from, the corner itself or the merged singularity whose
  // separatrices the corner's are (see trace_separatrices()); empty: the corners
  std::vector<V2> corner_origin;
  V2 corner_seen_from(std::size_t c) const { return c < corner_origin.size() ? corner_origin[c] : cpos[c]; }
  // per singularity: its start directions (slots; empty for one that starts nothing), and, during the slot
  // resolution of trace_separatrices(), the slots no capture may arrive along (empty: all open)
  std::vector<std::vector<V2> > slot_dirs;
  std::vector<std::vector<char> > slot_closed;
  // the slot of singularity k that the point P lies along (the start direction closest to P - spos[k]), or -1
  int slot_of(std::size_t k, const V2& P) const
  {
    if(k >= slot_dirs.size() || slot_dirs[k].empty() || !(norm(P - spos[k]) > 0.)) return -1;
    const V2 r = unit(P - spos[k]);
    int best = -1; double bd = -2.;
    for(std::size_t j = 0; j < slot_dirs[k].size(); ++j)
      if(dot(r, slot_dirs[k][j]) > bd) { bd = dot(r, slot_dirs[k][j]); best = int(j); }
    return best;
  }
  bool slot_open(std::size_t k, int j) const
  { return slot_closed.empty() || j < 0 || k >= slot_closed.size() || std::size_t(j) >= slot_closed[k].size() || !slot_closed[k][std::size_t(j)]; }
};

// the unit vector u is within `tol` radians of the unit vector d
inline bool within_angle(const V2& u, const V2& d, double tol)
{ return std::acos((std::max)(-1., (std::min)(1., dot(u, d)))) < tol; }

// P comes to the node X along one of the directions `dirs` its own curves leave along (within `tol` radians)
inline bool along_start_direction(const V2& X, const std::vector<V2>& dirs, double tol, const V2& P)
{
  const V2 r = P - X;
  if(!(norm(r) > 0.)) return false;
  for(const V2& d : dirs)
    if(within_angle(unit(r), d, tol)) return true;
  return false;
}

inline bool is_wall_node(const Tracing_data& D, std::size_t k) { return k < D.wall_dirs.size() && !D.wall_dirs[k].empty(); }

// A separatrix that comes within the capture patch of a corner of valence n > 1 heading for the corner against one
// of the corner's start directions (within its tolerance, and from the side that direction points to) is the copy of
// the corner's own separatrix along that direction: it ends at the corner. Without this, a field line through a
// concave corner never meets the boundary there (the domain is on both sides of it) and runs on next to the corner's
// own curve, cutting slivers (woody.obj: the armpit line of one corner passes through the other armpit corner).
inline bool corner_captures(const Tracing_data& D, std::size_t c, const V2& P, const V2& Pn)
{
  if(D.corner_capture.size() != D.cpos.size() || D.corner_dirs.size() != D.cpos.size()) return false;
  const V2 travel = Pn - P;
  if(!(norm(travel) > 0.) || point_segment_distance(D.cpos[c], P, Pn) >= D.corner_capture[c]) return false;
  for(const V2& d : D.corner_dirs[c])
  {
    if(dot(P - D.corner_seen_from(c), d) > 0. && within_angle(unit(travel) * -1., d, D.corner_tolerance[c])) return true;
  }
  return false;
}

// A separatrix may end exactly at a domain corner of valence n > 1 only as a copy of one of the corner's own
// separatrices: it comes from P along one of their start directions (within a quarter of their angular spacing, at
// most 25 degrees). Such a corner is shared by n blocks and has n - 1 curves into the domain: any other end would
// cut an extra sliver off the corner (a three-sided block there, or a block with the corner on its side). A convex
// corner (valence 1) may take a separatrix that splits it into two blocks with angles of at least a quarter of its
// angle each (a diagonal into a square's corner), not one that comes in along one of its edges.
inline bool corner_accepts(const Tracing_data& D, std::size_t c, const V2& P)
{
  if(D.corner_dirs.size() != D.cpos.size()) return true;
  const V2 r = P - D.cpos[c];
  if(!(norm(r) > 0.)) return false;
  if(D.corner_dirs[c].empty())
  {
    const double alpha = D.corner_alpha[c];
    if(!(alpha > 0.)) return true;
    double a = angle_of(r) - D.corner_start[c];
    while(a < 0.) a += 2. * CGAL_PI;
    while(a >= 2. * CGAL_PI) a -= 2. * CGAL_PI;
    return a >= 0.25 * alpha && a <= 0.75 * alpha;
  }
  return along_start_direction(D.corner_seen_from(c), D.corner_dirs[c], D.corner_tolerance[c], P);
}

// A corner whose separatrices are those of its merged singularity (`corner_origin` is the singularity, see
// trace_separatrices()) takes a line captured by the singularity's patch only when the step heads for the
// singularity against the start direction it arrives along (within 35 degrees): a line that passes the
// singularity through a hyperbolic sector turns around it inside the patch and, seen from it, crosses a start
// direction sideways (face.poly's 333-degree corner beside a +1/4 singularity: two lines that circled it ended at
// the corner along its curves' first segments, cutting two-cornered slivers)
inline bool heading_for_merged_corner(const Tracing_data& D, std::size_t c, const V2& P, const V2& Pn)
{
  if(c >= D.corner_origin.size() || !(norm(D.corner_origin[c] - D.cpos[c]) > 0.)) return true;
  const V2 travel = Pn - P, r = P - D.corner_origin[c];
  if(!(norm(travel) > 0.) || !(norm(r) > 0.)) return false;
  const V2* best = nullptr; double bd = -2.;
  for(const V2& d : D.corner_dirs[c]) if(dot(unit(r), d) > bd) { bd = dot(unit(r), d); best = &d; }
  return best != nullptr && within_angle(unit(travel) * -1., *best, 35. * CGAL_PI / 180.);
}

// traces from P (the last point of T) in the direction closest to dir until a stop; see trace_separatrices()
template <class Tracer>
void trace_streamline(const Tracer& tr, const Tracing_data& D, Trace& T, V2 P, V2 dir, int own_singularity)
{
  double len = 0.;
  for(std::size_t i = 1; i < T.pts.size(); ++i) len += norm(T.pts[i] - T.pts[i - 1]);
  const V2 origin = own_singularity >= 0 ? D.spos[own_singularity] : T.pts.front();
  bool left_own = own_singularity < 0;
  for(;;)
  {
    const double h = D.fixed_step > 0. ? D.fixed_step : 0.5 * tr.local_size(P);
    const V2 u1 = tr.closest_branch(P, dir);
    const V2 Pp = P + u1 * h;
    const V2 u2 = tr.closest_branch(Pp, u1);
    const V2 d = unit(u1 + u2);
    V2 Pn = P + d * h;
    // boundary
    double t, s; std::size_t seg;
    if(tr.first_boundary_hit(P, Pn, 1e-9, t, seg, s))
    {
      const Boundary_segment& bs = tr.boundary[seg];
      V2 X = bs.a + (bs.b - bs.a) * s;
      const double hl = tr.local_size(X);
      T.end_kind = Separatrix_end_kind::BOUNDARY;
      T.end_index = bs.loop;
      if(norm(X - bs.a) < 1e-6 * hl) X = bs.a;
      else if(norm(X - bs.b) < 1e-6 * hl) X = bs.b;
      for(std::size_t c = 0; c < D.cpos.size(); ++c)
        if(norm(X - D.cpos[c]) < 0.25 * hl && corner_accepts(D, c, P))
        { X = D.cpos[c]; T.end_kind = Separatrix_end_kind::CORNER; T.end_index = c; break; }
      // a boundary node takes the end like a corner does: only along one of its own start directions
      for(std::size_t k = 0; k < D.spos.size() && T.end_kind == Separatrix_end_kind::BOUNDARY; ++k)
        if(is_wall_node(D, k) && !(int(k) == own_singularity && !left_own) && norm(X - D.spos[k]) < 0.25 * hl &&
           along_start_direction(D.wall_origin[k], D.wall_dirs[k], D.wall_tolerance[k], P))
        { X = D.spos[k]; T.end_kind = Separatrix_end_kind::SINGULARITY; T.end_index = k; }
      T.pts.push_back(X);
      return;
    }
    // singularities: a step that passes through the critical patch ends at the singularity, or at the corner
    // the singularity is merged with (a straight end from P, which must not cross the boundary before it)
    int hit = -1, hit_zero = -1; double best = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k < D.spos.size(); ++k)
    {
      const int mc = D.merged_corner.empty() ? -1 : D.merged_corner[k];
      if(!D.active[k] && mc < 0) continue;
      if(mc >= 0 && !corner_accepts(D, std::size_t(mc), P)) continue;
      if(mc >= 0 && !heading_for_merged_corner(D, std::size_t(mc), P, Pn)) continue;
      const bool wall = is_wall_node(D, k);
      if(wall && !along_start_direction(D.wall_origin[k], D.wall_dirs[k], D.wall_tolerance[k], P)) continue;
      if(int(k) == own_singularity && !left_own) continue;
      // from a corner: no capture before the step is 2 r away from it (a merged or close singularity's patch may
      // cover the corner itself, or a neighbouring corner)
      if(own_singularity < 0 && norm(Pn - origin) < 2. * D.capture[k]) continue;
      const double dk = point_segment_distance(D.spos[k], P, Pn);
      if(!(dk < D.capture[k] && dk < best)) continue;
      const int z = (mc >= 0 || wall) ? -1 : D.slot_of(k, P);
      if(!D.slot_open(k, z)) continue; // the slot resolution refused this capture: pass by
      const V2 target = mc >= 0 ? D.cpos[std::size_t(mc)] : D.spos[k];
      double tb, sb; std::size_t segb;
      if(tr.first_boundary_hit(P, target, 1e-9, tb, segb, sb) && !((mc >= 0 || wall) && tb > 1. - 1e-6)) continue;
      best = dk; hit = int(k); hit_zero = z;
    }
    // concave corners: a line coming in along one of their start directions ends there (corner_captures())
    int corner_hit = -1;
    for(std::size_t c = 0; c < D.corner_capture.size(); ++c)
    {
      if(own_singularity < 0 && norm(Pn - origin) < 2. * D.corner_capture[c]) continue;
      if(!corner_captures(D, c, P, Pn)) continue;
      const double dc = point_segment_distance(D.cpos[c], P, Pn);
      if(!(dc < best)) continue;
      double tb, sb; std::size_t segb;
      if(tr.first_boundary_hit(P, D.cpos[c], 1e-9, tb, segb, sb) && tb < 1. - 1e-6) continue;
      best = dc; corner_hit = int(c);
    }
    if(corner_hit >= 0)
    {
      T.pts.push_back(D.cpos[std::size_t(corner_hit)]);
      T.end_kind = Separatrix_end_kind::CORNER;
      T.end_index = std::size_t(corner_hit);
      return;
    }
    if(hit >= 0)
    {
      const int mc = D.merged_corner.empty() ? -1 : D.merged_corner[std::size_t(hit)];
      if(mc >= 0)
      {
        T.pts.push_back(D.cpos[std::size_t(mc)]);
        T.end_kind = Separatrix_end_kind::CORNER;
        T.end_index = std::size_t(mc);
        return;
      }
      T.resume_points = T.pts.size(); T.resume_P = P; T.resume_dir = dir;
      T.pts.push_back(D.spos[hit]);
      T.end_kind = Separatrix_end_kind::SINGULARITY;
      T.end_index = std::size_t(hit);
      T.end_zero = hit_zero;
      return;
    }
    T.pts.push_back(Pn);
    len += h;
    if(own_singularity >= 0 && !left_own && norm(Pn - origin) > 2. * D.capture[own_singularity]) left_own = true;
    if(len > D.length_bound) { T.end_kind = Separatrix_end_kind::LENGTH_BOUND; return; }
    dir = d;
    P = Pn;
  }
}

// The planar slot resolution of trace_separatrices() (see there): a trace from node X captured by singularity k along
// its start direction j (a slot) that k's own separatrix leaves along, when no separatrix of k ends at X (then the
// trace would be k's curve to X traced from the other end, maybe arriving off its slot: connections often come into
// the patch from the side), only passed by k through a hyperbolic sector: the capture is refused and the trace resumes
// where it was captured, with every slot that a separatrix leaves along closed, so that it ends at the boundary, at a
// corner, or at the length bound (a limit cycle, cut later at a crossing). The decisions are taken on the ends as
// traced, before any resumption (a refusal does not cascade to the other end of a connection). Returns the number of
// refused captures.
template <class Tracer>
std::size_t resolve_planar_slots(const Tracer& tr, Tracing_data& D, std::vector<Trace>& traces)
{
  std::map<std::pair<std::size_t, int>, std::size_t> own; // the trace that leaves along each slot
  D.slot_closed.assign(D.slot_dirs.size(), std::vector<char>());
  for(std::size_t k = 0; k < D.slot_dirs.size(); ++k) D.slot_closed[k].assign(D.slot_dirs[k].size(), 0);
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    const Trace& T = traces[i];
    if(T.start_kind != Separatrix_end_kind::SINGULARITY || T.start_zero < 0) continue;
    own[std::make_pair(T.start_index, T.start_zero)] = i;
    D.slot_closed[T.start_index][std::size_t(T.start_zero)] = 1;
  }
  // the nodes each singularity's own separatrices end at, as traced
  std::set<std::pair<std::size_t, std::pair<int, std::size_t> > > reaches;
  for(const Trace& T : traces)
    if(T.start_kind == Separatrix_end_kind::SINGULARITY && T.start_zero >= 0)
      reaches.insert(std::make_pair(T.start_index, std::make_pair(int(T.end_kind), T.end_index)));
  std::vector<std::size_t> refuse;
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    const Trace& T = traces[i];
    if(T.end_kind != Separatrix_end_kind::SINGULARITY || T.end_zero < 0 || T.resume_points == 0) continue;
    const auto it = own.find(std::make_pair(T.end_index, T.end_zero));
    if(it == own.end() || it->second == i) continue;
    if(reaches.count(std::make_pair(T.end_index, std::make_pair(int(T.start_kind), T.start_index)))) continue; // a connection
    refuse.push_back(i);
  }
  for(std::size_t i : refuse)
  {
    Trace& T = traces[i];
    T.pts.resize(T.resume_points);
    T.end_kind = Separatrix_end_kind::LENGTH_BOUND; T.end_zero = -1; T.resume_points = 0;
    trace_streamline(tr, D, T, T.resume_P, T.resume_dir, -1);
  }
  D.slot_closed.clear(); // the repair's continuations and the cut rule capture as before
  return refuse.size();
}

template <class Tracer>
struct Tracing_context
{
  Tracer tr;
  Tracing_data D;
  template <class TM, class FM, class VPM>
  Tracing_context(const TM& tm, FM f, VPM vpm) : tr(tm, f, vpm) {}
};

// Critical patches at corners. A corner whose angle lies between two multiples of 90 degrees often gets a
// singularity of the field right next to it (within its critical patch): the pair acts as one corner of valence
// n - k (n its ideal valence, k/4 the singularity's index), e.g. a 240-degree corner of ideal valence 3 with a
// +1/4 singularity beside it is a corner where 2 blocks meet. Tracing from such a singularity would cut slivers
// off the corner and leave it on a block side. Each singularity closer to a corner than `radius` (its patch radius,
// at least 1.5 coherence lengths: see trace_separatrices()) is
// merged with the nearest one when n - k stays at least 1 and within 1 of angle / 90 degrees: it becomes
// inactive (no start, and a step that enters its patch ends at the corner). Returns the corner of each
// singularity (-1: not merged); `valence` gets the corners' valences after the merges.
// A merge that would leave a corner of ideal valence 2 (135 to 225 degrees) with valence 1 is not made: the
// singularity is anchored to the corner instead (`anchored`: its corner, else -1). A +1/4 singularity beside a
// flat corner is a rounded end of the domain, like the disk's, seen from one side: its three curves go to the
// boundary, along the domain and across it to the next singularity, and the block between its curve to the boundary
// and the next singularity's has four corners. Merged, that curve would have no length and the block would be a
// triangle (woody.obj's hands: a 146-degree corner 0.6 edges from a +1/4 singularity). Anchored, the singularity
// stays an interior node and its curve to the boundary goes straight to the corner, which starts none of its own.
template <class Sing, class Corner>
std::vector<int> merge_singularities_with_corners(const std::vector<Sing>& singularities, const std::vector<Corner>& corners,
                                                  const std::vector<V2>& spos, const std::vector<V2>& cpos,
                                                  const std::vector<double>& radius, std::vector<char>& active,
                                                  std::vector<int>& valence, std::vector<int>& anchored)
{
  valence.clear();
  for(const auto& c : corners) valence.push_back(c.ideal_valence);
  std::vector<int> merged(singularities.size(), -1);
  anchored.assign(singularities.size(), -1);
  std::vector<char> corner_anchored(corners.size(), 0);
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    int best = -1; // inactive ones too: a singularity detected at the corner vertex itself changes its valence as well
    double bd = radius[k];
    for(std::size_t c = 0; c < cpos.size(); ++c)
      if(norm(spos[k] - cpos[c]) < bd) { bd = norm(spos[k] - cpos[c]); best = int(c); }
    if(best < 0) continue;
    const int n = valence[std::size_t(best)] - singularities[k].index_quarters;
    if(n < 1 || std::abs(corners[std::size_t(best)].angle_degrees / 90. - n) >= 1.) continue;
    if(n == 1 && valence[std::size_t(best)] == 2 && active[k] && !corner_anchored[std::size_t(best)])
    {
      anchored[k] = best;
      corner_anchored[std::size_t(best)] = 1;
      continue;
    }
    valence[std::size_t(best)] = n;
    merged[k] = best;
    active[k] = 0;
  }
  return merged;
}

// Dipoles at the boundary. The discrete field sometimes puts a +1/4 and a -1/4 singularity side by side where the
// boundary bends, one of them on the boundary itself (measured on a border vertex star, or closer to the wall than
// 1e-3 of an edge): Directional's flatmesh.off has a -1/4 on a hole's border and a +1/4 1.5 edge lengths from it. Such a
// pair is no feature of the domain, it is the field hesitating between two ways of turning there: a singularity on
// the boundary starts no separatrix, so its partner's curves make a two-cornered lens between them, or the partner
// touches 4 blocks instead of 3. The pair is cancelled: neither starts separatrices nor captures them (field lines
// pass through where they are), neither must be a block corner, and the quad mesh has no irregular vertex there.
// Removing both keeps Poincare-Hopf, their indices sum to 0. A pair is a boundary singularity `b` (inactive, not
// merged with a corner) and an unmerged singularity `a` of opposite index whose critical patches overlap
// (|a - b| < capture_a + capture_b); the closest pairs are taken first, each singularity in one pair at most.
// Returns the pairs (positive index first); their `active` flags are cleared.
template <class Sing>
std::vector<std::pair<std::size_t, std::size_t> >
cancel_boundary_dipoles(const std::vector<Sing>& singularities, const std::vector<V2>& spos, const std::vector<double>& capture,
                        const std::vector<int>& merged, std::vector<char>& active)
{
  const std::size_t n = singularities.size();
  std::vector<std::pair<double, std::pair<std::size_t, std::size_t> > > cand;
  for(std::size_t b = 0; b < n; ++b)
  {
    if(active[b] || merged[b] >= 0) continue; // b: on the boundary
    for(std::size_t a = 0; a < n; ++a)
    {
      if(a == b || merged[a] >= 0 || singularities[a].index_quarters + singularities[b].index_quarters != 0) continue;
      if(singularities[a].index_quarters == 0) continue;
      const double d = norm(spos[a] - spos[b]);
      if(d < capture[a] + capture[b]) cand.push_back(std::make_pair(d, std::make_pair(a, b)));
    }
  }
  std::sort(cand.begin(), cand.end());
  std::vector<char> used(n, 0);
  std::vector<std::pair<std::size_t, std::size_t> > pairs;
  for(const auto& c : cand)
  {
    const std::size_t a = c.second.first, b = c.second.second;
    if(used[a] || used[b]) continue;
    used[a] = used[b] = 1;
    active[a] = active[b] = 0;
    pairs.push_back(singularities[a].index_quarters > 0 ? std::make_pair(a, b) : std::make_pair(b, a));
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Singularities next to a smooth part of the boundary. The field puts a singularity of negative index where the
// boundary turns by less than a corner would (a round hole gets four -1/4 ones: it meshes like a square hole, whose
// concave corners have 3 quads), at about the coherence length from the wall. When that is less than an edge, the
// singularity's separatrices that point to the wall may reach it at once or run along it, and cut sliver blocks that
// are not four-sided (often they do not: the bench plates mesh well with such singularities inside). With the named
// parameter `boundary_node_distance` d > 0, such a singularity (closer to the boundary than d times its face's mean
// edge length, and farther than its patch radius from every corner) is made a node on the boundary: it moves to the closest
// boundary point X, where the boundary's interior angle alpha (180 degrees inside a boundary edge) would hold
// n_c = max(1, round(alpha / 90)) quads and the singularity of index k/4 makes it n = n_c - k, as a corner merged with
// a singularity; of its 4 - k start directions it keeps the n - 1 that point farthest into the domain, like a corner
// of valence n. The quad mesh gets an irregular boundary vertex there, not an interior one. The pipeline uses it only
// as a second try when the blocks are not valid (`retry_with_boundary_nodes()`, at this distance).
constexpr double boundary_node_retry_distance = 1.0;

// Sharp corners. At a corner of ideal valence 1 (a convex corner, below 135 degrees) the discrete field sometimes has a
// +1/4 singularity on the corner vertex itself: at a sharp tip (fish.poly's 31-degree fins) the boundary-aligned cross
// cannot turn by the corner's angle, so the field winds there. The corner cannot take the singularity (its valence
// would be 0) and a singularity on the boundary starts nothing, so the blocks' corner count does not add up (a block
// with five corners). The singularity is the +1/4 vertex of the mesh that a sharp tip needs (a wedge meshed like a
// triangle, three quads around a valence-3 vertex): it becomes a tip node P on the corner's bisector, at `depth` (twice
// the singularity face's mean edge length) from the corner, an interior node of 3 blocks. Its three curves leave at
// 120 degrees from each other: one along the field away from the corner, and two straight to the corner's two edges
// (60 degrees either side of the direction to the corner; the field there runs along the edges, its branches
// perpendicular to them would make a flat angle at P), so that the corner's block is one quad-shaped kite: the
// corner, the two feet and P, with angles alpha, 120 - alpha / 2 (twice) and 120 degrees.
struct Tip_node
{
  V2 position;               // P
  double depth = 0.;         // |P - corner|
  std::array<V2, 3> dirs;    // the start directions: the two to the feet, then the one away from the corner
  std::array<V2, 2> feet;    // where the two straight curves meet the boundary
  std::array<std::size_t, 2> feet_loop = {{0, 0}};
};

// the tip node of the corner at X (interior sector from angle `start`, of angle `alpha`, radians) at `depth`; false if
// P is not inside the domain or a straight curve does not meet the boundary within two depths of the corner
template <class Tracer>
bool tip_node_at(const Tracer& tr, const V2& X, double start, double alpha, double depth, Tip_node& t)
{
  const double a = start + 0.5 * alpha;
  const V2 w(std::cos(a), std::sin(a)); // into the domain
  t.depth = depth;
  t.position = X + w * depth;
  double tb, sb; std::size_t sg;
  if(!(depth > 0.) || tr.distance_to_domain(t.position) > 0. || tr.first_boundary_hit(X, t.position, 1e-9, tb, sg, sb))
    return false;
  for(int j = 0; j < 2; ++j)
  {
    const double phi = a + CGAL_PI + (j == 0 ? 1. : -1.) * CGAL_PI / 3.;
    const V2 u(std::cos(phi), std::sin(phi));
    if(!tr.first_boundary_hit(t.position, t.position + u * (3. * depth), 1e-9, tb, sg, sb)) return false;
    const Boundary_segment& bs = tr.boundary[sg];
    const V2 F = bs.a + (bs.b - bs.a) * sb;
    if(!(norm(F - X) < 2. * depth) || !(norm(F - X) > 0.1 * depth)) return false;
    t.dirs[std::size_t(j)] = u;
    t.feet[std::size_t(j)] = F;
    t.feet_loop[std::size_t(j)] = bs.loop;
  }
  t.dirs[2] = w;
  return true;
}

struct Wall_node
{
  V2 position;          // the boundary point the singularity moves to
  double alpha = 180.;  // interior angle of the boundary there (degrees)
  V2 inward;            // the mean direction from `position` into the domain
  int blocks = 0;       // n: blocks meeting there
};

// the interior angle (degrees) of the domain at the boundary vertex of dense index i: the sum of its faces' angles
template <class Tracer, class TM>
double border_vertex_angle(const Tracer& tr, const TM& tm, std::size_t i)
{
  const auto v = tr.vertex_of_index[i];
  auto at = [&](typename boost::graph_traits<TM>::vertex_descriptor u) {
    const auto& q = get(tr.vpm, u);
    return V2(CGAL::to_double(q.x()), CGAL::to_double(q.y()));
  };
  double a = 0.;
  for(auto h : halfedges_around_target(halfedge(v, tm), tm))
    if(!is_border(h, tm))
    {
      const V2 p = at(v), e1 = at(source(h, tm)) - p, e2 = at(target(next(h, tm), tm)) - p;
      a += std::atan2(std::abs(cross(e1, e2)), dot(e1, e2));
    }
  return a * 180. / CGAL_PI;
}

// the boundary point closest to c, its interior angle and the direction into the domain (sampled on a circle of
// radius rho around it); false if no sample is inside
template <class Tracer, class TM>
bool wall_node_at(const Tracer& tr, const TM& tm, const V2& c, double rho, Wall_node& w)
{
  double best = std::numeric_limits<double>::infinity(), bt = 0.;
  std::size_t bs = 0;
  for(std::size_t i = 0; i < tr.boundary.size(); ++i)
  {
    const Boundary_segment& s = tr.boundary[i];
    const V2 d = s.b - s.a;
    const double l2 = dot(d, d);
    const double t = l2 > 0. ? (std::min)(1., (std::max)(0., dot(c - s.a, d) / l2)) : 0.;
    const double dist = norm(c - (s.a + d * t));
    if(dist < best) { best = dist; bs = i; bt = t; }
  }
  if(!std::isfinite(best)) return false;
  const Boundary_segment& s = tr.boundary[bs];
  w.position = s.a + (s.b - s.a) * bt;
  w.alpha = 180.;
  if(bt <= 1e-9 || bt >= 1. - 1e-9)
  { // at a boundary vertex: its angle is the sum of its faces' angles
    w.position = bt <= 1e-9 ? s.a : s.b;
    w.alpha = border_vertex_angle(tr, tm, bt <= 1e-9 ? s.va : s.vb);
  }
  V2 sum(0., 0.);
  for(int j = 0; j < 72; ++j)
  {
    const V2 u(std::cos(2. * CGAL_PI * j / 72.), std::sin(2. * CGAL_PI * j / 72.));
    if(tr.distance_to_domain(w.position + u * rho) == 0.) sum = sum + u;
  }
  if(!(norm(sum) > 0.)) return false;
  w.inward = unit(sum);
  return true;
}

// Soft corners. A boundary vertex where the boundary turns by less than the feature angle is no corner, but when it
// turns by more than half of it, all at once (the other boundary vertices within 2 r of it turn by less than half as
// much in total: not a vertex of a finely polygonised curve, whose neighbours turn as much), and a singularity of
// negative index lies within r (its patch radius) of it, the field has put the singularity there because of that
// vertex: fish.poly's 208-degree vertex with a -1/4 singularity 0.6 edges from it, whose curves to the wall would be
// slivers. The pair is one corner, as a singularity merged with a corner: the singularity becomes a boundary node at
// the vertex (see Wall_node), on the first try. Returns the vertex's position in X, false if there is none.
template <class Tracer, class TM>
bool soft_corner_near(const Tracer& tr, const TM& tm, const V2& c, double r, double feature_angle, V2& X)
{
  double best = 0.5 * feature_angle;
  long found = -1;
  for(const Boundary_segment& s : tr.boundary)
  {
    if(!(norm(s.a - c) < r)) continue;
    const double turn = std::abs(180. - border_vertex_angle(tr, tm, s.va));
    if(turn > best && turn <= feature_angle) { best = turn; found = long(s.va); X = s.a; }
  }
  if(found < 0) return false;
  double others = 0.;
  for(const Boundary_segment& s : tr.boundary)
    if(long(s.va) != found && norm(s.a - X) < 2. * r) others += std::abs(180. - border_vertex_angle(tr, tm, s.va));
  return others < 0.5 * best;
}

// The start directions of a singularity of index k/4 at c (equations 11-12), `expected` = 4 - k: where a cross
// branch is radial on the circle of radius r around c (see radial_zeros()).
template <class Tracer>
std::vector<double> radial_branches(const Tracer& tr, const V2& c, double r, int expected)
{
  return radial_zeros([&](double phi) {
    const V2 q = c + V2(std::cos(phi), std::sin(phi)) * r;
    return wrap_quarter(tr.branch_angle(q) - phi);
  }, expected);
}

// The boundary of the tile on which detect_singularities() measured the winding of singularity `s`, as segments:
// the middle triangle of its face (between the edge midpoints), or, for the star of a vertex v, in each face of the
// star the segment between the midpoints of its two edges at v. In a face the Crouzeix-Raviart interpolant is the
// linear one of that face, and at the segment ends (edge midpoints) both faces of the edge share its value: the field
// is continuous along the tile boundary and turns by exactly the singularity's index. A circle crosses edges away from
// their midpoints, where the field jumps: next to a zero, where |U| is small, by up to 30 degrees of cross angle
// (flatmesh.off). The star of a border vertex is closed, as in detect_singularities(), along its border edges
// (midpoint to v) with the aligned cross: `aligned[i]` is the angle of the border edge that segment i lies on, NaN for
// the segments inside faces. Empty when the singularity's faces are neither one face nor a vertex star.
struct Tile_contour
{
  std::vector<std::pair<V2, V2> > segments;
  std::vector<double> aligned;
};

template <class TM, class VPM, class Sing>
Tile_contour critical_tile_contour(const TM& tm, VPM vpm, const Sing& s)
{
  typedef boost::graph_traits<TM> GT;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto at = [&](typename GT::vertex_descriptor v) {
    const auto& q = get(vpm, v);
    return V2(CGAL::to_double(q.x()), CGAL::to_double(q.y()));
  };
  auto mid = [&](typename GT::halfedge_descriptor h) { return (at(source(h, tm)) + at(target(h, tm))) * 0.5; };
  Tile_contour T;
  if(s.critical_faces.size() == 1)
  {
    const auto h0 = halfedge(s.critical_faces.front(), tm);
    for(auto h : CGAL::halfedges_around_face(h0, tm))
    {
      T.segments.push_back(std::make_pair(mid(h), mid(next(h, tm))));
      T.aligned.push_back(nan);
    }
    return T;
  }
  if(s.critical_faces.empty()) return T;
  // the star's vertex: the one of the first face whose faces are exactly the star's
  for(auto v : CGAL::vertices_around_face(halfedge(s.critical_faces.front(), tm), tm))
  {
    std::size_t n = 0, in = 0; // faces around v, and those among the star's
    for(auto h : CGAL::halfedges_around_target(halfedge(v, tm), tm))
      if(!is_border(h, tm))
      {
        ++n;
        if(std::find(s.critical_faces.begin(), s.critical_faces.end(), face(h, tm)) != s.critical_faces.end()) ++in;
      }
    if(n != s.critical_faces.size() || in != n) continue;
    const V2 pv = at(v);
    for(auto h : CGAL::halfedges_around_target(halfedge(v, tm), tm)) // h = (u -> v)
    {
      if(!is_border(h, tm))
      { // in the face of h, its edges at v are h and next(h)
        T.segments.push_back(std::make_pair(mid(h), mid(next(h, tm))));
        T.aligned.push_back(nan);
      }
      if(is_border(h, tm) || is_border(opposite(h, tm), tm))
      {
        T.segments.push_back(std::make_pair(mid(h), pv));
        T.aligned.push_back(angle_of(at(source(h, tm)) - pv));
      }
    }
    return T;
  }
  return T;
}

inline double distance_to_segments(const V2& p, const std::vector<std::pair<V2, V2> >& segs)
{
  double d = std::numeric_limits<double>::infinity();
  for(const auto& sg : segs) d = (std::min)(d, point_segment_distance(p, sg.first, sg.second));
  return d;
}

// The start directions of a singularity at c found on its tile boundary (critical_tile_contour()) instead of a
// circle: the angles phi where the cross branch at q(phi), the first point of the tile boundary on the ray from o at
// angle phi, is radial (radial_zeros()). o is c, or, when c lies closer to the tile boundary than a quarter of the
// distance of the tile's centre (the mean of the segment ends) to it (a position clamped onto the tile's side, or a
// border star), the first of the points a quarter, half, ... of the way from c to the centre that does not.
template <class Tracer>
std::vector<double> tile_radial_branches(const Tracer& tr, const V2& c, const Tile_contour& T, int expected)
{
  V2 centre(0., 0.);
  for(const auto& sg : T.segments) centre = centre + (sg.first + sg.second) * (0.5 / double(T.segments.size()));
  const double dm = distance_to_segments(centre, T.segments);
  V2 o = c;
  for(int j = 1; j <= 4 && distance_to_segments(o, T.segments) < 0.25 * dm; ++j) o = c + (centre - c) * (0.25 * j);
  auto theta_at = [&](double phi) { // the cross angle where the ray from o at angle phi first meets the tile boundary
    const V2 d(std::cos(phi), std::sin(phi));
    double best = std::numeric_limits<double>::infinity(), theta = 0.;
    for(std::size_t i = 0; i < T.segments.size(); ++i)
    {
      const V2 a = T.segments[i].first, e = T.segments[i].second - a;
      const double den = cross(d, e);
      if(std::abs(den) <= 1e-300) continue;
      const double t = cross(a - o, e) / den, sp = cross(a - o, d) / den;
      if(!(t > 0.) || sp < -1e-9 || sp > 1. + 1e-9 || t >= best) continue;
      best = t;
      theta = std::isnan(T.aligned[i]) ? tr.branch_angle(o + d * t) : T.aligned[i];
    }
    return std::isfinite(best) ? theta : phi; // (no hit: not radial)
  };
  return radial_zeros([&](double phi) { return wrap_quarter(theta_at(phi) - phi); }, expected);
}

// How far (radians) the separatrix `a`, ending at a singularity of index k/4, arrives off the direction its copy `b`
// leaves that singularity along (a start direction): the angle at the singularity between the last point of `a`
// before the capture and the first point of `b` after it.
inline double arrival_deviation(const Trace& a, const Trace& b)
{
  const V2 Y = b.pts.front();
  const V2 P = a.pts[a.pts.size() - 2], Q = b.pts[1];
  return std::acos((std::max)(-1., (std::min)(1., dot(unit(P - Y), unit(Q - Y)))));
}

// The largest arrival deviation (radians) a singularity of index k/4 takes: its 4 - k blocks meet at about
// 360/(4 - k) degrees each, and a block side that turns by more than 150 degrees (the block-corner test of
// build_block_graph()) does not make a corner. A curve that arrives more than 150 - 360/(4 - k) degrees off its
// start direction opens one of the angles past that: the singularity would lie on a block side. That is 30 degrees
// for +1/4 (three blocks at 120 degrees), 78 for -1/4.
inline double arrival_slack(int index_quarters)
{
  return (150. - 360. / double((std::max)(1, 4 - index_quarters))) * CGAL_PI / 180.;
}

// the point at arc-length fraction s (in [0, 1]) of polyline p, and the fractions of its vertices
inline std::vector<double> arc_fractions(const std::vector<V2>& p)
{
  std::vector<double> f(1, 0.);
  for(std::size_t i = 1; i < p.size(); ++i) f.push_back(f.back() + norm(p[i] - p[i - 1]));
  const double L = f.back();
  for(double& x : f) x = L > 0. ? x / L : 0.;
  return f;
}
inline V2 point_at_fraction(const std::vector<V2>& p, const std::vector<double>& f, double s)
{
  const std::size_t j = std::size_t(std::upper_bound(f.begin(), f.end(), s) - f.begin());
  if(j == 0) return p.front();
  if(j >= p.size()) return p.back();
  const double t = f[j] > f[j - 1] ? (s - f[j - 1]) / (f[j] - f[j - 1]) : 0.;
  return p[j - 1] + (p[j] - p[j - 1]) * t;
}

// A connection between two nodes X and Y (singularities or corners) traced from both ends: `a` from X to Y and
// `b` from Y to X, close copies of each other. Neither is the connection: the field line leaving X along its start
// direction misses Y by a little and is captured by Y's patch from whatever side it passes on (tangentially, maybe
// on the wrong side of Y's own separatrix), and the same at X for `b`. Their blend, weighted by the arc-length
// fraction s with the smoothstep w(s) = 3 s^2 - 2 s^3, leaves X as `a` does and arrives at Y as `b` leaves it,
// so both ends come in along a start direction of their node.
inline std::vector<V2> blend_connection(const std::vector<V2>& a, const std::vector<V2>& b)
{
  const std::vector<double> fa = arc_fractions(a), fb = arc_fractions(b);
  std::vector<double> s = fa;
  for(double x : fb) s.push_back(1. - x);
  std::sort(s.begin(), s.end());
  std::vector<V2> out;
  for(double t : s)
  {
    const double w = t * t * (3. - 2. * t);
    const V2 q = point_at_fraction(a, fa, t) * (1. - w) + point_at_fraction(b, fb, 1. - t) * w;
    if(out.empty() || norm(q - out.back()) > 0.) out.push_back(q);
  }
  out.front() = a.front();
  out.back() = a.back();
  return out;
}

// A corner merged with a singularity whose splitting directions fell on fewer field branches than its valence asks
// (the "same branch as another, dropped" warning of trace_separatrices(): a -1/4 singularity raised the valence past
// what the field turns at the corner): the corner branches sampled next to the singularity, where the field turns
// fast, are not its lines. The singularity's own start directions are, so the corner keeps its valence and starts
// from them, as the second try does for every negative index (flatmesh.off, split 1-to-4: the 210-degree corner keeps
// valence 3, else a five-sided block; woody.obj: 61 -> 68 blocks, all valid). `valence` is the corner's valence
// before the drop (0: no drop recorded).
inline bool restores_dropped_valence(bool dropped, int valence) { return dropped && valence > 1; }

// A connection between singularities A and B traced from both ends, where only the copy from A was captured (by B,
// arriving along B's start direction j) while B's own separatrix along j missed A and ran on to the boundary or the
// length bound: it passes A within `reach` capture radii, leaving B along the direction the kept copy arrives by.
// That free trace is the connection's missed copy; kept, it runs next to the connection and cuts a sliver block
// (flatmesh.off's bottom hole on a 1-to-4 split copy). It is dropped, and the kept copy becomes the blend of both
// (blend_connection(): it then arrives at B along j, as the missed copy left). Only when the missed copy, cut at its
// closest approach to A and closed to A, stays within `reach` capture radii (or 5 % of its length) of the kept copy.
// The blend is kept only when it stays inside the domain (next to a hole it may cut across the wall: flatmesh.off's
// first try); otherwise the kept copy stays as traced. `spos` and `capture`: position and capture radius of every
// singularity. Returns the number of copies dropped.
template <class Tracer>
std::size_t drop_missed_connection_copies(const Tracer& tr, const Tracing_data& D, const std::vector<V2>& spos,
                                          const std::vector<double>& capture, double reach, std::vector<Trace>& traces)
{
  auto inside = [&tr](const std::vector<V2>& p) {
    for(const V2& q : p) if(tr.distance_to_domain(q) > 0.) return false;
    double t, sb;
    std::size_t sg;
    for(std::size_t a = 0; a + 1 < p.size(); ++a) if(tr.first_boundary_hit(p[a], p[a + 1], 1e-6, t, sg, sb)) return false;
    return true;
  };
  auto free_end = [](const Trace& T) {
    return T.end_kind == Separatrix_end_kind::BOUNDARY || T.end_kind == Separatrix_end_kind::LENGTH_BOUND;
  };
  // the distance from X to polyline p past its first segment, and the segment where it is reached
  auto closest = [](const std::vector<V2>& p, const V2& X, std::size_t& at) {
    double best = std::numeric_limits<double>::infinity();
    at = 0;
    for(std::size_t a = 1; a + 1 < p.size(); ++a)
    {
      const double d = point_segment_distance(X, p[a], p[a + 1]);
      if(d < best) { best = d; at = a; }
    }
    return best;
  };
  std::vector<char> gone(traces.size(), 0);
  std::size_t dropped = 0;
  for(std::size_t j = 0; j < traces.size(); ++j)
  {
    if(traces[j].start_kind != Separatrix_end_kind::SINGULARITY || !free_end(traces[j])) continue;
    const std::size_t B = traces[j].start_index;
    for(std::size_t i = 0; i < traces.size() && !gone[j]; ++i)
    {
      const Trace& T = traces[i];
      if(i == j || gone[i] || T.start_kind != Separatrix_end_kind::SINGULARITY ||
         T.end_kind != Separatrix_end_kind::SINGULARITY || T.end_index != B || T.start_index == B || T.pts.size() < 2)
        continue;
      const std::size_t A = T.start_index;
      if(D.slot_of(B, T.pts[T.pts.size() - 2]) != traces[j].start_zero) continue;
      std::size_t at = 0;
      if(!(closest(traces[j].pts, spos[A], at) < reach * capture[A])) continue;
      std::vector<V2> missed(traces[j].pts.begin(), traces[j].pts.begin() + long(at) + 1);
      missed.push_back(spos[A]);
      double length = 0.;
      for(std::size_t q = 1; q < missed.size(); ++q) length += norm(missed[q] - missed[q - 1]);
      if(!(hausdorff(missed, T.pts) < (std::max)(reach * (std::max)(capture[A], capture[B]), 0.05 * length))) continue;
      gone[j] = 1;
      ++dropped;
      std::vector<V2> blend = blend_connection(traces[i].pts, missed);
      if(inside(blend)) traces[i].pts = std::move(blend);
    }
  }
  if(dropped == 0) return 0;
  std::vector<Trace> kept;
  for(std::size_t i = 0; i < traces.size(); ++i) if(!gone[i]) kept.push_back(traces[i]);
  traces.swap(kept);
  return dropped;
}

// fills the geometry of a separatrix from its polyline
template <class Tracer, class Sep>
void fill_separatrix_geometry(const Tracer& tr, Sep& s, const std::vector<V2>& p)
{
  s.points.clear(); s.faces.clear(); s.crossed_faces.clear(); s.length = 0.;
  for(const V2& q : p)
  {
    s.points.push_back(tr.point3(q));
    s.faces.push_back(tr.locate(q).first);
  }
  for(std::size_t j = 1; j < p.size(); ++j)
  {
    s.length += norm(p[j] - p[j - 1]);
    // the located faces of the ends too: an end computed on an edge may be found just outside the faces met
    std::vector<typename Sep::face_descriptor> fs(1, s.faces[j - 1]);
    for(auto f : tr.faces_on_segment(p[j - 1], p[j])) fs.push_back(f);
    fs.push_back(s.faces[j]);
    for(auto f : fs)
      if(s.crossed_faces.empty() || s.crossed_faces.back() != f) s.crossed_faces.push_back(f);
  }
  if(p.size() == 1) s.crossed_faces = s.faces;
}

} // namespace internal

} // namespace Cross_field_quad_meshing
} // namespace CGAL

// the surface tracer, which needs the types above
#include <CGAL/Cross_field_quad_meshing/internal/surface_streamline.h>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief traces the separatrices of a cross field on a planar triangulated domain and removes the
 * redundant ones.
 *
 * <b>Starts.</b> Around each singularity of index \f$ k/4 \f$ that lies strictly inside the domain (farther than
 * 1e-3 of the local edge length from the boundary; `on_boundary` singularities detected on a border vertex star
 * usually do, and are traced like the others; the ones on the boundary are skipped), the field is sampled on a circle of radius \f$ \min(r, d/2) \f$, with \f$ r \f$ the critical patch
 * radius and \f$ d \f$ the distance of the singularity to the boundary. The starting
 * directions are the angles \f$ \varphi \f$ where a cross branch is radial, i.e. the zeros of
 * \f$ \mathrm{wrap}_{\pi/2}(\theta(\varphi) - \varphi) \f$ (equations 11–12 of the paper); an isolated
 * singularity has \f$ 4 - k \f$ of them (only the zeros where \f$ \mathrm{wrap}_{\pi/2}(\theta - \varphi) \f$ has the slope
 * of \f$ (k - 4)\varphi/4 \f$ count, and zeros closer than a quarter of the ideal spacing are merged: the
 * Crouzeix–Raviart field jumps slightly across edges). When the circle is much smaller than the faces (a singularity
 * close to the boundary) it may cross an edge far from its midpoint, where the jump next to the zero (small
 * \f$ |U| \f$) reaches tens of degrees and changes the count; planar singularities then take the zeros found on the
 * boundary of the tile where their winding was measured (`starts_on_tile`): the middle triangle of their face or the
 * polygon through the edge midpoints around their vertex (closed along the border with the aligned cross for a
 * border vertex), along which the field is continuous, sampled on the rays from the singularity. If that fails too,
 * the count is an anomaly: it is counted in `start_anomalies`,
 * described in `warnings`, and the zeros found are used (on surfaces: the 4 - k directions of the ideal singularity
 * fitted to the samples, each replaced by a found zero within a quarter of their spacing). At each corner of valence \f$ n > 1 \f$
 * (`corner_valence`: its ideal valence, interior angle about \f$ 90 n \f$ degrees, changed by the merged
 * singularities, see below), \f$ n - 1 \f$ separatrices start along the branches closest to
 * the directions that split the corner angle in \f$ n \f$ equal parts; two of them on the same cross branch (within 45
 * degrees) would trace one line twice, so the corner keeps one start there and its `corner_valence` drops (a warning
 * says so; woody.obj's 214-degree crotch corner, whose valence a merged -1/4 singularity raised to 3).
 *
 * <b>Singularities merged with a corner.</b> A corner whose angle lies between two multiples of 90 degrees often
 * gets a singularity right next to it, about the field's coherence length \f$ \varepsilon \f$ from it (named parameter
 * `coherence_length`, default the mean edge length, as for `compute_cross_field()`). A singularity of index \f$ k/4 \f$
 * closer to a corner of valence \f$ n \f$ than the larger of its critical patch radius \f$ r \f$ and \f$ 1.5\varepsilon \f$
 * (only \f$ r \f$ when `patch_radius` is given; the mesh is often finer at a corner than elsewhere, and \f$ r \f$ follows
 * the local triangles) is merged with it when \f$ n - k \geq 1 \f$ and
 * \f$ |\alpha/90^\circ - (n - k)| < 1 \f$ (\f$ \alpha \f$ the corner angle): the corner gets valence \f$ n - k \f$,
 * no separatrix starts from the singularity, and a separatrix that enters its patch ends at the corner
 * (`singularity_corner`, `singularity_interior`). A merge that would turn a corner of ideal valence 2 into one of
 * valence 1 (a +1/4 singularity beside a flat corner: a rounded end of the domain, like the disk's, seen from one
 * side) is not made; the singularity is anchored to the corner instead: it stays an interior node, its start
 * direction closest to the corner (within 60 degrees) becomes a separatrix to the corner (along that direction for
 * half the way, then straight), and the corner starts none of its own and takes ends only along the direction of
 * the singularity (woody.obj's hands).
 * The corner's separatrices are the singularity's when its index is positive (it lowered the corner's valence), and,
 * with `boundary_node_distance` > 0 (the pipeline's second try), when it is negative (it raised it), and on every try
 * when the corner's own splitting directions fell on fewer field branches than the raised valence (the warning "start
 * direction(s) on the same branch as another, dropped"): the corner then keeps that valence instead of dropping
 * to the branches found (flatmesh.off split 1-to-4: the 210-degree corner keeps valence 3). For each
 * splitting direction, the singularity's radial direction u closest to it (within half the corner's block angle; all
 * of them found, else the corner starts as above), the separatrix going from the corner straight to the point at
 * half the patch radius from the singularity along u, then along the field. The ends such a corner takes are then
 * judged from the singularity's position against those directions u (the snapping onto the corner, its capture of
 * lines coming in along them, and the merged singularity's capture), and a line captured by the singularity's patch
 * ends at the corner only when its step heads for the singularity against the u it comes along (within 35 degrees;
 * a line that passes through a hyperbolic sector turns around the singularity inside the patch and crosses a u
 * sideways). The branch sampled next to the corner lies where the field turns fast around the
 * singularity and may run along one of the corner's own edges (Triangle's A.poly: the 114-degree apex corner started
 * down along the right leg's outer side, cutting a triangle that the repair removed with the line, which left a
 * five-cornered apex block), or off the singularity's own field lines: face.poly's 333-degree corner, with a +1/4
 * singularity 0.8 edges from it (valence 3), started 20-25 degrees off them, so the connection from the 224-degree
 * corner passed between the corner and the singularity, two lines that circled the singularity ended at the corner,
 * and the repair of the triangles they cut stripped the 270-degree corner of the eye of both its separatrices (a
 * reflex turn). Seen from the singularity, the connection ends at the corner and the two pass by.
 *
 * <b>Dipoles at the boundary</b> (planar domains). A singularity on the boundary (not started from, not merged
 * with a corner) and one of opposite index whose critical patches overlap are a dipole of the discrete field
 * (Directional's flatmesh.off: a -1/4 on a hole's border, its +1/4 partner 1.5 edge lengths away, whose curves made a
 * two-cornered block between them): both are cancelled (`cancelled_pairs`, closest pairs first). Neither starts nor
 * captures separatrices, neither is `singularity_interior` nor a boundary node, and field lines pass where they
 * were; Poincaré–Hopf still holds, their indices sum to 0.
 *
 * <b>Sharp tips</b> (planar domains). A +1/4 singularity on the boundary within its patch radius of a corner of valence
 * 1 (a convex corner; fish.poly's 31-degree fins put one on the tip vertex) cannot be merged with it (the valence would
 * be 0), and left on the boundary it starts nothing: the blocks' corners do not add up. It becomes a tip node P, an
 * interior node of 3 blocks on the corner's bisector at twice its face's mean edge length from the corner, with
 * three curves 120 degrees apart: two straight to the corner's two edges (60 degrees either side of the direction
 * to the corner) and one along the field away from the corner; the corner's block is the kite of the corner, the
 * two feet and P (`singularity_tip_corner`, `singularity_node` P; it is `singularity_interior` and its quad-mesh vertex
 * has valence 3). Its capture radius is at most half that distance. If P is outside the domain or a straight curve
 * misses the corner's edges, it stays as it was, with a warning.
 *
 * <b>Soft corners</b> (planar domains). A boundary vertex that turns by less than `feature_angle` is not a corner;
 * when it turns by more than half of it all at once (the other boundary vertices within twice the patch radius r of it
 * turn by less than half as much in total, so a vertex of a finely polygonised curve is not one) and a singularity of
 * negative index (not merged, not cancelled, farther than r from every corner) lies within r of it, the field put the
 * singularity there for that vertex (fish.poly: a 208-degree vertex, a -1/4 singularity 0.6 edges from it, whose
 * curves to the wall would cut slivers). The pair is one corner, as for a singularity merged with a corner: when
 * \f$ n = \max(1, \mathrm{round}(\alpha / 90^\circ)) - k \f$ is within 1 of \f$ \alpha / 90^\circ \f$, the singularity becomes a
 * boundary node of n blocks at the vertex (below), on the first try (without `boundary_node_distance`). Its quad-mesh
 * vertex is an irregular boundary vertex (valence 3 at 208 degrees) at a vertex that turns by almost a corner's angle.
 *
 * <b>Boundary nodes</b> (planar domains, named parameter `boundary_node_distance` d, default 0: none). A singularity
 * of index \f$ k/4 < 0 \f$ closer to the boundary than d times its face's mean edge length, not merged with a corner
 * and farther than its patch radius from every corner, moves to the closest boundary point X: a boundary vertex of
 * angle \f$ \alpha \f$ or a point of a boundary edge (180 degrees) of ideal valence
 * \f$ n_c = \max(1, \mathrm{round}(\alpha / 90^\circ)) \f$ becomes a node of \f$ n = n_c - k \f$ blocks (3 on a
 * straight wall for -1/4). Of its start directions (found as above, at its own position) the \f$ n - 1 \f$ that point
 * farthest into the domain are kept; each separatrix goes from X straight to the point at half the patch radius
 * from the singularity along its direction, then along the field. A separatrix ends at X (kind `SINGULARITY`) only
 * when it comes along one of them (within \f$ \min(25^\circ, \alpha / 4n) \f$, seen from the singularity's
 * position), as at a corner. `singularity_boundary_blocks` gives n, `singularity_node` X; such a singularity is not
 * `singularity_interior` (its quad-mesh vertex is an irregular boundary vertex). If fewer than n - 1 directions point
 * into the domain (by more than 0.2 in cosine from the inward direction), it stays as it was, with a warning.
 *
 * <b>Tracing.</b> Heun's scheme (equations 13–15): from \f$ P_i \f$, \f$ u_i \f$ is the branch at \f$ P_i \f$ closest to the
 * previous direction, \f$ P' = P_i + h u_i \f$, \f$ u_j \f$ the branch at \f$ P' \f$ closest to \f$ u_i \f$, and
 * \f$ P_{i+1} = P_i + h (u_i + u_j)/|u_i + u_j| \f$. Points are located by walking across edges from the face of
 * the previous point (with `PMP::locate_with_AABB_tree()` when a walk leaves the mesh). A separatrix stops
 * - at the boundary: the end point is the intersection of the last step with the boundary edge it crosses
 *   (snapped to a boundary vertex closer than 1e-6 of the local edge length, and to a corner closer than a quarter of
 *   it only when the separatrix comes in along one of the corner's own start directions, within a quarter of their
 *   spacing and at most 25 degrees: a corner of valence \f$ n \f$ is shared by \f$ n \f$ blocks, and any other end
 *   there would cut an extra sliver off it; a convex corner, of valence 1, takes a separatrix only when it splits the
 *   corner's angle into two parts of at least a quarter of it each);
 * - when a step passes closer than half the local edge length to a corner of valence \f$ n > 1 \f$ (from a corner,
 *   none before it went farther than an edge length from it), heading for it against one of the corner's start directions (within
 *   their tolerance, from the side that direction points to): it is the copy of the corner's own separatrix there and
 *   ends exactly at the corner. A line through a concave corner does not meet the boundary there (the domain lies on
 *   both sides), so the boundary snapping alone misses it (woody.obj's armpit line passes through the other armpit);
 *   half an edge, not the singularities' patch radius: lines passing a 333-degree corner of face.poly at about an edge
 *   are not its copies;
 * - when a step passes closer than \f$ r \f$ to a singularity (its own one only after it went farther than \f$ 2r \f$;
 *   from a corner, none before it went farther than \f$ 2r \f$ from the corner):
 *   it then ends exactly at that singularity's position, or at the corner the singularity is merged with (only
 *   when it comes in along one of that corner's start directions, as above; otherwise it goes on);
 * - <b>slot resolution</b> (planar domains with `boundary_node_distance` > 0, i.e. the pipeline's second try; surfaces have their own, see `captures_refused`): each start direction
 *   (slot) of a singularity keeps exactly one curve. Once all are traced, a separatrix from a node X captured by a
 *   singularity along a slot (the start direction closest to its last point before the capture) when none of that
 *   singularity's separatrices ends at X (else the two are one connection traced from both ends, which the cleaning
 *   below merges) only passed by it through a hyperbolic sector: the capture is refused (`captures_refused`) and its
 *   tracing resumes there with every slot closed, so it ends at the boundary, at a corner or at the length bound.
 *   The decisions are taken on the ends as first traced. Without it, flatmesh.off's
 *   corner separatrix was captured by a +1/4 singularity along the slot of that singularity's own curve, which then
 *   touched 4 blocks;
 * - <b>missed copies</b> (planar domains, every try): a connection between singularities A and B traced from both
 *   ends of which only the copy from A was captured (by B, along start direction j), while B's separatrix along j
 *   passes A within 2 capture radii and runs on to the boundary or the length bound, staying that close to the
 *   kept copy (or within 5 % of its length): that free trace is the connection's missed copy and would run next to
 *   it, cutting a sliver block. It is dropped (`missed_copies_dropped`) and the kept copy becomes the blend of both
 *   (as for `connections_blended` below), so it arrives at B along j, when that blend stays inside the domain
 *   (flatmesh.off split 1-to-4, its bottom hole);
 * - at the length bound: the separatrix is a limit cycle. It is cut at its first crossing, after a length of
 *   10 steps, with a separatrix that is not a limit cycle or with an already cut one (or with itself), and ends
 *   there at a T-junction (the crossing point is inserted into the other polyline). If it crosses none, it is `removed`.
 *
 * <b>Cleaning</b> (Algorithm 1 of the paper). The end nodes of a separatrix are its start and end as
 * singularities or corners (boundary and T-junction ends are never shared). Separatrices with the same
 * unordered pair of end nodes form a group; within a group, the ones that cross the same set of separatrices of
 * other groups, and that run close to each other (Hausdorff distance below the larger of 3 mean edge lengths and a
 * tenth of the shorter length: two connections of the same singularities on either side of a hole are not copies),
 * are redundant copies: the one with the lowest id is kept, the others get `redundant`. A connection between
 * two nodes is usually traced from both ends, and each field line, leaving its node along a start direction, misses
 * the other node by a little and is captured by its patch from whichever side it passes, possibly tangentially on
 * the wrong side of that node's own separatrix. When of the two copies of a connection between singularities X and Y
 * (from X to Y and from Y to X) the kept one (from X) arrives further off the other's start direction than
 * \f$ 150^\circ - 360^\circ/(4-k) \f$ (30 degrees for index +1/4: one of the three 120-degree block angles there would
 * open past the 150 degrees of the block-corner test, and the singularity would lie on a block side), the kept polyline
 * becomes the blend of the two,
 * weighted by the arc-length fraction \f$ s \f$ with \f$ w(s) = 3s^2 - 2s^3 \f$, which leaves X as the first does and
 * arrives at Y as the second leaves it (`connections_blended`).
 *
 * <b>Surfaces.</b> A mesh whose points are not all at one z is a curved surface (open or closed, any genus);
 * everything above holds with these changes (internal/surface_streamline.h). Points are faces and barycentric
 * coordinates (`Separatrix::barycentric`); a step walks on the surface, straight in a face and unfolded across
 * edges (the direction keeps its angle with the edge, the transport of the Crouzeix–Raviart field), so the previous
 * direction is compared with the branches in the current face's plane, and every edge crossing is a polyline point
 * (`Separatrix::segment_faces`: each segment lies in one face). The start circle is a geodesic one (walks of length
 * \f$ r \f$ from the singularity). A streamline entering a critical patch is captured only if it comes in along one of the
 * singularity's start directions (within 25 degrees and a quarter of their spacing, heading for it within 35
 * degrees); otherwise it passes by. Cleaning runs before the limit cycles are cut (no cut ends on a redundant
 * separatrix) and also removes: a separatrix traced from both ends (each leaves along the direction the other
 * arrives along), a limit cycle that leaves along a direction another separatrix arrives along, and, where two
 * separatrices use one start direction of a singularity, the longest one whose two directions are both used twice.
 * Then each start direction (slot) must carry exactly one curve: a capture along a slot that another kept
 * separatrix holds (its own one, else the shortest arrival) is a near miss; it is refused (`captures_refused`) and
 * that tracing resumes where it was captured, capturable only along free slots, so it usually ends as a limit
 * cycle cut at a T-junction. A trace that could not walk to the singularity that captured it resumes the same way.
 * Default length bound: the larger of 3 boundary lengths and 4 square roots of the area.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, `HalfedgeListGraph`, `EdgeListGraph`; a planar mesh at one z, or a surface
 * \tparam EdgeCrossMap the cross field map of `compute_cross_field()`
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{tracing_step}
 *     \cgalParamDescription{the step \f$ h \f$ of Heun's scheme (a length)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{half the mean edge length of the face that holds the current point}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{patch_radius}
 *     \cgalParamDescription{radius \f$ r \f$ of the critical patch of every singularity (a length)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{1.5 times the mean edge length of the face holding the singularity, at most half its distance to the boundary}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{coherence_length}
 *     \cgalParamDescription{planar domains: the \f$ \varepsilon \f$ the field was computed with (give the value
 *       `compute_cross_field()` was given); a singularity closer to a corner than 1.5 times it may be merged with the corner}
 *     \cgalParamType{double}
 *     \cgalParamDefault{the mean edge length (`compute_cross_field()`'s default)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{boundary_node_distance}
 *     \cgalParamDescription{planar domains: singularities of negative index closer to the boundary than this many
 *       times their face's mean edge length become boundary nodes (see above); `retry_with_boundary_nodes()` uses 1}
 *     \cgalParamType{double}
 *     \cgalParamDefault{0 (none)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{max_separatrix_length}
 *     \cgalParamDescription{the length bound beyond which a separatrix is a limit cycle}
 *     \cgalParamType{double}
 *     \cgalParamDefault{3 times the length of the boundary}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{sharp_edge_angle}
 *     \cgalParamDescription{on a curved surface, the dihedral angle (degrees) above which an edge is a sharp feature:
 *       separatrices stop on sharp edges as on the boundary (give the value `compute_cross_field()` was given)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{60}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{feature_angle}
 *     \cgalParamDescription{on a curved surface, a sector between two sharp edges at a vertex whose angle differs from
 *       180 degrees by more than this (degrees) is a corner: a concave one (about 270) gets separatrices splitting it,
 *       as a concave boundary corner does; where a feature curve ends inside the surface, one separatrix continues it;
 *       on a planar domain, the threshold of the soft corners (a boundary vertex turning by more than half of it, see
 *       above; give the value `analyze_domain()` was given)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{edge_is_constrained_map}
 *     \cgalParamDescription{on a curved surface, further edges to treat as sharp features}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `edge_descriptor` as key type and `bool` as value type}
 *     \cgalParamDefault{no edge}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key type and `%Point_3` as value type}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \throws Invalid_input if the mesh is empty or not a triangle mesh
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
Separatrix_set<TriangleMesh>
trace_separatrices(const TriangleMesh& tm, const EdgeCrossMap& field,
                   const std::vector<Singularity<TriangleMesh> >& singularities,
                   const std::vector<Domain_corner<TriangleMesh> >& corners,
                   const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using namespace internal;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  typedef Streamline_tracer<TriangleMesh, EdgeCrossMap, VPM> Tracer;
  typedef Separatrix<TriangleMesh> Sep;
  typedef typename Sep::Point_3 Point_3;

  const VPM vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));
  if(!is_z_constant_mesh(tm, vpm)) // a curved surface: internal/surface_streamline.h
    return trace_surface_separatrices(tm, field, singularities, corners, vpm,
                                      choose_parameter(get_parameter(np, internal_np::tracing_step), 0.),
                                      choose_parameter(get_parameter(np, internal_np::patch_radius), 0.),
                                      choose_parameter(get_parameter(np, internal_np::max_separatrix_length), 0.),
                                      sharp_feature_edges(tm, vpm, np),
                                      choose_parameter(get_parameter(np, internal_np::feature_angle), 30.));
  auto ctx = std::make_shared<Tracing_context<Tracer> >(tm, field, vpm);
  const Tracer& tr = ctx->tr;

  const double fixed_step = choose_parameter(get_parameter(np, internal_np::tracing_step), 0.);
  const double fixed_patch = choose_parameter(get_parameter(np, internal_np::patch_radius), 0.);
  const double boundary_node_distance = choose_parameter(get_parameter(np, internal_np::boundary_node_distance), 0.);
  const double feature_angle = choose_parameter(get_parameter(np, internal_np::feature_angle), 30.);
  const double length_bound = choose_parameter(get_parameter(np, internal_np::max_separatrix_length), 3. * tr.boundary_length);
  if(!(fixed_step >= 0.) || !(fixed_patch >= 0.) || !(length_bound > 0.) || !(boundary_node_distance >= 0.))
    throw Invalid_input("separatrices: tracing_step, patch_radius, max_separatrix_length and boundary_node_distance must be positive");
  // the planar slot resolution and the starts of corners merged with a singularity of negative index from that
  // singularity (see below) are used with boundary nodes only, i.e. in the pipeline's second try
  // (retry_with_boundary_nodes()): on first tries that were valid they changed decompositions for the worse (the
  // bench plate7holes at its default size: 81 -> 80 % of quads above eta 0.9; Triangle's face.poly: a five-cornered
  // block)
  const bool second_try = boundary_node_distance > 0.;

  Separatrix_set<TriangleMesh> out;
  out.step = fixed_step;
  out.length_bound = length_bound;

  auto to_v2 = [](const Point_3& p) { return V2(CGAL::to_double(p.x()), CGAL::to_double(p.y())); };
  std::vector<V2> spos;
  std::vector<char> active; // strictly inside the domain
  std::vector<double> radius, capture; // start circle radius (kept inside the domain), capture radius
  for(const auto& s : singularities)
  {
    const V2 c = to_v2(s.position);
    spos.push_back(c);
    double r = fixed_patch > 0. ? fixed_patch : 1.5 * tr.face_size(s.face);
    capture.push_back(r);
    const double db = tr.distance_to_boundary(c);
    active.push_back(db > 1e-3 * tr.face_size(s.face) && tr.distance_to_domain(c) == 0.);
    r = (std::min)(r, 0.5 * db);
    radius.push_back(r);
  }
  out.patch_radius = capture;
  std::vector<V2> cpos;
  for(const auto& c : corners) cpos.push_back(to_v2(c.position));
  // a corner's singularity lies about the field's coherence length from it (the size of a singularity's core, where
  // the field turns by the corner's excess angle), not a local triangle size: the mesh is finer at the corner than
  // elsewhere (face.poly at size 5.8: a -1/4 singularity 1.25 coherence lengths below the 127-degree top corner, 1.5
  // of its face sizes, was not merged and its curves to the two walls cut three-cornered blocks)
  const double eps = choose_parameter(get_parameter(np, internal_np::coherence_length), tr.mean_edge_length);
  std::vector<double> merge_radius = capture;
  if(!(fixed_patch > 0.)) for(double& m : merge_radius) m = (std::max)(m, 1.5 * eps);
  std::vector<int> anchored;
  const std::vector<int> merged = merge_singularities_with_corners(singularities, corners, spos, cpos, merge_radius, active,
                                                                   out.corner_valence, anchored);
  out.singularity_corner = merged;
  out.cancelled_pairs = cancel_boundary_dipoles(singularities, spos, capture, merged, active);
  std::vector<char> cancelled(singularities.size(), 0);
  for(const auto& pr : out.cancelled_pairs) cancelled[pr.first] = cancelled[pr.second] = 1;
  ctx->D.merged_corner = merged;
  ctx->D.fixed_step = fixed_step;
  ctx->D.length_bound = length_bound;
  ctx->D.cpos = cpos;
  ctx->D.capture = capture;

  // ---- singularities of negative index next to a smooth part of the boundary: boundary nodes (see Wall_node)
  const std::size_t nsing = singularities.size();
  std::vector<char> wall(nsing, 0);
  std::vector<Wall_node> wnode(nsing);
  for(std::size_t k = 0; k < nsing; ++k)
  {
    const auto& S = singularities[k];
    if(S.index_quarters >= 0 || merged[k] >= 0 || cancelled[k]) continue;
    const double f = tr.face_size(S.face);
    V2 X;
    const bool soft = soft_corner_near(tr, tm, spos[k], capture[k], feature_angle, X);
    if(!soft && !(tr.distance_to_boundary(spos[k]) < boundary_node_distance * f)) continue;
    bool near_corner = false;
    for(const V2& c : cpos) if(norm(c - spos[k]) < capture[k]) near_corner = true;
    if(near_corner) continue;
    if(!wall_node_at(tr, tm, soft ? X : spos[k], 0.25 * f, wnode[k])) continue;
    wnode[k].blocks = (std::max)(1, int(std::lround(wnode[k].alpha / 90.))) - S.index_quarters;
    // a soft corner takes the singularity as a corner would (merge_singularities_with_corners()): within 1 of angle / 90
    if(soft && !(std::abs(wnode[k].alpha / 90. - wnode[k].blocks) < 1.)) continue;
    wall[k] = 1;
  }

  // ---- start directions at the corners of valence n > 1 (traced below, after the singularities' separatrices)
  std::vector<std::vector<V2> > corner_dirs(corners.size());
  std::vector<double> corner_tolerance(corners.size(), 0.);
  std::vector<double> corner_start(corners.size(), 0.), corner_alpha(corners.size(), 0.);
  std::vector<double> corner_capture(corners.size(), 0.);
  std::vector<char> valence_dropped(corners.size(), 0);
  std::vector<int> valence_before_drop(corners.size(), 0);
  for(std::size_t ci = 0; ci < corners.size(); ++ci)
  {
    const auto& C = corners[ci];
    const V2 v = cpos[ci];
    std::vector<V2> nb;
    for(auto h : halfedges_around_target(halfedge(C.vertex, tm), tm))
      if(is_border(h, tm) || is_border(opposite(h, tm), tm)) nb.push_back(to_v2(get(vpm, source(h, tm))));
    if(nb.size() != 2)
    {
      if(out.corner_valence[ci] >= 2) out.warnings.push_back("corner " + std::to_string(ci) + " is not on a single boundary fan: skipped");
      continue;
    }
    const double alpha = C.angle_degrees * CGAL_PI / 180.;
    double a0 = angle_of(nb[0] - v), a1 = angle_of(nb[1] - v);
    double ccw01 = a1 - a0; while(ccw01 < 0.) ccw01 += 2. * CGAL_PI; while(ccw01 >= 2. * CGAL_PI) ccw01 -= 2. * CGAL_PI;
    // the interior is the ccw sector of size alpha from one of the two edges
    const double start = std::abs(ccw01 - alpha) < std::abs((2. * CGAL_PI - ccw01) - alpha) ? a0 : a1;
    corner_start[ci] = start;
    corner_alpha[ci] = alpha;
    if(out.corner_valence[ci] < 2) continue;
    const double hl = tr.local_size(v);
    const int n = out.corner_valence[ci];
    for(int j = 1; j < n; ++j)
    {
      const double a = start + alpha * j / n;
      const V2 ideal(std::cos(a), std::sin(a));
      const V2 b = tr.closest_branch(v + ideal * (0.3 * hl), ideal);
      // two splitting directions on the same branch would trace the same line twice (a corner whose valence a merged
      // -1/4 singularity raised past what the field turns there, woody.obj's 214-degree crotch corner): one start
      bool same = false;
      for(const V2& d : corner_dirs[ci]) if(dot(d, b) > std::cos(CGAL_PI / 4.)) same = true;
      if(!same) corner_dirs[ci].push_back(b);
    }
    if(int(corner_dirs[ci].size()) != n - 1)
    {
      valence_dropped[ci] = 1;
      valence_before_drop[ci] = n;
      out.warnings.push_back("corner " + std::to_string(ci) + " of valence " + std::to_string(n) + ": " +
                             std::to_string(n - 1 - int(corner_dirs[ci].size())) + " start direction(s) on the same branch as another, dropped");
      out.corner_valence[ci] = int(corner_dirs[ci].size()) + 1;
    }
    corner_tolerance[ci] = (std::min)(25. * CGAL_PI / 180., 0.25 * alpha / n);
    corner_capture[ci] = 0.5 * hl;
  }
  // a corner with an anchored singularity starts nothing: its one curve is the singularity's straight one (below),
  // and an end there must come along it
  std::vector<char> corner_traced(corners.size(), 1);
  for(std::size_t k = 0; k < anchored.size(); ++k)
  {
    if(anchored[k] < 0) continue;
    const std::size_t ci = std::size_t(anchored[k]);
    if(corner_dirs[ci].size() != 1) { anchored[k] = -1; continue; } // (not on a single boundary fan)
    corner_dirs[ci][0] = unit(spos[k] - cpos[ci]);
    corner_traced[ci] = 0;
  }
  ctx->D.corner_dirs = corner_dirs;
  ctx->D.corner_tolerance = corner_tolerance;
  ctx->D.corner_start = corner_start;
  ctx->D.corner_alpha = corner_alpha;
  ctx->D.corner_capture = corner_capture;

  // ---- +1/4 singularities at sharp corners: tip nodes (see tip_node_at())
  std::vector<Tip_node> tipn(nsing);
  std::vector<char> tip(nsing, 0);
  out.singularity_tip_corner.assign(nsing, -1);
  for(std::size_t k = 0; k < nsing; ++k)
  {
    const auto& S = singularities[k];
    if(S.index_quarters != 1 || active[k] || merged[k] >= 0 || cancelled[k] || wall[k]) continue;
    int ci = -1; double bd = capture[k];
    for(std::size_t c = 0; c < cpos.size(); ++c)
      if(norm(spos[k] - cpos[c]) < bd) { bd = norm(spos[k] - cpos[c]); ci = int(c); }
    if(ci < 0 || out.corner_valence[std::size_t(ci)] != 1 || !(corner_alpha[std::size_t(ci)] > 0.)) continue;
    if(!tip_node_at(tr, cpos[std::size_t(ci)], corner_start[std::size_t(ci)], corner_alpha[std::size_t(ci)],
                    2. * tr.face_size(S.face), tipn[k]))
    {
      out.warnings.push_back("singularity " + std::to_string(k) + " at sharp corner " + std::to_string(ci) +
                             ": no room for a tip node, left on the boundary");
      continue;
    }
    tip[k] = 1;
    out.singularity_tip_corner[k] = ci;
    spos[k] = tipn[k].position;
    capture[k] = (std::min)(capture[k], 0.5 * tipn[k].depth);
    active[k] = 1; // an interior node of 3 blocks
  }
  ctx->D.capture = capture;

  std::vector<Trace> traces;

  // ---- the tracer
  auto trace = [&](Trace& T, V2 P, V2 dir, int own_singularity) { trace_streamline(tr, ctx->D, T, P, dir, own_singularity); };

  // ---- start directions at singularities
  // the radial branches of singularity k on the circle of its patch radius, or, when the circle crossed edges where
  // the field jumps and found another number than `expected`, on its detection tile's contour, along which the field
  // is continuous (`on_tile` then)
  auto start_branches = [&](std::size_t k, int expected, bool& on_tile) {
    on_tile = false;
    std::vector<double> zeros = radial_branches(tr, spos[k], radius[k], expected);
    if(int(zeros.size()) != expected)
    {
      const Tile_contour tile = critical_tile_contour(tm, vpm, singularities[k]);
      if(!tile.segments.empty())
      {
        std::vector<double> tz = tile_radial_branches(tr, spos[k], tile, expected);
        if(int(tz.size()) == expected) { zeros.swap(tz); on_tile = true; }
      }
    }
    return zeros;
  };
  std::vector<std::vector<double> > sing_zeros(singularities.size());
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    const auto& S = singularities[k];
    if(tip[k]) { for(const V2& u : tipn[k].dirs) sing_zeros[k].push_back(angle_of(u)); continue; }
    if(!active[k] && !wall[k]) continue;
    const int expected = 4 - S.index_quarters;
    bool on_tile = false;
    std::vector<double> zeros = start_branches(k, expected, on_tile);
    if(on_tile) ++out.starts_on_tile;
    if(int(zeros.size()) != expected && !wall[k]) // (a boundary node needs only its n - 1 inward ones, see below)
    {
      ++out.start_anomalies;
      out.warnings.push_back("singularity " + std::to_string(k) + " of index " + std::to_string(S.index_quarters) +
                             "/4: " + std::to_string(zeros.size()) + " radial branches found, " +
                             std::to_string(expected) + " expected");
    }
    sing_zeros[k] = zeros;
  }

  // ---- corners whose valence a merged singularity changed: their separatrices are the singularity's (for a
  // negative index, which raised the valence, on the second try only, or when its start directions were dropped:
  // restores_dropped_valence()). The corner's ideal splitting directions
  // point at the singularity next to it, where the field turns fast: the branch sampled there may run along one of
  // the corner's own edges (Triangle's A.poly: the 114-degree apex corner, with a -1/4 singularity an edge from it,
  // started down along the right leg's outer side, cutting a triangle there that the repair removed with the line,
  // leaving a five-cornered apex block), or 20-25 degrees off the singularity's own lines (face.poly's 333-degree
  // corner with a +1/4 singularity 0.8 edges from it). For each ideal direction the closest radial direction u of
  // the singularity (within half the corner's block angle) is taken, and the separatrix goes from the corner straight
  // to the point at half the patch radius from the singularity along u, then along the field, as from a boundary
  // node. The corner's ends are then judged from the singularity against the u (`corner_origin`,
  // heading_for_merged_corner()). Otherwise the corner starts as above
  std::vector<std::vector<V2> > corner_start_pts(corners.size()), corner_start_dirs(corners.size());
  std::vector<int> corner_sing(corners.size(), -1);
  std::vector<V2> corner_origin = cpos;
  for(std::size_t k = 0; k < nsing; ++k)
  {
    if(merged[k] < 0 || singularities[k].index_quarters == 0) continue;
    const std::size_t ci = std::size_t(merged[k]);
    const bool undrop = restores_dropped_valence(valence_dropped[ci] != 0, valence_before_drop[ci]);
    if(singularities[k].index_quarters < 0 && !second_try && !undrop) continue;
    if((valence_dropped[ci] && !undrop) || corner_sing[ci] >= 0 || corner_dirs[ci].empty()) continue;
    const int n = undrop ? valence_before_drop[ci] : out.corner_valence[ci];
    const int expected = 4 - singularities[k].index_quarters;
    bool on_tile = false;
    const std::vector<double> zeros = start_branches(k, expected, on_tile);
    if(int(zeros.size()) != expected) continue;
    std::vector<V2> pts, dirs;
    std::vector<char> used(zeros.size(), 0);
    for(int j = 1; j < n; ++j)
    {
      const double a = corner_start[ci] + corner_alpha[ci] * j / n;
      const V2 ideal(std::cos(a), std::sin(a));
      long best = -1; double bc = std::cos(0.5 * corner_alpha[ci] / n);
      for(std::size_t z = 0; z < zeros.size(); ++z)
      {
        const V2 u(std::cos(zeros[z]), std::sin(zeros[z]));
        if(!used[z] && dot(u, ideal) > bc) { bc = dot(u, ideal); best = long(z); }
      }
      if(best < 0) break;
      used[std::size_t(best)] = 1;
      const V2 u(std::cos(zeros[std::size_t(best)]), std::sin(zeros[std::size_t(best)]));
      double R = 0.5 * capture[k];
      for(int it = 0; it < 4; ++it, R *= 0.5)
      {
        const V2 P0 = spos[k] + u * R;
        double tb, sb; std::size_t sg;
        if(tr.distance_to_domain(P0) == 0. && !tr.first_boundary_hit(cpos[ci], P0, 1e-6, tb, sg, sb) && norm(P0 - cpos[ci]) > 0.)
        { pts.push_back(P0); dirs.push_back(u); break; }
      }
    }
    if(int(pts.size()) != n - 1) continue;
    corner_sing[ci] = int(k);
    if(undrop) { out.corner_valence[ci] = n; valence_dropped[ci] = 0; }
    corner_start_pts[ci] = pts;
    corner_start_dirs[ci] = dirs;
    corner_dirs[ci] = dirs;
    corner_origin[ci] = spos[k];
  }
  ctx->D.corner_dirs = corner_dirs;
  ctx->D.corner_origin = corner_origin;

  // ---- boundary nodes: the n - 1 start directions that point farthest into the domain, each started from the point
  // at half the patch radius from the singularity (inside the domain, seen from the boundary node without crossing
  // the boundary); otherwise the singularity stays as it was
  std::vector<V2> node_pos = spos;
  std::vector<std::vector<V2> > wall_start(nsing), wall_dir(nsing);
  std::vector<double> wall_tolerance(nsing, 0.);
  for(std::size_t k = 0; k < nsing; ++k)
  {
    if(!wall[k]) continue;
    const Wall_node& w = wnode[k];
    std::vector<std::pair<double, V2> > cand;
    for(double phi : sing_zeros[k])
    {
      const V2 u(std::cos(phi), std::sin(phi));
      cand.push_back(std::make_pair(-dot(u, w.inward), u));
    }
    std::sort(cand.begin(), cand.end(), [](const std::pair<double, V2>& a, const std::pair<double, V2>& b) { return a.first < b.first; });
    const int want = w.blocks - 1;
    bool ok = want >= 1 && int(cand.size()) >= want;
    for(int j = 0; ok && j < want; ++j)
    {
      const V2 u = cand[std::size_t(j)].second;
      if(!(dot(u, w.inward) > 0.2)) { ok = false; break; }
      bool placed = false;
      double R = 0.5 * capture[k];
      for(int it = 0; it < 4 && !placed; ++it, R *= 0.5)
      {
        const V2 P0 = spos[k] + u * R;
        double tb, sb; std::size_t sg;
        if(tr.distance_to_domain(P0) == 0. && !tr.first_boundary_hit(w.position, P0, 1e-6, tb, sg, sb))
        {
          placed = true;
          wall_start[k].push_back(P0);
          wall_dir[k].push_back(u);
        }
      }
      ok = placed;
    }
    if(!ok)
    {
      wall[k] = 0;
      wall_start[k].clear(); wall_dir[k].clear();
      out.warnings.push_back("singularity " + std::to_string(k) + " next to the boundary: not " + std::to_string(want) +
                             " start directions into the domain, left as it was");
      if(active[k] && int(sing_zeros[k].size()) != 4 - singularities[k].index_quarters) ++out.start_anomalies;
      continue;
    }
    node_pos[k] = w.position;
    wall_tolerance[k] = (std::min)(25. * CGAL_PI / 180., 0.25 * (w.alpha * CGAL_PI / 180.) / w.blocks);
    active[k] = 0; // not an interior node
  }
  out.singularity_interior = active;
  out.singularity_boundary_blocks.assign(nsing, 0);
  for(std::size_t k = 0; k < nsing; ++k)
  {
    if(wall[k]) out.singularity_boundary_blocks[k] = wnode[k].blocks;
    out.singularity_node.push_back(tr.point3(node_pos[k]));
  }
  std::vector<char> capturing = active; // a boundary node takes ends, along its start directions
  for(std::size_t k = 0; k < nsing; ++k) if(wall[k]) capturing[k] = 1;
  ctx->D.spos = node_pos;
  ctx->D.active = capturing;
  ctx->D.wall_dirs = wall_dir;
  ctx->D.wall_origin = spos;
  ctx->D.wall_tolerance = wall_tolerance;
  ctx->D.slot_dirs.assign(nsing, std::vector<V2>());
  for(std::size_t k = 0; k < nsing; ++k)
    if(active[k]) for(double phi : sing_zeros[k]) ctx->D.slot_dirs[k].push_back(V2(std::cos(phi), std::sin(phi)));

  // ---- starts at boundary nodes: from the boundary point to the start point, then along the field
  for(std::size_t k = 0; k < nsing; ++k)
    for(std::size_t j = 0; j < wall_start[k].size(); ++j)
    {
      Trace T;
      T.pts.push_back(node_pos[k]);
      T.pts.push_back(wall_start[k][j]);
      T.start_kind = Separatrix_end_kind::SINGULARITY;
      T.start_index = k;
      trace(T, wall_start[k][j], wall_dir[k][j], int(k));
      traces.push_back(T);
    }

  // ---- starts at tip nodes: two straight curves to the corner's edges, one along the field away from the corner
  for(std::size_t k = 0; k < nsing; ++k)
  {
    if(!tip[k]) continue;
    const Tip_node& t = tipn[k];
    for(std::size_t j = 0; j < 3; ++j)
    {
      Trace T;
      T.start_zero = int(j);
      T.start_kind = Separatrix_end_kind::SINGULARITY;
      T.start_index = k;
      T.pts.push_back(t.position);
      if(j < 2)
      {
        T.pts.push_back(t.feet[j]);
        T.end_kind = Separatrix_end_kind::BOUNDARY;
        T.end_index = t.feet_loop[j];
      }
      else
      {
        const V2 P0 = t.position + t.dirs[2] * capture[k];
        T.pts.push_back(P0);
        trace(T, P0, t.dirs[2], int(k));
      }
      traces.push_back(T);
    }
  }

  // ---- starts at singularities
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    if(!active[k] || tip[k]) continue;
    const V2 c = spos[k];
    // an anchored singularity: its start direction closest to its corner (within 60 degrees) is the curve to the
    // corner, along that direction for half the way, then straight to the corner (so that the blocks on either
    // side see the singularity's angles between its start directions, about 120 degrees, and not the angle of
    // the straight line), if that does not cross the boundary before the corner; else straight
    std::size_t straight = sing_zeros[k].size();
    std::vector<V2> anchor_curve;
    if(anchored[k] >= 0)
    {
      const V2 X = cpos[std::size_t(anchored[k])];
      double best = 60. * CGAL_PI / 180.;
      for(std::size_t z = 0; z < sing_zeros[k].size(); ++z)
      {
        const double phi = sing_zeros[k][z];
        const double a = std::acos((std::max)(-1., (std::min)(1., dot(V2(std::cos(phi), std::sin(phi)), unit(X - c)))));
        if(a < best) { best = a; straight = z; }
      }
      auto clear = [&](const V2& A, const V2& B) { // the segment meets the boundary at most at its end B
        double tb, sb; std::size_t segb;
        return !(tr.first_boundary_hit(A, B, 1e-9, tb, segb, sb) && tb < 1. - 1e-6);
      };
      if(straight < sing_zeros[k].size())
      {
        const double phi = sing_zeros[k][straight];
        const V2 M = c + V2(std::cos(phi), std::sin(phi)) * (0.5 * norm(X - c));
        if(clear(c, M) && clear(M, X)) anchor_curve = { c, M, X };
        else if(clear(c, X)) anchor_curve = { c, X };
        else straight = sing_zeros[k].size();
      }
      if(straight == sing_zeros[k].size())
        out.warnings.push_back("singularity " + std::to_string(k) + " anchored to corner " + std::to_string(anchored[k]) +
                               ": no start direction towards it");
    }
    for(std::size_t z = 0; z < sing_zeros[k].size(); ++z)
    {
      const double phi = sing_zeros[k][z];
      Trace T;
      T.start_zero = int(z);
      T.start_kind = Separatrix_end_kind::SINGULARITY;
      T.start_index = k;
      if(z == straight)
      {
        T.pts = anchor_curve;
        T.end_kind = Separatrix_end_kind::CORNER;
        T.end_index = std::size_t(anchored[k]);
        traces.push_back(T);
        continue;
      }
      const V2 dir(std::cos(phi), std::sin(phi));
      const double r = radius[k];
      T.pts.push_back(c);
      T.pts.push_back(c + dir * r);
      trace(T, c + dir * r, dir, int(k));
      traces.push_back(T);
    }
  }

  // ---- starts at concave corners
  for(std::size_t ci = 0; ci < corners.size(); ++ci)
    for(std::size_t j = 0; j < corner_start_pts[ci].size(); ++j)
    {
      Trace T; // from the merged singularity's side (see above)
      T.pts.push_back(cpos[ci]);
      T.pts.push_back(corner_start_pts[ci][j]);
      T.start_kind = Separatrix_end_kind::CORNER;
      T.start_index = ci;
      trace(T, corner_start_pts[ci][j], corner_start_dirs[ci][j], corner_sing[ci]);
      traces.push_back(T);
    }
  for(std::size_t ci = 0; ci < corners.size(); ++ci)
    for(const V2& dir : corner_start_pts[ci].empty() ? corner_dirs[ci] : std::vector<V2>())
    {
      if(!corner_traced[ci]) continue;
      Trace T;
      T.pts.push_back(cpos[ci]);
      T.start_kind = Separatrix_end_kind::CORNER;
      T.start_index = ci;
      trace(T, cpos[ci], dir, -1);
      traces.push_back(T);
    }

  // ---- a tip node's curve away from its corner is often the same field line as a curve that some node farther
  // along the wedge traced towards the tip (fish.poly: the eye's 233-degree corner) and that the tip node captured
  // along that direction; the two miss each other by a little and would cut a sliver between them. The captured
  // curve is the connection: the tip node's own one is dropped when it ends at no node (boundary or length bound)
  {
    std::vector<char> drop(traces.size(), 0);
    for(std::size_t k = 0; k < nsing; ++k)
    {
      if(!tip[k]) continue;
      std::size_t own_away = traces.size();
      bool arrives = false;
      for(std::size_t i = 0; i < traces.size(); ++i)
      {
        const Trace& T = traces[i];
        if(T.start_kind == Separatrix_end_kind::SINGULARITY && T.start_index == k && T.start_zero == 2) own_away = i;
        else if(T.end_kind == Separatrix_end_kind::SINGULARITY && T.end_index == k && T.pts.size() >= 2 &&
                ctx->D.slot_of(k, T.pts[T.pts.size() - 2]) == 2)
          arrives = true;
      }
      if(arrives && own_away < traces.size() && traces[own_away].end_kind != Separatrix_end_kind::SINGULARITY &&
         traces[own_away].end_kind != Separatrix_end_kind::CORNER)
        drop[own_away] = 1;
    }
    std::vector<Trace> kept;
    for(std::size_t i = 0; i < traces.size(); ++i) if(!drop[i]) kept.push_back(traces[i]);
    traces.swap(kept);
  }

  // ---- slot resolution: each start direction of a singularity keeps one curve (resolve_planar_slots())
  if(second_try) out.captures_refused = resolve_planar_slots(tr, ctx->D, traces);

  // ---- a connection's copy that missed its other end by less than two capture radii (drop_missed_connection_copies())
  out.missed_copies_dropped = drop_missed_connection_copies(tr, ctx->D, spos, capture, 2., traces);

  // ---- limit cycles: cut at the first crossing
  const double tol = 1e-9 * (std::max)(1e-300, tr.diagonal);
  std::vector<char> is_limit(traces.size(), 0), processed(traces.size(), 0), dead(traces.size(), 0);
  for(std::size_t i = 0; i < traces.size(); ++i) is_limit[i] = traces[i].end_kind == Separatrix_end_kind::LENGTH_BOUND;
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(!is_limit[i]) continue;
    ++out.limit_cycles;
    Trace& T = traces[i];
    const double hmin = fixed_step > 0. ? fixed_step : 0.5 * tr.mean_edge_length;
    double len = 0.;
    bool cut = false;
    for(std::size_t a = 0; a + 1 < T.pts.size() && !cut; ++a)
    {
      len += norm(T.pts[a + 1] - T.pts[a]);
      if(len < 10. * hmin) continue;
      double best_t = 2.; std::size_t best_j = 0, best_b = 0;
      for(std::size_t j = 0; j < traces.size(); ++j)
      {
        if(dead[j]) continue;
        if(j != i && is_limit[j] && !processed[j]) continue;
        const std::vector<V2>& Q = traces[j].pts;
        const std::size_t bmax = (j == i) ? (a >= 3 ? a - 2 : 0) : Q.size() - 1;
        for(std::size_t b = 0; b < bmax && b + 1 < Q.size(); ++b)
        {
          double t, s;
          if(!segment_intersection(T.pts[a], T.pts[a + 1], Q[b], Q[b + 1], t, s)) continue;
          if(t <= 1e-12) continue;
          const V2 X = T.pts[a] + (T.pts[a + 1] - T.pts[a]) * t;
          if(norm(X - Q.front()) < tol || norm(X - Q.back()) < tol) continue;
          if(t < best_t) { best_t = t; best_j = j; best_b = b; }
        }
      }
      if(best_t <= 1.)
      {
        const V2 X = T.pts[a] + (T.pts[a + 1] - T.pts[a]) * best_t;
        std::vector<V2>& Q = traces[best_j].pts;
        T.pts.resize(a + 1);
        T.pts.push_back(X);
        if(best_j != i) Q.insert(Q.begin() + best_b + 1, X);
        else T.pts.insert(T.pts.begin() + best_b + 1, X); // self crossing: best_b < a
        T.end_kind = Separatrix_end_kind::T_JUNCTION;
        T.end_index = best_j;
        cut = true;
      }
    }
    processed[i] = 1;
    if(cut) ++out.limit_cycles_cut;
    else { ++out.limit_cycles_removed; dead[i] = 1; }
  }

  // ---- conversion
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    Sep s;
    s.id = i;
    // drop repeated points
    std::vector<V2> p;
    for(const V2& q : traces[i].pts) if(p.empty() || q != p.back()) p.push_back(q);
    fill_separatrix_geometry(tr, s, p);
    traces[i].pts = p;
    s.start_kind = traces[i].start_kind; s.start_index = traces[i].start_index;
    s.end_kind = traces[i].end_kind; s.end_index = traces[i].end_index;
    s.limit_cycle = is_limit[i] != 0;
    s.removed = dead[i] != 0;
    out.separatrices.push_back(s);
  }
  out.traced = out.separatrices.size();

  // ---- cleaning (Algorithm 1)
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
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(dead[i]) continue;
    for(std::size_t j = 0; j < traces.size(); ++j)
    {
      if(j == i || dead[j]) continue;
      if(polylines_cross(traces[i].pts, traces[j].pts, 1e-7 * tr.diagonal))
        out.separatrices[i].crossed.push_back(j);
    }
  }
  std::vector<long> reverse_copy(traces.size(), -1); // per kept separatrix: its copy traced from the other end, or -1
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
        const double copy_distance =
          (std::max)(3. * tr.mean_edge_length, 0.1 * (std::min)(out.separatrices[ids[a]].length, out.separatrices[ids[b]].length));
        if(!out.separatrices[ids[b]].redundant && sets[a] == sets[b] &&
           hausdorff(traces[ids[a]].pts, traces[ids[b]].pts) < copy_distance)
        {
          out.separatrices[ids[b]].redundant = true; // ids are increasing: the lower id is kept
          const Trace &A = traces[ids[a]], &B = traces[ids[b]];
          const bool loop = A.start_kind == A.end_kind && A.start_index == A.end_index;
          if(!loop && B.start_kind == A.end_kind && B.start_index == A.end_index && reverse_copy[ids[a]] < 0)
            reverse_copy[ids[a]] = long(ids[b]);
        }
      }
    }
  }
  // a connection traced from both ends whose kept copy arrives at the other end's singularity further off its start
  // direction than that singularity takes (arrival_slack()): the kept polyline becomes the blend of the two copies
  // (blend_connection()), which leaves and arrives along the start directions. The kept copy leaves its own
  // singularity along a start direction anyway, so how the other copy arrives there does not matter (woody.obj's
  // head: the kept copy arrived more than 30 degrees off and left singularity 9 on a block side, the other arrives well)
  auto too_far_off = [&](const Trace& a, const Trace& b) {
    return a.end_kind == Separatrix_end_kind::SINGULARITY && a.pts.size() >= 3 && b.pts.size() >= 2 &&
           arrival_deviation(a, b) > arrival_slack(singularities[a.end_index].index_quarters);
  };
  for(std::size_t i = 0; i < traces.size(); ++i)
  {
    if(reverse_copy[i] < 0) continue;
    const std::size_t j = std::size_t(reverse_copy[i]);
    if(!too_far_off(traces[i], traces[j])) continue;
    traces[i].pts = blend_connection(traces[i].pts, traces[j].pts);
    fill_separatrix_geometry(tr, out.separatrices[i], traces[i].pts);
    ++out.connections_blended;
  }
  out.update_counts();

  // continuation past a singularity end (used by the triangular-block repair); keeps the mesh by reference
  std::shared_ptr<Tracing_context<Tracer> > keep = ctx;
  // a new trace `T` into `sp`: its polyline without repeated points, the faces it crosses, its end
  auto store = [](const Tracer& tr, const Trace& T, Separatrix<TriangleMesh>& sp) {
    std::vector<V2> p;
    for(const V2& q : T.pts) if(p.empty() || q != p.back()) p.push_back(q);
    if(p.size() < 2) return false;
    fill_separatrix_geometry(tr, sp, p);
    sp.end_kind = T.end_kind;
    sp.end_index = T.end_index;
    return true;
  };
  out.continue_tracing = [keep, store](Separatrix<TriangleMesh>& sp) -> bool
  {
    if(sp.end_kind != Separatrix_end_kind::SINGULARITY || sp.points.size() < 3) return false;
    Trace T;
    for(const auto& q : sp.points) T.pts.push_back(V2(CGAL::to_double(q.x()), CGAL::to_double(q.y())));
    T.pts.pop_back();
    const V2 P = T.pts.back();
    const V2 dir = unit(P - T.pts[T.pts.size() - 2]);
    T.start_kind = sp.start_kind; T.start_index = sp.start_index;
    trace_streamline(keep->tr, keep->D, T, P, dir, int(sp.end_index));
    if(T.end_kind == Separatrix_end_kind::LENGTH_BOUND) return false;
    return store(keep->tr, T, sp);
  };
  // field lines of the cut rule (non-disk blocks, see build_block_decomposition()); keeps the mesh by reference
  out.trace_planar_cut = [keep, store](double x, double y, double dx, double dy, Separatrix<TriangleMesh>& cut) -> bool
  {
    const V2 P(x, y), ideal = unit(V2(dx, dy));
    const V2 dir = keep->tr.closest_branch(P + ideal * (0.3 * keep->tr.local_size(P)), ideal);
    Trace T;
    T.pts.push_back(P);
    T.start_kind = Separatrix_end_kind::BOUNDARY;
    T.start_index = 0;
    trace_streamline(keep->tr, keep->D, T, P, dir, -1);
    if(T.end_kind != Separatrix_end_kind::BOUNDARY || !store(keep->tr, T, cut)) return false;
    cut.start_kind = Separatrix_end_kind::BOUNDARY;
    cut.cut = true;
    return true;
  };
  return out;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_SEPARATRICES_H
