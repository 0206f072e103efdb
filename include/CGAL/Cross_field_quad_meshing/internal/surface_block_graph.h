// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_GRAPH_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_GRAPH_H

// Block graph of `build_block_decomposition()` on a curved surface. Included by block_decomposition.h
// after the definition of `Block_decomposition`: do not include it directly.
//
// The separatrix polylines are cut into the input mesh: every segment of a polyline lies in one face
// (`Separatrix::segment_faces`), so each face that meets a polyline is re-triangulated on its own, in its
// plane, by a constrained Delaunay triangulation (exact predicates) of its corners, of the points where
// polylines cross its edges and of the polyline segments inside it; crossings of separatrices inside the
// face become vertices there. Points on an edge are identified by the edge and the parameter along it, so
// the two faces of an edge see the same points and the pieces glue into one conforming mesh. An edge
// point closer than 1% of the edge to a vertex is snapped to that vertex (no slivers; the polyline then
// runs through the vertex, which both faces of the edge contain). Blocks are the connected components of
// faces across edges that are neither separatrix nor border edges.

#include <CGAL/Cross_field_quad_meshing/internal/surface_streamline.h>
#include <CGAL/Cross_field_quad_meshing/internal/polygon_block_split.h> // the ride-on's comparison after the split
#include <CGAL/Cross_field_quad_meshing/internal/surface_block_checks.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace internal {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Sbg_kernel;
typedef CGAL::Triangulation_vertex_base_with_info_2<long, Sbg_kernel> Sbg_vb;
typedef CGAL::Constrained_triangulation_face_base_2<Sbg_kernel> Sbg_cfb;
typedef CGAL::Triangulation_face_base_with_info_2<int, Sbg_kernel, Sbg_cfb> Sbg_fb;
typedef CGAL::Triangulation_data_structure_2<Sbg_vb, Sbg_fb> Sbg_tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<Sbg_kernel, Sbg_tds, CGAL::Exact_predicates_tag> Sbg_cdt;
typedef CGAL::Constrained_triangulation_plus_2<Sbg_cdt> Sbg_ctp;

// where a polyline point is, once edge points near a vertex are snapped
struct Surface_location
{
  int kind = 2;             // 0 vertex, 1 edge, 2 face
  std::size_t id = 0;       // dense vertex, edge or face index
  double t = 0.;            // edge: parameter from source(halfedge(e)) to its target
  std::array<double, 3> w = {{ 0., 0., 0. }}; // face: barycentric coordinates
};

template <class Tracer>
Surface_location surface_location(const Tracer& tr, std::size_t f, const std::array<double, 3>& w, double snap)
{
  const auto& F = tr.fd[f];
  Surface_location L;
  int zeros = 0, nz = 0;
  for(int k = 0; k < 3; ++k) { if(w[k] == 0.) ++zeros; else nz = k; }
  if(zeros >= 2) { L.kind = 0; L.id = F.v[nz]; return L; }
  if(zeros == 1)
  {
    int k = 0;
    for(int j = 0; j < 3; ++j) if(w[j] == 0.) k = j;
    const int a = (k + 1) % 3, b = (k + 2) % 3; // side a: corner a -> corner b
    const std::size_t e = F.e[a];
    const bool same = tr.vertex_index(source(halfedge(tr.edge_of[e], tr.tm), tr.tm)) == F.v[a];
    const double t = (same ? w[b] : w[a]) / (w[a] + w[b]);
    const std::size_t va = same ? F.v[a] : F.v[b], vb = same ? F.v[b] : F.v[a];
    if(t < snap) { L.kind = 0; L.id = va; return L; }
    if(t > 1. - snap) { L.kind = 0; L.id = vb; return L; }
    L.kind = 1; L.id = e; L.t = t;
    return L;
  }
  // a face point within `snap` of a corner (both other weights below it) is that corner, like an edge point: a
  // singularity measured at a vertex sits 1e-3 inside its face, and the separatrices leaving it cross the edges
  // next to that vertex within the edge snap, so they would all meet at the vertex and not at the singularity
  for(int k = 0; k < 3; ++k)
    if(w[(k + 1) % 3] < snap && w[(k + 2) % 3] < snap) { L.kind = 0; L.id = F.v[k]; return L; }
  L.kind = 2; L.id = f; L.w = w;
  return L;
}

// the nudged location of a singularity, as the tracer uses it
template <class Tracer, class Sing>
Surface_point surface_singularity_point(const Tracer& tr, const Sing& s)
{
  const std::size_t f = tr.face_index(s.face);
  Surface_point sp;
  sp.f = f;
  sp.w = tr.bary(f, tr.to_face(f, to_vec3(s.position)));
  for(int k = 0; k < 3; ++k) sp.w[k] = (std::max)(1e-3, sp.w[k]);
  Tracer::normalise(sp.w);
  return sp;
}

// Where the cut rule (see build_surface_block_decomposition()) starts a field line in a block that is not a disk:
// the middle of a piece of its boundary, heading into it, or, for a block without boundary, a point inside it.
struct Surface_cut_start
{
  std::size_t face = 0;                          // dense input face
  std::array<double, 3> w = {{ 0., 0., 0. }};    // barycentric coordinates in it
  Vec3 direction = Vec3::Zero();                 // into the block
  int separatrix = -1;                           // the start lies on this separatrix (-1: on the border or a sharp feature, or inside)
  long loop = -1;                                // on the border: its loop
  bool interior = false;                         // the block has no boundary: the line must close up
};

template <class Tracer, class Sep, class BD>
void build_surface_block_graph(const Tracer& tr, const std::vector<const Sep*>& seps,
                               const std::vector<Surface_point>& spos, const std::vector<char>& s_interior,
                               const std::vector<int>& s_quarters, const std::vector<std::size_t>& corner_vertices,
                               int euler_characteristic, BD& bd, std::vector<std::vector<std::size_t> >& triangular,
                               std::vector<Surface_cut_start>* cut_starts = nullptr,
                               const std::vector<std::size_t>& feature_corner_vertices = std::vector<std::size_t>())
{
  typedef typename BD::Point_3 Point_3;
  typedef typename BD::Mesh Mesh;
  typedef typename Mesh::Vertex_index VI;
  typedef typename Mesh::Halfedge_index HI;
  typedef typename Mesh::Face_index FI;
  typedef Sbg_kernel::Point_2 P2;
  const double snap = 1e-2;
  bd.surface = true;
  bd.euler_characteristic = euler_characteristic;

  // ---- global points: mesh vertices first, then edge points, face points, crossings (in order of creation)
  std::vector<Vec3> gpos(tr.vpos);
  std::map<std::pair<std::size_t, double>, long> edge_pt;
  std::map<std::tuple<std::size_t, double, double, double>, long> face_pt;
  std::vector<std::vector<std::pair<double, long> > > on_edge(tr.edge_of.size());
  std::vector<std::vector<long> > in_face(tr.fd.size());
  auto gid_of = [&](const Surface_location& L) -> long {
    if(L.kind == 0) return long(L.id);
    if(L.kind == 1)
    {
      auto it = edge_pt.find(std::make_pair(L.id, L.t));
      if(it != edge_pt.end()) return it->second;
      const auto h = halfedge(tr.edge_of[L.id], tr.tm);
      const Vec3 A = tr.vpos[tr.vertex_index(source(h, tr.tm))], B = tr.vpos[tr.vertex_index(target(h, tr.tm))];
      const long g = long(gpos.size());
      gpos.push_back(A + L.t * (B - A));
      edge_pt[std::make_pair(L.id, L.t)] = g;
      on_edge[L.id].push_back(std::make_pair(L.t, g));
      return g;
    }
    const auto key = std::make_tuple(L.id, L.w[0], L.w[1], L.w[2]);
    auto it = face_pt.find(key);
    if(it != face_pt.end()) return it->second;
    const long g = long(gpos.size());
    gpos.push_back(tr.point3(L.id, L.w));
    face_pt[key] = g;
    in_face[L.id].push_back(g);
    return g;
  };
  std::map<long, std::size_t> face_point_face; // face point gid -> face
  std::map<long, std::array<double, 3> > face_point_w;
  auto record_face_point = [&](const Surface_location& L, long g) {
    if(L.kind == 2) { face_point_face[g] = L.id; face_point_w[g] = L.w; }
  };
  // singularities: always points of the triangulation (so a singularity no separatrix reaches is found inside a block)
  std::vector<long> sing_gid(spos.size(), -1);
  for(std::size_t k = 0; k < spos.size(); ++k)
  {
    const Surface_location L = surface_location(tr, spos[k].f, spos[k].w, snap);
    sing_gid[k] = gid_of(L);
    record_face_point(L, sing_gid[k]);
  }
  // segments inside faces, and segments along an edge
  struct Seg { long a, b; int sep; };
  std::vector<std::vector<Seg> > face_segs(tr.fd.size());
  struct Along { std::size_t e; double ta, tb; int sep; };
  std::vector<Along> along;
  std::size_t defects = 0;
  auto on_side = [&](const Surface_location& L, std::size_t f, int side) {
    const auto& F = tr.fd[f];
    if(L.kind == 1) return L.id == F.e[side];
    if(L.kind == 0) return L.id == F.v[side] || L.id == F.v[(side + 1) % 3];
    return false;
  };
  auto param_on_edge = [&](const Surface_location& L, std::size_t e) {
    if(L.kind == 1) return L.t;
    return tr.vertex_index(source(halfedge(tr.edge_of[e], tr.tm), tr.tm)) == L.id ? 0. : 1.;
  };
  auto in_face_ok = [&](const Surface_location& L, std::size_t f) {
    if(L.kind == 2) return L.id == f;
    for(int k = 0; k < 3; ++k) if(on_side(L, f, k)) return true;
    return false;
  };
  for(const Sep* sp : seps)
  {
    const Sep& s = *sp;
    std::vector<Surface_location> locs;
    std::vector<long> g;
    for(std::size_t i = 0; i < s.points.size(); ++i)
    {
      locs.push_back(surface_location(tr, tr.face_index(s.faces[i]), s.barycentric[i], snap));
      g.push_back(gid_of(locs.back()));
      record_face_point(locs.back(), g.back());
    }
    for(std::size_t i = 0; i + 1 < s.points.size(); ++i)
    {
      if(g[i] == g[i + 1]) continue;
      const std::size_t f = tr.face_index(s.segment_faces[i]);
      if(!in_face_ok(locs[i], f) || !in_face_ok(locs[i + 1], f)) { ++defects; continue; }
      int common = -1;
      for(int k = 0; k < 3; ++k) if(on_side(locs[i], f, k) && on_side(locs[i + 1], f, k)) common = k;
      if(common >= 0)
      {
        const std::size_t e = tr.fd[f].e[common];
        along.push_back(Along{ e, param_on_edge(locs[i], e), param_on_edge(locs[i + 1], e), int(s.id) });
        continue;
      }
      face_segs[f].push_back(Seg{ g[i], g[i + 1], int(s.id) });
    }
  }

  // ---- re-triangulate the faces that meet a polyline
  std::vector<std::array<long, 3> > tris;
  std::vector<std::size_t> tri_src; // the input face of each triangle
  std::map<std::pair<long, long>, int> sep_edge; // (min gid, max gid) -> separatrix id
  auto ekey = [](long a, long b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); };
  for(auto& oe : on_edge) std::sort(oe.begin(), oe.end());
  for(std::size_t f = 0; f < tr.fd.size(); ++f)
  {
    const auto& F = tr.fd[f];
    bool busy = !face_segs[f].empty() || !in_face[f].empty();
    for(int k = 0; k < 3; ++k) if(!on_edge[F.e[k]].empty()) busy = true;
    if(!busy) { tris.push_back({{ long(F.v[0]), long(F.v[1]), long(F.v[2]) }}); tri_src.push_back(f); continue; }
    Sbg_ctp ct;
    std::map<long, typename Sbg_ctp::Vertex_handle> vh;
    auto insert_point = [&](long g, const V2& p) {
      auto it = vh.find(g);
      if(it != vh.end()) return it->second;
      auto v = ct.insert(P2(p.x, p.y));
      v->info() = g;
      vh[g] = v;
      return v;
    };
    std::vector<typename Sbg_ctp::Vertex_handle> chain;
    for(int k = 0; k < 3; ++k)
    {
      chain.push_back(insert_point(long(F.v[k]), F.q[k]));
      const std::size_t e = F.e[k];
      const bool same = tr.vertex_index(source(halfedge(tr.edge_of[e], tr.tm), tr.tm)) == F.v[k];
      std::vector<std::pair<double, long> > pts = on_edge[e];
      if(!same) { for(auto& p : pts) p.first = 1. - p.first; std::reverse(pts.begin(), pts.end()); }
      for(const auto& p : pts)
        chain.push_back(insert_point(p.second, F.q[k] + (F.q[(k + 1) % 3] - F.q[k]) * p.first));
    }
    for(long g : in_face[f]) insert_point(g, tr.point2(f, face_point_w[g]));
    // new vertices get info -1 (the CDT default-constructs info as 0: reset everything not inserted by us)
    std::set<typename Sbg_ctp::Vertex_handle> ours;
    for(const auto& x : vh) ours.insert(x.second);
    std::set<std::pair<typename Sbg_ctp::Vertex_handle, typename Sbg_ctp::Vertex_handle> > chain_edges;
    for(std::size_t i = 0; i < chain.size(); ++i)
    {
      const auto a = chain[i], b = chain[(i + 1) % chain.size()];
      ct.insert_constraint(a, b);
    }
    std::vector<std::pair<typename Sbg_ctp::Constraint_id, int> > cids;
    for(const Seg& s : face_segs[f])
    {
      auto ia = vh.find(s.a), ib = vh.find(s.b);
      if(ia == vh.end() || ib == vh.end()) { ++defects; continue; }
      const auto cid = ct.insert_constraint(ia->second, ib->second);
      if(cid != typename Sbg_ctp::Constraint_id(nullptr)) cids.push_back(std::make_pair(cid, s.sep));
    }
    // crossings created by the triangulation
    for(auto v : ct.finite_vertex_handles())
    {
      if(ours.count(v)) continue;
      const V2 p(v->point().x(), v->point().y());
      v->info() = long(gpos.size());
      gpos.push_back(F.p[0] + p.x * F.frame.x + p.y * F.frame.y);
    }
    // the boundary chain must have stayed as it was (a crossing on it would not be seen by the neighbour face)
    for(std::size_t i = 0; i < chain.size(); ++i)
    {
      const auto a = chain[i], b = chain[(i + 1) % chain.size()];
      typename Sbg_ctp::Face_handle fh; int idx;
      if(!ct.is_edge(a, b, fh, idx)) ++defects;
      chain_edges.insert(std::make_pair(a, b)); chain_edges.insert(std::make_pair(b, a));
    }
    for(const auto& c : cids)
    {
      long prev = -2;
      for(auto it = ct.vertices_in_constraint_begin(c.first); it != ct.vertices_in_constraint_end(c.first); ++it)
      {
        const long cur = (*it)->info();
        if(prev >= -1 && prev != cur) sep_edge.insert(std::make_pair(ekey(prev, cur), c.second));
        prev = cur;
      }
    }
    // faces inside the chain: flood from the infinite face without crossing it
    for(auto fh : ct.all_face_handles()) fh->info() = 0;
    std::deque<typename Sbg_ctp::Face_handle> q(1, ct.infinite_face());
    ct.infinite_face()->info() = 1;
    while(!q.empty())
    {
      const auto fh = q.front(); q.pop_front();
      for(int i = 0; i < 3; ++i)
      {
        const auto n = fh->neighbor(i);
        if(n->info()) continue;
        const auto a = fh->vertex(Sbg_ctp::ccw(i)), b = fh->vertex(Sbg_ctp::cw(i));
        if(chain_edges.count(std::make_pair(a, b))) continue;
        n->info() = 1;
        q.push_back(n);
      }
    }
    for(auto fh : ct.finite_face_handles())
      if(!fh->info()) { tris.push_back({{ fh->vertex(0)->info(), fh->vertex(1)->info(), fh->vertex(2)->info() }}); tri_src.push_back(f); }
  }

  // ---- the triangulation
  Mesh& M = bd.triangulation;
  for(const Vec3& p : gpos) M.add_vertex(Point_3(p.x(), p.y(), p.z()));
  std::vector<std::size_t> mface_src; // input face of each face of M
  for(std::size_t i = 0; i < tris.size(); ++i)
  {
    const auto& t = tris[i];
    if(t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) { ++defects; continue; }
    if(M.add_face(VI(std::uint32_t(t[0])), VI(std::uint32_t(t[1])), VI(std::uint32_t(t[2]))) == Mesh::null_face()) ++defects;
    else mface_src.push_back(tri_src[i]);
  }
  // along-edge pieces
  for(const Along& a : along)
  {
    std::vector<std::pair<double, long> > pts = on_edge[a.e];
    const auto h = halfedge(tr.edge_of[a.e], tr.tm);
    pts.insert(pts.begin(), std::make_pair(0., long(tr.vertex_index(source(h, tr.tm)))));
    pts.push_back(std::make_pair(1., long(tr.vertex_index(target(h, tr.tm)))));
    const double lo = (std::min)(a.ta, a.tb), hi = (std::max)(a.ta, a.tb);
    for(std::size_t i = 0; i + 1 < pts.size(); ++i)
      if(pts[i].first >= lo && pts[i + 1].first <= hi) sep_edge.insert(std::make_pair(ekey(pts[i].second, pts[i + 1].second), a.sep));
  }
  // sharp feature edges: their pieces between the points inserted on them (the ends of separatrices that
  // stopped there) are curves of the graph, like the border
  std::set<std::pair<long, long> > feature_piece;
  for(std::size_t e = 0; e < tr.edge_of.size(); ++e)
  {
    if(!tr.is_feature(e)) continue;
    const auto h = halfedge(tr.edge_of[e], tr.tm);
    long prev = long(tr.vertex_index(source(h, tr.tm)));
    for(const auto& pt : on_edge[e]) { feature_piece.insert(ekey(prev, pt.second)); prev = pt.second; }
    feature_piece.insert(ekey(prev, long(tr.vertex_index(target(h, tr.tm)))));
  }
  const std::size_t nv = M.number_of_vertices();
  auto vpt = [&](VI v) { return gpos[v.idx()]; };
  std::vector<int> edge_sep(M.number_of_edges(), -1);
  std::vector<char> constrained(M.number_of_edges(), 0);
  for(auto e : M.edges())
  {
    const HI h = M.halfedge(e);
    if(M.is_border(e)) constrained[e.idx()] = 1;
    auto it = sep_edge.find(ekey(long(M.source(h).idx()), long(M.target(h).idx())));
    if(it != sep_edge.end()) { constrained[e.idx()] = 1; edge_sep[e.idx()] = it->second; }
    if(!feature_piece.empty() && feature_piece.count(ekey(long(M.source(h).idx()), long(M.target(h).idx())))) constrained[e.idx()] = 1;
  }
  // A sharp feature chain that ends inside the surface (a crease fading out) bounds nothing past the last curve
  // that meets it: the piece from its loose end back to the first vertex where another constrained edge meets it is
  // a slit in a block (not a disk, its pinch points taken as corners). Such pieces are not curves of the graph.
  // Separatrix pieces and the border are kept; a singularity's vertex is not a loose end. A piece whose removal
  // would leave a separatrix end loose instead (a separatrix that stops on a feature segment floating inside the
  // surface, pruned from its other end already) is kept.
  if(!feature_piece.empty())
  {
    std::vector<int> cdeg(M.number_of_vertices(), 0);
    for(auto e : M.edges())
      if(constrained[e.idx()]) { const HI h = M.halfedge(e); ++cdeg[M.source(h).idx()]; ++cdeg[M.target(h).idx()]; }
    std::set<long> sing_vertex(sing_gid.begin(), sing_gid.end());
    auto loose = [&](std::size_t v) { return cdeg[v] == 1 && !sing_vertex.count(long(v)); };
    auto only_edge = [&](std::size_t v) { // the one constrained edge at v (cdeg[v] == 1), as a halfedge into v
      for(HI h : halfedges_around_target(M.halfedge(VI(std::uint32_t(v))), M)) if(constrained[M.edge(h).idx()]) return h;
      return HI();
    };
    auto is_piece = [&](HI h) { return !M.is_border(M.edge(h)) && !sep_edge.count(ekey(long(M.source(h).idx()), long(M.target(h).idx()))); };
    for(std::size_t v0 = 0; v0 < cdeg.size(); ++v0)
    {
      std::size_t v = v0;
      std::vector<HI> chain;
      while(loose(v))
      {
        const HI h = only_edge(v);
        if(h == HI() || !is_piece(h)) break;
        constrained[M.edge(h).idx()] = 0;
        --cdeg[v];
        chain.push_back(h);
        v = M.source(h).idx();
        --cdeg[v];
      }
      if(chain.empty() || !loose(v) || is_piece(only_edge(v))) continue;
      for(HI h : chain) { constrained[M.edge(h).idx()] = 1; ++cdeg[M.source(h).idx()]; ++cdeg[M.target(h).idx()]; } // a separatrix end left loose: undone
    }
  }
  // border loops of the triangulation
  std::vector<int> edge_loop(M.number_of_edges(), -1);
  int nloops = 0;
  for(auto h0 : M.halfedges())
  {
    if(!M.is_border(h0) || edge_loop[M.edge(h0).idx()] >= 0) continue;
    HI h = h0;
    do { edge_loop[M.edge(h).idx()] = nloops; h = M.next(h); } while(h != h0);
    ++nloops;
  }

  // ---- nodes
  std::vector<int> degree(nv, 0);
  std::vector<char> on_border(nv, 0);
  for(auto e : M.edges())
    if(constrained[e.idx()])
    {
      const HI h = M.halfedge(e);
      ++degree[M.source(h).idx()]; ++degree[M.target(h).idx()];
      if(M.is_border(e)) on_border[M.source(h).idx()] = on_border[M.target(h).idx()] = 1;
    }
  std::map<long, int> sing_at, corner_at;
  for(std::size_t k = 0; k < spos.size(); ++k) if(s_interior[k] || degree[std::size_t(sing_gid[k])] > 0) sing_at[sing_gid[k]] = int(k);
  for(std::size_t k = 0; k < corner_vertices.size(); ++k) corner_at[long(corner_vertices[k])] = int(k);
  // corners of sharp features: nodes (kind CORNER, no domain corner index) even where only two feature edges meet
  for(std::size_t v : feature_corner_vertices) if(!corner_at.count(long(v))) corner_at[long(v)] = -1;
  std::vector<int> node_of(nv, -1);
  std::vector<std::size_t> node_vertex;
  auto make_node = [&](std::size_t v, Block_node_kind kind) {
    typename BD::Node n;
    const Vec3 p = gpos[v];
    n.position = Point_3(p.x(), p.y(), p.z());
    n.kind = kind;
    n.degree = degree[v];
    auto s = sing_at.find(long(v)); if(s != sing_at.end()) n.singularity = s->second;
    auto c = corner_at.find(long(v)); if(c != corner_at.end()) n.corner = c->second;
    n.vertex = v;
    node_of[v] = int(bd.nodes.size());
    node_vertex.push_back(v);
    bd.nodes.push_back(n);
  };
  for(std::size_t v = 0; v < nv; ++v)
  {
    const bool sing = sing_at.count(long(v)) > 0, corner = corner_at.count(long(v)) > 0;
    if(degree[v] == 0 && !sing) continue;
    if(degree[v] == 2 && !sing && !corner) continue;
    Block_node_kind kind;
    if(sing) kind = Block_node_kind::SINGULARITY;
    else if(corner) kind = Block_node_kind::CORNER;
    else if(on_border[v]) kind = Block_node_kind::BOUNDARY_HIT;
    else if(degree[v] == 1) kind = Block_node_kind::END;
    else if(degree[v] == 3) kind = Block_node_kind::T_JUNCTION;
    else kind = Block_node_kind::INTERSECTION;
    make_node(v, kind);
  }

  // ---- curves: chains of constrained edges between nodes
  std::vector<std::vector<std::size_t> > adj(nv);
  for(auto e : M.edges())
    if(constrained[e.idx()])
    {
      const HI h = M.halfedge(e);
      adj[M.source(h).idx()].push_back(M.target(h).idx());
      adj[M.target(h).idx()].push_back(M.source(h).idx());
    }
  for(auto& a : adj) std::sort(a.begin(), a.end());
  std::set<std::pair<long, long> > visited;
  std::map<std::pair<std::size_t, std::size_t>, std::pair<int, bool> > dir_curve;
  auto edge_index = [&](std::size_t a, std::size_t b) {
    return M.edge(M.halfedge(VI(std::uint32_t(a)), VI(std::uint32_t(b)))).idx();
  };
  auto walk = [&](std::size_t start, std::size_t first) {
    std::vector<std::size_t> seq = { start, first };
    visited.insert(ekey(long(start), long(first)));
    std::size_t prev = start, cur = first;
    while(node_of[cur] < 0)
    {
      long nxt = -1;
      for(std::size_t w : adj[cur]) if(w != prev && !visited.count(ekey(long(cur), long(w)))) { nxt = long(w); break; }
      if(nxt < 0) break;
      visited.insert(ekey(long(cur), nxt));
      seq.push_back(std::size_t(nxt));
      prev = cur; cur = std::size_t(nxt);
    }
    typename BD::Curve c;
    for(std::size_t v : seq) { const Vec3 p = gpos[v]; c.points.push_back(Point_3(p.x(), p.y(), p.z())); c.vertices.push_back(v); }
    c.source = std::size_t(node_of[seq.front()]);
    c.target = std::size_t(node_of[seq.back()] >= 0 ? node_of[seq.back()] : node_of[seq.front()]);
    const std::size_t e0 = edge_index(seq[0], seq[1]);
    c.separatrix = edge_sep[e0];
    c.boundary_loop = edge_loop[e0];
    c.sharp_feature = feature_piece.count(ekey(long(seq[0]), long(seq[1]))) > 0;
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
    const std::size_t v = node_vertex[n];
    for(std::size_t w : adj[v]) if(!visited.count(ekey(long(v), long(w)))) walk(v, w);
  }
  for(std::size_t v = 0; v < nv; ++v)
    for(std::size_t w : adj[v])
      if(!visited.count(ekey(long(v), long(w))))
      {
        make_node(v, Block_node_kind::LOOP_POINT);
        walk(v, w);
      }
  {
    std::vector<std::size_t> parent(bd.nodes.size());
    for(std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    std::function<std::size_t(std::size_t)> find = [&](std::size_t i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
    for(const auto& c : bd.curves) parent[find(c.source)] = find(c.target);
    bd.graph_components = 0;
    for(std::size_t i = 0; i < parent.size(); ++i) if(find(i) == i) ++bd.graph_components;
  }
  bd.holes = tr.number_of_border_loops > 0 ? tr.number_of_border_loops - 1 : 0;

  // ---- blocks: faces connected across unconstrained edges
  bd.face_block.assign(M.number_of_faces(), -1);
  int nblocks = 0;
  for(FI f : M.faces())
  {
    if(bd.face_block[f.idx()] >= 0) continue;
    std::deque<FI> q(1, f);
    bd.face_block[f.idx()] = nblocks;
    while(!q.empty())
    {
      const FI g = q.front(); q.pop_front();
      for(HI h : halfedges_around_face(M.halfedge(g), M))
      {
        if(constrained[M.edge(h).idx()]) continue;
        const FI n = M.face(M.opposite(h));
        if(bd.face_block[n.idx()] >= 0) continue;
        bd.face_block[n.idx()] = nblocks;
        q.push_back(n);
      }
    }
    ++nblocks;
  }
  bd.blocks.resize(std::size_t(nblocks));
  auto corner_angle = [&](HI h) { // angle of face(h) at target(h)
    const Vec3 v = vpt(M.target(h)), a = vpt(M.source(h)), b = vpt(M.target(M.next(h)));
    const Vec3 x = a - v, y = b - v;
    return std::atan2(x.cross(y).norm(), x.dot(y));
  };
  std::vector<std::vector<HI> > bhalf(static_cast<std::size_t>(nblocks));
  std::vector<std::set<std::size_t> > bverts(static_cast<std::size_t>(nblocks)), bedges(static_cast<std::size_t>(nblocks));
  std::vector<std::size_t> bfaces(static_cast<std::size_t>(nblocks), 0);
  for(FI f : M.faces())
  {
    const int b = bd.face_block[f.idx()];
    const HI h0 = M.halfedge(f);
    const Vec3 p0 = vpt(M.source(h0)), p1 = vpt(M.target(h0)), p2 = vpt(M.target(M.next(h0)));
    bd.blocks[std::size_t(b)].area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    ++bfaces[std::size_t(b)];
    for(HI h : halfedges_around_face(h0, M))
    {
      bverts[std::size_t(b)].insert(M.target(h).idx());
      bedges[std::size_t(b)].insert(M.edge(h).idx());
      if(constrained[M.edge(h).idx()]) bhalf[std::size_t(b)].push_back(h);
    }
  }
  // Cut starts of a non-disk block: on its longest boundary cycle, the middles of the boundary edges at a quarter
  // and at three quarters of its length (two cuts across an annulus make two disks, where one would leave a block
  // glued to itself along the cut), heading into the block (left of the cycle, M's faces being oriented like the
  // input's); a block without boundary gets one interior start in its first face.
  auto add_cut_starts = [&](std::size_t b, const std::vector<std::pair<HI, double> >& cyc) {
    auto start_in = [&](FI mf, const Vec3& p, const Vec3& dir, Surface_cut_start& cs) {
      cs.face = mface_src[mf.idx()];
      cs.w = tr.bary(cs.face, tr.to_face(cs.face, p));
      Tracer::normalise(cs.w);
      cs.direction = dir;
    };
    if(cyc.empty())
    {
      for(FI f : M.faces())
        if(bd.face_block[f.idx()] == int(b))
        {
          const HI h = M.halfedge(f);
          const Vec3 c = (vpt(M.source(h)) + vpt(M.target(h)) + vpt(M.target(M.next(h)))) / 3.;
          Surface_cut_start cs;
          start_in(f, c, tr.fd[mface_src[f.idx()]].frame.x, cs);
          cs.interior = true;
          cut_starts->push_back(cs);
          return;
        }
      return;
    }
    std::vector<double> cum(1, 0.);
    for(const auto& x : cyc) cum.push_back(cum.back() + (vpt(M.target(x.first)) - vpt(M.source(x.first))).norm());
    for(double frac : { 0.25, 0.75 })
    {
      std::size_t k = 0;
      while(k + 1 < cyc.size() && cum[k + 1] < frac * cum.back()) ++k;
      const HI h = cyc[k].first;
      const Vec3 a = vpt(M.source(h)), c = vpt(M.target(h)), o = vpt(M.target(M.next(h)));
      const Vec3 n = (c - a).cross(o - a);
      Surface_cut_start cs;
      start_in(M.face(h), 0.5 * (a + c), n.cross(c - a).normalized(), cs);
      // on the input border edge or on a sharp feature edge (a constrained edge of no separatrix): the weight of
      // the opposite corner is exactly 0, so the cut starts on that edge (a point of the feature piece there, a
      // T-junction; with the weight left at its rounding residue the cut started beside the feature, a loose end)
      const bool border = M.is_border(M.opposite(h));
      if(border || edge_sep[M.edge(h).idx()] < 0)
      {
        int kmin = 0;
        for(int j = 1; j < 3; ++j) if(cs.w[j] < cs.w[kmin]) kmin = j;
        cs.w[kmin] = 0.;
        Tracer::normalise(cs.w);
        if(border) cs.loop = tr.border_loop[tr.fd[cs.face].e[(kmin + 1) % 3]];
      }
      else cs.separatrix = edge_sep[M.edge(h).idx()];
      cut_starts->push_back(cs);
    }
  };
  std::set<std::size_t> tj_nodes;
  triangular.clear();
  for(int b = 0; b < nblocks; ++b)
  {
    typename BD::Block& B = bd.blocks[std::size_t(b)];
    bd.area += B.area;
    const long chi = long(bverts[std::size_t(b)].size()) - long(bedges[std::size_t(b)].size()) + long(bfaces[std::size_t(b)]);
    std::set<HI> used;
    std::vector<std::pair<HI, double> > cycle; // boundary halfedge, angle at its target up to the next one
    std::map<std::size_t, int> seen;
    bool pinch = false;
    for(HI h0 : bhalf[std::size_t(b)])
    {
      if(used.count(h0)) continue;
      ++B.boundary_cycles;
      std::vector<std::pair<HI, double> > cyc;
      HI h = h0;
      for(std::size_t guard = 0; guard < 10 * M.number_of_halfedges() && !used.count(h); ++guard)
      {
        used.insert(h);
        if(seen[M.target(h).idx()]++) pinch = true;
        double ang = corner_angle(h);
        HI g = M.next(h);
        while(!constrained[M.edge(g).idx()]) { g = M.opposite(g); ang += corner_angle(g); g = M.next(g); }
        cyc.push_back(std::make_pair(h, ang));
        h = g;
      }
      if(cyc.size() > cycle.size()) cycle = cyc;
    }
    B.is_disk = B.boundary_cycles == 1 && !pinch && chi == 1;
    if(cut_starts && !B.is_disk) add_cut_starts(std::size_t(b), cycle);
    const std::size_t m = cycle.size();
    if(m < 2) continue;
    // the cycle as vertices: cycle[k] ends at vertex target(cycle[k].first); start at a node
    std::size_t first_node = m;
    for(std::size_t k = 0; k < m; ++k) if(node_of[M.target(cycle[k].first).idx()] >= 0) { first_node = k; break; }
    if(first_node == m) continue;
    std::rotate(cycle.begin(), cycle.begin() + long(first_node), cycle.end());
    std::vector<std::size_t> corner_pos;
    for(std::size_t k = 0; k < m; ++k)
    {
      const std::size_t v = M.target(cycle[k].first).idx();
      if(node_of[v] < 0) continue;
      const double ang = cycle[k].second * 180. / CGAL_PI;
      B.boundary_nodes.push_back(std::size_t(node_of[v]));
      B.node_angles_degrees.push_back(ang);
      // a singularity of index k/4 reached by exactly 4 - k curves is a corner of each block around it: its
      // measured angles deviate from 360/(4 - k) degrees by the distortion of the field near the core
      const int sk = bd.nodes[std::size_t(node_of[v])].singularity;
      const bool full_singularity = sk >= 0 && s_interior[std::size_t(sk)] && degree[v] == 4 - s_quarters[std::size_t(sk)];
      // a corner (of the border or of a sharp feature) that no separatrix reaches, only its two border or feature
      // curves, is a block corner exactly when its angle on this side is one quarter turn (round(angle / 90) = 1,
      // under 135 degrees): one of 135 to 225 degrees has ideal valence 2, flat for the field and the tracing (which
      // starts one separatrix there, here removed or never kept). The angle test alone took one of 135 to 150
      // degrees for a corner and left its block five-cornered (the noisy borders and creases of face and lion).
      if(bd.nodes[std::size_t(node_of[v])].kind == Block_node_kind::CORNER && degree[v] == 2)
      {
        if(ang < 135.) { B.corners.push_back(std::size_t(node_of[v])); corner_pos.push_back(k); }
        else { B.t_junctions.push_back(std::size_t(node_of[v])); tj_nodes.insert(std::size_t(node_of[v])); }
      }
      else if(ang < 150. || (full_singularity && ang < 179.)) { B.corners.push_back(std::size_t(node_of[v])); corner_pos.push_back(k); }
      else { B.t_junctions.push_back(std::size_t(node_of[v])); tj_nodes.insert(std::size_t(node_of[v])); }
    }
    auto directed = [&](std::size_t k) { // the edge after vertex k of the cycle
      const HI h = cycle[(k + 1) % m].first;
      return std::make_pair(std::size_t(M.source(h).idx()), std::size_t(M.target(h).idx()));
    };
    if(B.corners.size() == 4)
      for(int s = 0; s < 4; ++s)
      {
        const std::size_t k0 = corner_pos[std::size_t(s)], k1 = corner_pos[std::size_t((s + 1) % 4)];
        const std::size_t count = (k1 + m - k0) % m;
        for(std::size_t t = 0; t < count; ++t)
        {
          const auto it = dir_curve.find(directed((k0 + t) % m));
          if(it == dir_curve.end()) continue;
          typename BD::Side_curve sc;
          sc.curve = std::size_t(it->second.first);
          sc.forward = it->second.second;
          if(B.sides[std::size_t(s)].empty() || B.sides[std::size_t(s)].back().curve != sc.curve) B.sides[std::size_t(s)].push_back(sc);
        }
      }
    // triangular blocks, and two-cornered ones (slivers between two separatrices that run side by side, one field
    // line traced twice that touches itself at shared mesh vertices, which no crossing test sees): both are
    // repaired the same way (see build_surface_block_decomposition())
    if(B.is_disk && (B.corners.size() == 3 || B.corners.size() == 2))
    {
      std::set<std::size_t> ids;
      for(std::size_t k = 0; k < m; ++k)
      {
        const auto it = dir_curve.find(directed(k));
        if(it != dir_curve.end() && bd.curves[std::size_t(it->second.first)].separatrix >= 0)
          ids.insert(std::size_t(bd.curves[std::size_t(it->second.first)].separatrix));
      }
      if(!ids.empty()) triangular.push_back(std::vector<std::size_t>(ids.begin(), ids.end()));
    }
  }
  bd.stats.t_junctions = tj_nodes.size();
  for(const Sep* s : seps) bd.used_separatrices.push_back(s->id);
  bd.stats.separatrices_used = bd.used_separatrices.size();

  // ---- validity (as on planar domains)
  bd.valid = true;
  bd.message.clear();
  if(defects > 0)
  {
    bd.valid = false;
    bd.message += std::to_string(defects) + " defects while inserting the separatrices into the mesh; ";
  }
  check_surface_blocks(bd);
  for(std::size_t k = 0; k < spos.size(); ++k)
  {
    if(!s_interior[k]) continue;
    if(degree[std::size_t(sing_gid[k])] == 0)
    { bd.valid = false; ++bd.stats.singularities_misplaced; bd.message += "singularity " + std::to_string(k) + " is strictly inside a block; "; }
  }
  check_surface_singular_nodes(bd, s_interior, s_quarters);
  check_surface_graph(bd, seps.empty());
}

// ---- The motorcycle rule (beyond the paper; a retry of build_surface_block_decomposition() when the full traces
// give an invalid decomposition). Separatrices traced to the length bound, or winding around the surface until a
// singularity captures them, cross each other many times on a real surface (hundreds of small blocks, triangles
// among them). Here every start of a kept separatrix is a rider growing along it at unit speed: a separatrix from
// a singularity or corner to the boundary or to a T-junction has one, from its start; one that ends at a
// singularity or a corner (a connection) has two, one from each end, which meet at its middle. At each
// transversal crossing the rider that arrives later stops there (a T-junction on the other curve) if the other
// rider is still alive at that point; the crossings are processed in increasing order of the later arrival (ties
// by rider, then position), so a rider already stopped before a crossing neither stops another nor is stopped
// again. A connection whose riders stop becomes two separatrices, each from its node to its T-junction (the
// piece between is dropped), so every node keeps its curves. Crossings at a polyline's own end points are not
// crossings. Same-family crossings (the two directions within `same_family_degrees` of each other modulo 90
// degrees) are numerical drift of one field line onto another, not a crossing of the field's two families: they
// are treated like the others (the later rider stops at its first such approach, so the two copies become one
// line and a T-junction) and counted in `same_family`. Cut limit cycles (ends T_JUNCTION) keep their end: their
// host is not stopped before it.
struct Surface_motorcycle_stats
{
  std::size_t crossings = 0, cuts = 0, same_family = 0, split = 0;
};

template <class Tracer, class Sep>
bool surface_motorcycle_rule(const Tracer& tr, std::vector<Sep>& seps, Surface_motorcycle_stats& st,
                             double same_family_degrees = 35.)
{
  const std::size_t n = seps.size();
  std::vector<std::vector<double> > pos(n);
  std::vector<char> use(n, 0), two(n, 0);
  for(std::size_t i = 0; i < n; ++i)
  {
    const Sep& s = seps[i];
    if(!s.kept() || s.cut || s.points.size() < 2 || s.segment_faces.size() + 1 != s.points.size()) continue;
    use[i] = 1;
    // a connection into a corner from a singularity has one rider, from the singularity: the corner (where curves
    // that reach the border or a feature edge next to it are snapped) needs no curve there, and two riders from one
    // corner within a few degrees of each other would make a sliver block
    two[i] = s.end_kind == Separatrix_end_kind::SINGULARITY ||
             (s.end_kind == Separatrix_end_kind::CORNER && s.start_kind != Separatrix_end_kind::SINGULARITY);
    pos[i].assign(1, 0.);
    for(std::size_t k = 0; k + 1 < s.points.size(); ++k) pos[i].push_back(pos[i].back() + (to_vec3(s.points[k + 1]) - to_vec3(s.points[k])).norm());
  }
  // a point of separatrix `sep` on segment `seg` at parameter t, arc length s from its start
  struct Hit { std::size_t sep, seg; double t, s; };
  struct Crossing { Hit a, b; std::size_t f; std::array<double, 3> w; bool same; };
  auto make_hit = [&](std::size_t i, std::size_t k, double t) {
    Hit h;
    h.sep = i; h.seg = k; h.t = t;
    h.s = pos[i][k] + t * (pos[i][k + 1] - pos[i][k]);
    return h;
  };
  std::vector<Crossing> X;
  {
    std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t> > > by_face;
    for(std::size_t i = 0; i < n; ++i)
      if(use[i]) for(std::size_t k = 0; k + 1 < seps[i].points.size(); ++k) by_face[tr.face_index(seps[i].segment_faces[k])].push_back(std::make_pair(i, k));
    const double cos_same = std::cos(same_family_degrees * CGAL_PI / 180.);
    for(const auto& fl : by_face)
    {
      const std::size_t f = fl.first;
      for(std::size_t x = 0; x < fl.second.size(); ++x)
        for(std::size_t y = x + 1; y < fl.second.size(); ++y)
        {
          const std::size_t i = fl.second[x].first, a = fl.second[x].second, j = fl.second[y].first, b = fl.second[y].second;
          if(i == j && (a > b ? a - b : b - a) < 2) continue;
          const V2 A = tr.to_face(f, to_vec3(seps[i].points[a])), B = tr.to_face(f, to_vec3(seps[i].points[a + 1]));
          const V2 C = tr.to_face(f, to_vec3(seps[j].points[b])), E = tr.to_face(f, to_vec3(seps[j].points[b + 1]));
          double t, s;
          if(!segment_intersection(A, B, C, E, t, s)) continue;
          // not at an end point of either polyline, nor at a polyline point of both
          if((a == 0 && t < 1e-6) || (a + 2 == seps[i].points.size() && t > 1. - 1e-6)) continue;
          if((b == 0 && s < 1e-6) || (b + 2 == seps[j].points.size() && s > 1. - 1e-6)) continue;
          if((t < 1e-9 || t > 1. - 1e-9) && (s < 1e-9 || s > 1. - 1e-9)) continue;
          Crossing c;
          c.a = make_hit(i, a, t);
          c.b = make_hit(j, b, s);
          c.f = f;
          c.w = tr.bary(f, A + (B - A) * t);
          Tracer::normalise(c.w);
          const V2 u = unit(B - A), v = unit(E - C);
          c.same = std::abs(dot(u, v)) > cos_same;
          X.push_back(c);
        }
    }
  }
  st.crossings = X.size();
  // Riders: 2 i from the start of separatrix i, 2 i + 1 from the end of a connection. A rider reaches position p
  // at time p (from the start) or L - p (from the end); it covers p if it did not stop before and had not met its
  // twin there: the twin, if it stopped earlier, at the twin's stop, else at the middle. The events: for each
  // crossing and each pair of riders of its two curves, the later arrival (time, then rider, then position).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> stop_time(2 * n, inf), stop_pos(2 * n, 0.);
  std::vector<long> stop(2 * n, -1);
  auto length = [&](std::size_t i) { return pos[i].back(); };
  auto run_time = [&](std::size_t r, double p) { return r % 2 ? length(r / 2) - p : p; };
  // The T-junction ends of cut limit cycles: their host must still be there, so a rider does not stop before the
  // farthest such junction on its part of the curve (protect[r]: the arc length it must reach, from its start).
  std::vector<double> protect(2 * n, -1.);
  for(std::size_t i = 0; i < n; ++i)
  {
    const Sep& s = seps[i];
    if(!use[i] || s.end_kind != Separatrix_end_kind::T_JUNCTION || s.end_index >= n || !use[s.end_index]) continue;
    const std::size_t h = s.end_index;
    const Vec3 e = to_vec3(s.points.back());
    double best = inf, at = 0.;
    for(std::size_t k = 0; k < seps[h].points.size(); ++k)
    {
      const double d = (to_vec3(seps[h].points[k]) - e).norm();
      if(d < best) { best = d; at = pos[h][k]; }
    }
    const bool back = two[h] && at > 0.5 * length(h);
    const std::size_t r = 2 * h + (back ? 1 : 0);
    protect[r] = (std::max)(protect[r], run_time(r, at));
  }
  // a rider's part up to its protected point is there from the start (time 0), like the boundary: every rider that
  // crosses it later stops there, so the host of a cut limit cycle's end is whole up to it and crosses nothing there
  auto time_at = [&](std::size_t r, double p) { const double t = run_time(r, p); return t <= protect[r] ? 0. : t; };
  auto covers = [&](std::size_t r, double p) {
    const std::size_t i = r / 2;
    const double t = time_at(r, p);
    if(stop_time[r] < t) return false;
    if(!two[i]) return true;
    const std::size_t twin = r ^ 1;
    if(stop_time[twin] < t) return r % 2 ? p > stop_pos[twin] : p < stop_pos[twin];
    return r % 2 ? p >= 0.5 * length(i) : p <= 0.5 * length(i);
  };
  struct Event { std::size_t x; bool a_late; std::size_t late, early; double time; double late_pos; };
  std::vector<Event> events;
  for(std::size_t k = 0; k < X.size(); ++k)
  {
    const Crossing& c = X[k];
    for(int ra = 0; ra < (two[c.a.sep] ? 2 : 1); ++ra)
      for(int rb = 0; rb < (two[c.b.sep] ? 2 : 1); ++rb)
      {
        const std::size_t A = 2 * c.a.sep + std::size_t(ra), B = 2 * c.b.sep + std::size_t(rb);
        if(A == B) { /* the same rider twice: the later position is the later arrival */ }
        const double ta = time_at(A, c.a.s), tb = time_at(B, c.b.s);
        const bool a_late = ta != tb ? ta > tb : A != B ? A > B : c.a.s > c.b.s;
        events.push_back(Event{ k, a_late, a_late ? A : B, a_late ? B : A, a_late ? ta : tb, a_late ? c.a.s : c.b.s });
      }
  }
  std::sort(events.begin(), events.end(), [](const Event& p, const Event& q) {
    if(p.time != q.time) return p.time < q.time;
    if(p.late != q.late) return p.late < q.late;
    if(p.early != q.early) return p.early < q.early;
    return p.x < q.x;
  });
  for(const Event& ev : events)
  {
    const Crossing& c = X[ev.x];
    const double early_pos = ev.a_late ? c.b.s : c.a.s;
    // a late rider there from the start: two protected parts cross (left as a crossing)
    if(stop_time[ev.late] < inf || !(ev.time > 0.) || !(run_time(ev.late, ev.late_pos) > protect[ev.late])) continue;
    if(!covers(ev.late, ev.late_pos) || !covers(ev.early, early_pos)) continue;
    stop_time[ev.late] = ev.time; stop_pos[ev.late] = ev.late_pos;
    stop[ev.late] = long(ev.x) * 2 + (ev.a_late ? 0 : 1);
  }
  // the stops as crossings oriented with a on the stopped curve
  for(std::size_t r = 0; r < 2 * n; ++r)
  {
    if(stop[r] < 0) continue;
    Crossing c = X[std::size_t(stop[r] / 2)];
    if(stop[r] % 2) std::swap(c.a, c.b);
    stop[r] = long(X.size());
    X.push_back(c);
  }
  // ---- the new polylines: the points where riders stop on a curve are inserted into it
  typedef std::pair<std::pair<std::size_t, double>, std::size_t> Insert; // ((segment, t), crossing)
  std::vector<std::vector<Insert> > inserts(n);
  for(std::size_t r = 0; r < 2 * n; ++r)
  {
    if(stop[r] < 0 || (two[r / 2] && stop[r ^ 1] < 0)) continue; // a connection with one stop stays whole
    const Crossing& c = X[std::size_t(stop[r])];
    inserts[c.b.sep].push_back(Insert(std::make_pair(c.b.seg, c.b.t), std::size_t(stop[r])));
    ++st.cuts;
    if(c.same) ++st.same_family;
  }
  typedef typename Sep::Point_3 Point_3;
  // the piece of `old` from (seg0, t0) to (seg1, t1), with its inserts; from/to crossings -1: the polyline's ends
  auto piece = [&](const Sep& old, std::vector<Insert>& ins, long from, long to, Sep& s) {
    s.points.clear(); s.faces.clear(); s.barycentric.clear(); s.segment_faces.clear(); s.crossed_faces.clear();
    auto add_crossing = [&](const Crossing& c) {
      const Vec3 p = tr.point3(c.f, c.w);
      s.points.push_back(Point_3(p.x(), p.y(), p.z())); s.faces.push_back(tr.face_of[c.f]); s.barycentric.push_back(c.w);
    };
    const std::pair<std::size_t, double> lo = from >= 0 ? std::make_pair(X[std::size_t(from)].a.seg, X[std::size_t(from)].a.t) : std::make_pair(std::size_t(0), -1.);
    const std::pair<std::size_t, double> hi = to >= 0 ? std::make_pair(X[std::size_t(to)].a.seg, X[std::size_t(to)].a.t) : std::make_pair(old.segment_faces.size(), 2.);
    if(from >= 0) add_crossing(X[std::size_t(from)]);
    for(std::size_t k = lo.first; k <= hi.first && k < old.points.size(); ++k)
    {
      if(k > lo.first || from < 0)
      {
        if(k > lo.first) s.segment_faces.push_back(old.segment_faces[k - 1]);
        s.points.push_back(old.points[k]); s.faces.push_back(old.faces[k]); s.barycentric.push_back(old.barycentric[k]);
      }
      if(k == old.segment_faces.size()) break;
      for(const Insert& q : ins)
        if(q.first.first == k && q.first > lo && q.first < hi) { s.segment_faces.push_back(old.segment_faces[k]); add_crossing(X[q.second]); }
      if(k == hi.first) { s.segment_faces.push_back(old.segment_faces[k]); add_crossing(X[std::size_t(to)]); }
    }
    s.length = 0.;
    for(std::size_t k = 0; k + 1 < s.points.size(); ++k) s.length += (to_vec3(s.points[k + 1]) - to_vec3(s.points[k])).norm();
    for(const auto& f : s.segment_faces) if(s.crossed_faces.empty() || s.crossed_faces.back() != f) s.crossed_faces.push_back(f);
  };
  // the id of the end's piece of each connection stopped from both ends (appended in order)
  std::vector<std::size_t> end_piece(n, 0);
  for(std::size_t i = 0, next = n; i < n; ++i) if(use[i] && two[i] && stop[2 * i] >= 0 && stop[2 * i + 1] >= 0) end_piece[i] = next++;
  // the separatrix that holds the point of c.b after the rule
  auto host_of = [&](const Crossing& c) {
    const std::size_t h = c.b.sep;
    return end_piece[h] > 0 && c.b.s >= stop_pos[2 * h + 1] ? end_piece[h] : h;
  };
  for(std::size_t i = 0; i < n; ++i)
  {
    const long f = stop[2 * i], b = stop[2 * i + 1];
    if(!use[i] || (f < 0 && b < 0 && inserts[i].empty())) continue;
    std::sort(inserts[i].begin(), inserts[i].end());
    const Sep old = seps[i];
    // a connection with one rider stopped is whole: the other rider went on to that point (a crossing there)
    if(two[i] ? (f < 0 || b < 0) : f < 0) { piece(old, inserts[i], -1, -1, seps[i]); continue; }
    piece(old, inserts[i], -1, f, seps[i]);
    seps[i].end_kind = Separatrix_end_kind::T_JUNCTION;
    seps[i].end_index = host_of(X[std::size_t(f)]);
    if(!two[i]) continue;
    // a connection stopped from both ends: the end's piece, reversed, is a new separatrix from the end node
    Sep e;
    piece(old, inserts[i], b, -1, e);
    std::reverse(e.points.begin(), e.points.end()); std::reverse(e.faces.begin(), e.faces.end());
    std::reverse(e.barycentric.begin(), e.barycentric.end()); std::reverse(e.segment_faces.begin(), e.segment_faces.end());
    std::reverse(e.crossed_faces.begin(), e.crossed_faces.end());
    e.id = seps.size();
    CGAL_assertion(e.id == end_piece[i]);
    e.start_kind = old.end_kind; e.start_index = old.end_index;
    e.end_kind = Separatrix_end_kind::T_JUNCTION; e.end_index = host_of(X[std::size_t(b)]);
    e.limit_cycle = old.limit_cycle;
    seps.push_back(e);
    ++st.split;
  }
  return true;
}

// Duplicate curves at a node (beyond the paper; part of the motorcycle retry, before the rule). A singularity or
// corner starts one separatrix per slot (its start directions), and a separatrix that arrives at it should come in
// along a slot whose own separatrix is gone (the same field line traced from the other end). When a node ends more
// kept separatrices than it started, the closest two (their chords to the first polyline point two mean edge
// lengths away, under `degrees` apart) are one field line traced twice: a connection that arrived along a slot
// whose own separatrix went on past its far end (the capture tolerances matched the arrival to another slot), or
// two connections into one slot of a corner. Left in, the two run side by side into a sliver block with a corner
// of a few degrees, and the node has a curve too many. One of the pair becomes redundant: the one whose other end is
// not a singularity (a corner, the boundary, a T-junction, the length bound), else the longer one; two whose other
// ends are both singularities are left alone (either would take a curve from it). Repeated until the node has as
// many curves as slots or no two are that close. Returns the number made redundant.
template <class Tracer, class Sep>
std::size_t surface_drop_duplicate_curves(const Tracer& tr, std::vector<Sep>& seps, double degrees = 45.)
{
  auto is_node = [](Separatrix_end_kind k) { return k == Separatrix_end_kind::SINGULARITY || k == Separatrix_end_kind::CORNER; };
  const double r = 2. * tr.mean_edge_length, cos_max = std::cos(degrees * CGAL_PI / 180.);
  typedef std::pair<int, std::size_t> Node; // (kind, index)
  struct Leave { std::size_t sep; Vec3 dir; };
  std::map<Node, std::vector<Leave> > at;
  std::map<Node, std::size_t> slots;
  // the separatrix's other end (from `node`) is a singularity
  auto far_singular = [&](std::size_t i, const Node& node) {
    const Sep& s = seps[i];
    const bool from_start = int(s.start_kind) == node.first && s.start_index == node.second;
    return (from_start ? s.end_kind : s.start_kind) == Separatrix_end_kind::SINGULARITY;
  };
  for(std::size_t i = 0; i < seps.size(); ++i)
  {
    const Sep& s = seps[i];
    if(s.cut) continue;
    if(is_node(s.start_kind)) ++slots[Node(int(s.start_kind), s.start_index)];
    if(!s.kept() || s.points.size() < 2) continue;
    for(int end = 0; end < 2; ++end)
    {
      const Separatrix_end_kind k = end ? s.end_kind : s.start_kind;
      if(!is_node(k)) continue;
      const std::size_t m = s.points.size();
      const Vec3 o = to_vec3(s.points[end ? m - 1 : 0]);
      Vec3 q = to_vec3(s.points[end ? 0 : m - 1]);
      for(std::size_t j = 1; j < m; ++j)
      {
        const Vec3 p = to_vec3(s.points[end ? m - 1 - j : j]);
        if((p - o).norm() >= r) { q = p; break; }
      }
      if(!((q - o).norm() > 0.)) continue;
      at[Node(int(k), end ? s.end_index : s.start_index)].push_back(Leave{ i, (q - o).normalized() });
    }
  }
  std::size_t dropped = 0;
  for(const auto& node : at)
  {
    const std::vector<Leave>& L = node.second;
    for(;;)
    {
      std::size_t count = 0;
      for(const Leave& l : L) if(seps[l.sep].kept()) ++count;
      if(count <= slots[node.first]) break;
      long best_a = -1, best_b = -1; double best = cos_max;
      for(std::size_t a = 0; a < L.size(); ++a)
        for(std::size_t b = a + 1; b < L.size(); ++b)
        {
          if(L[a].sep == L[b].sep || !seps[L[a].sep].kept() || !seps[L[b].sep].kept()) continue;
          if(far_singular(L[a].sep, node.first) && far_singular(L[b].sep, node.first)) continue; // either would take a curve from a singularity
          const double c = L[a].dir.dot(L[b].dir);
          if(c > best) { best = c; best_a = long(a); best_b = long(b); }
        }
      if(best_a < 0) break;
      const std::size_t i = L[std::size_t(best_a)].sep, j = L[std::size_t(best_b)].sep;
      const bool ci = far_singular(i, node.first), cj = far_singular(j, node.first);
      const std::size_t loser = ci != cj ? (ci ? j : i) : (seps[j].length < seps[i].length ? i : j);
      seps[loser].redundant = true;
      ++dropped;
    }
  }
  return dropped;
}

// The surface version of `build_block_decomposition()`, see there.
template <class TriangleMesh, class VPM, class BD>
void build_surface_block_decomposition(const TriangleMesh& tm, const VPM& vpm, Separatrix_set<TriangleMesh>& input,
                                       const std::vector<Singularity<TriangleMesh> >& singularities,
                                       const std::vector<Domain_corner<TriangleMesh> >& corners, bool repair, BD& bd,
                                       const std::vector<char>& features = std::vector<char>(), double feature_angle = 30.)
{
  typedef Surface_tracer<TriangleMesh, int, VPM> Tracer;
  typedef Separatrix<TriangleMesh> Sep;
  const Tracer tr(tm, 0, vpm, false, features);
  const std::vector<std::size_t> feature_corners = surface_feature_corners(tr, feature_angle);
  std::vector<Surface_point> spos;
  std::vector<int> s_quarters;
  // the singularities that are block corners: the tracing's own record (it also merges singularities with sharp
  // feature corners), or, for a hand-made set without it, the ones not measured on the border or a feature
  const bool recorded = input.singularity_interior.size() == singularities.size();
  std::vector<char> s_interior = recorded ? input.singularity_interior : std::vector<char>();
  for(const auto& s : singularities)
  {
    spos.push_back(surface_singularity_point(tr, s));
    s_quarters.push_back(s.index_quarters);
    if(recorded) continue;
    const std::size_t f = spos.back().f;
    bool near_border = false;
    const Vec3 p = tr.point3(spos.back());
    for(int k = 0; k < 3; ++k)
      if(tr.fd[f].nb[k] < 0 && point_segment_distance3(p, tr.fd[f].p[k], tr.fd[f].p[(k + 1) % 3]) < 1e-3 * tr.fd[f].size) near_border = true;
    s_interior.push_back(!near_border);
  }
  std::vector<std::size_t> cv;
  for(const auto& c : corners) cv.push_back(tr.vertex_index(c.vertex));
  const int chi = int(vertices(tm).size()) - int(edges(tm).size()) + int(faces(tm).size());
  for(const auto& s : input.separatrices)
    if(s.kept() && s.barycentric.size() != s.points.size())
      throw Invalid_input("blocks: a separatrix on a surface has no barycentric coordinates (trace it with trace_separatrices())");

  auto build = [&](const std::vector<Sep>& all, const std::vector<std::size_t>& override_ids, const std::vector<const Sep*>& override_seps,
                   std::size_t skip, BD& out, std::vector<std::vector<std::size_t> >& tri, std::vector<Surface_cut_start>* starts = nullptr) {
    std::vector<const Sep*> use;
    for(const auto& s : all)
    {
      if(!s.kept() || s.id == skip) continue;
      const Sep* p = &s;
      for(std::size_t i = 0; i < override_ids.size(); ++i) if(override_ids[i] == s.id) p = override_seps[i];
      use.push_back(p);
    }
    out = BD();
    build_surface_block_graph(tr, use, spos, s_interior, s_quarters, cv, chi, out, tri, starts, feature_corners);
  };
  const std::size_t none = std::numeric_limits<std::size_t>::max();

  // ---- The cut rule (beyond the paper). A block that is not a topological disk (the open cylinder or a torus
  // whose field has no singularity: no separatrix at all; an annulus between separatrices) cannot be a four-sided
  // block. It is cut by field lines, traced along the cross branch that heads into it from the middle of pieces of
  // its boundary (two per block, see build_surface_block_graph()), until they reach the boundary, cross a curve of
  // the graph (a T-junction, inserted into that curve) or themselves; a block without boundary gets a field line
  // closed into a loop first. Following the field, the cuts meet the boundary and the curves at about 90 degrees,
  // so the pieces get four corners. Repeated (at most 4 rounds) while some block is not a disk and a cut was made.
  bool extend_enabled = false; // see extend_loose() in run() and the end of this function
  bool saw_non_disk = false;    // a round of the last run's repair had a block that is not a disk
  auto run = [&](Separatrix_set<TriangleMesh>& separatrices, BD& bd) {
  std::size_t cuts = 0;
  BD first; std::vector<std::vector<std::size_t> > first_tri;
  bool have_first = false;
  auto insert_point = [&](Sep& s, std::size_t seg, std::size_t f, const std::array<double, 3>& w) {
    const Vec3 p = tr.point3(f, w);
    s.points.insert(s.points.begin() + long(seg) + 1, typename Sep::Point_3(p.x(), p.y(), p.z()));
    s.faces.insert(s.faces.begin() + long(seg) + 1, tr.face_of[f]);
    s.barycentric.insert(s.barycentric.begin() + long(seg) + 1, w);
    s.segment_faces.insert(s.segment_faces.begin() + long(seg), s.segment_faces[seg]);
  };
  // the segment of s in face f that the point (f, w) lies on (within 1e-6 of the face size), or -1
  auto segment_through = [&](const Sep& s, std::size_t f, const std::array<double, 3>& w) -> long {
    const Vec3 p = tr.point3(f, w);
    long best = -1; double bd_ = 1e-6 * tr.fd[f].size;
    for(std::size_t i = 0; i < s.segment_faces.size() && i + 1 < s.points.size(); ++i)
    {
      if(tr.face_index(s.segment_faces[i]) != f) continue;
      const double d = point_segment_distance3(p, to_vec3(s.points[i]), to_vec3(s.points[i + 1]));
      if(d <= bd_) { bd_ = d; best = long(i); }
    }
    return best;
  };
  auto add_cut = [&](const Surface_cut_start& cs) -> bool {
    std::vector<Sep>& all = separatrices.separatrices;
    if(cs.separatrix >= 0)
    {
      const long seg = segment_through(all[std::size_t(cs.separatrix)], cs.face, cs.w);
      if(seg < 0) return false; // along an input edge, seen from the other face: no start there
      insert_point(all[std::size_t(cs.separatrix)], std::size_t(seg), cs.face, cs.w);
    }
    std::vector<const Sep*> obstacles;
    for(const Sep& s : all) if(s.kept()) obstacles.push_back(&s);
    Sep c;
    c.id = all.size();
    c.cut = true;
    long hit = -1; std::size_t hit_segment = 0;
    const std::array<double, 3> dir = {{ cs.direction.x(), cs.direction.y(), cs.direction.z() }};
    if(!separatrices.trace_cut(tr.face_of[cs.face], cs.w, dir, cs.interior, obstacles, c, hit, hit_segment)) return false;
    c.start_kind = cs.separatrix >= 0 || cs.interior ? Separatrix_end_kind::T_JUNCTION : Separatrix_end_kind::BOUNDARY;
    c.start_index = cs.separatrix >= 0 ? std::size_t(cs.separatrix) : cs.interior ? c.id : std::size_t((std::max)(0L, cs.loop));
    if(hit >= 0)
    {
      Sep& o = all[obstacles[std::size_t(hit)]->id];
      insert_point(o, hit_segment, tr.face_index(c.faces.back()), c.barycentric.back());
      c.end_index = o.id;
    }
    else if(hit == -2) c.end_index = c.id;
    all.push_back(c);
    return true;
  };
  // ---- Curves left loose by a removal. A curve that ends at a T-junction on another (a motorcycle stop, a cut limit
  // cycle, a cut of the cut rule) hangs free when the triangular-block repair removes that other one: the piece
  // from its last crossing to its end is a slit, and the block around it is not a disk (pinched, its loose end taken
  // for a node of degree 1). Each such curve rides on instead, as its rider would have with the host gone: a field
  // line from its end along its last direction to the next curve it crosses (a T-junction inserted into that curve,
  // as for the cut rule), the boundary or a corner. A cut that starts on the removed curve is turned round first.
  // It fails (the curve is left as it is) where the line reaches the length bound or a singularity's patch. Only in
  // the ride-on build (extend_enabled, see the end of this function).
  auto reverse_separatrix = [&](Sep& s) {
    std::reverse(s.points.begin(), s.points.end());
    std::reverse(s.faces.begin(), s.faces.end());
    std::reverse(s.barycentric.begin(), s.barycentric.end());
    std::reverse(s.segment_faces.begin(), s.segment_faces.end());
    std::reverse(s.crossed_faces.begin(), s.crossed_faces.end());
    std::swap(s.start_kind, s.end_kind);
    std::swap(s.start_index, s.end_index);
  };
  auto hosts_loose_end = [&](std::size_t id) {
    for(const Sep& o : separatrices.separatrices)
      if(o.kept() && o.id != id &&
         ((o.end_kind == Separatrix_end_kind::T_JUNCTION && o.end_index == id) ||
          (o.cut && o.start_kind == Separatrix_end_kind::T_JUNCTION && o.start_index == id)))
        return true;
    return false;
  };
  auto extend_loose = [&](std::size_t victim) {
    if(!extend_enabled || !separatrices.trace_cut) return;
    std::vector<Sep>& all = separatrices.separatrices;
    for(std::size_t i = 0; i < all.size(); ++i)
    {
      if(i == victim || !all[i].kept() || all[i].points.size() < 2 || all[i].segment_faces.size() + 1 != all[i].points.size()) continue;
      const bool at_end = all[i].end_kind == Separatrix_end_kind::T_JUNCTION && all[i].end_index == victim;
      const bool at_start = all[i].cut && all[i].start_kind == Separatrix_end_kind::T_JUNCTION && all[i].start_index == victim;
      if(!at_end && !at_start) continue;
      if(at_start && at_end) continue; // both ends on it: it goes with it (no curve to ride on)
      Sep s = all[i];
      if(at_start) reverse_separatrix(s);
      const std::size_t f = tr.face_index(s.segment_faces.back());
      const Vec3 a = to_vec3(s.points[s.points.size() - 2]), b = to_vec3(s.points.back());
      if(!((b - a).norm() > 0.)) continue;
      std::array<double, 3> w = tr.bary(f, tr.to_face(f, b));
      Tracer::normalise(w);
      std::vector<const Sep*> obstacles;
      for(const Sep& o : all) if(o.kept() && o.id != victim && o.id != s.id) obstacles.push_back(&o);
      Sep c;
      long hit = -1; std::size_t hit_segment = 0;
      const Vec3 d = (b - a).normalized();
      const std::array<double, 3> dir = {{ d.x(), d.y(), d.z() }};
      if(!separatrices.trace_cut(tr.face_of[f], w, dir, false, obstacles, c, hit, hit_segment) || c.points.size() < 2) continue;
      for(std::size_t k = 1; k < c.points.size(); ++k)
      {
        s.points.push_back(c.points[k]); s.faces.push_back(c.faces[k]); s.barycentric.push_back(c.barycentric[k]);
      }
      for(const auto& g : c.segment_faces)
      {
        s.segment_faces.push_back(g);
        if(s.crossed_faces.empty() || s.crossed_faces.back() != g) s.crossed_faces.push_back(g);
      }
      s.length += c.length;
      s.end_kind = c.end_kind;
      s.end_index = c.end_index;
      if(hit >= 0)
      {
        Sep& o = all[obstacles[std::size_t(hit)]->id];
        insert_point(o, hit_segment, tr.face_index(s.faces.back()), s.barycentric.back());
        s.end_index = o.id;
      }
      else if(hit == -2) s.end_index = s.id;
      if(at_start) reverse_separatrix(s);
      all[i] = s;
    }
  };
  if(separatrices.trace_cut)
    for(int round = 0; round < 4; ++round)
    {
      std::vector<Surface_cut_start> starts;
      build(separatrices.separatrices, {}, {}, none, first, first_tri, &starts);
      have_first = true;
      if(starts.empty()) break;
      const std::size_t before = cuts;
      for(const Surface_cut_start& cs : starts) if(add_cut(cs)) ++cuts;
      have_first = false;
      if(cuts == before) break;
    }
  std::size_t repaired = 0, continued_count = 0;
  std::vector<std::size_t> removed_ids;
  // ---- Triangular blocks (Figures 41-42): each candidate repair (continuing one of the block's separatrices past
  // the singularity it ends at, or removing one) is scored by the invalid blocks of a trial graph, the best one
  // applied, and the graph built again. A trial is a whole graph build (every touched face re-triangulated), so
  // the trials are capped (`trial_budget` in all); past the cap every triangular block is repaired in the same
  // round without trials: its highest-id separatrix that can be continued is, else its highest-id one is removed
  // (one repair per separatrix and round). The rounds are capped too (`round_cap`). Both caps bound the time on
  // surfaces with many triangular blocks (a few seconds, where a trial per candidate took minutes).
  const std::size_t trial_budget = 6, round_cap = 8;
  std::size_t trials = 0;
  std::set<std::size_t> continued_once;
  auto defect_count = [](const BD& g) {
    std::size_t invalid = g.stats.singularities_misplaced;
    for(const auto& b : g.blocks) if(!b.is_valid()) ++invalid;
    return invalid;
  };
  std::size_t best_score = std::numeric_limits<std::size_t>::max(), best_round = 0, last_round = 0;
  std::size_t best_repaired = 0, best_continued = 0;
  std::vector<std::size_t> best_removed;
  std::vector<Sep> best_seps;
  for(std::size_t round = 0;; ++round)
  {
    last_round = round;
    std::vector<std::vector<std::size_t> > triangular;
    if(round == 0 && have_first) { bd = std::move(first); triangular = first_tri; }
    else build(separatrices.separatrices, {}, {}, none, bd, triangular);
    // a round that leaves the graph worse than the best one seen (removals take curves from singularities) is
    // undone at the end: the repair never makes the decomposition worse by this count
    {
      const std::size_t sc = defect_count(bd);
      if(sc < best_score)
      {
        best_score = sc; best_round = round;
        best_seps = separatrices.separatrices; best_repaired = repaired; best_continued = continued_count; best_removed = removed_ids;
      }
    }
    for(const auto& b : bd.blocks) if(!b.is_disk) saw_non_disk = true;
    if(!repair || triangular.empty() || round >= round_cap || round > separatrices.separatrices.size()) break;
    const std::size_t candidates = 2 * triangular.front().size();
    if(trials + candidates <= trial_budget)
    {
      auto score = [&](const std::vector<std::size_t>& oi, const std::vector<const Sep*>& os, std::size_t skip) {
        BD trial; std::vector<std::vector<std::size_t> > t2;
        build(separatrices.separatrices, oi, os, skip, trial, t2);
        ++trials;
        std::size_t invalid = 0;
        for(const auto& b : trial.blocks) if(!b.is_valid()) ++invalid;
        return invalid + trial.stats.singularities_misplaced;
      };
      std::size_t victim = triangular.front().back(), best = std::numeric_limits<std::size_t>::max();
      bool continue_victim = false;
      Sep continued;
      if(separatrices.continue_tracing)
        for(auto it = triangular.front().rbegin(); it != triangular.front().rend(); ++it)
        {
          Sep copy = separatrices.separatrices[*it];
          if(!separatrices.continue_tracing(copy)) continue;
          const std::size_t sc = score({ *it }, { &copy }, none);
          if(sc < best) { best = sc; victim = *it; continue_victim = true; continued = copy; }
        }
      for(auto it = triangular.front().rbegin(); it != triangular.front().rend(); ++it)
      {
        const std::size_t sc = score({}, {}, *it);
        if(sc < best) { best = sc; victim = *it; continue_victim = false; }
      }
      if(continue_victim)
      {
        separatrices.separatrices[victim] = continued;
        ++continued_count;
        continued_once.insert(victim);
      }
      else { separatrices.separatrices[victim].removed = true; removed_ids.push_back(victim); extend_loose(victim); }
      ++repaired;
      continue;
    }
    trials = trial_budget; // no partial trials once over budget
    std::set<std::size_t> touched;
    for(const auto& tri : triangular)
    {
      bool clash = false;
      for(std::size_t id : tri) if(touched.count(id)) clash = true;
      if(clash) continue; // a neighbour's repair changed this block: see it again next round
      bool done = false;
      // a continuation once per separatrix: continued ones that end at a singularity again would be continued
      // round after round, winding around the surface (many more blocks, slower builds)
      if(separatrices.continue_tracing)
        for(auto it = tri.rbegin(); it != tri.rend() && !done; ++it)
        {
          if(continued_once.count(*it)) continue;
          Sep copy = separatrices.separatrices[*it];
          if(!separatrices.continue_tracing(copy)) continue;
          separatrices.separatrices[*it] = copy;
          ++continued_count;
          touched.insert(*it);
          continued_once.insert(*it);
          done = true;
        }
      if(!done)
      {
        // remove the highest-id side that is not a cut: cuts come last (highest ids) but removing one would bring
        // back the non-disk block it split, and the cut rule does not run again after the repair
        std::size_t victim = tri.back();
        bool chosen = false;
        // with the ride-on (extend_enabled): a side that no other kept curve ends on first, as its removal leaves
        // no curve loose (a slit, or a field line that rides on across other blocks)
        if(extend_enabled)
          for(auto it = tri.rbegin(); it != tri.rend() && !chosen; ++it)
            if(!separatrices.separatrices[*it].cut && !hosts_loose_end(*it)) { victim = *it; chosen = true; }
        for(auto it = tri.rbegin(); it != tri.rend() && !chosen; ++it)
          if(!separatrices.separatrices[*it].cut) { victim = *it; chosen = true; }
        separatrices.separatrices[victim].removed = true;
        removed_ids.push_back(victim);
        touched.insert(victim);
        extend_loose(victim);
      }
      ++repaired;
    }
  }
  if(best_round != last_round)
  {
    separatrices.separatrices = best_seps;
    repaired = best_repaired; continued_count = best_continued; removed_ids = best_removed;
    std::vector<std::vector<std::size_t> > triangular;
    build(separatrices.separatrices, {}, {}, none, bd, triangular);
  }
  separatrices.update_counts();
  bd.stats.traced = separatrices.traced;
  bd.stats.kept = separatrices.kept;
  bd.stats.redundant_removed = separatrices.redundant_removed;
  bd.stats.limit_cycles = separatrices.limit_cycles;
  bd.stats.triangular_blocks_repaired = repaired;
  bd.removed_for_repair = removed_ids;
  bd.stats.separatrices_continued = continued_count;
  bd.stats.non_disk_cuts = cuts;
  };
  // the first try: the separatrices as traced. If its decomposition is invalid, the motorcycle rule
  // (surface_motorcycle_rule()) stops the separatrices at their crossings and the whole build runs again; the
  // second result is kept if it is valid, or has fewer invalid blocks plus misplaced singularities.
  Separatrix_set<TriangleMesh> original, first_input;
  const bool may_retry = input.trace_cut != nullptr; // traced by trace_separatrices(), not a hand-made set
  if(may_retry) { original = input; first_input = input; }
  saw_non_disk = false;
  run(input, bd);
  const bool first_non_disk = saw_non_disk;
  if(bd.valid || !may_retry) return;
  auto defects = [](const BD& g) {
    std::size_t invalid = g.stats.singularities_misplaced;
    for(const auto& b : g.blocks) if(!b.is_valid()) ++invalid;
    return invalid;
  };
  auto invalid_blocks = [](const BD& g) {
    std::size_t invalid = 0;
    for(const auto& b : g.blocks) if(!b.is_valid()) ++invalid;
    return invalid;
  };
  // The ride-on: a try (first or motorcycle) whose triangular-block repair made a block that is not a disk in some
  // round (slits: the loose ends of curves whose host it removed) is built again from the same separatrices with
  // extend_enabled: its loose curves ride on (extend_loose() in run()) and its removals prefer sides no kept curve
  // ends on. That build is kept if it is valid, or has no more invalid blocks and fewer invalid blocks plus misplaced
  // singularities than the chosen one (compared after the polygon split, see below). Not always on: the new field
  // lines cross other curves, and on most surfaces the blocks they make are no better than the slits (2026-12-22,
  // after the split: face.off 210 blocks / 14 invalid -> 234 / 9, libigl's beetle 133 / 5 -> 139 / 3; lion, rocker
  // arm, camel head, Chassis keep their tries). A valid first try, or one whose repair never made a non-disk block,
  // is never built again.
  Surface_motorcycle_stats ms;
  auto ride_on = [&](const Separatrix_set<TriangleMesh>& base, Separatrix_set<TriangleMesh>& set, BD& cur, bool non_disk, bool motorcycle) {
    if(!non_disk) return false;
    Separatrix_set<TriangleMesh> again = base;
    BD alt;
    extend_enabled = true;
    run(again, alt);
    extend_enabled = false;
    // compared as build_block_decomposition() hands them on, after the polygon split rule (which makes 3- and 5- to
    // 8-cornered disks four-sided: a try with such blocks may end valid), and never with more invalid blocks before it
    // (the cheap test first: the copies and their splits only when it passes)
    if(invalid_blocks(alt) > invalid_blocks(cur)) return false;
    const BD* a = &alt;
    const BD* c = &cur;
    BD alt_split, cur_split;
    if(recorded)
    {
      alt_split = alt;
      cur_split = cur;
      split_polygonal_blocks(alt_split, s_interior, s_quarters);
      split_polygonal_blocks(cur_split, s_interior, s_quarters);
      a = &alt_split;
      c = &cur_split;
    }
    if(c->valid) return false;
    if(!(a->valid || (invalid_blocks(*a) <= invalid_blocks(*c) && defects(*a) < defects(*c)))) return false;
    if(motorcycle)
    {
      alt.stats.motorcycle_retry = true;
      alt.stats.motorcycle_stops = ms.cuts;
      alt.stats.motorcycle_same_family_stops = ms.same_family;
    }
    set = std::move(again);
    cur = std::move(alt);
    return true;
  };
  surface_drop_duplicate_curves(tr, original.separatrices);
  if(!surface_motorcycle_rule(tr, original.separatrices, ms)) { ride_on(first_input, input, bd, first_non_disk, false); return; }
  original.update_counts();
  const Separatrix_set<TriangleMesh> stopped = original;
  BD second;
  saw_non_disk = false;
  run(original, second);
  const bool second_non_disk = saw_non_disk;
  second.stats.motorcycle_retry = true;
  second.stats.motorcycle_stops = ms.cuts;
  second.stats.motorcycle_same_family_stops = ms.same_family;
  // the ride-on of either try (each whose repair made a non-disk block) may beat the chosen one
  if(second.valid || defects(second) < defects(bd))
  {
    input = std::move(original);
    bd = std::move(second);
    if(!bd.valid) ride_on(stopped, input, bd, second_non_disk, true);
    if(!bd.valid) ride_on(first_input, input, bd, first_non_disk, false);
  }
  else
  {
    ride_on(first_input, input, bd, first_non_disk, false);
    if(!bd.valid && ride_on(stopped, original, bd, second_non_disk, true)) input = std::move(original);
  }
}

} // namespace internal
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_INTERNAL_SURFACE_BLOCK_GRAPH_H
