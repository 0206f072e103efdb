// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_ANGLE_SMOOTHING_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_ANGLE_SMOOTHING_H

// Global corner-angle smoothing of a planar quad mesh of fixed connectivity: a Levenberg-Marquardt
// (damped Gauss-Newton) minimisation of
//
//     E(x) = sum over the corners c of all quads of cos^2(alpha_c),
//
// alpha_c being the corner angle, over the interior vertices (2 unknowns each) and the boundary vertices
// that slide along the input boundary polylines (1 unknown each: the arc length). cos alpha is zero for a
// right angle, and cos^2 ~ (pi/2 - alpha)^2 near it, so E is the quadratic proxy of the deviations that the
// quality eta (eq. 19) measures; unlike eta, it is smooth, so the normal equations J^T J d = -J^T r of all
// vertices are solved at once (one sparse Cholesky per iteration, the pattern analysed once). A step is kept
// only if it lowers E and leaves every valid quad valid (positive cross product at its 4 corners), otherwise
// the damping grows: the mesh never folds.
//
// The interface only knows points, quads (counterclockwise) and boundary flags, so it can run on any planar
// chart (e.g. a parameter domain).

#include <CGAL/Cross_field_quad_meshing/internal/sparse_solver.h>

#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {
namespace angle_smoothing {

typedef std::array<double, 2> P2;
typedef std::array<std::size_t, 4> Quad;

// Sliding boundary vertices may grow the slivers between the boundary edges and the input boundary (their areas
// summed over the edges) up to this fraction of the mesh area, or keep them as they were if they were larger: the
// quad mesh's area then stays within 1e-3 of the domain's. The 5 % h deviation bound alone is not enough where the
// quads are coarse for the domain (few quads across it): every edge slides off the input vertices it was snapped
// to, each cuts a sliver of about s h theta / 2 (s the slide, theta the boundary's turn at the vertex, which sums to
// 2 pi per loop), and on a coarse annulus they added up to 1.3e-3. Below the cap sliding is free, as before.
constexpr double sliding_area_cap = 8e-4;

// sum of the (absolute) areas of the quads
inline double quads_area(const std::vector<P2>& x, const std::vector<Quad>& quads)
{
  double a = 0.;
  for(const Quad& q : quads)
  {
    double t = 0.;
    for(int k = 0; k < 4; ++k) t += x[q[k]][0] * x[q[(k + 1) % 4]][1] - x[q[(k + 1) % 4]][0] * x[q[k]][1];
    a += 0.5 * std::abs(t);
  }
  return a;
}

// closed polylines with arc-length positions: where a boundary vertex sits and where it can slide
struct Boundary_slider
{
  std::vector<std::vector<P2> > loops;
  std::vector<std::vector<double> > cum; // cumulative length, cum[l].size() == loops[l].size() + 1

  Boundary_slider() {}
  explicit Boundary_slider(const std::vector<std::vector<P2> >& L) : loops(L)
  {
    for(const auto& l : loops)
    {
      std::vector<double> c(1, 0.);
      for(std::size_t k = 0; k < l.size(); ++k)
      {
        const P2& a = l[k];
        const P2& b = l[(k + 1) % l.size()];
        c.push_back(c.back() + std::hypot(b[0] - a[0], b[1] - a[1]));
      }
      cum.push_back(c);
    }
  }
  bool empty() const { return loops.empty(); }
  double length(std::size_t l) const { return cum[l].back(); }
  // (loop, arc length, distance) of the closest point of the loops to p
  void locate(const P2& p, std::size_t& loop, double& s, double& dist) const
  {
    dist = 1e300; loop = 0; s = 0.;
    for(std::size_t l = 0; l < loops.size(); ++l)
      for(std::size_t k = 0; k < loops[l].size(); ++k)
      {
        const P2& a = loops[l][k];
        const P2& b = loops[l][(k + 1) % loops[l].size()];
        const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
        double t = l2 > 0. ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0.;
        t = (std::max)(0., (std::min)(1., t));
        const double d = std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
        if(d < dist) { dist = d; loop = l; s = cum[l][k] + t * (cum[l][k + 1] - cum[l][k]); }
      }
  }
  // segment of loop l that holds arc length s (taken modulo the length)
  std::size_t segment(std::size_t l, double& s) const
  {
    const double L = length(l);
    s = std::fmod(s, L);
    if(s < 0.) s += L;
    const std::vector<double>& c = cum[l];
    std::size_t k = std::size_t(std::upper_bound(c.begin(), c.end(), s) - c.begin());
    k = k == 0 ? 0 : k - 1;
    if(k >= loops[l].size()) k = loops[l].size() - 1;
    return k;
  }
  P2 point_at(std::size_t l, double s) const
  {
    const std::size_t k = segment(l, s);
    const P2& a = loops[l][k];
    const P2& b = loops[l][(k + 1) % loops[l].size()];
    const double len = cum[l][k + 1] - cum[l][k];
    const double t = len > 0. ? (std::min)(1., (std::max)(0., (s - cum[l][k]) / len)) : 0.;
    return {{(1. - t) * a[0] + t * b[0], (1. - t) * a[1] + t * b[1]}};
  }
  // how far the straight edge AB, its ends at arc lengths sa and sb of loop l, strays from the boundary it stands for
  // (the polyline between them, the shorter way round): the largest distance from AB of the polyline vertices strictly
  // between, and the area between AB and the polyline (absolute value: the sliver AB cuts off the domain or adds)
  struct Chord_error { double deviation = 0., area = 0.; };
  Chord_error chord_error(std::size_t l, double sa, double sb, P2 A, P2 B) const
  {
    const double L = length(l);
    double fwd = std::fmod(sb - sa, L);
    if(fwd < 0.) fwd += L;
    if(fwd > 0.5 * L) { std::swap(sa, sb); std::swap(A, B); fwd = L - fwd; } // walk from A to B
    const std::size_t m = loops[l].size();
    std::size_t k = (segment(l, sa) + 1) % m;
    double s = cum[l][k] - sa; // arc length from sa to vertex k
    if(s < 0.) s += L;
    const double dx = B[0] - A[0], dy = B[1] - A[1], l2 = dx * dx + dy * dy;
    Chord_error e;
    double twice = 0.; // shoelace over A, the polyline vertices, B (closed by the chord), relative to A
    P2 prev = A;
    for(std::size_t steps = 0; s < fwd && steps < m; ++steps)
    {
      const P2& p = loops[l][k];
      double t = l2 > 0. ? ((p[0] - A[0]) * dx + (p[1] - A[1]) * dy) / l2 : 0.;
      t = (std::max)(0., (std::min)(1., t));
      e.deviation = (std::max)(e.deviation, std::hypot(A[0] + t * dx - p[0], A[1] + t * dy - p[1]));
      twice += (prev[0] - A[0]) * (p[1] - A[1]) - (prev[1] - A[1]) * (p[0] - A[0]);
      prev = p;
      s += cum[l][k + 1] - cum[l][k];
      k = (k + 1) % m;
    }
    twice += (prev[0] - A[0]) * dy - (prev[1] - A[1]) * dx;
    e.area = 0.5 * std::abs(twice);
    return e;
  }
  // unit tangent (direction of increasing s) at arc length s
  P2 tangent_at(std::size_t l, double s) const
  {
    const std::size_t k = segment(l, s);
    const P2& a = loops[l][k];
    const P2& b = loops[l][(k + 1) % loops[l].size()];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    return len > 0. ? P2{{(b[0] - a[0]) / len, (b[1] - a[1]) / len}} : P2{{0., 0.}};
  }
};

// the items (quads, boundary edges) at each vertex, in compressed rows: items(v) lists the items that have v
struct Vertex_items
{
  std::vector<std::size_t> start, item;
  template <class Items>
  Vertex_items(std::size_t nv, const Items& items) : start(nv + 1, 0)
  {
    for(const auto& it : items) for(std::size_t v : it) ++start[v + 1];
    for(std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    item.resize(start[nv]);
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for(std::size_t i = 0; i < items.size(); ++i) for(std::size_t v : items[i]) item[next[v]++] = i;
  }
  const std::size_t* begin(std::size_t v) const { return item.data() + start[v]; }
  const std::size_t* end(std::size_t v) const { return item.data() + start[v + 1]; }
};

// Appends to `out` the items at the vertices of `moved`, each once: stamp[i] == visit marks those already in it
// (`visit` new at every call).
inline void items_at(const Vertex_items& vi, const std::vector<std::size_t>& moved, std::vector<long>& stamp, long visit,
                     std::vector<std::size_t>& out)
{
  for(std::size_t v : moved)
    for(const std::size_t* i = vi.begin(v); i != vi.end(v); ++i)
      if(stamp[*i] != visit) { stamp[*i] = visit; out.push_back(*i); }
}

inline bool corner_is_valid(const P2& a, const P2& n, const P2& b)
{
  const double ux = n[0] - a[0], uy = n[1] - a[1], vx = b[0] - a[0], vy = b[1] - a[1];
  return ux * vy - uy * vx > 1e-12 * (ux * ux + uy * uy + vx * vx + vy * vy);
}

inline bool quad_is_valid(const std::vector<P2>& x, const Quad& q)
{
  for(int k = 0; k < 4; ++k)
    if(!corner_is_valid(x[q[k]], x[q[(k + 1) % 4]], x[q[(k + 3) % 4]])) return false;
  return true;
}

// cos of the corner angle at a between the edges to n and to b, and its gradients with respect to n and b
// (the gradient with respect to a is minus their sum)
inline double corner_cos(const P2& a, const P2& n, const P2& b, double gn[2], double gb[2])
{
  const double ux = n[0] - a[0], uy = n[1] - a[1], vx = b[0] - a[0], vy = b[1] - a[1];
  const double uu = ux * ux + uy * uy, vv = vx * vx + vy * vy;
  const double il = 1. / std::sqrt(uu * vv);
  const double c = (ux * vx + uy * vy) * il;
  gn[0] = vx * il - c * ux / uu; gn[1] = vy * il - c * uy / uu;
  gb[0] = ux * il - c * vx / vv; gb[1] = uy * il - c * vy / vv;
  return c;
}

// (la - lb) / (la + lb) for the edge lengths la = |a - v|, lb = |b - v|, and its gradients with respect to a
// and b (the gradient with respect to v is minus their sum)
inline double length_ratio(const P2& v, const P2& a, const P2& b, double ga[2], double gb[2])
{
  const double ax = a[0] - v[0], ay = a[1] - v[1], bx = b[0] - v[0], by = b[1] - v[1];
  const double la = std::sqrt(ax * ax + ay * ay), lb = std::sqrt(bx * bx + by * by), S = la + lb;
  const double r = (la - lb) / S;
  const double da = 2. * lb / (S * S * la), db = -2. * la / (S * S * lb);
  ga[0] = da * ax; ga[1] = da * ay;
  gb[0] = db * bx; gb[1] = db * by;
  return r;
}

// one term of E, a function of a vertex x_0 and two of its neighbours x_1, x_2:
//   CORNER:       cos^2 + q cos^4 of the corner angle at x_0 (edges to x_1 and x_2), q the quartic weight;
//   LENGTH_RATIO: w r^2, r the length ratio of the edges x_0x_1 and x_0x_2.
// Both are phi(f) with f the cosine or the ratio; Gauss-Newton uses phi'(f)/2 J and the positive phi''(f)/2 J J^T
// (exact for the quadratic part), J the gradient of f.
enum Term_kind { CORNER, LENGTH_RATIO };
struct Term
{
  std::array<std::size_t, 3> v;
  Term_kind kind;
  double w;          // w of LENGTH_RATIO, q of CORNER
  double slack = 0.; // CORNER: |cos| below this costs nothing (quads at an irregular vertex, see smooth())
};

// f and its gradient J with respect to (x_0, y_0, x_1, y_1, x_2, y_2)
inline double term_value(const std::vector<P2>& x, const Term& t, double J[6])
{
  double g1[2], g2[2];
  double f = t.kind == LENGTH_RATIO ? length_ratio(x[t.v[0]], x[t.v[1]], x[t.v[2]], g1, g2)
                                    : corner_cos(x[t.v[0]], x[t.v[1]], x[t.v[2]], g1, g2);
  if(t.slack > 0.)
  { // dead zone: f - slack sign(f) outside [-slack, slack], 0 inside
    if(std::abs(f) <= t.slack) { f = 0.; g1[0] = g1[1] = g2[0] = g2[1] = 0.; }
    else f -= f > 0. ? t.slack : -t.slack;
  }
  J[0] = -g1[0] - g2[0]; J[1] = -g1[1] - g2[1]; J[2] = g1[0]; J[3] = g1[1]; J[4] = g2[0]; J[5] = g2[1];
  return f;
}

// phi(f), and the factors of J in the gradient (phi'/2) and of J J^T in the Gauss-Newton matrix (phi''/2 >= 0)
inline double term_energy(const Term& t, double f, double& gfac, double& hfac)
{
  if(t.kind == LENGTH_RATIO) { gfac = t.w * f; hfac = t.w; return t.w * f * f; }
  const double f2 = f * f;
  gfac = f + 2. * t.w * f2 * f;
  hfac = 1. + 6. * t.w * f2;
  return f2 + t.w * f2 * f2;
}

// The length-ratio terms: across each interior vertex of valence 4, the two pairs of opposite edges, and
// along the boundary, the two boundary edges of a boundary vertex of valence 2. Without them, E has flat
// directions (a row of rectangles can shrink to nothing without changing an angle).
inline std::vector<Term> ratio_terms(std::size_t nv, const std::vector<Quad>& quads, const std::vector<char>& fixed,
                                     double w, double w_boundary)
{
  std::vector<std::vector<std::array<std::size_t, 2> > > fan(nv); // (next, previous) of each corner at v
  for(const Quad& q : quads)
    for(int k = 0; k < 4; ++k) fan[q[k]].push_back({{q[(k + 1) % 4], q[(k + 3) % 4]}});
  std::vector<Term> out;
  for(std::size_t v = 0; v < nv; ++v)
  {
    const auto& f = fan[v];
    auto succ = [&](std::size_t a) -> long { // the neighbour after a counterclockwise around v
      for(const auto& c : f) if(c[0] == a) return long(c[1]);
      return -1;
    };
    if(!fixed[v] && f.size() == 4)
    {
      std::size_t e[4];
      e[0] = f[0][0];
      bool ok = true;
      for(int i = 1; i < 4 && ok; ++i) { const long s = succ(e[i - 1]); ok = s >= 0; if(ok) e[i] = std::size_t(s); }
      if(!ok || succ(e[3]) != long(e[0])) continue;
      out.push_back(Term{{{v, e[0], e[2]}}, LENGTH_RATIO, w});
      out.push_back(Term{{{v, e[1], e[3]}}, LENGTH_RATIO, w});
    }
    else if(fixed[v] && f.size() == 2)
    { // chain first -> middle -> last counterclockwise; first and last are along the boundary
      std::size_t first = f[0][0];
      if(f[1][1] == first) first = f[1][0];
      const long mid = succ(first), last = mid >= 0 ? succ(std::size_t(mid)) : -1;
      if(last >= 0) out.push_back(Term{{{v, first, std::size_t(last)}}, LENGTH_RATIO, w_boundary});
    }
  }
  return out;
}

// A nested dissection order of the vertices `verts` of a planar graph (adjacency in compressed rows over all the
// vertices; neighbours outside `verts` are ignored), by coordinates: a set of more than 32 vertices is split in two
// halves at the median of its projection on x, y, x + y or x - y, and the vertices of one half with a neighbour in
// the other are its separator, numbered after both halves (each ordered the same way); of these 8 choices (4
// directions, 2 sides), the one with the smallest separator. Quasi-uniform meshes have short straight separators:
// on the corner-angle normal equations of a 51k-quad plate the factorisation takes as long as with METIS's order
// (0.29 s), which took 0.45 s to compute, this one 0.08 s. Deterministic: ties are broken by vertex index.
inline std::vector<std::size_t> coordinate_nested_dissection(const std::vector<P2>& x, std::vector<std::size_t> verts,
                                                              const std::vector<std::size_t>& adj_start,
                                                              const std::vector<std::size_t>& adj)
{
  std::vector<std::size_t> out;
  out.reserve(verts.size());
  std::vector<long> side(x.size(), -1); // 2 call (+ 1): v is in the lower (upper) half of that call's set
  long calls = 0;
  struct Range { std::size_t begin, end; bool separator; };
  std::vector<Range> stack(1, Range{0, verts.size(), false});
  // depth first: a range is split into (lower, upper, separator), pushed in reverse so that the lower half is
  // ordered first and the separator after both
  while(!stack.empty())
  {
    const Range r = stack.back();
    stack.pop_back();
    std::size_t* b = verts.data() + r.begin;
    std::size_t* e = verts.data() + r.end;
    if(r.separator || r.end - r.begin <= 32)
    {
      std::sort(b, e);
      out.insert(out.end(), b, e);
      continue;
    }
    // the split (of 4 directions: x, y and the diagonals; separator on the lower or the upper side) with the
    // smallest separator
    const double dir[4][2] = {{1., 0.}, {0., 1.}, {1., 1.}, {1., -1.}};
    std::size_t best_size = std::size_t(-1);
    int best_dir = 0;
    bool best_upper_side = false;
    std::size_t* mid = b + (e - b) / 2;
    auto split = [&](int d) {
      const double dx = dir[d][0], dy = dir[d][1];
      std::nth_element(b, mid, e, [&](std::size_t u, std::size_t w) {
        const double pu = dx * x[u][0] + dy * x[u][1], pw = dx * x[w][0] + dy * x[w][1];
        return pu < pw || (pu == pw && u < w);
      });
      const long call = calls++;
      for(const std::size_t* v = b; v != e; ++v) side[*v] = 2 * call + (v < mid ? 0 : 1);
      return call;
    };
    auto touches = [&](std::size_t v, long call, bool in_upper) {
      const long other = 2 * call + (in_upper ? 0 : 1);
      for(std::size_t k = adj_start[v]; k < adj_start[v + 1]; ++k) if(side[adj[k]] == other) return true;
      return false;
    };
    for(int d = 0; d < 4; ++d)
    {
      const long call = split(d);
      std::size_t lower_sep = 0, upper_sep = 0;
      for(const std::size_t* v = b; v != mid; ++v) lower_sep += touches(*v, call, false);
      for(const std::size_t* v = mid; v != e; ++v) upper_sep += touches(*v, call, true);
      if(lower_sep < best_size) { best_size = lower_sep; best_dir = d; best_upper_side = false; }
      if(upper_sep < best_size) { best_size = upper_sep; best_dir = d; best_upper_side = true; }
    }
    const long call = split(best_dir);
    // the separator's vertices go to the end of the set, after both halves
    std::size_t* lower_end = std::stable_partition(b, mid, [&](std::size_t v) { return best_upper_side || !touches(v, call, false); });
    std::size_t* upper_end = std::stable_partition(mid, e, [&](std::size_t v) { return !best_upper_side || !touches(v, call, true); });
    // [b, lower_end) lower half, [lower_end, mid) or [upper_end, e) separator, [mid, upper_end) upper half
    if(!best_upper_side) std::rotate(lower_end, mid, e); // lower, upper, separator
    const std::size_t n_lower = std::size_t((best_upper_side ? mid : lower_end) - b);
    const std::size_t n_upper = std::size_t(best_upper_side ? upper_end - mid : e - mid);
    const std::size_t ib = r.begin, im = r.begin + n_lower, is = im + n_upper;
    stack.push_back(Range{is, r.end, true});
    stack.push_back(Range{im, is, false});
    stack.push_back(Range{ib, im, false});
  }
  return out;
}

struct Options
{
  int max_iterations = 25;        // Levenberg-Marquardt iterations (accepted or not)
  double tolerance = 1e-2;        // stop when an accepted step lowers E by less than this fraction
  double ratio_weight = 0.1;      // weight of the length-ratio terms inside (the corner terms have weight 1)
  double boundary_ratio_weight = 3.; // ... along the boundary: keeps the boundary edges evenly spread
  double irregular_slack = 0.5;   // fraction of the eta cap used as dead zone at irregular vertices, 0 for none
  double quartic_weight = 10.;    // weight of the cos^4 terms, which weigh the largest deviations more (raise eta_min)
};

struct Result
{
  int iterations = 0;             // accepted steps
  int rejected = 0;               // rejected trial steps (E not lower, or a quad would fold)
  int factorizations = 0;         // numeric factorisations of the damped J^T J
  bool converged = false;         // stopped by the tolerance, not the iteration cap
  double energy_before = 0., energy_after = 0.;
  std::size_t free_vertices = 0, sliding_vertices = 0;
};

// Moves the vertices that are not `fixed` (2 unknowns each) and the fixed ones that lie on the slider's
// polylines, within 1e-9 h of them, and not within 1e-9 h of a point of `keep` (1 unknown: the arc length),
// h being the mean edge length. Vertices of quads that are not valid at the start never move.
inline Result smooth(std::vector<P2>& x, const std::vector<Quad>& quads, const std::vector<char>& fixed,
                     const Boundary_slider& slider, const std::vector<P2>& keep, const Options& opt = Options())
{
  Result res;
  const std::size_t nv = x.size(), nq = quads.size();
  if(nv == 0 || nq == 0) return res;

  // ---- unknowns: first column of each vertex (-1: fixed), and its kind
  double h = 0.;
  for(const Quad& q : quads)
    for(int k = 0; k < 4; ++k) h += std::hypot(x[q[k]][0] - x[q[(k + 1) % 4]][0], x[q[k]][1] - x[q[(k + 1) % 4]][1]);
  h /= double(4 * nq);
  std::vector<char> frozen(nv, 0), used(nv, 0);
  for(const Quad& q : quads)
  {
    const bool ok = quad_is_valid(x, q);
    for(std::size_t v : q) { used[v] = 1; if(!ok) frozen[v] = 1; }
  }
  std::vector<long> col(nv, -1);
  std::vector<char> sliding(nv, 0), located(nv, 0);
  std::vector<std::size_t> loop(nv, 0);
  std::vector<double> arc(nv, 0.);
  long n = 0;
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(!used[v] || frozen[v]) continue;
    if(!fixed[v]) { col[v] = n; n += 2; ++res.free_vertices; continue; }
    if(slider.empty()) continue;
    double d;
    slider.locate(x[v], loop[v], arc[v], d);
    if(!(d <= 1e-9 * h)) continue;
    located[v] = 1;
    bool kept = false;
    for(const P2& k : keep) if(std::hypot(k[0] - x[v][0], k[1] - x[v][1]) <= 1e-9 * h) kept = true;
    if(kept) continue;
    sliding[v] = 1; col[v] = n; n += 1; ++res.sliding_vertices;
  }
  if(n == 0) return res;

  // ---- boundary edges with a sliding end, and how far each may stray from the boundary: as far as at the start,
  // or 5 % of the mean edge length (so sliding cannot coarsen the boundary where it is curved); and how much their
  // slivers may grow in all: up to sliding_area_cap of the area (sliver_limit), or as they were if larger. That
  // budget is also shared among the edges by length (bedge_area_limit: initial sliver plus share): when a step
  // overdraws it, the edges over their share hold back their ends, not the step of the whole mesh.
  std::vector<std::array<std::size_t, 2> > bedges;
  std::vector<double> bedge_limit, bedge_area_limit, bedge_area;
  double sliver_limit = 0.;
  {
    std::vector<std::array<std::size_t, 2> > e;
    for(const Quad& q : quads)
      for(int k = 0; k < 4; ++k) e.push_back({{(std::min)(q[k], q[(k + 1) % 4]), (std::max)(q[k], q[(k + 1) % 4])}});
    std::sort(e.begin(), e.end());
    double slivers = 0., length = 0.;
    std::vector<double> lengths;
    for(std::size_t i = 0; i < e.size(); ++i)
    {
      const bool single = (i == 0 || e[i - 1] != e[i]) && (i + 1 == e.size() || e[i + 1] != e[i]);
      const std::size_t a = e[i][0], b = e[i][1];
      if(!single || !located[a] || !located[b] || loop[a] != loop[b] || !(sliding[a] || sliding[b])) continue;
      bedges.push_back(e[i]);
      const Boundary_slider::Chord_error ce = slider.chord_error(loop[a], arc[a], arc[b], x[a], x[b]);
      bedge_limit.push_back((std::max)(ce.deviation, 0.05 * h));
      bedge_area_limit.push_back(ce.area);
      slivers += ce.area;
      lengths.push_back(std::hypot(x[a][0] - x[b][0], x[a][1] - x[b][1]));
      length += lengths.back();
    }
    sliver_limit = (std::max)(slivers, sliding_area_cap * quads_area(x, quads));
    const double spare = sliver_limit - slivers;
    bedge_area.resize(bedges.size());
    for(std::size_t i = 0; i < bedges.size(); ++i) bedge_area_limit[i] += length > 0. ? spare * lengths[i] / length : 0.;
  }

  // ---- the terms of E, the pattern of H = J^T J (lower triangle), and for each term the slots of its 6 x 6 block
  std::vector<Term> terms;
  terms.reserve(4 * nq);
  // A quad at an interior vertex of valence k != 4 cannot have eta above 1 - |4/k - 1| (its corner there is ideally
  // 360/k degrees): its corners get a dead zone |cos| <= irregular_slack |cos(360/k degrees)|, so that they do not
  // pull their neighbours towards right angles that eta would not reward.
  std::vector<int> valence(nv, 0);
  for(const Quad& q : quads) for(std::size_t v : q) ++valence[v];
  for(const Quad& q : quads)
  {
    double slack = 0.;
    for(std::size_t v : q)
      if(!fixed[v] && valence[v] != 4 && valence[v] > 0)
        slack = (std::max)(slack, opt.irregular_slack * std::abs(std::cos(2. * 3.14159265358979323846 / double(valence[v]))));
    for(int k = 0; k < 4; ++k)
    {
      Term t{{{q[k], q[(k + 1) % 4], q[(k + 3) % 4]}}, CORNER, opt.quartic_weight};
      t.slack = slack;
      terms.push_back(t);
    }
  }
  if(opt.ratio_weight > 0.)
  {
    const std::vector<Term> r = ratio_terms(nv, quads, fixed, opt.ratio_weight, opt.boundary_ratio_weight);
    terms.insert(terms.end(), r.begin(), r.end());
  }
  {
    std::vector<Term> kept_terms;
    for(const Term& t : terms)
      if(col[t.v[0]] >= 0 || col[t.v[1]] >= 0 || col[t.v[2]] >= 0) kept_terms.push_back(t);
    kept_terms.swap(terms);
  }
  const std::size_t nt = terms.size();
  // ---- the unknowns renumbered in a nested dissection order of the vertices (the graph of the terms), which CHOLMOD
  // keeps (see coordinate_nested_dissection(): as good a factor as METIS's order, at a fifth of its cost)
  std::vector<std::size_t> adj_start(nv + 1, 0), adj; // the neighbours of each vertex in the terms (repeated)
  {
    for(const Term& t : terms)
      for(int i = 0; i < 3; ++i) adj_start[t.v[i] + 1] += 2;
    for(std::size_t v = 0; v < nv; ++v) adj_start[v + 1] += adj_start[v];
    adj.resize(adj_start[nv]);
    {
      std::vector<std::size_t> next(adj_start.begin(), adj_start.end() - 1);
      for(const Term& t : terms)
        for(int i = 0; i < 3; ++i)
          for(int j = 0; j < 3; ++j) if(i != j) adj[next[t.v[i]]++] = t.v[j];
    }
    std::vector<std::size_t> verts;
    for(std::size_t v = 0; v < nv; ++v) if(col[v] >= 0) verts.push_back(v);
    const std::vector<std::size_t> order = coordinate_nested_dissection(x, verts, adj_start, adj);
    long c = 0;
    for(std::size_t v : order) { col[v] = c; c += sliding[v] ? 1 : 2; }
  }
  auto energy = [&](const std::vector<P2>& p) {
    double e = 0., J[6], gfac, hfac;
    for(const Term& t : terms) e += term_energy(t, term_value(p, t, J), gfac, hfac);
    return e;
  };
  double E = energy(x);
  res.energy_before = res.energy_after = E;
  if(E <= 1e-24 * double(nt)) { res.converged = true; return res; } // right angles to round-off: nothing to do
  typedef Eigen::SparseMatrix<double> SpMat;
  // the (up to 6) columns a term depends on: x and y of its 3 vertices, -1 if none
  auto term_cols = [&](const Term& t, long c[6]) {
    for(int i = 0; i < 3; ++i)
    {
      c[2 * i] = col[t.v[i]];
      c[2 * i + 1] = col[t.v[i]] >= 0 && !sliding[t.v[i]] ? col[t.v[i]] + 1 : -1;
    }
  };
  // pattern: the unknowns of two vertices interact if the vertices share a term; built column by column
  SpMat H(n, n);
  std::vector<std::size_t> by_col(std::size_t(n), nv); // vertex of each first column
  for(std::size_t v = 0; v < nv; ++v) if(col[v] >= 0) by_col[std::size_t(col[v])] = v;
  {
    std::vector<int> outer(1, 0), inner;
    std::vector<std::size_t> L; // the vertex of the column and its neighbours of no smaller column, by column
    for(long c = 0; c < n; ++c)
    {
      const bool second = by_col[std::size_t(c)] == nv; // the y column of a free vertex
      const std::size_t u = second ? by_col[std::size_t(c - 1)] : by_col[std::size_t(c)];
      if(!second)
      {
        L.assign(1, u);
        for(std::size_t k = adj_start[u]; k < adj_start[u + 1]; ++k) if(col[adj[k]] >= col[u]) L.push_back(adj[k]);
        std::sort(L.begin(), L.end(), [&](std::size_t a, std::size_t b) { return col[a] < col[b]; });
        L.erase(std::unique(L.begin(), L.end()), L.end());
      }
      for(std::size_t w : L)
      {
        const long d0 = col[w], d1 = sliding[w] ? d0 : d0 + 1;
        for(long r = d0; r <= d1; ++r) if(r >= c) inner.push_back(int(r));
      }
      outer.push_back(int(inner.size()));
    }
    std::vector<double> zeros(inner.size(), 0.);
    H = Eigen::Map<const SpMat>(n, n, long(inner.size()), outer.data(), inner.data(), zeros.data());
    H.makeCompressed();
  }
  // the slot of each (row, column) entry of each term's block: column by column, the slots of its rows scattered
  // into `where`, then read by the terms at the column's vertex
  std::vector<int> slots(nt * 36, -1);
  std::vector<long> cols(nt * 6);
  for(std::size_t ti = 0; ti < nt; ++ti) term_cols(terms[ti], &cols[6 * ti]);
  std::vector<int> diag(static_cast<std::size_t>(n));
  {
    std::vector<std::size_t> tstart(nv + 1, 0), titem(3 * nt);
    for(const Term& t : terms) for(std::size_t v : t.v) ++tstart[v + 1];
    for(std::size_t v = 0; v < nv; ++v) tstart[v + 1] += tstart[v];
    std::vector<std::size_t> next(tstart.begin(), tstart.end() - 1);
    for(std::size_t ti = 0; ti < nt; ++ti) for(std::size_t v : terms[ti].v) titem[next[v]++] = ti;
    std::vector<int> where(static_cast<std::size_t>(n), -1);
    const int* outer = H.outerIndexPtr();
    const int* inner = H.innerIndexPtr();
    for(long c = 0; c < n; ++c)
    {
      for(int p = outer[c]; p < outer[c + 1]; ++p) where[std::size_t(inner[p])] = p;
      diag[std::size_t(c)] = where[std::size_t(c)];
      const std::size_t u = by_col[std::size_t(c)] == nv ? by_col[std::size_t(c - 1)] : by_col[std::size_t(c)];
      for(std::size_t k = tstart[u]; k < tstart[u + 1]; ++k)
      {
        const std::size_t ti = titem[k];
        const long* tc = &cols[6 * ti];
        int* ts = &slots[36 * ti];
        for(int j = 0; j < 6; ++j)
          if(tc[j] == c)
            for(int i = 0; i < 6; ++i)
              if(tc[i] >= c) ts[6 * i + j] = where[std::size_t(tc[i])];
      }
    }
  }

  std::vector<char> valid(nq);
  for(std::size_t qi = 0; qi < nq; ++qi) valid[qi] = quad_is_valid(x, quads[qi]);
  // for the hold-back rounds of a trial step (below): which quads and boundary edges a held vertex touches
  const Vertex_items quads_at(nv, quads), bedges_at(nv, bedges);
  std::vector<std::size_t> check_quads, check_bedges, moved;
  std::vector<long> quad_stamp(nq, -1), bedge_stamp(bedges.size(), -1);
  long visit = 0;

  Sparse_spd_solver solver;
  // the unknowns are numbered in a nested dissection order (above): CHOLMOD keeps it
  solver.set_natural_ordering(true);
  // fewer OpenMP regions in CHOLMOD (see set_coarse_supernodes()): the LM takes 10-13 % less CPU at 1.2k-1.5k quads,
  // 7 % less at 26k
  solver.set_coarse_supernodes(true);
  solver.analyze(H);
  double lambda = 1e-3;
  // The damping shrinks tenfold after a kept step only if the step before was kept too: after a step rejected at
  // lambda / 10 it stays at lambda. Shrinking after every kept step made it swing between two values, every other
  // factorisation wasted on a step that raised E (the cos^4 terms are far from quadratic).
  bool last_kept = true;
  Eigen::VectorXd g(n), d(n);
  std::vector<P2> trial;
  std::vector<double> trial_arc;
  std::vector<P2> tangent(nv);
  std::vector<std::size_t> held; // vertices held back from a trial step
  const int max_hold_rounds = 20;
  for(int it = 0; it < opt.max_iterations; ++it)
  {
    if(E <= 1e-24 * double(nt)) { res.converged = true; break; } // already right angles to round-off
    // ---- J^T J and J^T f at x
    for(std::size_t v = 0; v < nv; ++v) if(sliding[v]) tangent[v] = slider.tangent_at(loop[v], arc[v]);
    double* val = H.valuePtr();
    std::fill(val, val + H.nonZeros(), 0.);
    g.setZero();
    for(std::size_t ti = 0; ti < nt; ++ti)
    {
      const Term& t = terms[ti];
      double J[6], gfac, hfac;
      const double f = term_value(x, t, J);
      term_energy(t, f, gfac, hfac);
      for(int i = 0; i < 3; ++i)
        if(sliding[t.v[i]])
        { // chain rule through the boundary point P(s): dP/ds is the unit tangent
          const P2& tg = tangent[t.v[i]];
          J[2 * i] = J[2 * i] * tg[0] + J[2 * i + 1] * tg[1];
          J[2 * i + 1] = 0.;
        }
      const long* c = &cols[6 * ti];
      const int* s = &slots[36 * ti];
      for(int i = 0; i < 6; ++i)
      {
        if(c[i] < 0) continue;
        g[c[i]] += gfac * J[i];
        const double wi = hfac * J[i];
        for(int j = 0; j < 6; ++j)
          if(s[6 * i + j] >= 0) val[s[6 * i + j]] += wi * J[j];
      }
    }
    // ---- damped normal equations (H + lambda (diag H + eps)) d = -g
    double mean_diag = 0.;
    for(long i = 0; i < n; ++i) mean_diag += val[diag[std::size_t(i)]];
    mean_diag /= double(n);
    for(long i = 0; i < n; ++i)
      val[diag[std::size_t(i)]] = val[diag[std::size_t(i)]] * (1. + lambda) + lambda * 1e-3 * mean_diag;
    ++res.factorizations;
    bool solved = solver.factorize(H);
    if(solved) { d = solver.solve(-g); solved = d.allFinite(); }
    if(!solved) { lambda *= 10.; ++res.rejected; if(lambda > 1e8) break; continue; }
    // ---- trial positions
    trial = x;
    trial_arc = arc;
    for(std::size_t v = 0; v < nv; ++v)
    {
      if(col[v] < 0) continue;
      if(sliding[v])
      {
        trial_arc[v] = arc[v] + d[col[v]];
        trial[v] = slider.point_at(loop[v], trial_arc[v]);
      }
      else { trial[v][0] += d[col[v]]; trial[v][1] += d[col[v] + 1]; }
    }
    // A step that folds a quad or lets a boundary edge stray too far is not thrown away whole: the vertices of the
    // offending quads and edges keep their current (valid) positions and the checks are repeated, since holding
    // vertices back can fold a neighbour. Rejecting the whole step let one edge block the whole mesh: an edge that
    // starts at its deviation limit exceeds it by round-off at any step however short, and on Triangle's A.poly and
    // woody.obj no step was ever accepted.
    //   The first round checks every quad and edge; a later one only those at a vertex the round before held back:
    // nothing else moved since it was checked, and what a round finds wrong has all its vertices held back, hence
    // back where every check passed (the current x). The same vertices are held as by checking everything every
    // round, at a fraction of the cost when many rounds are needed. The sliver budget is a sum over all the edges,
    // each edge's area kept from the round that last computed it (the same value, summed in the same order). A
    // sliding vertex is held back when its position or its arc length moved (an edge's deviation reads both).
    bool folds = false;
    check_quads.clear();
    check_bedges.clear();
    for(std::size_t qi = 0; qi < nq; ++qi) check_quads.push_back(qi);
    for(std::size_t i = 0; i < bedges.size(); ++i) check_bedges.push_back(i);
    for(int round = 0;; ++round)
    {
      held.clear();
      for(std::size_t qi : check_quads)
        if(valid[qi] && !quad_is_valid(trial, quads[qi])) held.insert(held.end(), quads[qi].begin(), quads[qi].end());
      for(std::size_t i : check_bedges)
      {
        const std::size_t a = bedges[i][0], b = bedges[i][1];
        const Boundary_slider::Chord_error ce = slider.chord_error(loop[a], trial_arc[a], trial_arc[b], trial[a], trial[b]);
        if(ce.deviation > bedge_limit[i]) { held.push_back(a); held.push_back(b); }
        bedge_area[i] = ce.area;
      }
      double slivers = 0.;
      for(double a : bedge_area) slivers += a;
      if(slivers > sliver_limit) // over the budget: the edges over their share hold back their ends
        for(std::size_t i = 0; i < bedges.size(); ++i)
          if(bedge_area[i] > bedge_area_limit[i]) { held.push_back(bedges[i][0]); held.push_back(bedges[i][1]); }
      if(held.empty()) break;
      moved.clear();
      for(std::size_t v : held)
        if(trial[v] != x[v] || trial_arc[v] != arc[v]) { trial[v] = x[v]; trial_arc[v] = arc[v]; moved.push_back(v); }
      if(moved.empty() || round == max_hold_rounds) { folds = true; break; }
      check_quads.clear();
      check_bedges.clear();
      ++visit;
      items_at(quads_at, moved, quad_stamp, visit, check_quads);
      items_at(bedges_at, moved, bedge_stamp, visit, check_bedges);
    }
    const double Et = folds ? E : energy(trial);
    if(folds || !(Et < E))
    {
      ++res.rejected;
      lambda *= 10.;
      last_kept = false;
      if(lambda > 1e8) break;
      continue;
    }
    const double decrease = (E - Et) / E;
    x.swap(trial);
    arc.swap(trial_arc);
    E = Et;
    ++res.iterations;
    if(last_kept) lambda = (std::max)(lambda * 0.1, 1e-9);
    last_kept = true;
    if(decrease < opt.tolerance) { res.converged = true; break; }
  }
  res.energy_after = E;
  return res;
}

} // namespace angle_smoothing
} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_ANGLE_SMOOTHING_H
