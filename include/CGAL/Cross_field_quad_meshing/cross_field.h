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
#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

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
#include <ctime>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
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

// the orthonormal frame of the plane in which planar fields are expressed (that of build_cr_mesh_data())
inline std::array<Vec3, 2> planar_gauge_axes(const Cr_mesh_data& d)
{
  const Vec3 n = d.plane_normal;
  const Vec3 axis = std::abs(n.x()) > 0.9 ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 gx = (axis - axis.dot(n) * n).normalized(), gy = n.cross(gx);
  return { gx, gy };
}

// Planar meshes: the midpoint of each edge (in the order of edges(tm), that of the dense edge indices) in an
// orthonormal frame of the plane, 2 coordinates per edge (Ginzburg_landau_solver::set_planar_geometry()).
template <class TM, class VPM>
std::vector<double> planar_edge_midpoints(const TM& tm, const VPM& vpm, const Cr_mesh_data& d)
{
  const std::array<Vec3, 2> g = planar_gauge_axes(d);
  const Vec3& gx = g[0];
  const Vec3& gy = g[1];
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

// ---- continuation stages on coarser meshes (planar domains) -------------------------------------------------------
// A continuation stage at eps_k only has to resolve cores of size eps_k: on a large planar mesh the stages whose
// eps_k is several times the mesh size run on a Mesh_2 triangulation of the input's border (resampled at the stage's
// size, corners kept exactly) instead, and the field goes from each mesh to the next finer one by CR interpolation
// at the next mesh's edge midpoints. Only the last stages (and always the final solve) run on the input mesh.
// Measured (process CPU of the field, against the same stages all on the input mesh): shipped large meshes (~115k
// faces) disk 27.5 -> 8.4 s, plate4holes 10.7 -> 6.2 s, the same minimisers (singularities within 1e-6; e071: 0.6 h
// apart at a lower energy); the final solve also starts closer (large disk 29 -> 10 Newton steps, 1090 -> 256 CG
// iterations). The disk's four singularities have a nearly free common rotation, pinned by the mesh: where they stop
// depends on the path (bench Mesh_2 disk at 100k faces: rotated 1.8 degrees from the fine-only field, energy 3e-5
// higher; with edge_ratio 0.35 the same field there but 0.9 h apart on the shipped disk, and 13.6 s on it).
struct Planar_continuation_options
{
  std::size_t min_faces = 50000; // coarse stages only on input meshes with at least this many faces
  double edge_ratio = 0.5;       // mean edge length of a stage's coarse mesh / eps_k (see above)
  double min_coarsening = 1.5;   // a stage runs on a coarse mesh only if that length is this times the input's at least
  double corner_angle = 10.;     // border vertices turning by more than this (degrees) are kept exactly
  bool smooth_transferred = true; // diffusion + normalisation steps also on a transferred start (as on the others)
  // the naive start and the first stage's smoothing on the input mesh, then interpolated to the first coarse mesh:
  // the singularities split where they do without coarse stages (the disk's four otherwise take another rotation)
  bool fine_start = true;
  // curved surfaces of at least surface_settle_min_faces faces: the naive start and the smoothing factorise the
  // connection Laplacian (+ shifts) as a complex n x n matrix (Gl_general_options::complex_start); false, and on smaller
  // surfaces: as its 2n x 2n real form, as before
  bool complex_start = true;
  // Curved surfaces of at least surface_settle_min_faces faces: the first (largest eps_k) continuation stage is solved
  // to surface_settle_tolerance (at most surface_settle_budget Newton steps) instead of the loose 1e-4 in 6 steps. On
  // surfaces the singularities drift along nearly flat modes (the sphere's eight, the torus's pairs), one core size
  // per step: with cores of 4 eps they settle into their arrangement in a few dozen steps, after which the final
  // solve only refines them instead of crawling there at eps (47k-triangle sphere, the stage on the input mesh: the
  // final solve 147 -> 20 Newton steps, field CPU 46 -> 20 s; the torus's final solve had 33 steps and kept 19, but
  // its settling took 40: 13.6 -> 16.2 s, hence the coarse copy below). The bench's small surfaces (3.5k faces) have
  // no stage; 40000 keeps every public surface (up to 38.7k faces) on the old path: not measured there.
  std::size_t surface_settle_min_faces = 40000;
  double surface_settle_tolerance = 1e-6;
  int surface_settle_budget = 80;
  // ... and that stage runs on a coarser copy of the surface (Surface_stage_mesh: isotropic remeshing at mean edge
  // edge_ratio eps_0, surface_remesh_iterations iterations, aligned polylines kept; transfer_surface_field() between
  // the meshes) when edge_ratio eps_0 is min_coarsening times the input's mean edge at least
  bool surface_coarse = true;
  int surface_remesh_iterations = 3;
};

// the border loops of a planar mesh in the gauge frame's coordinates
template <class TM, class VPM>
std::vector<std::vector<std::array<double, 2> > > planar_border_loops(const TM& tm, const VPM& vpm, const Cr_mesh_data& d)
{
  const std::array<Vec3, 2> g = planar_gauge_axes(d);
  std::vector<std::vector<std::array<double, 2> > > loops;
  auto visited = get(CGAL::dynamic_halfedge_property_t<bool>(), tm);
  for(const auto h : halfedges(tm)) put(visited, h, false);
  for(const auto h0 : halfedges(tm))
  {
    if(!is_border(h0, tm) || get(visited, h0)) continue;
    std::vector<std::array<double, 2> > loop;
    auto h = h0;
    do
    {
      put(visited, h, true);
      const Vec3 p = to_vec3(get(vpm, source(h, tm)));
      loop.push_back({ p.dot(g[0]), p.dot(g[1]) });
      h = next(h, tm);
    } while(h != h0 && loop.size() <= num_halfedges(tm));
    loops.push_back(loop);
  }
  return loops;
}

// A closed loop resampled at pieces of length at most h: the vertices turning by more than corner_angle are kept,
// and the border between two of them (the whole loop from its first vertex without any) is cut into equal pieces.
inline std::vector<std::array<double, 2> > resample_loop(const std::vector<std::array<double, 2> >& loop, double h,
                                                           double corner_angle)
{
  const std::size_t n = loop.size();
  std::vector<std::size_t> anchors;
  const double limit = corner_angle * CGAL_PI / 180.;
  for(std::size_t i = 0; i < n; ++i)
  {
    const std::array<double, 2>& a = loop[(i + n - 1) % n];
    const std::array<double, 2>& b = loop[i];
    const std::array<double, 2>& c = loop[(i + 1) % n];
    const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
    if(std::abs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy)) > limit) anchors.push_back(i);
  }
  if(anchors.empty()) anchors.push_back(0);
  std::vector<std::array<double, 2> > out;
  for(std::size_t a = 0; a < anchors.size(); ++a)
  {
    const std::size_t i0 = anchors[a], i1 = anchors[(a + 1) % anchors.size()];
    std::size_t m = (i1 + n - i0) % n; // number of fine segments of the piece
    if(m == 0) m = n;
    double L = 0.;
    for(std::size_t k = 0; k < m; ++k)
    {
      const std::array<double, 2>& p = loop[(i0 + k) % n];
      const std::array<double, 2>& q = loop[(i0 + k + 1) % n];
      L += std::hypot(q[0] - p[0], q[1] - p[1]);
    }
    std::size_t pieces = (std::max<std::size_t>)(1, std::size_t(std::ceil(L / h - 1e-9)));
    if(anchors.size() == 1) pieces = (std::max<std::size_t>)(pieces, 4);
    out.push_back(loop[i0]);
    // walk along the piece, emitting the points at arc lengths j L / pieces
    std::size_t k = 0;
    double at = 0.; // arc length at the start of fine segment k
    for(std::size_t j = 1; j < pieces; ++j)
    {
      const double s = L * double(j) / double(pieces);
      while(k < m)
      {
        const std::array<double, 2>& p = loop[(i0 + k) % n];
        const std::array<double, 2>& q = loop[(i0 + k + 1) % n];
        const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
        if(at + len >= s || k + 1 == m)
        {
          const double t = len > 0. ? (std::min)(1., (std::max)(0., (s - at) / len)) : 0.;
          out.push_back({ p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]) });
          break;
        }
        at += len;
        ++k;
      }
    }
  }
  return out;
}

// Point location in a planar triangle mesh by a uniform grid of buckets over the faces' bounding boxes.
// locate() returns the face containing the point (the first one in face order among those that do, up to
// rounding) with its barycentric coordinates; a point outside every face (between a curved border and its
// resampled chords) gets the least-outside face of the nearby buckets, its coordinates clamped to the face.
class Planar_face_locator
{
public:
  // xy: 6 coordinates per face (v0, v1, v2)
  explicit Planar_face_locator(const std::vector<std::array<double, 6> >& xy) : m_xy(xy)
  {
    m_x0 = m_y0 = std::numeric_limits<double>::infinity();
    double x1 = -m_x0, y1 = -m_y0;
    for(const auto& f : xy)
      for(int k = 0; k < 3; ++k)
      {
        m_x0 = (std::min)(m_x0, f[2 * k]); x1 = (std::max)(x1, f[2 * k]);
        m_y0 = (std::min)(m_y0, f[2 * k + 1]); y1 = (std::max)(y1, f[2 * k + 1]);
      }
    const double area = (std::max)((x1 - m_x0) * (y1 - m_y0), 1e-300);
    m_cell = std::sqrt(area / double((std::max<std::size_t>)(1, xy.size())));
    m_nx = (std::max)(1, int((x1 - m_x0) / m_cell) + 1);
    m_ny = (std::max)(1, int((y1 - m_y0) / m_cell) + 1);
    std::vector<int> count(std::size_t(m_nx) * m_ny + 1, 0);
    auto range = [&](const std::array<double, 6>& f, int& ia, int& ib, int& ja, int& jb) {
      ia = cell_x((std::min)({ f[0], f[2], f[4] })); ib = cell_x((std::max)({ f[0], f[2], f[4] }));
      ja = cell_y((std::min)({ f[1], f[3], f[5] })); jb = cell_y((std::max)({ f[1], f[3], f[5] }));
    };
    for(const auto& f : xy)
    {
      int ia, ib, ja, jb;
      range(f, ia, ib, ja, jb);
      for(int j = ja; j <= jb; ++j)
        for(int i = ia; i <= ib; ++i) ++count[std::size_t(j) * m_nx + i + 1];
    }
    for(std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    m_start = count;
    m_faces.resize(std::size_t(count.back()));
    for(std::size_t fi = 0; fi < xy.size(); ++fi)
    {
      int ia, ib, ja, jb;
      range(xy[fi], ia, ib, ja, jb);
      for(int j = ja; j <= jb; ++j)
        for(int i = ia; i <= ib; ++i) m_faces[std::size_t(count[std::size_t(j) * m_nx + i]++)] = int(fi);
    }
  }

  int locate(double px, double py, std::array<double, 3>& w) const
  {
    const int ci = cell_x(px), cj = cell_y(py);
    int best = -1;
    double best_min = -std::numeric_limits<double>::infinity();
    std::array<double, 3> bw = { 1. / 3., 1. / 3., 1. / 3. };
    for(int r = 0; r <= (std::max)(m_nx, m_ny); ++r)
    {
      for(int j = cj - r; j <= cj + r; ++j)
        for(int i = ci - r; i <= ci + r; ++i)
        {
          if(i < 0 || j < 0 || i >= m_nx || j >= m_ny) continue;
          if((std::max)(std::abs(i - ci), std::abs(j - cj)) != r) continue; // the ring only
          const std::size_t c = std::size_t(j) * m_nx + i;
          for(int p = m_start[c]; p < m_start[c + 1]; ++p)
          {
            std::array<double, 3> b;
            if(!barycentric(m_xy[std::size_t(m_faces[std::size_t(p)])], px, py, b)) continue;
            const double mn = (std::min)({ b[0], b[1], b[2] });
            if(mn > best_min)
            {
              best_min = mn;
              best = m_faces[std::size_t(p)];
              bw = b;
            }
          }
        }
      // inside a face, or the ring beyond which no face can be less outside than the best one (two rings on)
      if(best >= 0 && (best_min >= -1e-12 || r >= 2)) break;
    }
    if(best_min < 0.)
    {
      double s = 0.;
      for(double& b : bw) { b = (std::max)(0., b); s += b; }
      for(double& b : bw) b = s > 0. ? b / s : 1. / 3.;
    }
    w = bw;
    return best;
  }

private:
  int cell_x(double x) const { return (std::min)(m_nx - 1, (std::max)(0, int((x - m_x0) / m_cell))); }
  int cell_y(double y) const { return (std::min)(m_ny - 1, (std::max)(0, int((y - m_y0) / m_cell))); }
  static bool barycentric(const std::array<double, 6>& f, double px, double py, std::array<double, 3>& b)
  {
    const double ax = f[2] - f[0], ay = f[3] - f[1], bx = f[4] - f[0], by = f[5] - f[1];
    const double det = ax * by - ay * bx;
    if(det == 0.) return false;
    const double qx = px - f[0], qy = py - f[1];
    b[1] = (qx * by - qy * bx) / det;
    b[2] = (ax * qy - ay * qx) / det;
    b[0] = 1. - b[1] - b[2];
    return true;
  }
  const std::vector<std::array<double, 6> >& m_xy;
  double m_x0, m_y0, m_cell;
  int m_nx, m_ny;
  std::vector<int> m_start, m_faces;
};

// the corners of each face (source(h), target(h), target(next(h)), h = halfedge(f)) in the gauge frame's coordinates
template <class TM, class VPM, class FaceVector>
std::vector<std::array<double, 6> > planar_face_coordinates(const TM& tm, const VPM& vpm, const Cr_mesh_data& d,
                                                            const FaceVector& faces_v)
{
  const std::array<Vec3, 2> g = planar_gauge_axes(d);
  std::vector<std::array<double, 6> > xy;
  xy.reserve(faces_v.size());
  for(const auto f : faces_v)
  {
    const auto h0 = halfedge(f, tm);
    const Vec3 p[3] = { to_vec3(get(vpm, source(h0, tm))), to_vec3(get(vpm, target(h0, tm))),
                        to_vec3(get(vpm, target(next(h0, tm), tm))) };
    xy.push_back({{ p[0].dot(g[0]), p[0].dot(g[1]), p[1].dot(g[0]), p[1].dot(g[1]), p[2].dot(g[0]), p[2].dot(g[1]) }});
  }
  return xy;
}

// One coarse mesh of the continuation: the triangulation, its CR data, alignment, midpoints and face coordinates.
struct Planar_stage_mesh
{
  typedef CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3> Mesh;
  Mesh mesh;
  Cr_mesh_data d;
  std::vector<char> fixed;
  std::vector<double> penalty;
  std::vector<std::complex<double> > target;
  std::vector<double> midpoints;
  std::vector<std::array<double, 6> > face_xy;

  // false when the border cannot be triangulated at that size (the stage then runs on the input mesh)
  bool build(const std::vector<std::vector<std::array<double, 2> > >& loops, double mean_edge, double corner_angle,
             bool strong, double beta)
  {
    typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_2 Point_2;
    // Mesh_2's size bound is the longest edge: its meshes' mean edge length is about 0.68 of it
    const double size = mean_edge / 0.68;
    std::vector<std::vector<Point_2> > polylines;
    for(const auto& loop : loops)
    {
      std::vector<Point_2> pl;
      for(const auto& p : resample_loop(loop, size, corner_angle)) pl.push_back(Point_2(p[0], p[1]));
      polylines.push_back(pl);
    }
    try { triangulate_planar_domain(polylines, mesh, parameters::target_edge_length(size)); }
    catch(const Invalid_input&) { return false; }
    if(num_faces(mesh) == 0) return false;
    d = build_cr_mesh_data(mesh, mesh.points());
    if(!d.planar) return false;
    fixed.assign(d.n_edges, 0);
    penalty.assign(d.n_edges, 0.);
    target.assign(d.n_edges, 0.);
    for(std::size_t i = 0; i < d.n_edges; ++i)
    {
      if(!d.edge_on_border[i]) continue;
      target[i] = std::polar(1., 4. * d.edge_gauge_angle[i]);
      if(strong) fixed[i] = 1;
      else penalty[i] = beta * d.edge_length[i];
    }
    midpoints = planar_edge_midpoints(mesh, mesh.points(), d);
    face_xy.clear();
    for(const auto f : faces(mesh))
    {
      const auto h0 = halfedge(f, mesh);
      const auto& p0 = mesh.point(CGAL::source(h0, mesh));
      const auto& p1 = mesh.point(CGAL::target(h0, mesh));
      const auto& p2 = mesh.point(CGAL::target(CGAL::next(h0, mesh), mesh));
      face_xy.push_back({{ p0.x(), p0.y(), p1.x(), p1.y(), p2.x(), p2.y() }});
    }
    return true;
  }
};

// x_dst (interleaved, all edges of the destination) from the field x_src of a planar mesh (face coordinates and
// edges) by CR interpolation at the destination's edge midpoints; the fixed destination edges get their targets.
inline void transfer_planar_field(const std::vector<std::array<double, 6> >& src_xy,
                                  const std::vector<std::array<std::size_t, 3> >& src_face_edges,
                                  const Eigen::VectorXd& x_src, const std::vector<double>& dst_midpoints,
                                  const std::vector<char>& dst_fixed,
                                  const std::vector<std::complex<double> >& dst_target, Eigen::VectorXd& x_dst)
{
  const Planar_face_locator locator(src_xy);
  const std::size_t n = dst_fixed.size();
  x_dst.resize(Eigen::Index(2 * n));
  for(std::size_t e = 0; e < n; ++e)
  {
    if(dst_fixed[e]) { x_dst[2 * e] = dst_target[e].real(); x_dst[2 * e + 1] = dst_target[e].imag(); continue; }
    std::array<double, 3> w;
    const int f = locator.locate(dst_midpoints[2 * e], dst_midpoints[2 * e + 1], w);
    const std::array<std::size_t, 3>& fe = src_face_edges[std::size_t(f)];
    const double c0 = 1. - 2. * w[2], c1 = 1. - 2. * w[0], c2 = 1. - 2. * w[1];
    for(int comp = 0; comp < 2; ++comp)
      x_dst[2 * e + comp] = c0 * x_src[2 * fe[0] + comp] + c1 * x_src[2 * fe[1] + comp] + c2 * x_src[2 * fe[2] + comp];
  }
}

// ---- a continuation stage on a coarser mesh (curved surfaces) -----------------------------------------------------
// The geometry a field is interpolated from: per face its corners in CR order (source(h), target(h), target(next(h)),
// h = halfedge(f)) and its edges (indices of the field's unknowns), per edge the direction of halfedge(e) and its
// gauge angle psi_e (0 on curved surfaces: the gauge frame is the edge's own).
struct Field_source_geometry
{
  std::vector<std::array<Vec3, 3> > face_points;
  const std::vector<std::array<std::size_t, 3> >* face_edges = nullptr;
  std::vector<Vec3> edge_dir;
  const std::vector<double>* edge_gauge_angle = nullptr;
};

// Where a field is interpolated to: per edge its midpoint, the direction of halfedge(e), the unit normal of the
// tangent plane (mean of its faces' normals) and psi_e.
struct Field_target_geometry
{
  std::vector<Vec3> midpoint, edge_dir, normal;
  const std::vector<double>* edge_gauge_angle = nullptr;
};

template <class TM, class VPM, class EdgeVector, class FaceVector>
void field_geometry(const TM& tm, const VPM& vpm, const EdgeVector& edges_v, const FaceVector& faces_v,
                    const Cr_mesh_data& d, Field_source_geometry* src, Field_target_geometry* dst)
{
  std::vector<Vec3> dir(edges_v.size()), mid(edges_v.size()), nrm(edges_v.size(), Vec3::Zero());
  for(std::size_t i = 0; i < edges_v.size(); ++i)
  {
    const auto h = halfedge(edges_v[i], tm);
    const Vec3 a = to_vec3(get(vpm, source(h, tm))), b = to_vec3(get(vpm, target(h, tm)));
    dir[i] = (b - a).normalized();
    mid[i] = 0.5 * (a + b);
  }
  if(src)
  {
    src->face_points.resize(faces_v.size());
    src->face_edges = &d.face_edges;
    src->edge_gauge_angle = &d.edge_gauge_angle;
  }
  for(std::size_t f = 0; f < faces_v.size(); ++f)
  {
    const auto h0 = halfedge(faces_v[f], tm);
    const std::array<Vec3, 3> p = {{ to_vec3(get(vpm, source(h0, tm))), to_vec3(get(vpm, target(h0, tm))),
                                     to_vec3(get(vpm, target(next(h0, tm), tm))) }};
    if(src) src->face_points[f] = p;
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    if(len > 0.)
      for(int k = 0; k < 3; ++k) nrm[d.face_edges[f][k]] += n / len;
  }
  if(src) src->edge_dir = dir;
  if(dst)
  {
    for(Vec3& n : nrm) { const double len = n.norm(); if(len > 0.) n /= len; }
    dst->midpoint.swap(mid);
    dst->edge_dir.swap(dir);
    dst->normal.swap(nrm);
    dst->edge_gauge_angle = &d.edge_gauge_angle;
  }
}

// x_dst (interleaved, gauge frames) from the field x_src: each free destination edge's midpoint is projected on the
// closest point of the source (AABB tree of its triangles), the field is CR-interpolated there in the frame of that
// face, turned into a 3D tangent direction (a branch at angle arg(U)/4 from the face's x axis) and magnitude |U|,
// and re-expressed in the destination edge's frame (the branch projected on its tangent plane): w = |U| e^{4i theta}.
// A field that is the same cross in space (constant on a planar mesh) or linear in one frame is reproduced exactly
// when both meshes lie in one plane. Fixed destination edges get their targets.
inline void transfer_surface_field(const Field_source_geometry& src, const Eigen::VectorXd& x_src,
                                   const Field_target_geometry& dst, const std::vector<char>& dst_fixed,
                                   const std::vector<std::complex<double> >& dst_target, Eigen::VectorXd& x_dst)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel EK;
  typedef std::vector<EK::Triangle_3>::const_iterator Iterator;
  typedef CGAL::AABB_triangle_primitive<EK, Iterator> Primitive;
  typedef CGAL::AABB_traits<EK, Primitive> Traits;
  typedef CGAL::AABB_tree<Traits> Tree;
  std::vector<EK::Triangle_3> triangles;
  triangles.reserve(src.face_points.size());
  auto pt = [](const Vec3& v) { return EK::Point_3(v.x(), v.y(), v.z()); };
  for(const auto& p : src.face_points) triangles.push_back(EK::Triangle_3(pt(p[0]), pt(p[1]), pt(p[2])));
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  const std::size_t n = dst_fixed.size();
  x_dst.resize(Eigen::Index(2 * n));
  for(std::size_t e = 0; e < n; ++e)
  {
    if(dst_fixed[e]) { x_dst[2 * e] = dst_target[e].real(); x_dst[2 * e + 1] = dst_target[e].imag(); continue; }
    const auto hit = tree.closest_point_and_primitive(pt(dst.midpoint[e]));
    const std::size_t f = std::size_t(hit.second - triangles.begin());
    const std::array<Vec3, 3>& p = src.face_points[f];
    // the face frame (x along its first edge) and the barycentric coordinates of the closest point
    Frame3 fr;
    fr.x = (p[1] - p[0]).normalized();
    fr.n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    fr.y = fr.n.cross(fr.x);
    const Vec3 q = to_vec3(hit.first) - p[0], a = p[1] - p[0], b = p[2] - p[0];
    const double aa = a.dot(a), ab = a.dot(b), bb = b.dot(b), qa = q.dot(a), qb = q.dot(b), det = aa * bb - ab * ab;
    std::array<double, 3> w = {{ 1. / 3., 1. / 3., 1. / 3. }};
    if(det > 0.)
    {
      w[1] = (qa * bb - qb * ab) / det;
      w[2] = (qb * aa - qa * ab) / det;
      w[0] = 1. - w[1] - w[2];
    }
    std::array<std::complex<double>, 3> U;
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t i = (*src.face_edges)[f][std::size_t(k)];
      const std::complex<double> wi(x_src[2 * i], x_src[2 * i + 1]);
      U[std::size_t(k)] = wi * std::polar(1., 4. * (fr.angle(src.edge_dir[i]) - (*src.edge_gauge_angle)[i]));
    }
    const std::complex<double> u = cr_interpolate(U, w);
    const double theta = std::arg(u) / 4.;
    const Vec3 v = std::cos(theta) * fr.x + std::sin(theta) * fr.y;
    const Vec3& t = dst.edge_dir[e];
    const Vec3 y = dst.normal[e].cross(t);
    const double phi = std::atan2(v.dot(y), v.dot(t)) + (*dst.edge_gauge_angle)[e];
    const std::complex<double> r = std::polar(std::abs(u), 4. * phi);
    x_dst[2 * e] = r.real();
    x_dst[2 * e + 1] = r.imag();
  }
}

// A coarser copy of a curved surface for the first continuation stage: PMP::isotropic_remeshing() to a target edge
// length, the aligned edges (border, sharp, constrained) kept as constrained polylines (split or collapsed along
// themselves) with their corners fixed; the copy's own CR data, alignment and interpolation geometry.
struct Surface_stage_mesh
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel EK;
  typedef CGAL::Surface_mesh<EK::Point_3> Mesh;
  Mesh mesh;
  Cr_mesh_data d;
  std::vector<char> fixed;
  std::vector<double> penalty;
  std::vector<std::complex<double> > fixed_value; // the aligned edges' values (u = 1 in their frames)
  Field_source_geometry src_geometry;
  Field_target_geometry dst_geometry;

  // false when the copy cannot be made or remeshed (the stage then runs on the input mesh)
  template <class TM, class VPM, class EdgeVector, class FaceVector>
  bool build(const TM& tm, const VPM& vpm, const EdgeVector& edges_v, const FaceVector& faces_v,
             const std::vector<char>& aligned, double target_edge, int iterations, double corner_angle, bool strong,
             double beta)
  {
    typedef Mesh::Vertex_index Vertex;
    auto vmap = get(CGAL::dynamic_vertex_property_t<Vertex>(), tm);
    for(const auto v : vertices(tm))
    {
      const Vec3 p = to_vec3(get(vpm, v));
      put(vmap, v, mesh.add_vertex(EK::Point_3(p.x(), p.y(), p.z())));
    }
    for(const auto f : faces_v)
    {
      const auto h = halfedge(f, tm);
      if(mesh.add_face(get(vmap, source(h, tm)), get(vmap, target(h, tm)), get(vmap, target(next(h, tm), tm))) ==
         Mesh::null_face())
        return false;
    }
    auto ecm = mesh.add_property_map<Mesh::Edge_index, bool>("e:cfqm_aligned", false).first;
    for(std::size_t i = 0; i < edges_v.size(); ++i)
    {
      if(!aligned[i]) continue;
      const auto h = halfedge(edges_v[i], tm);
      const Mesh::Halfedge_index hm = mesh.halfedge(get(vmap, source(h, tm)), get(vmap, target(h, tm)));
      if(hm == Mesh::null_halfedge()) return false;
      put(ecm, mesh.edge(hm), true);
    }
    // corners of the aligned polylines: an end or a branching, or a turn by more than corner_angle
    auto vcm = mesh.add_property_map<Vertex, bool>("v:cfqm_corner", false).first;
    const double cos_limit = std::cos(corner_angle * CGAL_PI / 180.);
    for(const Vertex v : mesh.vertices())
    {
      std::vector<Vec3> dirs;
      for(const auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
        if(get(ecm, mesh.edge(h)))
          dirs.push_back((to_vec3(mesh.point(mesh.source(h))) - to_vec3(mesh.point(v))).normalized());
      if(dirs.empty()) continue;
      if(dirs.size() != 2 || -dirs[0].dot(dirs[1]) < cos_limit) put(vcm, v, true);
    }
    try
    {
      CGAL::Polygon_mesh_processing::isotropic_remeshing(
        faces(mesh), target_edge, mesh,
        CGAL::parameters::number_of_iterations(iterations).edge_is_constrained_map(ecm).vertex_is_constrained_map(vcm)
          .protect_constraints(false));
    }
    catch(const std::exception&) { return false; }
    mesh.collect_garbage();
    if(num_faces(mesh) == 0 || !CGAL::is_triangle_mesh(mesh)) return false;
    d = build_cr_mesh_data(mesh, mesh.points());
    fixed.assign(d.n_edges, 0);
    penalty.assign(d.n_edges, 0.);
    fixed_value.assign(d.n_edges, 0.);
    std::size_t i = 0;
    for(const auto e : mesh.edges())
    {
      if(d.edge_on_border[i] || get(ecm, e))
      {
        fixed_value[i] = std::polar(1., 4. * d.edge_gauge_angle[i]);
        if(strong) fixed[i] = 1;
        else penalty[i] = beta * d.edge_length[i];
      }
      ++i;
    }
    const std::vector<Mesh::Edge_index> ev(mesh.edges().begin(), mesh.edges().end());
    const std::vector<Mesh::Face_index> fv(mesh.faces().begin(), mesh.faces().end());
    field_geometry(mesh, mesh.points(), ev, fv, d, &src_geometry, &dst_geometry);
    return true;
  }
};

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

namespace internal {

// compute_cross_field() with the options of its planar continuation (tests compare coarse and fine-only stages)
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters>
Cross_field_result compute_cross_field_impl(const TriangleMesh& tm, EdgeCrossMap cross_field, const NamedParameters& np,
                                            const Planar_continuation_options& copt)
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
  // the verbose log's times: wall clock since the start, and the process's CPU time (steadier on shared cores)
  const std::clock_t c_start = std::clock();
  auto when = [&]() {
    return std::to_string(elapsed()) + " s (CPU " + std::to_string(double(std::clock() - c_start) / CLOCKS_PER_SEC) + " s)";
  };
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
  // the settling stage of large surfaces (Planar_continuation_options::surface_settle_budget) takes at most half of
  // max_iterations
  const int settle_budget = (std::min)(copt.surface_settle_budget, (std::max)(stage_budget, max_iterations / 2));
  auto log_stage = [&](double e, const Gl_report& r, const char* where) {
    if(verbose)
      std::cerr << "[cross field] continuation stage eps = " << e << where << ": " << r.iterations << " Newton steps, "
                << r.factorizations << " factorisations (" << r.factor_seconds << " s), " << r.cg_iterations
                << " CG iterations (" << r.cg_seconds << " s), line search " << r.line_search_seconds << " s, done at "
                << when() << "\n";
  };
  // planar: the edge midpoints in the plane, from which the solver builds the singularities' translation modes
  // (and the coarse stages' field is interpolated)
  const std::vector<double> midpoints = d.planar ? planar_edge_midpoints(tm, vpm, d) : std::vector<double>();

  // planar: the real CR Laplacian K, the operator of each component (half the memory of the
  // interleaved real form of A); the solver takes A over (on planar meshes it keeps only its free block)
  Sp_matrix A = d.planar ? cr_laplacian(d) : real_connection_laplacian(d);
  Ginzburg_landau_solver solver(A, d.edge_mass, fixed, penalty, target, eps, d.planar);
  if(d.planar) solver.set_planar_geometry(d.face_edges, midpoints);
  {
    // only on large surfaces (as the settling stage): the complex factor's rounding differs from the real form's, and
    // the separatrices of small surfaces are sensitive to it (test_blocks' cat_head decomposition)
    Gl_general_options go = solver.general_options();
    go.complex_start = copt.complex_start && faces_v.size() >= copt.surface_settle_min_faces;
    solver.set_general_options(go);
  }
  if(verbose) std::cerr << "[cross field] setup done at " << when() << "\n";

  // Large planar meshes: the first stages on coarser meshes (Planar_continuation_options), each a Mesh_2
  // triangulation of the border at a mean edge length edge_ratio eps_k, the field interpolated from each to the next
  // and finally to the input mesh; only border edges may be aligned there (no constrained interior edge).
  bool use_coarse = d.planar && max_iterations > 0 && faces_v.size() >= copt.min_faces && !stages.empty() &&
                    copt.edge_ratio * stages.front() >= copt.min_coarsening * d.mean_edge_length;
  for(std::size_t i = 0; use_coarse && i < d.n_edges; ++i)
    if(aligned[i] && !d.edge_on_border[i]) use_coarse = false;
  std::size_t first_fine_stage = 0;
  Eigen::VectorXd x;
  if(!use_coarse || copt.fine_start) x = solver.initial_guess(verbose);
  if(verbose) std::cerr << "[cross field] initial guess done at " << when() << "\n";
  bool transferred = false;
  if(use_coarse)
  {
    const std::vector<std::vector<std::array<double, 2> > > loops = planar_border_loops(tm, vpm, d);
    std::unique_ptr<Planar_stage_mesh> prev;
    Eigen::VectorXd xc;
    for(std::size_t k = 0; k < stages.size(); ++k)
    {
      const double e = stages[k];
      if(copt.edge_ratio * e < copt.min_coarsening * d.mean_edge_length) break;
      std::unique_ptr<Planar_stage_mesh> cur(new Planar_stage_mesh());
      if(!cur->build(loops, copt.edge_ratio * e, copt.corner_angle, bc == Boundary_condition::STRONG, beta)) break;
      Eigen::VectorXd xs;
      if(prev) transfer_planar_field(prev->face_xy, prev->d.face_edges, xc, cur->midpoints, cur->fixed, cur->target, xs);
      else if(copt.fine_start)
      {
        solver.set_epsilon(e);
        solver.mbo_smoothing(x, 20, 10. * e * e);
        solver.release_factors();
        transfer_planar_field(planar_face_coordinates(tm, vpm, d, faces_v), d.face_edges, x, cur->midpoints, cur->fixed,
                              cur->target, xs);
      }
      Sp_matrix Ac = cr_laplacian(cur->d);
      Ginzburg_landau_solver cs(Ac, cur->d.edge_mass, cur->fixed, cur->penalty, cur->target, e, true);
      cs.set_planar_geometry(cur->d.face_edges, cur->midpoints);
      Gl_planar_options o = cs.planar_options();
      o.coarse_correction = false;
      cs.set_planar_options(o);
      if(!prev && !copt.fine_start) xs = cs.initial_guess(verbose);
      if((!prev && !copt.fine_start) || (prev && copt.smooth_transferred)) cs.mbo_smoothing(xs, 20, 10. * e * e);
      const Gl_report r = cs.newton(xs, stage_budget, 1e-4, verbose);
      stage_iterations += r.iterations;
      if(verbose) std::cerr << "[cross field] coarse mesh: " << cur->d.n_faces << " faces, mean edge " << cur->d.mean_edge_length << "\n";
      log_stage(e, r, " (coarse mesh)");
      xc.swap(xs);
      prev.swap(cur);
      first_fine_stage = k + 1;
    }
    if(prev)
    {
      transfer_planar_field(prev->face_xy, prev->d.face_edges, xc, midpoints, fixed, target, x);
      transferred = true;
    }
    else if(x.size() == 0)
      x = solver.initial_guess(verbose);
  }

  // Large curved surfaces: the first stage (the settling one, see Planar_continuation_options) on a coarser copy made
  // by isotropic remeshing at edge_ratio eps_0, the field interpolated to it after the input mesh's smoothing at eps_0
  // and back after its solve; on any failure the stage runs on the input mesh.
  if(!d.planar && max_iterations > 0 && copt.surface_coarse && !stages.empty() &&
     faces_v.size() >= copt.surface_settle_min_faces &&
     copt.edge_ratio * stages.front() >= copt.min_coarsening * d.mean_edge_length)
  {
    const double e = stages.front();
    Surface_stage_mesh sm;
    if(sm.build(tm, vpm, edges_v, faces_v, aligned, copt.edge_ratio * e, copt.surface_remesh_iterations,
                copt.corner_angle, bc == Boundary_condition::STRONG, beta))
    {
      if(verbose)
        std::cerr << "[cross field] coarse surface: " << sm.d.n_faces << " faces, mean edge " << sm.d.mean_edge_length
                  << ", built at " << when() << "\n";
      Field_source_geometry fine_source;
      Field_target_geometry fine_destination;
      field_geometry(tm, vpm, edges_v, faces_v, d, &fine_source, &fine_destination);
      solver.set_epsilon(e);
      solver.mbo_smoothing(x, 20, 10. * e * e);
      Eigen::VectorXd xs;
      transfer_surface_field(fine_source, x, sm.dst_geometry, sm.fixed, sm.fixed_value, xs);
      Sp_matrix Ac = real_connection_laplacian(sm.d);
      Ginzburg_landau_solver cs(Ac, sm.d.edge_mass, sm.fixed, sm.penalty, sm.fixed_value, e, false);
      {
        Gl_general_options go = cs.general_options();
        go.complex_start = copt.complex_start;
        cs.set_general_options(go);
      }
      const Gl_report r = cs.newton(xs, settle_budget, copt.surface_settle_tolerance, verbose);
      stage_iterations += r.iterations;
      log_stage(e, r, " (coarse surface)");
      transfer_surface_field(sm.src_geometry, xs, fine_destination, fixed, target, x);
      transferred = true;
      first_fine_stage = 1;
    }
    else if(verbose)
      std::cerr << "[cross field] coarse surface failed: the first stage on the input mesh\n";
  }

  // the coarse correction of the planar preconditioner (the singularities' translation modes) only in the final
  // solve: in the loose stages its set-up costs more than its fewer CG iterations save (30k disk: stages 193 -> 129
  // CG iterations, 0.96 -> 1.70 s), and their different ends moved the 100k disk's final minimum (-3e-5 in energy)
  Gl_planar_options planar_options = solver.planar_options();
  const bool coarse = planar_options.coarse_correction;
  planar_options.coarse_correction = false;
  solver.set_planar_options(planar_options);
  for(std::size_t k = first_fine_stage; k < stages.size(); ++k)
  {
    const double e = stages[k];
    solver.set_epsilon(e);
    if(!(transferred && k == first_fine_stage) || copt.smooth_transferred) solver.mbo_smoothing(x, 20, 10. * e * e);
    // large curved surfaces: the first stage settles the singularities' arrangement (see Planar_continuation_options)
    const bool settle = !d.planar && k == 0 && faces_v.size() >= copt.surface_settle_min_faces;
    const Gl_report r = solver.newton(x, settle ? settle_budget : stage_budget,
                                      settle ? copt.surface_settle_tolerance : 1e-4, verbose);
    stage_iterations += r.iterations;
    log_stage(e, r, "");
  }
  solver.set_epsilon(eps);
  planar_options.coarse_correction = coarse;
  solver.set_planar_options(planar_options);
  if(max_iterations > 0 && (stages.empty() || (first_fine_stage == stages.size() && copt.smooth_transferred)))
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
              << " s, done at " << when() << "\n";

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

} // namespace internal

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
 * normalisation that share one factorisation (on curved surfaces of 40000 faces or more the factorisations of the start
 * and the smoothing are of the complex n x n matrices themselves, not of their 2n x 2n real forms). On fine meshes (when \f$ 2\varepsilon \f$ is below
 * \f$ \sqrt{\text{area}}/20 \f$) the solve is preceded by a continuation: loose solves (relative residual
 * \f$ 10^{-4} \f$) at \f$ \varepsilon_k = 2^k\varepsilon \f$, from the largest such one down, because singularities travel
 * about one core size per Newton step (on the 118k-triangle disk: 42 steps instead of 170).
 * On planar meshes of at least 50000 faces, the stages whose \f$ \varepsilon_k \f$ is at least 3 times the mean edge
 * length run on coarser meshes: a Mesh_2 triangulation of the border, resampled with its corners kept, at a mean edge
 * length of \f$ \varepsilon_k/2 \f$; the field goes from each mesh to the next by Crouzeix–Raviart interpolation at the
 * next mesh's edge midpoints. The naive start and the first smoothing, the last stages and the final solve stay on the
 * input mesh (only border edges may then be aligned: with constrained interior edges every stage runs on the input mesh).
 * On curved surfaces of at least 40000 faces, the first (largest) stage is solved to a relative residual of
 * \f$ 10^{-6} \f$ (at most 80 Newton steps), so that the singularities settle into their arrangement with large
 * cores, on a copy of the surface made by isotropic remeshing at a mean edge length of \f$ \varepsilon_k/2 \f$ (border, sharp
 * and constrained edges kept as constrained polylines); the field goes to the copy and back by closest-point
 * projection, Crouzeix–Raviart interpolation in the face found, and the cross re-expressed in each edge's frame.
 * If the copy cannot be made, that stage runs on the input mesh.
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
 *                           bench sphere and torus need 69 and 65, the 47k-triangle sphere 115 (their singularities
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
  return internal::compute_cross_field_impl(tm, cross_field, np, internal::Planar_continuation_options());
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_CROSS_FIELD_H
