// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_SINGULARITIES_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_SINGULARITIES_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/internal/edge_frames.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief a singularity of a cross field: a zero of \f$ U = e^{4i\theta} \f$ of non-zero winding.
 */
template <class TriangleMesh>
struct Singularity
{
  typedef typename boost::property_traits<typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type Point_3;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;

  Point_3 position;        ///< the zero of the linear interpolant in `face` (clamped into the tile that holds the winding)
  int index_quarters = 0;  ///< winding of \f$ U \f$: +1 for index +1/4 (a valence-3 vertex of the quad mesh), -1 for -1/4 (valence 5)
  double index() const { return index_quarters / 4.; } ///< the index \f$ k/4 \f$
  face_descriptor face;    ///< a face containing `position`
  std::vector<face_descriptor> critical_faces; ///< the faces that meet the tile holding the winding
  bool on_boundary = false; ///< the winding was measured on the star of a border vertex
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief the two numbers that the indices of a boundary-aligned cross field must add up to.
 */
struct Index_budget
{
  int euler_characteristic = 0;   ///< \f$ \chi = V - E + F \f$
  int corner_share_quarters = 0;  ///< \f$ \sum_c (2 - n_c) \f$ over the border vertices (0 for a smooth border vertex)
  int number_of_corners = 0;      ///< border vertices whose turning angle exceeds `feature_angle`
  /// \f$ \chi - \sum_c (2 - n_c)/4 \f$
  double expected_index_sum() const { return euler_characteristic - corner_share_quarters / 4.; }
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief the result of `check_poincare_hopf()`.
 */
struct Poincare_hopf_check
{
  double sum_of_indices = 0.; ///< sum of `Singularity::index()`
  double expected = 0.;       ///< \f$ \chi - \sum_c (2 - n_c)/4 + w/4 \f$
  int boundary_turning_quarters = 0; ///< \f$ w \f$, see `boundary_turning_quarters()` (0 for a strongly aligned field)
  bool holds = false;         ///< the two agree
};

namespace internal {

// Number of quads a border vertex should get: a border vertex is a corner when its turning angle
// |180 - interior| exceeds feature_angle (degrees), and then n_c = max(1, round(interior / 90));
// otherwise n_c = 2 (a smooth border point, share 0). Same rule as analyze_domain().
inline int ideal_border_valence(double interior_angle_radians, double feature_angle_degrees)
{
  const double deg = interior_angle_radians * 180. / CGAL_PI;
  if(std::abs(180. - deg) > feature_angle_degrees)
    return (std::max)(1, static_cast<int>(std::lround(deg / 90.)));
  return 2;
}

template <class TM, class VPM>
double vertex_angle_sum(const TM& tm, typename boost::graph_traits<TM>::vertex_descriptor v, const VPM& vpm)
{
  double s = 0.;
  for(auto h : halfedges_around_target(halfedge(v, tm), tm))
  {
    if(is_border(h, tm)) continue;
    const Vec3 p = to_vec3(get(vpm, v));
    const Vec3 a = to_vec3(get(vpm, source(h, tm))) - p;
    const Vec3 b = to_vec3(get(vpm, target(next(h, tm), tm))) - p;
    s += std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return s;
}

template <class TM>
bool is_border_vertex(const TM& tm, typename boost::graph_traits<TM>::vertex_descriptor v)
{
  for(auto h : halfedges_around_target(halfedge(v, tm), tm))
    if(is_border(h, tm) || is_border(opposite(h, tm), tm))
      return true;
  return false;
}

// arg(a / b) in (-pi, pi], computed without a division (0 rather than NaN when a value vanishes)
inline double arg_ratio(const std::complex<double>& a, const std::complex<double>& b)
{
  return std::arg(a * std::conj(b));
}

// Barycentric coordinates (v0, v1, v2 order) of the zero of the CR interpolant of U in its face:
// sum_k U_k (1 - 2 w_opp(k)) = 0 and w0 + w1 + w2 = 1, i.e. 2 sum_i W_i w_i = S with W_i the value
// on the edge opposite v_i and S = U0 + U1 + U2. Returns false if the system is singular.
inline bool cr_zero(const std::array<std::complex<double>, 3>& U, std::array<double, 3>& w)
{
  const std::complex<double> W[3] = { U[1], U[2], U[0] }; // opposite v0, v1, v2
  const std::complex<double> S = U[0] + U[1] + U[2];
  Eigen::Matrix3d M;
  Eigen::Vector3d r(S.real(), S.imag(), 1.);
  for(int i = 0; i < 3; ++i)
  {
    M(0, i) = 2. * W[i].real();
    M(1, i) = 2. * W[i].imag();
    M(2, i) = 1.;
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if(!lu.isInvertible()) return false;
  const Eigen::Vector3d s = lu.solve(r);
  if(!s.allFinite()) return false;
  w = { s[0], s[1], s[2] };
  return true;
}

// How far w is outside the region { w_i >= 0 } intersected with { w_c >= lo } (c = corner or -1).
inline double region_violation(const std::array<double, 3>& w, int c, double lo)
{
  double v = 0.;
  for(int i = 0; i < 3; ++i) v += (std::max)(0., -w[i]);
  if(c >= 0) v += (std::max)(0., lo - w[c]);
  return v;
}

// Clamps w into { w_i >= 0, sum = 1 } and, for a corner c, into { w_c >= 1/2 } (the corner triangle).
inline std::array<double, 3> clamp_to_region(std::array<double, 3> w, int c)
{
  double s = 0.;
  for(int i = 0; i < 3; ++i) { w[i] = (std::max)(0., w[i]); s += w[i]; }
  if(s <= 0.) w = { 1. / 3., 1. / 3., 1. / 3. };
  else for(int i = 0; i < 3; ++i) w[i] /= s;
  if(c >= 0 && w[c] < 0.5)
  {
    // move towards the corner: w <- (w + t e_c) / (1 + t) with w_c = 1/2
    const double t = (0.5 - w[c]) / 0.5;
    for(int i = 0; i < 3; ++i) w[i] /= (1. + t);
    w[c] += t / (1. + t);
  }
  return w;
}

// The turning of a cross field relative to the border at the border vertex v: u_e = e^{4i delta_e},
// delta_e the angle of a branch from the edge e (its value in its own edge frame; the halfedge
// orientation does not matter, 4 pi being a multiple of 2 pi), so 4 (delta_out - delta_in) is the
// principal argument of u_out / u_in, "in" and "out" in the order of the border cycle with the domain
// on the left. 0 for a strongly aligned field (u_e = 1), and for a vertex on several border cycles.
template <class TM, class FieldMap>
double border_turning_at(const TM& tm, typename boost::graph_traits<TM>::vertex_descriptor v, const FieldMap& field)
{
  typedef typename boost::graph_traits<TM>::halfedge_descriptor halfedge_descriptor;
  halfedge_descriptor hb = boost::graph_traits<TM>::null_halfedge();
  int cycles = 0;
  for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm), tm))
    if(is_border(h, tm)) { hb = h; ++cycles; }
  if(cycles != 1) return 0.;
  // border halfedges run with the domain on their right: hb enters v, next(hb) leaves it, so
  // with the domain on the left the cycle comes along edge(next(hb)) and leaves along edge(hb)
  const std::complex<double> u_in(get(field, edge(next(hb, tm), tm))), u_out(get(field, edge(hb, tm)));
  return arg_ratio(u_out, u_in);
}

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief returns the winding number \f$ w \f$ of a cross field relative to the border of `tm`, in
 * quarter turns: along each border cycle (the domain on its left), the turning of \f$ u_e = e^{4i\delta_e} \f$,
 * \f$ \delta_e \f$ the angle of a branch from the border edge \f$ e \f$, summed over the vertices as
 * \f$ 4(\delta_{out} - \delta_{in}) \in (-\pi, \pi] \f$ and divided by \f$ 2\pi \f$.
 *
 * It is 0 for a field aligned with the border (`Boundary_condition::STRONG`). A weakly aligned
 * field (`Boundary_condition::WEAK`) may rotate along the border: with a small penalty, e.g., the
 * field of a disk may be almost constant, without any singularity, and turn by \f$ -2\pi \f$ relative to
 * the tangent, \f$ w = -4 \f$. The Poincaré–Hopf identity then reads
 * \f$ \sum \text{indices} = \chi - \sum_c (2 - n_c)/4 + w/4 \f$.
 */
template <class TriangleMesh, class EdgeCrossMap>
int boundary_turning_quarters(const TriangleMesh& tm, const EdgeCrossMap& cross_field)
{
  double s = 0.;
  for(auto v : vertices(tm))
    if(halfedge(v, tm) != boost::graph_traits<TriangleMesh>::null_halfedge() && internal::is_border_vertex(tm, v))
      s += internal::border_turning_at(tm, v, cross_field);
  return int(std::lround(s / (2. * CGAL_PI)));
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief computes the Euler characteristic of `tm` and the share of its border corners
 * (the right-hand side of the Poincaré–Hopf identity for a boundary-aligned cross field).
 *
 * The interior angle of a border vertex is the sum of the corner angles of its faces; it is a
 * corner when its turning angle \f$ |180° - \text{angle}| \f$ exceeds `feature_angle`, and then
 * gets \f$ n_c = \max(1, \text{round}(\text{angle}/90°)) \f$ quads.
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{feature_angle}
 *     \cgalParamDescription{turning angle (degrees) above which a border vertex is a corner}
 *     \cgalParamType{double}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key type and `%Point_3` as value type}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Index_budget index_budget(const TriangleMesh& tm, const NamedParameters& np = parameters::default_values())
{
  const auto vpm = internal::cfqm_vertex_point_map(tm, np);
  const double feature_angle = parameters::choose_parameter(parameters::get_parameter(np, internal_np::feature_angle), 30.);
  Index_budget b;
  long nv = 0, ne = 0, nf = 0;
  for(auto v : vertices(tm))
  {
    ++nv;
    if(halfedge(v, tm) == boost::graph_traits<TriangleMesh>::null_halfedge() || !internal::is_border_vertex(tm, v))
      continue;
    const int n = internal::ideal_border_valence(internal::vertex_angle_sum(tm, v, vpm), feature_angle);
    if(n != 2) ++b.number_of_corners; // (a corner with n_c = 2 shares 0 either way)
    b.corner_share_quarters += 2 - n;
  }
  for(auto e : edges(tm)) { (void)e; ++ne; }
  for(auto f : faces(tm)) { (void)f; ++nf; }
  b.euler_characteristic = int(nv - ne + nf);
  return b;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief finds the singularities of a cross field computed by `compute_cross_field()`.
 *
 * The surface is tiled so that no zero is missed or counted twice: each triangle is cut by the
 * segments joining its edge midpoints into a middle triangle and three corner triangles, and the
 * corner triangles around a vertex form its star. The winding of \f$ U \f$ is exact on each tile:
 * on a midpoint segment the CR interpolant is linear, so its argument changes by the principal
 * argument of the ratio of the end values, both taken in the frame of the face that holds the
 * segment. Around a vertex star the frames change from face to face; adding \f$ 4\times \f$ the
 * angle defect (holonomy of the connection) turns the sum into an integer. On a border vertex the
 * star is closed along the two border half-edges with the aligned values, and the winding is
 * counted relative to the corner's expected share \f$ n_c \f$; a weakly aligned field's turning
 * relative to the border between the two border edges is added, so that the count stays exact.
 * Hence, exactly, \f$ \sum \text{indices} = \chi - \sum_c (2 - n_c)/4 + w/4 \f$ (`check_poincare_hopf()`),
 * \f$ w \f$ the field's turning along the border (`boundary_turning_quarters()`, 0 for a strongly aligned field).
 *
 * A tile with winding \f$ k \ne 0 \f$ gives one `Singularity` of index \f$ k/4 \f$, placed at the zero
 * of the linear interpolant of the face (for a vertex star, the face whose zero falls in its corner
 * triangle), clamped into the tile.
 *
 * \tparam EdgeCrossMap a model of `ReadablePropertyMap` (edge → `std::complex<double>`), as filled by `compute_cross_field()`
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{feature_angle}
 *     \cgalParamDescription{turning angle (degrees) above which a border vertex is a corner, see `index_budget()`}
 *     \cgalParamType{double}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key type and `%Point_3` as value type}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
std::vector<Singularity<TriangleMesh> >
detect_singularities(const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                     const NamedParameters& np = parameters::default_values())
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef Singularity<TriangleMesh> Sing;
  typedef typename Sing::Point_3 Point_3;

  const auto vpm = internal::cfqm_vertex_point_map(tm, np);
  const double feature_angle = parameters::choose_parameter(parameters::get_parameter(np, internal_np::feature_angle), 30.);
  const double two_pi = 2. * CGAL_PI;

  auto field_of_face = get(CGAL::dynamic_face_property_t<std::array<std::complex<double>, 3> >(), tm);
  for(face_descriptor f : faces(tm))
    put(field_of_face, f, internal::field_in_face_frame(tm, cross_field, f, vpm));

  auto point_at = [&](face_descriptor f, const std::array<double, 3>& w) {
    const halfedge_descriptor h0 = halfedge(f, tm);
    const internal::Vec3 p = w[0] * internal::to_vec3(get(vpm, source(h0, tm))) +
                             w[1] * internal::to_vec3(get(vpm, target(h0, tm))) +
                             w[2] * internal::to_vec3(get(vpm, target(next(h0, tm), tm)));
    return Point_3(p.x(), p.y(), p.z());
  };

  std::vector<Sing> out;

  // middle triangles: midpoints of e0, e1, e2 (counterclockwise in the face)
  for(face_descriptor f : faces(tm))
  {
    const std::array<std::complex<double>, 3> U = get(field_of_face, f);
    double wind = 0.;
    for(int k = 0; k < 3; ++k)
      wind += internal::arg_ratio(U[(k + 1) % 3], U[k]);
    const int k = int(std::lround(wind / two_pi));
    if(k == 0) continue;
    std::array<double, 3> w = { 1. / 3., 1. / 3., 1. / 3. };
    if(internal::cr_zero(U, w)) w = internal::clamp_to_region(w, -1);
    Sing s;
    s.position = point_at(f, w);
    s.index_quarters = k;
    s.face = f;
    s.critical_faces.push_back(f);
    s.on_boundary = false;
    out.push_back(s);
  }

  // vertex stars
  for(auto v : vertices(tm))
  {
    if(halfedge(v, tm) == GT::null_halfedge()) continue;
    double sum_delta = 0., alpha = 0.;
    std::vector<face_descriptor> star;
    std::vector<int> corner_of_v; // local index of v in each face of the star
    for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm), tm))
    {
      if(is_border(h, tm)) continue;
      const face_descriptor f = face(h, tm);
      const std::array<std::complex<double>, 3> U = get(field_of_face, f);
      // local edge index of h in f, and local vertex index of v = target(h)
      int kh = 0;
      for(halfedge_descriptor g = halfedge(f, tm); g != h; g = next(g, tm)) ++kh;
      const int k_in = kh, k_out = (kh + 1) % 3;
      // star segment inside f: from the midpoint of the outgoing edge to that of the incoming one
      sum_delta += internal::arg_ratio(U[k_in], U[k_out]);
      const internal::Vec3 p = internal::to_vec3(get(vpm, v));
      const internal::Vec3 a = internal::to_vec3(get(vpm, source(h, tm))) - p;
      const internal::Vec3 b = internal::to_vec3(get(vpm, target(next(h, tm), tm))) - p;
      alpha += std::atan2(a.cross(b).norm(), a.dot(b));
      star.push_back(f);
      corner_of_v.push_back((kh + 1) % 3); // target of the kh-th halfedge is local vertex kh+1
    }
    if(star.empty()) continue;
    const bool border = internal::is_border_vertex(tm, v);
    // interior: 4 quadrants around v; border: the corner's n_c
    const int n_v = border ? internal::ideal_border_valence(alpha, feature_angle) : 4;
    // On a border vertex the star is closed along the border with the aligned values; a weakly
    // aligned field deviates from them by its turning relative to the border between the two
    // border edges, which is added so that the sum stays a multiple of 2 pi (the turning itself
    // is counted by boundary_turning_quarters()).
    const double closing = border ? internal::border_turning_at(tm, v, cross_field) : 0.;
    const int k = int(std::lround((sum_delta - 4. * alpha + closing) / two_pi)) + n_v;
    if(k == 0) continue;

    // locate the zero in the corner triangle of one of the star's faces
    std::size_t best = 0;
    double best_violation = std::numeric_limits<double>::infinity();
    std::array<double, 3> best_w = { 0., 0., 0. };
    for(std::size_t i = 0; i < star.size(); ++i)
    {
      std::array<double, 3> w;
      if(!internal::cr_zero(get(field_of_face, star[i]), w)) continue;
      const double viol = internal::region_violation(w, corner_of_v[i], 0.5);
      if(viol < best_violation) { best_violation = viol; best = i; best_w = w; }
    }
    Sing s;
    if(std::isfinite(best_violation))
      s.position = point_at(star[best], internal::clamp_to_region(best_w, corner_of_v[best]));
    else
      s.position = get(vpm, v);
    s.index_quarters = k;
    s.face = star[best];
    s.critical_faces = star;
    s.on_boundary = border;
    out.push_back(s);
  }
  return out;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief checks the Poincaré–Hopf identity \f$ \sum \text{indices} = \chi - \sum_c (2 - n_c)/4 + w/4 \f$.
 * \param corner_share_quarters \f$ \sum_c (2 - n_c) \f$ over the border vertices (`Index_budget::corner_share_quarters`)
 * \param boundary_turning_quarters \f$ w \f$, the field's winding relative to the border (`boundary_turning_quarters()`;
 *        0 for a strongly aligned field)
 */
template <class TriangleMesh>
Poincare_hopf_check check_poincare_hopf(const std::vector<Singularity<TriangleMesh> >& singularities,
                                        int euler_characteristic, int corner_share_quarters,
                                        int boundary_turning_quarters = 0)
{
  Poincare_hopf_check c;
  int q = 0;
  for(const Singularity<TriangleMesh>& s : singularities) q += s.index_quarters;
  c.sum_of_indices = q / 4.;
  c.boundary_turning_quarters = boundary_turning_quarters;
  c.expected = euler_characteristic - (corner_share_quarters - boundary_turning_quarters) / 4.;
  c.holds = (4 * euler_characteristic - corner_share_quarters + boundary_turning_quarters == q);
  return c;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingSingularities
 * \brief checks the Poincaré–Hopf identity for the singularities of `cross_field`, with the budget
 * `index_budget(tm, np)` and the field's turning `boundary_turning_quarters(tm, cross_field)`.
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
Poincare_hopf_check check_poincare_hopf(const std::vector<Singularity<TriangleMesh> >& singularities,
                                        const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                                        const NamedParameters& np = parameters::default_values())
{
  const Index_budget b = index_budget(tm, np);
  return check_poincare_hopf(singularities, b.euler_characteristic, b.corner_share_quarters,
                             boundary_turning_quarters(tm, cross_field));
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_SINGULARITIES_H
