// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_WINSLOW_SMOOTHING_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_WINSLOW_SMOOTHING_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/block_meshing.h>
#include <CGAL/Cross_field_quad_meshing/quality.h>
#include <CGAL/Cross_field_quad_meshing/internal/winslow_operator.h>
#include <CGAL/Cross_field_quad_meshing/internal/angle_smoothing.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief what `winslow_smoothing()` did.
 */
struct Winslow_result
{
  int iterations = 0;            ///< Picard iterations accepted
  bool converged = false;        ///< the last accepted step moved no vertex by more than `tolerance * h`
  int relaxed_steps = 0;         ///< accepted steps that had to be shortened (\f$ \alpha < 1 \f$) to keep every quad valid
  bool stopped_by_validity = false; ///< stopped because even a short step made a quad invalid
  double last_displacement = 0.; ///< largest vertex move of the last accepted step, relative to `h`
  std::size_t invalid_before = 0, invalid_after = 0; ///< quads with a non-positive corner, before and after
  std::size_t free_vertices = 0; ///< unknowns of the linear systems
  int factorizations = 0;        ///< sparse LU factorisations (the others were solved by BiCGSTAB, preconditioned by the last LU)
  int krylov_iterations = 0;     ///< BiCGSTAB iterations, x and y systems together
};

namespace internal {
namespace winslow {

// the planar validity test (a corner's cross product clearly positive) is the corner-angle smoother's
using internal::angle_smoothing::corner_is_valid;
using internal::angle_smoothing::quad_is_valid;

// number of quads with a corner whose cross product is not clearly positive
inline std::size_t count_invalid(const std::vector<std::array<double, 2> >& x,
                                 const std::vector<std::array<std::size_t, 4> >& quads)
{
  std::size_t bad = 0;
  for(const auto& q : quads)
    if(!quad_is_valid(x, q)) ++bad;
  return bad;
}

// Preconditioner (Eigen's IterativeSolver interface) that applies the LU factors of an earlier Picard
// matrix: the metric terms change little between iterations, so BiCGSTAB on the new matrix converges in a
// few iterations, each far cheaper than a new factorisation.
class Earlier_lu_preconditioner
{
public:
  typedef Eigen::SparseMatrix<double> Matrix;
  Earlier_lu_preconditioner() {}
  template <class M> explicit Earlier_lu_preconditioner(const M&) {}
  typedef Eigen::SparseLU<Matrix> LU;
  void set_factors(const LU* lu) { m_lu = lu; }
  template <class M> Earlier_lu_preconditioner& analyzePattern(const M&) { return *this; }
  template <class M> Earlier_lu_preconditioner& factorize(const M&) { return *this; }
  template <class M> Earlier_lu_preconditioner& compute(const M&) { return *this; }
  template <class R> Eigen::VectorXd solve(const R& b) const { return m_lu->solve(b); }
  Eigen::ComputationInfo info() { return m_lu ? Eigen::Success : Eigen::InvalidInput; }

private:
  const LU* m_lu = nullptr;
};

inline double mean_edge_length(const Planar_quad_mesh& m)
{
  double s = 0.;
  std::size_t n = 0;
  for(const auto& q : m.quads)
    for(int k = 0; k < 4; ++k)
    {
      const auto& a = m.points[q[k]];
      const auto& b = m.points[q[(k + 1) % 4]];
      s += std::hypot(a[0] - b[0], a[1] - b[1]);
      ++n;
    }
  return n ? s / double(n) : 0.;
}

} // namespace winslow
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief smooths the interior vertices of a planar quad mesh with the Winslow equations
 * (paper §8.2 and Appendix A, after Knupp 1999), by Picard iterations (Algorithm 3).
 *
 * At every iteration \f$ k \f$, the metric terms \f$ G_{11}, G_{12}, G_{22} \f$ of each interior vertex are
 * frozen from the current positions (eq. 21), and the linear system \f$ D^k x^{k+1} = 0 \f$ (eq. 20) is
 * solved for all interior vertices at once (Eigen `SparseLU`; the x and y systems share the matrix). The
 * finite differences follow eq. 22 for valence 4 (edge neighbours for \f$ D_\xi, D_\eta, D_{\xi\xi},
 * D_{\eta\eta} \f$, diagonal neighbours for \f$ D_{\xi\eta} \f$) and eq. 23 otherwise, with the 6 edge and
 * diagonal neighbours of a valence-3 vertex (taken in ring order, alternating) and the edge neighbours of a
 * vertex of valence 5 or more. Each row is scaled by \f$ 1/(G_{11} + G_{22}) \f$.
 *
 * <b>Boundary vertices are fixed</b> (the vertices marked `fixed`: on an edge of a single quad), so they stay
 * on the input boundary.
 *
 * <b>Validity.</b> The step is \f$ x \leftarrow x + \alpha (x^{k+1} - x) \f$, with \f$ \alpha = 1 \f$ halved (down to
 * 1/64) until no more quads have a non-positive corner than before the step; if no such \f$ \alpha \f$ exists the
 * iterations stop and the mesh is left as it was. Hence a valid mesh stays valid, and an initially folded
 * TFI mesh never gets more folded quads.
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{smoothing_iterations}
 *     \cgalParamDescription{maximal number of Picard iterations}
 *     \cgalParamType{int}
 *     \cgalParamDefault{30}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{smoothing_tolerance}
 *     \cgalParamDescription{the iterations stop when no vertex moved by more than this times the mean edge length}
 *     \cgalParamType{double}
 *     \cgalParamDefault{1e-4}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 */
template <class NamedParameters = parameters::Default_named_parameters>
Winslow_result winslow_smoothing(Planar_quad_mesh& m, const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  namespace W = internal::winslow;
  const int max_iterations = choose_parameter(get_parameter(np, internal_np::smoothing_iterations), 30);
  const double tol = choose_parameter(get_parameter(np, internal_np::smoothing_tolerance), 1e-4);
  if(max_iterations < 0 || !(tol >= 0.))
    throw Invalid_input("winslow_smoothing: smoothing_iterations and smoothing_tolerance must be non-negative");

  Winslow_result res;
  const std::size_t nv = m.points.size();
  if(m.fixed.size() != nv) internal::block_meshing::mark_boundary(m);
  res.invalid_before = res.invalid_after = W::count_invalid(m.points, m.quads);
  const double h = W::mean_edge_length(m);
  if(nv == 0 || max_iterations == 0 || !(h > 0.)) return res;

  const std::vector<std::vector<std::size_t> > R = W::rings(nv, m.quads);
  std::vector<long> unknown(nv, -1);
  std::vector<std::vector<W::Stencil_entry> > S(nv);
  std::vector<std::size_t> free_list;
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(m.fixed[v] || R[v].size() < 6) continue; // boundary, or not a closed ring of 3+ quads
    S[v] = W::stencil(R[v]);
    unknown[v] = long(free_list.size());
    free_list.push_back(v);
  }
  const long n = long(free_list.size());
  res.free_vertices = std::size_t(n);
  if(n == 0) return res;

  typedef Eigen::SparseMatrix<double> SpMat;
  W::Earlier_lu_preconditioner::LU solver;
  bool factored = false; // solver holds the analysis and the LU of an earlier iteration's matrix
  Eigen::BiCGSTAB<SpMat, W::Earlier_lu_preconditioner> iterative;
  iterative.preconditioner().set_factors(&solver);
  // relative residual: 1e-8 at the default displacement tolerance (the meshes then agree with direct solves to
  // about 1e-8 h), tighter with a tighter tolerance so that convergence is never declared on solver noise
  iterative.setTolerance((std::min)(1e-8, 1e-4 * tol));
  iterative.setMaxIterations(20);
  // the pattern (a row per unknown: its diagonal and its stencil's unknowns), assembled once; slot[k] is the
  // position in A's values of the k-th stencil entry of the unknowns in order (-1 for a fixed vertex), dslot[i]
  // that of the diagonal of row i. Each iteration writes the values in place, in the order the entries were
  // summed into triplets before (the same values to the bit).
  SpMat A(n, n);
  std::vector<int> slot, dslot(static_cast<std::size_t>(n));
  {
    std::vector<Eigen::Triplet<double> > trip;
    for(long i = 0; i < n; ++i)
    {
      trip.push_back(Eigen::Triplet<double>(i, i, 0.));
      for(const auto& e : S[free_list[std::size_t(i)]])
        if(unknown[e.vertex] >= 0) trip.push_back(Eigen::Triplet<double>(i, unknown[e.vertex], 0.));
    }
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    auto position = [&](long r, long c) {
      return int(std::lower_bound(inner + outer[c], inner + outer[c + 1], int(r)) - inner);
    };
    for(long i = 0; i < n; ++i)
    {
      dslot[std::size_t(i)] = position(i, i);
      for(const auto& e : S[free_list[std::size_t(i)]])
        slot.push_back(unknown[e.vertex] >= 0 ? position(i, unknown[e.vertex]) : -1);
    }
  }
  double* val = A.valuePtr();
  for(int it = 0; it < max_iterations; ++it)
  {
    std::fill(val, val + A.nonZeros(), 0.);
    const int* sl = slot.data();
    Eigen::VectorXd bx = Eigen::VectorXd::Zero(n), by = Eigen::VectorXd::Zero(n);
    for(long i = 0; i < n; ++i)
    {
      const std::size_t v = free_list[std::size_t(i)];
      const auto& xn = m.points[v];
      double dxi[2] = {0., 0.}, deta[2] = {0., 0.};
      for(const auto& e : S[v])
        for(int c = 0; c < 2; ++c)
        {
          dxi[c] += e.xi * (m.points[e.vertex][c] - xn[c]);
          deta[c] += e.eta * (m.points[e.vertex][c] - xn[c]);
        }
      const double g11 = dxi[0] * dxi[0] + dxi[1] * dxi[1];
      const double g12 = dxi[0] * deta[0] + dxi[1] * deta[1];
      const double g22 = deta[0] * deta[0] + deta[1] * deta[1];
      const double scale = g11 + g22 > 0. ? 1. / (g11 + g22) : 1.;
      double diag = 0.;
      const int* row_slots = sl;
      for(const auto& e : S[v])
      {
        const double c = scale * (g22 * e.xixi - 2. * g12 * e.xieta + g11 * e.etaeta);
        diag -= c;
        if(*sl >= 0) val[*sl] += c;
        else { bx[i] -= c * m.points[e.vertex][0]; by[i] -= c * m.points[e.vertex][1]; }
        ++sl;
      }
      if(std::abs(diag) < 1e-14)
      { // degenerate metric: keep the vertex where it is
        diag = 1.;
        for(std::size_t k = 0; k < S[v].size(); ++k)
          if(row_slots[k] >= 0 && unknown[S[v][k].vertex] != i) val[row_slots[k]] = 0.;
        bx[i] = xn[0]; by[i] = xn[1];
      }
      val[dslot[std::size_t(i)]] += diag;
    }
    // the solution is near the current positions: BiCGSTAB from there, preconditioned by the last LU;
    // a new factorisation when it does not converge
    Eigen::VectorXd X(n), Y(n);
    for(long i = 0; i < n; ++i) { X[i] = m.points[free_list[std::size_t(i)]][0]; Y[i] = m.points[free_list[std::size_t(i)]][1]; }
    bool solved = false;
    if(factored)
    {
      iterative.compute(A);
      X = iterative.solveWithGuess(bx, X);
      solved = iterative.info() == Eigen::Success;
      res.krylov_iterations += int(iterative.iterations());
      if(solved)
      {
        Y = iterative.solveWithGuess(by, Y);
        solved = iterative.info() == Eigen::Success;
        res.krylov_iterations += int(iterative.iterations());
      }
    }
    if(!solved)
    {
      if(!factored) solver.analyzePattern(A); // the pattern never changes
      solver.factorize(A);
      if(solver.info() != Eigen::Success) break;
      ++res.factorizations;
      factored = true;
      X = solver.solve(bx);
      Y = solver.solve(by);
      if(solver.info() != Eigen::Success) break;
    }
    if(!X.allFinite() || !Y.allFinite()) break;

    const std::size_t bad_before = W::count_invalid(m.points, m.quads);
    std::vector<std::array<double, 2> > trial = m.points;
    double alpha = 1.;
    bool accepted = false;
    for(; alpha >= 1. / 64.; alpha *= 0.5)
    {
      for(long i = 0; i < n; ++i)
      {
        const std::size_t v = free_list[std::size_t(i)];
        trial[v][0] = m.points[v][0] + alpha * (X[i] - m.points[v][0]);
        trial[v][1] = m.points[v][1] + alpha * (Y[i] - m.points[v][1]);
      }
      if(W::count_invalid(trial, m.quads) <= bad_before) { accepted = true; break; }
    }
    if(!accepted) { res.stopped_by_validity = true; break; }
    double move = 0.;
    for(long i = 0; i < n; ++i)
    {
      const std::size_t v = free_list[std::size_t(i)];
      move = (std::max)(move, std::hypot(trial[v][0] - m.points[v][0], trial[v][1] - m.points[v][1]));
    }
    m.points.swap(trial);
    ++res.iterations;
    if(alpha < 1.) ++res.relaxed_steps;
    res.last_displacement = move / h;
    if(move <= tol * h) { res.converged = true; break; }
  }
  res.invalid_after = W::count_invalid(m.points, m.quads);
  return res;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief what `optimize_corner_angles()` did.
 */
struct Angle_optimization_result
{
  int sweeps = 0;          ///< sweeps over the vertices
  std::size_t moves = 0;   ///< accepted vertex moves
};

namespace internal {
namespace winslow {

// min eta over a set of quads, and the sum over them of (largest angle deviation)^2 + 0.025 (sum of the
// squared deviations of the 4 corners); min = -1 if one is not valid
inline std::pair<double, double> local_quality(const std::vector<std::array<double, 2> >& x,
                                               const std::vector<std::array<std::size_t, 4> >& quads,
                                               const std::vector<std::size_t>& set)
{
  double mn = 1., dev = 0.;
  const double half_pi = 0.5 * CGAL_PI;
  for(std::size_t q : set)
  {
    double worst = 0.;
    for(int k = 0; k < 4; ++k)
    {
      const auto& a = x[quads[q][k]];
      const auto& n = x[quads[q][(k + 1) % 4]];
      const auto& b = x[quads[q][(k + 3) % 4]];
      const double ux = n[0] - a[0], uy = n[1] - a[1], vx = b[0] - a[0], vy = b[1] - a[1];
      if(!corner_is_valid(a, n, b)) return std::make_pair(-1., 0.);
      const double cr = ux * vy - uy * vx;
      // pi/2 - atan2(cr, dot) is atan(dot / cr) for cr > 0: one division and a one-argument atan, half the
      // cost of atan2, which took most of the compass sweeps' time
      const double d = std::atan((ux * vx + uy * vy) / cr);
      worst = (std::max)(worst, std::abs(d));
      dev += 0.025 * d * d;
    }
    dev += worst * worst; // eta of the quad is 1 - worst / (pi / 2)
    mn = (std::min)(mn, (std::max)(0., 1. - worst / half_pi));
  }
  return std::make_pair(mn, dev);
}

} // namespace winslow
} // namespace internal

namespace internal {
namespace winslow {

typedef internal::angle_smoothing::Boundary_slider Boundary_slider;

} // namespace winslow
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief what `smooth_corner_angles()` did.
 */
struct Angle_smoothing_result
{
  int iterations = 0;           ///< accepted Levenberg–Marquardt steps
  int rejected = 0;             ///< rejected trial steps (energy not lower, or a quad would fold)
  bool converged = false;       ///< stopped because a step lowered the energy by less than 1 %
  double energy_before = 0., energy_after = 0.; ///< \f$ E \f$ at the start and the end
  std::size_t free_vertices = 0;    ///< interior vertices moved (2 unknowns each)
  std::size_t sliding_vertices = 0; ///< boundary vertices sliding on the input boundary (1 unknown each)
  int factorizations = 0;           ///< numeric Cholesky factorisations (one per trial step)
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief makes the corners of a valid planar quad mesh closer to right angles by a global damped Gauss–Newton
 * (Levenberg–Marquardt) minimisation, keeping its connectivity (hence its block structure).
 *
 * The energy is \f$ E = \sum_c (\cos^2\alpha_c + 10 \cos^4\alpha_c) + w \sum_{(a,b)} \left(\frac{\ell_a - \ell_b}{\ell_a + \ell_b}\right)^2 \f$:
 * the first sum runs over the 4 corners of every quad (\f$ \cos^2\alpha \approx (\pi/2 - \alpha)^2 \f$, the smooth
 * proxy of the deviations that \f$ \eta \f$ measures; the quartic part weighs the largest deviations more, which
 * raises the smallest \f$ \eta \f$; in a quad at an interior vertex of valence \f$ k \ne 4 \f$, whose \f$ \eta \f$ is at most
 * \f$ 1 - |4/k - 1| \f$ anyway, \f$ |\cos\alpha| \f$ up to \f$ \frac12 |\cos(2\pi/k)| \f$ costs nothing), the second over the pairs of opposite edges at every interior
 * vertex of valence 4 and the two boundary edges of every boundary vertex of valence 2, with \f$ w = 0.1 \f$: angles
 * alone do not fix the sizes (a row of rectangles could shrink to nothing), these terms keep neighbouring edges of
 * a grid line of similar length. Each iteration assembles \f$ J^T J \f$ and \f$ J^T f \f$ of all the terms and solves
 * \f$ (J^T J + \lambda\,\mathrm{diag}) d = -J^T f \f$ (one sparse Cholesky factorisation, the pattern analysed once).
 * A step is kept only if it lowers \f$ E \f$ and leaves every valid quad valid (positive cross product at its four
 * corners); otherwise \f$ \lambda \f$ grows tenfold (after a kept step it shrinks tenfold, if the step before was kept
 * too). The vertices of a quad the step would fold, and the sliding ends of a boundary edge it would let stray from
 * the input boundary by more than 5 % of the mean edge length (or than at the start), or whose sliver grows past its
 * share of the area budget when the slivers overdraw it, are held at their current positions and the checks repeated:
 * one such spot does not hold back the step of the whole mesh. The iterations stop when a step lowers \f$ E \f$ by
 * less than 1 %.
 *
 * The interior vertices move freely; singular vertices (valence \f$ \ne 4 \f$) too. Boundary vertices stay fixed unless
 * `boundary_loops` is given: then every boundary vertex that lies on one of these closed polylines (within
 * \f$ 10^{-9} \f$ of the mean edge length) and is not that close to a point of `keep` (the domain corners) slides along
 * its polyline (its unknown is the arc length), so it stays exactly on the input boundary. Vertices of quads that
 * are invalid at the start do not move.
 *
 * \param m the mesh; only `points` change
 * \param iterations maximal number of Levenberg–Marquardt iterations (accepted or rejected); 0 does nothing
 * \param boundary_loops the input boundary as closed polylines (last point not repeated), or empty
 * \param keep points whose boundary vertices never move (e.g. the domain corners)
 */
inline Angle_smoothing_result
smooth_corner_angles(Planar_quad_mesh& m, int iterations = 25,
                     const std::vector<std::vector<std::array<double, 2> > >& boundary_loops = {},
                     const std::vector<std::array<double, 2> >& keep = {})
{
  Angle_smoothing_result res;
  if(iterations <= 0) return res;
  if(m.fixed.size() != m.points.size()) internal::block_meshing::mark_boundary(m);
  const internal::angle_smoothing::Boundary_slider slider(boundary_loops);
  internal::angle_smoothing::Options opt;
  opt.max_iterations = iterations;
  const internal::angle_smoothing::Result r = internal::angle_smoothing::smooth(m.points, m.quads, m.fixed, slider, keep, opt);
  res.iterations = r.iterations;
  res.rejected = r.rejected;
  res.converged = r.converged;
  res.energy_before = r.energy_before;
  res.energy_after = r.energy_after;
  res.free_vertices = r.free_vertices;
  res.sliding_vertices = r.sliding_vertices;
  res.factorizations = r.factorizations;
  return res;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief improves the corner angles of a valid planar quad mesh by local vertex moves, keeping its connectivity
 * (hence its block structure).
 *
 * Each sweep visits the vertices in index order. For an interior vertex, a compass search (8 directions, steps
 * from 0.2 down to 0.0125 times the mean length of its edges) looks for a position that raises the smallest
 * \f$ \eta \f$ of its incident quads, or keeps it and lowers \f$ \sum_q (\delta_q^2 + 0.025 \sum_i \delta_{q,i}^2) \f$
 * over them, where \f$ \delta_{q,i} \f$ is the deviation of corner \f$ i \f$ from \f$ \pi/2 \f$ and \f$ \delta_q \f$ the
 * largest one (so \f$ \eta(q) = 1 - 2\delta_q/\pi \f$). A move that makes an incident quad invalid, or lowers that smallest \f$ \eta \f$, is never
 * accepted, so neither the global minimum of \f$ \eta \f$ nor validity can get worse. Quads that are already
 * invalid are left alone (their vertices are not moved).
 *
 * Boundary vertices stay fixed unless `boundary_loops` is given: then a boundary vertex with two incident quads
 * that lies on one of these closed polylines (within \f$ 10^{-9} \f$ of the mean edge length) and is not within
 * that distance of a point of `keep` (the domain corners) slides along its polyline (1D search, same rule), so it
 * stays exactly on the input boundary; a slide is refused if one of its two boundary edges would then stray from the
 * polyline (largest distance of a polyline vertex it cuts off) by more than it did or than 5 % of the mean edge length.
 *
 * \param sweeps number of sweeps (named parameter `finishing_sweeps` of `quad_mesh_planar_domain()`)
 * \param boundary_loops the input boundary as closed polylines (last point not repeated), or empty
 * \param keep points whose boundary vertices never move (e.g. the domain corners)
 */
inline Angle_optimization_result
optimize_corner_angles(Planar_quad_mesh& m, int sweeps = 10,
                       const std::vector<std::vector<std::array<double, 2> > >& boundary_loops = {},
                       const std::vector<std::array<double, 2> >& keep = {})
{
  namespace W = internal::winslow;
  Angle_optimization_result res;
  const std::size_t nv = m.points.size();
  if(m.fixed.size() != nv) internal::block_meshing::mark_boundary(m);
  std::vector<std::vector<std::size_t> > inc(nv);
  for(std::size_t q = 0; q < m.quads.size(); ++q) for(std::size_t v : m.quads[q]) inc[v].push_back(q);
  std::vector<std::vector<std::size_t> > nbr(nv);
  for(const auto& q : m.quads)
    for(int k = 0; k < 4; ++k) { nbr[q[k]].push_back(q[(k + 1) % 4]); nbr[q[(k + 1) % 4]].push_back(q[k]); }
  const double h = W::mean_edge_length(m);
  // sliding boundary vertices: loop and arc length
  const W::Boundary_slider slider(boundary_loops);
  std::vector<long> slide_loop(nv, -1);
  std::vector<double> slide_s(nv, 0.);
  if(!boundary_loops.empty())
    for(std::size_t v = 0; v < nv; ++v)
    {
      if(!m.fixed[v] || inc[v].size() != 2) continue;
      bool kept = false;
      for(const auto& k : keep) if(std::hypot(k[0] - m.points[v][0], k[1] - m.points[v][1]) <= 1e-9 * h) kept = true;
      if(kept) continue;
      std::size_t l; double s, d;
      slider.locate(m.points[v], l, s, d);
      if(d <= 1e-9 * h) { slide_loop[v] = long(l); slide_s[v] = s; }
    }
  // boundary edges of every sliding vertex (an edge of a single quad: it appears once in nbr[v]) and where the
  // other end sits on the boundary, so that a slide can be refused when it lets the edge stray from the boundary
  // further than it did or than 5 % of the mean edge length (as in smooth_corner_angles(): sliding must not coarsen
  // a curved boundary, which would cut slivers off the domain's area)
  std::vector<long> at_loop(nv, -1);
  std::vector<double> at_s(nv, 0.);
  std::vector<std::vector<std::size_t> > boundary_nbr(nv);
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(slide_loop[v] < 0) continue;
    for(std::size_t w : nbr[v])
      if(std::count(nbr[v].begin(), nbr[v].end(), w) == 1) boundary_nbr[v].push_back(w);
    for(std::size_t w : boundary_nbr[v])
    {
      if(at_loop[w] >= 0 || !m.fixed[w]) continue;
      std::size_t l; double s, d;
      slider.locate(m.points[w], l, s, d);
      if(d <= 1e-9 * h) { at_loop[w] = long(l); at_s[w] = s; }
    }
  }
  auto arc_of = [&](std::size_t w, long& l, double& s) {
    if(slide_loop[w] >= 0) { l = slide_loop[w]; s = slide_s[w]; }
    else { l = at_loop[w]; s = at_s[w]; }
  };
  typedef W::Boundary_slider::Chord_error Chord_error;
  // how the boundary edge from v (at arc length s_v) to w strays from the boundary (nothing if w is on another loop)
  auto edge_chord = [&](std::size_t v, double s_v, std::size_t w) {
    long l; double s;
    arc_of(w, l, s);
    return l == slide_loop[v] ? slider.chord_error(std::size_t(l), s_v, s, m.points[v], m.points[w]) : Chord_error();
  };
  // largest chord deviation and summed sliver area of the boundary edges at v, with v at arc length s_v
  auto boundary_chords = [&](std::size_t v, double s_v) {
    Chord_error all;
    for(std::size_t w : boundary_nbr[v])
    {
      const Chord_error e = edge_chord(v, s_v, w);
      all.deviation = (std::max)(all.deviation, e.deviation);
      all.area += e.area;
    }
    return all;
  };
  // how much the slides may still grow the slivers of the boundary edges, in all: up to sliding_area_cap of the
  // area (as in smooth_corner_angles()); an edge between two sliding vertices is seen from both ends
  double slivers_total = 0.;
  for(std::size_t v = 0; v < nv; ++v)
    if(slide_loop[v] >= 0)
      for(std::size_t w : boundary_nbr[v]) slivers_total += (slide_loop[w] >= 0 ? 0.5 : 1.) * edge_chord(v, slide_s[v], w).area;
  double sliver_budget = (std::max)(0., internal::angle_smoothing::sliding_area_cap *
                                        internal::angle_smoothing::quads_area(m.points, m.quads) - slivers_total);
  const double dirs[8][2] = {{1, 0}, {0.7071067811865476, 0.7071067811865476}, {0, 1}, {-0.7071067811865476, 0.7071067811865476},
                             {-1, 0}, {-0.7071067811865476, -0.7071067811865476}, {0, -1}, {0.7071067811865476, -0.7071067811865476}};
  // A vertex whose incident quads have not changed since it was last visited without moving would find no
  // move again (same inputs, same search): only the vertices around a move are visited again. Sliding vertices
  // are always visited (their moves also depend on the shared sliver budget).
  std::vector<char> dirty(nv, 1);
  for(int sw = 0; sw < sweeps; ++sw)
  {
    std::size_t moves = 0;
    for(std::size_t v = 0; v < nv; ++v)
    {
      const bool sliding = slide_loop[v] >= 0;
      if((m.fixed[v] && !sliding) || inc[v].empty()) continue;
      if(!dirty[v] && !sliding) continue;
      dirty[v] = 0;
      std::pair<double, double> cur = W::local_quality(m.points, m.quads, inc[v]);
      if(cur.first < 0.) continue;
      double r = 0.;
      for(std::size_t w : nbr[v]) r += std::hypot(m.points[w][0] - m.points[v][0], m.points[w][1] - m.points[v][1]);
      r /= double(nbr[v].size());
      const std::array<double, 2> start = m.points[v];
      const Chord_error before = sliding ? boundary_chords(v, slide_s[v]) : Chord_error();
      const double deviation_limit = (std::max)(before.deviation, 0.05 * h);
      for(double step = 0.2 * r; step >= 0.0125 * r * 0.999; step *= 0.5)
      {
        for(int repeat = 0; repeat < 4; ++repeat)
        {
          const std::array<double, 2> base = m.points[v];
          const double base_s = slide_s[v];
          std::array<double, 2> best = base;
          double best_s = base_s;
          std::pair<double, double> best_q = cur;
          const int ncand = sliding ? 2 : 8;
          for(int c = 0; c < ncand; ++c)
          {
            double s_c = base_s;
            if(sliding)
            {
              s_c = base_s + (c == 0 ? step : -step);
              m.points[v] = slider.point_at(std::size_t(slide_loop[v]), s_c);
              const Chord_error e = boundary_chords(v, s_c);
              if(e.deviation > deviation_limit || e.area - before.area > sliver_budget) continue;
            }
            else m.points[v] = {{base[0] + step * dirs[c][0], base[1] + step * dirs[c][1]}};
            const std::pair<double, double> q = W::local_quality(m.points, m.quads, inc[v]);
            if(q.first < 0.) continue;
            const bool better = q.first > best_q.first + 1e-12 ||
                                (q.first >= best_q.first - 1e-15 && q.first >= cur.first && q.second < best_q.second - 1e-14);
            if(better) { best = m.points[v]; best_s = s_c; best_q = q; }
          }
          m.points[v] = best;
          slide_s[v] = best_s;
          if(best == base) break;
          cur = best_q;
        }
      }
      if(sliding) sliver_budget -= boundary_chords(v, slide_s[v]).area - before.area;
      if(m.points[v] != start)
      {
        ++moves;
        for(std::size_t q : inc[v]) for(std::size_t w : m.quads[q]) dirty[w] = 1;
      }
    }
    ++res.sweeps;
    res.moves += moves;
    if(moves == 0) break;
  }
  return res;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_WINSLOW_SMOOTHING_H
