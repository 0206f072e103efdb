// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_DECOMPOSITION_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_DECOMPOSITION_H

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief what a node of the block graph is.
 */
enum class Block_node_kind
{
  SINGULARITY,   ///< a singularity of the cross field
  CORNER,        ///< a corner of the domain
  INTERSECTION,  ///< a crossing of separatrices (four or more curves)
  BOUNDARY_HIT,  ///< where a separatrix meets the boundary
  T_JUNCTION,    ///< an interior point where three curves meet (a separatrix ending on another one)
  END,           ///< a dangling end of a separatrix
  LOOP_POINT,    ///< an arbitrary point of a closed curve that meets no other curve (e.g. an untouched hole)
  SPLIT_CENTRE   ///< surfaces: the centre of a block with 3 or 5 to 8 corners split into four-sided ones (`split_polygonal_blocks`), reached by one curve per corner
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief a multi-block decomposition of a planar domain or of a surface, as computed by `build_block_decomposition()`.
 */
template <class TriangleMesh>
struct Block_decomposition
{
  typedef typename boost::property_traits<typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type Point_3;
  typedef CGAL::Surface_mesh<Point_3> Mesh;

  /// a node of the graph
  struct Node
  {
    Point_3 position;
    Block_node_kind kind = Block_node_kind::END;
    int singularity = -1;   ///< index into the singularities, or -1
    int corner = -1;        ///< index into the corners, or -1
    int degree = 0;         ///< number of curve ends at the node
    std::size_t vertex = 0; ///< index of its vertex in `triangulation` (`Mesh::Vertex_index(vertex)`)
  };
  /// a piece of separatrix or of boundary between two nodes (the two are equal for a closed curve)
  struct Curve
  {
    std::vector<Point_3> points;   ///< from `source` to `target`
    std::size_t source = 0, target = 0; ///< node indices
    int separatrix = -1;           ///< id of the separatrix it comes from, or -1
    int boundary_loop = -1;        ///< index of the boundary loop it comes from, or -1
    bool sharp_feature = false;    ///< it follows sharp feature edges of the input surface
    /// the vertices of `triangulation` along the curve: `Mesh::Vertex_index(vertices[i])` is at `points[i]`
    /// (planar domains: in the plane z of the input), consecutive ones are joined by an edge of `triangulation`, the
    /// first and the last are the `vertex` of the source and target nodes
    std::vector<std::size_t> vertices;
  };
  /// a curve on a block side, with its orientation
  struct Side_curve
  {
    std::size_t curve = 0;
    bool forward = true;   ///< the side walks the curve from `source` to `target`
  };
  /// a block
  struct Block
  {
    std::vector<std::size_t> corners;             ///< corner nodes, counterclockwise (4 for a valid block)
    std::array<std::vector<Side_curve>, 4> sides; ///< side k goes from `corners[k]` to `corners[(k+1)%4]` (filled for 4 corners)
    std::vector<std::size_t> t_junctions;         ///< nodes on the sides that are not corners
    std::vector<std::size_t> boundary_nodes;      ///< all nodes of the boundary cycle, counterclockwise
    std::vector<double> node_angles_degrees;      ///< the block's interior angle at each of `boundary_nodes`
    /// nodes where the block's interior angle is reflex (above `reflex_angle_degrees`, e.g. a 270-degree domain
    /// corner left without its separatrices): such a turn can be neither a block corner nor a point of a side of a
    /// structured grid (planar domains only; empty on surfaces)
    std::vector<std::size_t> reflex_nodes;
    double area = 0.;
    std::size_t boundary_cycles = 0;              ///< 1 for a topological disk
    bool is_disk = false;                         ///< one boundary cycle, no pinched vertex
    /// a four-sided disk without a reflex turn
    bool is_valid() const { return is_disk && corners.size() == 4 && reflex_nodes.empty(); }
  };
  /// counters
  struct Stats
  {
    std::size_t traced = 0, kept = 0, redundant_removed = 0, limit_cycles = 0;
    std::size_t t_junctions = 0;                 ///< distinct nodes that are T-junctions of some block
    std::size_t triangular_blocks_repaired = 0;  ///< triangular blocks repaired (by a continuation or a removal)
    std::size_t separatrices_continued = 0;      ///< repairs that continued a separatrix past the singularity it ended at
    std::size_t separatrices_used = 0;           ///< separatrices in the final graph
    std::size_t singularities_misplaced = 0;     ///< interior singularities that are not a corner of exactly 4 - k blocks (k/4 the index)
    std::size_t non_disk_cuts = 0;               ///< field lines added by the cut rule to make non-disk blocks disks
    /// `retry_with_boundary_nodes()` traced again with singularities next to the boundary made boundary nodes, and
    /// kept that result (`Separatrix_set::singularity_boundary_blocks` lists them; it may list none)
    bool boundary_node_retry = false;
    /// `quad_mesh_planar_domain()`: the first decomposition was invalid and this one was built on the 1-to-4 split
    /// copy of the domain (`split_triangles_1_to_4()`, `Quad_mesh_result::refined_mesh`), before any boundary-node retry
    bool refined_retry = false;
    /// surfaces: the first decomposition was invalid and the one kept stops the separatrices at their crossings
    /// by the motorcycle rule (the later arrival stops on the earlier one, see `build_block_decomposition()`)
    bool motorcycle_retry = false;
    std::size_t motorcycle_stops = 0;              ///< separatrices the motorcycle rule stopped (T-junctions it made)
    std::size_t motorcycle_same_family_stops = 0;  ///< ... of them at a crossing below 35 degrees (numerical drift of one field line onto another)
    /// surfaces: disk blocks with 3 or 5 to 8 corners split into four-sided blocks by a centre node and spokes
    /// (named parameter `split_polygonal_blocks`, see `build_block_decomposition()`)
    std::size_t polygon_blocks_split = 0;
  };

  /// a block's interior angle at a node above this is a reflex turn (`Block::reflex_nodes`): within 20 degrees of
  /// a concave right angle (270). A side may bend inwards less: the two quads at a 240-degree bend (Triangle's
  /// double_hex3.poly, a 240-degree corner left with one block) have 120-degree angles and mesh well, while at 270
  /// the side's grid lines fold (face.poly had an inverted quad there)
  static constexpr double reflex_angle_degrees = 250.;

  std::vector<Node> nodes;
  std::vector<Curve> curves;
  std::vector<Block> blocks;
  Mesh triangulation;            ///< the domain triangulated with the boundary and separatrices as constraints (z of the input plane); on a surface, the input triangles split along the separatrices
  std::vector<int> face_block;   ///< block of each face of `triangulation`, indexed by `Face_index::idx()`
  Stats stats;
  double area = 0.;              ///< sum of the block areas
  std::size_t holes = 0;         ///< boundary loops minus one (the domain is assumed connected)
  std::size_t graph_components = 0; ///< connected components of the graph of nodes and curves
  bool surface = false;          ///< computed on a curved surface (see `build_block_decomposition()`)
  int euler_characteristic = 0;  ///< surfaces: \f$ \chi = V - E + F \f$ of the input mesh
  /// Euler's relation. Planar domains: of the planar graph with the outer face and the holes as faces,
  /// `nodes - curves + (blocks + 1 + holes) == 1 + graph_components`. Surfaces (the boundary loops are curves of
  /// the graph, so the blocks are the faces of a cell decomposition when they are disks):
  /// `nodes - curves + blocks == euler_characteristic`
  bool euler_relation_holds() const
  {
    if(surface) return long(nodes.size()) - long(curves.size()) + long(blocks.size()) == long(euler_characteristic);
    return long(nodes.size()) - long(curves.size()) + long(blocks.size() + 1 + holes) == 1 + long(graph_components);
  }
  bool valid = false;            ///< every block is a four-sided disk without a reflex turn, no singularity is strictly inside a block, and each interior singularity of index k/4 is a corner of the 4 - k blocks it touches
  std::string message;           ///< why it is not valid (empty if it is)
  std::vector<std::size_t> used_separatrices; ///< ids of the separatrices in the graph
  std::vector<std::size_t> removed_for_repair; ///< ids of the separatrices removed to repair triangular blocks, in order
};

} // namespace Cross_field_quad_meshing
} // namespace CGAL

// the construction, which needs the types above
#include <CGAL/Cross_field_quad_meshing/internal/block_graph.h>
#include <CGAL/Cross_field_quad_meshing/internal/surface_block_graph.h>
#include <CGAL/Cross_field_quad_meshing/internal/planar_cut_rule.h>
#include <CGAL/Cross_field_quad_meshing/internal/polygon_block_split.h>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief builds the planar graph of the boundary and of the kept separatrices of `separatrices`, and its blocks.
 *
 * The boundary loops of `tm` and the polylines of the kept separatrices are inserted as constraints into a
 * `Constrained_triangulation_plus_2` over a `Constrained_Delaunay_triangulation_2` with `Exact_predicates_tag`,
 * so crossings become vertices. A separatrix end that lies on a boundary edge or inside a segment of another
 * separatrix (within 1e-9 of the domain size) is inserted into that polyline first, so the graph is connected
 * there exactly. Faces inside the domain (odd nesting level across the boundary constraints) are flood-filled
 * without crossing constrained edges: each component is a block. Nodes are the vertices where the number of
 * constrained edges is not 2, the singularities and the corners; curves are the chains of constrained edges
 * between nodes. The corners of a block are the nodes of its boundary cycle where its interior angle, measured
 * with chords of the mean edge length, is below 150 degrees; a node where it is above 250 degrees
 * (`reflex_angle_degrees`) is a reflex turn (`Block::reflex_nodes`, e.g. a concave domain corner whose separatrices
 * were all removed): the block is then invalid, a structured grid cannot turn inwards on a side.
 *
 * <b>Triangular blocks</b> (3 corners, paper §10) are repaired by a search over sequences of repairs. A repair of a
 * triangular block is, for each separatrix on its boundary, continuing its tracing past the singularity it ends at
 * (`Separatrix_set::continue_tracing`, the paper's re-propagation, Fig. 41) or removing it (Fig. 42); the graph is
 * rebuilt for each, and the first triangular block of the graph it leaves is repaired next. A graph is judged by
 * its invalid blocks plus misplaced singularities (`stats.singularities_misplaced`; a block with a reflex turn is
 * invalid) and by the quads missing at concave corners (above 180 degrees: the corner's valence minus the quads its
 * blocks give its vertex, 1 where it is a block corner, 2 where a block side passes through it; a convex corner can
 * do with fewer). The search is depth first, the repairs of each block in the order fewest missing quads, then
 * fewest invalid blocks plus misplaced singularities, then continuations first, then the highest id, so its first
 * end (a graph without triangular block) is the one a choice of one repair at a time gives. That end is kept if it has
 * no invalid block, no misplaced singularity and no more missing quads than before the repairs, or if a block is
 * not a disk (the cut rule comes first), or if the chain is longer than 8 repairs (they are applied and the next
 * round goes on); otherwise the sequences at most one repair longer are searched, within 200 graphs (1000 over all
 * rounds), and the best end is applied (fewest invalid blocks plus misplaced singularities, then fewest missing quads; ties: the
 * first found). Repairs are counted in `stats.triangular_blocks_repaired` (of which `stats.separatrices_continued`
 * continuations; the removed ids are in `removed_for_repair`).
 *
 * <b>Cut rule</b> (planar domains, beyond the paper; internal/planar_cut_rule.h). Each time the graph is built, a
 * block with several boundary cycles — an annulus whose field has no singularity has no separatrix at all — is cut by field
 * lines (`Separatrix_set::trace_planar_cut`, kept in `separatrices` with `Separatrix::cut`): from the middle of the
 * edges at a quarter and three quarters of the length of its longest boundary cycle, along the cross branch that
 * heads into the block, to the domain boundary (crossing other curves on the way, which the graph makes nodes). A
 * line that ends elsewhere (at a singularity, or at the length bound) is dropped. At most 4 rounds;
 * `stats.non_disk_cuts` counts the lines.
 *
 * <b>Surfaces</b> (internal/surface_block_graph.h). The kept separatrix polylines are cut into the input mesh:
 * each face they meet is re-triangulated in its plane by a constrained Delaunay triangulation (exact predicates) of
 * its corners, the points where polylines cross its edges (shared with the neighbour face through the edge and its
 * parameter, so the pieces glue into one conforming mesh; a point closer than 1% of the edge to a vertex is that
 * vertex, and so is a point of the face whose two other barycentric coordinates are below 1%, e.g. a singularity
 * measured at a vertex) and the segments inside it; crossings become vertices. `triangulation` is that mesh (every point on the
 * input surface), the boundary loops and the separatrices are chains of its edges, and blocks are the connected
 * components of faces across the other edges. Nodes are the vertices where the number of curve edges is not 2, the
 * singularities and the corners. A block's interior angle at a node is the sum of the angles of its triangles at
 * that vertex; a node is a corner of the block below 150 degrees, except a border or sharp-feature corner that no
 * separatrix reaches (only its two border or feature curves), which is a corner exactly when its angle is one quarter
 * turn (below 135 degrees: one of 135 to 225 degrees has ideal valence 2, flat for the field and the tracing), and a
 * singularity of index \f$ k/4 \f$ reached by exactly \f$ 4 - k \f$ curves is a corner of each of its blocks
 * (below 179 degrees). A block is a disk when its
 * boundary is one cycle without a repeated vertex and \f$ V - E + F = 1 \f$ over its triangles. Euler's relation is
 * `nodes - curves + blocks == euler_characteristic` (\f$ \chi \f$ of `tm`).
 *
 * <b>Cut rule</b> (surfaces, beyond the paper). A block that is not a disk — the open cylinder or a torus whose
 * field has no singularity have no separatrix at all; an annulus can also lie between separatrices — is cut by
 * field lines (`Separatrix_set::trace_cut`, kept in `separatrices` with `Separatrix::cut`): from the middle of the
 * boundary edges at a quarter and three quarters of the length of its longest boundary cycle, along the cross branch
 * that heads into the block, until the boundary or a crossing with a curve (a T-junction, inserted into that curve)
 * or with itself; a block without boundary first gets a field line from inside it that closes up into a loop.
 * Following the field, a cut meets the boundary and the curves at about 90 degrees, so the pieces get four corners.
 * At most 4 rounds; `stats.non_disk_cuts` counts the cuts.
 *
 * Triangular blocks, and two-cornered slivers between two separatrices (one field line traced twice, e.g. from a
 * singularity and from a corner, touching itself at shared mesh vertices where no crossing test sees it), are
 * repaired one at a time (the greedy choice of one repair above, without the search), with the number of trial graphs capped at 6 in all (each is a whole
 * build): past that, every triangular block is repaired in the same round without trials (its highest-id separatrix
 * that can be continued, and was not continued before, is; else its highest-id one is removed), and at most 8 rounds are made. The round
 * with the fewest invalid blocks plus misplaced singularities is the result (a later, worse one is undone).
 *
 * <b>Polygon split rule</b> (surfaces, beyond the paper; internal/polygon_block_split.h; named parameter
 * `split_polygonal_blocks`, default `true`). When the result is still invalid, each disk block with n = 3 or 5 to 8
 * corners $ V_0 \dots V_{n-1} $ is split into n four-sided blocks $ (M_j, V_{j+1}, M_{j+1}, C) $ by a centre
 * node C (kind `SPLIT_CENTRE`, a vertex of `triangulation` strictly inside the block) and n curves ("spokes",
 * `separatrix == -1`, `boundary_loop == -1`) from C to a vertex $ M_j $ of each side j. For odd n, $ M_j $ is
 * where the two tangent lengths at each corner are equal ($ t_j + t_{j+1} = L_j $ cyclically: a triangle's
 * incircle touch points), for even n the side's middle, clamped to a quarter to three quarters of the side and snapped
 * to the side's nearest vertex (not a corner, not a singularity); a curve through it is split there, the new node a
 * T-junction (or `BOUNDARY_HIT` on the border) of the neighbour block. C minimises the largest edge-path distance to
 * the $ M_j $; the spokes are pairwise disjoint shortest edge paths through vertices strictly inside the block. A
 * block whose spokes cannot be routed is left as it is. Each split keeps Euler's relation (1 + m nodes, n + m curves,
 * n - 1 blocks, m the curves split); `stats.polygon_blocks_split` counts the splits, and `valid`, `message` and
 * `stats.singularities_misplaced` are computed again with the same checks. The quad mesh then has a vertex of
 * valence n at each centre (an irregular vertex where the field has no singularity).
 *
 * What the surface path fills: every field of `Node` (with `vertex`, the node's vertex of `triangulation`), of
 * `Curve` (with `vertices`: `Mesh::Vertex_index(c.vertices[i])` is at `c.points[i]`, consecutive ones joined by an
 * edge of `triangulation`, the first and last the source and target nodes' `vertex`), of `Block` (corners
 * counterclockwise around the surface normal, sides as curve chains from corner to corner, so a side is walked as the
 * vertex chain of its curves, each reversed when not `forward`), `face_block` for every face of `triangulation`,
 * `area`, `stats`, `valid`, `message`, `used_separatrices`, `removed_for_repair`, `surface == true`,
 * `euler_characteristic`, `graph_components`, `holes` (boundary loops minus one).
 *
 * The function does not throw on an invalid decomposition: it returns it with `valid == false` and a `message`.
 *
 * \param tm the triangle mesh (planar or surface) the separatrices were traced on
 * \param separatrices the result of `trace_separatrices()` (its `removed` flags are updated by the repairs)
 * \param singularities, corners the ones given to `trace_separatrices()` (a singularity that separatrices start
 *        from, `Separatrix_set::singularity_interior`, that is not a node makes the decomposition invalid)
 * \param np `vertex_point_map`, and `repair_triangular_blocks` (bool, default `true`: repair them; `false`:
 *        leave them, e.g. to look at them); on a curved surface `sharp_edge_angle` and `edge_is_constrained_map` as
 *        given to `trace_separatrices()`: the sharp feature edges are curves of the graph (`Curve::sharp_feature`),
 *        so no block straddles a feature and the quad edges of the next stage follow it; with `feature_angle`,
 *        the vertices where a feature turns are nodes (kind `CORNER`, `corner == -1`); `split_polygonal_blocks`
 *        (bool, default `true`; surfaces only): the polygon split rule above.
 * \throws Invalid_input if `tm` is empty or not a triangle mesh
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Block_decomposition<TriangleMesh>
build_block_decomposition(const TriangleMesh& tm, Separatrix_set<TriangleMesh>& separatrices,
                          const std::vector<Singularity<TriangleMesh> >& singularities,
                          const std::vector<Domain_corner<TriangleMesh> >& corners,
                          const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type VPM;
  const VPM vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));
  if(!internal::is_z_constant_mesh(tm, vpm)) // a curved surface: internal/surface_block_graph.h
  {
    Block_decomposition<TriangleMesh> sbd;
    internal::build_surface_block_decomposition(tm, vpm, separatrices, singularities, corners,
      choose_parameter(get_parameter(np, internal_np::repair_triangular_blocks), true), sbd,
      internal::sharp_feature_edges(tm, vpm, np), choose_parameter(get_parameter(np, internal_np::feature_angle), 30.));
    if(choose_parameter(get_parameter(np, internal_np::split_polygonal_blocks), true)
       && separatrices.singularity_interior.size() == singularities.size())
    {
      std::vector<int> quarters;
      for(const auto& s : singularities) quarters.push_back(s.index_quarters);
      internal::split_polygonal_blocks(sbd, separatrices.singularity_interior, quarters);
    }
    return sbd;
  }
  const internal::Streamline_tracer<TriangleMesh, int, VPM> tr(tm, 0, vpm);

  std::vector<internal::V2> spos, cpos;
  std::vector<char> s_interior;
  std::vector<int> s_quarters, s_wall; // s_wall: blocks at a boundary node (Separatrix_set::singularity_boundary_blocks), else 0
  // the singularities that must be block corners: the ones the tracing started from (not those on the boundary
  // or merged with a corner); for a hand-made set without that record, the ones strictly inside the domain
  const bool recorded = separatrices.singularity_interior.size() == singularities.size();
  for(std::size_t k = 0; k < singularities.size(); ++k)
  {
    const auto& s = singularities[k];
    const bool node = separatrices.singularity_node.size() == singularities.size(); // the tracing's node position
    const auto& p = node ? separatrices.singularity_node[k] : s.position;
    const internal::V2 c(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
    spos.push_back(c);
    s_wall.push_back(separatrices.singularity_boundary_blocks.size() == singularities.size() ? separatrices.singularity_boundary_blocks[k] : 0);
    s_quarters.push_back(s.index_quarters);
    s_interior.push_back(recorded ? separatrices.singularity_interior[k]
                                  : char(tr.distance_to_boundary(c) > 1e-3 * tr.local_size(c) && tr.distance_to_domain(c) == 0.));
  }
  for(const auto& c : corners)
    cpos.push_back(internal::V2(CGAL::to_double(c.position.x()), CGAL::to_double(c.position.y())));

  std::size_t cuts = 0, cut_rounds = 0;
  const bool repair = choose_parameter(get_parameter(np, internal_np::repair_triangular_blocks), true);
  Block_decomposition<TriangleMesh> bd;
  std::size_t repaired = 0;
  std::vector<std::size_t> removed_ids;
  std::size_t continued_count = 0;
  std::size_t spent = 0; // graphs built by the repair searches of all rounds
  for(std::size_t round = 0;; ++round)
  {
    std::vector<std::vector<internal::V2> > polylines;
    std::vector<std::size_t> ids;
    for(const auto& s : separatrices.separatrices)
    {
      if(!s.kept()) continue;
      std::vector<internal::V2> p;
      for(const auto& q : s.points) p.push_back(internal::V2(CGAL::to_double(q.x()), CGAL::to_double(q.y())));
      polylines.push_back(p);
      ids.push_back(s.id);
    }
    bd = Block_decomposition<TriangleMesh>();
    std::vector<std::vector<std::size_t> > triangular; // separatrix ids around each triangular block
    internal::build_block_graph(tr, polylines, ids, spos, s_interior, s_quarters, s_wall, cpos, bd, triangular);
    // blocks that are not disks (an annulus without singularity, or one left by a repair) are cut by field lines
    if(cut_rounds < 4)
      if(const std::size_t added = internal::add_planar_cuts(bd, separatrices)) { cuts += added; ++cut_rounds; continue; }
    if(!repair || triangular.empty() || round > separatrices.separatrices.size()) break;
    // candidate repairs of a triangular block, for each separatrix on its boundary: continue tracing it past the
    // singularity it ends at (paper Fig. 41), or remove it (Fig. 42). A repair is judged by the graph it leaves, and
    // a sequence of them by the graph at its end (depth-first search, see the documentation above)
    struct Repair_step { std::size_t id; bool continued; Separatrix<TriangleMesh> line; };
    struct Trial
    {
      std::size_t bad = 0;      // invalid blocks plus misplaced singularities
      std::size_t deficit = 0;  // quads missing at concave corners (concave_deficit())
      bool non_disk = false;    // a block the cut rule will cut first
      std::vector<std::size_t> next; // the separatrices around the first triangular block, if any
    };
    // quads missing at concave corners (above 180 degrees): corner_valence minus the quads the blocks give the corner's
    // vertex, 1 for a block that has it as a corner, 2 for one whose side passes through it (a T-junction), 3 for a
    // reflex turn. A convex corner can do with fewer (a 127-degree corner of valence 2 in one block), a concave
    // one cannot: it loses its separatrices to the repairs
    auto concave_deficit = [&](const Block_decomposition<TriangleMesh>& g) {
      std::size_t deficit = 0;
      if(separatrices.corner_valence.size() != corners.size()) return deficit;
      std::vector<long> quads(g.nodes.size(), 0);
      for(const auto& b : g.blocks)
        for(std::size_t i = 0; i < b.boundary_nodes.size() && i < b.node_angles_degrees.size(); ++i)
        {
          const double a = b.node_angles_degrees[i];
          quads[b.boundary_nodes[i]] += a < 150. ? 1 : a > Block_decomposition<TriangleMesh>::reflex_angle_degrees ? 3 : 2;
        }
      for(std::size_t n = 0; n < g.nodes.size(); ++n)
      {
        const int c = g.nodes[n].corner;
        if(c < 0 || !(corners[std::size_t(c)].angle_degrees > 180.)) continue;
        const long v = separatrices.corner_valence[std::size_t(c)];
        if(quads[n] < v) deficit += std::size_t(v - quads[n]);
      }
      return deficit;
    };
    std::size_t trials = 0;
    auto evaluate = [&](const std::vector<Repair_step>& path) {
      std::map<std::size_t, const Repair_step*> last; // the path's last step on each separatrix
      for(const auto& st : path) last[st.id] = &st;
      std::vector<std::vector<internal::V2> > pl;
      std::vector<std::size_t> pid;
      for(std::size_t i = 0; i < ids.size(); ++i)
      {
        const auto it = last.find(ids[i]);
        if(it == last.end()) { pl.push_back(polylines[i]); pid.push_back(ids[i]); continue; }
        if(!it->second->continued) continue;
        pl.push_back(std::vector<internal::V2>());
        for(const auto& q : it->second->line.points) pl.back().push_back(internal::V2(CGAL::to_double(q.x()), CGAL::to_double(q.y())));
        pid.push_back(ids[i]);
      }
      ++trials;
      Block_decomposition<TriangleMesh> trial;
      std::vector<std::vector<std::size_t> > tri2;
      internal::build_block_graph(tr, pl, pid, spos, s_interior, s_quarters, s_wall, cpos, trial, tri2);
      Trial t;
      for(const auto& b : trial.blocks) { if(!b.is_valid()) ++t.bad; if(!b.is_disk) t.non_disk = true; }
      t.bad += trial.stats.singularities_misplaced;
      t.deficit = concave_deficit(trial);
      if(!tri2.empty()) t.next = tri2.front();
      return t;
    };
    auto current_line = [&](const std::vector<Repair_step>& path, std::size_t id) {
      for(auto it = path.rbegin(); it != path.rend(); ++it) if(it->id == id) return it->line;
      return separatrices.separatrices[id];
    };
    // depth first, the candidates of each block in the order of preference of one repair (fewest quads missing at
    // concave corners, then fewest invalid blocks plus misplaced singularities, then continuations before removals,
    // then the highest id first); which end is kept: see the documentation above
    const std::size_t max_trials = 200;
    std::size_t max_depth = 8;
    const std::size_t root_deficit = concave_deficit(bd);
    std::vector<Repair_step> path, best_path;
    std::pair<std::size_t, std::size_t> best_key(std::numeric_limits<std::size_t>::max(), 0);
    bool done = false, first_end = true;
    std::function<void(const std::vector<std::size_t>&)> search = [&](const std::vector<std::size_t>& block) {
      std::vector<std::pair<Trial, Repair_step> > cands;
      if(separatrices.continue_tracing)
        for(auto it = block.rbegin(); it != block.rend(); ++it)
        {
          Repair_step st{*it, true, current_line(path, *it)};
          if(!separatrices.continue_tracing(st.line)) continue;
          path.push_back(st);
          cands.push_back(std::make_pair(evaluate(path), st));
          path.pop_back();
        }
      for(auto it = block.rbegin(); it != block.rend(); ++it)
      {
        path.push_back(Repair_step{*it, false, Separatrix<TriangleMesh>()});
        cands.push_back(std::make_pair(evaluate(path), path.back()));
        path.pop_back();
      }
      std::stable_sort(cands.begin(), cands.end(), [](const std::pair<Trial, Repair_step>& x, const std::pair<Trial, Repair_step>& y) {
        return x.first.deficit < y.first.deficit || (x.first.deficit == y.first.deficit && x.first.bad < y.first.bad); });
      for(const auto& c : cands)
      {
        path.push_back(c.second);
        const bool end = c.first.next.empty() || c.first.non_disk;
        if(end || path.size() >= max_depth || trials >= max_trials || spent + trials >= 5 * max_trials)
        {
          const std::pair<std::size_t, std::size_t> key(c.first.bad, c.first.deficit);
          if(key < best_key) { best_key = key; best_path = path; }
          if(first_end)
          {
            first_end = false;
            done = !end || c.first.non_disk || (c.first.bad == 0 && c.first.deficit <= root_deficit);
            max_depth = path.size() + 1;
          }
          else done = (c.first.bad == 0 && c.first.deficit <= root_deficit);
          done = done || trials >= max_trials || spent + trials >= 5 * max_trials;
        }
        else search(c.first.next);
        path.pop_back();
        if(done) return;
      }
    };
    search(triangular.front());
    spent += trials;
    for(const auto& st : best_path)
    {
      if(st.continued)
      {
        separatrices.separatrices[st.id] = st.line;
        ++continued_count;
      }
      else
      {
        separatrices.separatrices[st.id].removed = true;
        removed_ids.push_back(st.id);
      }
      ++repaired;
    }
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
  return bd;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief same as above on a copy of `separatrices`, which is left unchanged (the repairs are only visible in
 * the result: `stats`, `removed_for_repair`, `used_separatrices`).
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Block_decomposition<TriangleMesh>
build_block_decomposition(const TriangleMesh& tm, const Separatrix_set<TriangleMesh>& separatrices,
                          const std::vector<Singularity<TriangleMesh> >& singularities,
                          const std::vector<Domain_corner<TriangleMesh> >& corners,
                          const NamedParameters& np = parameters::default_values())
{
  Separatrix_set<TriangleMesh> copy = separatrices;
  return build_block_decomposition(tm, copy, singularities, corners, np);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingBlocks
 * \brief the second try of the planar pipeline when `decomposition` (built from `separatrices`) is not valid: traces
 * the separatrices again with the named parameter `boundary_node_distance` set to 1, so that a singularity of
 * negative index closer to a smooth part of the boundary than its face's mean edge length becomes a node on the
 * boundary (see `trace_separatrices()`; the tracing then also resolves the
 * singularities' slots and starts corners merged with a -1/4 singularity from that singularity), builds the blocks again, and keeps the new pair when it has fewer invalid
 * blocks plus misplaced singularities (`stats.boundary_node_retry` is then set), whether or not a singularity became
 * a boundary node: the corner starts can be what helps (Triangle's face.poly at size 5.3, whose 127-degree top
 * corner, merged with a -1/4 singularity, starts along its own edge on the first try and cuts a sliver that no
 * repair sequence searched makes four-sided). Such singularities' separatrices
 * that point to the wall reach it at once or run along it and cut sliver blocks (Triangle's A.poly, whose serifs are
 * one edge thick; Directional's flatmesh.off, whose holes have their four -1/4 singularities a third of an edge from
 * the wall). Valid decompositions, surfaces, and runs that gave `boundary_node_distance` > 0 are left as they are: the bench
 * plates mesh better with their singularities inside (a valence-5 vertex, 72-degree corners, instead of 60-degree
 * quads at a boundary vertex of 3 quads).
 *
 * \param np the named parameters given to `trace_separatrices()` and `build_block_decomposition()`
 * \return whether the pair was replaced
 */
template <class TriangleMesh, class EdgeCrossMap, class NamedParameters = parameters::Default_named_parameters>
bool retry_with_boundary_nodes(const TriangleMesh& tm, const EdgeCrossMap& field,
                               const std::vector<Singularity<TriangleMesh> >& singularities,
                               const std::vector<Domain_corner<TriangleMesh> >& corners,
                               Separatrix_set<TriangleMesh>& separatrices, Block_decomposition<TriangleMesh>& decomposition,
                               const NamedParameters& np = parameters::default_values())
{
  if(decomposition.valid || decomposition.surface) return false;
  if(parameters::choose_parameter(parameters::get_parameter(np, internal_np::boundary_node_distance), 0.) > 0.) return false;
  auto badness = [](const Block_decomposition<TriangleMesh>& bd) {
    std::size_t n = bd.stats.singularities_misplaced;
    for(const auto& b : bd.blocks) if(!b.is_valid()) ++n;
    return n;
  };
  const auto np2 = np.boundary_node_distance(internal::boundary_node_retry_distance);
  Separatrix_set<TriangleMesh> seps = trace_separatrices(tm, field, singularities, corners, np2);
  Block_decomposition<TriangleMesh> bd = build_block_decomposition(tm, seps, singularities, corners, np2);
  if(!(badness(bd) < badness(decomposition))) return false;
  bd.stats.boundary_node_retry = true;
  separatrices = std::move(seps);
  decomposition = std::move(bd);
  return true;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_BLOCK_DECOMPOSITION_H
