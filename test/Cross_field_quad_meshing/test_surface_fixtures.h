// Surface fixtures for the tests of mesh_surface_blocks(): triangle meshes built in code (cube-sphere, open
// cylinder, torus, a bumped square) and a Block_decomposition filled from a set of marked "curve" edges, so the
// surface quad-meshing stage can be tested on decompositions whose answer is known (a cube-sphere has 6 blocks
// and 8 valence-3 corners), independently of the separatrix tracing.

#ifndef CFQM_TEST_SURFACE_FIXTURES_H
#define CFQM_TEST_SURFACE_FIXTURES_H

#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <vector>

namespace cfqm_test {

// A decomposition of `tm` whose curves are the chains of marked edges (border edges are always marked).
// Nodes: vertices with a number of marked edges other than 0 or 2, plus one LOOP_POINT per closed chain without
// node, plus the `extra_nodes` (e.g. the corners of a square patch). Blocks: the face components across unmarked edges, their boundary walked counterclockwise (the faces'
// orientation); a node on a block's boundary is a corner of it when the block's angle there (sum of its
// triangle angles in that fan) is below 150 degrees, otherwise a T-junction of it.
template <class Mesh>
CGAL::Cross_field_quad_meshing::Block_decomposition<Mesh>
decomposition_from_marked_edges(const Mesh& tm, std::vector<char> marked /* by edge idx */,
                                const std::vector<typename Mesh::Vertex_index>& extra_nodes = {})
{
  typedef CGAL::Cross_field_quad_meshing::Block_decomposition<Mesh> BD;
  typedef typename Mesh::Halfedge_index H;
  typedef typename Mesh::Vertex_index V;
  BD bd;
  bd.triangulation = tm;
  const Mesh& T = bd.triangulation;
  marked.resize(T.number_of_edges(), 0);
  for(auto e : T.edges()) if(T.is_border(e)) marked[e.idx()] = 1;
  auto is_marked = [&](H h) { return marked[T.edge(h).idx()] != 0; };
  std::vector<int> deg(T.number_of_vertices(), 0);
  for(auto e : T.edges()) if(marked[e.idx()]) { ++deg[T.vertex(e, 0).idx()]; ++deg[T.vertex(e, 1).idx()]; }
  std::vector<int> node_of(T.number_of_vertices(), -1);
  auto add_node = [&](V v, CGAL::Cross_field_quad_meshing::Block_node_kind kind) {
    typename BD::Node n;
    n.position = T.point(v);
    n.kind = kind;
    n.degree = deg[v.idx()];
    node_of[v.idx()] = int(bd.nodes.size());
    bd.nodes.push_back(n);
  };
  for(auto v : extra_nodes) add_node(v, CGAL::Cross_field_quad_meshing::Block_node_kind::CORNER);
  for(auto v : T.vertices())
    if(deg[v.idx()] != 0 && deg[v.idx()] != 2 && node_of[v.idx()] < 0)
      add_node(v, T.is_border(v) ? CGAL::Cross_field_quad_meshing::Block_node_kind::BOUNDARY_HIT
                                 : CGAL::Cross_field_quad_meshing::Block_node_kind::SINGULARITY);
  // curves
  std::map<std::size_t, std::pair<std::size_t, bool> > he_curve; // halfedge idx -> (curve, forward)
  std::vector<char> done(T.number_of_edges(), 0);
  auto walk = [&](H h) {
    typename BD::Curve c;
    c.source = std::size_t(node_of[T.source(h).idx()]);
    c.points.push_back(T.point(T.source(h)));
    const std::size_t id = bd.curves.size();
    for(;;)
    {
      done[T.edge(h).idx()] = 1;
      he_curve[h.idx()] = std::make_pair(id, true);
      he_curve[T.opposite(h).idx()] = std::make_pair(id, false);
      c.points.push_back(T.point(T.target(h)));
      if(node_of[T.target(h).idx()] >= 0) break;
      H nh;
      for(auto g : CGAL::halfedges_around_source(T.target(h), T))
        if(is_marked(g) && g != T.opposite(h)) nh = g;
      h = nh;
    }
    c.target = std::size_t(node_of[T.target(h).idx()]);
    if(T.is_border(T.edge(h))) c.boundary_loop = 0;
    bd.curves.push_back(c);
  };
  for(std::size_t n = 0; n < bd.nodes.size(); ++n)
    for(auto v : T.vertices())
      if(node_of[v.idx()] == int(n))
        for(auto g : CGAL::halfedges_around_source(v, T))
          if(is_marked(g) && !done[T.edge(g).idx()]) walk(g);
  for(auto e : T.edges())
    if(marked[e.idx()] && !done[e.idx()])
    {
      H h = T.halfedge(e);
      add_node(T.source(h), CGAL::Cross_field_quad_meshing::Block_node_kind::LOOP_POINT);
      walk(h);
    }
  // blocks
  bd.face_block.assign(T.number_of_faces(), -1);
  int nb = 0;
  for(auto f0 : T.faces())
  {
    if(bd.face_block[f0.idx()] >= 0) continue;
    std::vector<typename Mesh::Face_index> stack{f0};
    bd.face_block[f0.idx()] = nb;
    while(!stack.empty())
    {
      auto f = stack.back();
      stack.pop_back();
      for(auto h : T.halfedges_around_face(T.halfedge(f)))
      {
        if(is_marked(h)) continue;
        auto g = T.face(T.opposite(h));
        if(g != Mesh::null_face() && bd.face_block[g.idx()] < 0) { bd.face_block[g.idx()] = nb; stack.push_back(g); }
      }
    }
    ++nb;
  }
  bd.blocks.resize(std::size_t(nb));
  std::vector<char> seen(T.number_of_halfedges(), 0);
  auto angle_at = [&](H h) { // angle at target(h) in face(h)
    const auto& a = T.point(T.source(h)); const auto& p = T.point(T.target(h)); const auto& b = T.point(T.target(T.next(h)));
    const auto u = a - p, w = b - p;
    return std::atan2(std::sqrt(CGAL::cross_product(u, w).squared_length()), u * w);
  };
  for(auto h0 : T.halfedges())
  {
    if(T.is_border(h0) || !is_marked(h0) || seen[h0.idx()]) continue;
    const std::size_t b = std::size_t(bd.face_block[T.face(h0).idx()]);
    auto& B = bd.blocks[b];
    ++B.boundary_cycles;
    // the cycle, and the block's angle at the target of each of its halfedges
    std::vector<H> cyc;
    std::vector<double> ang;
    for(H h = h0; !seen[h.idx()];)
    {
      seen[h.idx()] = 1;
      cyc.push_back(h);
      double a = angle_at(h);
      H g = T.next(h);
      while(!is_marked(g)) { g = T.next(T.opposite(g)); a += angle_at(T.prev(g)); }
      ang.push_back(a);
      h = g;
    }
    // start at a corner
    std::vector<std::size_t> corner_pos;
    for(std::size_t i = 0; i < cyc.size(); ++i)
    {
      const int n = node_of[T.target(cyc[i]).idx()];
      if(n < 0) continue;
      B.boundary_nodes.push_back(std::size_t(n));
      B.node_angles_degrees.push_back(ang[i] * 180. / CGAL_PI);
      if(ang[i] * 180. / CGAL_PI < 150.) { B.corners.push_back(std::size_t(n)); corner_pos.push_back(i); }
      else B.t_junctions.push_back(std::size_t(n));
    }
    if(B.corners.size() == 4)
      for(int s = 0; s < 4; ++s)
      {
        std::size_t i = (corner_pos[std::size_t(s)] + 1) % cyc.size();
        for(;;)
        {
          const auto cf = he_curve.at(cyc[i].idx());
          B.sides[std::size_t(s)].push_back(typename BD::Side_curve{cf.first, cf.second});
          // skip to the curve's last halfedge
          while(node_of[T.target(cyc[i]).idx()] < 0) i = (i + 1) % cyc.size();
          if(i == corner_pos[std::size_t((s + 1) % 4)]) break;
          i = (i + 1) % cyc.size();
        }
      }
  }
  bd.valid = true;
  for(auto& B : bd.blocks)
  {
    B.is_disk = B.boundary_cycles == 1;
    if(!B.is_valid()) bd.valid = false;
  }
  return bd;
}

// the square (a, b, c, d), counterclockwise, as two triangles; `flip` picks the other diagonal (grids alternate
// them so that no direction is favoured)
template <class Mesh, class V>
void add_square_as_triangles(Mesh& m, V a, V b, V c, V d, bool flip)
{
  if(!flip) { m.add_face(a, b, c); m.add_face(a, c, d); }
  else { m.add_face(a, b, d); m.add_face(b, c, d); }
}

// the unit sphere as a projected cube of 6 N x N grids (each square cut in two); `cube_edge` marks the 12 arcs
// of the cube's edges. Without `onto_sphere`: the cube [-1, 1]^3 itself, with its sharp edges.
template <class Mesh>
Mesh cube_sphere(int N, std::vector<char>& cube_edge, bool onto_sphere = true)
{
  typedef typename Mesh::Point Point;
  typedef typename Mesh::Vertex_index V;
  Mesh m;
  std::map<std::array<int, 3>, V> vid;
  auto vert = [&](std::array<int, 3> g) {
    auto it = vid.find(g);
    if(it != vid.end()) return it->second;
    const double x = 2. * g[0] / N - 1., y = 2. * g[1] / N - 1., z = 2. * g[2] / N - 1.;
    const double r = onto_sphere ? std::sqrt(x * x + y * y + z * z) : 1.;
    V v = m.add_vertex(Point(x / r, y / r, z / r));
    vid[g] = v;
    return v;
  };
  for(int axis = 0; axis < 3; ++axis)
    for(int side = 0; side < 2; ++side)
      for(int i = 0; i < N; ++i)
        for(int j = 0; j < N; ++j)
        {
          const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
          auto g = [&](int di, int dj) { std::array<int, 3> c; c[axis] = side * N; c[a1] = i + di; c[a2] = j + dj; return vert(c); };
          // (a1, a2, axis) is right-handed: counterclockwise seen from +axis
          std::array<V, 4> q = {{g(0, 0), g(1, 0), g(1, 1), g(0, 1)}};
          if(side == 0) std::swap(q[1], q[3]);
          add_square_as_triangles(m, q[0], q[1], q[2], q[3], (i + j) % 2 != 0);
        }
  std::map<V, std::array<int, 3> > grid;
  for(const auto& e : vid) grid[e.second] = e.first;
  cube_edge.assign(m.number_of_edges(), 0);
  for(auto e : m.edges())
  {
    const auto a = grid[m.vertex(e, 0)], b = grid[m.vertex(e, 1)];
    int same_extreme = 0;
    for(int d = 0; d < 3; ++d) if(a[d] == b[d] && (a[d] == 0 || a[d] == N)) ++same_extreme;
    if(same_extreme >= 2) cube_edge[e.idx()] = 1;
  }
  return m;
}

// A closed polyhedron made of axis-aligned rectangles, each an N-per-unit grid of squares cut in two: every
// rectangle is (origin, u, v) with its outward normal along u x v, integer coordinates, lengths in units.
template <class Mesh>
Mesh rectangle_polyhedron(int N, const std::vector<std::array<std::array<int, 3>, 3> >& rects)
{
  typedef typename Mesh::Point Point;
  typedef typename Mesh::Vertex_index V;
  Mesh m;
  std::map<std::array<long, 3>, V> vid;
  auto vert = [&](const std::array<long, 3>& g) { // g: coordinates times N
    auto it = vid.find(g);
    if(it != vid.end()) return it->second;
    const V v = m.add_vertex(Point(double(g[0]) / N, double(g[1]) / N, double(g[2]) / N));
    vid[g] = v;
    return v;
  };
  for(const auto& r : rects)
  {
    const auto& o = r[0]; const auto& u = r[1]; const auto& w = r[2];
    const int nu = N * int(std::abs(u[0]) + std::abs(u[1]) + std::abs(u[2])), nw = N * int(std::abs(w[0]) + std::abs(w[1]) + std::abs(w[2]));
    auto g = [&](int i, int j) {
      std::array<long, 3> c;
      for(int d = 0; d < 3; ++d) c[std::size_t(d)] = long(N) * o[std::size_t(d)] + (long(u[std::size_t(d)]) * N * i) / nu + (long(w[std::size_t(d)]) * N * j) / nw;
      return vert(c);
    };
    for(int i = 0; i < nu; ++i)
      for(int j = 0; j < nw; ++j)
      {
        const V a = g(i, j), b = g(i + 1, j), c = g(i + 1, j + 1), d = g(i, j + 1); // created in this order
        add_square_as_triangles(m, a, b, c, d, (i + j) % 2 != 0);
      }
  }
  return m;
}

// The L-shaped prism: the L of the unit squares [0,1]x[0,1], [1,2]x[0,1], [0,1]x[1,2], extruded over z in [0,1];
// 18 sharp edges, 10 convex corners and one concave edge (angle 270 degrees at its two ends on the top and bottom).
template <class Mesh>
Mesh l_prism(int N)
{
  std::vector<std::array<std::array<int, 3>, 3> > r;
  for(const auto& sq : std::vector<std::array<int, 2> >{{{0, 0}}, {{1, 0}}, {{0, 1}}})
  {
    r.push_back({{{{sq[0], sq[1], 1}}, {{1, 0, 0}}, {{0, 1, 0}}}}); // top, normal +z
    r.push_back({{{{sq[0], sq[1], 0}}, {{0, 1, 0}}, {{1, 0, 0}}}}); // bottom, normal -z
  }
  const std::vector<std::array<int, 2> > outline = {{{0, 0}}, {{2, 0}}, {{2, 1}}, {{1, 1}}, {{1, 2}}, {{0, 2}}};
  for(std::size_t k = 0; k < outline.size(); ++k) // counterclockwise: outward normal (dy, -dx) = u x z
  {
    const auto& a = outline[k]; const auto& b = outline[(k + 1) % outline.size()];
    r.push_back({{{{a[0], a[1], 0}}, {{b[0] - a[0], b[1] - a[1], 0}}, {{0, 0, 1}}}});
  }
  return rectangle_polyhedron<Mesh>(N, r);
}

// a (nu x nv) periodic-or-not grid mapped by `f(u, v)`, u in [0,1) periodic if `pu`, v likewise
template <class Mesh>
Mesh param_grid(int nu, int nv, bool pu, bool pv, const std::function<typename Mesh::Point(double, double)>& f)
{
  typedef typename Mesh::Vertex_index V;
  Mesh m;
  const int cu = pu ? nu : nu + 1, cv = pv ? nv : nv + 1;
  std::vector<V> vs;
  for(int j = 0; j < cv; ++j)
    for(int i = 0; i < cu; ++i) vs.push_back(m.add_vertex(f(double(i) / nu, double(j) / nv)));
  auto at = [&](int i, int j) { return vs[std::size_t((j % cv) * cu + (i % cu))]; };
  for(int j = 0; j < nv; ++j)
    for(int i = 0; i < nu; ++i)
    {
      add_square_as_triangles(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), (i + j) % 2 != 0);
    }
  return m;
}

// marks the grid edges of param_grid() along u = i0 / nu (all j) or v = j0 / nv (all i)
template <class Mesh>
void mark_grid_line(const Mesh& m, int nu, int nv, bool pu, bool pv, bool along_v, int index, std::vector<char>& marked)
{
  const int cu = pu ? nu : nu + 1, cv = pv ? nv : nv + 1;
  marked.resize(m.number_of_edges(), 0);
  auto at = [&](int i, int j) { return typename Mesh::Vertex_index(typename Mesh::size_type((j % cv) * cu + (i % cu))); };
  const int n = along_v ? nv : nu;
  for(int k = 0; k < n; ++k)
  {
    const auto a = along_v ? at(index, k) : at(k, index), b = along_v ? at(index, k + 1) : at(k + 1, index);
    const auto h = m.halfedge(a, b);
    if(h == Mesh::null_halfedge()) throw std::logic_error("mark_grid_line: not an edge");
    marked[m.edge(h).idx()] = 1;
  }
}

} // namespace cfqm_test

#endif // CFQM_TEST_SURFACE_FIXTURES_H
