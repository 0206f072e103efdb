// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_PLANAR_DOMAIN_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_PLANAR_DOMAIN_H

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingRef
 * \brief a planar straight-line graph that describes a planar domain: boundary and interior constraint
 * segments between points, and one seed point inside each hole.
 *
 * This is what Triangle's `.poly` files hold. With hole seeds, the domain is the union of the bounded regions
 * enclosed by the segments, minus the regions that contain a hole seed (Triangle's rule). Without hole seeds,
 * a region belongs to the domain when it is nested an odd number of times (the outer boundary is level 1, a
 * loop inside it bounds a hole, a loop inside that an island, ...). Segments inside the domain that do not
 * bound it (dangling segments) and isolated points are kept as constraints of the triangulation.
 *
 * \tparam Kernel a CGAL kernel
 */
template <class Kernel>
struct Planar_domain
{
  typedef typename Kernel::Point_2 Point_2;

  std::vector<Point_2> points;                         ///< all input points
  std::vector<std::array<std::size_t, 2> > segments;  ///< pairs of indices into `points`
  std::vector<Point_2> hole_seeds;                     ///< one point strictly inside each hole
  std::string source;                                  ///< file name for messages, may be empty
};

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_PLANAR_DOMAIN_H
