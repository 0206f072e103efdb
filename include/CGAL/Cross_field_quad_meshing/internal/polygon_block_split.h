// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_POLYGON_BLOCK_SPLIT_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_POLYGON_BLOCK_SPLIT_H

// The polygon split rule of `build_block_decomposition()` on surfaces (beyond the paper; named parameter
// `split_polygonal_blocks`). Included by block_decomposition.h after the definition of `Block_decomposition`: do not
// include it directly.
//
// A disk block with n = 3 or 5 to 8 corners V_0..V_{n-1} (counterclockwise; side j from V_j to V_{j+1}) is split
// into n four-sided blocks by a centre node C (Block_node_kind::SPLIT_CENTRE) and n spokes, curves from C to a point
// M_j of each side j. Sub-block j is (M_j, V_{j+1}, M_{j+1}, C), counterclockwise like the parent.
// - M_j: for odd n the two tangent lengths at each corner are equal (b_{j-1} = a_j = t_j with L_j = t_j + t_{j+1}
//   cyclically, the incircle touch points of a triangle), for even n the middle of the side; the distance from V_j
//   is clamped to [0.25, 0.75] L_j, then M_j is the side's vertex of `triangulation` nearest by arc length (an
//   existing vertex strictly between the corners and not a singularity, so that no triangle is split and no
//   singularity changes blocks). If it lies inside a curve, that curve is split in two there and the new node
//   (T_JUNCTION inside the surface, BOUNDARY_HIT on its border) becomes a T-junction of the neighbour block.
// - C: a vertex strictly inside the block (not on a curve, not a node), the candidates in the order of their largest
//   edge-path distance to the M_j (ties: smallest sum, then smallest index); the spokes are shortest edge paths (Dijkstra on edge
//   length) through vertices strictly inside the block, pairwise disjoint but for C, routed one after the other.
//   Among the first 24 candidates for C whose spokes can be routed, the one whose spokes make the largest smallest
//   angle (with each other at C, with the sides at the M_j) is kept; a block too coarse for them is refined (see
//   refine()) up to 3 times, else left as it is.
// Each split adds 1 + m nodes (m: the M_j that were not nodes), n + m curves and n - 1 blocks: Euler's relation is
// kept (checked; a split that breaks it or leaves a sub-block that is not a four-sided disk is undone). The
// validity and the message are then computed again with the checks of build_surface_block_graph().

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/Cross_field_quad_meshing/internal/surface_block_checks.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {
namespace polygon_split {

typedef std::array<double, 3> P3;
inline double dist3(const P3& a, const P3& b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
inline double angle3(const P3& v, const P3& a, const P3& b) // angle at v of the triangle (v, a, b)
{
  const P3 x = {a[0] - v[0], a[1] - v[1], a[2] - v[2]}, y = {b[0] - v[0], b[1] - v[1], b[2] - v[2]};
  const P3 c = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), x[0] * y[0] + x[1] * y[1] + x[2] * y[2]);
}

// the points M_j as distances from V_j along side j (see above)
inline std::vector<double> spoke_targets(const std::vector<double>& L)
{
  const std::size_t n = L.size();
  std::vector<double> a(n);
  if(n % 2 == 0) { for(std::size_t j = 0; j < n; ++j) a[j] = 0.5 * L[j]; return a; }
  // odd n: t_0 = (L_0 - L_1 + L_2 - ... + L_{n-1}) / 2, t_{j+1} = L_j - t_j
  double t = 0.;
  for(std::size_t j = 0; j < n; ++j) t += (j % 2 == 0 ? 1. : -1.) * L[j];
  t *= 0.5;
  for(std::size_t j = 0; j < n; ++j)
  {
    a[j] = (std::min)((std::max)(t, 0.25 * L[j]), 0.75 * L[j]);
    t = L[j] - t;
  }
  return a;
}

template <class BD>
class Splitter
{
  typedef typename BD::Mesh Mesh;
  typedef typename Mesh::Vertex_index VI;
  typedef typename Mesh::Halfedge_index HI;
  typedef typename Mesh::Face_index FI;
  typedef typename BD::Point_3 Point_3;

  BD& bd;
  Mesh& M;
  std::vector<P3> vp;
  std::map<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, bool> > dir_curve; // directed edge -> curve
  std::vector<int> node_of;

public:
  explicit Splitter(BD& d) : bd(d), M(d.triangulation) { refresh(); }

  void refresh()
  {
    vp.clear();
    for(VI v : M.vertices())
    {
      const Point_3& p = M.point(v);
      vp.push_back(P3{{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}});
    }
    dir_curve.clear();
    for(std::size_t c = 0; c < bd.curves.size(); ++c)
    {
      const auto& V = bd.curves[c].vertices;
      for(std::size_t i = 0; i + 1 < V.size(); ++i)
      {
        dir_curve[std::make_pair(V[i], V[i + 1])] = std::make_pair(c, true);
        dir_curve[std::make_pair(V[i + 1], V[i])] = std::make_pair(c, false);
      }
    }
    node_of.assign(M.number_of_vertices(), -1);
    for(std::size_t n = 0; n < bd.nodes.size(); ++n) node_of[bd.nodes[n].vertex] = int(n);
  }

  bool on_curve(HI h) const
  {
    return dir_curve.count(std::make_pair(std::size_t(M.source(h).idx()), std::size_t(M.target(h).idx()))) > 0;
  }
  int block_of(HI h) const
  {
    if(M.is_border(h)) return -1;
    const std::size_t f = M.face(h).idx();
    return f < bd.face_block.size() ? bd.face_block[f] : -1;
  }
  double corner_angle(HI h) const // angle of face(h) at target(h)
  {
    return angle3(vp[M.target(h).idx()], vp[M.source(h).idx()], vp[M.target(M.next(h)).idx()]);
  }
  // the boundary halfedge of the same block after h (h on a curve, its face in the block), and the block's interior
  // angle at target(h) between them
  HI next_on_boundary(HI h, double* ang = nullptr) const
  {
    double a = corner_angle(h);
    HI g = M.next(h);
    std::size_t guard = 0;
    while(!on_curve(g) && guard++ < M.number_of_halfedges()) { g = M.opposite(g); a += corner_angle(g); g = M.next(g); }
    if(ang) *ang = a;
    return g;
  }
  // the boundary cycle of block b through halfedge h0 (halfedges with the block on their left)
  std::vector<HI> cycle_from(HI h0) const
  {
    std::vector<HI> cyc;
    HI h = h0;
    do { cyc.push_back(h); h = next_on_boundary(h); } while(h != h0 && cyc.size() <= M.number_of_halfedges());
    return cyc;
  }

  // the block's nodes and angles along the cycle through h0, starting at node `first` if it is on it
  void set_boundary_nodes(typename BD::Block& B, const std::vector<HI>& cyc, std::size_t first)
  {
    std::vector<std::size_t> nodes;
    std::vector<double> angles;
    for(HI h : cyc)
    {
      const int n = node_of[M.target(h).idx()];
      if(n < 0) continue;
      double a = 0.;
      next_on_boundary(h, &a);
      nodes.push_back(std::size_t(n));
      angles.push_back(a * 180. / CGAL_PI);
    }
    const auto it = std::find(nodes.begin(), nodes.end(), first);
    if(it != nodes.end())
    {
      const long k = long(it - nodes.begin());
      std::rotate(nodes.begin(), nodes.begin() + k, nodes.end());
      std::rotate(angles.begin(), angles.begin() + k, angles.end());
    }
    B.boundary_nodes = nodes;
    B.node_angles_degrees = angles;
  }

  // a node at vertex v on the side of the block (inside curve c of the block boundary or already a node); returns its index
  std::size_t make_side_node(std::size_t v, std::size_t parent)
  {
    if(node_of[v] >= 0)
    {
      auto& N = bd.nodes[std::size_t(node_of[v])];
      ++N.degree;
      if(N.kind == Block_node_kind::T_JUNCTION && N.degree >= 4) N.kind = Block_node_kind::INTERSECTION;
      return std::size_t(node_of[v]);
    }
    // the curve through v
    std::size_t c = bd.curves.size(), at = 0;
    for(std::size_t k = 0; k < bd.curves.size() && c == bd.curves.size(); ++k)
    {
      const auto& V = bd.curves[k].vertices;
      for(std::size_t i = 1; i + 1 < V.size(); ++i) if(V[i] == v) { c = k; at = i; break; }
    }
    if(c == bd.curves.size()) return std::numeric_limits<std::size_t>::max();
    typename BD::Node N;
    N.position = bd.curves[c].points[at];
    N.vertex = v;
    N.degree = 3;
    N.kind = M.is_border(VI(typename Mesh::size_type(v))) ? Block_node_kind::BOUNDARY_HIT : Block_node_kind::T_JUNCTION;
    const std::size_t node = bd.nodes.size();
    bd.nodes.push_back(N);
    node_of[v] = int(node);
    // split the curve: c keeps the head, c2 is the tail
    typename BD::Curve tail = bd.curves[c];
    tail.points.erase(tail.points.begin(), tail.points.begin() + long(at));
    tail.vertices.erase(tail.vertices.begin(), tail.vertices.begin() + long(at));
    tail.source = node;
    auto& head = bd.curves[c];
    head.points.resize(at + 1);
    head.vertices.resize(at + 1);
    head.target = node;
    const std::size_t c2 = bd.curves.size();
    bd.curves.push_back(tail);
    for(std::size_t i = 0; i + 1 < bd.curves[c2].vertices.size(); ++i)
    {
      const std::size_t a = bd.curves[c2].vertices[i], b = bd.curves[c2].vertices[i + 1];
      dir_curve[std::make_pair(a, b)] = std::make_pair(c2, true);
      dir_curve[std::make_pair(b, a)] = std::make_pair(c2, false);
    }
    // the sides that list c
    for(auto& B : bd.blocks)
      for(auto& side : B.sides)
      {
        std::vector<typename BD::Side_curve> s2;
        for(const auto& sc : side)
        {
          if(sc.curve != c) { s2.push_back(sc); continue; }
          typename BD::Side_curve x = sc, y = sc;
          y.curve = c2;
          if(sc.forward) { s2.push_back(x); s2.push_back(y); }
          else { s2.push_back(y); s2.push_back(x); }
        }
        side = s2;
      }
    // the neighbour block(s) across the curve at v get the node as a T-junction
    const VI vv{typename Mesh::size_type(v)};
    for(HI h : halfedges_around_target(M.halfedge(vv), M))
    {
      if(!on_curve(h)) continue;
      const int b = block_of(h);
      if(b < 0 || std::size_t(b) == parent) continue;
      auto& B = bd.blocks[std::size_t(b)];
      if(std::find(B.t_junctions.begin(), B.t_junctions.end(), node) != B.t_junctions.end()) continue;
      B.t_junctions.push_back(node);
      const std::vector<HI> cyc = cycle_from(h);
      // the cycle of the block that `boundary_nodes` lists (its longest one when not a disk)
      bool listed = B.boundary_nodes.empty();
      for(HI g : cyc)
        if(!B.boundary_nodes.empty() && node_of[M.target(g).idx()] == int(B.boundary_nodes.front())) listed = true;
      if(listed) set_boundary_nodes(B, cyc, B.boundary_nodes.empty() ? node : B.boundary_nodes.front());
    }
    return node;
  }

  // shortest edge paths from `src` through the allowed vertices; returns distances and predecessors
  void dijkstra(std::size_t src, const std::vector<char>& allowed, std::vector<double>& d, std::vector<long>& pred) const
  {
    const std::size_t nv = vp.size();
    d.assign(nv, std::numeric_limits<double>::infinity());
    pred.assign(nv, -1);
    typedef std::pair<double, std::size_t> Q;
    std::priority_queue<Q, std::vector<Q>, std::greater<Q> > q;
    d[src] = 0.;
    q.push(Q(0., src));
    while(!q.empty())
    {
      const Q t = q.top(); q.pop();
      if(t.first > d[t.second]) continue;
      if(t.second != src && !allowed[t.second]) continue; // reached, not walked through
      const VI v{typename Mesh::size_type(t.second)};
      for(HI h : halfedges_around_target(M.halfedge(v), M))
      {
        const std::size_t w = M.source(h).idx();
        const double nd = t.first + dist3(vp[t.second], vp[w]);
        if(nd < d[w]) { d[w] = nd; pred[w] = long(t.second); q.push(Q(nd, w)); }
      }
    }
  }

  // a block too coarse for the spokes (a side without a vertex between its corners, too few vertices inside: the
  // blocks of a coarse input hold a few triangles) is refined: each of its triangles is split 1-to-4 at its edge
  // middles, and each neighbour triangle that gets a middle on an edge is split by cutting ears at its corners next
  // to the middles (red-green refinement; every new vertex is on a triangle of `triangulation`, so on the input
  // surface). The middles of curve edges are inserted into the curves; nodes, curves and blocks do not change.
  void refine(std::size_t b)
  {
    std::vector<FI> faces;
    for(FI f : M.faces()) if(bd.face_block[f.idx()] == int(b)) faces.push_back(f);
    std::set<std::size_t> edges;
    for(FI f : faces) for(HI h : halfedges_around_face(M.halfedge(f), M)) edges.insert(M.edge(h).idx());
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid; // (a, b), a < b -> middle vertex
    std::set<std::size_t> touched; // faces with a middle
    std::vector<char> is_mid;
    for(std::size_t e : edges)
    {
      const HI h = M.halfedge(typename Mesh::Edge_index(typename Mesh::size_type(e)));
      const std::size_t a = M.source(h).idx(), c = M.target(h).idx();
      const Point_3 pa = M.point(M.source(h)), pc = M.point(M.target(h));
      if(!M.is_border(h)) touched.insert(M.face(h).idx());
      if(!M.is_border(M.opposite(h))) touched.insert(M.face(M.opposite(h)).idx());
      const HI hn = CGAL::Euler::split_edge(h, M);
      M.point(M.target(hn)) = Point_3((pa.x() + pc.x()) / 2., (pa.y() + pc.y()) / 2., (pa.z() + pc.z()) / 2.);
      mid[std::make_pair((std::min)(a, c), (std::max)(a, c))] = M.target(hn).idx();
    }
    is_mid.assign(M.number_of_vertices(), 0);
    for(const auto& x : mid) is_mid[x.second] = 1;
    bd.face_block.resize(M.number_of_faces(), -1);
    for(std::size_t fi : touched)
    {
      const FI f{typename Mesh::size_type(fi)};
      const int blk = bd.face_block[fi];
      for(std::size_t guard = 0; guard < 8; ++guard)
      {
        std::vector<HI> hs;
        for(HI h : halfedges_around_face(M.halfedge(f), M)) hs.push_back(h);
        if(hs.size() <= 3) break;
        HI g = hs[0];
        bool ear = false;
        for(HI h : hs) if(is_mid[M.target(h).idx()] && !is_mid[M.target(M.next(h)).idx()]) { g = h; ear = true; break; }
        if(!ear) for(HI h : hs) if(is_mid[M.target(h).idx()]) { g = h; break; }
        const HI n = CGAL::Euler::split_face(g, M.next(M.next(g)), M);
        bd.face_block.resize(M.number_of_faces(), -1);
        bd.face_block[M.face(n).idx()] = blk;
        bd.face_block[M.face(M.opposite(n)).idx()] = blk;
      }
    }
    for(auto& c : bd.curves)
    {
      std::vector<std::size_t> V;
      std::vector<Point_3> P;
      for(std::size_t i = 0; i < c.vertices.size(); ++i)
      {
        V.push_back(c.vertices[i]);
        P.push_back(c.points[i]);
        if(i + 1 == c.vertices.size()) break;
        const std::size_t a = c.vertices[i], d = c.vertices[i + 1];
        const auto it = mid.find(std::make_pair((std::min)(a, d), (std::max)(a, d)));
        if(it == mid.end()) continue;
        V.push_back(it->second);
        P.push_back(M.point(VI(typename Mesh::size_type(it->second))));
      }
      c.vertices = V;
      c.points = P;
    }
    refresh();
  }

  // splits block b, refined up to 3 times when too coarse; returns whether it did
  bool split(std::size_t b)
  {
    for(int round = 0; round < 4; ++round)
    {
      int r = split_once(b);
      if(r >= 0) return r == 1;
      if(round < 3) refine(b);
    }
    return false;
  }

  // 1: split; 0: not split; -1: not split for want of vertices (a side without one between its corners, spokes
  // that cannot be routed)
  int split_once(std::size_t b)
  {
    const auto B = bd.blocks[b]; // a copy: bd.blocks grows
    const std::size_t n = B.corners.size();
    std::vector<HI> bh;
    for(FI f : M.faces())
      if(bd.face_block[f.idx()] == int(b))
        for(HI h : halfedges_around_face(M.halfedge(f), M)) if(on_curve(h)) bh.push_back(h);
    HI start;
    bool found = false;
    const std::size_t v0 = bd.nodes[B.corners[0]].vertex;
    for(HI h : bh) if(M.source(h).idx() == v0) { start = h; found = true; break; }
    if(!found) return 0;
    const std::vector<HI> cyc = cycle_from(start);
    if(cyc.size() != bh.size()) return 0;
    const std::size_t m = cyc.size();
    std::vector<std::size_t> cv(m); // cv[k] = source(cyc[k])
    std::set<std::size_t> on_cycle;
    for(std::size_t k = 0; k < m; ++k) { cv[k] = M.source(cyc[k]).idx(); on_cycle.insert(cv[k]); }
    if(on_cycle.size() != m) return 0; // pinched
    std::vector<std::size_t> pos(n + 1, 0);
    for(std::size_t j = 0; j < n; ++j)
    {
      const std::size_t v = bd.nodes[B.corners[j]].vertex;
      std::size_t k = 0;
      while(k < m && cv[k] != v) ++k;
      if(k == m || (j > 0 && k <= pos[j - 1])) return 0;
      pos[j] = k;
    }
    pos[n] = m;
    // side lengths and the points M_j
    std::vector<std::vector<double> > arc(n);
    std::vector<double> L(n);
    for(std::size_t j = 0; j < n; ++j)
    {
      arc[j].push_back(0.);
      for(std::size_t k = pos[j]; k < pos[j + 1]; ++k) arc[j].push_back(arc[j].back() + dist3(vp[cv[k]], vp[cv[(k + 1) % m]]));
      L[j] = arc[j].back();
    }
    const std::vector<double> target = spoke_targets(L);
    std::vector<std::size_t> mv(n);
    for(std::size_t j = 0; j < n; ++j)
    {
      double best = std::numeric_limits<double>::infinity();
      bool ok = false;
      for(std::size_t i = 1; i + pos[j] < pos[j + 1]; ++i)
      {
        const std::size_t v = cv[pos[j] + i];
        if(node_of[v] >= 0 && bd.nodes[std::size_t(node_of[v])].singularity >= 0) continue;
        const double e = std::abs(arc[j][i] - target[j]);
        if(e < best) { best = e; mv[j] = v; ok = true; }
      }
      if(!ok) return -1;
    }
    // vertices strictly inside the block
    std::vector<char> inside(vp.size(), 0);
    for(FI f : M.faces())
      if(bd.face_block[f.idx()] == int(b))
        for(VI v : vertices_around_face(M.halfedge(f), M))
          if(!on_cycle.count(v.idx()) && node_of[v.idx()] < 0) inside[v.idx()] = 1;
    // candidates for C: smallest largest distance to the M_j
    std::vector<std::vector<double> > dj(n);
    std::vector<long> pred;
    for(std::size_t j = 0; j < n; ++j) dijkstra(mv[j], inside, dj[j], pred);
    std::vector<std::pair<std::pair<double, double>, std::size_t> > cand;
    for(std::size_t v = 0; v < vp.size(); ++v)
    {
      if(!inside[v]) continue;
      double mx = 0., sum = 0.;
      for(std::size_t j = 0; j < n; ++j) { mx = (std::max)(mx, dj[j][v]); sum += dj[j][v]; }
      if(std::isfinite(mx)) cand.push_back(std::make_pair(std::make_pair(mx, sum), v));
    }
    std::sort(cand.begin(), cand.end());
    // routes the spokes from candidate centre c (false if one cannot be routed); `score`: the smallest angle the
    // spokes make with each other at c and with the sides at the M_j (3D angles between edges), which the choice
    // among the first candidates maximises (a sliver angle at a sub-block corner folds its chart)
    auto route = [&](std::size_t c, std::vector<std::vector<std::size_t> >& out, double& score) {
      std::vector<char> free_ = inside;
      free_[c] = 0;
      out.assign(n, std::vector<std::size_t>());
      for(std::size_t j = 0; j < n; ++j)
      {
        std::vector<double> d; // M_j is reached from a free vertex (or C), not walked through: it is not free
        dijkstra(c, free_, d, pred);
        if(!std::isfinite(d[mv[j]])) return false;
        std::vector<std::size_t> path;
        for(long v = long(mv[j]); v >= 0; v = pred[std::size_t(v)]) path.push_back(std::size_t(v));
        std::reverse(path.begin(), path.end()); // from C to M_j
        for(std::size_t i = 1; i + 1 < path.size(); ++i) free_[path[i]] = 0;
        out[j] = path;
      }
      score = CGAL_PI;
      for(std::size_t j = 0; j < n; ++j)
      {
        score = (std::min)(score, angle3(vp[c], vp[out[j][1]], vp[out[(j + 1) % n][1]]));
        const std::size_t u = out[j][out[j].size() - 2], mj = mv[j];
        std::size_t k = 0;
        while(k < m && cv[k] != mj) ++k;
        score = (std::min)(score, angle3(vp[mj], vp[u], vp[cv[(k + m - 1) % m]]));
        score = (std::min)(score, angle3(vp[mj], vp[u], vp[cv[(k + 1) % m]]));
      }
      return true;
    };
    std::vector<std::vector<std::size_t> > spokes;
    std::size_t centre = 0;
    bool routed = false;
    double best_score = -1.;
    for(std::size_t ci = 0; ci < cand.size() && ci < 24; ++ci)
    {
      std::vector<std::vector<std::size_t> > sp;
      double sc = 0.;
      if(!route(cand[ci].second, sp, sc)) continue;
      if(sc > best_score + 1e-12) { best_score = sc; spokes = sp; centre = cand[ci].second; routed = true; }
    }
    if(!routed) return -1;
    for(const auto& p : spokes)
      for(std::size_t i = 1; i + 1 < p.size(); ++i) if(!inside[p[i]]) return 0;

    // ---- commit (undone below if a sub-block is not a four-sided disk)
    const auto saved_nodes = bd.nodes;
    const auto saved_curves = bd.curves;
    const auto saved_blocks = bd.blocks;
    const auto saved_face_block = bd.face_block;
    const long euler_before = long(bd.nodes.size()) - long(bd.curves.size()) + long(bd.blocks.size());
    auto undo = [&]() {
      bd.nodes = saved_nodes; bd.curves = saved_curves; bd.blocks = saved_blocks; bd.face_block = saved_face_block;
      refresh();
      return 0;
    };
    std::vector<std::size_t> mnode(n);
    for(std::size_t j = 0; j < n; ++j)
    {
      mnode[j] = make_side_node(mv[j], b);
      if(mnode[j] == std::numeric_limits<std::size_t>::max()) return undo();
    }
    typename BD::Node Cn;
    Cn.kind = Block_node_kind::SPLIT_CENTRE;
    Cn.vertex = centre;
    Cn.degree = int(n);
    Cn.position = M.point(VI(typename Mesh::size_type(centre)));
    const std::size_t cnode = bd.nodes.size();
    bd.nodes.push_back(Cn);
    node_of[centre] = int(cnode);
    for(std::size_t j = 0; j < n; ++j)
    {
      typename BD::Curve c;
      c.source = cnode;
      c.target = mnode[j];
      c.vertices = spokes[j];
      for(std::size_t v : spokes[j]) c.points.push_back(M.point(VI(typename Mesh::size_type(v))));
      const std::size_t id = bd.curves.size();
      for(std::size_t i = 0; i + 1 < spokes[j].size(); ++i)
      {
        dir_curve[std::make_pair(spokes[j][i], spokes[j][i + 1])] = std::make_pair(id, true);
        dir_curve[std::make_pair(spokes[j][i + 1], spokes[j][i])] = std::make_pair(id, false);
      }
      bd.curves.push_back(c);
    }
    // the regions: sub-block j holds the face left of the halfedge leaving M_j along side j
    std::vector<FI> faces;
    for(FI f : M.faces()) if(bd.face_block[f.idx()] == int(b)) faces.push_back(f);
    for(FI f : faces) bd.face_block[f.idx()] = -2;
    std::vector<std::size_t> index(n);
    for(std::size_t j = 0; j < n; ++j)
    {
      index[j] = j == 0 ? b : bd.blocks.size();
      if(j > 0) bd.blocks.push_back(typename BD::Block());
      HI h0 = cyc[0];
      for(HI h : cyc) if(M.source(h).idx() == mv[j]) h0 = h;
      if(bd.face_block[M.face(h0).idx()] != -2) return undo(); // two M_j in one region
      std::deque<FI> q(1, M.face(h0));
      bd.face_block[M.face(h0).idx()] = int(index[j]);
      while(!q.empty())
      {
        const FI g = q.front(); q.pop_front();
        for(HI h : halfedges_around_face(M.halfedge(g), M))
        {
          if(on_curve(h) || M.is_border(M.opposite(h))) continue;
          const FI o = M.face(M.opposite(h));
          if(bd.face_block[o.idx()] != -2) continue;
          bd.face_block[o.idx()] = int(index[j]);
          q.push_back(o);
        }
      }
    }
    for(FI f : faces) if(bd.face_block[f.idx()] == -2) return undo();
    // the sub-blocks
    for(std::size_t j = 0; j < n; ++j)
    {
      typename BD::Block S;
      const int sb = int(index[j]);
      std::set<std::size_t> sv, se;
      std::size_t nf = 0;
      std::vector<HI> sh;
      for(FI f : faces)
      {
        if(bd.face_block[f.idx()] != sb) continue;
        ++nf;
        const HI h0 = M.halfedge(f);
        const P3& p0 = vp[M.source(h0).idx()]; const P3& p1 = vp[M.target(h0).idx()]; const P3& p2 = vp[M.target(M.next(h0)).idx()];
        const P3 x = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, y = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        const P3 c = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
        S.area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        for(HI h : halfedges_around_face(h0, M))
        {
          sv.insert(M.target(h).idx());
          se.insert(M.edge(h).idx());
          if(on_curve(h)) sh.push_back(h);
        }
      }
      HI h0 = cyc[0];
      for(HI h : cyc) if(M.source(h).idx() == mv[j]) h0 = h;
      const std::vector<HI> sc = cycle_from(h0);
      std::set<std::size_t> seen;
      for(HI h : sc) seen.insert(M.target(h).idx());
      const long chi = long(sv.size()) - long(se.size()) + long(nf);
      S.boundary_cycles = sc.size() == sh.size() ? 1 : 2;
      S.is_disk = S.boundary_cycles == 1 && seen.size() == sc.size() && chi == 1;
      if(!S.is_disk) return undo();
      S.corners = { mnode[j], B.corners[(j + 1) % n], mnode[(j + 1) % n], cnode };
      set_boundary_nodes(S, sc, mnode[j]);
      // the corners in this order along the cycle, from M_j
      std::vector<std::size_t> cpos;
      for(std::size_t k = 0; k < sc.size(); ++k)
      {
        const int nd = node_of[M.source(sc[k]).idx()];
        if(nd >= 0 && std::find(S.corners.begin(), S.corners.end(), std::size_t(nd)) != S.corners.end()) cpos.push_back(k);
      }
      if(cpos.size() != 4) return undo();
      for(int s = 0; s < 4; ++s)
        if(std::size_t(node_of[M.source(sc[cpos[std::size_t(s)]]).idx()]) != S.corners[std::size_t(s)]) return undo();
      for(int s = 0; s < 4; ++s)
        for(std::size_t k = cpos[std::size_t(s)]; k < (s == 3 ? sc.size() : cpos[std::size_t(s + 1)]); ++k)
        {
          const auto it = dir_curve.find(std::make_pair(std::size_t(M.source(sc[k]).idx()), std::size_t(M.target(sc[k]).idx())));
          if(it == dir_curve.end()) return undo();
          typename BD::Side_curve x;
          x.curve = it->second.first;
          x.forward = it->second.second;
          auto& side = S.sides[std::size_t(s)];
          if(side.empty() || side.back().curve != x.curve) side.push_back(x);
        }
      for(std::size_t nd : S.boundary_nodes)
        if(std::find(S.corners.begin(), S.corners.end(), nd) == S.corners.end()) S.t_junctions.push_back(nd);
      bd.blocks[index[j]] = S;
    }
    const long euler_after = long(bd.nodes.size()) - long(bd.curves.size()) + long(bd.blocks.size());
    if(euler_after != euler_before) return undo();
    return 1;
  }
};

// the checks of build_surface_block_graph() again, after the splits: `valid`, `message`, the misplaced singularities
// (a split moves no singularity across blocks: the strictly-inside ones are kept from the first message)
template <class BD>
void recheck_validity(BD& bd, const std::vector<char>& s_interior, const std::vector<int>& s_quarters)
{
  const std::string old = bd.message;
  std::vector<std::string> parts;
  for(std::size_t a = 0; a < old.size();)
  {
    const std::size_t e = old.find("; ", a);
    parts.push_back(old.substr(a, e == std::string::npos ? std::string::npos : e - a));
    if(e == std::string::npos) break;
    a = e + 2;
  }
  const std::string no_sep = "no separatrix cuts the surface";
  bool had_no_sep = false;
  std::string defects_part;
  std::vector<std::string> inside;
  for(std::string p : parts)
  {
    if(p.compare(0, no_sep.size(), no_sep) == 0)
    {
      had_no_sep = true;
      const std::size_t e = p.find(", so its one block is not a four-sided disk");
      if(e == std::string::npos) continue;
      p = p.substr(e + std::string(", so its one block is not a four-sided disk").size());
      while(!p.empty() && (p[0] == ';' || p[0] == ' ')) p.erase(0, 1);
      if(p.empty()) continue;
    }
    if(p.find(" defects while inserting the separatrices into the mesh") != std::string::npos) defects_part = p + "; ";
    else if(p.find("is strictly inside a block") != std::string::npos) inside.push_back(p + "; ");
  }
  bd.valid = defects_part.empty();
  bd.message = defects_part;
  check_surface_blocks(bd);
  bd.stats.singularities_misplaced = inside.size();
  for(const auto& p : inside) { bd.message += p; bd.valid = false; }
  check_surface_singular_nodes(bd, s_interior, s_quarters);
  check_surface_graph(bd, had_no_sep);
}

} // namespace polygon_split

// the polygon split rule (see the top of this file) on a surface decomposition; `s_interior` and `s_quarters` as
// given to build_surface_block_graph() (one per singularity). Returns the number of blocks split.
template <class BD>
std::size_t split_polygonal_blocks(BD& bd, const std::vector<char>& s_interior, const std::vector<int>& s_quarters)
{
  if(!bd.surface || bd.valid || s_interior.size() != s_quarters.size()) return 0;
  polygon_split::Splitter<BD> sp(bd);
  std::size_t split = 0;
  const std::size_t nb = bd.blocks.size();
  for(std::size_t b = 0; b < nb; ++b)
  {
    const auto& B = bd.blocks[b];
    const std::size_t n = B.corners.size();
    if(!B.is_disk || !B.reflex_nodes.empty() || n < 3 || n == 4 || n > 8) continue;
    if(sp.split(b)) ++split;
  }
  if(split == 0) return 0;
  std::set<std::size_t> tj;
  double area = 0.;
  for(const auto& B : bd.blocks) { tj.insert(B.t_junctions.begin(), B.t_junctions.end()); area += B.area; }
  bd.stats.t_junctions = tj.size();
  bd.area = area;
  bd.stats.polygon_blocks_split += split;
  polygon_split::recheck_validity(bd, s_interior, s_quarters);
  return split;
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_POLYGON_BLOCK_SPLIT_H
