// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_QUAD_MESH_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_QUAD_MESH_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/subdivision.h>
#include <CGAL/Cross_field_quad_meshing/block_meshing.h>
#include <CGAL/Cross_field_quad_meshing/winslow_smoothing.h>
#include <CGAL/Cross_field_quad_meshing/quality.h>
#include <CGAL/Cross_field_quad_meshing/surface_block_meshing.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief an irregular vertex of a quad mesh.
 */
struct Irregular_vertex
{
  std::size_t vertex = 0;  ///< vertex index (in the order of `Planar_quad_mesh::points` and of `vertices(out)`)
  int valence = 0;         ///< number of incident quads
  int ideal_valence = 4;   ///< 4 inside, `max(1, round(angle / 90 degrees))` on the boundary
  bool on_boundary = false;
  int node = -1;           ///< node of the block graph at the vertex, or -1
  int singularity = -1;    ///< singularity at that node, or -1
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief everything `quad_mesh_planar_domain()` computed, stage by stage.
 */
template <class TriangleMesh>
struct Quad_mesh_result
{
  /// wall-clock seconds per stage
  struct Timings
  {
    double analysis = 0., cross_field = 0., singularities = 0., separatrices = 0., blocks = 0.;
    double meshing = 0.;    ///< subdivision counts and TFI
    double smoothing = 0.;  ///< Winslow
    double finishing = 0.;  ///< corner-angle finishing: `smooth_corner_angles()` and `optimize_corner_angles()`
    double angle_smoothing = 0.; ///< the part of `finishing` spent in `smooth_corner_angles()`
    double total = 0.;
  };

  double target_edge_length = 0.;                            ///< \f$ h \f$ in force
  Domain_analysis<TriangleMesh> analysis;                   ///< the input domain
  Cross_field_result cross_field;                            ///< the Ginzburg–Landau solve
  std::vector<Singularity<TriangleMesh> > singularities;    ///< its singularities
  Poincare_hopf_check poincare_hopf;                         ///< sum of their indices against \f$ \chi \f$ and the corners
  Separatrix_set<TriangleMesh> separatrices;                 ///< the traced separatrices
  Block_decomposition<TriangleMesh> decomposition;           ///< the blocks
  Subdivision subdivision;                                   ///< segments per curve
  Planar_quad_mesh mesh;                                     ///< the final quad mesh as arrays (same order as `out`)
  std::vector<int> quad_block;                               ///< block of each quad (= `mesh.quad_block`)
  std::vector<double> quality_tfi;                           ///< \f$ \eta \f$ of each quad after TFI
  std::vector<double> quality_winslow;                       ///< ... after Winslow smoothing
  std::vector<double> quality;                               ///< ... final (after the corner-angle optimisation)
  Quality_summary summary_tfi, summary_winslow, summary;     ///< their summaries
  Quality_summary summary_angle_smoothing;                   ///< summary after `smooth_corner_angles()` (= Winslow's if it did not run)
  Winslow_result winslow;                                    ///< what the Winslow iterations did
  Angle_smoothing_result angle_smoothing;                    ///< what the global corner-angle smoothing did
  Angle_optimization_result finishing;                       ///< what the local corner-angle optimisation did
  std::vector<Irregular_vertex> irregular_vertices;          ///< interior vertices of valence not 4, boundary vertices of valence not ideal
  std::size_t irregular_interior_vertices = 0;               ///< interior vertices of valence not 4
  std::size_t irregular_boundary_vertices = 0;               ///< boundary vertices whose valence is not the ideal one
  std::size_t interior_singularities = 0;                    ///< singularities the separatrices start from (`Separatrix_set::singularity_interior`)
  Timings timings;
};

namespace internal {
// Valence and summed corner angle of every vertex of a quad mesh (planar or surface: `corner_angle(a, next, prev)`
// gives the unsigned angle at `a`), then the classification shared by both `irregular_vertices()` overloads.
template <class QuadMesh, class CornerAngle>
std::vector<Irregular_vertex> irregular_vertices_by_corner_angles(const QuadMesh& m, CornerAngle corner_angle)
{
  std::vector<int> val(m.points.size(), 0);
  std::vector<double> angle(m.points.size(), 0.);
  for(const auto& q : m.quads)
    for(int k = 0; k < 4; ++k)
    {
      angle[q[k]] += corner_angle(m.points[q[k]], m.points[q[(k + 1) % 4]], m.points[q[(k + 3) % 4]]);
      ++val[q[k]];
    }
  std::vector<Irregular_vertex> out;
  for(std::size_t v = 0; v < m.points.size(); ++v)
  {
    if(val[v] == 0) continue;
    Irregular_vertex iv;
    iv.vertex = v;
    iv.valence = val[v];
    iv.on_boundary = v < m.fixed.size() && m.fixed[v];
    iv.ideal_valence = iv.on_boundary ? (std::max)(1, int(std::lround(angle[v] / (0.5 * CGAL_PI)))) : 4;
    iv.node = v < m.vertex_node.size() ? m.vertex_node[v] : -1;
    if(iv.valence != iv.ideal_valence) out.push_back(iv);
  }
  return out;
}
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief lists the irregular vertices of a planar quad mesh: interior vertices of valence other than 4, and
 * boundary vertices whose valence differs from `max(1, round(angle / 90 degrees))`, the angle being the sum of
 * the corner angles of the incident quads.
 */
inline std::vector<Irregular_vertex> irregular_vertices(const Planar_quad_mesh& m)
{
  return internal::irregular_vertices_by_corner_angles(m, [](const auto& a, const auto& n, const auto& b) {
    const double ux = n[0] - a[0], uy = n[1] - a[1], vx = b[0] - a[0], vy = b[1] - a[1];
    return std::abs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy));
  });
}

namespace internal {
namespace quad_mesh {

class Stopwatch
{
  std::chrono::steady_clock::time_point t_ = std::chrono::steady_clock::now();
public:
  double lap()
  {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t_).count();
    t_ = now;
    return s;
  }
};

} // namespace quad_mesh
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief meshes a planar domain, given as a triangle mesh in a plane z = constant, with a conforming all-quad
 * mesh following a Ginzburg–Landau cross field (paper §8).
 *
 * The stages, each callable alone: `analyze_domain()` → `compute_cross_field()` → `detect_singularities()` →
 * `trace_separatrices()` → `build_block_decomposition()` → `compute_subdivision()` → `mesh_blocks()` (TFI) →
 * `winslow_smoothing()` (boundary fixed) → `smooth_corner_angles()` then `optimize_corner_angles()` (boundary
 * vertices slide on the input boundary, corners stay) → `copy_to_quad_mesh()`. `np` is passed on to every stage,
 * so their parameters (`coherence_length`, `feature_angle`, `tracing_step`, ...) can be given here.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, as for `compute_cross_field()`
 * \tparam QuadMesh a model of `MutableFaceGraph` whose points are constructible from three doubles (e.g. `Surface_mesh<Point_3>`)
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{target_edge_length}
 *     \cgalParamDescription{the target size \f$ h \f$ of the quads}
 *     \cgalParamType{double}
 *     \cgalParamDefault{the mean edge length of `tm`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{smoothing_iterations}
 *     \cgalParamDescription{maximal number of Winslow (Picard) iterations; 0 keeps the TFI mesh}
 *     \cgalParamType{int}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{smoothing_tolerance}
 *     \cgalParamDescription{Winslow stops when no vertex moves by more than this times the mean edge length}
 *     \cgalParamType{double}
 *     \cgalParamDefault{1e-4}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{finishing_iterations}
 *     \cgalParamDescription{maximal Levenberg–Marquardt iterations of `smooth_corner_angles()` after Winslow; 0 for none}
 *     \cgalParamType{int}
 *     \cgalParamDefault{25}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{finishing_sweeps}
 *     \cgalParamDescription{sweeps of `optimize_corner_angles()` after that (a local polish of the smallest \f$ \eta \f$); 0 for none}
 *     \cgalParamType{int}
 *     \cgalParamDefault{2}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{boundary_area_tolerance}
 *     \cgalParamDescription{budget, relative to the domain area, for the slivers between the straight boundary
 *       edges of the quads and a curved input boundary: boundary curves get more segments where needed
 *       (`boundary_minimum_segments()`, which also keeps every boundary vertex within h/20 of the edges); 0 turns the area bound off}
 *     \cgalParamType{double}
 *     \cgalParamDefault{4e-4}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \param tm the triangulated domain (z = constant), e.g. from `triangulate_planar_domain()`
 * \param out receives the quad mesh (cleared first); face `i` is quad `i` of the result
 * \throws Invalid_input if `tm` is empty, not planar, or `target_edge_length` is not positive and finite, or is
 *         larger than the diagonal of the bounding box of `tm`
 * \throws std::runtime_error if the block decomposition is not valid (a block is not four-sided, a singularity
 *         lies inside a block) or the opposite-side equations have no positive integer solution
 */
template <class TriangleMesh, class QuadMesh, class NamedParameters = parameters::Default_named_parameters>
Quad_mesh_result<TriangleMesh> quad_mesh_planar_domain(const TriangleMesh& tm, QuadMesh& out,
                                                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));

  internal::quad_mesh::Stopwatch total, clock;
  Quad_mesh_result<TriangleMesh> r;
  if(faces(tm).empty()) throw Invalid_input("quad_mesh_planar_domain: the triangle mesh is empty");

  // ---- the target size
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300, esum = 0.;
  std::size_t ecount = 0;
  for(auto v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    xmin = (std::min)(xmin, CGAL::to_double(p.x())); xmax = (std::max)(xmax, CGAL::to_double(p.x()));
    ymin = (std::min)(ymin, CGAL::to_double(p.y())); ymax = (std::max)(ymax, CGAL::to_double(p.y()));
  }
  for(auto e : edges(tm))
  {
    esum += std::sqrt(CGAL::to_double(CGAL::squared_distance(get(vpm, source(e, tm)), get(vpm, target(e, tm)))));
    ++ecount;
  }
  const double diagonal = std::hypot(xmax - xmin, ymax - ymin);
  const double h = choose_parameter(get_parameter(np, internal_np::target_edge_length), ecount ? esum / double(ecount) : 0.);
  if(!(h > 0.) || !std::isfinite(h))
    throw Invalid_input("quad_mesh_planar_domain: the target edge length must be a positive number, got " + std::to_string(h));
  if(h > diagonal)
    throw Invalid_input("quad_mesh_planar_domain: target edge length " + std::to_string(h) +
                        " larger than the domain (bounding-box diagonal " + std::to_string(diagonal) + ")");
  r.target_edge_length = h;
  const int iterations = choose_parameter(get_parameter(np, internal_np::smoothing_iterations), 30);
  const int sweeps = choose_parameter(get_parameter(np, internal_np::finishing_sweeps), 2);
  const int lm_iterations = choose_parameter(get_parameter(np, internal_np::finishing_iterations), 25);
  const double area_tolerance = choose_parameter(get_parameter(np, internal_np::boundary_area_tolerance), 4e-4);
  if(!(area_tolerance >= 0.) || !std::isfinite(area_tolerance))
    throw Invalid_input("quad_mesh_planar_domain: boundary_area_tolerance must be a non-negative number");
  if(iterations < 0 || sweeps < 0 || lm_iterations < 0)
    throw Invalid_input("quad_mesh_planar_domain: smoothing_iterations, finishing_iterations and finishing_sweeps must be non-negative");

  // ---- field, singularities, separatrices, blocks
  r.analysis = analyze_domain(tm, np);
  r.timings.analysis = clock.lap();
  auto cross = get(CGAL::dynamic_edge_property_t<std::complex<double> >(), tm);
  r.cross_field = compute_cross_field(tm, cross, np);
  r.timings.cross_field = clock.lap();
  r.singularities = detect_singularities(tm, cross, np);
  r.poincare_hopf = check_poincare_hopf(r.singularities, r.analysis.euler_characteristic, r.analysis.corner_index_quarters(),
                                        boundary_turning_quarters(tm, cross));
  r.timings.singularities = clock.lap();
  r.separatrices = trace_separatrices(tm, cross, r.singularities, r.analysis.corners, np);
  for(char interior : r.separatrices.singularity_interior) if(interior) ++r.interior_singularities;
  r.timings.separatrices = clock.lap();
  r.decomposition = build_block_decomposition(tm, r.separatrices, r.singularities, r.analysis.corners, np);
  r.timings.blocks = clock.lap();
  if(!r.decomposition.valid)
    throw std::runtime_error("quad_mesh_planar_domain: invalid block decomposition: " + r.decomposition.message);

  // ---- counts and TFI
  // boundary curves get enough segments for the straight quad edges to follow a curved boundary: within h/20 of
  // it, and slivers adding up to at most boundary_area_tolerance of the area (issue 5 asks h/10 and 1e-3; the
  // margin is for the finishing smoother, whose boundary vertices slide)
  r.subdivision = compute_subdivision(r.decomposition, h,
                                      boundary_minimum_segments(r.decomposition, h, area_tolerance, h / 20.));
  r.mesh = mesh_blocks(r.decomposition, r.subdivision);
  r.quad_block = r.mesh.quad_block;
  auto qualities = [](const Planar_quad_mesh& m) {
    std::vector<double> e;
    e.reserve(m.quads.size());
    for(const auto& q : m.quads)
      e.push_back(quad_quality({{m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]}}));
    return e;
  };
  r.quality_tfi = qualities(r.mesh);
  r.summary_tfi = summarize_quality(r.quality_tfi);
  r.timings.meshing = clock.lap();

  // ---- smoothing
  r.winslow = winslow_smoothing(r.mesh, np);
  r.quality_winslow = qualities(r.mesh);
  r.summary_winslow = summarize_quality(r.quality_winslow);
  r.summary_angle_smoothing = r.summary_winslow;
  r.timings.smoothing = clock.lap();
  if(sweeps > 0 || lm_iterations > 0)
  {
    // the input boundary, for the boundary vertices to slide on, and the corners, which stay
    std::vector<std::vector<std::array<double, 2> > > loops;
    for(auto h0 : r.analysis.boundary_loop_halfedges)
    {
      std::vector<std::array<double, 2> > loop;
      auto hh = h0;
      do
      {
        const auto& p = get(vpm, source(hh, tm));
        loop.push_back({{CGAL::to_double(p.x()), CGAL::to_double(p.y())}});
        hh = next(hh, tm);
      } while(hh != h0 && loop.size() <= num_halfedges(tm));
      loops.push_back(loop);
    }
    std::vector<std::array<double, 2> > keep;
    for(const auto& c : r.analysis.corners)
    {
      const auto& p = get(vpm, c.vertex);
      keep.push_back({{CGAL::to_double(p.x()), CGAL::to_double(p.y())}});
    }
    internal::quad_mesh::Stopwatch lm_clock;
    r.angle_smoothing = smooth_corner_angles(r.mesh, lm_iterations, loops, keep);
    r.timings.angle_smoothing = lm_clock.lap();
    r.summary_angle_smoothing = summarize_quality(qualities(r.mesh));
    if(sweeps > 0) r.finishing = optimize_corner_angles(r.mesh, sweeps, loops, keep);
  }
  r.quality = qualities(r.mesh);
  r.summary = summarize_quality(r.quality);
  r.timings.finishing = clock.lap();

  // ---- irregular vertices and output
  r.irregular_vertices = irregular_vertices(r.mesh);
  for(auto& iv : r.irregular_vertices)
  {
    if(iv.node >= 0) iv.singularity = r.decomposition.nodes[std::size_t(iv.node)].singularity;
    if(iv.on_boundary) ++r.irregular_boundary_vertices;
    else ++r.irregular_interior_vertices;
  }
  copy_to_quad_mesh(r.mesh, out);
  r.timings.total = total.lap();
  return r;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief lists the irregular vertices of a surface quad mesh: interior vertices of valence other than 4, and
 * boundary vertices whose valence differs from `max(1, round(angle / 90 degrees))`, the angle being the sum of
 * the 3D corner angles of the incident quads (as `quadcheck.py` classifies them).
 */
inline std::vector<Irregular_vertex> irregular_vertices(const Surface_quad_mesh& m)
{
  return internal::irregular_vertices_by_corner_angles(m, [](const auto& a, const auto& n, const auto& b) {
    const double u[3] = {n[0] - a[0], n[1] - a[1], n[2] - a[2]}, w[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
  });
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief everything `quad_mesh_surface()` computed, stage by stage.
 */
template <class TriangleMesh>
struct Surface_quad_mesh_result
{
  typedef typename Quad_mesh_result<TriangleMesh>::Timings Timings; ///< `meshing`: charts and TFI; `smoothing`: Winslow (square and surface)

  double target_edge_length = 0.;                            ///< \f$ h \f$ in force
  Domain_analysis<TriangleMesh> analysis;                   ///< the input surface
  Cross_field_result cross_field;                            ///< the Ginzburg–Landau solve
  std::vector<Singularity<TriangleMesh> > singularities;    ///< its singularities
  Poincare_hopf_check poincare_hopf;                         ///< sum of their indices against \f$ \chi \f$ and the corners
  Separatrix_set<TriangleMesh> separatrices;                 ///< the traced separatrices
  Block_decomposition<TriangleMesh> decomposition;           ///< the blocks
  Subdivision subdivision;                                   ///< segments per curve
  Surface_block_meshing_result blocks;                       ///< charts, the quad mesh as arrays (`blocks.mesh`, same order as `out`), per-stage qualities
  Quality_summary summary_tfi, summary_winslow, summary;     ///< \f$ \eta \f$ after TFI, after Winslow in the squares, final
  std::vector<Irregular_vertex> irregular_vertices;          ///< interior vertices of valence not 4, boundary vertices of valence not ideal
  std::size_t irregular_interior_vertices = 0;
  std::size_t irregular_boundary_vertices = 0;
  std::size_t interior_singularities = 0;                    ///< singularities not on the boundary
  Timings timings;
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief meshes a triangulated surface with a conforming all-quad mesh following a Ginzburg–Landau cross field.
 *
 * The stages: `analyze_domain()` → `compute_cross_field()` → `detect_singularities()` → `trace_separatrices()` →
 * `build_block_decomposition()` (on a surface: the surface re-triangulated with the separatrices as edges) →
 * `compute_subdivision()` (3D curve lengths) → `mesh_surface_blocks()` (a mean-value chart per block, TFI and
 * Winslow in its square, mapped back, Winslow on the surface) → `copy_to_quad_mesh()`. `np` is passed on to
 * every stage; `target_edge_length` defaults to the mean edge length of `tm`.
 *
 * \throws Invalid_input if `tm` is empty, or `target_edge_length` is not positive and finite or larger than the
 *         bounding-box diagonal, or a block has no one-to-one parameterisation
 * \throws std::runtime_error if the block decomposition is not valid or the opposite-side equations have no
 *         positive integer solution
 */
template <class TriangleMesh, class QuadMesh, class NamedParameters = parameters::Default_named_parameters>
Surface_quad_mesh_result<TriangleMesh> quad_mesh_surface(const TriangleMesh& tm, QuadMesh& out,
                                                         const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));

  internal::quad_mesh::Stopwatch total, clock;
  Surface_quad_mesh_result<TriangleMesh> r;
  if(faces(tm).empty()) throw Invalid_input("quad_mesh_surface: the triangle mesh is empty");
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, esum = 0.;
  std::size_t ecount = 0;
  for(auto v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    const double c[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    for(int d = 0; d < 3; ++d) { lo[d] = (std::min)(lo[d], c[d]); hi[d] = (std::max)(hi[d], c[d]); }
  }
  for(auto e : edges(tm))
  {
    esum += std::sqrt(CGAL::to_double(CGAL::squared_distance(get(vpm, source(e, tm)), get(vpm, target(e, tm)))));
    ++ecount;
  }
  const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double h = choose_parameter(get_parameter(np, internal_np::target_edge_length), ecount ? esum / double(ecount) : 0.);
  if(!(h > 0.) || !std::isfinite(h))
    throw Invalid_input("quad_mesh_surface: the target edge length must be a positive number, got " + std::to_string(h));
  if(h > diagonal)
    throw Invalid_input("quad_mesh_surface: target edge length " + std::to_string(h) +
                        " larger than the surface (bounding-box diagonal " + std::to_string(diagonal) + ")");
  r.target_edge_length = h;

  r.analysis = analyze_domain(tm, np);
  r.timings.analysis = clock.lap();
  auto cross = get(CGAL::dynamic_edge_property_t<std::complex<double> >(), tm);
  r.cross_field = compute_cross_field(tm, cross, np);
  r.timings.cross_field = clock.lap();
  r.singularities = detect_singularities(tm, cross, np);
  r.poincare_hopf = check_poincare_hopf(r.singularities, r.analysis.euler_characteristic, r.analysis.corner_index_quarters(),
                                        boundary_turning_quarters(tm, cross));
  for(const auto& s : r.singularities) if(!s.on_boundary) ++r.interior_singularities;
  r.timings.singularities = clock.lap();
  r.separatrices = trace_separatrices(tm, cross, r.singularities, r.analysis.corners, np);
  r.timings.separatrices = clock.lap();
  r.decomposition = build_block_decomposition(tm, r.separatrices, r.singularities, r.analysis.corners, np);
  r.timings.blocks = clock.lap();
  if(!r.decomposition.valid)
    throw std::runtime_error("quad_mesh_surface: invalid block decomposition: " + r.decomposition.message);

  r.subdivision = compute_subdivision(r.decomposition, h);
  r.blocks = mesh_surface_blocks(r.decomposition, r.subdivision, np);
  const double counts_and_blocks = clock.lap();
  r.timings.smoothing = r.blocks.time_smoothing;
  r.timings.meshing = counts_and_blocks - r.blocks.time_smoothing; // counts, charts, TFI, mapping
  r.summary_tfi = summarize_quality(r.blocks.quality_tfi);
  r.summary_winslow = summarize_quality(r.blocks.quality_winslow_parameter);
  r.summary = summarize_quality(r.blocks.quality);
  r.irregular_vertices = irregular_vertices(r.blocks.mesh);
  for(auto& iv : r.irregular_vertices)
  {
    if(iv.node >= 0) iv.singularity = r.decomposition.nodes[std::size_t(iv.node)].singularity;
    if(iv.on_boundary) ++r.irregular_boundary_vertices;
    else ++r.irregular_interior_vertices;
  }
  copy_to_quad_mesh(r.blocks.mesh, out);
  r.timings.total = total.lap();
  return r;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_QUAD_MESH_H
