// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_SUBDIVISION_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_SUBDIVISION_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/internal/chords.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief the number of segments of every curve of a block decomposition, as computed by `compute_subdivision()`.
 */
struct Subdivision
{
  std::vector<int> segments;       ///< \f$ n_c \ge 1 \f$ for every curve (indexed like `Block_decomposition::curves`)
  std::vector<double> lengths;     ///< arc length \f$ L_c \f$ of every curve
  std::vector<double> targets;     ///< \f$ \max(L_c / h, m_c) \f$ (\f$ m_c \f$: `minimum_segments`, when given)
  double target_edge_length = 0.;  ///< \f$ h \f$
  std::size_t equations = 0;       ///< opposite-side equations (two per block, trivial ones included)
  std::size_t free_variables = 0;  ///< integer unknowns left after eliminating the equations
  double objective = 0.;           ///< \f$ \sum_c w_c (n_c - L_c/h)^2 \f$, \f$ w_c = 1/\max(L_c/h, 1) \f$
  double continuous_objective = 0.;///< the same for the real-valued optimum (a lower bound)
  double max_relative_deviation = 0.; ///< \f$ \max_c |n_c h / L_c - 1| \f$ over the curves with \f$ L_c \ge h \f$
  std::vector<int> minimum_segments; ///< lower bounds \f$ m_c \f$ asked of the counts (empty: 1 for every curve)
  std::size_t curves_refined = 0;    ///< curves whose lower bound is above \f$ \max(1, \mathrm{round}(L_c/h)) \f$
};

namespace internal {
namespace subdivision {

typedef std::map<std::size_t, long> Row; // variable -> integer coefficient

inline void add_to(Row& r, std::size_t v, long c)
{
  const long x = (r[v] += c);
  if(x == 0) r.erase(v);
}

// What replacing a planar polyline (x, y of `P`) by the n chords between its n + 1 equal arc-length samples
// (the boundary nodes `mesh_blocks()` puts on it) costs: the area between each chord and the piece of polyline it
// cuts off, summed in absolute value, and the largest distance of a polyline vertex from its chord.
struct Chord_error { double area = 0., deviation = 0.; };

template <class Point>
Chord_error chord_error(const std::vector<Point>& P, int n)
{
  Chord_error e;
  const std::size_t m = P.size();
  if(m < 3 || n < 1) return e;
  std::vector<double> x(m), y(m), s(m, 0.);
  for(std::size_t k = 0; k < m; ++k) { x[k] = CGAL::to_double(P[k].x()); y[k] = CGAL::to_double(P[k].y()); }
  for(std::size_t k = 1; k < m; ++k) s[k] = s[k - 1] + std::hypot(x[k] - x[k - 1], y[k] - y[k - 1]);
  const double L = s.back();
  if(!(L > 0.)) return e;
  std::size_t j = 0; // the polyline segment [j, j+1] holding the current sample
  auto sample = [&](double t, double& px, double& py) {
    while(j + 2 < m && s[j + 1] < t) ++j;
    const double l = s[j + 1] - s[j];
    const double a = l > 0. ? (std::min)(1., (std::max)(0., (t - s[j]) / l)) : 0.;
    px = (1. - a) * x[j] + a * x[j + 1];
    py = (1. - a) * y[j] + a * y[j + 1];
  };
  double ax, ay;
  sample(0., ax, ay);
  for(int i = 1; i <= n; ++i)
  {
    const double t0 = L * double(i - 1) / double(n), t1 = L * double(i) / double(n);
    const std::size_t first = j + 1; // polyline vertices strictly inside (t0, t1)
    double bx, by;
    sample(t1, bx, by);
    // shoelace of the closed polygon: chord start, the vertices inside, chord end
    double area2 = 0., px = ax, py = ay;
    const double cx = bx - ax, cy = by - ay, cl = std::hypot(cx, cy);
    for(std::size_t k = first; k < m && s[k] < t1; ++k)
    {
      if(s[k] <= t0) continue;
      area2 += px * y[k] - py * x[k];
      px = x[k]; py = y[k];
      const double d = cl > 0. ? std::abs(cx * (y[k] - ay) - cy * (x[k] - ax)) / cl : std::hypot(x[k] - ax, y[k] - ay);
      e.deviation = (std::max)(e.deviation, d);
    }
    area2 += px * by - py * bx + bx * ay - by * ax;
    e.area += 0.5 * std::abs(area2);
    ax = bx; ay = by;
  }
  return e;
}

} // namespace subdivision
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief chooses an integer number of segments for every curve of `bd` so that the two opposite sides of
 * every block have the same number of segments, each count as close as possible to its length over `h`.
 *
 * The constraints of all blocks are solved together (never block by block). For block \f$ b \f$ with sides
 * \f$ S_0..S_3 \f$ (each a chain of curves, several at T-junctions), the equations are
 * \f$ \sum_{c \in S_0} n_c = \sum_{c \in S_2} n_c \f$ and \f$ \sum_{c \in S_1} n_c = \sum_{c \in S_3} n_c \f$. They
 * are integer-eliminated (pivots with coefficient \f$ \pm 1 \f$ only, so every integer value of the free
 * unknowns gives an integer solution and every integer solution is reached). The quadratic
 * \f$ \sum_c w_c (n_c - L_c/h)^2 \f$ is minimised over the free unknowns in real numbers (normal equations,
 * Eigen LDLT), rounded, then improved by a deterministic local search (moves of \f$ \pm 1 \f$ on one or two
 * free unknowns) that also enforces \f$ n_c \ge m_c \f$ (\f$ m_c \f$ = `minimum_segments[c]`, 1 if not given;
 * a curve with \f$ m_c > L_c/h \f$ aims at \f$ m_c \f$). Equations left without a unit pivot are enforced by a
 * penalty. At the end every equation and \f$ n_c \ge 1 \f$ are checked exactly (the bounds \f$ m_c > 1 \f$ are
 * penalties: the search reaches them whenever some ±1 moves can).
 *
 * \param bd a valid block decomposition (every block four-sided)
 * \param h the target edge length
 * \param minimum_segments optional lower bounds per curve, e.g. from `boundary_minimum_segments()`
 * \throws Invalid_input if `h` is not a positive finite number, or if `minimum_segments` is neither empty nor
 *         one bound per curve
 * \throws std::runtime_error if a block is not four-sided or if no positive integer solution was found; when the
 *         decomposition itself forces a count to 0 (its T-junctions close a chord, a strip of blocks, onto itself
 *         narrower, see `internal/chords.h`), the message names that chord, the chords forced with it, and the
 *         T-junction relations forcing them with the separatrices ending at their T-junctions
 */
template <class TriangleMesh>
Subdivision compute_subdivision(const Block_decomposition<TriangleMesh>& bd, double h,
                                const std::vector<int>& minimum_segments = std::vector<int>())
{
  using internal::subdivision::Row;
  using internal::subdivision::add_to;
  if(!(h > 0.) || !std::isfinite(h))
    throw Invalid_input("subdivision: the target edge length must be a positive number");
  const std::size_t nc = bd.curves.size();
  if(!minimum_segments.empty() && minimum_segments.size() != nc)
    throw Invalid_input("subdivision: " + std::to_string(minimum_segments.size()) + " lower bounds given for " +
                        std::to_string(nc) + " curves");
  Subdivision sub;
  sub.target_edge_length = h;
  sub.lengths.assign(nc, 0.);
  sub.targets.assign(nc, 0.);
  std::vector<double> w(nc, 1.);
  for(std::size_t c = 0; c < nc; ++c)
  {
    const auto& P = bd.curves[c].points;
    double L = 0.;
    for(std::size_t k = 0; k + 1 < P.size(); ++k)
      L += std::sqrt(CGAL::to_double(CGAL::squared_distance(P[k], P[k + 1])));
    sub.lengths[c] = L;
    sub.targets[c] = L / h;
    // a curve asked for more segments than L / h aims at that bound: its chord (and the opposite sides) follow
    if(c < minimum_segments.size() && double(minimum_segments[c]) > sub.targets[c]) sub.targets[c] = minimum_segments[c];
    w[c] = 1. / (std::max)(sub.targets[c], 1.);
  }
  auto lower_bound = [&](std::size_t c) -> long {
    return c < minimum_segments.size() ? (std::max)(1L, long(minimum_segments[c])) : 1L;
  };
  sub.minimum_segments = minimum_segments;
  for(std::size_t c = 0; c < nc && c < minimum_segments.size(); ++c)
    if(minimum_segments[c] > (std::max)(1L, std::lround(sub.lengths[c] / h))) ++sub.curves_refined;

  // ---- the equations
  std::vector<Row> rows;
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
  {
    const auto& B = bd.blocks[b];
    if(!B.is_valid())
      throw std::runtime_error("subdivision: block " + std::to_string(b) + " is not a four-sided disk");
    for(int p = 0; p < 2; ++p)
    {
      Row r;
      for(const auto& sc : B.sides[p]) add_to(r, sc.curve, 1);
      for(const auto& sc : B.sides[p + 2]) add_to(r, sc.curve, -1);
      ++sub.equations;
      if(!r.empty()) rows.push_back(r);
    }
  }

  // ---- integer elimination with unit pivots
  std::vector<char> eliminated(nc, 0);
  std::vector<Row> expr(nc);  // for an eliminated variable: its value in terms of free variables
  auto substitute = [&](const Row& r) {
    Row out;
    for(const auto& t : r)
    {
      if(eliminated[t.first]) { for(const auto& u : expr[t.first]) add_to(out, u.first, t.second * u.second); }
      else add_to(out, t.first, t.second);
    }
    return out;
  };
  std::vector<Row> pending = rows, residual;
  for(bool progress = true; progress && !pending.empty();)
  {
    progress = false;
    residual.clear();
    for(const Row& row : pending)
    {
      const Row r = substitute(row);
      if(r.empty()) continue;
      std::size_t p = nc;
      for(const auto& t : r) if(t.second == 1 || t.second == -1) { p = t.first; break; }
      if(p == nc) { residual.push_back(row); continue; }
      const long cp = r.at(p);
      Row e;
      for(const auto& t : r) if(t.first != p) e[t.first] = -cp * t.second;
      for(std::size_t v = 0; v < nc; ++v)
      {
        if(!eliminated[v]) continue;
        auto it = expr[v].find(p);
        if(it == expr[v].end()) continue;
        const long k = it->second;
        expr[v].erase(it);
        for(const auto& u : e) add_to(expr[v], u.first, k * u.second);
      }
      eliminated[p] = 1;
      expr[p] = e;
      progress = true;
    }
    pending = residual;
  }
  std::vector<Row> res_rows;
  for(const Row& row : residual) { const Row r = substitute(row); if(!r.empty()) res_rows.push_back(r); }

  // ---- free variables and the columns n_c = sum_f B(c, f) z_f
  std::vector<std::size_t> free_vars;
  std::vector<long> free_index(nc, -1);
  for(std::size_t c = 0; c < nc; ++c)
    if(!eliminated[c]) { free_index[c] = long(free_vars.size()); free_vars.push_back(c); }
  const std::size_t k = free_vars.size();
  sub.free_variables = k;
  std::vector<std::vector<std::pair<std::size_t, long> > > Bc(nc);  // curve -> (free idx, coef)
  for(std::size_t c = 0; c < nc; ++c)
  {
    if(!eliminated[c]) Bc[c].push_back(std::make_pair(std::size_t(free_index[c]), 1L));
    else for(const auto& u : expr[c]) Bc[c].push_back(std::make_pair(std::size_t(free_index[u.first]), u.second));
  }
  std::vector<std::vector<std::pair<std::size_t, long> > > Rr(res_rows.size());
  for(std::size_t i = 0; i < res_rows.size(); ++i)
    for(const auto& u : res_rows[i]) Rr[i].push_back(std::make_pair(std::size_t(free_index[u.first]), u.second));

  // ---- continuous optimum
  const double penalty = 1e6;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(long(k), long(k));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(long(k));
  for(std::size_t c = 0; c < nc; ++c)
  {
    for(const auto& a : Bc[c])
    {
      rhs[long(a.first)] += w[c] * sub.targets[c] * double(a.second);
      for(const auto& b : Bc[c]) M(long(a.first), long(b.first)) += w[c] * double(a.second) * double(b.second);
    }
  }
  for(const auto& r : Rr)
    for(const auto& a : r)
      for(const auto& b : r) M(long(a.first), long(b.first)) += penalty * double(a.second) * double(b.second);
  std::vector<double> zc(k, 1.);
  if(k > 0)
  {
    const Eigen::VectorXd z = M.ldlt().solve(rhs);
    for(std::size_t i = 0; i < k; ++i) zc[i] = std::isfinite(z[long(i)]) ? z[long(i)] : 1.;
  }
  auto objective_of = [&](const std::vector<double>& n) {
    double e = 0.;
    for(std::size_t c = 0; c < nc; ++c) e += w[c] * (n[c] - sub.targets[c]) * (n[c] - sub.targets[c]);
    return e;
  };
  {
    std::vector<double> n(nc, 0.);
    for(std::size_t c = 0; c < nc; ++c) for(const auto& a : Bc[c]) n[c] += double(a.second) * zc[a.first];
    sub.continuous_objective = objective_of(n);
  }

  // ---- rounding and local search
  std::vector<long> z(k);
  for(std::size_t i = 0; i < k; ++i) z[i] = (std::max)(1L, long(std::lround(zc[i])));
  std::vector<long> n(nc, 0);
  for(std::size_t c = 0; c < nc; ++c) for(const auto& a : Bc[c]) n[c] += a.second * z[a.first];
  std::vector<long> rv(Rr.size(), 0);
  for(std::size_t i = 0; i < Rr.size(); ++i) for(const auto& a : Rr[i]) rv[i] += a.second * z[a.first];
  std::vector<std::vector<std::pair<std::size_t, long> > > curves_of(k), rows_of(k);
  for(std::size_t c = 0; c < nc; ++c) for(const auto& a : Bc[c]) curves_of[a.first].push_back(std::make_pair(c, a.second));
  for(std::size_t i = 0; i < Rr.size(); ++i) for(const auto& a : Rr[i]) rows_of[a.first].push_back(std::make_pair(i, a.second));
  auto curve_cost = [&](std::size_t c, long value) {
    const double d = double(value) - sub.targets[c];
    const long m = lower_bound(c);
    const double low = value < m ? double(m - value) : 0.;
    return w[c] * d * d + penalty * low * low;
  };
  // cost change of z[f] += df (and z[g] += dg when g != k)
  std::map<std::size_t, long> dn, dr;
  auto delta = [&](std::size_t f, long df, std::size_t g, long dg) {
    dn.clear(); dr.clear();
    for(const auto& a : curves_of[f]) dn[a.first] += a.second * df;
    for(const auto& a : rows_of[f]) dr[a.first] += a.second * df;
    if(g < k)
    {
      for(const auto& a : curves_of[g]) dn[a.first] += a.second * dg;
      for(const auto& a : rows_of[g]) dr[a.first] += a.second * dg;
    }
    double d = 0.;
    for(const auto& t : dn) d += curve_cost(t.first, n[t.first] + t.second) - curve_cost(t.first, n[t.first]);
    for(const auto& t : dr)
    {
      const double a = double(rv[t.first] + t.second), b = double(rv[t.first]);
      d += penalty * (a * a - b * b);
    }
    return d;
  };
  auto apply = [&]() {
    for(const auto& t : dn) n[t.first] += t.second;
    for(const auto& t : dr) rv[t.first] += t.second;
  };
  const double gain = 1e-12;
  auto local_search = [&]() {
  for(int pass = 0; pass < 1000; ++pass)
  {
    bool improved = false;
    for(std::size_t f = 0; f < k; ++f)
      for(long df : {1L, -1L})
        if(delta(f, df, k, 0) < -gain) { z[f] += df; apply(); improved = true; }
    if(!improved)
    {
      for(std::size_t f = 0; f < k && !improved; ++f)
        for(std::size_t g = f + 1; g < k && !improved; ++g)
          for(long df : {1L, -1L})
            for(long dg : {1L, -1L})
              if(!improved && delta(f, df, g, dg) < -gain) { z[f] += df; z[g] += dg; apply(); improved = true; }
    }
    if(!improved) break;
  }
  };
  local_search();
  // A fallback when the search ends below a bound or off an equation: counts far from L/h may be needed (the sides of
  // a block split by the polygon split rule, internal/polygon_block_split.h, obey triangle inequalities: a side of a
  // triangle split into three quads is shorter than the other two together). The continuous optimum is solved again
  // with the curves it puts below 1.5 pulled to max(L/h, 2) with weight 1000, until it puts none there (at most 20
  // rounds), then rounded and searched as above. Decompositions the first search solves are not changed.
  auto infeasible = [&]() {
    for(std::size_t c = 0; c < nc; ++c) if(n[c] < lower_bound(c)) return true;
    for(long v : rv) if(v != 0) return true;
    return false;
  };
  if(k > 0 && infeasible())
  {
    Eigen::MatrixXd M2 = M;
    Eigen::VectorXd rhs2 = rhs;
    std::vector<char> pulled(nc, 0);
    std::vector<double> z2 = zc;
    for(int round = 0; round < 20; ++round)
    {
      bool added = false;
      for(std::size_t c = 0; c < nc; ++c)
      {
        double v = 0.;
        for(const auto& a : Bc[c]) v += double(a.second) * z2[a.first];
        if(pulled[c] || v >= 1.5) continue;
        pulled[c] = 1;
        added = true;
        const double W = 1e3, T = (std::max)(sub.targets[c], 2.);
        for(const auto& a : Bc[c])
        {
          rhs2[long(a.first)] += W * T * double(a.second);
          for(const auto& b : Bc[c]) M2(long(a.first), long(b.first)) += W * double(a.second) * double(b.second);
        }
      }
      if(!added) break;
      const Eigen::VectorXd zz = M2.ldlt().solve(rhs2);
      for(std::size_t i = 0; i < k; ++i) z2[i] = std::isfinite(zz[long(i)]) ? zz[long(i)] : 1.;
    }
    for(std::size_t i = 0; i < k; ++i) z[i] = (std::max)(1L, long(std::lround(z2[i])));
    std::fill(n.begin(), n.end(), 0L);
    for(std::size_t c = 0; c < nc; ++c) for(const auto& a : Bc[c]) n[c] += a.second * z[a.first];
    std::fill(rv.begin(), rv.end(), 0L);
    for(std::size_t i = 0; i < Rr.size(); ++i) for(const auto& a : Rr[i]) rv[i] += a.second * z[a.first];
    local_search();
  }

  // ---- exact verification
  sub.segments.assign(nc, 0);
  for(std::size_t c = 0; c < nc; ++c)
  {
    long v = 0;
    for(const auto& a : Bc[c]) v += a.second * z[a.first];
    if(v < 1)
    {
      // name the cause when the decomposition forces the count (not the rounding): its chord and T-junctions
      const std::string why = internal::forced_zero_explanation(bd, internal::analyze_chords(bd), c);
      throw std::runtime_error("subdivision: no positive integer solution of the opposite-side equations (curve " +
                               std::to_string(c) + " would get " + std::to_string(v) + " segments)" +
                               (why.empty() ? std::string() : ": " + why));
    }
    sub.segments[c] = int(v);
  }
  for(const Row& r : rows)
  {
    long s = 0;
    for(const auto& t : r) s += t.second * sub.segments[t.first];
    if(s != 0) throw std::runtime_error("subdivision: the opposite-side equations have no integer solution here");
  }
  std::vector<double> nd(nc);
  for(std::size_t c = 0; c < nc; ++c)
  {
    nd[c] = sub.segments[c];
    if(sub.targets[c] >= 1.)
      sub.max_relative_deviation = (std::max)(sub.max_relative_deviation, std::abs(nd[c] / sub.targets[c] - 1.));
  }
  sub.objective = objective_of(nd);
  return sub;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief lower bounds on the segment counts of the boundary curves of a planar decomposition, so that the quad
 * mesh's straight edges stay close to a curved input boundary.
 *
 * `mesh_blocks()` puts \f$ n_c \f$ nodes at equal arc-length steps on boundary curve \f$ c \f$ and joins them by
 * straight edges: each edge cuts a sliver off the boundary (or adds one, on a hole), of area about
 * \f$ \kappa s^3 / 12 \f$ for an edge of length \f$ s \f$ on a boundary of curvature \f$ \kappa \f$, and strays up to
 * its sagitta \f$ \kappa s^2 / 8 \f$ from it. With \f$ n_c = \mathrm{round}(L_c/h) \f$ these add up, on a plate with
 * a few holes of radius a few \f$ h \f$, to more than \f$ 10^{-3} \f$ of the area (a full circle costs about
 * \f$ \pi h^2 / 6 \f$ whatever its radius). Two bounds, both measured on the actual polyline
 * (`internal::subdivision::chord_error()`), not on a curvature estimate:
 * - deviation: the smallest \f$ n_c \ge \mathrm{round}(L_c/h) \f$ whose chords stay within
 *   `deviation_tolerance` of every boundary vertex;
 * - area: if the slivers of all boundary curves add up to more than `area_tolerance` times the domain area
 *   (`bd.area`), the counts are raised where the slivers are. The sliver area of curve \f$ c \f$ behaves as
 *   \f$ E_c / n_c^2 \f$; the fewest segments with \f$ \sum_c E_c / n_c^2 \le B \f$ are (Lagrange)
 *   \f$ n_c = \lambda E_c^{1/3} \f$, \f$ \lambda = (\sum_c E_c^{1/3} / B)^{1/2} \f$, and \f$ \lambda \f$ grows by 10 %
 *   until the measured areas meet the budget (the \f$ 1/n^2 \f$ law is only asymptotic).
 *
 * Separatrix curves get 1 (no bound). The bounds go to `compute_subdivision()`, which keeps opposite sides equal,
 * so a refined boundary curve refines the chord of blocks it belongs to (\f$ \eta \f$ measures corner angles, so
 * the stretched quads of that chord lose nothing there).
 *
 * \param bd a planar block decomposition (curves in a plane z = constant)
 * \param h the target edge length
 * \param area_tolerance budget for the summed sliver areas, relative to the domain area
 * \param deviation_tolerance largest distance of a boundary vertex from its chord (absolute)
 */
template <class TriangleMesh>
std::vector<int> boundary_minimum_segments(const Block_decomposition<TriangleMesh>& bd, double h,
                                           double area_tolerance, double deviation_tolerance)
{
  using internal::subdivision::chord_error;
  const std::size_t nc = bd.curves.size();
  std::vector<int> m(nc, 1);
  if(!(h > 0.) || !std::isfinite(h)) return m;
  std::vector<std::size_t> boundary;
  std::vector<double> length(nc, 0.);
  for(std::size_t c = 0; c < nc; ++c)
  {
    const auto& P = bd.curves[c].points;
    for(std::size_t k = 0; k + 1 < P.size(); ++k)
      length[c] += std::sqrt(CGAL::to_double(CGAL::squared_distance(P[k], P[k + 1])));
    if(bd.curves[c].boundary_loop < 0 || P.size() < 3) continue;
    boundary.push_back(c);
    m[c] = int((std::max)(1L, std::lround(length[c] / h)));
  }
  // a chord never needs to be shorter than the input's own boundary edges: cap at the polyline's segment count
  auto cap = [&](std::size_t c) { return int(bd.curves[c].points.size()) - 1; };
  // ---- deviation
  if(deviation_tolerance > 0.)
    for(std::size_t c : boundary)
      while(m[c] < cap(c) && chord_error(bd.curves[c].points, m[c]).deviation > deviation_tolerance) ++m[c];
  // ---- area
  const double budget = area_tolerance * bd.area;
  if(!(budget > 0.)) return m;
  std::vector<double> E(nc, 0.);
  double total = 0., cube_roots = 0.;
  for(std::size_t c : boundary)
  {
    const double a = chord_error(bd.curves[c].points, m[c]).area;
    total += a;
    E[c] = a * double(m[c]) * double(m[c]);
    cube_roots += std::cbrt(E[c]);
  }
  if(total <= budget) return m;
  double lambda = std::sqrt(cube_roots / budget);
  const std::vector<int> base = m;
  for(int attempt = 0; attempt < 40 && total > budget; ++attempt, lambda *= 1.1)
  {
    total = 0.;
    for(std::size_t c : boundary)
    {
      m[c] = (std::max)(base[c], (std::min)(cap(c), int(std::ceil(lambda * std::cbrt(E[c])))));
      total += chord_error(bd.curves[c].points, m[c]).area;
    }
  }
  return m;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_SUBDIVISION_H
