// Tests of the Ginzburg-Landau cross field (cross_field.h) and of its singularities
// (singularities.h). Plain program with assertions; each check prints one line. The checks that
// need the team's shared data folder (CFQM_SHARED_DIR) skip when it is absent.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>

#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef K::Vector_3 Vector_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
typedef Mesh::Property_map<Mesh::Edge_index, std::complex<double> > Field;
typedef CGAL::Cross_field_quad_meshing::Singularity<Mesh> Singularity;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace CFQMP = CGAL::Cross_field_quad_meshing::parameters;

static const double pi = 3.14159265358979323846;
static const std::string data_dir = "data/bench/";

#define CHECK(cond, what)                                                      \
  do {                                                                         \
    const bool ok_ = (cond);                                                   \
    std::cout << (ok_ ? "  ok    " : "  FAIL  ") << what << std::endl;         \
    assert(ok_);                                                               \
    if(!ok_) std::exit(EXIT_FAILURE);                                          \
  } while(false)

// ---------------------------------------------------------------------------------------------
// meshes

Mesh read_mesh(const std::string& file)
{
  Mesh m;
  if(!CGAL::IO::read_polygon_mesh(file, m))
  {
    std::cerr << "cannot read " << file << std::endl;
    std::exit(EXIT_FAILURE);
  }
  return m;
}

// Mesh_2 triangulation of a polygon with holes (each loop closed implicitly), max edge length h.
Mesh triangulate(const std::vector<std::vector<Point_2> >& loops, const std::vector<Point_2>& hole_seeds, double h)
{
  typedef CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>, CGAL::Delaunay_mesh_face_base_2<K> > Tds;
  typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds> CDT;
  typedef CGAL::Delaunay_mesh_size_criteria_2<CDT> Criteria;
  CDT cdt;
  for(const auto& loop : loops)
    cdt.insert_constraint(loop.begin(), loop.end(), true);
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
      {
        const Point_2& p = f->vertex(i)->point();
        it = vmap.emplace(f->vertex(i), m.add_vertex(Point_3(p.x(), p.y(), 0.))).first;
      }
      v[i] = it->second;
    }
    m.add_face(v[0], v[1], v[2]);
  }
  return m;
}

// ellipse with semi-axes 1 and b (b = 1: the unit disk)
Mesh ellipse_mesh(double h, double b = 1.)
{
  std::vector<Point_2> c;
  const int n = int(std::ceil(2. * pi / h));
  for(int i = 0; i < n; ++i) c.emplace_back(std::cos(2. * pi * i / n), b * std::sin(2. * pi * i / n));
  return triangulate({ c }, {}, h);
}

// a uniform grid of the unit square, triangulated
Mesh grid_square(int n)
{
  Mesh m;
  CGAL::make_grid(n, n, m, [n](int i, int j) { return Point_3(double(i) / n, double(j) / n, 0.); }, true);
  return m;
}

// ---------------------------------------------------------------------------------------------
// running the field

struct Run
{
  CFQM::Cross_field_result result;
  std::vector<Singularity> singularities;
  CFQM::Poincare_hopf_check ph;
};

template <class NP>
Run run(const Mesh& m, Field field, const NP& np, const std::string& name, bool require_convergence = true)
{
  Run r;
  r.result = CFQM::compute_cross_field(m, field, np);
  r.singularities = CFQM::detect_singularities(m, field, np);
  r.ph = CFQM::check_poincare_hopf(r.singularities, m, field, np);
  int plus = 0, minus = 0, other = 0;
  for(const Singularity& s : r.singularities)
    (s.index_quarters == 1 ? plus : s.index_quarters == -1 ? minus : other)++;
  std::cout << name << ": " << num_faces(m) << " faces, eps " << r.result.coherence_length << ", "
            << r.result.newton_iterations << " Newton steps, residual " << r.result.residual
            << ", E " << r.result.energy << " | singularities +1/4: " << plus << ", -1/4: " << minus
            << ", other: " << other << " | sum " << r.ph.sum_of_indices << " (expected " << r.ph.expected << ")" << std::endl;
  // energy monotonically non-increasing
  bool monotone = true;
  for(std::size_t i = 1; i < r.result.energy_history.size(); ++i)
    if(r.result.energy_history[i] > r.result.energy_history[i - 1]) monotone = false;
  CHECK(monotone, name << ": energy non-increasing over " << r.result.energy_history.size() << " values");
  if(require_convergence)
    CHECK(r.result.converged && r.result.residual <= 1e-8, name << ": converged, residual " << r.result.residual << " <= 1e-8");
  CHECK(r.ph.holds, name << ": Poincare-Hopf " << r.ph.sum_of_indices << " == " << r.ph.expected);
  return r;
}

// the defaults, as users get them: the tests ask for convergence (the sphere's vortices travel for ~70 steps, the
// torus's ~65, within the default max_newton_iterations of 200)
Run run(const Mesh& m, Field field, const std::string& name)
{
  return run(m, field, CFQMP::default_values(), name);
}

Field new_field(Mesh& m)
{
  return m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
}

int count_index(const Run& r, int q)
{
  int c = 0;
  for(const Singularity& s : r.singularities) if(s.index_quarters == q) ++c;
  return c;
}

// angle of the first branch at the centroid of f, in the global (x, y) frame of a planar mesh
double global_angle_at_centroid(const Mesh& m, Field field, Mesh::Face_index f)
{
  const auto fr = CFQM::face_frame(m, f);
  const double theta = CFQM::cross_angle_in_face(m, field, f, { 1. / 3., 1. / 3., 1. / 3. });
  const double frame_angle = std::atan2(fr.x_axis.y(), fr.x_axis.x());
  // a mesh with normals along -z measures angles clockwise
  return (fr.normal.z() > 0 ? 1. : -1.) * theta + frame_angle;
}

// |exp(4 i a) - exp(4 i b)|: distance of two crosses
double cross_distance(double a, double b) { return std::abs(std::polar(1., 4. * a) - std::polar(1., 4. * b)); }

// ---------------------------------------------------------------------------------------------

void test_invalid_input()
{
  std::cout << "== invalid input" << std::endl;
  Mesh empty;
  Field f = new_field(empty);
  bool thrown = false;
  try { CFQM::compute_cross_field(empty, f); } catch(const CFQM::Invalid_input&) { thrown = true; }
  CHECK(thrown, "empty mesh throws Invalid_input");

  Mesh quads;
  CGAL::make_grid(3, 3, quads, [](int i, int j) { return Point_3(i, j, 0); }, false);
  Field fq = new_field(quads);
  thrown = false;
  try { CFQM::compute_cross_field(quads, fq); } catch(const CFQM::Invalid_input&) { thrown = true; }
  CHECK(thrown, "quad mesh throws Invalid_input");

  // energy_history(std::ref(v)) receives the same history as the result
  {
    Mesh sqh = read_mesh(data_dir + "planar/square_hole/small.off");
    Field fh = new_field(sqh);
    std::vector<double> hist;
    const CFQM::Cross_field_result r = CFQM::compute_cross_field(sqh, fh, CFQMP::energy_history(std::ref(hist)));
    // the history is that of the final solve; newton_iterations also counts the continuation stages
    CHECK(hist == r.energy_history && hist.size() >= 2 && hist.size() <= std::size_t(r.newton_iterations) + 1,
          "energy_history(std::ref(v)) receives " << hist.size() << " energies");
  }

  Mesh sq = grid_square(4);
  Field fs = new_field(sq);
  for(double eps : { 0., -1., std::numeric_limits<double>::quiet_NaN() })
  {
    thrown = false;
    try { CFQM::compute_cross_field(sq, fs, CFQMP::coherence_length(eps)); } catch(const CFQM::Invalid_input&) { thrown = true; }
    CHECK(thrown, "coherence_length " << eps << " throws Invalid_input");
  }
}

void check_axis_aligned(const Mesh& m, Field field, const std::string& name)
{
  double worst = 0.;
  for(auto f : faces(m))
    worst = (std::max)(worst, cross_distance(global_angle_at_centroid(m, field, f), 0.));
  CHECK(worst < 4e-6, name << ": all crosses axis-aligned (max |e^{4i theta} - 1| = " << worst << ")");
}

void test_square()
{
  std::cout << "== unit square" << std::endl;
  {
    Mesh m = grid_square(16);
    Field field = new_field(m);
    Run r = run(m, field, "square (grid)");
    CHECK(r.singularities.empty(), "square (grid): no singularity");
    check_axis_aligned(m, field, "square (grid)");
  }
  {
    Mesh m = triangulate({ { Point_2(0, 0), Point_2(1, 0), Point_2(1, 1), Point_2(0, 1) } }, {}, 0.06);
    Field field = new_field(m);
    Run r = run(m, field, "square (Delaunay)");
    CHECK(r.singularities.empty(), "square (Delaunay): no singularity");
    check_axis_aligned(m, field, "square (Delaunay)");
  }
  {
    Mesh m = read_mesh(data_dir + "planar/square/small.off");
    Field field = new_field(m);
    Run r = run(m, field, "square (bench)");
    CHECK(r.singularities.empty(), "square (bench): no singularity");
    check_axis_aligned(m, field, "square (bench)");
  }
}

// the four disk singularities: same radius, 90 degrees apart
void check_disk_vortices(const Run& r, const std::string& name, double r_lo, double r_hi)
{
  CHECK(r.singularities.size() == 4 && count_index(r, 1) == 4, name << ": exactly 4 singularities of +1/4");
  std::vector<double> rad, ang;
  for(const Singularity& s : r.singularities)
  {
    rad.push_back(std::hypot(s.position.x(), s.position.y()));
    ang.push_back(std::atan2(s.position.y(), s.position.x()));
  }
  const double rmin = *std::min_element(rad.begin(), rad.end()), rmax = *std::max_element(rad.begin(), rad.end());
  const double rmean = (rad[0] + rad[1] + rad[2] + rad[3]) / 4.;
  std::cout << "  " << name << ": radii";
  for(double x : rad) std::cout << " " << x;
  std::cout << ", angles (deg)";
  std::sort(ang.begin(), ang.end());
  for(double a : ang) std::cout << " " << a * 180. / pi;
  std::cout << std::endl;
  CHECK((rmax - rmin) / rmean < 0.02, name << ": radii equal within 2% (spread " << 100. * (rmax - rmin) / rmean << "%)");
  CHECK(rmean > r_lo && rmean < r_hi, name << ": mean radius " << rmean << " in (" << r_lo << ", " << r_hi << ")");
  double worst = 0.;
  for(int i = 0; i < 4; ++i)
  {
    double d = ang[(i + 1) % 4] - ang[i];
    if(i == 3) d += 2. * pi;
    worst = (std::max)(worst, std::abs(d - pi / 2.));
  }
  CHECK(worst < 3. * pi / 180., name << ": 90 degrees apart within 3 (worst " << worst * 180. / pi << ")");
}

void test_disk()
{
  std::cout << "== disk" << std::endl;
  Mesh m = read_mesh(data_dir + "planar/disk/small.off");
  Field field = new_field(m);

  // the Dirichlet start is ~ z^4: a single zero of order 4 at the centre
  {
    const CFQM::Cross_field_result r0 = CFQM::compute_cross_field(m, field, CFQMP::max_newton_iterations(0));
    CHECK(r0.newton_iterations == 0, "disk start: no Newton step");
    const auto s0 = CFQM::detect_singularities(m, field);
    int q = 0;
    double far = 0.;
    for(const Singularity& s : s0)
    {
      q += s.index_quarters;
      far = (std::max)(far, std::hypot(s.position.x(), s.position.y()));
    }
    std::cout << "  disk start: " << s0.size() << " singular tile(s), first index " << (s0.empty() ? 0 : s0[0].index_quarters)
              << "/4, farthest " << far << " from the centre" << std::endl;
    CHECK(q == 4 && far < 0.1, "disk start (z^4): index sum 4 quarters within 0.1 of the centre");
  }

  // reference (cross-field-facts.md): 0.837-0.843 on this mesh; the discrete minimiser depends
  // on the pinning by the mesh at the scale of h = 0.046, allow 2% around that band
  Run r = run(m, field, "disk (strong)");
  check_disk_vortices(r, "disk (strong)", 0.837 * 0.98, 0.843 * 1.02);
}

void test_planar_bench()
{
  std::cout << "== planar bench domains" << std::endl;
  for(const std::string name : { "ellipse_e071", "ellipse_e095" })
  {
    Mesh m = read_mesh(data_dir + "planar/" + name + "/small.off");
    // default parameters: with continuation stages only up to a twentieth of the domain's size and
    // 50 steps, e071's singularities were still travelling along its major axis (residual 7e-4)
    Run r = run(m, new_field(m), CFQMP::default_values(), name + " (default parameters)");
    CHECK(r.ph.sum_of_indices == 1. && count_index(r, 1) == 4 && r.singularities.size() == 4,
          name << ": four singularities of +1/4, indices sum to 1");
  }
  {
    Mesh m = read_mesh(data_dir + "planar/lshape/small.off");
    Run r = run(m, new_field(m), "lshape");
    CHECK(r.ph.expected == 0. && r.singularities.empty(), "lshape: expected sum 0, no singularity");
  }
  {
    Mesh m = read_mesh(data_dir + "planar/square_hole/small.off");
    Run r = run(m, new_field(m), "square_hole");
    CHECK(r.singularities.size() == 4 && count_index(r, -1) == 4, "square_hole: 4 of -1/4");
  }
  {
    Mesh m = read_mesh(data_dir + "planar/plate4holes/small.off");
    Run r = run(m, new_field(m), "plate4holes");
    CHECK(CFQM::index_budget(m).euler_characteristic == -3, "plate4holes: chi = -3");
    CHECK(r.singularities.size() == 16 && count_index(r, -1) == 16, "plate4holes: 16 of -1/4");
  }
  {
    Mesh m = read_mesh(data_dir + "planar/plate7holes/small.off");
    Run r = run(m, new_field(m), "plate7holes");
    CHECK(CFQM::index_budget(m).euler_characteristic == -6, "plate7holes: chi = -6");
    int on_border = 0;
    for(const Singularity& s : r.singularities) on_border += s.on_boundary ? 1 : 0;
    std::cout << "  plate7holes: " << on_border << " singularities measured on border vertex stars" << std::endl;
    CHECK(r.singularities.size() == 28 && count_index(r, -1) == 28, "plate7holes: 28 of -1/4");
  }
}

void test_surfaces()
{
  std::cout << "== surfaces" << std::endl;
  {
    Mesh m = read_mesh(data_dir + "surfaces/sphere/small.off");
    Run r = run(m, new_field(m), "sphere");
    CHECK(r.singularities.size() == 8 && count_index(r, 1) == 8, "sphere: 8 of +1/4");
  }
  {
    Mesh m = read_mesh(data_dir + "surfaces/torus/small.off");
    Run r = run(m, new_field(m), "torus");
    CHECK(r.ph.sum_of_indices == 0., "torus: indices sum to 0");
  }
  {
    Mesh m = read_mesh(data_dir + "surfaces/cylinder/small.off");
    Run r = run(m, new_field(m), "cylinder");
    CHECK(r.ph.expected == 0., "cylinder: expected sum 0");
  }
  {
    Mesh m = read_mesh(data_dir + "surfaces/hemisphere/small.off");
    Run r = run(m, new_field(m), "hemisphere");
    CHECK(r.singularities.size() == 4 && count_index(r, 1) == 4, "hemisphere: 4 of +1/4");
  }
}

// rigid motion + scaling of plate4holes: singularities follow, theta shifts by the rotation
void test_similarity()
{
  std::cout << "== similarity invariance" << std::endl;
  Mesh m = read_mesh(data_dir + "planar/plate4holes/small.off");
  Field f0 = new_field(m);
  Run r0 = run(m, f0, "plate4holes (original)");

  const double alpha = 0.3, scale = 2.5, tx = 3., ty = -1.;
  auto map_point = [&](const Point_3& p) {
    return Point_3(scale * (std::cos(alpha) * p.x() - std::sin(alpha) * p.y()) + tx,
                   scale * (std::sin(alpha) * p.x() + std::cos(alpha) * p.y()) + ty, 0.);
  };
  Mesh t = m;
  for(auto v : vertices(t)) t.point(v) = map_point(m.point(v));
  Field f1 = t.property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
  Run r1 = run(t, f1, CFQMP::coherence_length(scale * r0.result.coherence_length).max_newton_iterations(200), "plate4holes (moved)");

  CHECK(r0.singularities.size() == r1.singularities.size(), "moved: same number of singularities");
  double worst = 0.;
  for(const Singularity& s : r0.singularities)
  {
    const Point_3 q = map_point(s.position);
    double best = std::numeric_limits<double>::infinity();
    for(const Singularity& u : r1.singularities)
      if(u.index_quarters == s.index_quarters) best = (std::min)(best, std::sqrt(CGAL::squared_distance(q, u.position)));
    worst = (std::max)(worst, best);
  }
  const double size = scale * 4.; // plate4holes is a few units wide
  CHECK(worst / size < 1e-6, "moved: singularities map within 1e-6 relative (" << worst / size << ")");
  double worst_theta = 0., worst_u = 0.;
  for(auto f : faces(m))
    worst_theta = (std::max)(worst_theta, cross_distance(global_angle_at_centroid(t, f1, f), global_angle_at_centroid(m, f0, f) + alpha));
  for(auto e : edges(m))
    worst_u = (std::max)(worst_u, std::abs(f1[e] - f0[e]));
  CHECK(worst_theta < 1e-6, "moved: theta shifted by the rotation angle mod pi/2 (" << worst_theta << ")");
  CHECK(worst_u < 1e-6, "moved: u_e invariant in the edge frames (" << worst_u << ")");
}

double largest_displacement(const Run& a, const Run& b)
{
  double worst = 0.;
  for(const Singularity& s : a.singularities)
  {
    double best = std::numeric_limits<double>::infinity();
    for(const Singularity& u : b.singularities)
      if(u.index_quarters == s.index_quarters) best = (std::min)(best, std::sqrt(CGAL::squared_distance(s.position, u.position)));
    worst = (std::max)(worst, best);
  }
  return worst;
}

void test_refinement()
{
  // On the disk the four vortices may turn freely (rotational symmetry): compare their radii.
  // On the ellipse e = 0.71 their positions are determined: compare the positions.
  std::cout << "== refinement h -> h/2 (Mesh_2 disk and ellipse e = 0.71)" << std::endl;
  const double h = 0.1;
  {
    Mesh m1 = ellipse_mesh(h), m2 = ellipse_mesh(h / 2.);
    Run r1 = run(m1, new_field(m1), "disk h=0.1");
    Run r2 = run(m2, new_field(m2), "disk h=0.05");
    check_disk_vortices(r1, "disk h=0.1", 0.78, 0.9);
    check_disk_vortices(r2, "disk h=0.05", 0.78, 0.9);
    double r1m = 0., r2m = 0.;
    for(const Singularity& s : r1.singularities) r1m += std::hypot(s.position.x(), s.position.y()) / 4.;
    for(const Singularity& s : r2.singularities) r2m += std::hypot(s.position.x(), s.position.y()) / 4.;
    CHECK(std::abs(r1m - r2m) < 2. * h, "disk refined: mean radius " << r1m << " -> " << r2m << ", moved less than 2h");
  }
  {
    const double b = std::sqrt(1. - 0.71 * 0.71);
    Mesh m1 = ellipse_mesh(h, b), m2 = ellipse_mesh(h / 2., b);
    Run r1 = run(m1, new_field(m1), "ellipse h=0.1");
    Run r2 = run(m2, new_field(m2), "ellipse h=0.05");
    const double moved = (std::max)(largest_displacement(r1, r2), largest_displacement(r2, r1));
    for(const Run* r : { &r1, &r2 })
    {
      std::cout << "  ellipse:";
      for(const Singularity& s : r->singularities) std::cout << " (" << s.position.x() << ", " << s.position.y() << ")";
      std::cout << std::endl;
    }
    CHECK(r1.singularities.size() == 4 && r2.singularities.size() == 4 && moved < 2. * h,
          "ellipse refined: 4 and 4 singularities, moved by " << moved << " < 2h = " << 2. * h);
  }
}

void test_weak_vs_strong()
{
  std::cout << "== weak vs strong boundary alignment (square_hole)" << std::endl;
  Mesh m = read_mesh(data_dir + "planar/square_hole/small.off");
  Field fs = new_field(m);
  Run rs = run(m, fs, CFQMP::boundary_condition(CFQM::Boundary_condition::STRONG).max_newton_iterations(200), "square_hole strong");
  Mesh mw = m;
  Field fw = mw.property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
  Run rw = run(mw, fw, CFQMP::boundary_condition(CFQM::Boundary_condition::WEAK).max_newton_iterations(200), "square_hole weak");
  double dev_s = 0., dev_w = 0., mean_w = 0.;
  int nb = 0;
  for(auto e : edges(m))
    if(is_border(e, m))
    {
      dev_s = (std::max)(dev_s, std::abs(fs[e] - 1.));
      dev_w = (std::max)(dev_w, std::abs(fw[e] - 1.));
      mean_w += std::abs(fw[e] - 1.);
      ++nb;
    }
  mean_w /= nb;
  CHECK(dev_s < 1e-12, "strong: border u_e = 1 (max |u - 1| = " << dev_s << ")");
  // the weak field deviates most at the corners of the hole, where alignment costs Dirichlet energy
  CHECK(dev_w > 1e-4 && mean_w < 0.2, "weak: border u_e not exactly 1 (max |u - 1| = " << dev_w << ", mean " << mean_w << ")");
  const double moved = largest_displacement(rs, rw);
  std::cout << "  weak vs strong: " << rs.singularities.size() << " vs " << rw.singularities.size()
            << " singularities, largest displacement " << moved << std::endl;
  CHECK(moved > 1e-6, "weak and strong singularity positions differ");
}

// A weak alignment with a small penalty lets the field turn along the border: on the disk with
// beta = 5 (about a quarter of 1/eps) the minimiser is almost constant, has no singularity, and
// turns by -2 pi relative to the tangent (w = -4 quarters): Poincare-Hopf must count that turning
// (sum of indices = chi + w/4 = 0), not assume the alignment (which would expect 1).
void test_weak_small_penalty()
{
  std::cout << "== weak alignment with a small penalty (disk)" << std::endl;
  Mesh m = read_mesh(data_dir + "planar/disk/small.off");
  Field fs = new_field(m);
  Run rs = run(m, fs, "disk strong");
  CHECK(rs.ph.boundary_turning_quarters == 0 && CFQM::boundary_turning_quarters(m, fs) == 0,
        "strong: no turning along the border (" << rs.ph.boundary_turning_quarters << ")");
  for(double beta : { 5., 20. })
  {
    Mesh mw = m;
    Field fw = mw.property_map<Mesh::Edge_index, std::complex<double> >("e:cross_field").first;
    std::ostringstream name;
    name << "disk weak beta " << beta;
    Run rw = run(mw, fw, CFQMP::boundary_condition(CFQM::Boundary_condition::WEAK).boundary_penalty(beta).max_newton_iterations(200),
                 name.str()); // (run() checks Poincare-Hopf)
    std::cout << "  " << name.str() << ": " << rw.singularities.size() << " singularities, border turning "
              << rw.ph.boundary_turning_quarters << " quarters" << std::endl;
    // the index sum and the turning trade against each other: sum = chi + w/4 with chi = 1
    CHECK(4 * rw.ph.sum_of_indices == 4 + rw.ph.boundary_turning_quarters,
          name.str() << ": 4 x sum of indices " << 4 * rw.ph.sum_of_indices << " == 4 + w = " << 4 + rw.ph.boundary_turning_quarters);
    if(beta == 5.)
      CHECK(rw.singularities.empty() && rw.ph.boundary_turning_quarters == -4,
            name.str() << ": no singularity and a full turn relative to the border (w = " << rw.ph.boundary_turning_quarters << ")");
  }
}

// every surface of the public data set that CGAL reads as a single-component manifold
void test_shared_surfaces()
{
#ifdef CFQM_SHARED_DIR
  const std::filesystem::path dir = std::filesystem::path(CFQM_SHARED_DIR) / "data/public/surfaces";
  if(!std::filesystem::exists(dir))
  {
    std::cout << "== shared surfaces: skipped (" << dir << " absent)" << std::endl;
    return;
  }
  std::cout << "== shared surfaces (" << dir << ")" << std::endl;
  std::vector<std::filesystem::path> files;
  for(const auto& e : std::filesystem::recursive_directory_iterator(dir))
  {
    const std::string ext = e.path().extension().string();
    if(e.is_regular_file() && (ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for(const auto& p : files)
  {
    Mesh m;
    if(!CGAL::IO::read_polygon_mesh(p.string(), m) || m.is_empty() || !CGAL::is_triangle_mesh(m))
    {
      std::cout << "  skip  " << p.filename() << " (not read as a triangle mesh)" << std::endl;
      continue;
    }
    auto fcc = get(CGAL::dynamic_face_property_t<std::size_t>(), m);
    if(CGAL::Polygon_mesh_processing::connected_components(m, fcc) != 1)
    {
      std::cout << "  skip  " << p.filename() << " (several components)" << std::endl;
      continue;
    }
    // Poincare-Hopf holds for any field by construction of the tiling: a few Newton steps suffice
    run(m, new_field(m), CFQMP::max_newton_iterations(15), p.filename().string(), false);
  }
#else
  std::cout << "== shared surfaces: skipped (no CFQM_SHARED_DIR)" << std::endl;
#endif
}

// The energy change E(y) - E(x) that the Newton line search uses near the rounding floor of E is
// computed term by term from y - x (Ginzburg_landau_solver::energy_change()); where the plain
// difference is still accurate (a perturbation of 1e-3) both must agree. The planar solver keeps
// only the free block of A and the constant coupling A_fc x_c; the latter once leaked into the
// change (it made the term-by-term test reject every step near the tolerance).
void test_energy_change()
{
  std::cout << "== energy change of the Newton line search" << std::endl;
  const Mesh m = read_mesh(data_dir + "planar/disk/small.off");
  const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
  for(const bool strong : { true, false })
  {
    std::vector<char> fixed(d.n_edges, 0);
    std::vector<double> penalty(d.n_edges, 0.);
    std::vector<std::complex<double> > target(d.n_edges, 0.);
    for(std::size_t e = 0; e < d.n_edges; ++e)
      if(d.edge_on_border[e])
      {
        target[e] = std::polar(1., 4. * d.edge_gauge_angle[e]);
        if(strong) fixed[e] = 1;
        else penalty[e] = 10. * d.edge_length[e];
      }
    CFQM::internal::Sp_matrix A = CFQM::internal::cr_laplacian(d);
    CFQM::internal::Ginzburg_landau_solver solver(A, d.edge_mass, fixed, penalty, target, d.mean_edge_length, true);
    const Eigen::VectorXd x = solver.initial_guess(false);
    Eigen::VectorXd y = x;
    for(std::size_t e = 0; e < d.n_edges; ++e)
      if(!fixed[e])
      {
        y[2 * e] += 1e-3 * std::sin(1. + double(e));
        y[2 * e + 1] += 1e-3 * std::cos(2. + 3. * double(e));
      }
    const double plain = solver.energy(y) - solver.energy(x);
    const double by_terms = solver.energy_change(x, y);
    std::cout << "  " << (strong ? "strong" : "weak") << ": E(y) - E(x) = " << plain << ", term by term " << by_terms << std::endl;
    CHECK(std::abs(by_terms - plain) <= 1e-6 * std::abs(plain),
          std::string(strong ? "strong" : "weak") + " alignment: the term-by-term energy change equals E(y) - E(x) to 1e-6");
  }
}
// The general (surface) Newton path on the bench torus, as compute_cross_field() runs it (eps = mean edge length,
// no continuation stage on this mesh, 20 diffusion steps): the energy never increases, the solve converges, the
// steps by conjugate gradients count their iterations, and the Levenberg-Marquardt shift (driven by the ratio of
// actual to predicted decrease) with the two-step subspace takes fewer steps and factorisations than the shift rule
// it replaced: 80 steps and 37 factorisations (the shift went down by 10 after every full step and back up after the
// damped step that followed); now about 66 and 18 (the bounds leave room for another backend's rounding).
void test_surface_newton()
{
  std::cout << "== surface Newton (general path)" << std::endl;
  const Mesh m = read_mesh(data_dir + "surfaces/torus/small.off");
  const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
  const std::vector<char> fixed(d.n_edges, 0);
  const std::vector<double> penalty(d.n_edges, 0.);
  const std::vector<std::complex<double> > target(d.n_edges, 0.);
  CFQM::internal::Sp_matrix A = CFQM::internal::real_connection_laplacian(d);
  const double eps = d.mean_edge_length;
  CFQM::internal::Ginzburg_landau_solver solver(A, d.edge_mass, fixed, penalty, target, eps, false);
  Eigen::VectorXd x = solver.initial_guess(false);
  solver.mbo_smoothing(x, 20, 10. * eps * eps);
  const CFQM::internal::Gl_report rep = solver.newton(x, 200, 1e-8, false);
  std::cout << "  " << rep.iterations << " Newton steps, " << rep.factorizations << " factorisations, " << rep.inexact_steps
            << " steps by CG (" << rep.cg_iterations << " CG iterations), E " << rep.energy << ", residual " << rep.residual
            << std::endl;
  bool monotone = true;
  for(std::size_t i = 1; i < rep.history.size(); ++i)
    if(rep.history[i] > rep.history[i - 1]) monotone = false;
  CHECK(monotone && rep.history.size() == std::size_t(rep.iterations) + 1, "torus: the energy never increases");
  CHECK(rep.converged && rep.residual <= 1e-8, "torus: converged to 1e-8");
  CHECK(std::abs(rep.energy - solver.energy(x)) <= 1e-12 * rep.energy, "torus: the reported energy is E(x)");
  CHECK(rep.inexact_steps > 0 && rep.cg_iterations >= rep.inexact_steps, "torus: the CG steps count their iterations");
  CHECK(rep.iterations <= 75 && rep.factorizations <= 30,
        "torus: at most 75 Newton steps and 30 factorisations (the old shift rule: 80 and 37)");
}

// The coarse correction of the planar preconditioner (the singularities' translation modes, see
// Ginzburg_landau_solver::build_coarse_space()) changes the inexact Newton steps, not the minimiser: on the e071
// ellipse (where the final solve's last steps crawl: its four singularities drift along the major axis), the solve as
// compute_cross_field() runs it (one continuation stage at 2 eps, without it, then eps) with and without it ends at the same
// energy (1e-10 relative) and the same field (1e-5), both converged, and the final solve takes fewer CG iterations with
// it (106 against 210 when it was introduced).
void test_coarse_correction()
{
  std::cout << "== coarse correction of the planar preconditioner" << std::endl;
  const Mesh m = read_mesh(data_dir + "planar/ellipse_e071/small.off");
  const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
  const std::vector<double> mid = CFQM::internal::planar_edge_midpoints(m, m.points(), d);
  std::vector<char> fixed(d.n_edges, 0);
  const std::vector<double> penalty(d.n_edges, 0.);
  std::vector<std::complex<double> > target(d.n_edges, 0.);
  for(std::size_t e = 0; e < d.n_edges; ++e)
    if(d.edge_on_border[e]) { fixed[e] = 1; target[e] = std::polar(1., 4. * d.edge_gauge_angle[e]); }
  const double eps = d.mean_edge_length;
  Eigen::VectorXd x[2];
  CFQM::internal::Gl_report rep[2];
  for(int with = 0; with < 2; ++with)
  {
    CFQM::internal::Sp_matrix A = CFQM::internal::cr_laplacian(d);
    CFQM::internal::Ginzburg_landau_solver solver(A, d.edge_mass, fixed, penalty, target, eps, true);
    solver.set_planar_geometry(d.face_edges, mid);
    CFQM::internal::Gl_planar_options o = solver.planar_options();
    o.coarse_correction = false; // the stages never use it
    solver.set_planar_options(o);
    x[with] = solver.initial_guess(false);
    solver.set_epsilon(2. * eps);
    solver.mbo_smoothing(x[with], 20, 40. * eps * eps);
    solver.newton(x[with], 6, 1e-4, false);
    solver.set_epsilon(eps);
    o.coarse_correction = with == 1;
    solver.set_planar_options(o);
    rep[with] = solver.newton(x[with], 194, 1e-8, false);
    std::cout << "  " << (with ? "with" : "without") << " the coarse correction: " << rep[with].iterations << " Newton steps, "
              << rep[with].cg_iterations << " CG iterations, E = " << rep[with].energy << std::endl;
  }
  double diff = 0.;
  for(Eigen::Index i = 0; i < x[0].size(); ++i) diff = (std::max)(diff, std::abs(x[0][i] - x[1][i]));
  std::cout << "  max |w - w'| = " << diff << std::endl;
  CHECK(rep[0].converged && rep[1].converged, "e071: both solves converge");
  CHECK(std::abs(rep[0].energy - rep[1].energy) <= 1e-10 * rep[0].energy, "e071: the same energy to 1e-10");
  CHECK(diff <= 1e-5, "e071: the same field to 1e-5 (6e-7 when it was introduced)");
  CHECK(rep[1].cg_iterations < rep[0].cg_iterations, "e071: fewer CG iterations in the final solve with the coarse correction");
}

// Continuation stages on coarser meshes (internal::Planar_continuation_options; compute_cross_field() uses them
// from 50k faces on): forced on shipped small meshes (min_faces 0, min_coarsening 0.9), the field is the same
// minimiser as with every stage on the input mesh: both converge, the same singularities (count, indices, positions
// within the mean edge length), the same energy (1e-6 relative). The verbose log shows that a coarse stage ran. The
// pieces: a stage's coarse mesh covers the domain (the input's Euler characteristic and number of border loops, area
// within 2 %), and the transfer (CR interpolation at the destination's edge midpoints) reproduces a linear field
// exactly, both ways, on the L-shape (straight borders: the resampled border is the input's).
void test_coarse_continuation()
{
  std::cout << "== continuation stages on coarser meshes" << std::endl;
  for(const std::string name : { "disk", "plate4holes", "ellipse_e071" })
  {
    Mesh m = read_mesh(data_dir + "planar/" + name + "/small.off");
    Field f[2] = { m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:fine").first,
                   m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:coarse").first };
    CFQM::internal::Planar_continuation_options o[2];
    o[0].min_faces = std::numeric_limits<std::size_t>::max();
    o[1].min_faces = 0;
    // the small meshes have one stage (2 eps): on a Mesh_2 remesh of about the input's size (mean edge eps)
    o[1].min_coarsening = 0.9;
    CFQM::Cross_field_result r[2];
    std::vector<Singularity> s[2];
    std::ostringstream log;
    for(int k = 0; k < 2; ++k)
    {
      std::streambuf* old = std::cerr.rdbuf(log.rdbuf());
      r[k] = CFQM::internal::compute_cross_field_impl(m, f[k], CFQMP::verbose(k == 1), o[k]);
      std::cerr.rdbuf(old);
      s[k] = CFQM::detect_singularities(m, f[k]);
    }
    const double h = CFQM::internal::build_cr_mesh_data(m, m.points()).mean_edge_length;
    double worst = 0.;
    for(const Singularity& a : s[0])
    {
      double best = std::numeric_limits<double>::infinity();
      for(const Singularity& b : s[1])
        if(a.index_quarters == b.index_quarters)
          best = (std::min)(best, std::sqrt(CGAL::squared_distance(a.position, b.position)));
      worst = (std::max)(worst, best);
    }
    std::cout << "  " << name << ": fine-only " << r[0].newton_iterations << " Newton steps, E " << r[0].energy
              << "; coarse stages " << r[1].newton_iterations << ", E " << r[1].energy << "; " << s[0].size() << " / "
              << s[1].size() << " singularities, farthest " << worst / h << " h" << std::endl;
    CHECK(log.str().find("(coarse mesh)") != std::string::npos, name << ": a stage ran on a coarse mesh");
    CHECK(r[0].converged && r[1].converged, name << ": both converge");
    CHECK(s[0].size() == s[1].size() && worst <= h, name << ": the same singularities within h");
    CHECK(std::abs(r[0].energy - r[1].energy) <= 1e-6 * r[0].energy, name << ": the same energy to 1e-6");
  }
  {
    const Mesh m = read_mesh(data_dir + "planar/plate4holes/small.off");
    const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
    CFQM::internal::Planar_stage_mesh sm;
    CHECK(sm.build(CFQM::internal::planar_border_loops(m, m.points(), d), 3. * d.mean_edge_length, 10., true, 1.),
          "plate4holes: a stage mesh at 3 h");
    const long chi = long(num_vertices(sm.mesh)) - long(num_edges(sm.mesh)) + long(num_faces(sm.mesh));
    const std::size_t nloops = CFQM::internal::planar_border_loops(sm.mesh, sm.mesh.points(), sm.d).size();
    std::cout << "  plate4holes stage mesh at 3 h: " << num_faces(sm.mesh) << " faces (input " << num_faces(m)
              << "), chi " << chi << ", " << nloops << " border loops, area " << sm.d.total_area << " (input "
              << d.total_area << ")" << std::endl;
    CHECK(chi == -3 && nloops == 5, "plate4holes stage mesh: chi -3, 5 border loops");
    CHECK(std::abs(sm.d.total_area - d.total_area) <= 0.02 * d.total_area, "plate4holes stage mesh: area within 2 %");
    CHECK(num_faces(sm.mesh) * 4 < num_faces(m), "plate4holes stage mesh: coarser");
  }
  {
    const Mesh m = read_mesh(data_dir + "planar/lshape/small.off");
    const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
    const std::vector<double> mid = CFQM::internal::planar_edge_midpoints(m, m.points(), d);
    std::vector<Mesh::Face_index> fv(faces(m).begin(), faces(m).end());
    const auto fine_xy = CFQM::internal::planar_face_coordinates(m, m.points(), d, fv);
    CFQM::internal::Planar_stage_mesh sm;
    CHECK(sm.build(CFQM::internal::planar_border_loops(m, m.points(), d), 2.5 * d.mean_edge_length, 10., true, 1.),
          "lshape: a stage mesh at 2.5 h");
    auto linear = [](double x, double y, int c) { return c == 0 ? 0.3 + 1.7 * x - 0.9 * y : -0.2 + 0.4 * x + 1.1 * y; };
    // fine -> coarse and coarse -> fine, no fixed edge in the destination
    Eigen::VectorXd xf(2 * d.n_edges), xc(2 * sm.d.n_edges), y;
    for(std::size_t e = 0; e < d.n_edges; ++e)
      for(int c = 0; c < 2; ++c) xf[2 * e + c] = linear(mid[2 * e], mid[2 * e + 1], c);
    for(std::size_t e = 0; e < sm.d.n_edges; ++e)
      for(int c = 0; c < 2; ++c) xc[2 * e + c] = linear(sm.midpoints[2 * e], sm.midpoints[2 * e + 1], c);
    double err[2] = { 0., 0. };
    CFQM::internal::transfer_planar_field(fine_xy, d.face_edges, xf, sm.midpoints, std::vector<char>(sm.d.n_edges, 0),
                                          sm.target, y);
    for(Eigen::Index i = 0; i < y.size(); ++i) err[0] = (std::max)(err[0], std::abs(y[i] - xc[i]));
    CFQM::internal::transfer_planar_field(sm.face_xy, sm.d.face_edges, xc, mid, std::vector<char>(d.n_edges, 0),
                                          std::vector<std::complex<double> >(d.n_edges), y);
    for(Eigen::Index i = 0; i < y.size(); ++i) err[1] = (std::max)(err[1], std::abs(y[i] - xf[i]));
    std::cout << "  lshape: linear field transferred to a " << num_faces(sm.mesh) << "-face mesh and back: max error "
              << err[0] << ", " << err[1] << std::endl;
    CHECK(err[0] <= 1e-10 && err[1] <= 1e-10, "lshape: the transfer reproduces a linear field");
  }
}

// Large curved surfaces (internal::Planar_continuation_options, from 40k faces on): the first continuation stage
// settles the singularities (solved to 1e-6) on a coarser copy of the surface (isotropic remeshing), and the naive
// start and smoothing factorise the complex connection Laplacian. Forced on the small sphere and hemisphere (min faces
// 0, eps 0.9 h so that they have one stage, its copy at about the input's size), against the old path (no settling,
// every stage on the input mesh, the real form): both converge, the same number of singularities and indices, the
// same energy to 1e-4 (the sphere's field has a free rotation and its eight a nearly free common motion: which member
// the solve stops at depends on its path). The pieces: the copy keeps chi, the border loops and the area (1 %), and
// the transfer reproduces a linear field exactly both ways between two meshes of one plane (lshape and a stage mesh).
void test_surface_coarse_stage()
{
  std::cout << "== curved surfaces: settling stage on a coarser copy, complex start" << std::endl;
  for(const std::string name : { "sphere", "hemisphere" })
  {
    Mesh m = read_mesh(data_dir + "surfaces/" + name + "/small.off");
    const double h = CFQM::internal::build_cr_mesh_data(m, m.points()).mean_edge_length;
    Field f[2] = { m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:old").first,
                   m.add_property_map<Mesh::Edge_index, std::complex<double> >("e:coarse").first };
    CFQM::internal::Planar_continuation_options o[2];
    o[0].surface_settle_min_faces = std::numeric_limits<std::size_t>::max();
    o[0].complex_start = false;
    o[1].surface_settle_min_faces = 0;
    o[1].min_coarsening = 0.8;
    CFQM::Cross_field_result r[2];
    std::vector<Singularity> s[2];
    std::ostringstream log;
    for(int k = 0; k < 2; ++k)
    {
      std::streambuf* old = std::cerr.rdbuf(log.rdbuf());
      r[k] = CFQM::internal::compute_cross_field_impl(m, f[k], CFQMP::verbose(k == 1).coherence_length(0.9 * h), o[k]);
      std::cerr.rdbuf(old);
      s[k] = CFQM::detect_singularities(m, f[k]);
    }
    int idx[2] = { 0, 0 };
    for(int k = 0; k < 2; ++k)
      for(const Singularity& a : s[k]) idx[k] += a.index_quarters;
    std::cout << "  " << name << ": old path " << r[0].newton_iterations << " Newton steps, E " << r[0].energy
              << "; coarse settling stage " << r[1].newton_iterations << ", E " << r[1].energy << "; " << s[0].size()
              << " / " << s[1].size() << " singularities" << std::endl;
    CHECK(log.str().find("(coarse surface)") != std::string::npos, name << ": the first stage ran on a coarse copy");
    CHECK(r[0].converged && r[1].converged, name << ": both converge");
    CHECK(s[0].size() == s[1].size() && idx[0] == idx[1], name << ": the same singularities (count, indices)");
    CHECK(std::abs(r[0].energy - r[1].energy) <= 1e-4 * r[0].energy, name << ": the same energy to 1e-4");
  }
  {
    Mesh m = read_mesh(data_dir + "surfaces/hemisphere/small.off");
    const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
    const std::vector<Mesh::Edge_index> ev(edges(m).begin(), edges(m).end());
    const std::vector<Mesh::Face_index> fv(faces(m).begin(), faces(m).end());
    std::vector<char> aligned(d.edge_on_border.begin(), d.edge_on_border.end());
    CFQM::internal::Surface_stage_mesh sm;
    CHECK(sm.build(m, m.points(), ev, fv, aligned, 2. * d.mean_edge_length, 3, 10., true, 1.),
          "hemisphere: a coarser copy at 2 h");
    const long chi = long(num_vertices(sm.mesh)) - long(num_edges(sm.mesh)) + long(num_faces(sm.mesh));
    std::size_t border = 0, fixed = 0;
    for(std::size_t i = 0; i < sm.d.n_edges; ++i) { border += sm.d.edge_on_border[i]; fixed += sm.fixed[i]; }
    std::cout << "  hemisphere copy at 2 h: " << num_faces(sm.mesh) << " faces (input " << num_faces(m) << "), chi "
              << chi << ", " << border << " border edges (all fixed: " << fixed << "), area " << sm.d.total_area
              << " (input " << d.total_area << ")" << std::endl;
    CHECK(chi == 1 && border > 0 && fixed == border, "hemisphere copy: chi 1, its border edges aligned");
    CHECK(std::abs(sm.d.total_area - d.total_area) <= 0.01 * d.total_area, "hemisphere copy: area within 1 %");
    CHECK(num_faces(sm.mesh) * 2 < num_faces(m), "hemisphere copy: coarser");
  }
  {
    const Mesh m = read_mesh(data_dir + "planar/lshape/small.off");
    const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
    CFQM::internal::Planar_stage_mesh pm;
    CHECK(pm.build(CFQM::internal::planar_border_loops(m, m.points(), d), 2.5 * d.mean_edge_length, 10., true, 1.),
          "lshape: a stage mesh at 2.5 h");
    const std::vector<Mesh::Edge_index> ev(edges(m).begin(), edges(m).end()), evc(edges(pm.mesh).begin(), edges(pm.mesh).end());
    const std::vector<Mesh::Face_index> fv(faces(m).begin(), faces(m).end()), fvc(faces(pm.mesh).begin(), faces(pm.mesh).end());
    CFQM::internal::Field_source_geometry src[2];
    CFQM::internal::Field_target_geometry dst[2];
    CFQM::internal::field_geometry(m, m.points(), ev, fv, d, &src[0], &dst[0]);
    CFQM::internal::field_geometry(pm.mesh, pm.mesh.points(), evc, fvc, pm.d, &src[1], &dst[1]);
    // a linear field in the gauge frame of the plane (the frame of both meshes' unknowns)
    auto linear = [](const CFQM::internal::Vec3& p) {
      return std::complex<double>(0.3 + 1.7 * p.x() - 0.9 * p.y(), -0.2 + 0.4 * p.x() + 1.1 * p.y());
    };
    Eigen::VectorXd x[2];
    for(int k = 0; k < 2; ++k)
    {
      x[k].resize(Eigen::Index(2 * dst[k].midpoint.size()));
      for(std::size_t e = 0; e < dst[k].midpoint.size(); ++e)
      {
        const std::complex<double> w = linear(dst[k].midpoint[e]);
        x[k][Eigen::Index(2 * e)] = w.real();
        x[k][Eigen::Index(2 * e + 1)] = w.imag();
      }
    }
    double err[2] = { 0., 0. };
    for(int k = 0; k < 2; ++k)
    {
      const std::size_t n = dst[1 - k].midpoint.size();
      Eigen::VectorXd y;
      CFQM::internal::transfer_surface_field(src[k], x[k], dst[1 - k], std::vector<char>(n, 0),
                                             std::vector<std::complex<double> >(n), y);
      for(Eigen::Index i = 0; i < y.size(); ++i) err[k] = (std::max)(err[k], std::abs(y[i] - x[1 - k][i]));
    }
    std::cout << "  lshape: linear field transferred by closest point to a " << num_faces(pm.mesh)
              << "-face mesh and back: max error " << err[0] << ", " << err[1] << std::endl;
    CHECK(err[0] <= 1e-10 && err[1] <= 1e-10, "lshape: the surface transfer reproduces a linear field");
  }
}

// The single-precision Cholesky factors of the planar solver (Compact_cholesky): a solve is the inverse of
// the factorised matrix up to the factor's rounding (relative residual ~1e-7), and solve_pair(), which runs
// two substitutions (two factors of one pattern, or one factor and two right-hand sides) in one pass, gives
// the same vectors as two solve() calls, to the bit.
void test_compact_cholesky()
{
  std::cout << "== single-precision Cholesky factors and their paired solves" << std::endl;
  const Mesh m = read_mesh(data_dir + "planar/disk/small.off");
  const auto d = CFQM::internal::build_cr_mesh_data(m, m.points());
  const CFQM::internal::Sp_matrix K = CFQM::internal::cr_laplacian(d);
  const int n = int(K.rows());
  // the two blocks of the planar preconditioner at eps = mean edge length: K + 2 m/eps^2 and K + 0.02 m/eps^2
  CFQM::internal::Sp_matrix S1 = K, S2 = K;
  const double inv_eps2 = 1. / (d.mean_edge_length * d.mean_edge_length);
  for(int k = 0; k < n; ++k)
  {
    S1.coeffRef(k, k) += 2. * d.edge_mass[std::size_t(k)] * inv_eps2;
    S2.coeffRef(k, k) += 0.02 * d.edge_mass[std::size_t(k)] * inv_eps2;
  }
  CFQM::internal::Cholesky_pattern pattern;
  pattern.analyze(S1);
  CFQM::internal::Compact_cholesky a(pattern), b(pattern);
  CHECK(a.factorize(S1) && b.factorize(S2), "both shifted CR Laplacians are factorised");
  Eigen::VectorXd r1(n), r2(n);
  for(int k = 0; k < n; ++k) { r1[k] = std::cos(0.3 * k); r2[k] = std::sin(1. + 0.7 * k); }
  const Eigen::VectorXd x1 = a.solve(r1), x2 = b.solve(r2), x12 = a.solve(r2);
  const double res1 = (S1 * x1 - r1).norm() / r1.norm(), res2 = (S2 * x2 - r2).norm() / r2.norm();
  std::cout << "  " << n << " unknowns, " << pattern.nonzeros() << " factor entries, relative residuals " << res1 << ", "
            << res2 << std::endl;
  CHECK(res1 < 1e-5 && res2 < 1e-4, "a solve inverts the factorised matrix up to the single-precision rounding");
  Eigen::VectorXd y1, y2;
  CFQM::internal::Compact_cholesky::solve_pair(a, r1, y1, b, r2, y2);
  CHECK(y1 == x1 && y2 == x2, "solve_pair() of two factors equals two solve() calls to the bit");
  CFQM::internal::Compact_cholesky::solve_pair(a, r1, y1, a, r2, y2);
  CHECK(y1 == x1 && y2 == x12, "solve_pair() of one factor and two right-hand sides equals two solve() calls to the bit");
}

int main()
{
  if(!std::filesystem::exists(data_dir))
  {
    std::cerr << "run from test/Cross_field_quad_meshing (needs " << data_dir << ")" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "sparse backend: " << CFQM::internal::Sparse_spd_solver::backend_name() << std::endl;
  test_invalid_input();
  test_energy_change();
  test_compact_cholesky();
  test_coarse_correction();
  test_coarse_continuation();
  test_surface_coarse_stage();
  test_surface_newton();
  test_square();
  test_disk();
  test_planar_bench();
  test_surfaces();
  test_similarity();
  test_refinement();
  test_weak_vs_strong();
  test_weak_small_penalty();
  test_shared_surfaces();
  std::cout << "all cross-field checks passed" << std::endl;
  return EXIT_SUCCESS;
}
