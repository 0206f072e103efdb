// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_PARAMETERS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_PARAMETERS_H

// Named parameters of the package.
//
// CGAL 5.5.1 generates the member functions of its parameter packs from a fixed list, so an outside
// package cannot add members to CGAL's own pack. We derive our own pack class that re-exposes every
// CGAL member (by including CGAL's list again with our own macro) and adds ours. Any chaining order
// works: `parameters::coherence_length(0.05).vertex_point_map(vpm).boundary_condition(...)`, and our
// functions accept plain CGAL packs too because `get_parameter` finds the CGAL base class.

#include <CGAL/Named_function_parameters.h>

// name_t, name, member/free function name
#define CGAL_CFQM_PARAMETER_LIST(X)                                          \
  X(coherence_length_t,      coherence_length,      coherence_length)        \
  X(boundary_condition_t,    boundary_condition,    boundary_condition)      \
  X(boundary_penalty_t,      boundary_penalty,      boundary_penalty)        \
  X(max_newton_iterations_t, max_newton_iterations, max_newton_iterations)   \
  X(newton_tolerance_t,      newton_tolerance,      newton_tolerance)        \
  X(feature_angle_t,         feature_angle,         feature_angle)           \
  X(sharp_edge_angle_t,      sharp_edge_angle,      sharp_edge_angle)        \
  X(target_edge_length_t,    target_edge_length,    target_edge_length)      \
  X(minimum_angle_t,         minimum_angle,         minimum_angle)           \
  X(cross_field_map_t,       cross_field_map,       cross_field_map)         \
  X(energy_history_t,        energy_history,        energy_history)          \
  X(tracing_step_t,          tracing_step,          tracing_step)            \
  X(patch_radius_t,          patch_radius,          patch_radius)            \
  X(boundary_node_distance_t, boundary_node_distance, boundary_node_distance) \
  X(max_separatrix_length_t, max_separatrix_length, max_separatrix_length)   \
  X(repair_triangular_blocks_t, repair_triangular_blocks, repair_triangular_blocks) \
  X(smoothing_iterations_t,  smoothing_iterations,  smoothing_iterations)    \
  X(smoothing_tolerance_t,   smoothing_tolerance,   smoothing_tolerance)     \
  X(finishing_sweeps_t,      finishing_sweeps,      finishing_sweeps)         \
  X(finishing_iterations_t,  finishing_iterations,  finishing_iterations)  \
  X(boundary_area_tolerance_t, boundary_area_tolerance, boundary_area_tolerance) \
  X(sharp_corner_truncation_t, sharp_corner_truncation, sharp_corner_truncation) \
  X(turn_scan_t,             turn_scan,             turn_scan)               \
  X(turn_scan_criterion_t,   turn_scan_criterion,   turn_scan_criterion)     \
  X(turn_scan_rescue_t,      turn_scan_rescue,      turn_scan_rescue)      \
  X(split_polygonal_blocks_t, split_polygonal_blocks, split_polygonal_blocks)

namespace CGAL {
namespace Cross_field_quad_meshing {

namespace internal_np {
using namespace CGAL::internal_np;
#define CGAL_CFQM_TAG(X, Y, Z) enum X { Y };
CGAL_CFQM_PARAMETER_LIST(CGAL_CFQM_TAG)
#undef CGAL_CFQM_TAG
} // namespace internal_np

/// A named-parameter pack that accepts every CGAL parameter and the package's own ones.
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base>
{
  typedef CGAL::Named_function_parameters<T, Tag, Base> CGAL_pack;
  typedef Named_function_parameters<T, Tag, Base> self;

  Named_function_parameters() : CGAL_pack() {}
  Named_function_parameters(const T& v) : CGAL_pack(v) {}
  Named_function_parameters(const T& v, const Base& b) : CGAL_pack(v, b) {}

  /// the CGAL base pack, for CGAL functions with several overloads told apart by the pack type
  const CGAL_pack& cgal_pack() const { return *this; }

#define CGAL_add_named_parameter(X, Y, Z)                                          \
  template <typename K> Named_function_parameters<K, CGAL::internal_np::X, self>   \
  Z(const K& k) const { return Named_function_parameters<K, CGAL::internal_np::X, self>(k, *this); }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define CGAL_CFQM_MEMBER(X, Y, Z)                                                  \
  template <typename K> Named_function_parameters<K, internal_np::X, self>         \
  Z(const K& k) const { return Named_function_parameters<K, internal_np::X, self>(k, *this); }
  CGAL_CFQM_PARAMETER_LIST(CGAL_CFQM_MEMBER)
#undef CGAL_CFQM_MEMBER
};

namespace parameters {
using namespace CGAL::parameters;

typedef Named_function_parameters<bool, CGAL::internal_np::all_default_t> Default_named_parameters;
inline Default_named_parameters default_values() { return Default_named_parameters(); }

#define CGAL_add_named_parameter(X, Y, Z)                                          \
  template <typename K> Named_function_parameters<K, CGAL::internal_np::X>         \
  Z(const K& k) { return Named_function_parameters<K, CGAL::internal_np::X>(k); }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define CGAL_CFQM_FREE(X, Y, Z)                                                    \
  template <typename K> Named_function_parameters<K, internal_np::X>               \
  Z(const K& k) { return Named_function_parameters<K, internal_np::X>(k); }
CGAL_CFQM_PARAMETER_LIST(CGAL_CFQM_FREE)
#undef CGAL_CFQM_FREE
} // namespace parameters

/// How the cross field is aligned with the boundary (and with sharp feature edges).
enum class Boundary_condition
{
  STRONG, ///< Dirichlet: boundary unknowns are fixed to the aligned cross
  WEAK    ///< penalty: boundary unknowns are pulled towards the aligned cross
};

/// How the turn scan of a closed feature-free surface's cross field (named parameter `turn_scan`) ranks the turns.
enum class Turn_scan_criterion
{
  BLOCKS, ///< the full block decomposition of every turn: the valid one with the fewest blocks
  TRACE   ///< the separatrices only: fewest limit cycles, then most singularity-to-singularity connections (cheaper)
};

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_PARAMETERS_H
