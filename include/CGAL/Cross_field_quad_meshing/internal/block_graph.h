// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_BLOCK_GRAPH_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_BLOCK_GRAPH_H

// Construction of the block graph of `build_block_decomposition()`. Included by
// block_decomposition.h after the definition of `Block_decomposition`: do not include it directly.

#include <CGAL/Cross_field_quad_meshing/internal/streamline.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

struct Bg_face_info
{
  int level = -1;  // nesting level across the boundary constraints (odd: in the domain)
  int block = -1;
};

typedef CGAL::Exact_predicates_inexact_constructions_kernel Bg_kernel;
typedef CGAL::Triangulation_vertex_base_with_info_2<int, Bg_kernel> Bg_vb;
typedef CGAL::Constrained_triangulation_face_base_2<Bg_kernel> Bg_cfb;
typedef CGAL::Triangulation_face_base_with_info_2<Bg_face_info, Bg_kernel, Bg_cfb> Bg_fb;
typedef CGAL::Triangulation_data_structure_2<Bg_vb, Bg_fb> Bg_tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<Bg_kernel, Bg_tds, CGAL::Exact_predicates_tag> Bg_cdt;
typedef CGAL::Constrained_triangulation_plus_2<Bg_cdt> Bg_ctp;

inline std::pair<int, int> bg_key(int a, int b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); }

// ccw angle from direction a to direction b, in [0, 2 pi)
inline double ccw_angle(const V2& a, const V2& b)
{
  double t = std::atan2(cross(a, b), dot(a, b));
  if(t < 0.) t += 2. * CGAL_PI;
  return t;
}

// Two domain corners one boundary edge apart turn a block's boundary like one corner: woody.obj's crotch has a
// 270- and a 214-degree corner 11 units apart (h = 11.7), together a 304-degree corner, which with the -1/4
// singularity beside it holds 4 blocks. The field treats them as one (the crotch starts 3 separatrices, one dropped
// as a copy), so the block that owns the short boundary edge between them gets a corner at each end of it: 5
// corners. When a block has more than 4 corners, two consecutive ones that are domain corners joined only by a
// boundary piece shorter than 1.5 chords (`chord`, the mean edge length), whose angles a and b add up to one block
// corner (a + b - 180 below the 150 degrees of the corner test), count as one: the one with the larger angle (the
// flatter) becomes a node of the side, where the side bends by 180 - its angle. Two right angles one edge apart (the
// tip of a one-edge-thick serif: a + b - 180 = 0) are a side of their own and are left alone by the 30-degree floor.
template <class Block, class Node>
void merge_corner_pairs(Block& B, const std::vector<int>& cycle, std::vector<std::size_t>& corner_pos,
                        const std::vector<int>& node_of, const std::vector<V2>& vpos,
                        const std::map<std::pair<int, int>, int>& edge_loop, double chord,
                        const std::vector<Node>& nodes, std::set<std::size_t>& tj_nodes)
{
  const std::size_t m = cycle.size();
  auto angle_at = [&](std::size_t k) {
    const std::size_t n = std::size_t(node_of[cycle[k]]);
    const auto it = std::find(B.boundary_nodes.begin(), B.boundary_nodes.end(), n);
    return B.node_angles_degrees[std::size_t(it - B.boundary_nodes.begin())];
  };
  // the cycle from position k0 to k1 is one boundary piece without another node, shorter than 1.5 chords
  auto short_boundary_piece = [&](std::size_t k0, std::size_t k1) {
    double len = 0.;
    for(std::size_t k = k0; k != k1; k = (k + 1) % m)
    {
      const std::size_t kn = (k + 1) % m;
      if(kn != k1 && node_of[cycle[kn]] >= 0) return false;
      if(!edge_loop.count(bg_key(cycle[k], cycle[kn]))) return false;
      len += norm(vpos[cycle[kn]] - vpos[cycle[k]]);
    }
    return len < 1.5 * chord;
  };
  bool merged = true;
  while(merged && B.corners.size() > 4)
  {
    merged = false;
    const std::size_t nc = B.corners.size();
    for(std::size_t i = 0; i < nc && !merged; ++i)
    {
      const std::size_t j = (i + 1) % nc;
      if(nodes[B.corners[i]].corner < 0 || nodes[B.corners[j]].corner < 0) continue;
      if(!short_boundary_piece(corner_pos[i], corner_pos[j])) continue;
      const double a = angle_at(corner_pos[i]), b = angle_at(corner_pos[j]);
      if(!(a + b - 180. < 150. && a + b - 180. > 30.)) continue;
      const std::size_t drop = a > b ? i : j;
      B.t_junctions.push_back(B.corners[drop]);
      tj_nodes.insert(B.corners[drop]);
      B.corners.erase(B.corners.begin() + long(drop));
      corner_pos.erase(corner_pos.begin() + long(drop));
      merged = true;
    }
  }
}

template <class Tracer, class BD>
void build_block_graph(const Tracer& tr,
                       std::vector<std::vector<V2> > polylines,      // kept separatrices
                       const std::vector<std::size_t>& ids,          // their ids
                       const std::vector<V2>& spos, const std::vector<char>& s_interior,
                       const std::vector<int>& s_quarters,            // index of each singularity, in quarters
                       const std::vector<int>& s_wall,                // blocks meeting at a boundary node singularity, else 0
                       const std::vector<V2>& cpos,
                       BD& bd,
                       std::vector<std::vector<std::size_t> >& triangular)
{
  typedef typename BD::Point_3 Point_3;
  typedef typename Bg_ctp::Vertex_handle Vertex_handle;
  typedef typename Bg_ctp::Face_handle Face_handle;
  typedef Bg_kernel::Point_2 P2;
  const double tol = 1e-9 * (std::max)(1e-300, tr.diagonal);

  // --- clean the polylines and snap the ends onto the boundary and onto the other polylines
  for(auto& p : polylines)
  {
    std::vector<V2> q;
    for(const V2& x : p) if(q.empty() || norm(x - q.back()) > 0.) q.push_back(x);
    p = q;
  }
  // splits of boundary segments: segment -> (parameter, point)
  std::map<std::size_t, std::vector<std::pair<double, V2> > > bsplit;
  std::vector<std::vector<std::pair<std::pair<std::size_t, double>, V2> > > psplit(polylines.size());
  for(std::size_t i = 0; i < polylines.size(); ++i)
  {
    if(polylines[i].size() < 2) continue;
    for(int end = 0; end < 2; ++end)
    {
      V2& E = end == 0 ? polylines[i].front() : polylines[i].back();
      bool done = false;
      for(std::size_t k = 0; k < tr.boundary.size() && !done; ++k)
      {
        const Boundary_segment& s = tr.boundary[k];
        if(point_segment_distance(E, s.a, s.b) >= tol) continue;
        if(norm(E - s.a) < tol) { E = s.a; done = true; break; }
        if(norm(E - s.b) < tol) { E = s.b; done = true; break; }
        const V2 d = s.b - s.a;
        bsplit[k].push_back(std::make_pair(dot(E - s.a, d) / dot(d, d), E));
        done = true;
      }
      if(done) continue;
      for(std::size_t j = 0; j < polylines.size() && !done; ++j)
      {
        if(j == i) continue;
        const std::vector<V2>& Q = polylines[j];
        for(std::size_t b = 0; b + 1 < Q.size(); ++b)
        {
          if(point_segment_distance(E, Q[b], Q[b + 1]) >= tol) continue;
          if(norm(E - Q[b]) < tol) { E = Q[b]; done = true; break; }
          if(norm(E - Q[b + 1]) < tol) { E = Q[b + 1]; done = true; break; }
          const V2 d = Q[b + 1] - Q[b];
          psplit[j].push_back(std::make_pair(std::make_pair(b, dot(E - Q[b], d) / dot(d, d)), E));
          done = true;
          break;
        }
      }
    }
  }
  for(std::size_t j = 0; j < polylines.size(); ++j)
  {
    if(psplit[j].empty()) continue;
    std::sort(psplit[j].begin(), psplit[j].end(), [](const std::pair<std::pair<std::size_t, double>, V2>& a,
                                                      const std::pair<std::pair<std::size_t, double>, V2>& b) { return a.first < b.first; });
    std::vector<V2> q;
    std::size_t k = 0;
    for(std::size_t b = 0; b < polylines[j].size(); ++b)
    {
      q.push_back(polylines[j][b]);
      while(k < psplit[j].size() && psplit[j][k].first.first == b) { if(psplit[j][k].second != q.back()) q.push_back(psplit[j][k].second); ++k; }
    }
    polylines[j] = q;
  }

  // --- boundary loops with the splits
  std::vector<std::vector<V2> > loops(tr.number_of_loops);
  for(std::size_t k = 0; k < tr.boundary.size(); ++k)
  {
    const Boundary_segment& s = tr.boundary[k];
    loops[s.loop].push_back(s.a);
    auto it = bsplit.find(k);
    if(it == bsplit.end()) continue;
    std::vector<std::pair<double, V2> > sp = it->second;
    std::sort(sp.begin(), sp.end(), [](const std::pair<double, V2>& a, const std::pair<double, V2>& b) { return a.first < b.first; });
    for(const auto& x : sp) if(x.second != loops[s.loop].back()) loops[s.loop].push_back(x.second);
  }

  // --- constrained triangulation
  Bg_ctp ct;
  std::vector<typename Bg_ctp::Constraint_id> loop_cid, sep_cid;
  auto to_p2 = [](const V2& v) { return P2(v.x, v.y); };
  for(const auto& L : loops)
  {
    std::vector<P2> pts;
    for(const V2& v : L) pts.push_back(to_p2(v));
    loop_cid.push_back(ct.insert_constraint(pts.begin(), pts.end(), true));
  }
  std::vector<char> inserted(polylines.size(), 0);
  for(std::size_t i = 0; i < polylines.size(); ++i)
  {
    if(polylines[i].size() < 2) continue;
    std::vector<P2> pts;
    for(const V2& v : polylines[i]) pts.push_back(to_p2(v));
    sep_cid.push_back(ct.insert_constraint(pts.begin(), pts.end(), false));
    inserted[i] = 1;
  }
  std::vector<Vertex_handle> vh;
  std::vector<V2> vpos;
  for(Vertex_handle v : ct.finite_vertex_handles())
  {
    v->info() = int(vh.size());
    vh.push_back(v);
    vpos.push_back(V2(v->point().x(), v->point().y()));
  }
  std::map<std::pair<int, int>, int> edge_loop, edge_sep;
  for(std::size_t l = 0; l < loop_cid.size(); ++l)
  {
    int prev = -1;
    for(auto it = ct.vertices_in_constraint_begin(loop_cid[l]); it != ct.vertices_in_constraint_end(loop_cid[l]); ++it)
    {
      const int cur = (*it)->info();
      if(prev >= 0 && prev != cur) edge_loop.insert(std::make_pair(bg_key(prev, cur), int(l)));
      prev = cur;
    }
  }
  {
    std::size_t c = 0;
    for(std::size_t i = 0; i < polylines.size(); ++i)
    {
      if(!inserted[i]) continue;
      int prev = -1;
      for(auto it = ct.vertices_in_constraint_begin(sep_cid[c]); it != ct.vertices_in_constraint_end(sep_cid[c]); ++it)
      {
        const int cur = (*it)->info();
        if(prev >= 0 && prev != cur) edge_sep.insert(std::make_pair(bg_key(prev, cur), int(ids[i])));
        prev = cur;
      }
      ++c;
    }
  }
  auto is_boundary_edge = [&](Face_handle f, int i) {
    if(!f->is_constrained(i)) return false;
    const Vertex_handle a = f->vertex(Bg_ctp::ccw(i)), b = f->vertex(Bg_ctp::cw(i));
    if(ct.is_infinite(a) || ct.is_infinite(b)) return false;
    return edge_loop.count(bg_key(a->info(), b->info())) > 0;
  };

  // --- nesting levels
  for(Face_handle f : ct.all_face_handles()) f->info() = Bg_face_info();
  {
    std::deque<Face_handle> next_level;
    next_level.push_back(ct.infinite_face());
    ct.infinite_face()->info().level = 0;
    while(!next_level.empty())
    {
      const Face_handle seed = next_level.front();
      next_level.pop_front();
      const int lev = seed->info().level;
      std::deque<Face_handle> q(1, seed);
      while(!q.empty())
      {
        const Face_handle f = q.front(); q.pop_front();
        for(int i = 0; i < 3; ++i)
        {
          const Face_handle n = f->neighbor(i);
          if(n->info().level != -1) continue;
          if(is_boundary_edge(f, i)) { n->info().level = lev + 1; next_level.push_back(n); }
          else { n->info().level = lev; q.push_back(n); }
        }
      }
    }
  }
  auto in_domain = [&](Face_handle f) { return !ct.is_infinite(f) && (f->info().level % 2 == 1); };

  // --- blocks
  int nblocks = 0;
  for(Face_handle f : ct.finite_face_handles())
  {
    if(!in_domain(f) || f->info().block >= 0) continue;
    std::deque<Face_handle> q(1, f);
    f->info().block = nblocks;
    while(!q.empty())
    {
      const Face_handle g = q.front(); q.pop_front();
      for(int i = 0; i < 3; ++i)
      {
        if(g->is_constrained(i)) continue;
        const Face_handle n = g->neighbor(i);
        if(!in_domain(n) || n->info().block >= 0) continue;
        n->info().block = nblocks;
        q.push_back(n);
      }
    }
    ++nblocks;
  }

  // --- output triangulation
  std::vector<typename BD::Mesh::Vertex_index> mv(vh.size());
  {
    std::vector<char> used(vh.size(), 0);
    for(Face_handle f : ct.finite_face_handles())
      if(in_domain(f)) for(int i = 0; i < 3; ++i) used[f->vertex(i)->info()] = 1;
    for(std::size_t i = 0; i < vh.size(); ++i)
      if(used[i]) mv[i] = bd.triangulation.add_vertex(Point_3(vpos[i].x, vpos[i].y, tr.z0));
    for(Face_handle f : ct.finite_face_handles())
    {
      if(!in_domain(f)) continue;
      auto fi = bd.triangulation.add_face(mv[f->vertex(0)->info()], mv[f->vertex(1)->info()], mv[f->vertex(2)->info()]);
      if(fi == BD::Mesh::null_face()) continue;
      if(bd.face_block.size() <= std::size_t(fi.idx())) bd.face_block.resize(fi.idx() + 1, -1);
      bd.face_block[fi.idx()] = f->info().block;
    }
  }

  // --- nodes
  std::vector<int> degree(vh.size(), 0);
  std::vector<char> on_boundary(vh.size(), 0);
  for(auto e : ct.finite_edges())
  {
    if(!e.first->is_constrained(e.second)) continue;
    const int a = e.first->vertex(Bg_ctp::ccw(e.second))->info(), b = e.first->vertex(Bg_ctp::cw(e.second))->info();
    ++degree[a]; ++degree[b];
    if(edge_loop.count(bg_key(a, b))) on_boundary[a] = on_boundary[b] = 1;
  }
  std::map<std::pair<double, double>, int> sing_at, corner_at;
  for(std::size_t k = 0; k < spos.size(); ++k)
    if(s_interior[k] || (k < s_wall.size() && s_wall[k] > 0)) sing_at[std::make_pair(spos[k].x, spos[k].y)] = int(k);
  for(std::size_t k = 0; k < cpos.size(); ++k) corner_at[std::make_pair(cpos[k].x, cpos[k].y)] = int(k);
  std::vector<int> node_of(vh.size(), -1);
  auto make_node = [&](int v, Block_node_kind kind) {
    typename BD::Node n;
    n.position = Point_3(vpos[v].x, vpos[v].y, tr.z0);
    n.kind = kind;
    n.degree = degree[v];
    n.vertex = std::size_t(mv[v].idx());
    auto s = sing_at.find(std::make_pair(vpos[v].x, vpos[v].y));
    if(s != sing_at.end()) n.singularity = s->second;
    auto c = corner_at.find(std::make_pair(vpos[v].x, vpos[v].y));
    if(c != corner_at.end()) n.corner = c->second;
    node_of[v] = int(bd.nodes.size());
    bd.nodes.push_back(n);
  };
  for(std::size_t v = 0; v < vh.size(); ++v)
  {
    if(degree[v] == 0) continue;
    const std::pair<double, double> key(vpos[v].x, vpos[v].y);
    const bool sing = sing_at.count(key) > 0, corner = corner_at.count(key) > 0;
    if(degree[v] == 2 && !sing && !corner) continue;
    Block_node_kind kind;
    if(sing) kind = Block_node_kind::SINGULARITY;
    else if(corner) kind = Block_node_kind::CORNER;
    else if(on_boundary[v]) kind = Block_node_kind::BOUNDARY_HIT;
    else if(degree[v] == 1) kind = Block_node_kind::END;
    else if(degree[v] == 3) kind = Block_node_kind::T_JUNCTION;
    else kind = Block_node_kind::INTERSECTION;
    make_node(int(v), kind);
  }

  // --- curves
  std::map<std::pair<int, int>, std::pair<int, bool> > dir_curve; // directed edge -> (curve, forward)
  std::set<std::pair<int, int> > visited;
  std::vector<std::vector<int> > adj(vh.size());
  for(auto e : ct.finite_edges())
  {
    if(!e.first->is_constrained(e.second)) continue;
    const int a = e.first->vertex(Bg_ctp::ccw(e.second))->info(), b = e.first->vertex(Bg_ctp::cw(e.second))->info();
    adj[a].push_back(b); adj[b].push_back(a);
  }
  for(std::size_t v = 0; v < vh.size(); ++v) std::sort(adj[v].begin(), adj[v].end());
  auto walk = [&](int start, int first) {
    std::vector<int> seq = { start, first };
    visited.insert(bg_key(start, first));
    int prev = start, cur = first;
    while(node_of[cur] < 0)
    {
      int nxt = -1;
      for(int w : adj[cur]) if(w != prev && !visited.count(bg_key(cur, w))) { nxt = w; break; }
      if(nxt < 0) break;
      visited.insert(bg_key(cur, nxt));
      seq.push_back(nxt);
      prev = cur; cur = nxt;
    }
    typename BD::Curve c;
    for(int v : seq) { c.points.push_back(Point_3(vpos[v].x, vpos[v].y, tr.z0)); c.vertices.push_back(std::size_t(mv[v].idx())); }
    c.source = std::size_t(node_of[seq.front()]);
    c.target = std::size_t(node_of[seq.back()] >= 0 ? node_of[seq.back()] : node_of[seq.front()]);
    const std::pair<int, int> k0 = bg_key(seq[0], seq[1]);
    auto s = edge_sep.find(k0);
    if(s != edge_sep.end()) c.separatrix = s->second;
    auto l = edge_loop.find(k0);
    if(l != edge_loop.end()) c.boundary_loop = l->second;
    const int cid = int(bd.curves.size());
    for(std::size_t k = 0; k + 1 < seq.size(); ++k)
    {
      dir_curve[std::make_pair(seq[k], seq[k + 1])] = std::make_pair(cid, true);
      dir_curve[std::make_pair(seq[k + 1], seq[k])] = std::make_pair(cid, false);
    }
    bd.curves.push_back(c);
  };
  for(std::size_t n = 0; n < bd.nodes.size(); ++n)
  {
    int v = -1;
    for(std::size_t i = 0; i < vh.size(); ++i) if(node_of[i] == int(n)) { v = int(i); break; }
    for(int w : adj[v]) if(!visited.count(bg_key(v, w))) walk(v, w);
  }
  for(std::size_t v = 0; v < vh.size(); ++v)
    for(int w : adj[v])
      if(!visited.count(bg_key(int(v), w)))
      {
        make_node(int(v), Block_node_kind::LOOP_POINT);
        walk(int(v), w);
      }
  // graph components (union-find on nodes)
  {
    std::vector<std::size_t> parent(bd.nodes.size());
    for(std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    std::function<std::size_t(std::size_t)> find = [&](std::size_t i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
    for(const auto& c : bd.curves) parent[find(c.source)] = find(c.target);
    bd.graph_components = 0;
    for(std::size_t i = 0; i < parent.size(); ++i) if(find(i) == i) ++bd.graph_components;
  }
  bd.holes = tr.number_of_loops > 0 ? tr.number_of_loops - 1 : 0;

  // --- block boundaries, corners, sides
  bd.blocks.resize(std::size_t(nblocks));
  std::vector<std::vector<std::pair<int, int> > > bedges(static_cast<std::size_t>(nblocks));
  for(Face_handle f : ct.finite_face_handles())
  {
    if(!in_domain(f)) continue;
    const int b = f->info().block;
    const auto& p0 = f->vertex(0)->point(); const auto& p1 = f->vertex(1)->point(); const auto& p2 = f->vertex(2)->point();
    bd.blocks[b].area += 0.5 * ((p1.x() - p0.x()) * (p2.y() - p0.y()) - (p1.y() - p0.y()) * (p2.x() - p0.x()));
    for(int i = 0; i < 3; ++i)
    {
      const Face_handle n = f->neighbor(i);
      if(in_domain(n) && n->info().block == b) continue;
      bedges[b].push_back(std::make_pair(f->vertex(Bg_ctp::ccw(i))->info(), f->vertex(Bg_ctp::cw(i))->info()));
    }
  }
  const double chord = tr.mean_edge_length;
  std::set<std::size_t> tj_nodes;
  triangular.clear();
  for(int b = 0; b < nblocks; ++b)
  {
    typename BD::Block& B = bd.blocks[b];
    bd.area += B.area;
    std::map<int, std::vector<int> > out;
    for(const auto& e : bedges[b]) out[e.first].push_back(e.second);
    bool pinch = false;
    for(const auto& o : out) if(o.second.size() > 1) pinch = true;
    std::set<std::pair<int, int> > used;
    std::vector<int> cycle;
    for(const auto& e0 : bedges[b])
    {
      if(used.count(e0)) continue;
      ++B.boundary_cycles;
      std::vector<int> cyc;
      std::pair<int, int> e = e0;
      while(!used.count(e))
      {
        used.insert(e);
        cyc.push_back(e.first);
        int nxt = -1;
        for(int w : out[e.second]) if(!used.count(std::make_pair(e.second, w))) { nxt = w; break; }
        if(nxt < 0) break;
        e = std::make_pair(e.second, nxt);
      }
      if(cyc.size() > cycle.size()) cycle = cyc;
    }
    B.is_disk = B.boundary_cycles == 1 && !pinch;
    const std::size_t m = cycle.size();
    if(m < 3) continue;
    // rotate so that the cycle starts at a node, if any
    std::size_t first_node = m;
    for(std::size_t k = 0; k < m; ++k) if(node_of[cycle[k]] >= 0) { first_node = k; break; }
    if(first_node == m) continue;
    std::rotate(cycle.begin(), cycle.begin() + first_node, cycle.end());
    std::vector<std::size_t> node_pos;
    for(std::size_t k = 0; k < m; ++k) if(node_of[cycle[k]] >= 0) node_pos.push_back(k);
    auto point_along = [&](std::size_t k, int dirn) {
      // the point at arc length min(chord, half the way to the next node) from cycle[k], forward (+1) or backward (-1)
      double to_node = 0.;
      std::size_t j = k;
      for(std::size_t step = 0; step < m; ++step)
      {
        const std::size_t nj = (j + m + dirn) % m;
        to_node += norm(vpos[cycle[nj]] - vpos[cycle[j]]);
        j = nj;
        if(node_of[cycle[j]] >= 0) break;
      }
      const double target = (std::min)(chord, 0.5 * to_node);
      double acc = 0.;
      j = k;
      for(std::size_t step = 0; step < m; ++step)
      {
        const std::size_t nj = (j + m + dirn) % m;
        const double l = norm(vpos[cycle[nj]] - vpos[cycle[j]]);
        if(acc + l >= target && l > 0.)
          return vpos[cycle[j]] + (vpos[cycle[nj]] - vpos[cycle[j]]) * ((target - acc) / l);
        acc += l;
        j = nj;
      }
      return vpos[cycle[(k + 1) % m]];
    };
    std::vector<std::size_t> corner_pos;
    for(std::size_t k : node_pos)
    {
      const V2 v = vpos[cycle[k]];
      const V2 F = point_along(k, +1), Bk = point_along(k, -1);
      const double ang = ccw_angle(F - v, Bk - v) * 180. / CGAL_PI;
      B.boundary_nodes.push_back(std::size_t(node_of[cycle[k]]));
      B.node_angles_degrees.push_back(ang);
      if(ang < 150.) { B.corners.push_back(std::size_t(node_of[cycle[k]])); corner_pos.push_back(k); }
      else { B.t_junctions.push_back(std::size_t(node_of[cycle[k]])); tj_nodes.insert(std::size_t(node_of[cycle[k]])); }
      // a turn inwards (about 270 degrees: a concave corner whose separatrices are gone) is neither a corner nor a
      // point of a side: the block cannot be a structured grid
      if(ang > BD::reflex_angle_degrees) B.reflex_nodes.push_back(std::size_t(node_of[cycle[k]]));
    }
    merge_corner_pairs(B, cycle, corner_pos, node_of, vpos, edge_loop, chord, bd.nodes, tj_nodes);
    if(B.corners.size() == 4)
    {
      for(int s = 0; s < 4; ++s)
      {
        const std::size_t k0 = corner_pos[s], k1 = corner_pos[(s + 1) % 4];
        const std::size_t count = (k1 + m - k0) % m;
        for(std::size_t t = 0; t < count; ++t)
        {
          const std::size_t k = (k0 + t) % m;
          const auto it = dir_curve.find(std::make_pair(cycle[k], cycle[(k + 1) % m]));
          if(it == dir_curve.end()) continue;
          typename BD::Side_curve sc;
          sc.curve = std::size_t(it->second.first);
          sc.forward = it->second.second;
          if(B.sides[s].empty() || B.sides[s].back().curve != sc.curve) B.sides[s].push_back(sc);
        }
      }
    }
    if(B.is_disk && B.corners.size() == 3)
    {
      std::set<std::size_t> seps;
      for(std::size_t k = 0; k < m; ++k)
      {
        const auto it = dir_curve.find(std::make_pair(cycle[k], cycle[(k + 1) % m]));
        if(it != dir_curve.end() && bd.curves[it->second.first].separatrix >= 0) seps.insert(std::size_t(bd.curves[it->second.first].separatrix));
      }
      if(!seps.empty()) triangular.push_back(std::vector<std::size_t>(seps.begin(), seps.end()));
    }
  }
  bd.stats.t_junctions = tj_nodes.size();
  for(std::size_t i = 0; i < polylines.size(); ++i) if(inserted[i]) bd.used_separatrices.push_back(ids[i]);
  bd.stats.separatrices_used = bd.used_separatrices.size();

  // --- validity
  bd.valid = true;
  bd.message.clear();
  std::size_t bad = 0;
  for(std::size_t b = 0; b < bd.blocks.size(); ++b)
    if(!bd.blocks[b].is_valid())
    {
      const auto& B = bd.blocks[b];
      if(bad++ < 5)
      {
        bd.message += "block " + std::to_string(b) + (B.is_disk ? "" : " is not a disk and") + " has " +
                      std::to_string(B.corners.size()) + " corners";
        for(std::size_t n : B.reflex_nodes)
        {
          const auto it = std::find(B.boundary_nodes.begin(), B.boundary_nodes.end(), n);
          const double ang = B.node_angles_degrees[std::size_t(it - B.boundary_nodes.begin())];
          const int c = bd.nodes[n].corner;
          bd.message += ", a reflex turn of " + std::to_string(int(std::lround(ang))) + " degrees at node " + std::to_string(n) +
                        (c >= 0 ? " (corner " + std::to_string(c) + ")" : "");
        }
        bd.message += "; ";
      }
      bd.valid = false;
    }
  auto wall_blocks = [&](std::size_t k) { return k < s_wall.size() ? s_wall[k] : 0; };
  for(std::size_t k = 0; k < spos.size(); ++k)
  {
    if(!s_interior[k] && wall_blocks(k) == 0) continue;
    bool found = false;
    for(const auto& n : bd.nodes) if(n.singularity == int(k)) found = true;
    if(!found)
    {
      bd.valid = false;
      ++bd.stats.singularities_misplaced;
      bd.message += "singularity " + std::to_string(k) + (s_interior[k] ? " is strictly inside a block; " : " (a boundary node) is no node; ");
    }
  }
  // a singular node must be a corner of every block it touches, and an interior singularity of index k/4 must
  // touch exactly 4 - k blocks (3 for +1/4, 5 for -1/4), a boundary node the n it was given: otherwise it lies on a
  // block side, or an extra curve ends at it, and the quad mesh cannot have its irregular vertex there
  for(std::size_t n = 0; n < bd.nodes.size(); ++n)
  {
    const int k = bd.nodes[n].singularity;
    if(k < 0 || (!s_interior[std::size_t(k)] && wall_blocks(std::size_t(k)) == 0)) continue;
    std::size_t touching = 0;
    bool on_side = false;
    for(std::size_t b = 0; b < bd.blocks.size(); ++b)
    {
      const auto& B = bd.blocks[b];
      const std::size_t occ = std::size_t(std::count(B.boundary_nodes.begin(), B.boundary_nodes.end(), n));
      if(occ == 0) continue;
      touching += occ;
      if(std::size_t(std::count(B.corners.begin(), B.corners.end(), n)) != occ)
      {
        on_side = true;
        bd.message += "singularity " + std::to_string(k) + " is on a side of block " + std::to_string(b) + ", not at a corner; ";
      }
    }
    const int expected = wall_blocks(std::size_t(k)) > 0 ? wall_blocks(std::size_t(k))
                       : k < int(s_quarters.size()) ? 4 - s_quarters[std::size_t(k)] : -1;
    if(on_side || (expected > 0 && int(touching) != expected)) { bd.valid = false; ++bd.stats.singularities_misplaced; }
    if(expected > 0 && int(touching) != expected)
    {
      bd.message += "singularity " + std::to_string(k) + " of index " + std::to_string(s_quarters[std::size_t(k)]) + "/4" +
                    (wall_blocks(std::size_t(k)) > 0 ? " (a boundary node)" : "") + " touches " +
                    std::to_string(touching) + " blocks, expected " + std::to_string(expected) + "; ";
    }
  }
  if(bd.blocks.empty()) { bd.valid = false; bd.message += "no block; "; }
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_BLOCK_GRAPH_H
