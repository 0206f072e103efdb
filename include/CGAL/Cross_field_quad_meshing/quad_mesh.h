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
#include <CGAL/Cross_field_quad_meshing/internal/field_turn_scan.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/Face_filtered_graph.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <exception>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>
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
  /// singularities made boundary nodes (`Separatrix_set::singularity_boundary_blocks`): each is an irregular boundary
  /// vertex that is not at a domain corner
  std::size_t boundary_node_singularities = 0;
  Timings timings;
  /// set when the first block decomposition was not valid and the one kept was built on a 1-to-4 split copy of the
  /// domain (`split_triangles_1_to_4()`, `Block_decomposition::Stats::refined_retry`): `analysis`, `singularities`,
  /// `separatrices` and `decomposition` then refer to this copy (the same boundary polyline and corners, four times
  /// the faces), which the result keeps alive; null otherwise, when they refer to the input mesh
  std::shared_ptr<TriangleMesh> refined_mesh;
  /// with `refined_mesh`: the face of the input mesh each of its faces lies in, and the input vertex each of its
  /// first vertices is (the others are edge midpoints)
  std::map<typename boost::graph_traits<TriangleMesh>::face_descriptor,
           typename boost::graph_traits<TriangleMesh>::face_descriptor> refined_face_parent;
  std::map<typename boost::graph_traits<TriangleMesh>::vertex_descriptor,
           typename boost::graph_traits<TriangleMesh>::vertex_descriptor> refined_vertex_parent;
  /// a domain of several connected components: the result of each, meshed on its own (see `quad_mesh_planar_domain()`);
  /// empty for a connected domain
  std::vector<Quad_mesh_result> components;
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

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief splits every triangle of `tm` into four at the midpoints of its edges, into `out` (cleared first).
 *
 * The vertices of `tm` keep their points and every edge gets one new vertex at its midpoint, so a straight boundary
 * edge stays straight: the boundary polyline, the area, the corners and the Euler characteristic are those of `tm`,
 * with four times the faces (the schemes of CGAL's `Subdivision_method_3` move the vertices). Each new triangle has
 * the orientation of the face it lies in. `quad_mesh_planar_domain()` retries on such a copy.
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` whose faces are triangles
 * \tparam OutputMesh a model of `MutableFaceGraph` whose internal vertex point map takes the points of `tm`
 * \param face_parent if not null, receives for each face of `out` the face of `tm` it lies in
 * \param vertex_parent if not null, receives for each vertex of `out` that is a vertex of `tm` that vertex
 * \param np optional `vertex_point_map` of `tm`
 * \throws Invalid_input if a face of `tm` is not a triangle
 */
template <class TriangleMesh, class OutputMesh, class NamedParameters = parameters::Default_named_parameters>
void split_triangles_1_to_4(
  const TriangleMesh& tm, OutputMesh& out,
  std::map<typename boost::graph_traits<OutputMesh>::face_descriptor, typename boost::graph_traits<TriangleMesh>::face_descriptor>* face_parent = nullptr,
  std::map<typename boost::graph_traits<OutputMesh>::vertex_descriptor, typename boost::graph_traits<TriangleMesh>::vertex_descriptor>* vertex_parent = nullptr,
  const NamedParameters& np = parameters::default_values())
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename boost::graph_traits<OutputMesh>::vertex_descriptor out_vertex;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = parameters::choose_parameter(parameters::get_parameter(np, internal_np::vertex_point),
                                               get_const_property_map(CGAL::vertex_point, tm));
  auto out_vpm = get(CGAL::vertex_point, out);
  CGAL::clear(out);
  std::map<typename GT::vertex_descriptor, out_vertex> at_vertex;
  for(auto v : vertices(tm))
  {
    const out_vertex w = add_vertex(out);
    put(out_vpm, w, get(vpm, v));
    at_vertex[v] = w;
    if(vertex_parent) (*vertex_parent)[w] = v;
  }
  std::map<typename GT::edge_descriptor, out_vertex> at_edge;
  for(auto e : edges(tm))
  {
    const out_vertex w = add_vertex(out);
    put(out_vpm, w, CGAL::midpoint(get(vpm, source(e, tm)), get(vpm, target(e, tm))));
    at_edge[e] = w;
  }
  for(auto f : faces(tm))
  {
    const auto h0 = halfedge(f, tm), h1 = next(h0, tm), h2 = next(h1, tm);
    if(next(h2, tm) != h0) throw Invalid_input("split_triangles_1_to_4: a face is not a triangle");
    const out_vertex a = at_vertex[source(h0, tm)], b = at_vertex[target(h0, tm)], c = at_vertex[target(h1, tm)];
    const out_vertex ab = at_edge[edge(h0, tm)], bc = at_edge[edge(h1, tm)], ca = at_edge[edge(h2, tm)];
    const std::array<std::array<out_vertex, 3>, 4> parts = {{{{a, ab, ca}}, {{ab, b, bc}}, {{ca, bc, c}}, {{ab, bc, ca}}}};
    for(const auto& t : parts)
    {
      const auto g = CGAL::Euler::add_face(t, out);
      if(face_parent) (*face_parent)[g] = f;
    }
  }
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

// The first try on one connected domain (`r.analysis` set): field (into `cross`), singularities, separatrices and
// blocks; the stage timings are added to those of `r`.
template <class TriangleMesh, class CrossMap, class NamedParameters>
void build_blocks_once(const TriangleMesh& tm, CrossMap& cross, const NamedParameters& np,
                       Quad_mesh_result<TriangleMesh>& r, Stopwatch& clock)
{
  r.cross_field = compute_cross_field(tm, cross, np);
  r.timings.cross_field += clock.lap();
  r.singularities = detect_singularities(tm, cross, np);
  r.poincare_hopf = check_poincare_hopf(r.singularities, r.analysis.euler_characteristic, r.analysis.corner_index_quarters(),
                                        boundary_turning_quarters(tm, cross));
  r.timings.singularities += clock.lap();
  r.separatrices = trace_separatrices(tm, cross, r.singularities, r.analysis.corners, np);
  r.timings.separatrices += clock.lap();
  r.decomposition = build_block_decomposition(tm, r.separatrices, r.singularities, r.analysis.corners, np);
  r.timings.blocks += clock.lap();
}

// mean edge length of a mesh
template <class TriangleMesh, class VPM>
double mean_triangle_edge_length(const TriangleMesh& tm, const VPM& vpm)
{
  double sum = 0.;
  std::size_t n = 0;
  for(auto e : edges(tm))
  {
    sum += std::sqrt(CGAL::to_double(CGAL::squared_distance(get(vpm, source(e, tm)), get(vpm, target(e, tm)))));
    ++n;
  }
  return n ? sum / double(n) : 0.;
}

// The retry on a finer mesh, when the first try's decomposition is not valid: field, singularities, separatrices and
// blocks again on the 1-to-4 split copy of `tm` (split_triangles_1_to_4(): same boundary and corners), with the
// coherence length scaled like the mean edge length (about halved: the field of the same relative resolution; at the
// input's eps the copy's blocks stay invalid on flatmesh.off). On the finer mesh a cancelled dipole of the discrete
// field next to a hole may vanish, and field lines that missed a node by a fraction of an edge may meet it
// (Directional's flatmesh.off: 72 valid blocks on the copy). When the copy's decomposition is valid, `r` takes its
// analysis, field, singularities, separatrices and blocks (`refined_mesh`, `stats.refined_retry`); otherwise `r` is
// left as it was. Returns whether it was replaced.
template <class TriangleMesh, class NamedParameters>
bool retry_on_split_copy(const TriangleMesh& tm, const NamedParameters& np, Quad_mesh_result<TriangleMesh>& r,
                         Stopwatch& clock)
{
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = parameters::choose_parameter(parameters::get_parameter(np, internal_np::vertex_point),
                                               get_const_property_map(CGAL::vertex_point, tm));
  auto copy = std::make_shared<TriangleMesh>();
  Quad_mesh_result<TriangleMesh> c;
  split_triangles_1_to_4(tm, *copy, &c.refined_face_parent, &c.refined_vertex_parent, np);
  // the copy has its own points: its internal vertex point map replaces a given one
  const auto copy_vpm = get_const_property_map(CGAL::vertex_point, *copy);
  const double edge = mean_triangle_edge_length(tm, vpm), copy_edge = mean_triangle_edge_length(*copy, copy_vpm);
  const double eps = parameters::choose_parameter(parameters::get_parameter(np, internal_np::coherence_length), edge);
  const auto copy_np = np.vertex_point_map(copy_vpm).coherence_length(edge > 0. ? eps * copy_edge / edge : eps);
  c.analysis = analyze_domain(*copy, copy_np);
  r.timings.analysis += clock.lap();
  auto cross = get(CGAL::dynamic_edge_property_t<std::complex<double> >(), *copy);
  c.timings = r.timings;
  build_blocks_once(*copy, cross, copy_np, c, clock);
  r.timings = c.timings;
  if(!c.decomposition.valid || c.analysis.corners.size() != r.analysis.corners.size()) return false;
  c.decomposition.stats.refined_retry = true;
  r.analysis = std::move(c.analysis);
  r.cross_field = std::move(c.cross_field);
  r.singularities = std::move(c.singularities);
  r.poincare_hopf = c.poincare_hopf;
  r.separatrices = std::move(c.separatrices);
  r.decomposition = std::move(c.decomposition);
  r.refined_face_parent = std::move(c.refined_face_parent);
  r.refined_vertex_parent = std::move(c.refined_vertex_parent);
  r.refined_mesh = copy;
  return true;
}

// The stages after the blocks, on the mesh `tm` the decomposition of `r` was built on (the input or its split copy)
template <class TriangleMesh, class VPM, class NamedParameters>
void mesh_decomposition(const TriangleMesh& tm, const VPM& vpm, double h, const NamedParameters& np,
                        Quad_mesh_result<TriangleMesh>& r, Stopwatch& clock);

// The stages on one connected domain, from the cross field on (`r.analysis` and `r.target_edge_length` are set;
// `quad_mesh_planar_domain()` has checked the parameters); `clock` times each stage. Of the decompositions of the
// first try, of the retry on the split copy (retry_on_split_copy()) and of the boundary-node retry
// (retry_with_boundary_nodes(), on `tm`), the first valid one is kept.
template <class TriangleMesh, class VPM, class NamedParameters>
void mesh_connected_domain(const TriangleMesh& tm, const VPM& vpm, double h, const NamedParameters& np,
                           Quad_mesh_result<TriangleMesh>& r, Stopwatch& clock)
{
  auto cross = get(CGAL::dynamic_edge_property_t<std::complex<double> >(), tm);
  build_blocks_once(tm, cross, np, r, clock);
  if(!r.decomposition.valid && !retry_on_split_copy(tm, np, r, clock))
  {
    retry_with_boundary_nodes(tm, cross, r.singularities, r.analysis.corners, r.separatrices, r.decomposition, np);
    r.timings.blocks += clock.lap();
  }
  for(char interior : r.separatrices.singularity_interior) if(interior) ++r.interior_singularities;
  for(int n : r.separatrices.singularity_boundary_blocks) if(n > 0) ++r.boundary_node_singularities;
  if(!r.decomposition.valid)
    throw std::runtime_error("quad_mesh_planar_domain: invalid block decomposition: " + r.decomposition.message);
  if(r.refined_mesh)
    mesh_decomposition(*r.refined_mesh, get_const_property_map(CGAL::vertex_point, *r.refined_mesh), h, np, r, clock);
  else
    mesh_decomposition(tm, vpm, h, np, r, clock);
}

template <class TriangleMesh, class VPM, class NamedParameters>
void mesh_decomposition(const TriangleMesh& tm, const VPM& vpm, double h, const NamedParameters& np,
                        Quad_mesh_result<TriangleMesh>& r, Stopwatch& clock)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const int sweeps = choose_parameter(get_parameter(np, internal_np::finishing_sweeps), 2);
  const int lm_iterations = choose_parameter(get_parameter(np, internal_np::finishing_iterations), 25);
  const double area_tolerance = choose_parameter(get_parameter(np, internal_np::boundary_area_tolerance), 4e-4);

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
}

// a domain of several connected components, meshed one component at a time (defined below)
template <class TriangleMesh, class VPM, class NamedParameters>
void mesh_components(const TriangleMesh& tm, const VPM& vpm, double h, const NamedParameters& np,
                     Quad_mesh_result<TriangleMesh>& r);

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
 * <b>Retries.</b> When the first block decomposition is not valid, the field, singularities, separatrices and
 * blocks are computed again on the 1-to-4 split copy of the domain (`split_triangles_1_to_4()`: the same boundary
 * polyline and corners; \f$ \varepsilon \f$ scaled like the mean edge length, the default tracing step and patch
 * radii those of the finer mesh); if that one is
 * valid it is kept (`decomposition.stats.refined_retry`) and the quad mesh is built from it: `analysis`,
 * `singularities`, `separatrices` and `decomposition` then refer to `refined_mesh` (kept alive by the result), not to
 * `tm`, and `refined_face_parent` maps its faces to those of `tm`. Otherwise the first try is kept and
 * `retry_with_boundary_nodes()` runs on `tm`. \f$ h \f$ is that of `tm` either way.
 *
 * <b>Several connected components</b> (e.g. the parts of a .poly that touch at a single point, which the
 * triangulation splits there): each component is copied (`copy_face_graph()`) and meshed on its own, with the
 * same \f$ h \f$, so each gets its own cross field, singularities, separatrices and blocks (a field is only
 * defined per component; the counts of one component do not constrain another's). `components[i]` is the result of
 * component `i` (components numbered by their first face in `faces(tm)`); its descriptors refer to its copy (or to
 * that copy's `refined_mesh`), which does not outlive the call, and its tracing callbacks are cleared. The other members join them, component after
 * component, and refer to `tm`: `mesh` (one quad mesh; where components touch at a point, each keeps its own vertex
 * there), `quad_block` and the blocks of `decomposition`, the qualities and summaries, irregular vertices,
 * `singularities` and `separatrices` (faces of `tm`; corner indices into `analysis.corners`; boundary loops
 * numbered component after component), `subdivision`, and sums of the counters and timings. `analysis` is that
 * of `tm`. `TriangleMesh` must then also be a default-constructible model of `MutableFaceGraph`.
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
  if(r.analysis.connected_components > 1)
  { // every stage assumes one connected domain (one field, one block graph): mesh each component on its own
    internal::quad_mesh::mesh_components(tm, vpm, h, np, r);
    copy_to_quad_mesh(r.mesh, out);
    r.timings.total = total.lap();
    return r;
  }
  internal::quad_mesh::mesh_connected_domain(tm, vpm, h, np, r, clock);
  copy_to_quad_mesh(r.mesh, out);
  r.timings.total = total.lap();
  return r;
}

namespace internal {
namespace quad_mesh {

// appends the quad mesh `p` of a component to `all`: its vertices, blocks, nodes and curves numbered after those of `all`
inline void append_mesh(Planar_quad_mesh& all, const Planar_quad_mesh& p)
{
  const std::size_t V = all.points.size(), N = all.node_vertex.size();
  const int B = int(all.blocks.size());
  auto vertex = [V](std::size_t v) { return v == Planar_quad_mesh::npos ? v : v + V; };
  if(all.points.empty()) all.z = p.z;
  all.points.insert(all.points.end(), p.points.begin(), p.points.end());
  for(auto q : p.quads) { for(auto& v : q) v += V; all.quads.push_back(q); }
  for(int b : p.quad_block) all.quad_block.push_back(b + B);
  all.fixed.insert(all.fixed.end(), p.fixed.begin(), p.fixed.end());
  for(int n : p.vertex_node) all.vertex_node.push_back(n >= 0 ? n + int(N) : n);
  for(std::size_t v : p.node_vertex) all.node_vertex.push_back(vertex(v));
  for(auto c : p.curve_vertices) { for(auto& v : c) v = vertex(v); all.curve_vertices.push_back(c); }
  for(auto g : p.blocks) { for(auto& v : g.vertices) v = vertex(v); all.blocks.push_back(g); }
}

// the summary of two sets of quads from theirs
inline Quality_summary join_summaries(const Quality_summary& a, const Quality_summary& b)
{
  if(a.quads == 0) return b;
  if(b.quads == 0) return a;
  Quality_summary s;
  s.quads = a.quads + b.quads;
  const double wa = double(a.quads) / double(s.quads), wb = double(b.quads) / double(s.quads);
  s.min = (std::min)(a.min, b.min);
  s.max = (std::max)(a.max, b.max);
  s.mean = wa * a.mean + wb * b.mean;
  s.fraction_above_0_9 = wa * a.fraction_above_0_9 + wb * b.fraction_above_0_9;
  s.invalid = a.invalid + b.invalid;
  return s;
}

// The numbering of a component's elements in the joined result: faces of the copy -> faces of tm, the corners of the
// copy -> indices into the corners of tm, and the counts of the components before it.
template <class TriangleMesh>
struct Component_numbering
{
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  std::map<face_descriptor, face_descriptor> face;
  std::vector<int> corner;
  std::size_t singularities = 0, separatrices = 0, loops = 0, triangulation_vertices = 0, nodes = 0, curves = 0, blocks = 0;
  face_descriptor operator()(face_descriptor f) const
  {
    const auto it = face.find(f);
    return it == face.end() ? boost::graph_traits<TriangleMesh>::null_face() : it->second;
  }
};

template <class TriangleMesh>
void append_separatrices(Separatrix_set<TriangleMesh>& all, const Separatrix_set<TriangleMesh>& p,
                         const Component_numbering<TriangleMesh>& k)
{
  auto faces = [&k](std::vector<typename Component_numbering<TriangleMesh>::face_descriptor>& fs) { for(auto& f : fs) f = k(f); };
  auto end_index = [&k](Separatrix_end_kind kind, std::size_t i) -> std::size_t {
    switch(kind)
    {
      case Separatrix_end_kind::SINGULARITY: return i + k.singularities;
      case Separatrix_end_kind::CORNER: return i < k.corner.size() ? std::size_t(k.corner[i]) : i;
      case Separatrix_end_kind::BOUNDARY: return i + k.loops;
      case Separatrix_end_kind::T_JUNCTION: return i + k.separatrices;
      default: return i;
    }
  };
  for(Separatrix<TriangleMesh> s : p.separatrices)
  {
    s.id += k.separatrices;
    faces(s.faces); faces(s.crossed_faces); faces(s.segment_faces);
    s.start_index = end_index(s.start_kind, s.start_index);
    s.end_index = end_index(s.end_kind, s.end_index);
    for(auto& c : s.crossed) c += k.separatrices;
    all.separatrices.push_back(s);
  }
  all.traced += p.traced; all.kept += p.kept; all.redundant_removed += p.redundant_removed;
  all.limit_cycles += p.limit_cycles; all.limit_cycles_cut += p.limit_cycles_cut;
  all.limit_cycles_removed += p.limit_cycles_removed; all.start_anomalies += p.start_anomalies;
  all.starts_on_tile += p.starts_on_tile;
  all.patch_radius.insert(all.patch_radius.end(), p.patch_radius.begin(), p.patch_radius.end());
  all.singularity_interior.insert(all.singularity_interior.end(), p.singularity_interior.begin(), p.singularity_interior.end());
  all.singularity_boundary_blocks.insert(all.singularity_boundary_blocks.end(), p.singularity_boundary_blocks.begin(), p.singularity_boundary_blocks.end());
  all.singularity_node.insert(all.singularity_node.end(), p.singularity_node.begin(), p.singularity_node.end());
  for(int c : p.singularity_corner) all.singularity_corner.push_back(c >= 0 && std::size_t(c) < k.corner.size() ? k.corner[std::size_t(c)] : c);
  for(int c : p.singularity_tip_corner) all.singularity_tip_corner.push_back(c >= 0 && std::size_t(c) < k.corner.size() ? k.corner[std::size_t(c)] : c);
  for(std::size_t c = 0; c < p.corner_valence.size() && c < k.corner.size(); ++c)
    if(k.corner[c] >= 0 && std::size_t(k.corner[c]) < all.corner_valence.size()) all.corner_valence[std::size_t(k.corner[c])] = p.corner_valence[c];
  all.warnings.insert(all.warnings.end(), p.warnings.begin(), p.warnings.end());
  if(all.step == 0.) { all.step = p.step; all.length_bound = p.length_bound; }
}

template <class TriangleMesh>
void append_decomposition(Block_decomposition<TriangleMesh>& all, const Block_decomposition<TriangleMesh>& p,
                          const Component_numbering<TriangleMesh>& k, std::size_t component)
{
  for(auto n : p.nodes)
  {
    if(n.singularity >= 0) n.singularity += int(k.singularities);
    if(n.corner >= 0 && std::size_t(n.corner) < k.corner.size()) n.corner = k.corner[std::size_t(n.corner)];
    n.vertex += k.triangulation_vertices;
    all.nodes.push_back(n);
  }
  for(auto c : p.curves)
  {
    c.source += k.nodes; c.target += k.nodes;
    if(c.separatrix >= 0) c.separatrix += int(k.separatrices);
    if(c.boundary_loop >= 0) c.boundary_loop += int(k.loops);
    for(auto& v : c.vertices) v += k.triangulation_vertices;
    all.curves.push_back(c);
  }
  for(auto b : p.blocks)
  {
    for(auto& n : b.corners) n += k.nodes;
    for(auto& n : b.t_junctions) n += k.nodes;
    for(auto& n : b.reflex_nodes) n += k.nodes;
    for(auto& n : b.boundary_nodes) n += k.nodes;
    for(auto& side : b.sides) for(auto& sc : side) sc.curve += k.curves;
    all.blocks.push_back(b);
  }
  // the triangulations side by side (Surface_mesh::join numbers the appended elements after the existing ones)
  all.face_block.resize(all.triangulation.num_faces(), -1);
  all.triangulation += p.triangulation;
  for(int b : p.face_block) all.face_block.push_back(b >= 0 ? b + int(k.blocks) : b);
  auto& S = all.stats;
  const auto& P = p.stats;
  S.traced += P.traced; S.kept += P.kept; S.redundant_removed += P.redundant_removed; S.limit_cycles += P.limit_cycles;
  S.t_junctions += P.t_junctions; S.triangular_blocks_repaired += P.triangular_blocks_repaired;
  S.separatrices_continued += P.separatrices_continued; S.separatrices_used += P.separatrices_used;
  S.singularities_misplaced += P.singularities_misplaced; S.non_disk_cuts += P.non_disk_cuts;
  S.boundary_node_retry = S.boundary_node_retry || P.boundary_node_retry;
  S.refined_retry = S.refined_retry || P.refined_retry;
  all.area += p.area;
  all.holes += p.holes;                  // hole faces: the relation V - E + F = 1 + components still holds
  all.graph_components += p.graph_components;
  all.euler_characteristic += p.euler_characteristic;
  all.valid = (component == 0 || all.valid) && p.valid;
  if(!p.message.empty()) all.message += "component " + std::to_string(component) + ": " + p.message;
  for(std::size_t id : p.used_separatrices) all.used_separatrices.push_back(id + k.separatrices);
  for(std::size_t id : p.removed_for_repair) all.removed_for_repair.push_back(id + k.separatrices);
}

template <class TriangleMesh, class VPM, class NamedParameters>
void mesh_components(const TriangleMesh& tm, const VPM& vpm, double h, const NamedParameters& np,
                     Quad_mesh_result<TriangleMesh>& r)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  // component of every face, across edges (as analyze_domain() counts them), numbered by first face
  auto component = get(CGAL::dynamic_face_property_t<std::size_t>(), tm);
  const std::size_t none = std::size_t(-1);
  for(face_descriptor f : faces(tm)) put(component, f, none);
  std::size_t count = 0;
  for(face_descriptor f0 : faces(tm))
  {
    if(get(component, f0) != none) continue;
    std::vector<face_descriptor> stack(1, f0);
    put(component, f0, count);
    while(!stack.empty())
    {
      const face_descriptor f = stack.back();
      stack.pop_back();
      for(auto hh : halfedges_around_face(halfedge(f, tm), tm))
      {
        const face_descriptor g = face(opposite(hh, tm), tm);
        if(g != GT::null_face() && get(component, g) == none) { put(component, g, count); stack.push_back(g); }
      }
    }
    ++count;
  }
  std::map<vertex_descriptor, int> corner_of;
  for(std::size_t c = 0; c < r.analysis.corners.size(); ++c) corner_of[r.analysis.corners[c].vertex] = int(c);
  r.target_edge_length = h;
  r.separatrices.corner_valence.assign(r.analysis.corners.size(), 0);
  r.decomposition.valid = true;
  r.mesh = Planar_quad_mesh();
  Component_numbering<TriangleMesh> k;
  for(std::size_t i = 0; i < count; ++i)
  {
    const CGAL::Face_filtered_graph<TriangleMesh> part_view(tm, i, component);
    TriangleMesh part;
    std::vector<std::pair<vertex_descriptor, vertex_descriptor> > v2v;
    std::vector<std::pair<face_descriptor, face_descriptor> > f2f;
    CGAL::copy_face_graph(part_view, part, CGAL::parameters::vertex_point_map(vpm)
                                            .vertex_to_vertex_output_iterator(std::back_inserter(v2v))
                                            .face_to_face_output_iterator(std::back_inserter(f2f)));
    // the same h for every component; the copy has its own points: its internal vertex point map replaces a given one
    const auto part_vpm = get_const_property_map(CGAL::vertex_point, part);
    const auto part_np = np.vertex_point_map(part_vpm);
    Stopwatch part_total, part_clock;
    Quad_mesh_result<TriangleMesh> c;
    c.target_edge_length = h;
    c.analysis = analyze_domain(part, part_np);
    c.timings.analysis = part_clock.lap();
    mesh_connected_domain(part, part_vpm, h, part_np, c, part_clock);
    c.timings.total = part_total.lap();
    // faces and vertices of the copy, or of its split copy when the component's blocks were built on that one
    k.face.clear();
    for(const auto& ff : f2f) k.face[ff.second] = ff.first;
    std::map<vertex_descriptor, vertex_descriptor> to_tm;
    for(const auto& vv : v2v) to_tm[vv.second] = vv.first;
    if(c.refined_mesh)
    {
      std::map<face_descriptor, face_descriptor> split_face;
      for(const auto& ff : c.refined_face_parent) split_face[ff.first] = k(ff.second);
      k.face.swap(split_face);
      std::map<vertex_descriptor, vertex_descriptor> split_vertex;
      for(const auto& vv : c.refined_vertex_parent) split_vertex[vv.first] = to_tm[vv.second];
      to_tm.swap(split_vertex);
    }
    k.corner.clear();
    for(const auto& pc : c.analysis.corners)
    {
      const auto it = corner_of.find(to_tm[pc.vertex]);
      k.corner.push_back(it == corner_of.end() ? -1 : it->second);
    }
    k.nodes = r.decomposition.nodes.size();
    k.curves = r.decomposition.curves.size();
    k.blocks = r.decomposition.blocks.size();
    k.triangulation_vertices = r.decomposition.triangulation.num_vertices();
    k.separatrices = r.separatrices.separatrices.size();
    k.singularities = r.singularities.size();
    const std::size_t vertices_before = r.mesh.points.size();

    for(auto s : c.singularities)
    {
      s.face = k(s.face);
      for(auto& f : s.critical_faces) f = k(f);
      r.singularities.push_back(s);
    }
    r.poincare_hopf.sum_of_indices += c.poincare_hopf.sum_of_indices;
    r.poincare_hopf.expected += c.poincare_hopf.expected;
    r.poincare_hopf.boundary_turning_quarters += c.poincare_hopf.boundary_turning_quarters;
    r.poincare_hopf.holds = (i == 0 || r.poincare_hopf.holds) && c.poincare_hopf.holds;
    r.cross_field.converged = (i == 0 || r.cross_field.converged) && c.cross_field.converged;
    r.cross_field.newton_iterations += c.cross_field.newton_iterations;
    r.cross_field.energy += c.cross_field.energy;
    r.cross_field.residual = (std::max)(r.cross_field.residual, c.cross_field.residual);
    r.cross_field.coherence_length = (std::max)(r.cross_field.coherence_length, c.cross_field.coherence_length);
    append_separatrices(r.separatrices, c.separatrices, k);
    append_decomposition(r.decomposition, c.decomposition, k, i);
    k.loops += c.analysis.boundary_loops;

    auto& S = r.subdivision;
    const auto& cs = c.subdivision;
    S.target_edge_length = h;
    S.segments.insert(S.segments.end(), cs.segments.begin(), cs.segments.end());
    S.lengths.insert(S.lengths.end(), cs.lengths.begin(), cs.lengths.end());
    S.targets.insert(S.targets.end(), cs.targets.begin(), cs.targets.end());
    S.minimum_segments.insert(S.minimum_segments.end(), cs.minimum_segments.begin(), cs.minimum_segments.end());
    S.equations += cs.equations; S.free_variables += cs.free_variables; S.curves_refined += cs.curves_refined;
    S.objective += cs.objective; S.continuous_objective += cs.continuous_objective;
    S.max_relative_deviation = (std::max)(S.max_relative_deviation, cs.max_relative_deviation);

    append_mesh(r.mesh, c.mesh);
    r.quality_tfi.insert(r.quality_tfi.end(), c.quality_tfi.begin(), c.quality_tfi.end());
    r.quality_winslow.insert(r.quality_winslow.end(), c.quality_winslow.begin(), c.quality_winslow.end());
    r.quality.insert(r.quality.end(), c.quality.begin(), c.quality.end());
    r.summary_angle_smoothing = join_summaries(r.summary_angle_smoothing, c.summary_angle_smoothing);
    r.winslow.iterations = (std::max)(r.winslow.iterations, c.winslow.iterations);
    r.winslow.converged = (i == 0 || r.winslow.converged) && c.winslow.converged;
    r.winslow.relaxed_steps += c.winslow.relaxed_steps;
    r.winslow.stopped_by_validity = r.winslow.stopped_by_validity || c.winslow.stopped_by_validity;
    r.winslow.last_displacement = (std::max)(r.winslow.last_displacement, c.winslow.last_displacement);
    r.winslow.invalid_before += c.winslow.invalid_before; r.winslow.invalid_after += c.winslow.invalid_after;
    r.winslow.free_vertices += c.winslow.free_vertices;
    r.angle_smoothing.iterations += c.angle_smoothing.iterations; r.angle_smoothing.rejected += c.angle_smoothing.rejected;
    r.angle_smoothing.converged = (i == 0 || r.angle_smoothing.converged) && c.angle_smoothing.converged;
    r.angle_smoothing.energy_before += c.angle_smoothing.energy_before; r.angle_smoothing.energy_after += c.angle_smoothing.energy_after;
    r.angle_smoothing.free_vertices += c.angle_smoothing.free_vertices; r.angle_smoothing.sliding_vertices += c.angle_smoothing.sliding_vertices;
    r.finishing.sweeps = (std::max)(r.finishing.sweeps, c.finishing.sweeps); r.finishing.moves += c.finishing.moves;
    for(auto iv : c.irregular_vertices)
    {
      iv.vertex += vertices_before;
      if(iv.node >= 0) iv.node += int(k.nodes);
      if(iv.singularity >= 0) iv.singularity += int(k.singularities);
      r.irregular_vertices.push_back(iv);
    }
    r.irregular_interior_vertices += c.irregular_interior_vertices;
    r.irregular_boundary_vertices += c.irregular_boundary_vertices;
    r.interior_singularities += c.interior_singularities;
    r.boundary_node_singularities += c.boundary_node_singularities;
    auto& T = r.timings;
    const auto& ct = c.timings;
    T.analysis += ct.analysis; T.cross_field += ct.cross_field; T.singularities += ct.singularities;
    T.separatrices += ct.separatrices; T.blocks += ct.blocks; T.meshing += ct.meshing; T.smoothing += ct.smoothing;
    T.finishing += ct.finishing; T.angle_smoothing += ct.angle_smoothing;
    // the callbacks refer to the copy, which is about to go
    c.separatrices.continue_tracing = nullptr;
    c.separatrices.trace_cut = nullptr;
    c.separatrices.trace_planar_cut = nullptr;
    r.components.push_back(std::move(c));
  }
  r.quad_block = r.mesh.quad_block;
  r.summary_tfi = summarize_quality(r.quality_tfi);
  r.summary_winslow = summarize_quality(r.quality_winslow);
  r.summary = summarize_quality(r.quality);
}

} // namespace quad_mesh
} // namespace internal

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
 * \brief the default of `quad_mesh_surface()`'s named parameter `turn_scan` (the number of turns of a closed
 * feature-free surface's cross field always tried; 0: no scan). Off: fewest blocks is not always the better quad
 * mesh. On the small bench meshes (about 3.5k triangles) 6 turns give the sphere 33 -> 10 blocks and the torus
 * 283 -> 188 with η as good or better, but on the large ones (47k and 31k triangles) the sphere's 14 blocks instead of
 * 20 mesh worse (η mean 0.946 -> 0.923, fraction above 0.9 95 % -> 68 %) and the torus's 39 instead of 429 too
 * (0.985 -> 0.964, 99.6 % -> 99.1 %).
 */
constexpr std::size_t surface_turn_scan_default = 0;

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief the default of `quad_mesh_surface()`'s named parameter `turn_scan_rescue`: on a closed feature-free
 * surface whose solved field's decomposition is invalid or cannot be meshed, the number of turns then scanned (as
 * `turn_scan` does) before giving up; 0: none. Meshes that succeed unturned are not changed; `eight.off`, whose
 * unturned decomposition forces chords to 0 segments, meshes from its 30-degree turn (51 blocks).
 */
constexpr std::size_t surface_turn_scan_rescue_default = 6;

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief with the turn scan, the smallest quad quality \f$ \eta \f$ of an accepted mesh: a turn whose mesh has a
 * quad below it is set aside for the next turn of the ranking (at most `surface_turn_scan_quality_tries` meshes;
 * the best of them by smallest quality is kept when none reaches it). Field-aligned decompositions give at least 2/3
 * (the valence-3 singularities' quads); the few-block decompositions of a field turned askew give twisted blocks (the
 * public torus at 7.5 degrees: 4 blocks, \f$ \eta_{min} \f$ 0.18 and folded quads).
 */
constexpr double surface_turn_scan_quality = 0.5;

/// \ingroup PkgCrossFieldQuadMeshingQuadMesh
/// \brief at most this many meshes of turns are made by the quality gate `surface_turn_scan_quality`
constexpr std::size_t surface_turn_scan_quality_tries = 3;

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief everything `quad_mesh_surface()` computed, stage by stage.
 */
template <class TriangleMesh>
struct Surface_quad_mesh_result
{
  typedef typename Quad_mesh_result<TriangleMesh>::Timings Timings; ///< `meshing`: charts and TFI; `smoothing`: Winslow (square and surface); `finishing`: the corner-angle sweeps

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
  Quality_summary summary_surface_winslow;                   ///< ... after Winslow on the surface (before the corner-angle finishing)
  std::vector<Irregular_vertex> irregular_vertices;          ///< interior vertices of valence not 4, boundary vertices of valence not ideal
  std::size_t irregular_interior_vertices = 0;
  std::size_t irregular_boundary_vertices = 0;
  std::size_t interior_singularities = 0;                    ///< singularities not on the boundary
  internal::Turn_scan_result turn_scan;                      ///< the turn scan (named parameter `turn_scan`; `applicable` false when off or not a closed feature-free surface); `chosen`: the turn meshed
  bool turn_scan_rescue = false;                             ///< the scan ran because the solved field's decomposition could not be meshed (`turn_scan_rescue`)
  std::size_t turn_scan_fallbacks = 0;                       ///< turns after the scan's choice tried because meshing it failed or gave a quad below `surface_turn_scan_quality`
  std::vector<std::string> turn_scan_errors;                 ///< why each turn meshed and given up was (its error, or its smallest quality)
  double turn_scan_time = 0.;                                ///< seconds of the scan (its traces and decompositions; the chosen turn's are the ones kept, so with `turn_scan` `timings.separatrices` and `timings.blocks` hold only the rebuilds of fallbacks)
  Timings timings;
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief meshes a triangulated surface with a conforming all-quad mesh following a Ginzburg–Landau cross field.
 *
 * The stages: `analyze_domain()` → `compute_cross_field()` → `detect_singularities()` → `trace_separatrices()` →
 * `build_block_decomposition()` (on a surface: the surface re-triangulated with the separatrices as edges) →
 * `compute_subdivision()` (3D curve lengths) → `mesh_surface_blocks()` (a mean-value chart per block, TFI and
 * Winslow in its square, mapped back, Winslow on the surface, then `finishing_sweeps` (default `surface_finishing_sweeps_default`) sweeps of corner-angle moves over the whole mesh) → `copy_to_quad_mesh()`. `np` is passed on to
 * every stage; `target_edge_length` defaults to the mean edge length of `tm`.
 *
 * On a closed surface without sharp or constrained edges the field's global orientation is free (the energy does not
 * change when every edge value is multiplied by \f$ e^{4i\alpha} \f$) and the decomposition depends strongly on it.
 * `turn_scan` (K, default `surface_turn_scan_default` = 0; 0 or 1: off) then tries the K turns \f$ k \cdot 90/K \f$
 * degrees of the solved field, ranked by `turn_scan_criterion` (`Turn_scan_criterion::BLOCKS`, the default: the
 * valid decomposition with the fewest blocks, ties to the smallest turn; `TRACE`: fewest limit cycles, then most
 * singularity-to-singularity separatrices), and meshes the chosen turn's decomposition (built once, in the scan).
 * If meshing it fails (no positive solution of the opposite-side equations, a chart that folds) or gives a quad of
 * quality below `surface_turn_scan_quality`, the next valid turns of the ranking are meshed in order (at most
 * `surface_turn_scan_quality_tries` meshes for the quality; the one of best smallest quality is kept when none
 * reaches it); the error of the chosen turn is thrown when none is meshed. Without it, `turn_scan_rescue` (K,
 * default `surface_turn_scan_rescue_default` = 6; 0 or 1: off) runs the same scan only when the solved field's
 * decomposition is invalid or cannot be meshed, and throws the solved field's error when no turn meshes. Elsewhere
 * `turn_scan` has no effect. The result is deterministic (a fixed grid of turns).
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
  // the turn scan (closed feature-free surfaces): with turn_scan > 1 always, else with turn_scan_rescue > 1 when the
  // solved field's decomposition is invalid or cannot be meshed; the chosen turn's pair is the scan's own
  const int turn_count = choose_parameter(get_parameter(np, internal_np::turn_scan), int(surface_turn_scan_default));
  const int rescue_count = choose_parameter(get_parameter(np, internal_np::turn_scan_rescue), int(surface_turn_scan_rescue_default));
  const Turn_scan_criterion turn_criterion =
    choose_parameter(get_parameter(np, internal_np::turn_scan_criterion), Turn_scan_criterion::BLOCKS);
  const bool free_orientation = (turn_count > 1 || rescue_count > 1) && internal::is_closed_feature_free(tm, np);
  std::vector<std::complex<double> > solved_field; // the field before the scan, for set_field_turn()
  if(free_orientation) for(auto e : edges(tm)) solved_field.push_back(get(cross, e));

  // the quad mesh of r.decomposition
  auto mesh_decomposition = [&]() {
    // feature and border curves get enough segments for the quad edges to follow them within 0.09 h (issue 6 asks
    // h/10 of every feature edge; the side nodes stay on the curves, no smoother moves them)
    r.subdivision = compute_subdivision(r.decomposition, h, surface_curve_minimum_segments(r.decomposition, h, 0.09 * h));
    r.blocks = mesh_surface_blocks(r.decomposition, r.subdivision, np);
  };
  auto trace_and_build = [&]() {
    r.separatrices = trace_separatrices(tm, cross, r.singularities, r.analysis.corners, np);
    r.timings.separatrices += clock.lap();
    r.decomposition = build_block_decomposition(tm, r.separatrices, r.singularities, r.analysis.corners, np);
    r.timings.blocks += clock.lap();
  };
  auto invalid_decomposition = [&]() {
    return std::runtime_error("quad_mesh_surface: invalid block decomposition: " + r.decomposition.message);
  };
  // scans K turns and meshes the chosen one, else the next of the ranking (skip_solved: not turn 0, which failed)
  auto scan_and_mesh = [&](std::size_t K_turns, bool skip_solved) {
    internal::Turn_scan_choice<TriangleMesh> choice;
    r.turn_scan = internal::scan_field_turns(tm, cross, K_turns, np, turn_criterion, &choice);
    r.turn_scan_time += clock.lap();
    if(choice.kept && choice.k == r.turn_scan.chosen)
    {
      r.separatrices = std::move(choice.separatrices);
      r.decomposition = std::move(choice.decomposition);
    }
    else trace_and_build(); // no valid turn: the scan left the solved field
    if(!r.decomposition.valid) throw invalid_decomposition();
    // the scan's choice, else the next valid turns of its ranking (rebuilt: only the chosen one's pair was kept),
    // until a mesh passes the quality gate; the best mesh so far is set aside in `best`
    const std::size_t K = r.turn_scan.turns, chosen = r.turn_scan.chosen;
    std::vector<std::size_t> tries(1, chosen);
    for(std::size_t k : r.turn_scan.ranking) if(k != chosen) tries.push_back(k);
    std::exception_ptr first_error;
    struct Meshed_turn
    {
      bool kept = false;
      std::size_t k = 0;
      double min_quality = 0.;
      Separatrix_set<TriangleMesh> separatrices;
      Block_decomposition<TriangleMesh> decomposition;
      Subdivision subdivision;
      Surface_block_meshing_result blocks;
    } best;
    std::size_t meshes = 0;
    for(std::size_t k : tries)
    {
      internal::Turn_scan_entry& en = r.turn_scan.entries[k];
      if(skip_solved && k == 0) continue; // the solved field's pair, which failed
      if(k != chosen)
      {
        if(en.built && !en.valid) continue;
        internal::set_field_turn(tm, cross, solved_field, k, K);
        trace_and_build();
        if(!en.built) { en.built = true; en.valid = r.decomposition.valid; en.blocks = r.decomposition.blocks.size(); ++r.turn_scan.full_builds; }
        if(!r.decomposition.valid) continue;
        ++r.turn_scan_fallbacks;
      }
      try { mesh_decomposition(); }
      catch(const std::exception& e)
      {
        r.turn_scan_errors.push_back("turn " + std::to_string(k) + ": " + e.what());
        if(!first_error) first_error = std::current_exception();
        continue;
      }
      ++meshes;
      const Quality_summary q = summarize_quality(r.blocks.quality);
      const bool good = q.invalid == 0 && q.min >= surface_turn_scan_quality;
      if(good || !best.kept || q.min > best.min_quality)
      {
        best.kept = true;
        best.k = k;
        best.min_quality = q.min;
        best.separatrices = std::move(r.separatrices);
        best.decomposition = std::move(r.decomposition);
        best.subdivision = std::move(r.subdivision);
        best.blocks = std::move(r.blocks);
      }
      if(!good)
        r.turn_scan_errors.push_back("turn " + std::to_string(k) + ": smallest quad quality " + std::to_string(q.min) +
                                     (q.invalid ? ", " + std::to_string(q.invalid) + " invalid quads" : std::string()));
      if(good || meshes >= surface_turn_scan_quality_tries) break;
    }
    if(!best.kept)
    {
      // leave the field as the scan chose it, and report the chosen turn's error
      internal::set_field_turn(tm, cross, solved_field, chosen, K);
      if(!first_error) throw std::runtime_error("quad_mesh_surface: no turn of the field other than the solved one has a valid decomposition");
      std::rethrow_exception(first_error);
    }
    r.separatrices = std::move(best.separatrices);
    r.decomposition = std::move(best.decomposition);
    r.subdivision = std::move(best.subdivision);
    r.blocks = std::move(best.blocks);
    internal::set_field_turn(tm, cross, solved_field, best.k, K); // the field of the pair kept (its tracing callbacks)
    const internal::Turn_scan_entry& en = r.turn_scan.entries[best.k];
    r.turn_scan.chosen = best.k;
    r.turn_scan.degrees = en.degrees;
    r.turn_scan.valid = true;
    r.turn_scan.blocks = en.blocks;
  };

  if(turn_count > 1 && free_orientation) scan_and_mesh(std::size_t(turn_count), false);
  else
  {
    if(turn_count > 1) r.turn_scan.turns = std::size_t(turn_count); // not applicable
    trace_and_build();
    std::exception_ptr error;
    if(!r.decomposition.valid) error = std::make_exception_ptr(invalid_decomposition());
    else
    {
      try { mesh_decomposition(); }
      catch(const std::exception&) { error = std::current_exception(); }
    }
    if(error)
    {
      if(!(rescue_count > 1 && free_orientation)) std::rethrow_exception(error);
      r.turn_scan_rescue = true;
      try { scan_and_mesh(std::size_t(rescue_count), true); }
      catch(const std::exception&) { std::rethrow_exception(error); } // no turn meshes: the solved field's error
    }
  }
  const double counts_and_blocks = clock.lap();
  r.timings.smoothing = r.blocks.time_smoothing;
  r.timings.finishing = r.blocks.time_finishing;
  r.timings.meshing = counts_and_blocks - r.blocks.time_smoothing - r.blocks.time_finishing; // counts, charts, TFI, mapping
  r.summary_tfi = summarize_quality(r.blocks.quality_tfi);
  r.summary_winslow = summarize_quality(r.blocks.quality_winslow_parameter);
  r.summary_surface_winslow = summarize_quality(r.blocks.quality_surface_winslow);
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
