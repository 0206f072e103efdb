// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_QUALITY_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_QUALITY_H

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief the corner-angle quality of a planar quadrilateral (paper eq. 19):
 * \f$ \eta(q) = \max(1 - \frac{2}{\pi}\max_i |\frac{\pi}{2} - \alpha_i|, 0) \f$.
 *
 * The corners are given counterclockwise. The angle \f$ \alpha_i \f$ at corner \f$ p_i \f$ is the signed
 * angle from \f$ p_{i+1} - p_i \f$ to \f$ p_{i-1} - p_i \f$ in \f$ (-\pi, \pi] \f$: a reflex, flat or inverted
 * corner has \f$ \alpha_i \le 0 \f$ or \f$ \alpha_i \ge \pi \f$ and gives \f$ \eta = 0 \f$, as in
 * `quadcheck.py`. 1 for a rectangle.
 */
inline double quad_quality(const std::array<std::array<double, 2>, 4>& p)
{
  const double half_pi = 0.5 * CGAL_PI;
  double worst = 0.;
  for(int i = 0; i < 4; ++i)
  {
    const std::array<double, 2>& a = p[i];
    const std::array<double, 2>& n = p[(i + 1) % 4];
    const std::array<double, 2>& b = p[(i + 3) % 4];
    const double ux = n[0] - a[0], uy = n[1] - a[1], vx = b[0] - a[0], vy = b[1] - a[1];
    const double cr = ux * vy - uy * vx, dt = ux * vx + uy * vy;
    if(!(cr > 0.)) return 0.;
    // |pi/2 - alpha| with alpha = atan2(cr, dt) in (0, pi): |atan(dt / cr)|
    worst = (std::max)(worst, std::abs(std::atan(dt / cr)));
  }
  return (std::max)(1. - worst / half_pi, 0.);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief a summary of per-quad qualities \f$ \eta \f$.
 */
struct Quality_summary
{
  std::size_t quads = 0;          ///< number of quads
  double min = 0.;                ///< \f$ \eta_\omega \f$: the smallest quality
  double mean = 0.;               ///< \f$ \bar\eta \f$: the mean quality
  double max = 0.;                ///< the largest quality
  double fraction_above_0_9 = 0.; ///< \f$ \eta_{0.9} \f$: fraction of quads with \f$ \eta > 0.9 \f$ (in [0, 1])
  std::size_t invalid = 0;        ///< quads with \f$ \eta = 0 \f$ (flat, reflex or inverted corner)
};

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief summarises a vector of qualities (all zeros for an empty vector).
 */
inline Quality_summary summarize_quality(const std::vector<double>& eta)
{
  Quality_summary s;
  s.quads = eta.size();
  if(eta.empty()) return s;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  double sum = 0.;
  std::size_t good = 0;
  for(double e : eta)
  {
    s.min = (std::min)(s.min, e);
    s.max = (std::max)(s.max, e);
    sum += e;
    if(e > 0.9) ++good;
    if(e <= 0.) ++s.invalid;
  }
  s.mean = sum / double(eta.size());
  s.fraction_above_0_9 = double(good) / double(eta.size());
  return s;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingQuadMesh
 * \brief computes \f$ \eta \f$ (`quad_quality()`) for every face of a planar quad mesh, in `faces(qm)` order.
 *
 * Only the x and y coordinates are used. A face that is not a quadrilateral gets quality 0.
 *
 * \tparam QuadMesh a model of `FaceListGraph` whose vertex points have `x()` and `y()`
 */
template <class QuadMesh>
std::vector<double> quad_qualities(const QuadMesh& qm)
{
  std::vector<double> eta;
  const auto vpm = get(CGAL::vertex_point, qm);
  for(auto f : faces(qm))
  {
    std::array<std::array<double, 2>, 4> p;
    std::size_t k = 0;
    for(auto v : vertices_around_face(halfedge(f, qm), qm))
    {
      if(k < 4)
      {
        const auto& q = get(vpm, v);
        p[k] = {{CGAL::to_double(q.x()), CGAL::to_double(q.y())}};
      }
      ++k;
    }
    eta.push_back(k == 4 ? quad_quality(p) : 0.);
  }
  return eta;
}

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_QUALITY_H
