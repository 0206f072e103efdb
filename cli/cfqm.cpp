// cfqm: the command-line front end of Cross_field_quad_meshing.
//
//   cfqm triangulate INPUT -o OUTPUT [options]   planar input -> triangle mesh
//   cfqm field       INPUT -o OUTPUT [options]   + cross field and singularities
//   cfqm blocks      INPUT -o OUTPUT [options]   + separatrices and blocks
//   cfqm mesh        INPUT -o OUTPUT [options]   + all-quad mesh
//
// The interface and the JSON report follow the team's report contract (README.md, "Command line").
// Every output is written to a temporary file and renamed; on any error, outputs already renamed in
// this run are removed again, so a failed run leaves no output behind.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Cross_field_quad_meshing/parameters.h>
#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/IO/mesh_io.h>
#include <CGAL/Cross_field_quad_meshing/IO/atomic_file.h>
#include <CGAL/Cross_field_quad_meshing/IO/svg.h>
#include <CGAL/Cross_field_quad_meshing/triangulate_domain.h>
#include <CGAL/Cross_field_quad_meshing/domain_analysis.h>
#include <CGAL/Cross_field_quad_meshing/cross_field.h>
#include <CGAL/Cross_field_quad_meshing/singularities.h>
#include <CGAL/Cross_field_quad_meshing/separatrices.h>
#include <CGAL/Cross_field_quad_meshing/block_decomposition.h>
#include <CGAL/Cross_field_quad_meshing/quad_mesh.h>
#include <CGAL/Cross_field_quad_meshing/internal/field_turn_scan.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef K::Point_3 Point_3;
typedef K::Vector_3 Vector_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
typedef Mesh::Vertex_index Vertex;
typedef Mesh::Face_index Face;
typedef Mesh::Edge_index Edge;

namespace CFQM = CGAL::Cross_field_quad_meshing;
namespace QMP = CGAL::Cross_field_quad_meshing::parameters;
namespace po = boost::program_options;
using json = nlohmann::ordered_json;

enum class Stage { TRIANGULATE = 0, FIELD = 1, BLOCKS = 2, MESH = 3 };

// A user error: the message is printed as is, the exit status is 1.
struct Usage_error : std::runtime_error
{
  explicit Usage_error(const std::string& m) : std::runtime_error(m) {}
};

struct Options
{
  Stage stage = Stage::TRIANGULATE;
  std::string command, input, output, report, svg;
  std::optional<double> size, epsilon;
  std::string boundary = "strong";
  double feature_angle = 30.0;
  double sharp_edge_angle = 60.0;
  double minimum_angle = 20.7;
  double cut_sharp_corners = 42.0;
  int max_newton_iterations = 200;
  double newton_tolerance = 1e-8;
  double boundary_penalty = 0.0; // 0: the library's default
  bool quiet = false;
  bool verbose = false;
  bool allow_invalid_blocks = false;
  int smoothing_iterations = 30;
  int finishing_sweeps = 2;
  bool finishing_sweeps_given = false; // surfaces have their own default (CFQM::surface_finishing_sweeps_default: there the sweeps are the only finisher)
  double boundary_node_distance = 0.0; // 0: boundary nodes only as the second try of an invalid decomposition
  int turn_scan = 0; // 0: off; K: try K turns of a closed feature-free surface's field (internal/field_turn_scan.h)
  int turn_scan_rescue = int(CFQM::surface_turn_scan_rescue_default); // mesh: turns scanned when the solved field fails
  std::string turn_scan_criterion = "blocks";
  bool no_split_polygonal_blocks = false; // blocks, mesh: surfaces keep their 3- and 5-to-8-cornered blocks
};

const char* const usage_head =
  "usage: cfqm COMMAND INPUT -o OUTPUT [options]\n"
  "\n"
  "commands:\n"
  "  triangulate   planar input -> triangle mesh (CGAL Mesh_2)\n"
  "  field         + Ginzburg-Landau cross field and its singularities\n"
  "  blocks        + separatrices and multi-block decomposition (planar inputs and surfaces)\n"
  "  mesh          + conforming all-quad mesh (planar inputs and surfaces)\n"
  "\n"
  "INPUT: .poly (Triangle), .msh (Gmsh 2.2/4.1 ASCII), .off, .obj, .ply, .stl, .mesh (MFEM), .xml (DOLFIN)\n"
  "OUTPUT: .msh (Gmsh 4.1 ASCII), .vtk (legacy VTK), .off, .obj\n";

po::options_description make_option_descriptions(Options& o)
{
  po::options_description d("options");
  d.add_options()
    ("help,h", "print this help")
    ("output,o", po::value<std::string>(&o.output), "output mesh file (extension picks the format)")
    ("size", po::value<double>(), "target edge length (input units); default: mean edge length of a "
                                  "triangle mesh, 1/50 of the bounding-box diagonal of a polygon")
    ("report", po::value<std::string>(&o.report), "write the JSON report to this file")
    ("svg", po::value<std::string>(&o.svg), "write an SVG picture of the result (planar inputs)")
    ("quiet", po::bool_switch(&o.quiet), "no progress on stderr")
    ("verbose", po::bool_switch(&o.verbose), "the cross-field solver's log on stderr (Newton steps, residuals, time per phase)")
    ("allow-invalid-blocks", po::bool_switch(&o.allow_invalid_blocks),
     "blocks: write the decomposition even when some block is not four-sided (exit status 0, with a warning)")
    ("feature-angle", po::value<double>(&o.feature_angle)->default_value(30.0),
     "a boundary vertex turning by more than this (degrees) is a corner")
    ("boundary-node-distance", po::value<double>(&o.boundary_node_distance)->default_value(0.0),
     "planar inputs: a singularity of negative index closer to the boundary than this many edge lengths becomes a "
     "node on the boundary (an irregular boundary vertex); 0: only when the blocks are invalid otherwise, at 1")
    ("min-angle", po::value<double>(&o.minimum_angle)->default_value(20.7),
     "smallest triangle angle asked of the triangulation (degrees, at most 20.7)")
    ("cut-sharp-corners", po::value<double>(&o.cut_sharp_corners)->default_value(42.0),
     "mesh, polygon inputs: corners of the domain sharper than this (degrees) are cut off 0.08 h from the tip, where "
     "no quad could reach eta 0.47 (eta <= angle / 90); 0 keeps every tip")
    ("epsilon", po::value<double>(), "Ginzburg-Landau coherence length; default: mean edge length")
    ("boundary", po::value<std::string>(&o.boundary)->default_value("strong"),
     "boundary alignment of the cross field: strong (Dirichlet) or weak (penalty)")
    ("boundary-penalty", po::value<double>(&o.boundary_penalty)->default_value(0.0),
     "weight of the weak boundary penalty; 0 picks the library's default")
    ("sharp-edge-angle", po::value<double>(&o.sharp_edge_angle)->default_value(60.0),
     "on surfaces, edges whose dihedral angle exceeds this (degrees) are aligned like boundaries")
    ("max-newton-iterations", po::value<int>(&o.max_newton_iterations)->default_value(200),
     "Newton iterations of the cross-field solve")
    ("smoothing-iterations", po::value<int>(&o.smoothing_iterations)->default_value(30),
     "mesh: Winslow (Picard) iterations; 0 keeps the transfinite-interpolation mesh")
    ("finishing-sweeps", po::value<int>(&o.finishing_sweeps)->default_value(2),
     "mesh: sweeps of the local corner-angle optimisation after the global one (surfaces: the only one, default 20); 0 for none")
    ("turn-scan", po::value<int>(&o.turn_scan)->default_value(0),
     "field, blocks, mesh: on a closed surface without sharp edges (whose field's global orientation is free), "
     "try the K turns k*90/K degrees of the solved field and keep the one whose block decomposition is valid with the "
     "fewest blocks (ties: the smallest turn; mesh: the next ones when meshing it fails or gives a quad below eta 0.5); "
     "0: off")
    ("turn-scan-rescue", po::value<int>(&o.turn_scan_rescue)->default_value(int(CFQM::surface_turn_scan_rescue_default)),
     "mesh, without --turn-scan: on such a surface, when the solved field's decomposition is invalid or cannot be "
     "meshed, scan this many turns as --turn-scan does before giving up; 0: off")
    ("turn-scan-criterion", po::value<std::string>(&o.turn_scan_criterion)->default_value("blocks"),
     "--turn-scan ranking: 'blocks' (the full decomposition of every turn) or 'trace' (fewest limit cycles, then most "
     "singularity-to-singularity separatrices; decompositions built in that order until one is valid)")
    ("no-split-polygonal-blocks", po::bool_switch(&o.no_split_polygonal_blocks),
     "blocks, mesh, surfaces: leave disk blocks with 3 or 5 to 8 corners as they are (invalid) instead of splitting "
     "each into four-sided blocks around a centre node (a quad vertex of valence n there)")
    ("newton-tolerance", po::value<double>(&o.newton_tolerance)->default_value(1e-8),
     "relative residual at which the Newton iterations stop");
  return d;
}

Stage stage_of(const std::string& command)
{
  if(command == "triangulate") return Stage::TRIANGULATE;
  if(command == "field") return Stage::FIELD;
  if(command == "blocks") return Stage::BLOCKS;
  if(command == "mesh") return Stage::MESH;
  throw Usage_error("unknown command '" + command + "' (expected triangulate, field, blocks or mesh)");
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0; }

// Returns false when the program should stop with status 0 (help printed).
bool parse_command_line(int argc, char** argv, Options& o)
{
  po::options_description visible = make_option_descriptions(o);
  po::options_description hidden;
  hidden.add_options()("command", po::value<std::string>(&o.command))("input", po::value<std::string>(&o.input));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add("command", 1).add("input", 1);

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch(const po::error& e) {
    throw Usage_error(e.what());
  }
  if(vm.count("help") || argc < 2) {
    std::cout << usage_head << "\n" << visible << std::endl;
    return false;
  }
  o.stage = stage_of(o.command);
  if(o.input.empty()) throw Usage_error("no INPUT file given");
  if(o.output.empty()) throw Usage_error("no OUTPUT file given (-o FILE)");
  if(vm.count("size")) {
    o.size = vm["size"].as<double>();
    if(!finite_positive(*o.size)) throw Usage_error("--size must be a positive number, got " + std::to_string(*o.size));
  }
  if(vm.count("epsilon")) {
    o.epsilon = vm["epsilon"].as<double>();
    if(!finite_positive(*o.epsilon)) throw Usage_error("--epsilon must be a positive number");
  }
  if(o.boundary != "strong" && o.boundary != "weak")
    throw Usage_error("--boundary must be 'strong' or 'weak', got '" + o.boundary + "'");
  if(!(o.feature_angle >= 0 && o.feature_angle < 180)) throw Usage_error("--feature-angle must be in [0, 180)");
  if(!(o.minimum_angle > 0 && o.minimum_angle <= 20.7)) throw Usage_error("--min-angle must be in (0, 20.7]");
  if(!(o.cut_sharp_corners >= 0 && o.cut_sharp_corners < 180))
    throw Usage_error("--cut-sharp-corners must be in [0, 180)");
  if(!(o.boundary_node_distance >= 0 && std::isfinite(o.boundary_node_distance)))
    throw Usage_error("--boundary-node-distance must be a finite number >= 0");
  if(o.max_newton_iterations < 0) throw Usage_error("--max-newton-iterations must be >= 0");
  if(!finite_positive(o.newton_tolerance)) throw Usage_error("--newton-tolerance must be a positive number");
  if(o.smoothing_iterations < 0) throw Usage_error("--smoothing-iterations must be >= 0");
  if(o.turn_scan < 0) throw Usage_error("--turn-scan must be >= 0");
  if(o.turn_scan_rescue < 0) throw Usage_error("--turn-scan-rescue must be >= 0");
  if(o.turn_scan_criterion != "blocks" && o.turn_scan_criterion != "trace")
    throw Usage_error("--turn-scan-criterion must be 'blocks' or 'trace', got '" + o.turn_scan_criterion + "'");
  if(o.finishing_sweeps < 0) throw Usage_error("--finishing-sweeps must be >= 0");
  o.finishing_sweeps_given = vm.count("finishing-sweeps") && !vm["finishing-sweeps"].defaulted();
  if(!(o.boundary_penalty >= 0) || !std::isfinite(o.boundary_penalty))
    throw Usage_error("--boundary-penalty must be a non-negative number");
  return true;
}

class Stopwatch
{
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
public:
  double seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
};

class Progress
{
  bool quiet_;
public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void operator()(const std::string& what, double seconds) const
  {
    if(!quiet_) std::fprintf(stderr, "cfqm: %-28s %8.3f s\n", what.c_str(), seconds);
  }
  void note(const std::string& what) const
  {
    if(!quiet_) std::cerr << "cfqm: " << what << "\n";
  }
};

std::string lowercase_extension(const std::string& f)
{
  const std::size_t dot = f.find_last_of('.');
  const std::size_t slash = f.find_last_of('/');
  if(dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = f.substr(dot + 1);
  for(char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

json point_json(const Point_3& p) { return json::array({p.x(), p.y(), p.z()}); }

double mean_edge_length(const Mesh& m)
{
  double sum = 0;
  std::size_t n = 0;
  for(Edge e : m.edges()) {
    sum += std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))));
    ++n;
  }
  return n ? sum / double(n) : 0.;
}

// The input, as every later stage sees it: a triangle mesh, and for planar inputs the plane in whose
// 2D coordinates (z = 0) it is processed.
struct Domain
{
  Mesh mesh;
  bool planar = false;
  bool from_polygon = false;
  std::optional<CFQM::Plane_frame<K> > frame; // set when a planar mesh was moved into z = 0
  double size = 0; // the target edge length in force
  std::vector<std::array<double, 3> > cut_corners; // mesh of a polygon: (x, y, angle) of the tips cut off
  double cut_depth = 0.;                            // ... and how far from the tip
};

std::vector<std::vector<Point_2> > boundary_polylines_2(const Mesh& m)
{
  std::vector<std::vector<Point_2> > loops;
  std::vector<bool> seen(m.num_halfedges(), false);
  for(auto h : m.halfedges()) {
    if(!m.is_border(h) || seen[h.idx()]) continue;
    std::vector<Point_2> loop;
    for(auto g = h; !seen[g.idx()]; g = m.next(g)) {
      seen[g.idx()] = true;
      const Point_3& p = m.point(m.source(g));
      loop.emplace_back(p.x(), p.y());
    }
    loops.push_back(loop);
  }
  return loops;
}

Domain load_domain(const Options& o, json& report, const Progress& progress, json& timings)
{
  Domain d;
  Stopwatch read_clock;
  const std::string ext = lowercase_extension(o.input);
  if(ext == "poly") {
    const CFQM::Planar_domain<K> pslg = CFQM::IO::read_poly<K>(o.input);
    timings["read"] = read_clock.seconds();
    progress("read " + o.input, read_clock.seconds());
    Stopwatch tri_clock;
    const double bbox_diag = [&] {
      CGAL::Bbox_2 b;
      for(const Point_2& p : pslg.points) b += p.bbox();
      return std::hypot(b.xmax() - b.xmin(), b.ymax() - b.ymin());
    }();
    d.size = o.size ? *o.size : bbox_diag / 50.0;
    // The quad stage needs a field resolved at least as finely as the default triangulation, even for
    // coarse quads; for the other stages the triangulation is the output and has the asked size.
    const double triangle_size = o.stage == Stage::MESH ? std::min(d.size, bbox_diag / 50.0) : d.size;
    if(o.stage == Stage::MESH && d.size > bbox_diag)
      throw CFQM::Invalid_input(o.input + ": size " + std::to_string(d.size) +
                                " is larger than the domain's bounding box (diagonal " + std::to_string(bbox_diag) + ")");
    // quads at tips sharper than about 42 degrees cannot reach the paper's eta floor: the mesh stage cuts them
    // off within the h/10 of boundary fidelity (Sharp_corner_truncation); the other stages keep the polygon
    CFQM::Sharp_corner_truncation truncation;
    if(o.stage == Stage::MESH) {
      truncation.max_angle = o.cut_sharp_corners;
      truncation.depth = d.cut_depth = 0.08 * d.size;
      truncation.cut = &d.cut_corners;
    }
    CFQM::triangulate_planar_domain(pslg, d.mesh,
                                    QMP::target_edge_length(triangle_size).minimum_angle(o.minimum_angle)
                                       .sharp_corner_truncation(truncation));
    d.planar = true;
    d.from_polygon = true;
    timings["triangulate"] = tri_clock.seconds();
    progress("triangulate (" + std::to_string(d.mesh.number_of_faces()) + " triangles)", tri_clock.seconds());
  } else {
    const std::vector<std::string> warnings = CFQM::IO::read_triangle_mesh(o.input, d.mesh);
    for(const std::string& w : warnings) std::cerr << "cfqm: warning: " << w << "\n";
    timings["read"] = read_clock.seconds();
    progress("read " + o.input, read_clock.seconds());
    // planar within 1e-5 of the bounding-box diagonal: CAD exports of flat parts carry small z noise (the
    // projection onto the plane moves no point by more than that)
    d.frame = CFQM::detect_plane<K>(d.mesh, d.mesh.points(), 1e-5);
    d.planar = bool(d.frame);
    if(d.planar) CFQM::transform_to_plane(d.mesh, *d.frame);
    d.size = o.size ? *o.size : mean_edge_length(d.mesh);
    if(o.stage == Stage::TRIANGULATE) {
      if(!d.planar)
        throw CFQM::Invalid_input(o.input + ": the mesh is not planar; 'triangulate' needs a planar domain");
      if(o.size) {
        // Re-triangulate the domain bounded by the input's boundary loops at the requested size.
        Stopwatch tri_clock;
        const auto loops = boundary_polylines_2(d.mesh);
        Mesh remeshed;
        CFQM::triangulate_planar_domain(loops, remeshed,
                                        QMP::target_edge_length(d.size).minimum_angle(o.minimum_angle));
        d.mesh = std::move(remeshed);
        timings["triangulate"] = tri_clock.seconds();
        progress("triangulate (" + std::to_string(d.mesh.number_of_faces()) + " triangles)", tri_clock.seconds());
      }
    }
  }
  report["parameters"]["size"] = d.size;
  return d;
}

json analysis_json(const Options& o, const Domain& d, const CFQM::Domain_analysis<Mesh>& a)
{
  json in;
  in["file"] = o.input;
  in["kind"] = d.planar ? "planar" : "surface";
  in["vertices"] = a.vertices;
  in["triangles"] = a.faces;
  in["boundary_loops"] = a.boundary_loops;
  in["connected_components"] = a.connected_components;
  in["euler_characteristic"] = a.euler_characteristic;
  in["area"] = a.area;
  in["boundary_length"] = a.boundary_length;
  json corners = json::array();
  for(const auto& c : a.corners) {
    Point_3 p = d.mesh.point(c.vertex);
    if(d.frame) p = d.frame->from_plane(p);
    corners.push_back({{"position", point_json(p)},
                       {"angle_degrees", c.angle_degrees},
                       {"ideal_valence", c.ideal_valence}});
  }
  in["corners"] = corners;
  return in;
}

// Output bookkeeping: files renamed into place during this run, removed again if the run fails later.
struct Written_outputs
{
  std::vector<std::string> files;
  void remove_all()
  {
    for(const std::string& f : files) std::remove(f.c_str());
    files.clear();
  }
};

struct Field_data
{
  std::vector<CFQM::Singularity<Mesh> > singularities;
  Mesh::Property_map<Edge, std::complex<double> > cross;
};

struct Blocks_data
{
  CFQM::Separatrix_set<Mesh> separatrices;
  CFQM::Block_decomposition<Mesh> decomposition;
};

// One entry per traced separatrix of `cfqm blocks`: where it starts and ends and whether the decomposition kept
// it, so that a lost separatrix (redundant, removed by a triangular-block repair, an uncut limit cycle) can be found.
json separatrix_list_json(const CFQM::Separatrix_set<Mesh>& set)
{
  auto end_json = [](CFQM::Separatrix_end_kind k, std::size_t i) {
    static const char* names[] = {"singularity", "corner", "boundary", "t_junction", "length_bound"};
    return json::array({names[int(k)], i});
  };
  json list = json::array();
  for(const auto& s : set.separatrices)
    list.push_back({{"id", s.id}, {"start", end_json(s.start_kind, s.start_index)}, {"end", end_json(s.end_kind, s.end_index)},
                    {"length", s.length}, {"kept", s.kept()}, {"redundant", s.redundant}, {"removed", s.removed},
                    {"limit_cycle", s.limit_cycle}});
  return list;
}

// The outline of a four-sided block: its side curves, end to end, counterclockwise.
std::vector<Point_3> block_outline(const CFQM::Block_decomposition<Mesh>& bd,
                                   const CFQM::Block_decomposition<Mesh>::Block& b)
{
  std::vector<Point_3> outline;
  for(const auto& side : b.sides)
    for(const auto& sc : side) {
      const std::vector<Point_3>& pts = bd.curves[sc.curve].points;
      const std::size_t n = pts.size();
      for(std::size_t k = 0; k + 1 < n; ++k) // the last point is the next curve's first
        outline.push_back(sc.forward ? pts[k] : pts[n - 1 - k]);
    }
  return outline;
}

// Writes OUTPUT (and the SVG) for the stage that ran. Planar results are moved back into their plane.
void write_outputs(const Options& o, Domain& d, const CFQM::Domain_analysis<Mesh>& analysis,
                   const Field_data* field, Blocks_data* blocks, Written_outputs& written)
{
  CFQM::IO::Mesh_attachments att;
  if(field && !blocks) {
    std::vector<double> theta, magnitude;
    std::vector<std::array<double, 3> > branch;
    for(Face f : d.mesh.faces()) {
      const std::array<double, 3> centre = {1. / 3, 1. / 3, 1. / 3};
      const std::array<Vector_3, 4> dirs = CFQM::cross_directions(d.mesh, field->cross, f, centre);
      Vector_3 b = dirs[0];
      if(d.frame) b = d.frame->u * b.x() + d.frame->v * b.y() + d.frame->normal * b.z();
      branch.push_back({b.x(), b.y(), b.z()});
      theta.push_back(CFQM::cross_angle_in_face(d.mesh, field->cross, f, centre));
      magnitude.push_back(CFQM::field_magnitude(d.mesh, field->cross, f, centre));
    }
    att.face_vectors.push_back({"cross_direction", branch});
    att.face_scalars.push_back({"cross_angle_in_face_frame", theta});
    att.face_scalars.push_back({"field_magnitude", magnitude});
  }
  if(field) {
    att.point_value_name = "singularity_index";
    for(const auto& s : field->singularities) {
      Point_3 p = d.frame ? d.frame->from_plane(s.position) : s.position;
      att.points.push_back({p.x(), p.y(), p.z()});
      att.point_values.push_back(s.index());
    }
  }
  if(blocks) {
    const auto& bd = blocks->decomposition;
    att.face_entity = bd.face_block;
    att.face_entity_name = "block";
    att.polyline_value_name = "separatrix";
    for(const auto& c : bd.curves) {
      if(c.separatrix < 0) continue; // boundary pieces are the mesh boundary already
      std::vector<std::array<double, 3> > line;
      for(const Point_3& q : c.points) {
        const Point_3 p = d.frame ? d.frame->from_plane(q) : q;
        line.push_back({p.x(), p.y(), p.z()});
      }
      att.polylines.push_back(line);
      att.polyline_values.push_back(c.separatrix);
    }
  }

  // SVG first (it reads 2D coordinates), then the mesh in its original plane.
  if(!o.svg.empty()) {
    if(!d.planar) {
      std::cerr << "cfqm: warning: --svg draws planar inputs only; no picture written for this surface\n";
    } else {
      CFQM::IO::Svg_picture svg;
      if(blocks) {
        const auto& bd = blocks->decomposition;
        for(std::size_t i = 0; i < bd.blocks.size(); ++i)
          if(bd.blocks[i].corners.size() == 4) svg.add_polygon(block_outline(bd, bd.blocks[i]), int(i), "blocks");
      }
      svg.add_triangulation(d.mesh);
      svg.add_boundary(d.mesh);
      svg.add_corners(d.mesh, analysis.corners);
      if(blocks) {
        for(const auto& c : blocks->decomposition.curves)
          if(c.separatrix >= 0) svg.add_polyline(c.points, "#e31a1c", "separatrices");
      }
      if(field && !blocks) {
        // One cross per cell of a 40-cell grid over the bounding box: a cross per triangle is unreadable.
        const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(d.mesh);
        const double cell = std::max(box.xmax() - box.xmin(), box.ymax() - box.ymin()) / 40.0;
        std::set<std::pair<long, long> > taken;
        for(Face f : d.mesh.faces()) {
          const Point_3 c = CGAL::centroid(d.mesh.point(d.mesh.source(d.mesh.halfedge(f))),
                                           d.mesh.point(d.mesh.target(d.mesh.halfedge(f))),
                                           d.mesh.point(d.mesh.target(d.mesh.next(d.mesh.halfedge(f)))));
          const std::pair<long, long> key(long(std::floor((c.x() - box.xmin()) / cell)),
                                          long(std::floor((c.y() - box.ymin()) / cell)));
          if(!taken.insert(key).second) continue;
          const std::array<double, 3> centre = {1. / 3, 1. / 3, 1. / 3};
          const std::array<Vector_3, 4> dirs = CFQM::cross_directions(d.mesh, field->cross, f, centre);
          svg.add_cross(c.x(), c.y(), std::atan2(dirs[0].y(), dirs[0].x()), 0.4 * cell);
        }
      }
      if(field)
        for(const auto& s : field->singularities)
          svg.add_singularity(s.position.x(), s.position.y(), s.index_quarters);
      svg.save(o.svg);
      written.files.push_back(o.svg);
    }
  }
  Mesh& out = blocks ? blocks->decomposition.triangulation : d.mesh;
  if(d.frame) CFQM::transform_from_plane(out, *d.frame);
  CFQM::IO::write_mesh(o.output, out, att);
  written.files.push_back(o.output);
}

long long peak_memory_bytes()
{
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024; // ru_maxrss is in KiB on Linux
}

json quality_json(const CFQM::Quality_summary& q)
{
  return {{"min", q.min}, {"mean", q.mean}, {"fraction_above_0_9", q.fraction_above_0_9}};
}

// The report's `on_boundary` once separatrices are traced: whether the singularity's quad-mesh vertex is a boundary
// vertex, i.e. it is not one the separatrices start from (on the boundary, or merged with a corner).
// A cancelled singularity (a dipole at the boundary, Separatrix_set::cancelled_pairs) has no quad-mesh vertex: its
// `on_boundary` is the detection's, and `cancelled` is true.
bool cancelled(const CFQM::Separatrix_set<Mesh>& seps, std::size_t i)
{
  for(const auto& pr : seps.cancelled_pairs) if(pr.first == i || pr.second == i) return true;
  return false;
}
bool on_boundary(const CFQM::Separatrix_set<Mesh>& seps, std::size_t i, const CFQM::Singularity<Mesh>& s)
{
  if(cancelled(seps, i)) return s.on_boundary;
  return i < seps.singularity_interior.size() ? !seps.singularity_interior[i] : s.on_boundary;
}

json cancelled_pairs_json(const CFQM::Separatrix_set<Mesh>& seps)
{
  json a = json::array();
  for(const auto& pr : seps.cancelled_pairs) a.push_back({pr.first, pr.second});
  return a;
}

// A singularity made a boundary node (next to a smooth part of the boundary, see trace_separatrices()): the report
// says so, with the boundary point and the number of blocks there, since its quad-mesh vertex is an irregular
// boundary vertex that is not at a domain corner.
void add_boundary_node(json& sing, const CFQM::Separatrix_set<Mesh>& seps, std::size_t i, const std::optional<CFQM::Plane_frame<K>>& frame)
{
  const bool node = i < seps.singularity_boundary_blocks.size() && seps.singularity_boundary_blocks[i] > 0;
  sing["boundary_node"] = node;
  sing["cancelled"] = cancelled(seps, i);
  // a +1/4 singularity at a sharp corner moved into the domain as a tip node: an interior node, an interior vertex
  if(i < seps.singularity_tip_corner.size() && seps.singularity_tip_corner[i] >= 0)
  {
    sing["tip_node_corner"] = seps.singularity_tip_corner[i];
    sing["node_position"] = point_json(frame ? frame->from_plane(seps.singularity_node[i]) : seps.singularity_node[i]);
  }
  if(!node) return;
  const Point_3 p = frame ? frame->from_plane(seps.singularity_node[i]) : seps.singularity_node[i];
  sing["boundary_node_position"] = point_json(p);
  sing["boundary_node_blocks"] = seps.singularity_boundary_blocks[i];
}

json cross_field_json(const CFQM::Cross_field_result& r)
{
  return {{"newton_iterations", r.newton_iterations}, {"energy", r.energy}, {"residual", r.residual},
          {"converged", r.converged}};
}

// The report sections below are written by `blocks` and by `mesh` (planar and surface) alike, so that a script
// reads the same keys whichever command produced the report.

// `singularities`: position (moved back into the input's plane), index, and where the singularity's quad-mesh vertex
// is: once separatrices are traced (`seps` given), `on_boundary` follows them, and boundary nodes and cancelled
// dipoles are marked (see add_boundary_node()).
json singularities_json(const std::vector<CFQM::Singularity<Mesh> >& sings, const CFQM::Separatrix_set<Mesh>* seps,
                        const std::optional<CFQM::Plane_frame<K> >& frame)
{
  json list = json::array();
  for(std::size_t i = 0; i < sings.size(); ++i) {
    const CFQM::Singularity<Mesh>& s = sings[i];
    const Point_3 p = frame ? frame->from_plane(s.position) : s.position;
    list.push_back({{"position", point_json(p)}, {"index", s.index()},
                    {"on_boundary", seps ? on_boundary(*seps, i, s) : s.on_boundary}});
    if(seps) add_boundary_node(list.back(), *seps, i, frame);
  }
  return list;
}

json poincare_hopf_json(const CFQM::Poincare_hopf_check& ph)
{
  return {{"sum_of_indices", ph.sum_of_indices}, {"expected", ph.expected}, {"holds", ph.holds}};
}

// A Poincare-Hopf mismatch is never hidden, even with --quiet.
void warn_if_poincare_hopf_fails(const Options& o, const CFQM::Poincare_hopf_check& ph)
{
  if(!ph.holds)
    std::cerr << "cfqm: WARNING: Poincare-Hopf does not hold on " << o.input << ": the indices sum to "
              << ph.sum_of_indices << ", expected " << ph.expected << "\n";
}

// `separatrices`: what tracing and cleaning did; `with_list` adds one entry per traced separatrix (`blocks` only:
// it is long, and it is what one reads to find a lost separatrix).
json separatrices_json(const CFQM::Separatrix_set<Mesh>& seps, const CFQM::Block_decomposition<Mesh>& bd, bool with_list)
{
  json j = {{"traced", bd.stats.traced},
            {"kept", bd.stats.kept},
            {"redundant_removed", bd.stats.redundant_removed},
            {"limit_cycles", bd.stats.limit_cycles},
            {"removed_for_repair", bd.removed_for_repair},
            {"continued_for_repair", bd.stats.separatrices_continued},
            {"connections_blended", seps.connections_blended},
            {"captures_refused", seps.captures_refused},
            {"cancelled_pairs", cancelled_pairs_json(seps)}};
  if(with_list) j["list"] = separatrix_list_json(seps);
  return j;
}

// `blocks`: counts and validity of the decomposition.
json blocks_json(const CFQM::Block_decomposition<Mesh>& bd)
{
  std::size_t four_sided = 0;
  for(const auto& b : bd.blocks) four_sided += b.is_valid() ? 1 : 0;
  return {{"count", bd.blocks.size()},
          {"nodes", bd.nodes.size()},
          {"t_junctions", bd.stats.t_junctions},
          {"triangular_blocks_repaired", bd.stats.triangular_blocks_repaired},
          {"non_disk_cuts", bd.stats.non_disk_cuts},
          {"boundary_node_retry", bd.stats.boundary_node_retry},
          {"refined_retry", bd.stats.refined_retry},
          {"polygon_blocks_split", bd.stats.polygon_blocks_split},
          {"four_sided", four_sided},
          {"valid", bd.valid},
          {"euler_relation_holds", bd.euler_relation_holds()}};
}

// `quad_mesh`: the keys both quad-mesh results have; each path adds its own.
template <class QuadMeshResult>
json quad_mesh_json(const Mesh& quads, const QuadMeshResult& r)
{
  return {{"vertices", quads.number_of_vertices()},
          {"quads", quads.number_of_faces()},
          {"irregular_interior_vertices", r.irregular_interior_vertices},
          {"irregular_boundary_vertices", r.irregular_boundary_vertices},
          {"interior_singularities", r.interior_singularities},
          {"quality", quality_json(r.summary)},
          {"quality_before_smoothing", quality_json(r.summary_tfi)},
          {"quality_after_winslow", quality_json(r.summary_winslow)}};
}

// The per-stage timings of a one-call pipeline (quad_mesh_planar_domain(), quad_mesh_surface()), into the report
// and onto stderr. `smoothing` is Winslow plus the corner-angle finishing.
template <class QuadMeshResult>
void report_pipeline_stages(const QuadMeshResult& r, const Mesh& quads, const std::string& quads_note, json& timings,
                            const Progress& progress, const std::function<void()>& after_field = nullptr)
{
  const double smoothing = r.timings.smoothing + r.timings.finishing;
  timings["cross_field"] = r.timings.cross_field;
  timings["singularities"] = r.timings.singularities;
  timings["separatrices"] = r.timings.separatrices;
  timings["blocks"] = r.timings.blocks;
  timings["meshing"] = r.timings.meshing;
  timings["smoothing"] = smoothing;
  progress("cross field (" + std::to_string(r.cross_field.newton_iterations) + " Newton steps)", r.timings.cross_field);
  if(after_field) after_field();
  progress("singularities (" + std::to_string(r.singularities.size()) + ")", r.timings.singularities);
  progress("separatrices (" + std::to_string(r.decomposition.stats.kept) + " kept)", r.timings.separatrices);
  progress("blocks (" + std::to_string(r.decomposition.blocks.size()) + ")", r.timings.blocks);
  progress("quads (" + std::to_string(quads.number_of_faces()) + quads_note + ")", r.timings.meshing);
  progress("smoothing (eta min " + std::to_string(r.summary.min).substr(0, 5) + ", mean " +
           std::to_string(r.summary.mean).substr(0, 5) + ")", smoothing);
}

// What the quad-mesh output carries: each quad's block and its quality after each step, each vertex's valence, and
// the singularities (moved back into the input's plane) as points.
CFQM::IO::Mesh_attachments quad_mesh_attachments(const Mesh& quads, const std::vector<int>& quad_block,
                                                 const std::vector<double>& quality, const std::vector<double>& quality_tfi,
                                                 const std::vector<double>& quality_winslow,
                                                 const std::vector<CFQM::Singularity<Mesh> >& sings,
                                                 const std::optional<CFQM::Plane_frame<K> >& frame)
{
  CFQM::IO::Mesh_attachments att;
  att.face_entity = quad_block;
  att.face_entity_name = "block";
  att.face_scalars.push_back({"quality", quality});
  att.face_scalars.push_back({"quality_tfi", quality_tfi});
  att.face_scalars.push_back({"quality_winslow", quality_winslow});
  std::vector<double> valence(quads.number_of_vertices(), 0.);
  for(Face f : quads.faces())
    for(Vertex v : CGAL::vertices_around_face(quads.halfedge(f), quads)) valence[v.idx()] += 1;
  att.vertex_scalars.push_back({"valence", valence});
  att.point_value_name = "singularity_index";
  for(const auto& s : sings) {
    const Point_3 p = frame ? frame->from_plane(s.position) : s.position;
    att.points.push_back({p.x(), p.y(), p.z()});
    att.point_values.push_back(s.index());
  }
  return att;
}

// The cross-field settings shared by `field`, `blocks` and `mesh`, recorded in the report.
struct Field_settings
{
  double epsilon;
  CFQM::Boundary_condition boundary;
};

Field_settings field_settings(const Options& o, const Domain& d, json& report)
{
  const Field_settings fs = {o.epsilon ? *o.epsilon : mean_edge_length(d.mesh),
                             o.boundary == "weak" ? CFQM::Boundary_condition::WEAK : CFQM::Boundary_condition::STRONG};
  report["parameters"]["epsilon"] = fs.epsilon;
  report["parameters"]["boundary_condition"] = o.boundary;
  report["parameters"]["sharp_edge_angle_degrees"] = o.sharp_edge_angle;
  if(o.boundary_penalty > 0) report["parameters"]["boundary_penalty"] = o.boundary_penalty;
  return fs;
}

// `turn_scan`: the scan's turns and the kept one (field, blocks and mesh of a closed feature-free surface)
json turn_scan_json(const CFQM::internal::Turn_scan_result& ts, const std::string& criterion)
{
  json tj = {{"turns", ts.turns}, {"criterion", criterion}, {"applicable", ts.applicable}};
  if(ts.applicable) {
    tj["chosen_k"] = ts.chosen;
    tj["chosen_degrees"] = ts.degrees;
    tj["full_builds"] = ts.full_builds;
    json per = json::array();
    for(const auto& en : ts.entries) {
      json e = {{"k", en.k}, {"degrees", en.degrees}, {"limit_cycles", en.limit_cycles}, {"connections", en.connections}};
      if(en.built) { e["blocks"] = en.blocks; e["valid"] = en.valid; }
      per.push_back(e);
    }
    tj["entries"] = per;
  }
  return tj;
}

CFQM::Turn_scan_criterion turn_scan_criterion(const Options& o)
{
  return o.turn_scan_criterion == "trace" ? CFQM::Turn_scan_criterion::TRACE : CFQM::Turn_scan_criterion::BLOCKS;
}

// `cfqm mesh` on a surface: quad_mesh_surface() (a chart per block), then the outputs.
void run_surface_quad_meshing(const Options& o, Domain& d, json& report, json& timings, const Progress& progress,
                              Written_outputs& written)
{
  const Field_settings fs = field_settings(o, d, report);
  report["parameters"]["smoothing_iterations"] = o.smoothing_iterations;
  Mesh quads;
  auto np = QMP::target_edge_length(d.size)
              .coherence_length(fs.epsilon)
              .boundary_condition(fs.boundary)
              .max_newton_iterations(o.max_newton_iterations)
              .verbose(o.verbose)
              .newton_tolerance(o.newton_tolerance)
              .feature_angle(o.feature_angle)
              .sharp_edge_angle(o.sharp_edge_angle)
              .smoothing_iterations(o.smoothing_iterations)
              .finishing_sweeps(o.finishing_sweeps_given ? o.finishing_sweeps : CFQM::surface_finishing_sweeps_default)
              .turn_scan(o.turn_scan)
              .turn_scan_rescue(o.turn_scan_rescue)
              .turn_scan_criterion(turn_scan_criterion(o))
              .split_polygonal_blocks(!o.no_split_polygonal_blocks);
  report["parameters"]["finishing_sweeps"] = o.finishing_sweeps_given ? o.finishing_sweeps : CFQM::surface_finishing_sweeps_default;
  report["parameters"]["turn_scan"] = o.turn_scan;
  report["parameters"]["turn_scan_rescue"] = o.turn_scan_rescue;
  const CFQM::Surface_quad_mesh_result<Mesh> r = o.boundary_penalty > 0
    ? CFQM::quad_mesh_surface(d.mesh, quads, np.boundary_penalty(o.boundary_penalty))
    : CFQM::quad_mesh_surface(d.mesh, quads, np);

  report["cross_field"] = cross_field_json(r.cross_field);
  if(r.turn_scan.turns > 1) {
    report["turn_scan"] = turn_scan_json(r.turn_scan, o.turn_scan_criterion);
    if(r.turn_scan.applicable) {
      report["turn_scan"]["rescue"] = r.turn_scan_rescue;
      report["turn_scan"]["meshing_fallbacks"] = r.turn_scan_fallbacks;
      report["turn_scan"]["meshing_errors"] = r.turn_scan_errors;
    }
    timings["turn_scan"] = r.turn_scan_time;
  }
  report["singularities"] = singularities_json(r.singularities, &r.separatrices, d.frame);
  report["poincare_hopf"] = poincare_hopf_json(r.poincare_hopf);
  report["separatrices"] = separatrices_json(r.separatrices, r.decomposition, false);
  report["blocks"] = blocks_json(r.decomposition);
  report["quad_mesh"] = quad_mesh_json(quads, r);
  report["quad_mesh"]["charts"] = {{"blocks_refined", r.blocks.blocks_refined}, {"blocks_tutte", r.blocks.blocks_barycentric}};
  report["quad_mesh"]["quality_before_finishing"] = quality_json(r.summary_surface_winslow);
  report["quad_mesh"]["finishing_moves"] = r.blocks.finishing_moves;
  report_pipeline_stages(r, quads, ", one chart per block", timings, progress, [&]() {
    if(r.turn_scan.turns < 2) return;
    char kept[32];
    std::snprintf(kept, sizeof kept, "%g", r.turn_scan.degrees);
    progress(r.turn_scan.applicable ? std::string(r.turn_scan_rescue ? "rescue " : "") + "turn scan (" + std::to_string(r.turn_scan.turns) + " turns, meshed " + kept + " degrees)"
                                    : std::string("turn scan (not a closed surface without sharp edges: skipped)"),
             r.turn_scan_time);
  });
  warn_if_poincare_hopf_fails(o, r.poincare_hopf);
  if(!o.svg.empty())
    std::cerr << "cfqm: warning: --svg draws planar inputs only; no picture written for this surface\n";

  Stopwatch write_clock;
  const CFQM::IO::Mesh_attachments att =
    quad_mesh_attachments(quads, r.blocks.mesh.quad_block, r.blocks.quality, r.blocks.quality_tfi,
                          r.blocks.quality_winslow_parameter, r.singularities, d.frame);
  CFQM::IO::write_mesh(o.output, quads, att);
  written.files.push_back(o.output);
  timings["write"] = write_clock.seconds();
  progress("write " + o.output, write_clock.seconds());
}

// `cfqm mesh`: the whole planar pipeline in one call of the library, then the outputs.
void run_quad_meshing(const Options& o, Domain& d, const CFQM::Domain_analysis<Mesh>& analysis, json& report,
                      json& timings, const Progress& progress, Written_outputs& written)
{
  if(!d.planar) {
    run_surface_quad_meshing(o, d, report, timings, progress, written);
    return;
  }
  const Field_settings fs = field_settings(o, d, report);
  const double eps = fs.epsilon;
  const CFQM::Boundary_condition bc = fs.boundary;
  report["parameters"]["smoothing_iterations"] = o.smoothing_iterations;
  report["parameters"]["finishing_sweeps"] = o.finishing_sweeps;

  Mesh quads;
  auto np = QMP::target_edge_length(d.size)
              .coherence_length(eps)
              .boundary_condition(bc)
              .max_newton_iterations(o.max_newton_iterations)
              .verbose(o.verbose)
              .newton_tolerance(o.newton_tolerance)
              .feature_angle(o.feature_angle)
              .smoothing_iterations(o.smoothing_iterations)
              .finishing_sweeps(o.finishing_sweeps)
              .boundary_node_distance(o.boundary_node_distance);
  const CFQM::Quad_mesh_result<Mesh> r = o.boundary_penalty > 0
    ? CFQM::quad_mesh_planar_domain(d.mesh, quads, np.boundary_penalty(o.boundary_penalty))
    : CFQM::quad_mesh_planar_domain(d.mesh, quads, np);

  report["cross_field"] = cross_field_json(r.cross_field);
  report["singularities"] = singularities_json(r.singularities, &r.separatrices, d.frame);
  report["poincare_hopf"] = poincare_hopf_json(r.poincare_hopf);
  report["separatrices"] = separatrices_json(r.separatrices, r.decomposition, false);
  report["blocks"] = blocks_json(r.decomposition);
  report["quad_mesh"] = quad_mesh_json(quads, r);
  report["quad_mesh"]["boundary_node_singularities"] = r.boundary_node_singularities;
  report["quad_mesh"]["boundary_curves_refined"] = r.subdivision.curves_refined;
  report_pipeline_stages(r, quads, "", timings, progress);
  warn_if_poincare_hopf_fails(o, r.poincare_hopf);

  Stopwatch write_clock;
  const CFQM::IO::Mesh_attachments att =
    quad_mesh_attachments(quads, r.quad_block, r.quality, r.quality_tfi, r.quality_winslow, r.singularities, d.frame);
  if(!o.svg.empty()) {
    CFQM::IO::Svg_picture svg;
    std::size_t i = 0;
    for(Face f : quads.faces()) {
      std::vector<Point_3> corners;
      for(Vertex v : CGAL::vertices_around_face(quads.halfedge(f), quads)) corners.push_back(quads.point(v));
      svg.add_polygon(corners, r.quad_block[i++], "quads (shaded by block)");
    }
    svg.add_boundary(quads);
    for(const auto& iv : r.irregular_vertices)
      if(!iv.on_boundary) {
        const Point_3& p = quads.point(Vertex(Mesh::size_type(iv.vertex)));
        svg.add_marked_point(p.x(), p.y(), "irregular vertex, valence " + std::to_string(iv.valence),
                             iv.valence < 4 ? "#d7301f" : "#2c7fb8");
      }
    svg.add_corners(d.mesh, analysis.corners);
    svg.save(o.svg);
    written.files.push_back(o.svg);
  }
  if(d.frame) CFQM::transform_from_plane(quads, *d.frame);
  CFQM::IO::write_mesh(o.output, quads, att);
  written.files.push_back(o.output);
  timings["write"] = write_clock.seconds();
  progress("write " + o.output, write_clock.seconds());
}

int run(const Options& o, json& report, Written_outputs& written)
{
  const Progress progress(o.quiet);
  Stopwatch total;
  json timings = json::object();

  const std::string out_ext = lowercase_extension(o.output);
  if(out_ext != "msh" && out_ext != "vtk" && out_ext != "off" && out_ext != "obj")
    throw Usage_error(o.output + ": unknown output extension '." + out_ext + "' (expected .msh, .vtk, .off or .obj)");

  report["parameters"]["feature_angle_degrees"] = o.feature_angle;
  Domain d = load_domain(o, report, progress, timings);

  const CFQM::Domain_analysis<Mesh> analysis =
    CFQM::analyze_domain(d.mesh, QMP::feature_angle(o.feature_angle));
  report["input"] = analysis_json(o, d, analysis);
  if(o.stage == Stage::MESH && d.from_polygon) {
    json cut = json::array();
    for(const auto& c : d.cut_corners)
      cut.push_back({{"position", {c[0], c[1]}}, {"angle_degrees", c[2]}, {"depth", d.cut_depth}});
    report["input"]["cut_corners"] = cut;
  }
  // `mesh` on a planar domain meshes each connected component on its own (quad_mesh_planar_domain()) and
  // `triangulate` just writes the triangulation (the sweep's quadcheck reference for a .poly); field and
  // blocks, and every stage on a surface, compute one field on one connected mesh
  if(analysis.connected_components != 1 &&
     !((o.stage == Stage::MESH || o.stage == Stage::TRIANGULATE) && d.planar))
    throw CFQM::Invalid_input(o.input + ": the mesh has " + std::to_string(analysis.connected_components) +
                              " connected components; give one component at a time" +
                              (d.planar ? " (cfqm mesh meshes each component of a planar domain, cfqm triangulate accepts them)" : ""));

  if(o.stage == Stage::MESH) {
    if(o.turn_scan > 0 && d.planar) std::cerr << "cfqm: warning: --turn-scan applies to surfaces only; ignored\n";
    run_quad_meshing(o, d, analysis, report, timings, progress, written);
    timings["total"] = total.seconds();
    report["timings_seconds"] = timings;
    report["peak_memory_bytes"] = peak_memory_bytes();
    return 0;
  }

  std::optional<Field_data> field;
  if(o.stage >= Stage::FIELD) {
    field.emplace();
    field->cross = d.mesh.add_property_map<Edge, std::complex<double> >("e:cross_field").first;
    const Field_settings fs = field_settings(o, d, report);
    const double eps = fs.epsilon;
    const CFQM::Boundary_condition bc = fs.boundary;

    Stopwatch field_clock;
    auto np = QMP::coherence_length(eps)
                .boundary_condition(bc)
                .max_newton_iterations(o.max_newton_iterations)
                .verbose(o.verbose)
                .newton_tolerance(o.newton_tolerance)
                .sharp_edge_angle(o.sharp_edge_angle);
    const CFQM::Cross_field_result r = o.boundary_penalty > 0
      ? CFQM::compute_cross_field(d.mesh, field->cross, np.boundary_penalty(o.boundary_penalty))
      : CFQM::compute_cross_field(d.mesh, field->cross, np);
    timings["cross_field"] = field_clock.seconds();
    report["cross_field"] = cross_field_json(r);
    progress("cross field (" + std::to_string(r.newton_iterations) + " Newton steps)", field_clock.seconds());
    if(!r.converged)
      std::cerr << "cfqm: warning: the Newton iterations stopped at residual " << r.residual
                << " before reaching the tolerance " << o.newton_tolerance << "\n";

    if(o.turn_scan > 0) {
      Stopwatch scan_clock;
      const auto ts = CFQM::internal::scan_field_turns(
        d.mesh, field->cross, std::size_t(o.turn_scan),
        QMP::sharp_edge_angle(o.sharp_edge_angle).feature_angle(o.feature_angle)
          .split_polygonal_blocks(!o.no_split_polygonal_blocks), turn_scan_criterion(o));
      timings["turn_scan"] = scan_clock.seconds();
      report["turn_scan"] = turn_scan_json(ts, o.turn_scan_criterion);
      char kept[32];
      std::snprintf(kept, sizeof kept, "%g", ts.degrees);
      progress(ts.applicable ? "turn scan (" + std::to_string(ts.turns) + " turns, kept " + kept + " degrees)"
                             : std::string("turn scan (not a closed surface without sharp edges: skipped)"),
               scan_clock.seconds());
    }

    Stopwatch sing_clock;
    field->singularities = CFQM::detect_singularities(d.mesh, field->cross, QMP::feature_angle(o.feature_angle));
    timings["singularities"] = sing_clock.seconds();
    report["singularities"] = singularities_json(field->singularities, nullptr, d.frame);
    const CFQM::Poincare_hopf_check ph = CFQM::check_poincare_hopf(
      field->singularities, analysis.euler_characteristic, analysis.corner_index_quarters(),
      CFQM::boundary_turning_quarters(d.mesh, field->cross));
    report["poincare_hopf"] = poincare_hopf_json(ph);
    progress("singularities (" + std::to_string(field->singularities.size()) + ")", sing_clock.seconds());
    warn_if_poincare_hopf_fails(o, ph);
  }

  std::optional<Blocks_data> blocks;
  if(o.stage >= Stage::BLOCKS) {
    blocks.emplace();
    Stopwatch sep_clock;
    blocks->separatrices = CFQM::trace_separatrices(d.mesh, field->cross, field->singularities, analysis.corners,
                                                    QMP::sharp_edge_angle(o.sharp_edge_angle).feature_angle(o.feature_angle)
                                                      .boundary_node_distance(o.boundary_node_distance));
    timings["separatrices"] = sep_clock.seconds();
    progress("separatrices (" + std::to_string(blocks->separatrices.traced) + " traced)", sep_clock.seconds());
    Stopwatch block_clock;
    blocks->decomposition = CFQM::build_block_decomposition(d.mesh, blocks->separatrices, field->singularities,
                                                            analysis.corners, QMP::sharp_edge_angle(o.sharp_edge_angle).feature_angle(o.feature_angle)
                                                      .boundary_node_distance(o.boundary_node_distance)
                                                      .split_polygonal_blocks(!o.no_split_polygonal_blocks));
    CFQM::retry_with_boundary_nodes(d.mesh, field->cross, field->singularities, analysis.corners, blocks->separatrices,
                                    blocks->decomposition, QMP::sharp_edge_angle(o.sharp_edge_angle).feature_angle(o.feature_angle)
                                                      .boundary_node_distance(o.boundary_node_distance));
    for(const std::string& w : blocks->separatrices.warnings) std::cerr << "cfqm: warning: " << w << "\n";
    report["singularities"] = singularities_json(field->singularities, &blocks->separatrices, d.frame);
    const auto& bd = blocks->decomposition;
    timings["blocks"] = block_clock.seconds();
    progress("blocks (" + std::to_string(bd.blocks.size()) + ")", block_clock.seconds());
    report["separatrices"] = separatrices_json(blocks->separatrices, bd, true);
    report["blocks"] = blocks_json(bd);
    if(bd.valid)
    {
      // chords and T-junction relations (internal/chords.h): curves forced to 0 segments mean `mesh` cannot succeed
      const auto chords = CFQM::internal::analyze_chords(bd);
      report["blocks"]["chords"] = {{"count", chords.chord_curves.size()}, {"t_junction_relations", chords.relations.size()},
                                    {"curves_forced_to_zero", chords.forced_zero_curves}};
    }
    if(!bd.valid) {
      if(!o.allow_invalid_blocks)
        throw std::runtime_error(o.input + ": invalid block decomposition: " + bd.message +
                                 " (--allow-invalid-blocks writes it anyway)");
      std::cerr << "cfqm: WARNING: invalid block decomposition of " << o.input << ": " << bd.message << "\n";
    }
  }

  Stopwatch write_clock;
  write_outputs(o, d, analysis, field ? &*field : nullptr, blocks ? &*blocks : nullptr, written);
  timings["write"] = write_clock.seconds();
  progress("write " + o.output, write_clock.seconds());

  timings["total"] = total.seconds();
  report["timings_seconds"] = timings;
  report["peak_memory_bytes"] = peak_memory_bytes();
  return 0;
}

void write_report(const std::string& file, const json& report)
{
  CFQM::IO::write_file_atomically(file, [&](std::ostream& os) { os << report.dump(2) << "\n"; });
}

} // namespace

int main(int argc, char** argv)
{
  Options o;
  json report = json::object();
  Written_outputs written;
  try {
    if(!parse_command_line(argc, argv, o)) return 0;
    run(o, report, written);
    if(!o.report.empty()) write_report(o.report, report);
    return 0;
  } catch(const std::exception& e) {
    written.remove_all();
    std::cerr << "cfqm: error: " << e.what() << std::endl;
    if(!o.report.empty()) {
      try {
        write_report(o.report, json{{"error", {{"message", e.what()}}}});
      } catch(const std::exception&) {
      }
    }
    return 1;
  }
}
