// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_DOMAIN_ANALYSIS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_DOMAIN_ANALYSIS_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <optional>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief a boundary vertex where the boundary turns by more than the feature angle.
 *
 * \tparam TriangleMesh the mesh type; `Point_3` is the value type of its internal vertex point map
 */
template <class TriangleMesh>
struct Domain_corner
{
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::property_traits<
    typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type Point_3;

  vertex_descriptor vertex;  ///< the corner vertex
  Point_3 position;          ///< its position
  double angle_degrees;      ///< interior angle: sum of the angles at the vertex of its incident faces (one fan)
  int ideal_valence;         ///< number of quads the corner should get: `max(1, round(angle_degrees / 90))`
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief counts, measures and corners of a triangulated domain, as computed by `analyze_domain()`.
 *
 * \tparam TriangleMesh the mesh type
 */
template <class TriangleMesh>
struct Domain_analysis
{
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;

  std::size_t vertices = 0;             ///< number of vertices
  std::size_t edges = 0;                ///< number of edges
  std::size_t faces = 0;                ///< number of faces
  std::size_t boundary_edges = 0;       ///< number of edges with a border halfedge
  std::size_t boundary_loops = 0;       ///< number of cycles of border halfedges
  std::size_t connected_components = 0; ///< number of connected components (an isolated vertex is one)
  int euler_characteristic = 0;         ///< `vertices - edges + faces`
  double area = 0;                      ///< total area of the faces
  double boundary_length = 0;           ///< total length of the boundary edges
  /// one border halfedge per boundary loop, in the order of the halfedge iteration
  std::vector<halfedge_descriptor> boundary_loop_halfedges;
  /// the corners, loop by loop, each loop walked from its halfedge in `boundary_loop_halfedges`
  std::vector<Domain_corner<TriangleMesh> > corners;

  /// \brief returns \f$ \sum_c (2 - n_c) \f$ over the corners, with \f$ n_c \f$ the ideal valence:
  /// the corners' share of the Poincaré–Hopf count, in quarter turns (a 90 degree corner gives +1, a
  /// 270 degree one -1; the interior singularities of an aligned cross field sum to
  /// `euler_characteristic - corner_index_quarters() / 4.`).
  int corner_index_quarters() const
  {
    int s = 0;
    for(const Domain_corner<TriangleMesh>& c : corners) s += 2 - c.ideal_valence;
    return s;
  }
};

namespace internal {
namespace domain_analysis {

inline std::array<double, 3> sub3(const std::array<double, 3>& a, const std::array<double, 3>& b)
{ return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline std::array<double, 3> cross3(const std::array<double, 3>& a, const std::array<double, 3>& b)
{ return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}}; }
inline double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b)
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm3(const std::array<double, 3>& a) { return std::sqrt(dot3(a, a)); }

template <class Point>
std::array<double, 3> to_array3(const Point& p)
{ return {{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}}; }

// angle between u and v in [0, pi], stable for small and large angles
inline double angle_between(const std::array<double, 3>& u, const std::array<double, 3>& v)
{ return std::atan2(norm3(cross3(u, v)), dot3(u, v)); }

// the vector area of a face (half the sum of the cross products of a fan): its norm is the area of
// a planar polygon, its direction the face normal (counterclockwise orientation)
template <class TM, class VPM>
std::array<double, 3> face_vector_area(typename boost::graph_traits<TM>::face_descriptor f, const TM& tm, VPM vpm)
{
  std::array<double, 3> n = {{0, 0, 0}};
  const typename boost::graph_traits<TM>::halfedge_descriptor h0 = halfedge(f, tm);
  const std::array<double, 3> p0 = to_array3(get(vpm, source(h0, tm)));
  for(auto h : halfedges_around_face(h0, tm))
  {
    const std::array<double, 3> c = cross3(sub3(to_array3(get(vpm, source(h, tm))), p0),
                                           sub3(to_array3(get(vpm, target(h, tm))), p0));
    for(int k = 0; k < 3; ++k) n[k] += 0.5 * c[k];
  }
  return n;
}

} // namespace domain_analysis

// the kernel of a Plane_frame: `K`, or the kernel of the points of `VPM` when `K` is `CGAL::Default`
template <class K, class VPM>
struct Frame_kernel { typedef K type; };
template <class VPM>
struct Frame_kernel<CGAL::Default, VPM>
{ typedef typename CGAL::Kernel_traits<typename boost::property_traits<VPM>::value_type>::Kernel type; };

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 *
 * \brief counts the elements, boundary loops and connected components of `tm`, measures its area and
 * boundary, and finds its boundary corners.
 *
 * The interior angle at a boundary vertex is the sum of the angles at that vertex of its incident faces
 * (one fan of faces between two border edges), so it is meaningful on curved surfaces too. A boundary
 * vertex is a corner when its turning angle \f$ |180^\circ - \textrm{angle}| \f$ exceeds the feature angle.
 * A vertex where the boundary touches itself has one fan, and may be one corner, per border halfedge.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, `EdgeListGraph` and `HalfedgeListGraph`
 * \tparam NamedParameters a sequence of \ref bgl_namedparameters "Named Parameters"
 *
 * \param tm the mesh (triangles, or polygons that are convex at the boundary vertices)
 * \param np an optional sequence of \ref bgl_namedparameters "Named Parameters" among the ones listed below
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{feature_angle}
 *     \cgalParamDescription{the turning angle, in degrees, above which a boundary vertex is a corner}
 *     \cgalParamType{double}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `boost::graph_traits<TriangleMesh>::%vertex_descriptor`
 *                    as key type and the point type of `Domain_corner` as value type}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \return the counts, measures and corners
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Domain_analysis<TriangleMesh> analyze_domain(const TriangleMesh& tm,
                                             const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename CGAL::GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = choose_parameter(get_parameter(np, internal_np::vertex_point),
                                   get_const_property_map(CGAL::vertex_point, tm));
  const double feature_angle = choose_parameter(get_parameter(np, internal_np::feature_angle), 30.);

  Domain_analysis<TriangleMesh> result;
  auto point = [&](vertex_descriptor v) { return internal::domain_analysis::to_array3(get(vpm, v)); };

  // counts and a dense vertex index for the union-find
  auto vindex = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm);
  for(vertex_descriptor v : vertices(tm)) put(vindex, v, result.vertices++);
  std::vector<std::size_t> parent(result.vertices);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&parent](std::size_t i)
  {
    while(parent[i] != i) { parent[i] = parent[parent[i]]; i = parent[i]; }
    return i;
  };
  for(auto e : edges(tm))
  {
    ++result.edges;
    const halfedge_descriptor h = halfedge(e, tm);
    const std::size_t a = find(get(vindex, source(h, tm))), b = find(get(vindex, target(h, tm)));
    if(a != b) parent[std::max(a, b)] = std::min(a, b);
    if(is_border(h, tm) || is_border(opposite(h, tm), tm))
    {
      ++result.boundary_edges;
      result.boundary_length += internal::domain_analysis::norm3(internal::domain_analysis::sub3(point(target(h, tm)), point(source(h, tm))));
    }
  }
  for(auto f : faces(tm))
  {
    ++result.faces;
    result.area += internal::domain_analysis::norm3(internal::domain_analysis::face_vector_area(f, tm, vpm));
  }
  for(std::size_t i = 0; i < parent.size(); ++i)
    if(find(i) == i) ++result.connected_components;
  result.euler_characteristic =
    static_cast<int>(result.vertices) - static_cast<int>(result.edges) + static_cast<int>(result.faces);

  // boundary loops and corners
  auto visited = get(CGAL::dynamic_halfedge_property_t<bool>(), tm);
  for(halfedge_descriptor h : halfedges(tm)) put(visited, h, false);
  for(halfedge_descriptor h0 : halfedges(tm))
  {
    if(!is_border(h0, tm) || get(visited, h0)) continue;
    ++result.boundary_loops;
    result.boundary_loop_halfedges.push_back(h0);
    halfedge_descriptor b = h0;
    do
    {
      put(visited, b, true);
      // the fan of faces at s = source(b), from the face of opposite(b) to the next border edge
      const vertex_descriptor s = source(b, tm);
      const std::array<double, 3> ps = point(s);
      double angle = 0;
      bool has_face = false;
      halfedge_descriptor g = opposite(b, tm);   // target(g) == s
      for(std::size_t guard = 0; !is_border(g, tm) && guard <= result.edges; ++guard)
      {
        has_face = true;
        const halfedge_descriptor n = next(g, tm);   // s -> w
        angle += internal::domain_analysis::angle_between(internal::domain_analysis::sub3(point(source(g, tm)), ps),
                                         internal::domain_analysis::sub3(point(target(n, tm)), ps));
        g = opposite(n, tm);
      }
      const double degrees = angle * 180. / CGAL_PI;
      if(has_face && std::abs(180. - degrees) > feature_angle)
      {
        Domain_corner<TriangleMesh> c;
        c.vertex = s;
        c.position = get(vpm, s);
        c.angle_degrees = degrees;
        c.ideal_valence = std::max(1, static_cast<int>(std::lround(degrees / 90.)));
        result.corners.push_back(c);
      }
      b = next(b, tm);
    }
    while(b != h0);
  }
  return result;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief an orthonormal frame of a plane in 3D: `origin` and `u`, `v` span the plane, `normal = u x v`.
 *
 * \tparam K a CGAL kernel whose number type converts to `double`
 */
template <class K>
struct Plane_frame
{
  typedef typename K::Point_3 Point_3;
  typedef typename K::Vector_3 Vector_3;

  Point_3 origin;   ///< a point of the plane (the one closest to the coordinate origin)
  Vector_3 u;       ///< first unit vector of the plane
  Vector_3 v;       ///< second unit vector of the plane
  Vector_3 normal;  ///< unit normal

  /// returns the in-plane coordinates of `p` as `(x, y, 0)` (its distance to the plane is dropped)
  Point_3 to_plane(const Point_3& p) const
  {
    const Vector_3 d = p - origin;
    return Point_3(d * u, d * v, 0);
  }
  /// returns the 3D point of the in-plane coordinates `(p.x(), p.y())`, offset by `p.z()` along the normal
  Point_3 from_plane(const Point_3& p) const
  {
    return origin + p.x() * u + p.y() * v + p.z() * normal;
  }
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 *
 * \brief returns the plane of `tm` if all its vertices lie within `relative_tolerance` times the diagonal of
 * its bounding box of one plane, and no value otherwise (also when `tm` has no face of positive area).
 *
 * The normal is the direction of the area-weighted sum of the face normals (exact for a planar, consistently
 * oriented mesh; when that sum vanishes, the normal of the largest face is used), so the faces are
 * counterclockwise in the frame `(u, v)` when the mesh is consistently oriented. `u` is the projection of the
 * x axis on the plane (of the y axis when the normal is close to the x axis): a mesh in the plane z = 0 with
 * counterclockwise faces gets the identity frame, so `to_plane()` leaves its points unchanged.
 *
 * \tparam Kernel the kernel of the frame; by default, the kernel of the point type of `vpm`
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam VertexPointMap a model of `ReadablePropertyMap` with `boost::graph_traits<TriangleMesh>::%vertex_descriptor`
 *         as key type and a kernel's `Point_3` as value type
 *
 * \param tm the mesh
 * \param vpm its vertex point map
 * \param relative_tolerance the largest distance to the plane, as a fraction of the bounding-box diagonal
 */
template <class Kernel = CGAL::Default, class TriangleMesh, class VertexPointMap>
std::optional<Plane_frame<typename internal::Frame_kernel<Kernel, VertexPointMap>::type> >
detect_plane(const TriangleMesh& tm, VertexPointMap vpm, double relative_tolerance = 1e-9)
{
  typedef typename internal::Frame_kernel<Kernel, VertexPointMap>::type K;
  typedef std::array<double, 3> A;

  std::size_t nv = 0;
  A centroid = {{0, 0, 0}}, lo = {{0, 0, 0}}, hi = {{0, 0, 0}};
  for(auto v : vertices(tm))
  {
    const A p = internal::domain_analysis::to_array3(get(vpm, v));
    for(int k = 0; k < 3; ++k)
    {
      centroid[k] += p[k];
      lo[k] = (nv == 0) ? p[k] : std::min(lo[k], p[k]);
      hi[k] = (nv == 0) ? p[k] : std::max(hi[k], p[k]);
    }
    ++nv;
  }
  if(nv == 0) return std::nullopt;
  for(int k = 0; k < 3; ++k) centroid[k] /= double(nv);

  A sum = {{0, 0, 0}}, largest = {{0, 0, 0}};
  double total = 0, largest_area = 0;
  for(auto f : faces(tm))
  {
    const A n = internal::domain_analysis::face_vector_area(f, tm, vpm);
    const double a = internal::domain_analysis::norm3(n);
    for(int k = 0; k < 3; ++k) sum[k] += n[k];
    total += a;
    if(a > largest_area) { largest_area = a; largest = n; }
  }
  if(!(largest_area > 0)) return std::nullopt;
  // a sum of normals much shorter than the total area means inconsistent orientations (or a closed surface)
  constexpr double cancellation_threshold = 1e-6;
  A n = internal::domain_analysis::norm3(sum) > cancellation_threshold * total ? sum : largest;
  const double len = internal::domain_analysis::norm3(n);
  for(int k = 0; k < 3; ++k) n[k] /= len;

  const double diagonal = internal::domain_analysis::norm3(internal::domain_analysis::sub3(hi, lo));
  const double tolerance = relative_tolerance * diagonal;
  for(auto v : vertices(tm))
    if(std::abs(internal::domain_analysis::dot3(internal::domain_analysis::sub3(internal::domain_analysis::to_array3(get(vpm, v)), centroid), n)) > tolerance)
      return std::nullopt;

  const A axis = std::abs(n[0]) < 0.9 ? A{{1, 0, 0}} : A{{0, 1, 0}};
  A u = internal::domain_analysis::sub3(axis, A{{internal::domain_analysis::dot3(axis, n) * n[0], internal::domain_analysis::dot3(axis, n) * n[1], internal::domain_analysis::dot3(axis, n) * n[2]}});
  const double ul = internal::domain_analysis::norm3(u);
  for(int k = 0; k < 3; ++k) u[k] /= ul;
  const A w = internal::domain_analysis::cross3(n, u);
  const double offset = internal::domain_analysis::dot3(centroid, n);

  Plane_frame<K> frame;
  frame.origin = typename K::Point_3(offset * n[0], offset * n[1], offset * n[2]);
  frame.u = typename K::Vector_3(u[0], u[1], u[2]);
  frame.v = typename K::Vector_3(w[0], w[1], w[2]);
  frame.normal = typename K::Vector_3(n[0], n[1], n[2]);
  return frame;
}

/// \ingroup PkgCrossFieldQuadMeshingDomain
/// \brief same as `detect_plane(tm, get(CGAL::vertex_point, tm), 1e-9)`.
template <class Kernel = CGAL::Default, class TriangleMesh>
auto detect_plane(const TriangleMesh& tm)
{
  return detect_plane<Kernel>(tm, get(CGAL::vertex_point, tm));
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief replaces each vertex position `p` of `tm` by `frame.to_plane(p)` (in-plane coordinates, z = 0).
 *
 * \tparam TriangleMesh a model of `VertexListGraph`
 * \tparam VertexPointMap a model of `ReadWritePropertyMap` with `K::Point_3` as value type
 */
template <class TriangleMesh, class VertexPointMap, class K>
void transform_to_plane(TriangleMesh& tm, VertexPointMap vpm, const Plane_frame<K>& frame)
{
  for(auto v : vertices(tm)) put(vpm, v, frame.to_plane(get(vpm, v)));
}

/// \ingroup PkgCrossFieldQuadMeshingDomain
/// \brief same as `transform_to_plane(tm, get(CGAL::vertex_point, tm), frame)`.
template <class TriangleMesh, class K>
void transform_to_plane(TriangleMesh& tm, const Plane_frame<K>& frame)
{
  transform_to_plane(tm, get(CGAL::vertex_point, tm), frame);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingDomain
 * \brief replaces each vertex position `p` of `tm` (in-plane coordinates) by `frame.from_plane(p)`.
 *
 * \tparam TriangleMesh a model of `VertexListGraph`
 * \tparam VertexPointMap a model of `ReadWritePropertyMap` with `K::Point_3` as value type
 */
template <class TriangleMesh, class VertexPointMap, class K>
void transform_from_plane(TriangleMesh& tm, VertexPointMap vpm, const Plane_frame<K>& frame)
{
  for(auto v : vertices(tm)) put(vpm, v, frame.from_plane(get(vpm, v)));
}

/// \ingroup PkgCrossFieldQuadMeshingDomain
/// \brief same as `transform_from_plane(tm, get(CGAL::vertex_point, tm), frame)`.
template <class TriangleMesh, class K>
void transform_from_plane(TriangleMesh& tm, const Plane_frame<K>& frame)
{
  transform_from_plane(tm, get(CGAL::vertex_point, tm), frame);
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_DOMAIN_ANALYSIS_H
