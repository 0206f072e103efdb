// Small planar domain builders shared by the test programs (boundary loops for
// CGAL::Cross_field_quad_meshing::triangulate_planar_domain()).
#ifndef CFQM_TEST_DOMAINS_H
#define CFQM_TEST_DOMAINS_H

#include <CGAL/number_type_config.h>

#include <cmath>
#include <vector>

namespace cfqm_test {

// n points on the ellipse of centre (cx, cy) and radii rx, ry; clockwise for holes
template <class Point_2>
std::vector<Point_2> circle(double cx, double cy, double rx, double ry, int n, bool clockwise = false)
{
  std::vector<Point_2> p;
  for(int i = 0; i < n; ++i)
  {
    const double t = (clockwise ? -1. : 1.) * 2. * CGAL_PI * i / n;
    p.push_back(Point_2(cx + rx * std::cos(t), cy + ry * std::sin(t)));
  }
  return p;
}

// the counterclockwise rectangle [x0, x1] x [y0, y1]
template <class Point_2>
std::vector<Point_2> rectangle(double x0, double y0, double x1, double y1)
{
  return { Point_2(x0, y0), Point_2(x1, y0), Point_2(x1, y1), Point_2(x0, y1) };
}

} // namespace cfqm_test

#endif // CFQM_TEST_DOMAINS_H
