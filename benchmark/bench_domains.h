// Domains shared by the benchmark programs (not a library header): the unit disk and the 4-hole plate
// meshed with CGAL Mesh_2 at a size bound h (about faces_per_inv_h2 / h^2 triangles, measured on them).

#ifndef CFQM_BENCH_DOMAINS_H
#define CFQM_BENCH_DOMAINS_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace cfqm_bench {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
static const double pi = 3.14159265358979323846;

inline Mesh triangulate(const std::vector<std::vector<Point_2> >& loops, const std::vector<Point_2>& hole_seeds, double h)
{
  typedef CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>, CGAL::Delaunay_mesh_face_base_2<K> > Tds;
  typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds> CDT;
  typedef CGAL::Delaunay_mesh_size_criteria_2<CDT> Criteria;
  CDT cdt;
  for(const auto& loop : loops) cdt.insert_constraint(loop.begin(), loop.end(), true);
  CGAL::refine_Delaunay_mesh_2(cdt, hole_seeds.begin(), hole_seeds.end(), Criteria(0.125, h), false);
  Mesh m;
  std::map<CDT::Vertex_handle, Mesh::Vertex_index> vmap;
  for(CDT::Face_handle f : cdt.finite_face_handles())
  {
    if(!f->is_in_domain()) continue;
    Mesh::Vertex_index v[3];
    for(int i = 0; i < 3; ++i)
    {
      auto it = vmap.find(f->vertex(i));
      if(it == vmap.end())
        it = vmap.emplace(f->vertex(i), m.add_vertex(Point_3(f->vertex(i)->point().x(), f->vertex(i)->point().y(), 0.))).first;
      v[i] = it->second;
    }
    m.add_face(v[0], v[1], v[2]);
  }
  return m;
}

inline std::vector<Point_2> circle(double cx, double cy, double r, double h, bool cw = false)
{
  std::vector<Point_2> c;
  const int n = (std::max)(12, int(std::ceil(2. * pi * r / h)));
  for(int i = 0; i < n; ++i)
  {
    const double a = (cw ? -1. : 1.) * 2. * pi * i / n;
    c.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return c;
}

inline Mesh disk(double h) { return triangulate({ circle(0, 0, 1, h) }, {}, h); }

inline Mesh plate4holes(double h)
{
  std::vector<std::vector<Point_2> > loops = { { Point_2(0, 0), Point_2(4, 0), Point_2(4, 2), Point_2(0, 2) } };
  std::vector<Point_2> seeds;
  const double holes[4][3] = { { 0.80, 0.70, 0.30 }, { 1.90, 1.25, 0.40 }, { 2.95, 0.60, 0.25 }, { 3.30, 1.40, 0.30 } };
  for(const auto& c : holes)
  {
    loops.push_back(circle(c[0], c[1], c[2], h));
    seeds.emplace_back(c[0], c[1]);
  }
  return triangulate(loops, seeds, h);
}

// the benchmark cases: name and the measured triangles * h^2 of the builder
struct Domain_case { std::string name; double faces_per_inv_h2; };
inline std::vector<Domain_case> domain_cases() { return { { "disk", 15.75 }, { "plate4holes", 33.8 } }; }

// the mesh of a case with about `target` triangles
inline Mesh make_domain(const Domain_case& c, long target)
{
  const double h = std::sqrt(c.faces_per_inv_h2 / double(target));
  return c.name == "disk" ? disk(h) : plate4holes(h);
}

} // namespace cfqm_bench

#endif // CFQM_BENCH_DOMAINS_H
