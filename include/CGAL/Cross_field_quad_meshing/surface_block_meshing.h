// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_SURFACE_BLOCK_MESHING_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_SURFACE_BLOCK_MESHING_H

// Quad meshing of the blocks of a SURFACE decomposition: each block is parameterised onto the unit square
// (CGAL Surface_mesh_parameterization: square border by arc length, mean value coordinates inside), meshed
// there by TFI + Winslow, and mapped back to the surface through the chart's barycentric coordinates.

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/subdivision.h>
#include <CGAL/Cross_field_quad_meshing/block_meshing.h>
#include <CGAL/Cross_field_quad_meshing/winslow_smoothing.h>
#include <CGAL/Cross_field_quad_meshing/quality.h>
#include <CGAL/Cross_field_quad_meshing/internal/tfi.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Square_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief an all-quad mesh of a surface as plain arrays, with its block structure, as built by
 * `mesh_surface_blocks()`.
 *
 * The quads are oriented like the faces of the decomposition's triangulation. `fixed` marks the vertices on
 * the boundary of the mesh (on an edge used by one quad).
 */
struct Surface_quad_mesh
{
  static constexpr std::size_t npos = (std::numeric_limits<std::size_t>::max)();
  typedef Planar_quad_mesh::Block_grid Block_grid;

  std::vector<std::array<double, 3> > points;        ///< vertex positions
  std::vector<std::array<std::size_t, 4> > quads;    ///< vertex indices
  std::vector<int> quad_block;                        ///< block of each quad
  std::vector<char> fixed;                            ///< vertex on the boundary of the mesh
  std::vector<int> vertex_node;                       ///< node of the block graph at the vertex, or -1
  std::vector<std::size_t> node_vertex;               ///< vertex of each node, or `npos`
  std::vector<std::vector<std::size_t> > curve_vertices; ///< the \f$ n_c + 1 \f$ vertices of each curve, source to target
  std::vector<Block_grid> blocks;                     ///< one grid per block (same layout as `Planar_quad_mesh::Block_grid`)

  /// number of quads incident to each vertex
  std::vector<int> valences() const
  {
    std::vector<int> val(points.size(), 0);
    for(const auto& q : quads) for(std::size_t v : q) ++val[v];
    return val;
  }
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief how one block was parameterised by `mesh_surface_blocks()`.
 */
struct Block_chart_report
{
  std::size_t triangles = 0;        ///< triangles of the chart (after any refinement)
  std::size_t vertices = 0;         ///< vertices of the chart
  std::size_t mvc_bad_triangles = 0;///< triangles of the first mean-value map that are flipped or flat (0 when it is one-to-one)
  std::size_t chords_split = 0;     ///< interior edges joining two border vertices that were split (only when the first map failed)
  std::size_t folded_quads = 0;     ///< quads of the final mesh with a corner turned against the quad's normal (\f$ \eta = 0 \f$, `quad_quality_3()`)
  std::string method;               ///< "mean_value", "mean_value_refined" or "barycentric" (Tutte): the map that was used
  int orientation = 1;              ///< +1 if the block's corners are counterclockwise on the triangulation's faces, -1 if clockwise
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief the default number of corner-angle finishing sweeps of `mesh_surface_blocks()` (named parameter
 * `finishing_sweeps`). On the bench surfaces \f$ \eta_{mean} \f$ rises from 0.91-0.95 to 0.957-0.965 after 10
 * sweeps, 0.961-0.970 after 20 and 0.961-0.972 after 30, the time growing about linearly.
 */
constexpr int surface_finishing_sweeps_default = 20;

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief what `mesh_surface_blocks()` computed.
 */
struct Surface_block_meshing_result
{
  Surface_quad_mesh mesh;                       ///< the final mesh
  std::vector<Block_chart_report> charts;       ///< one per block
  std::vector<double> quality_tfi;              ///< \f$ \eta \f$ (3D, `quad_quality_3()`) of each quad of the TFI mesh mapped to the surface
  std::vector<double> quality_winslow_parameter;///< ... after Winslow in the parameter squares, mapped to the surface
  std::vector<double> quality_surface_winslow;  ///< ... after Winslow on the surface, block by block (block sides fixed)
  std::vector<double> quality;                  ///< ... of the final mesh (after the corner-angle finishing)
  std::size_t finishing_moves = 0;              ///< vertex moves accepted by the corner-angle finishing
  std::size_t winslow_iterations = 0;           ///< Picard iterations in the parameter squares, summed over the blocks
  std::size_t surface_winslow_iterations = 0;   ///< Picard iterations on the surface, summed over the blocks
  std::size_t blocks_refined = 0;               ///< blocks whose first map failed and that were refined
  std::size_t blocks_barycentric = 0;           ///< blocks that needed the Tutte (uniform barycentric) fallback
  double time_parameterization = 0., time_meshing = 0., time_smoothing = 0., time_mapping = 0.; ///< seconds
  double time_finishing = 0.;                   ///< seconds of the corner-angle finishing
};

namespace internal {
namespace surface_blocks {

// The Newell normal of a quad in space (the sum of the cross products of its edges: robust for warped quads).
inline std::array<double, 3> newell_normal(const std::array<std::array<double, 3>, 4>& p)
{
  std::array<double, 3> n{{0., 0., 0.}};
  for(int i = 0; i < 4; ++i)
  {
    const auto& a = p[std::size_t(i)];
    const auto& b = p[std::size_t((i + 1) % 4)];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

// The one validity test and angle measure of every surface quad check (quad_quality_3(), the finishing's local
// measure, the folding tests of the smoothers): the deviations |pi/2 - alpha_i| of the 3D corner angles, `worst`
// the largest and `sum_sq` the sum of their squares. False when a corner is reflex or flipped (its edges' cross
// product against `n`, the quad's Newell normal) or degenerate (scaled Jacobian not above 1e-12): eta = 0.
inline bool corner_deviations_3(const std::array<std::array<double, 3>, 4>& p, const std::array<double, 3>& n,
                                double& worst, double& sum_sq)
{
  worst = 0.; sum_sq = 0.;
  for(int i = 0; i < 4; ++i)
  {
    const auto& c = p[std::size_t(i)];
    const auto& nx = p[std::size_t((i + 1) % 4)];
    const auto& pv = p[std::size_t((i + 3) % 4)];
    const double e1[3] = {nx[0] - c[0], nx[1] - c[1], nx[2] - c[2]};
    const double e2[3] = {pv[0] - c[0], pv[1] - c[1], pv[2] - c[2]};
    const double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double cn = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    const double ll = std::sqrt((e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]) * (e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]));
    if(!(ll > 0.) || !(cr[0] * n[0] + cr[1] * n[1] + cr[2] * n[2] > 0.) || !(cn / ll > 1e-12)) return false;
    // pi/2 - atan2(cn, dot) = atan(dot / cn) for cn > 0 (half the cost of atan2)
    const double d = std::atan((e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / cn);
    worst = (std::max)(worst, std::abs(d));
    sum_sq += d * d;
  }
  return true;
}

} // namespace surface_blocks
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief the corner-angle quality \f$ \eta \f$ (paper eq. 19) of a quadrilateral in space, as `quadcheck.py`
 * measures it.
 *
 * The reference normal is the Newell normal of the quad. The angle at a corner is the 3D angle between its two
 * edges; when their cross product points against the reference normal (a reflex or flipped corner) it is
 * taken as \f$ 2\pi - \alpha \f$. \f$ \eta = \max(1 - \frac{2}{\pi}\max_i |\frac{\pi}{2} - \alpha_i|, 0) \f$, and
 * a corner whose scaled Jacobian is not above 1e-12 gives 0 as in the planar `quad_quality()`.
 */
inline double quad_quality_3(const std::array<std::array<double, 3>, 4>& p)
{
  double worst, sum_sq;
  if(!internal::surface_blocks::corner_deviations_3(p, internal::surface_blocks::newell_normal(p), worst, sum_sq)) return 0.;
  return (std::max)(1. - worst / (0.5 * CGAL_PI), 0.);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief \f$ \eta \f$ (`quad_quality_3()`) of every quad of `m`.
 */
inline std::vector<double> quad_qualities_3(const Surface_quad_mesh& m)
{
  std::vector<double> eta;
  eta.reserve(m.quads.size());
  for(const auto& q : m.quads)
    eta.push_back(quad_quality_3({{m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]}}));
  return eta;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief counts the folded quads of `m` per block and throws if there is any.
 *
 * A quad is folded when its \f$ \eta \f$ in `eta` (`quad_qualities_3(m)`) is not above 0: a corner turned against
 * the quad's Newell normal, or a degenerate corner. Each one adds 1 to `charts[b].folded_quads` of its block `b`
 * (`m.quad_block`); `charts` has one report per block.
 * \throws Invalid_input if a quad is folded, naming each block that has any and its count ("block 3: 2, block 7: 1")
 */
inline void check_no_folded_quads(const Surface_quad_mesh& m, const std::vector<double>& eta, std::vector<Block_chart_report>& charts)
{
  std::string folded;
  for(std::size_t q = 0; q < m.quads.size(); ++q)
    if(!(eta[q] > 0.)) ++charts[std::size_t(m.quad_block[q])].folded_quads;
  for(std::size_t b = 0; b < charts.size(); ++b)
    if(charts[b].folded_quads > 0)
      folded += (folded.empty() ? "" : ", ") + std::string("block ") + std::to_string(b) + ": " + std::to_string(charts[b].folded_quads);
  if(!folded.empty())
    throw Invalid_input("surface block meshing: folded quads (a corner turned against the quad's normal) in " + folded);
}

namespace internal {
namespace surface_blocks {

typedef std::array<double, 2> P2;
typedef std::array<double, 3> P3;

template <class Point>
P3 to_p3(const Point& p) { return P3{{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}}; }

inline double dist3(const P3& a, const P3& b) { return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])); }

inline double signed_area(const P2& a, const P2& b, const P2& c)
{
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

// a resampled curve point: on segment `seg` of the polyline, at fraction `a` from its start
struct Curve_sample { std::size_t seg = 0; double a = 0.; };

// n + 1 points at equal 3D arc-length steps along the polyline (ends exact)
inline std::vector<Curve_sample> resample_3(const std::vector<P3>& poly, int n)
{
  std::vector<Curve_sample> out;
  const std::size_t m = poly.size();
  std::vector<double> s(m, 0.);
  for(std::size_t k = 1; k < m; ++k) s[k] = s[k - 1] + dist3(poly[k], poly[k - 1]);
  const double L = s.back();
  out.push_back(Curve_sample{0, 0.});
  std::size_t seg = 0;
  for(int i = 1; i < n; ++i)
  {
    const double t = L * double(i) / double(n);
    while(seg + 2 < m && s[seg + 1] < t) ++seg;
    const double l = s[seg + 1] - s[seg];
    out.push_back(Curve_sample{seg, l > 0. ? (std::min)(1., (std::max)(0., (t - s[seg]) / l)) : 0.});
  }
  out.push_back(Curve_sample{m - 2, 1.});
  return out;
}

// The triangulation of a decomposition, with its vertices found by position and its curve edges marked.
template <class Mesh>
struct Indexed_triangulation
{
  typedef typename boost::graph_traits<Mesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
  const Mesh& tm;
  std::map<P3, vertex_descriptor> by_position;
  std::vector<char> curve_edge;                                  // by edge index
  std::vector<std::vector<halfedge_descriptor> > curve_halfedges; // per curve, segment k: p_k -> p_{k+1}

  explicit Indexed_triangulation(const Mesh& m) : tm(m) {}
};

template <class BD>
void index_triangulation(const BD& bd, Indexed_triangulation<typename BD::Mesh>& it)
{
  typedef typename BD::Mesh Mesh;
  const Mesh& tm = bd.triangulation;
  for(auto v : vertices(tm)) it.by_position.emplace(to_p3(tm.point(v)), v);
  it.curve_edge.assign(num_edges(tm), 0);
  it.curve_halfedges.assign(bd.curves.size(), {});
  auto find = [&](const P3& p, std::size_t c) {
    auto f = it.by_position.find(p);
    if(f != it.by_position.end()) return f->second;
    // not bit-identical: the nearest vertex, if it is very close
    double best = std::numeric_limits<double>::infinity();
    typename Mesh::Vertex_index bv;
    for(const auto& e : it.by_position)
    {
      const double d = dist3(e.first, p);
      if(d < best) { best = d; bv = e.second; }
    }
    double diag = 0.;
    if(!it.by_position.empty()) diag = dist3(it.by_position.begin()->first, it.by_position.rbegin()->first);
    if(!(best <= 1e-9 * (std::max)(diag, 1.)))
      throw std::runtime_error("surface block meshing: a point of curve " + std::to_string(c) + " is not a vertex of the triangulation");
    return bv;
  };
  for(std::size_t c = 0; c < bd.curves.size(); ++c)
  {
    const auto& P = bd.curves[c].points;
    if(P.size() < 2) throw std::runtime_error("surface block meshing: curve " + std::to_string(c) + " has fewer than 2 points");
    std::vector<typename Mesh::Vertex_index> vs;
    if(bd.curves[c].vertices.size() == P.size()) // the decomposition says which vertices they are
      for(std::size_t i : bd.curves[c].vertices) vs.push_back(typename Mesh::Vertex_index(typename Mesh::size_type(i)));
    else
      for(const auto& p : P) vs.push_back(find(to_p3(p), c));
    for(std::size_t k = 0; k + 1 < vs.size(); ++k)
    {
      const auto hp = halfedge(vs[k], vs[k + 1], tm);
      if(!hp.second)
        throw std::runtime_error("surface block meshing: segment " + std::to_string(k) + " of curve " + std::to_string(c) +
                                 " is not an edge of the triangulation");
      it.curve_halfedges[c].push_back(hp.first);
      it.curve_edge[edge(hp.first, tm).idx()] = 1;
    }
  }
}

// union-find
struct Dsu
{
  std::vector<std::size_t> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), std::size_t(0)); }
  std::size_t find(std::size_t a) { while(p[a] != a) a = p[a] = p[p[a]]; return a; }
  void unite(std::size_t a, std::size_t b) { a = find(a); b = find(b); if(a != b) p[(std::max)(a, b)] = (std::min)(a, b); }
};

// The chart of one block: its faces copied into a small mesh, cut open along the curves (a vertex gets one
// copy per fan of block faces between curve edges, so a block that touches itself, e.g. a cylinder cut
// once, becomes a disk), and the uv of every chart vertex.
template <class Point_3>
struct Chart
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename CGAL::Kernel_traits<Point_3>::Kernel K;
  typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
  typedef CGAL::AABB_traits<K, Primitive> Traits;
  typedef CGAL::AABB_tree<Traits> Tree;

  Mesh sub;
  std::unordered_map<std::size_t, std::size_t> local_face;   // triangulation face idx -> local face number
  std::vector<std::array<V, 3> > wedge_vertex;               // per local face, chart vertex at each of its 3 corners (halfedge order from halfedge(f))
  std::vector<std::array<std::size_t, 3> > face_corner_vertex;// the triangulation vertex idx at each corner
  std::vector<P2> uv;                                        // by chart vertex idx
  Mesh flat;                                                 // the chart drawn in the plane z = 0 (uv), for point location
  std::unique_ptr<Tree> tree;                                // of `flat`
  std::unique_ptr<Tree> tree3;                               // of `sub`, for closest points on the block's surface

  V wedge(std::size_t tface, std::size_t tvertex) const
  {
    const auto f = local_face.find(tface);
    if(f == local_face.end()) return V();
    for(int k = 0; k < 3; ++k) if(face_corner_vertex[f->second][k] == tvertex) return wedge_vertex[f->second][k];
    return V();
  }
};

template <class BD>
void build_chart(const BD& bd, const Indexed_triangulation<typename BD::Mesh>& it, std::size_t b,
                 const std::vector<typename BD::Mesh::Face_index>& F, Chart<typename BD::Point_3>& ch)
{
  typedef typename BD::Mesh Mesh;
  const Mesh& tm = bd.triangulation;
  if(F.empty()) throw std::runtime_error("surface block meshing: block " + std::to_string(b) + " has no triangle");
  for(std::size_t i = 0; i < F.size(); ++i) ch.local_face[F[i].idx()] = i;
  ch.face_corner_vertex.resize(F.size());
  Dsu dsu(3 * F.size());
  auto corner_slot = [&](std::size_t lf, std::size_t tv) {
    for(int k = 0; k < 3; ++k) if(ch.face_corner_vertex[lf][k] == tv) return 3 * lf + std::size_t(k);
    return std::size_t(-1);
  };
  for(std::size_t i = 0; i < F.size(); ++i)
  {
    int k = 0;
    for(auto h : halfedges_around_face(halfedge(F[i], tm), tm))
    {
      if(k == 3) throw std::runtime_error("surface block meshing: the triangulation has a face that is not a triangle");
      ch.face_corner_vertex[i][std::size_t(k++)] = target(h, tm).idx();
    }
  }
  for(std::size_t i = 0; i < F.size(); ++i)
    for(auto h : halfedges_around_face(halfedge(F[i], tm), tm))
    {
      const auto o = opposite(h, tm);
      if(is_border(o, tm) || it.curve_edge[edge(h, tm).idx()]) continue;
      const auto g = ch.local_face.find(face(o, tm).idx());
      if(g == ch.local_face.end()) continue; // another block, across an edge that is no curve: caught by the disk test
      for(std::size_t tv : {source(h, tm).idx(), target(h, tm).idx()})
        dsu.unite(corner_slot(i, tv), corner_slot(g->second, tv));
    }
  std::map<std::size_t, typename Chart<typename BD::Point_3>::V> made;
  ch.wedge_vertex.resize(F.size());
  for(std::size_t i = 0; i < F.size(); ++i)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t r = dsu.find(3 * i + std::size_t(k));
      auto m = made.find(r);
      if(m == made.end())
        m = made.emplace(r, ch.sub.add_vertex(tm.point(typename Mesh::Vertex_index(typename Mesh::size_type(ch.face_corner_vertex[i][k]))))).first;
      ch.wedge_vertex[i][std::size_t(k)] = m->second;
    }
  for(std::size_t i = 0; i < F.size(); ++i)
    if(ch.sub.add_face(ch.wedge_vertex[i][0], ch.wedge_vertex[i][1], ch.wedge_vertex[i][2]) == Mesh::null_face())
      throw std::runtime_error("surface block meshing: block " + std::to_string(b) + " is not a manifold patch");
  // a disk: Euler characteristic 1 and a single border cycle
  std::size_t cycles = 0;
  std::vector<char> seen(num_halfedges(ch.sub), 0);
  for(auto h : halfedges(ch.sub))
    if(is_border(h, ch.sub) && !seen[h.idx()])
    {
      ++cycles;
      for(auto g : halfedges_around_face(h, ch.sub)) seen[g.idx()] = 1;
    }
  const long chi = long(num_vertices(ch.sub)) - long(num_edges(ch.sub)) + long(num_faces(ch.sub));
  if(chi != 1 || cycles != 1)
    throw Invalid_input("surface block meshing: block " + std::to_string(b) + " is not a topological disk (" +
                        std::to_string(cycles) + " border cycles, Euler characteristic " + std::to_string(chi) + ")");
}

// splits every interior edge of the chart whose two ends are on the border (such a chord makes the triangles
// between it and the border flat in any map with a convex border); returns how many were split
template <class Mesh>
std::size_t split_chords(Mesh& m)
{
  std::size_t count = 0;
  for(bool again = true; again;)
  {
    again = false;
    std::vector<typename Mesh::Edge_index> chords;
    for(auto e : edges(m))
    {
      const auto h = halfedge(e, m);
      if(is_border_edge(h, m)) continue;
      if(is_border(source(h, m), m) && is_border(target(h, m), m)) chords.push_back(e);
    }
    for(auto e : chords)
    {
      const auto h = halfedge(e, m);
      const auto p = m.point(source(h, m)), q = m.point(target(h, m));
      const auto hn = CGAL::Euler::split_edge(h, m); // target(hn) is the new vertex
      const auto v = target(hn, m);
      m.point(v) = CGAL::midpoint(p, q);
      std::vector<typename Mesh::Halfedge_index> in_quads;
      for(auto g : halfedges_around_target(v, m))
        if(!is_border(g, m) && next(next(next(next(g, m), m), m), m) == g) in_quads.push_back(g);
      for(auto g : in_quads) CGAL::Euler::split_face(g, next(next(g, m), m), m);
      ++count;
      again = true;
    }
  }
  return count;
}

// parameterises the chart onto the unit square with the 4 given corner vertices (corner k -> square corner k:
// (0,0), (1,0), (1,1), (0,1)); returns the number of flipped or flat triangles (relative to `orientation`,
// found from the total signed area), or size_t(-1) if SMP failed
template <class Point_3>
std::size_t parameterize_chart(Chart<Point_3>& ch, const std::array<typename Chart<Point_3>::V, 4>& corners,
                               bool barycentric, int& orientation)
{
  namespace SMP = CGAL::Surface_mesh_parameterization;
  typedef typename Chart<Point_3>::Mesh Mesh;
  typedef typename Chart<Point_3>::K K;
  typedef typename K::Point_2 Point_2;
  typedef CGAL::Eigen_solver_traits<Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType> > Solver;
  typedef SMP::Square_border_arc_length_parameterizer_3<Mesh> Border;
  Mesh& m = ch.sub;
  // the border halfedge leaving corner 0 (SMP sends the first corner met walking from it to (0,0))
  typename Mesh::Halfedge_index bhd;
  for(auto h : halfedges_around_source(corners[0], m)) if(is_border(h, m)) bhd = h;
  if(bhd == Mesh::null_halfedge()) return std::size_t(-1);
  auto uvmap = m.template add_property_map<typename Mesh::Vertex_index, Point_2>("v:cfqm_uv").first;
  const Border border(corners[0], corners[1], corners[2], corners[3]);
  SMP::Error_code err;
  if(barycentric)
    err = SMP::parameterize(m, SMP::Barycentric_mapping_parameterizer_3<Mesh, Border, Solver>(border), bhd, uvmap);
  else
    err = SMP::parameterize(m, SMP::Mean_value_coordinates_parameterizer_3<Mesh, Border, Solver>(border), bhd, uvmap);
  if(err != SMP::OK) { m.remove_property_map(uvmap); return std::size_t(-1); }
  ch.uv.assign(num_vertices(m), P2{{0., 0.}});
  for(auto v : vertices(m)) ch.uv[v.idx()] = P2{{CGAL::to_double(uvmap[v].x()), CGAL::to_double(uvmap[v].y())}};
  m.remove_property_map(uvmap);
  // SMP walks the border with next(), i.e. clockwise around the patch: if corner 1 came out at (0,1), the map
  // is the mirror of the one wanted, swap u and v
  auto near = [](const P2& p, double x, double y) { return std::abs(p[0] - x) < 1e-9 && std::abs(p[1] - y) < 1e-9; };
  if(near(ch.uv[corners[1].idx()], 0., 1.)) for(auto& p : ch.uv) std::swap(p[0], p[1]);
  const double sq[4][2] = {{0., 0.}, {1., 0.}, {1., 1.}, {0., 1.}};
  for(int k = 0; k < 4; ++k)
    if(!near(ch.uv[corners[std::size_t(k)].idx()], sq[k][0], sq[k][1])) return std::size_t(-1);
  double total = 0.;
  std::vector<double> area;
  for(auto f : faces(m))
  {
    std::array<std::size_t, 3> t;
    int k = 0;
    for(auto v : vertices_around_face(halfedge(f, m), m)) t[std::size_t(k++)] = v.idx();
    area.push_back(signed_area(ch.uv[t[0]], ch.uv[t[1]], ch.uv[t[2]]));
    total += area.back();
  }
  orientation = total < 0. ? -1 : 1;
  std::size_t bad = 0;
  for(double a : area) if(!(a * orientation > 0.)) ++bad;
  return bad;
}

// the chart drawn in the uv plane and its AABB tree, for locating parameter points
template <class Point_3>
void build_locator(Chart<Point_3>& ch)
{
  ch.flat = ch.sub;
  for(auto v : vertices(ch.flat)) ch.flat.point(v) = Point_3(ch.uv[v.idx()][0], ch.uv[v.idx()][1], 0.);
  ch.tree.reset(new typename Chart<Point_3>::Tree(faces(ch.flat).first, faces(ch.flat).second, ch.flat));
  ch.tree->accelerate_distance_queries();
  ch.tree3.reset(new typename Chart<Point_3>::Tree(faces(ch.sub).first, faces(ch.sub).second, ch.sub));
  ch.tree3->accelerate_distance_queries();
}

inline std::array<P3, 4> quad_corners(const std::vector<P3>& x, const std::array<std::size_t, 4>& q)
{
  return {{x[q[0]], x[q[1]], x[q[2]], x[q[3]]}};
}

inline P3 newell_normal(const std::vector<P3>& x, const std::array<std::size_t, 4>& q) { return newell_normal(quad_corners(x, q)); }

// The corner deviations of quad q in space (corner_deviations_3()); false also when its normal turned against `ref`
// (a quad flipped as a whole keeps positive corners around its own normal).
inline bool quad_deviations_3(const std::vector<P3>& x, const std::array<std::size_t, 4>& q, const P3& ref,
                              double& worst, double& sum_sq)
{
  const std::array<P3, 4> p = quad_corners(x, q);
  const P3 n = newell_normal(p);
  if(!(n[0] * ref[0] + n[1] * ref[1] + n[2] * ref[2] > 0.)) return false;
  return corner_deviations_3(p, n, worst, sum_sq);
}

inline bool quad_is_valid_3(const std::vector<P3>& x, const std::array<std::size_t, 4>& q, const P3& ref)
{
  double worst, sum_sq;
  return quad_deviations_3(x, q, ref, worst, sum_sq);
}

// quads that are not valid on the surface: a corner with eta = 0 (quad_quality_3), or a normal that turned
// against the reference normal `ref` (a quad flipped as a whole keeps positive corners around its own normal)
inline std::size_t count_invalid_3(const std::vector<P3>& x, const std::vector<std::array<std::size_t, 4> >& quads,
                                   const std::vector<P3>& ref)
{
  std::size_t bad = 0;
  for(std::size_t i = 0; i < quads.size(); ++i)
  {
    if(!quad_is_valid_3(x, quads[i], ref[i])) ++bad;
  }
  return bad;
}

// Winslow smoothing of one block grid ON the surface (paper eq. 20-22 with the metric terms G computed from the
// 3D positions). A global solve would flatten the grid towards the chord surface of the block, so the
// iterations are local: Gauss-Seidel sweeps in which each free vertex goes to the solution of its own row,
// \f$ x_v = \sum_m c_m x_m / \sum_m c_m \f$ with the metric of its current neighbours, projected back onto the
// block's triangles (closest point). A move that would make an incident quad invalid (a corner with eta = 0, or
// its normal turned against the one before smoothing) is halved, down to 1/16, then skipped. The sweeps stop
// when no vertex moved by more than `tol` times the mean edge length. Returns the number of sweeps.
template <class Point_3>
int surface_winslow(const Chart<Point_3>& ch, std::vector<P3>& x, const std::vector<std::array<std::size_t, 4> >& quads,
                    const std::vector<char>& fixed, int max_sweeps, double tol)
{
  namespace W = internal::winslow;
  const std::size_t nv = x.size();
  const std::vector<std::vector<std::size_t> > R = W::rings(nv, quads);
  std::vector<std::vector<W::Stencil_entry> > S(nv);
  std::vector<std::size_t> free_list;
  std::vector<std::vector<std::size_t> > incident(nv);
  for(std::size_t q = 0; q < quads.size(); ++q) for(std::size_t v : quads[q]) incident[v].push_back(q);
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(fixed[v] || R[v].size() < 6) continue;
    S[v] = W::stencil(R[v]);
    free_list.push_back(v);
  }
  if(free_list.empty() || max_sweeps <= 0) return 0;
  double h = 0.;
  for(const auto& q : quads) for(int k = 0; k < 4; ++k) h += dist3(x[q[std::size_t(k)]], x[q[std::size_t((k + 1) % 4)]]);
  h /= double(4 * quads.size());
  std::vector<P3> ref;
  for(const auto& q : quads) ref.push_back(newell_normal(x, q));
  auto valid_around = [&](std::size_t v) {
    for(std::size_t q : incident[v])
      if(!quad_is_valid_3(x, quads[q], ref[q])) return false;
    return true;
  };
  int sweep = 0;
  while(sweep < max_sweeps)
  {
    ++sweep;
    double move = 0.;
    for(std::size_t v : free_list)
    {
      double dxi[3] = {0., 0., 0.}, deta[3] = {0., 0., 0.};
      for(const auto& e : S[v])
        for(int c = 0; c < 3; ++c)
        {
          dxi[c] += e.xi * (x[e.vertex][std::size_t(c)] - x[v][std::size_t(c)]);
          deta[c] += e.eta * (x[e.vertex][std::size_t(c)] - x[v][std::size_t(c)]);
        }
      const double g11 = dxi[0] * dxi[0] + dxi[1] * dxi[1] + dxi[2] * dxi[2];
      const double g12 = dxi[0] * deta[0] + dxi[1] * deta[1] + dxi[2] * deta[2];
      const double g22 = deta[0] * deta[0] + deta[1] * deta[1] + deta[2] * deta[2];
      double sum = 0., target[3] = {0., 0., 0.};
      for(const auto& e : S[v])
      {
        const double c = g22 * e.xixi - 2. * g12 * e.xieta + g11 * e.etaeta;
        sum += c;
        for(int d = 0; d < 3; ++d) target[d] += c * x[e.vertex][std::size_t(d)];
      }
      if(!(sum > 1e-14 * (g11 + g22))) continue;
      const P3 old = x[v];
      for(double alpha = 1.; alpha >= 1. / 16.; alpha *= 0.5)
      {
        const Point_3 p(old[0] + alpha * (target[0] / sum - old[0]), old[1] + alpha * (target[1] / sum - old[1]),
                        old[2] + alpha * (target[2] / sum - old[2]));
        x[v] = to_p3(ch.tree3->closest_point(p));
        if(valid_around(v)) break;
        x[v] = old;
      }
      move = (std::max)(move, dist3(x[v], old));
    }
    if(move <= tol * h) break;
  }
  return sweep;
}

// The local measure of optimize_surface_corner_angles(), as in the planar optimize_corner_angles(): the smallest
// eta of the quads `set` and the sum over them of (largest deviation)^2 + 0.025 (sum of the squared deviations);
// smallest eta -1 when one of them is not valid.
inline std::pair<double, double> local_quality_3(const std::vector<P3>& x, const std::vector<std::array<std::size_t, 4> >& quads,
                                                 const std::vector<P3>& ref, const std::vector<std::size_t>& set)
{
  double mn = 1., dev = 0.;
  for(std::size_t q : set)
  {
    double worst, sum_sq;
    if(!quad_deviations_3(x, quads[q], ref[q], worst, sum_sq)) return std::make_pair(-1., 0.);
    dev += worst * worst + 0.025 * sum_sq;
    mn = (std::min)(mn, (std::max)(0., 1. - worst / (0.5 * CGAL_PI)));
  }
  return std::make_pair(mn, dev);
}

// The unit normal of the surface mesh at a vertex for the finishing moves: the normalised sum of the Newell normals
// of its quads `inc`. False when it is degenerate.
inline bool mean_quad_normal(const std::vector<P3>& x, const std::vector<std::array<std::size_t, 4> >& quads,
                             const std::vector<std::size_t>& inc, P3& n)
{
  n = {{0., 0., 0.}};
  for(std::size_t q : inc) { const P3 a = newell_normal(x, quads[q]); for(int d = 0; d < 3; ++d) n[d] += a[d]; }
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if(!(nn > 0.)) return false;
  for(int d = 0; d < 3; ++d) n[d] /= nn;
  return true;
}

// The tangent plane at a vertex of unit normal `n`: `t1` the direction of `seed` projected into it, `t2` = n x t1.
// False when the projection is degenerate.
inline bool tangent_frame(const P3& n, const P3& seed, P3& t1, P3& t2)
{
  t1 = seed;
  const double tn = t1[0] * n[0] + t1[1] * n[1] + t1[2] * n[2];
  for(int d = 0; d < 3; ++d) t1[d] -= tn * n[d];
  const double l1 = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  if(!(l1 > 0.)) return false;
  for(int d = 0; d < 3; ++d) t1[d] /= l1;
  t2 = {{n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]}};
  return true;
}

// f of a term of the planar corner-angle energy (internal::angle_smoothing::Term: the cosine of a corner, or the
// ratio (la - lb) / (la + lb) of two edges at a vertex, with the dead zone `slack`), measured in space, and its
// gradient `g` with respect to the position of vertex `v` (zero if the term does not involve v)
inline double term_value_3(const std::vector<P3>& x, const internal::angle_smoothing::Term& t, std::size_t v, double g[3])
{
  const P3 &a = x[t.v[0]], &n = x[t.v[1]], &b = x[t.v[2]];
  const double u[3] = {n[0] - a[0], n[1] - a[1], n[2] - a[2]}, w[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  double f, g1[3], g2[3]; // f, and its gradients with respect to x_1 (n) and x_2 (b)
  if(t.kind == internal::angle_smoothing::LENGTH_RATIO)
  {
    const double la = std::sqrt(uu), lb = std::sqrt(ww), S = la + lb;
    f = (la - lb) / S;
    const double da = 2. * lb / (S * S * la), db = -2. * la / (S * S * lb);
    for(int d = 0; d < 3; ++d) { g1[d] = da * u[d]; g2[d] = db * w[d]; }
  }
  else
  {
    const double il = 1. / std::sqrt(uu * ww);
    f = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) * il;
    for(int d = 0; d < 3; ++d) { g1[d] = w[d] * il - f * u[d] / uu; g2[d] = u[d] * il - f * w[d] / ww; }
  }
  if(t.slack > 0.)
  {
    if(std::abs(f) <= t.slack) { f = 0.; for(int d = 0; d < 3; ++d) g1[d] = g2[d] = 0.; }
    else f -= f > 0. ? t.slack : -t.slack;
  }
  for(int d = 0; d < 3; ++d)
    g[d] = (v == t.v[0] ? -g1[d] - g2[d] : 0.) + (v == t.v[1] ? g1[d] : 0.) + (v == t.v[2] ? g2[d] : 0.);
  return f;
}

// The energy of the planar smooth_corner_angles() (cos^2 + 10 cos^4 of every corner, with the dead zone at the
// quads of irregular vertices, and 0.1 times the squared length ratios of opposite edges at valence-4 vertices),
// lowered on the surface by nonlinear Gauss-Seidel: each free vertex in turn takes a Gauss-Newton step of the terms
// that involve it, in its tangent plane (2 unknowns: the 2 x 2 normal equations), halved until the point put back
// on the surface lowers those terms, keeps its quads valid (no fold, no flip against `ref`) and keeps their
// smallest eta at or above `eta_floor`. Sweeps in index order, only the vertices next to a move visited again, until
// a sweep moves nothing or after `sweeps` sweeps. Returns the number of moves.
template <class Project>
std::size_t surface_corner_energy_sweeps(std::vector<P3>& x, const std::vector<std::array<std::size_t, 4> >& quads,
                                         const std::vector<char>& border, const std::vector<char>& held,
                                         const std::vector<P3>& ref, double eta_floor, int sweeps, const Project& onto_surface)
{
  namespace AS = internal::angle_smoothing;
  const std::size_t nv = x.size();
  std::vector<AS::Term> terms;
  std::vector<int> valence(nv, 0);
  for(const auto& q : quads) for(std::size_t v : q) ++valence[v];
  for(const auto& q : quads)
  { // as in the planar smoother: a quad at an interior vertex of valence k != 4 is capped at eta 1 - |4/k - 1|
    double slack = 0.;
    for(std::size_t v : q)
      if(!border[v] && valence[v] != 4 && valence[v] > 0)
        slack = (std::max)(slack, 0.5 * std::abs(std::cos(2. * CGAL_PI / double(valence[v]))));
    for(int k = 0; k < 4; ++k)
    {
      AS::Term t{{{q[std::size_t(k)], q[std::size_t((k + 1) % 4)], q[std::size_t((k + 3) % 4)]}}, AS::CORNER, 10.};
      t.slack = slack;
      terms.push_back(t);
    }
  }
  const std::vector<AS::Term> ratios = AS::ratio_terms(nv, quads, border, 0.1, 3.);
  terms.insert(terms.end(), ratios.begin(), ratios.end());
  std::vector<std::vector<std::size_t> > term_at(nv), inc(nv);
  for(std::size_t i = 0; i < terms.size(); ++i)
    for(int k = 0; k < 3; ++k)
    {
      auto& l = term_at[terms[i].v[std::size_t(k)]];
      if(l.empty() || l.back() != i) l.push_back(i);
    }
  for(std::size_t q = 0; q < quads.size(); ++q) for(std::size_t v : quads[q]) inc[v].push_back(q);
  // the terms at v: their energy, and with `grad` the gradient and the Gauss-Newton matrix H
  auto energy_at = [&](std::size_t v, double grad[3] = nullptr, double H[3][3] = nullptr) {
    double E = 0.;
    if(grad) for(int a = 0; a < 3; ++a) { grad[a] = 0.; for(int b = 0; b < 3; ++b) H[a][b] = 0.; }
    for(std::size_t i : term_at[v])
    {
      double g[3], gfac, hfac;
      const double f = term_value_3(x, terms[i], v, g);
      E += AS::term_energy(terms[i], f, gfac, hfac);
      if(grad) for(int a = 0; a < 3; ++a)
      {
        grad[a] += 2. * gfac * g[a];
        for(int b = 0; b < 3; ++b) H[a][b] += 2. * hfac * g[a] * g[b];
      }
    }
    return E;
  };
  std::vector<char> dirty(nv, 1);
  std::size_t moves = 0;
  for(int sw = 0; sw < sweeps; ++sw)
  {
    std::size_t moved = 0;
    for(std::size_t v = 0; v < nv; ++v)
    {
      if(held[v] || inc[v].empty() || !dirty[v]) continue;
      dirty[v] = 0;
      double grad[3], H[3][3];
      const double E0 = energy_at(v, grad, H);
      if(!(E0 > 0.)) continue;
      // the tangent plane, seeded by a coordinate axis not too close to the normal (the derivatives are in 3D)
      P3 n, t1, t2, axis = {{0., 0., 0.}};
      if(!mean_quad_normal(x, quads, inc[v], n)) continue;
      axis[std::abs(n[0]) < 0.6 ? 0 : (std::abs(n[1]) < 0.6 ? 1 : 2)] = 1.;
      if(!tangent_frame(n, axis, t1, t2)) continue;
      // 2 x 2 normal equations in (t1, t2), damped by a thousandth of their trace
      const P3* T[2] = {&t1, &t2};
      double A[2][2], r[2];
      for(int i = 0; i < 2; ++i)
      {
        r[i] = 0.;
        for(int a = 0; a < 3; ++a) r[i] -= grad[a] * (*T[i])[std::size_t(a)];
        for(int j = 0; j < 2; ++j)
        {
          A[i][j] = 0.;
          for(int a = 0; a < 3; ++a) for(int b = 0; b < 3; ++b) A[i][j] += (*T[i])[std::size_t(a)] * H[a][b] * (*T[j])[std::size_t(b)];
        }
      }
      const double damp = 1e-3 * (A[0][0] + A[1][1]);
      A[0][0] += damp; A[1][1] += damp;
      const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
      if(!(det > 0.)) continue;
      const double s1 = (r[0] * A[1][1] - r[1] * A[0][1]) / det, s2 = (A[0][0] * r[1] - A[1][0] * r[0]) / det;
      // no step longer than a quarter of the shortest edge at v
      double shortest = std::numeric_limits<double>::infinity();
      for(std::size_t q : inc[v])
        for(int c = 0; c < 4; ++c)
          if(quads[q][std::size_t(c)] == v)
          {
            shortest = (std::min)(shortest, dist3(x[v], x[quads[q][std::size_t((c + 1) % 4)]]));
            shortest = (std::min)(shortest, dist3(x[v], x[quads[q][std::size_t((c + 3) % 4)]]));
          }
      double len = std::sqrt(s1 * s1 + s2 * s2);
      const double scale = len > 0.25 * shortest ? 0.25 * shortest / len : 1.;
      const P3 start = x[v];
      for(double alpha = scale; alpha >= scale / 16.; alpha *= 0.5)
      {
        P3 trial;
        for(int d = 0; d < 3; ++d) trial[std::size_t(d)] = start[std::size_t(d)] + alpha * (s1 * t1[std::size_t(d)] + s2 * t2[std::size_t(d)]);
        x[v] = onto_surface(v, trial);
        if(local_quality_3(x, quads, ref, inc[v]).first >= eta_floor && energy_at(v) < E0 * (1. - 1e-6)) break; // a gain worth the visit
        x[v] = start;
      }
      if(x[v] != start)
      {
        ++moved;
        for(std::size_t q : inc[v]) for(std::size_t w : quads[q]) dirty[w] = 1;
      }
    }
    moves += moved;
    if(moved == 0) break;
  }
  return moves;
}

// Corner-angle finishing of the whole surface mesh (the surface counterpart of the planar smooth_corner_angles() and
// optimize_corner_angles()). Block sides were fixed while each block was smoothed on its own, so the angles across
// block sides, and at the singular nodes, are those of the arc-length placement; here every vertex moves except the
// border and sharp-feature vertices (`fixed`), block-side and node vertices included, so the side nodes settle
// where the quads on both sides are closest to square. Every move is put back on the surface (the closest point on
// the triangles of the blocks around the vertex). First `sweeps` sweeps of surface_corner_energy_sweeps() (the
// smooth corner energy, by local Gauss-Newton steps), then `compass_sweeps` sweeps of a compass search for the
// smallest eta as in the planar optimize_corner_angles(): in the vertex's tangent plane, 8 directions, steps from
// 0.2 down to 0.0125 times the mean length of its edges, the best candidate put back on the surface, a position
// kept if it raises the smallest eta of the incident quads, or keeps it and lowers their summed squared
// deviations. No quad may fold or flip (normal against its normal before the finishing), and no quad's eta may
// fall below the smallest eta before the finishing, so neither validity nor the smallest eta can get worse.
// Only vertices next to a move are visited again. `eta_floor`: the smallest eta of m (quad_qualities_3()), which the
// caller has. Returns the number of accepted moves.
template <class Point_3>
std::size_t optimize_surface_corner_angles(Surface_quad_mesh& m, const std::vector<Chart<Point_3> >& charts,
                                           const std::vector<char>& fixed, int sweeps, double eta_floor, int compass_sweeps = 2)
{
  const std::size_t nv = m.points.size();
  std::vector<std::vector<std::size_t> > inc(nv), nbr(nv), around(nv);
  for(std::size_t q = 0; q < m.quads.size(); ++q)
    for(int k = 0; k < 4; ++k)
    {
      const std::size_t v = m.quads[q][std::size_t(k)], w = m.quads[q][std::size_t((k + 1) % 4)];
      inc[v].push_back(q);
      nbr[v].push_back(w); nbr[w].push_back(v);
      const std::size_t b = std::size_t(m.quad_block[q]);
      if(std::find(around[v].begin(), around[v].end(), b) == around[v].end()) around[v].push_back(b);
    }
  std::vector<P3> ref;
  ref.reserve(m.quads.size());
  for(const auto& q : m.quads) ref.push_back(newell_normal(m.points, q));
  // the closest point to p on the blocks around v, the search started from v's current position
  auto onto_surface = [&](std::size_t v, const P3& p) {
    const Point_3 query(p[0], p[1], p[2]), hint(m.points[v][0], m.points[v][1], m.points[v][2]);
    P3 best = m.points[v];
    double best_d = std::numeric_limits<double>::infinity();
    for(std::size_t b : around[v])
    {
      const P3 c = to_p3(charts[b].tree3->closest_point(query, hint));
      const double d = dist3(c, p);
      if(d < best_d) { best_d = d; best = c; }
    }
    return best;
  };
  // the smooth energy first (most of the gain, at a few evaluations per move), then the compass search for the
  // smallest eta; the floor of both is the smallest eta before the finishing
  std::size_t moves = surface_corner_energy_sweeps(m.points, m.quads, m.fixed, fixed, ref, eta_floor, sweeps, onto_surface);
  std::vector<char> dirty(nv, 1);
  for(int sw = 0; sw < compass_sweeps; ++sw)
  {
    std::size_t moved = 0;
    for(std::size_t v = 0; v < nv; ++v)
    {
      if(fixed[v] || inc[v].empty() || !dirty[v]) continue;
      dirty[v] = 0;
      std::pair<double, double> cur = local_quality_3(m.points, m.quads, ref, inc[v]);
      if(cur.first < 0.) continue;
      // the tangent plane, seeded by an edge of v
      P3 n, t1, t2, edge = m.points[nbr[v][0]];
      for(int d = 0; d < 3; ++d) edge[d] -= m.points[v][d];
      if(!mean_quad_normal(m.points, m.quads, inc[v], n) || !tangent_frame(n, edge, t1, t2)) continue;
      double r = 0.;
      for(std::size_t w : nbr[v]) r += dist3(m.points[w], m.points[v]);
      r /= double(nbr[v].size());
      const P3 start = m.points[v];
      for(double step = 0.2 * r; step >= 0.0125 * r * 0.999; step *= 0.5)
        for(int repeat = 0; repeat < 4; ++repeat)
        {
          const P3 base = m.points[v];
          auto better = [&](const std::pair<double, double>& q, const std::pair<double, double>& than) {
            return q.first >= 0. && (q.first > than.first + 1e-12 ||
                                     (q.first >= than.first - 1e-15 && q.first >= cur.first && q.second < than.second - 1e-14));
          };
          // the candidates are compared in the tangent plane (a step of at most 0.2 r leaves the surface by
          // O(r^2 curvature)); only the winner is put back on the surface, and kept if it is still better there
          P3 best = base;
          std::pair<double, double> best_q = cur;
          for(int c = 0; c < 8; ++c)
          {
            const double a = std::cos(0.25 * CGAL_PI * c) * step, b = std::sin(0.25 * CGAL_PI * c) * step;
            m.points[v] = {{base[0] + a * t1[0] + b * t2[0], base[1] + a * t1[1] + b * t2[1], base[2] + a * t1[2] + b * t2[2]}};
            const std::pair<double, double> q = local_quality_3(m.points, m.quads, ref, inc[v]);
            if(better(q, best_q)) { best = m.points[v]; best_q = q; }
          }
          m.points[v] = base;
          if(best == base) break;
          const P3 on = onto_surface(v, best);
          m.points[v] = on;
          const std::pair<double, double> q = local_quality_3(m.points, m.quads, ref, inc[v]);
          if(!better(q, cur)) { m.points[v] = base; break; }
          cur = q;
        }
      if(m.points[v] != start)
      {
        ++moved;
        for(std::size_t q : inc[v]) for(std::size_t w : m.quads[q]) dirty[w] = 1;
      }
    }
    moves += moved;
    if(moved == 0) break;
  }
  return moves;
}

// the surface point at parameter `p`: barycentric coordinates in the uv triangle containing it (the nearest
// one for a point on the border), applied to the triangle's 3D corners
template <class Point_3>
P3 map_to_surface(const Chart<Point_3>& ch, const P2& p)
{
  const auto pp = ch.tree->closest_point_and_primitive(Point_3(p[0], p[1], 0.));
  const auto f = pp.second;
  std::array<std::size_t, 3> t;
  int k = 0;
  for(auto v : vertices_around_face(halfedge(f, ch.flat), ch.flat)) t[std::size_t(k++)] = v.idx();
  const P2 &a = ch.uv[t[0]], &b = ch.uv[t[1]], &c = ch.uv[t[2]];
  const double A = signed_area(a, b, c);
  double w[3] = {signed_area(p, b, c) / A, signed_area(a, p, c) / A, signed_area(a, b, p) / A};
  double s = 0.;
  for(double& x : w) { x = (std::max)(x, 0.); s += x; }
  P3 out{{0., 0., 0.}};
  for(int i = 0; i < 3; ++i)
  {
    const P3 q = to_p3(ch.sub.point(typename Chart<Point_3>::V(typename Chart<Point_3>::Mesh::size_type(t[std::size_t(i)]))));
    for(int d = 0; d < 3; ++d) out[std::size_t(d)] += w[i] / s * q[std::size_t(d)];
  }
  return out;
}

inline void mark_boundary(Surface_quad_mesh& m)
{
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for(const auto& q : m.quads)
    for(int k = 0; k < 4; ++k)
    {
      std::size_t a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 4)];
      if(a > b) std::swap(a, b);
      ++uses[std::make_pair(a, b)];
    }
  m.fixed.assign(m.points.size(), 0);
  for(const auto& e : uses)
    if(e.second == 1) m.fixed[e.first.first] = m.fixed[e.first.second] = 1;
}

// the largest distance of a vertex of the polyline from the chord of the resampled curve (`resample_3()`, n
// segments) that spans it
inline double chord_deviation_3(const std::vector<P3>& poly, int n)
{
  if(poly.size() < 3 || n < 1) return 0.;
  const std::vector<Curve_sample> smp = resample_3(poly, n);
  auto at = [&](const Curve_sample& c) {
    P3 p;
    for(int d = 0; d < 3; ++d) p[std::size_t(d)] = (1. - c.a) * poly[c.seg][std::size_t(d)] + c.a * poly[c.seg + 1][std::size_t(d)];
    return p;
  };
  auto vec = [](const P3& p) { return Vec3(p[0], p[1], p[2]); };
  double worst = 0.;
  for(std::size_t i = 0; i + 1 < smp.size(); ++i)
  {
    const Vec3 a = vec(at(smp[i])), b = vec(at(smp[i + 1]));
    // the polyline vertices strictly inside chord i: from the one after a's segment start to b's segment
    for(std::size_t k = smp[i].seg + 1; k <= smp[i + 1].seg && k < poly.size(); ++k)
      worst = (std::max)(worst, point_segment_distance3(vec(poly[k]), a, b));
  }
  return worst;
}

} // namespace surface_blocks
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief lower bounds on the segment counts of the curves of a surface decomposition, for `compute_subdivision()`,
 * so that the straight quad edges along sharp features and borders follow them.
 *
 * A curve that follows sharp feature edges (`Curve::sharp_feature`) or a border (`Curve::boundary_loop` >= 0) gets
 * the smallest \f$ n_c \ge 1 \f$ whose chords (`mesh_surface_blocks()` places the side nodes by 3D arc length)
 * pass within `deviation_tolerance` of every vertex of its polyline, at most its number of polyline segments; a
 * straight one gets 1 (no bound), as do separatrix curves. Without it the subdivision can give a curved feature
 * one segment where its chord conformity asks few (fandisk: a 0.23-long fillet of a feature arc and a 0.27-long
 * bent crease meshed by a single quad edge, 0.03 and 0.019 from the input's feature edges, h/10 = 0.0099). The bound
 * is no more than that: asking \f$ \mathrm{round}(L_c/h) \f$ of every feature curve, as `boundary_minimum_segments()`
 * does of planar boundaries, made fandisk's chords 3.3 times finer (16018 quads for 4788, eta mean 0.911 -> 0.890).
 */
template <class TriangleMesh>
std::vector<int> surface_curve_minimum_segments(const Block_decomposition<TriangleMesh>& bd, double h, double deviation_tolerance)
{
  namespace SB = internal::surface_blocks;
  std::vector<int> m(bd.curves.size(), 1);
  if(!(h > 0.) || !std::isfinite(h) || !(deviation_tolerance > 0.)) return m;
  for(std::size_t c = 0; c < bd.curves.size(); ++c)
  {
    const auto& C = bd.curves[c];
    if(!C.sharp_feature && C.boundary_loop < 0) continue;
    std::vector<SB::P3> poly;
    for(const auto& p : C.points) poly.push_back(SB::to_p3(p));
    if(poly.size() < 3) continue;
    const int cap = int(poly.size()) - 1;
    int n = 1;
    while(n < cap && SB::chord_deviation_3(poly, n) > deviation_tolerance) ++n;
    m[c] = n;
  }
  return m;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief meshes every block of a surface decomposition `bd` in its own parameter square and glues the grids
 * into one conforming all-quad mesh of the surface.
 *
 * <b>Charts.</b> The triangles of block \f$ b \f$ (`bd.face_block`) are copied into a small mesh, cut open along
 * the curves (a vertex is duplicated for each fan of block triangles between curve edges, so a block whose
 * boundary touches itself is still a disk). The chart maps it onto the unit square with CGAL's
 * `Surface_mesh_parameterization`: `Square_border_arc_length_parameterizer_3` puts corner \f$ k \f$ of the block
 * at the square's corner \f$ k \f$ ((0,0), (1,0), (1,1), (0,1)) and the border vertices of each side by 3D arc
 * length, and `Mean_value_coordinates_parameterizer_3` (direct `SparseLU` solver) places the interior vertices.
 * The map is checked to be one-to-one: every parameter triangle must have a strictly positive signed area (with
 * the block's orientation). Mean-value weights are positive, so with the convex square border (Floater's theorem)
 * a triangle can only come out flat or flipped when an interior edge joins two border vertices (a chord). A
 * block that fails is refined: its chords are split at their midpoints (which lie on the triangulation, so the
 * chart still covers the same surface) and it is parameterised again; if that fails too, the uniform-weight
 * Tutte map (`Barycentric_mapping_parameterizer_3`) is tried, and if that also fails, `Invalid_input` names the
 * block. `Block_chart_report` records what happened.
 *
 * <b>Sides.</b> Every curve of the graph is discretised once, by 3D arc length along its polyline, with
 * `sub.segments[c]` segments; its nodes lie on the triangulation's edges and are shared by both blocks along
 * it (and the graph nodes by all blocks meeting there), so the mesh is conforming. In a block, a side node's
 * parameter point interpolates the uv of the two chart vertices of its segment (the chart is linear on edges).
 *
 * <b>Interior.</b> In each square: transfinite interpolation of the side nodes (paper eq. 16,
 * `internal::tfi::interpolate`), then `winslow_smoothing()` of that block grid in the parameter plane with the
 * side nodes fixed (`np`: `smoothing_iterations`, `smoothing_tolerance`). Each interior node is mapped to the
 * surface through the barycentric coordinates of the parameter triangle that contains it, located with an AABB
 * tree of the chart drawn in the plane. Every node therefore lies on the triangulation. Then Winslow again, block
 * by block on the surface itself (Gauss–Seidel, each node put back on the block's triangles).
 *
 * <b>Finishing.</b> The corner angles of the whole mesh are improved, the surface counterpart of the planar
 * `smooth_corner_angles()` and `optimize_corner_angles()`: every node but those on the border and on sharp-feature
 * curves moves in its tangent plane and is put back on the closest point of the blocks around it, block-side and
 * graph nodes included (the sides were fixed until then). First `finishing_sweeps` sweeps (default
 * `surface_finishing_sweeps_default`; 0 turns the finishing off) of nonlinear Gauss–Seidel on the planar smoother's
 * energy (\f$ \cos^2\alpha + 10\cos^4\alpha \f$ per corner, length ratios of opposite edges), one Gauss–Newton step per
 * node, then 2 sweeps of a compass search that raises the smallest \f$ \eta \f$ around each node. No move folds or
 * flips a quad or takes one below the smallest \f$ \eta \f$ before the finishing. The sides then no longer follow the
 * separatrices exactly; the nodes stay on the surface. On the bench sphere \f$ \eta \f$ min / mean goes from
 * 0.41 / 0.911 to 0.67 / 0.962.
 *
 * \param bd a valid decomposition whose `triangulation` has the curves as chains of its edges (every curve
 *        point is a vertex of it) and `face_block` for every face
 * \param sub conforming segment counts, e.g. from `compute_subdivision()`
 * \throws Invalid_input if a block is not a topological disk, or no one-to-one map of it was found, or a quad of the
 *         final mesh is folded (a corner turned against its normal: a block side folding back on itself)
 * \throws std::runtime_error if the decomposition is malformed (a curve point is not a triangulation vertex, a
 *         curve segment not an edge, a block not four-sided or with opposite sides of different counts)
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Surface_block_meshing_result mesh_surface_blocks(const Block_decomposition<TriangleMesh>& bd, const Subdivision& sub,
                                                 const NamedParameters& np = parameters::default_values())
{
  namespace SB = internal::surface_blocks;
  typedef Block_decomposition<TriangleMesh> BD;
  typedef typename BD::Point_3 Point_3;
  typedef SB::Chart<Point_3> Chart;
  typedef typename Chart::V CV;
  typedef std::chrono::steady_clock Clock;
  auto secs = [](Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); };

  Surface_block_meshing_result res;
  Surface_quad_mesh& m = res.mesh;
  if(sub.segments.size() != bd.curves.size())
    throw std::runtime_error("surface block meshing: the subdivision does not match the decomposition");
  const auto& tm = bd.triangulation;
  SB::Indexed_triangulation<typename BD::Mesh> it(tm);
  SB::index_triangulation(bd, it);

  // ---- every curve discretised once, in 3D
  m.node_vertex.assign(bd.nodes.size(), Surface_quad_mesh::npos);
  m.curve_vertices.assign(bd.curves.size(), {});
  std::vector<std::vector<SB::Curve_sample> > samples(bd.curves.size());
  auto new_vertex = [&m](const SB::P3& p, int node) {
    m.points.push_back(p);
    m.vertex_node.push_back(node);
    return m.points.size() - 1;
  };
  auto node_vertex = [&](std::size_t n) {
    if(m.node_vertex[n] == Surface_quad_mesh::npos) m.node_vertex[n] = new_vertex(SB::to_p3(bd.nodes[n].position), int(n));
    return m.node_vertex[n];
  };
  for(std::size_t c = 0; c < bd.curves.size(); ++c)
  {
    const auto& C = bd.curves[c];
    std::vector<SB::P3> poly;
    for(const auto& p : C.points) poly.push_back(SB::to_p3(p));
    if(sub.segments[c] < 1) throw std::runtime_error("surface block meshing: curve " + std::to_string(c) + " has no segment");
    samples[c] = SB::resample_3(poly, sub.segments[c]);
    auto& ids = m.curve_vertices[c];
    ids.push_back(node_vertex(C.source));
    for(std::size_t k = 1; k + 1 < samples[c].size(); ++k)
    {
      const auto& s = samples[c][k];
      SB::P3 p;
      for(int d = 0; d < 3; ++d) p[std::size_t(d)] = (1. - s.a) * poly[s.seg][std::size_t(d)] + s.a * poly[s.seg + 1][std::size_t(d)];
      ids.push_back(new_vertex(p, -1));
    }
    ids.push_back(node_vertex(C.target));
  }

  // ---- block by block
  res.charts.resize(bd.blocks.size());
  m.blocks.resize(bd.blocks.size());
  std::vector<std::vector<SB::P2> > block_uv(bd.blocks.size()); // uv of each grid vertex of the block
  std::vector<Chart> charts(bd.blocks.size());
  std::vector<std::vector<typename BD::Mesh::Face_index> > block_faces(bd.blocks.size());
  for(auto f : faces(tm))
    if(f.idx() < bd.face_block.size() && bd.face_block[f.idx()] >= 0 && std::size_t(bd.face_block[f.idx()]) < bd.blocks.size())
      block_faces[std::size_t(bd.face_block[f.idx()])].push_back(f);
  std::vector<int> orientation(bd.blocks.size(), 1);
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    const auto& B = bd.blocks[b];
    if(!B.is_valid())
      throw std::runtime_error("surface block meshing: block " + std::to_string(b) + " is not a four-sided disk");
    auto t0 = Clock::now();
    Chart& ch = charts[b];
    SB::build_chart(bd, it, b, block_faces[b], ch);
    // the halfedge of segment k of curve c that lies in block b, walked in the side's direction
    auto block_halfedge = [&](std::size_t c, std::size_t k, bool forward) {
      const auto h = it.curve_halfedges[c][k];
      const auto o = opposite(h, tm);
      auto in_block = [&](decltype(h) g) { return !is_border(g, tm) && bd.face_block[face(g, tm).idx()] == int(b); };
      const auto pref = forward ? h : o, other = forward ? o : h;
      if(in_block(pref)) return std::make_pair(pref, 1);
      if(in_block(other)) return std::make_pair(other, -1);
      throw std::runtime_error("surface block meshing: curve " + std::to_string(c) + " is on a side of block " +
                               std::to_string(b) + " but does not border it");
    };
    // chart vertex of an end (0: p_k, 1: p_{k+1}) of segment k of curve c, seen from block b
    auto chart_vertex = [&](std::size_t c, std::size_t k, int end, bool forward) {
      const auto hc = it.curve_halfedges[c][k];
      const std::size_t tv = (end == 0 ? source(hc, tm) : target(hc, tm)).idx();
      const CV v = ch.wedge(face(block_halfedge(c, k, forward).first, tm).idx(), tv);
      if(v == CV()) throw std::runtime_error("surface block meshing: lost a vertex of block " + std::to_string(b));
      return v;
    };
    std::array<CV, 4> corners;
    for(int s = 0; s < 4; ++s)
    {
      const auto& sc = B.sides[std::size_t(s)].front();
      const std::size_t nseg = it.curve_halfedges[sc.curve].size();
      corners[std::size_t(s)] = sc.forward ? chart_vertex(sc.curve, 0, 0, true) : chart_vertex(sc.curve, nseg - 1, 1, false);
    }
    // the maps, in order of preference
    Block_chart_report& rep = res.charts[b];
    int orient = 1;
    std::size_t bad = SB::parameterize_chart(ch, corners, false, orient);
    rep.mvc_bad_triangles = bad;
    rep.method = "mean_value";
    if(bad != 0)
    {
      rep.chords_split = SB::split_chords(ch.sub);
      bad = SB::parameterize_chart(ch, corners, false, orient);
      rep.method = "mean_value_refined";
      ++res.blocks_refined;
      if(bad != 0)
      {
        bad = SB::parameterize_chart(ch, corners, true, orient);
        rep.method = "barycentric";
        ++res.blocks_barycentric;
      }
      if(bad != 0)
        throw Invalid_input("surface block meshing: block " + std::to_string(b) + " has no one-to-one parameterisation (" +
                            (bad == std::size_t(-1) ? std::string("the parameterizer failed")
                                                    : std::to_string(bad) + " flipped or flat triangles") + ")");
    }
    rep.orientation = orient;
    rep.triangles = num_faces(ch.sub);
    rep.vertices = num_vertices(ch.sub);
    orientation[b] = orient;
    SB::build_locator(ch);
    res.time_parameterization += secs(t0);
    t0 = Clock::now();

    // the four sides: global vertices and their uv in this chart
    std::array<std::vector<std::size_t>, 4> side;
    std::array<std::vector<SB::P2>, 4> side_uv;
    for(int s = 0; s < 4; ++s)
    {
      for(const auto& sc : B.sides[std::size_t(s)])
      {
        const std::vector<std::size_t>& ids = m.curve_vertices[sc.curve];
        const std::size_t n = ids.size();
        for(std::size_t kk = 0; kk < n; ++kk)
        {
          const std::size_t k = sc.forward ? kk : n - 1 - kk;
          const std::size_t v = ids[k];
          if(!side[std::size_t(s)].empty() && side[std::size_t(s)].back() == v && kk == 0) continue;
          const SB::Curve_sample& smp = samples[sc.curve][k];
          const SB::P2& a = ch.uv[chart_vertex(sc.curve, smp.seg, 0, sc.forward).idx()];
          const SB::P2& c = ch.uv[chart_vertex(sc.curve, smp.seg, 1, sc.forward).idx()];
          side[std::size_t(s)].push_back(v);
          side_uv[std::size_t(s)].push_back(SB::P2{{(1. - smp.a) * a[0] + smp.a * c[0], (1. - smp.a) * a[1] + smp.a * c[1]}});
        }
      }
      if(side[std::size_t(s)].size() < 2)
        throw std::runtime_error("surface block meshing: side " + std::to_string(s) + " of block " + std::to_string(b) + " is empty");
    }
    const std::size_t N = side[0].size() - 1, M = side[1].size() - 1;
    if(side[2].size() != N + 1 || side[3].size() != M + 1)
      throw std::runtime_error("surface block meshing: opposite sides of block " + std::to_string(b) + " have different counts");
    auto reversed = [](auto v) { std::reverse(v.begin(), v.end()); return v; };
    const std::vector<std::size_t> bottom = side[0], right = side[1], top = reversed(side[2]), left = reversed(side[3]);
    if(bottom.back() != right.front() || right.back() != top.back() || top.front() != left.back() || left.front() != bottom.front())
      throw std::runtime_error("surface block meshing: the sides of block " + std::to_string(b) + " do not form a cycle");
    const std::vector<SB::P2> X = internal::tfi::interpolate(side_uv[0], side_uv[1], reversed(side_uv[2]), reversed(side_uv[3]));
    auto& G = m.blocks[b];
    G.n = N; G.m = M;
    G.vertices.assign((N + 1) * (M + 1), Surface_quad_mesh::npos);
    block_uv[b] = X;
    for(std::size_t j = 0; j <= M; ++j)
      for(std::size_t i = 0; i <= N; ++i)
      {
        std::size_t& v = G.vertices[j * (N + 1) + i];
        if(j == 0) v = bottom[i];
        else if(j == M) v = top[i];
        else if(i == 0) v = left[j];
        else if(i == N) v = right[j];
        else v = new_vertex(SB::P3{{0., 0., 0.}}, -1);
      }
    for(std::size_t j = 0; j < M; ++j)
      for(std::size_t i = 0; i < N; ++i)
      {
        std::array<std::size_t, 4> q = {{G.vertices[j * (N + 1) + i], G.vertices[j * (N + 1) + i + 1],
                                         G.vertices[(j + 1) * (N + 1) + i + 1], G.vertices[(j + 1) * (N + 1) + i]}};
        if(orient < 0) std::swap(q[1], q[3]); // keep the quads oriented like the triangulation's faces
        m.quads.push_back(q);
        m.quad_block.push_back(int(b));
      }
    res.time_meshing += secs(t0);
  }

  // ---- interior nodes to the surface, TFI first (for its quality), then after Winslow in each square
  auto map_interiors = [&](std::size_t b) {
    const auto& G = m.blocks[b];
    for(std::size_t j = 1; j < G.m; ++j)
      for(std::size_t i = 1; i < G.n; ++i)
        m.points[G.vertices[j * (G.n + 1) + i]] = SB::map_to_surface(charts[b], block_uv[b][j * (G.n + 1) + i]);
  };
  auto t0 = Clock::now();
  for(std::size_t b = 0; b < bd.blocks.size(); ++b) map_interiors(b);
  SB::mark_boundary(m);
  res.quality_tfi = quad_qualities_3(m);
  res.time_mapping += secs(t0);
  t0 = Clock::now();
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    const auto& G = m.blocks[b];
    if(G.n < 2 || G.m < 2) continue;
    Planar_quad_mesh pm; // the block grid in its square
    pm.points = block_uv[b];
    for(std::size_t j = 0; j < G.m; ++j)
      for(std::size_t i = 0; i < G.n; ++i)
        pm.quads.push_back({{j * (G.n + 1) + i, j * (G.n + 1) + i + 1, (j + 1) * (G.n + 1) + i + 1, (j + 1) * (G.n + 1) + i}});
    pm.fixed.assign(pm.points.size(), 0);
    for(std::size_t j = 0; j <= G.m; ++j)
      for(std::size_t i = 0; i <= G.n; ++i)
        if(i == 0 || j == 0 || i == G.n || j == G.m) pm.fixed[j * (G.n + 1) + i] = 1;
    const Winslow_result w = winslow_smoothing(pm, np);
    res.winslow_iterations += std::size_t(w.iterations);
    block_uv[b] = pm.points;
  }
  res.time_smoothing = secs(t0);
  t0 = Clock::now();
  for(std::size_t b = 0; b < bd.blocks.size(); ++b) map_interiors(b);
  res.quality_winslow_parameter = quad_qualities_3(m);
  res.time_mapping += secs(t0);
  t0 = Clock::now();
  const int iterations = parameters::choose_parameter(parameters::get_parameter(np, internal_np::smoothing_iterations), 30);
  const double tol = parameters::choose_parameter(parameters::get_parameter(np, internal_np::smoothing_tolerance), 1e-4);
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    const auto& G = m.blocks[b];
    if(G.n < 2 || G.m < 2) continue;
    std::vector<SB::P3> x;
    for(std::size_t v : G.vertices) x.push_back(m.points[v]);
    std::vector<std::array<std::size_t, 4> > quads;
    for(std::size_t j = 0; j < G.m; ++j)
      for(std::size_t i = 0; i < G.n; ++i)
      {
        std::array<std::size_t, 4> q = {{j * (G.n + 1) + i, j * (G.n + 1) + i + 1, (j + 1) * (G.n + 1) + i + 1, (j + 1) * (G.n + 1) + i}};
        if(orientation[b] < 0) std::swap(q[1], q[3]);
        quads.push_back(q);
      }
    std::vector<char> fixed(x.size(), 0);
    for(std::size_t j = 0; j <= G.m; ++j)
      for(std::size_t i = 0; i <= G.n; ++i)
        if(i == 0 || j == 0 || i == G.n || j == G.m) fixed[j * (G.n + 1) + i] = 1;
    res.surface_winslow_iterations += std::size_t(SB::surface_winslow(charts[b], x, quads, fixed, iterations, tol));
    for(std::size_t k = 0; k < x.size(); ++k) if(!fixed[k]) m.points[G.vertices[k]] = x[k];
  }
  res.time_smoothing += secs(t0);
  res.quality_surface_winslow = quad_qualities_3(m);
  // ---- corner-angle finishing over the whole mesh: border and sharp-feature vertices stay where they are
  t0 = Clock::now();
  const int sweeps = parameters::choose_parameter(parameters::get_parameter(np, internal_np::finishing_sweeps), surface_finishing_sweeps_default);
  if(sweeps < 0) throw Invalid_input("surface block meshing: finishing_sweeps must be non-negative");
  if(sweeps > 0)
  {
    std::vector<char> held = m.fixed;
    for(std::size_t c = 0; c < bd.curves.size(); ++c)
      if(bd.curves[c].sharp_feature) for(std::size_t v : m.curve_vertices[c]) held[v] = 1;
    const double eta_floor = res.quality_surface_winslow.empty() ? 0. :
                             *std::min_element(res.quality_surface_winslow.begin(), res.quality_surface_winslow.end());
    res.finishing_moves = SB::optimize_surface_corner_angles(m, charts, held, sweeps, eta_floor);
  }
  res.time_finishing = secs(t0);
  res.quality = quad_qualities_3(m);
  // A one-to-one chart does not make a valid grid: a block with a side that folds back on itself (fandisk, before
  // the corner capture of the separatrices: a separatrix ran 0.0025 beside a crease to the corner past its end)
  // maps TFI quads across the fold, and no smoothing with fixed sides can unfold them. Such a mesh is an error.
  check_no_folded_quads(m, res.quality, res.charts);
  return res;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief copies `m` into `out` (cleared first): one vertex per point, one face per quad, in the same orders.
 *
 * \throws std::runtime_error if a quad cannot be added (the quads do not form a manifold)
 */
template <class QuadMesh>
void copy_to_quad_mesh(const Surface_quad_mesh& m, QuadMesh& out)
{
  typedef typename boost::graph_traits<QuadMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::property_map<QuadMesh, CGAL::vertex_point_t>::type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point;
  CGAL::clear(out);
  VPM vpm = get(CGAL::vertex_point, out);
  std::vector<vertex_descriptor> vs;
  vs.reserve(m.points.size());
  for(const auto& p : m.points)
  {
    const vertex_descriptor v = add_vertex(out);
    put(vpm, v, Point(p[0], p[1], p[2]));
    vs.push_back(v);
  }
  for(std::size_t q = 0; q < m.quads.size(); ++q)
  {
    const std::array<vertex_descriptor, 4> f = {{vs[m.quads[q][0]], vs[m.quads[q][1]], vs[m.quads[q][2]], vs[m.quads[q][3]]}};
    if(CGAL::Euler::add_face(f, out) == boost::graph_traits<QuadMesh>::null_face())
      throw std::runtime_error("quad mesh: quad " + std::to_string(q) + " cannot be added (non-manifold)");
  }
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_SURFACE_BLOCK_MESHING_H
