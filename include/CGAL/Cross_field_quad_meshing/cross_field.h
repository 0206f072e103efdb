// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_CROSS_FIELD_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_CROSS_FIELD_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/internal/edge_frames.h>
#include <CGAL/Cross_field_quad_meshing/internal/ginzburg_landau.h>
#include <CGAL/Cross_field_quad_meshing/internal/sharp_features.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/property_map.h>

#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstddef>
#include <iostream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief reports on the Ginzburg–Landau solve of `compute_cross_field()`.
 */
struct Cross_field_result
{
  bool converged = false;           ///< the relative gradient norm reached `newton_tolerance`
  int newton_iterations = 0;        ///< number of accepted Newton steps (continuation stages included)
  double energy = 0.;               ///< final Ginzburg–Landau energy
  double residual = 0.;             ///< final gradient norm relative to \f$ g_0 \f$ (see `compute_cross_field()`)
  double coherence_length = 0.;     ///< the \f$ \varepsilon \f$ that was used
  std::vector<double> energy_history; ///< energies of the final solve (at `coherence_length`): its start, then after each Newton step (non-increasing)
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief an orthonormal frame of a face: `x_axis` along `halfedge(f)`, `normal` the unit normal,
 * `y_axis` = `normal` \f$ \times \f$ `x_axis`.
 */
template <class Vector_3>
struct Face_frame
{
  Vector_3 x_axis, y_axis, normal;
};

namespace internal {

template <class TM, class NP>
struct Cfqm_geometry
{
  typedef typename GetVertexPointMap<TM, NP>::const_type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point_3;
  typedef typename Kernel_traits<Point_3>::Kernel K;
  typedef typename K::Vector_3 Vector_3;
};

template <class TM, class NP>
typename Cfqm_geometry<TM, NP>::VPM cfqm_vertex_point_map(const TM& tm, const NP& np)
{
  return parameters::choose_parameter(parameters::get_parameter(np, internal_np::vertex_point),
                                      get_const_property_map(vertex_point, tm));
}

// The three edge values of f expressed in the frame of f (local order e0, e1, e2):
// U_e^f = u_e exp(4 i phi_e^f), phi_e^f the angle of halfedge(e) in the frame of f.
template <class TM, class FieldMap, class VPM>
std::array<std::complex<double>, 3>
field_in_face_frame(const TM& tm, const FieldMap& field, typename boost::graph_traits<TM>::face_descriptor f,
                    const VPM& vpm)
{
  const Frame3 fr = face_frame_3(tm, f, vpm);
  std::array<std::complex<double>, 3> U;
  auto h = halfedge(f, tm);
  for(int k = 0; k < 3; ++k, h = next(h, tm))
  {
    const auto e = edge(h, tm);
    const auto he = halfedge(e, tm);
    const Vec3 d = to_vec3(get(vpm, target(he, tm))) - to_vec3(get(vpm, source(he, tm)));
    U[k] = std::complex<double>(get(field, e)) * std::polar(1., 4. * fr.angle(d));
  }
  return U;
}

// CR interpolation: U(w) = sum_k U_k (1 - 2 w_opp(k)); e0 is opposite v2, e1 opposite v0, e2 opposite v1.
inline std::complex<double> cr_interpolate(const std::array<std::complex<double>, 3>& U, const std::array<double, 3>& w)
{
  return U[0] * (1. - 2. * w[2]) + U[1] * (1. - 2. * w[0]) + U[2] * (1. - 2. * w[1]);
}

// Planar meshes: the midpoint of each edge (in the order of edges(tm), that of the dense edge indices) in an
// orthonormal frame of the plane, 2 coordinates per edge (Ginzburg_landau_solver::set_planar_geometry()).
template <class TM, class VPM>
std::vector<double> planar_edge_midpoints(const TM& tm, const VPM& vpm, const Cr_mesh_data& d)
{
  const Vec3 n = d.plane_normal;
  const Vec3 axis = std::abs(n.x()) > 0.9 ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 gx = (axis - axis.dot(n) * n).normalized(), gy = n.cross(gx);
  std::vector<double> midpoints;
  midpoints.reserve(2 * d.n_edges);
  for(const auto e : edges(tm))
  {
    const auto h = halfedge(e, tm);
    const Vec3 p = 0.5 * (to_vec3(get(vpm, source(h, tm))) + to_vec3(get(vpm, source(opposite(h, tm), tm))));
    midpoints.push_back(p.dot(gx));
    midpoints.push_back(p.dot(gy));
  }
  return midpoints;
}

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief returns the frame of `f` in which the functions below express angles:
 * `x_axis` is the direction of `halfedge(f, tm)`, `normal` the unit normal of the (oriented) face.
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Face_frame<typename internal::Cfqm_geometry<TriangleMesh, NamedParameters>::Vector_3>
face_frame(const TriangleMesh& tm, typename boost::graph_traits<TriangleMesh>::face_descriptor f,
           const NamedParameters& np = parameters::default_values())
{
  typedef typename internal::Cfqm_geometry<TriangleMesh, NamedParameters>::Vector_3 Vector_3;
  const internal::Frame3 fr = internal::face_frame_3(tm, f, internal::cfqm_vertex_point_map(tm, np));
  Face_frame<Vector_3> out;
  out.x_axis = Vector_3(fr.x.x(), fr.x.y(), fr.x.z());
  out.y_axis = Vector_3(fr.y.x(), fr.y.y(), fr.y.z());
  out.normal = Vector_3(fr.n.x(), fr.n.y(), fr.n.z());
  return out;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief returns the interpolated field \f$ U = e^{4i\theta} \f$ (not normalised) at a point of `f`,
 * expressed in `face_frame(tm, f)`.
 *
 * `bary` are barycentric coordinates ordered like `PMP::locate()`: `source(halfedge(f))`,
 * `target(halfedge(f))`, `target(next(halfedge(f)))`. The interpolation is the linear
 * Crouzeix–Raviart one of the edge unknowns.
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
std::complex<double>
interpolated_field(const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                   typename boost::graph_traits<TriangleMesh>::face_descriptor f,
                   const std::array<double, 3>& bary, const NamedParameters& np = parameters::default_values())
{
  return internal::cr_interpolate(internal::field_in_face_frame(tm, cross_field, f, internal::cfqm_vertex_point_map(tm, np)), bary);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief returns the angle \f$ \theta \in (-\pi/4, \pi/4] \f$ of a cross branch at a point of `f`,
 * measured in `face_frame(tm, f)` (the other branches are \f$ \theta + k\pi/2 \f$).
 * \sa `interpolated_field()` for the meaning of `bary`.
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
double cross_angle_in_face(const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                           typename boost::graph_traits<TriangleMesh>::face_descriptor f,
                           const std::array<double, 3>& bary, const NamedParameters& np = parameters::default_values())
{
  return std::arg(interpolated_field(tm, cross_field, f, bary, np)) / 4.;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief returns the magnitude \f$ |U| \f$ of the interpolated field at a point of `f`
 * (close to 1 away from singularities, close to 0 at their cores).
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
double field_magnitude(const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                       typename boost::graph_traits<TriangleMesh>::face_descriptor f,
                       const std::array<double, 3>& bary, const NamedParameters& np = parameters::default_values())
{
  return std::abs(interpolated_field(tm, cross_field, f, bary, np));
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief returns the four unit branch directions of the cross at a point of `f`, in 3D, in the
 * plane of `f`, counterclockwise around its normal, the first one at `cross_angle_in_face()`.
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
std::array<typename internal::Cfqm_geometry<TriangleMesh, NamedParameters>::Vector_3, 4>
cross_directions(const TriangleMesh& tm, const EdgeCrossMap& cross_field,
                 typename boost::graph_traits<TriangleMesh>::face_descriptor f,
                 const std::array<double, 3>& bary, const NamedParameters& np = parameters::default_values())
{
  typedef typename internal::Cfqm_geometry<TriangleMesh, NamedParameters>::Vector_3 Vector_3;
  const internal::Frame3 fr = internal::face_frame_3(tm, f, internal::cfqm_vertex_point_map(tm, np));
  const double theta = cross_angle_in_face(tm, cross_field, f, bary, np);
  std::array<Vector_3, 4> out;
  for(int k = 0; k < 4; ++k)
  {
    const double a = theta + k * CGAL_PI / 2.;
    const internal::Vec3 d = std::cos(a) * fr.x + std::sin(a) * fr.y;
    out[k] = Vector_3(d.x(), d.y(), d.z());
  }
  return out;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 * \brief writes, for every face, the first cross branch at its centroid (a unit `Vector_3` in the
 * plane of the face), e.g. for output and visualisation.
 * \tparam FaceVectorMap a model of `WritablePropertyMap` with `face_descriptor` as key type and `Vector_3` as value type
 */
template <class TriangleMesh, class EdgeCrossMap, class FaceVectorMap,
          class NamedParameters = parameters::Default_named_parameters>
void compute_face_cross_directions(const TriangleMesh& tm, const EdgeCrossMap& cross_field, FaceVectorMap face_directions,
                                   const NamedParameters& np = parameters::default_values())
{
  const std::array<double, 3> c = { 1. / 3., 1. / 3., 1. / 3. };
  for(auto f : faces(tm))
    put(face_directions, f, cross_directions(tm, cross_field, f, c, np)[0]);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingCrossField
 *
 * \brief computes a boundary-aligned cross field on `tm` by minimising a Ginzburg–Landau energy.
 *
 * The field is discretised with Crouzeix–Raviart elements: one complex unknown
 * \f$ u_e = e^{4i\theta} \f$ per edge, \f$ \theta \f$ being the angle of a cross branch measured from the
 * direction of `halfedge(e, tm)`. The energy is
 * \f[ E(u) = \frac12 \int |\nabla u|^2 + \frac{1}{4\varepsilon^2}\int (|u|^2-1)^2 , \f]
 * where the gradient uses the discrete Levi-Civita connection between face frames (on a planar mesh
 * the connection is trivial and the operator is the real CR Laplacian on both components), and the
 * potential uses the midpoint rule (edge masses \f$ m_e = \sum_{f \ni e} |f|/3 \f$).
 *
 * <b>Alignment.</b> Border edges, sharp edges (dihedral angle above `sharp_edge_angle`) and the edges
 * marked by `edge_is_constrained_map` get \f$ u_e = 1 \f$ (one branch along the edge, one along its
 * normal). With `Boundary_condition::STRONG` these unknowns are fixed (Dirichlet). With
 * `Boundary_condition::WEAK` they are free and the energy gets the penalty
 * \f$ \frac{\beta}{2}\sum_e \ell_e |u_e - 1|^2 \f$: the field may then rotate slightly along the boundary,
 * and singularities can get closer to it (the paper's Figures 21–22: strong alignment creates a
 * boundary layer of blocks that weak alignment avoids, or the reverse, depending on the domain).
 *
 * <b>Coherence length.</b> \f$ \varepsilon \f$ is the size of a singularity's core. A small
 * \f$ \varepsilon \f$ (about the mesh size) gives the Ginzburg–Landau limit: point-like singularities
 * placed by the renormalised energy (on the unit disk, four +1/4 singularities at radius \f$ \approx 0.84 \f$).
 * A large \f$ \varepsilon \f$ lets \f$ |u| \f$ drop over wide regions and pulls singularities towards the centre
 * of the domain (the paper's Figure 23). It should not be smaller than the mesh size, or the cores are not resolved.
 *
 * <b>Closed surfaces.</b> Without a border, sharp edges or constrained edges, nothing fixes the field's global
 * orientation: multiplying every \f$ u_e \f$ by the same \f$ e^{4i\alpha} \f$ leaves \f$ E \f$ unchanged, so the minimiser is
 * a one-parameter family and the solver returns one member of it (which one depends on its path, down to rounding).
 * The singularities do not depend on \f$ \alpha \f$, but the separatrices do, and with them the block decomposition: the
 * bench sphere's has 26 or 33 blocks for two fields 0.25 degrees apart, and anywhere between 10 and 240 over a
 * quarter turn.
 *
 * <b>Solver.</b> The start is the "naive" field (the minimiser of the Dirichlet energy under the
 * alignment constraints, or the smallest eigenvector of the connection Laplacian when nothing is
 * constrained), normalised, then smoothed by 20 steps of diffusion (time \f$ 10\varepsilon^2 \f$) and
 * normalisation that share one factorisation. On fine meshes (when \f$ 2\varepsilon \f$ is below
 * \f$ \sqrt{\text{area}}/20 \f$) the solve is preceded by a continuation: loose solves (relative residual
 * \f$ 10^{-4} \f$) at \f$ \varepsilon_k = 2^k\varepsilon \f$, from the largest such one down, because singularities travel
 * about one core size per Newton step (on the 118k-triangle disk: 42 steps instead of 170).
 * Each solve uses Newton–Raphson iterations: the exact Hessian when it is
 * positive definite, otherwise the Hessian with \f$ (|u|^2-1) \f$ clamped at 0 (positive semi-definite);
 * an Armijo backtracking line search on \f$ E \f$ keeps the energy monotonically non-increasing.
 * The iterations stop when the Euclidean norm of the gradient (over the free unknowns, in the real
 * form) drops below `newton_tolerance` times \f$ g_0 = \max(|g(u_{start})|, (\sum_e m_e^2/\varepsilon^4)^{1/2}) \f$
 * (the second term is the gradient scale of the potential; it keeps a start that is already the solution,
 * e.g. the constant field of a square, from chasing rounding errors); `Cross_field_result::residual` is that ratio.
 * On curved surfaces a step is a Levenberg–Marquardt step: it solves with the Hessian plus
 * \f$ \mu\, m_e/\varepsilon^2 \f$ on its diagonal, \f$ \mu \f$ lowered after a step whose actual decrease of \f$ E \f$ matches the
 * quadratic model's prediction and raised after a poor one, and the step is the minimiser of that model over the
 * span of the new direction and the previous step (the singularities drift along nearly flat modes for many
 * steps in a row). It factorises one sparse matrix of fixed pattern (symbolic analysis done once per solve,
 * continuation stages included) with CHOLMOD when
 * `CGAL_CFQM_USE_CHOLMOD` is defined, Eigen's `SimplicialLDLT` otherwise; after a full step, the next one
 * first tries conjugate gradients preconditioned by that factorisation (inexact Newton), and factorises
 * again only when they fail. On a planar mesh (real operator) the Newton steps are truncated-Newton
 * conjugate-gradient steps instead, without any 2n x 2n matrix: each edge's residual is rotated into the frame of
 * its current value and preconditioned by two real n x n operators per \f$ \varepsilon \f$ (the CR Laplacian
 * plus \f$ 2 m_e/\varepsilon^2 \f$ for the amplitude, plus \f$ 0.02\, m_e/\varepsilon^2 \f$ for the phase), factorised,
 * except the amplitude one when \f$ \varepsilon \f$ is about the mesh size on meshes of 60k free edges or more: its
 * shift then makes it diagonally dominant enough for two symmetric Gauss-Seidel sweeps (one factorisation less, cheaper
 * CG iterations; on smaller meshes the factorisation is cheap and both blocks are solved in one pass over their common
 * pattern, so the better preconditioner wins). In the final solve, once a step's CG meets no negative curvature,
 * that preconditioner gets a coarse correction: the singularities' cores found in the iterate (edges with
 * \f$ |u| < 1/2 \f$) give, each, the x- and y-derivatives of the field and \f$ i u \f$ in a window around it (their nearly
 * free translations and core rotations, on which CG crawled), and CG uses the two-level balancing preconditioner
 * built on them (about half the CG iterations, the same minimiser). The general
 * path takes over if that fails. All the real n x n factorisations of a planar solve (start, smoothing,
 * preconditioners) share one symbolic analysis (approximate minimum degree ordering, the pattern of the factor)
 * and store their values in single precision, computed in double (the start is refined back to double precision):
 * the two factors held at once take 12 bytes per factor entry instead of 24.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, `EdgeListGraph` and `HalfedgeListGraph`
 * \tparam EdgeCrossMap a model of `ReadWritePropertyMap` with `boost::graph_traits<TriangleMesh>::%edge_descriptor`
 *         as key type and `std::complex<double>` as value type
 * \tparam NamedParameters a sequence of \ref bgl_namedparameters "Named Parameters"
 *
 * \param tm the input triangle mesh (a planar domain has all its points in one plane, e.g. z = 0)
 * \param cross_field the property map that receives \f$ u_e \f$ in the frame of each edge
 * \param np an optional sequence of \ref bgl_namedparameters "Named Parameters" among the ones listed below
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{coherence_length}
 *     \cgalParamDescription{the Ginzburg–Landau length \f$ \varepsilon \f$ (core size of singularities)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{the mean edge length of `tm`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{boundary_condition}
 *     \cgalParamDescription{how the field is aligned with the border and the sharp edges}
 *     \cgalParamType{`Boundary_condition`}
 *     \cgalParamDefault{`Boundary_condition::STRONG`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{boundary_penalty}
 *     \cgalParamDescription{the weight \f$ \beta \f$ (inverse of a length) of the weak alignment penalty}
 *     \cgalParamType{double}
 *     \cgalParamDefault{\f$ 1/\varepsilon \f$}
 *     \cgalParamExtra{only used with `Boundary_condition::WEAK`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{sharp_edge_angle}
 *     \cgalParamDescription{edges whose dihedral angle (between the face normals) exceeds this angle, in degrees, are aligned}
 *     \cgalParamType{double}
 *     \cgalParamDefault{60}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{edge_is_constrained_map}
 *     \cgalParamDescription{a property map marking additional edges the field must be aligned with}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `edge_descriptor` as key type and `bool` as value type}
 *     \cgalParamDefault{no additional edge}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{max_newton_iterations}
 *     \cgalParamDescription{maximal number of Newton steps (0 returns the normalised naive start field,
 *                           without smoothing). Moving the singularities of the start to their places
 *                           takes about one step per core size \f$ \varepsilon \f$ travelled, so fine meshes may need more; the
 *                           bench sphere and torus need 69 and 65, the 47k-triangle sphere 159 (their singularities
 *                           drift along nearly flat rotation modes). A solve that stops before the tolerance says so (`converged`).}
 *     \cgalParamType{int}
 *     \cgalParamDefault{200}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{newton_tolerance}
 *     \cgalParamDescription{stop when the gradient norm is below this fraction of its initial value}
 *     \cgalParamType{double}
 *     \cgalParamDefault{1e-8}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{energy_history}
 *     \cgalParamDescription{receives the energy of the start field and after each Newton step (same as `Cross_field_result::energy_history`)}
 *     \cgalParamType{`std::reference_wrapper<std::vector<double> >` (pass `std::ref(v)`)}
 *     \cgalParamDefault{unused}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a class model of `ReadablePropertyMap` with `boost::graph_traits<TriangleMesh>::%vertex_descriptor`
 *                    as key type and `%Point_3` as value type}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{verbose}
 *     \cgalParamDescription{print the Newton iterations to `std::cerr`}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{false}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \pre `tm` is a non-empty triangle mesh.
 * \return the report of the solve (`Cross_field_result`)
 * \throws Invalid_input if `tm` is empty or not a triangle mesh, or if \f$ \varepsilon \f$ is not a positive number
 * \sa `detect_singularities()`, `cross_angle_in_face()`, `cross_directions()`
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
Cross_field_result compute_cross_field(const TriangleMesh& tm, EdgeCrossMap cross_field,
                                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::edge_descriptor edge_descriptor;
  typedef typename GT::face_descriptor face_descriptor;

  if(faces(tm).begin() == faces(tm).end())
    throw Invalid_input("compute_cross_field: the mesh has no face");
  if(!CGAL::is_triangle_mesh(tm))
    throw Invalid_input("compute_cross_field: the mesh is not a triangle mesh");

  const auto vpm = internal::cfqm_vertex_point_map(tm, np);
  const bool verbose = choose_parameter(get_parameter(np, internal_np::verbose), false);
  const int max_iterations = choose_parameter(get_parameter(np, internal_np::max_newton_iterations), 200);
  const double tolerance = choose_parameter(get_parameter(np, internal_np::newton_tolerance), 1e-8);
  const Boundary_condition bc = choose_parameter(get_parameter(np, internal_np::boundary_condition), Boundary_condition::STRONG);
  const double sharp_angle = choose_parameter(get_parameter(np, internal_np::sharp_edge_angle), 60.);
  const auto ecm = choose_parameter(get_parameter(np, internal_np::edge_is_constrained),
                                    Static_boolean_property_map<edge_descriptor, false>());

  // dense indices (Surface_mesh indices may have holes)
  std::vector<edge_descriptor> edges_v(edges(tm).begin(), edges(tm).end());
  std::vector<face_descriptor> faces_v(faces(tm).begin(), faces(tm).end());
  auto eidx = get(CGAL::dynamic_edge_property_t<std::size_t>(), tm);
  auto fidx = get(CGAL::dynamic_face_property_t<std::size_t>(), tm);
  for(std::size_t i = 0; i < edges_v.size(); ++i) put(eidx, edges_v[i], i);
  for(std::size_t i = 0; i < faces_v.size(); ++i) put(fidx, faces_v[i], i);

  typedef std::chrono::steady_clock Clock;
  const auto t_start = Clock::now();
  auto elapsed = [&t_start]() { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  const internal::Cr_mesh_data d = internal::build_cr_mesh_data(tm, vpm, edges_v, faces_v, eidx, fidx);

  const double eps = choose_parameter(get_parameter(np, internal_np::coherence_length), d.mean_edge_length);
  if(!(eps > 0.) || !std::isfinite(eps))
    throw Invalid_input("compute_cross_field: the coherence length must be a positive number, got " + std::to_string(eps));
  const double beta = choose_parameter(get_parameter(np, internal_np::boundary_penalty), 1. / eps);
  if(bc == Boundary_condition::WEAK && (!(beta > 0.) || !std::isfinite(beta)))
    throw Invalid_input("compute_cross_field: the boundary penalty must be a positive number");

  // aligned edges: border, sharp (curved surfaces only), user-marked; the later stages see the same features
  std::vector<char> aligned = internal::sharp_feature_edges(tm, vpm, sharp_angle, ecm, !d.planar);
  for(std::size_t i = 0; i < d.n_edges; ++i)
    if(d.edge_on_border[i]) aligned[i] = 1;

  std::vector<char> fixed(d.n_edges, 0);
  std::vector<double> penalty(d.n_edges, 0.);
  std::vector<std::complex<double> > target(d.n_edges, 0.);
  for(std::size_t i = 0; i < d.n_edges; ++i)
  {
    if(!aligned[i]) continue;
    target[i] = std::polar(1., 4. * d.edge_gauge_angle[i]); // u_e = 1 in the edge frame
    if(bc == Boundary_condition::STRONG) fixed[i] = 1;
    else penalty[i] = beta * d.edge_length[i];
  }

  // planar: the real CR Laplacian K, the operator of each component (half the memory of the
  // interleaved real form of A); the solver takes A over (on planar meshes it keeps only its free block)
  internal::Sp_matrix A = d.planar ? internal::cr_laplacian(d) : internal::real_connection_laplacian(d);
  internal::Ginzburg_landau_solver solver(A, d.edge_mass, fixed, penalty, target, eps, d.planar);
  // planar: the edge midpoints in the plane, from which the solver builds the singularities' translation modes
  const std::vector<double> midpoints = d.planar ? internal::planar_edge_midpoints(tm, vpm, d) : std::vector<double>();
  if(d.planar) solver.set_planar_geometry(d.face_edges, midpoints);
  if(verbose) std::cerr << "[cross field] setup done at " << elapsed() << " s\n";
  Eigen::VectorXd x = solver.initial_guess(verbose);
  if(verbose) std::cerr << "[cross field] initial guess done at " << elapsed() << " s\n";
  // Continuation in eps: singularities travel about one core size per Newton step, so they first
  // find their places with larger cores (eps_k = 2^k eps, as long as eps_k stays below a tenth of
  // the domain's size, sqrt(area)), each stage solved loosely, then the final solve at eps. With a
  // twentieth as the bound, the 3.5k-triangle ellipse of eccentricity 0.71 had no stage and its
  // singularities, travelling along the major axis one core per step, were still moving after 50
  // Newton steps (relative residual 7e-4; 1.6e-3 on 8k triangles); with a tenth it converges in 15
  // (23) steps. Measured CPU time over the bench domains (3.5k-117k triangles) is about the same
  // in total: the 117k disk and plate take longer (the stage moves the disk's four singularities
  // by a small rotation that the final stage has to crawl back), the ellipses much less. Surfaces
  // keep a twentieth: their decompositions were tuned with it (the bench torus's 284 valid blocks
  // became invalid with a tenth), and the planar measurements say nothing about them. Each stage starts with 20 diffusion + normalisation steps over a time 10 eps_k^2
  // (one factorisation): the naive start's singularities split and move at the cost of solves only.
  std::vector<double> stages;
  if(max_iterations > 0)
    for(double e = 2. * eps; e <= std::sqrt(d.total_area) / (d.planar ? 10. : 20.); e *= 2.)
      stages.insert(stages.begin(), e);
  int stage_iterations = 0;
  // each stage is a loose solve (1e-4) of at most 6 Newton steps (5 when max_iterations is below 48), the budget
  // all the stage measurements above were made with (it was max_iterations / 8 under the old default of 50; it does
  // not grow with max_iterations: a longer stage only moves the start of the final solve)
  const int stage_budget = (std::max)(5, (std::min)(6, max_iterations / 8));
  // the coarse correction of the planar preconditioner (the singularities' translation modes) only in the final
  // solve: in the loose stages its set-up costs more than its fewer CG iterations save (30k disk: stages 193 -> 129
  // CG iterations, 0.96 -> 1.70 s), and their different ends moved the 100k disk's final minimum (-3e-5 in energy)
  internal::Gl_planar_options planar_options = solver.planar_options();
  const bool coarse = planar_options.coarse_correction;
  planar_options.coarse_correction = false;
  solver.set_planar_options(planar_options);
  for(double e : stages)
  {
    solver.set_epsilon(e);
    solver.mbo_smoothing(x, 20, 10. * e * e);
    const internal::Gl_report r = solver.newton(x, stage_budget, 1e-4, verbose);
    stage_iterations += r.iterations;
    if(verbose)
      std::cerr << "[cross field] continuation stage eps = " << e << ": " << r.iterations << " Newton steps, "
                << r.factorizations << " factorisations (" << r.factor_seconds << " s), " << r.cg_iterations
                << " CG iterations (" << r.cg_seconds << " s), line search " << r.line_search_seconds << " s, done at "
                << elapsed() << " s\n";
  }
  solver.set_epsilon(eps);
  planar_options.coarse_correction = coarse;
  solver.set_planar_options(planar_options);
  if(max_iterations > 0 && stages.empty())
    solver.mbo_smoothing(x, 20, 10. * eps * eps);
  internal::Gl_report rep = solver.newton(x, (std::max)(0, max_iterations - stage_iterations), tolerance, verbose);
  rep.iterations += stage_iterations;
  if(verbose)
    std::cerr << "[cross field] " << d.n_edges << " edges, eps = " << eps << (d.planar ? ", planar" : ", surface")
              << ", " << internal::Sparse_spd_solver::backend_name() << ": " << rep.iterations
              << " Newton steps (" << rep.modified_hessian_steps << " shifted, " << rep.inexact_steps
              << " by preconditioned CG, " << rep.cg_iterations << " CG iterations" << (rep.planar_path ? ", planar path" : "")
              << "), " << rep.factorizations << " factorisations, residual " << rep.residual << ", final stage: factorisations "
              << rep.factor_seconds << " s, CG " << rep.cg_seconds << " s, line search " << rep.line_search_seconds
              << " s, done at " << elapsed() << " s\n";

  // back from the gauge frame to the edge frames
  for(std::size_t i = 0; i < d.n_edges; ++i)
  {
    const std::complex<double> w(x[2 * i], x[2 * i + 1]);
    put(cross_field, edges_v[i], w * std::polar(1., -4. * d.edge_gauge_angle[i]));
  }

  Cross_field_result res;
  res.converged = rep.converged;
  res.newton_iterations = rep.iterations;
  res.energy = rep.energy;
  res.residual = rep.residual;
  res.coherence_length = eps;
  res.energy_history = rep.history;
  // optional copy of the history into a caller's vector: energy_history(std::ref(v))
  {
    auto&& out = parameters::get_parameter_reference(np, internal_np::energy_history);
    typedef typename std::decay<decltype(out)>::type Out;
    if constexpr(std::is_same<Out, std::vector<double> >::value)
      out = rep.history;
  }
  return res;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_CROSS_FIELD_H
