// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_TFI_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_TFI_H

// Arc-length resampling of polylines and discrete transfinite interpolation (paper eq. 16).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {
namespace tfi {

typedef std::array<double, 2> P2;

// n + 1 points at equal arc-length steps along the polyline (first and last points kept exactly).
// Every point lies on a segment of the polyline (a convex combination of its two ends).
inline std::vector<P2> resample(const std::vector<P2>& poly, int n)
{
  std::vector<P2> out;
  const std::size_t m = poly.size();
  if(m == 0 || n < 1) return out;
  std::vector<double> s(m, 0.);
  for(std::size_t k = 1; k < m; ++k)
    s[k] = s[k - 1] + std::hypot(poly[k][0] - poly[k - 1][0], poly[k][1] - poly[k - 1][1]);
  const double L = s.back();
  out.push_back(poly.front());
  std::size_t seg = 0;
  for(int i = 1; i < n; ++i)
  {
    const double t = L * double(i) / double(n);
    while(seg + 2 < m && s[seg + 1] < t) ++seg;
    const double l = s[seg + 1] - s[seg];
    const double a = l > 0. ? (std::min)(1., (std::max)(0., (t - s[seg]) / l)) : 0.;
    out.push_back(P2{{(1. - a) * poly[seg][0] + a * poly[seg + 1][0], (1. - a) * poly[seg][1] + a * poly[seg + 1][1]}});
  }
  out.push_back(poly.back());
  return out;
}

// As `resample()`, then every inner sample within half a step (in arc length) of a polyline vertex where the
// polyline turns by more than `min_turn` radians moves onto the nearest such vertex. For boundary curves: a coarse
// input polygon (edges about as long as the quads' or longer) has its vertices cut off by straight quad edges that
// miss them, by up to a quarter step times the turning angle; samples on the vertices leave no such sliver. Vertices
// where it (nearly) does not turn are left alone: snapping there would only make the spacing uneven (a straight side
// keeps its uniform grid). Snaps stay within half a step of their sample and half a step past the previous
// sample, so the samples stay distinct and in order.
inline std::vector<P2> resample_on_vertices(const std::vector<P2>& poly, int n, double min_turn = 0.04)
{
  std::vector<P2> out = resample(poly, n);
  const std::size_t m = poly.size();
  if(m < 3 || out.size() < 3) return out;
  std::vector<double> s(m, 0.);
  for(std::size_t k = 1; k < m; ++k)
    s[k] = s[k - 1] + std::hypot(poly[k][0] - poly[k - 1][0], poly[k][1] - poly[k - 1][1]);
  const double step = s.back() / double(n);
  std::vector<char> turns(m, 0);
  for(std::size_t k = 1; k + 1 < m; ++k)
  {
    const double ux = poly[k][0] - poly[k - 1][0], uy = poly[k][1] - poly[k - 1][1];
    const double vx = poly[k + 1][0] - poly[k][0], vy = poly[k + 1][1] - poly[k][1];
    turns[k] = std::abs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy)) > min_turn;
  }
  std::size_t k = 1; // inner polyline vertices 1 .. m-2
  double previous = 0.; // arc length of the sample before, where it finally went
  for(int i = 1; i < n; ++i)
  {
    const double t = step * double(i);
    while(k + 2 < m && s[k] < t - 0.5 * step) ++k;
    std::size_t best = m;
    // two turning vertices just either side of the midpoint between two samples would draw both samples onto
    // them, a nearly degenerate edge: a snap must stay half a step past the previous sample
    for(std::size_t j = k; j + 1 < m && s[j] < t + 0.5 * step; ++j)
      if(turns[j] && std::abs(s[j] - t) < 0.5 * step && s[j] - previous >= 0.5 * step &&
         (best == m || std::abs(s[j] - t) < std::abs(s[best] - t)))
        best = j;
    if(best < m) out[std::size_t(i)] = poly[best];
    previous = best < m ? s[best] : t;
  }
  return out;
}

// normalised cumulative arc length of a point sequence, 0 .. 1
inline std::vector<double> arc_fractions(const std::vector<P2>& p)
{
  std::vector<double> s(p.size(), 0.);
  for(std::size_t k = 1; k < p.size(); ++k) s[k] = s[k - 1] + std::hypot(p[k][0] - p[k - 1][0], p[k][1] - p[k - 1][1]);
  const double L = s.empty() ? 0. : s.back();
  for(std::size_t k = 0; k < s.size(); ++k) s[k] = L > 0. ? s[k] / L : (s.size() > 1 ? double(k) / double(s.size() - 1) : 0.);
  return s;
}

// Transfinite bilinear interpolation of a (N+1) x (M+1) grid from its four sides:
// bottom[i] = X(i, 0), top[i] = X(i, M), left[j] = X(0, j), right[j] = X(N, j), i = 0..N, j = 0..M.
// The parameters (u, v) of node (i, j) blend the arc-length fractions of the opposite sides
// (u = (1 - v) u_bottom(i) + v u_top(i), v = (1 - u) v_left(j) + u v_right(j)), so the spacing of the
// sides is carried into the block. Returns X(i, j) at index j * (N + 1) + i; boundary nodes are copied.
inline std::vector<P2> interpolate(const std::vector<P2>& bottom, const std::vector<P2>& right,
                                   const std::vector<P2>& top, const std::vector<P2>& left)
{
  const std::size_t N = bottom.size() - 1, M = left.size() - 1;
  const std::vector<double> ub = arc_fractions(bottom), ut = arc_fractions(top);
  const std::vector<double> vl = arc_fractions(left), vr = arc_fractions(right);
  const P2 P00 = bottom[0], P10 = bottom[N], P01 = top[0], P11 = top[N];
  std::vector<P2> X((N + 1) * (M + 1));
  for(std::size_t j = 0; j <= M; ++j)
    for(std::size_t i = 0; i <= N; ++i)
    {
      P2& x = X[j * (N + 1) + i];
      if(j == 0) { x = bottom[i]; continue; }
      if(j == M) { x = top[i]; continue; }
      if(i == 0) { x = left[j]; continue; }
      if(i == N) { x = right[j]; continue; }
      const double dt = ut[i] - ub[i], dr = vr[j] - vl[j];
      const double den = 1. - dr * dt;
      const double u = std::abs(den) > 1e-12 ? (ub[i] + vl[j] * dt) / den : double(i) / double(N);
      const double v = vl[j] + u * dr;
      for(int c = 0; c < 2; ++c)
        x[c] = (1. - v) * bottom[i][c] + v * top[i][c] + (1. - u) * left[j][c] + u * right[j][c]
             - ((1. - u) * (1. - v) * P00[c] + u * v * P11[c] + u * (1. - v) * P10[c] + (1. - u) * v * P01[c]);
    }
  return X;
}

} // namespace tfi
} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_TFI_H
