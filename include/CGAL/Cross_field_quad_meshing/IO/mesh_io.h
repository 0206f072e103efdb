// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_IO_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_IO_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/IO/atomic_file.h>
#include <CGAL/Cross_field_quad_meshing/IO/Mesh_attachments.h>
#include <CGAL/Cross_field_quad_meshing/IO/fem_meshes.h>
#include <CGAL/Cross_field_quad_meshing/IO/msh.h>
#include <CGAL/Cross_field_quad_meshing/IO/poly.h>
#include <CGAL/Cross_field_quad_meshing/IO/vtk.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/boost/graph/IO/OBJ.h>
#include <CGAL/boost/graph/IO/OFF.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/number_utils.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {
namespace internal {
namespace soup {

// ".OFF" -> "off"; "" when there is no extension
inline std::string lower_extension(const std::string& filename)
{
  std::string e = std::filesystem::path(filename).extension().string();
  if(!e.empty() && e[0] == '.') e.erase(0, 1);
  for(char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

[[noreturn]] inline void fail(const std::string& file, const std::string& msg, std::size_t line = 0)
{
  throw Invalid_input(Cross_field_quad_meshing::internal::located_message(file, line, msg));
}

// true if the file has nothing but white space
inline bool is_blank_file(const std::string& filename)
{
  std::ifstream is(filename, std::ios::in | std::ios::binary);
  char c;
  while(is.get(c))
    if(!std::isspace(static_cast<unsigned char>(c))) return false;
  return true;
}

// Lines of a text file, '#' comments removed, split into tokens (blank lines kept as empty).
inline std::vector<std::vector<std::string> > tokenized_lines(const std::string& filename)
{
  std::vector<std::vector<std::string> > lines;
  std::ifstream is(filename, std::ios::in | std::ios::binary);
  std::string s;
  while(std::getline(is, s))
  {
    const std::size_t hash = s.find('#');
    if(hash != std::string::npos) s.erase(hash);
    std::istringstream ls(s);
    std::vector<std::string> t;
    std::string w;
    while(ls >> w) t.push_back(w);
    lines.push_back(t);
  }
  return lines;
}

inline bool parse_long(const std::string& t, long long& v)
{
  char* end = nullptr;
  v = std::strtoll(t.c_str(), &end, 10);
  return end != t.c_str() && *end == '\0';
}

inline bool parse_double(const std::string& t, double& v)
{
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0';
}

// Counts announced by an ASCII OFF header; false if the header is not a plain (C/N/ST)OFF one.
inline bool off_header_counts(const std::string& filename, long long& nv, long long& nf)
{
  const auto lines = tokenized_lines(filename);
  std::vector<std::string> tokens;
  for(const auto& l : lines)
  {
    tokens.insert(tokens.end(), l.begin(), l.end());
    if(tokens.size() >= 4) break;
  }
  if(tokens.size() < 3) return false;
  const std::string& key = tokens[0];
  if(key.size() < 3 || key.compare(key.size() - 3, 3, "OFF") != 0 || key.find('4') != std::string::npos
     || key.find('n') != std::string::npos)
    return false;
  if(tokens[1] == "BINARY") return false;
  return parse_long(tokens[1], nv) && parse_long(tokens[2], nf);
}

// Our own reading of an ASCII OFF file that CGAL refused, to say what is wrong. Empty if nothing found.
inline std::string diagnose_off(const std::string& filename, std::size_t& line_out)
{
  const auto lines = tokenized_lines(filename);
  std::size_t i = 0;
  auto next_nonempty = [&]() -> const std::vector<std::string>* {
    while(i < lines.size() && lines[i].empty()) ++i;
    return i < lines.size() ? &lines[i++] : nullptr;
  };
  const std::vector<std::string>* l = next_nonempty();
  if(!l) return "";
  std::vector<std::string> header = *l;
  const std::string& key = header[0];
  if(key.size() < 3 || key.compare(key.size() - 3, 3, "OFF") != 0)
  {
    line_out = i;
    return "not an OFF file (the first word is '" + key.substr(0, 40) + "', expected OFF)";
  }
  if(key.find('4') != std::string::npos || key.find('n') != std::string::npos
     || (header.size() > 1 && header[1] == "BINARY"))
    return "";
  header.erase(header.begin());
  if(header.empty())
  {
    l = next_nonempty();
    if(!l) { line_out = i; return "truncated file: no vertex and face counts after the OFF header"; }
    header = *l;
  }
  long long nv = 0, nf = 0;
  if(header.size() < 2 || !parse_long(header[0], nv) || !parse_long(header[1], nf) || nv < 0 || nf < 0)
  {
    line_out = i;
    return "cannot parse the OFF counts line (expected '#vertices #faces #edges')";
  }
  for(long long v = 0; v < nv; ++v)
  {
    l = next_nonempty();
    if(!l)
      return "truncated file: the header announces " + std::to_string(nv) + " vertices, found " + std::to_string(v);
    line_out = i;
    if(l->size() < 3)
      return "vertex " + std::to_string(v) + " has " + std::to_string(l->size()) + " coordinates, expected 3";
    for(std::size_t k = 0; k < 3; ++k)
    {
      double x;
      if(!parse_double((*l)[k], x)) return "vertex " + std::to_string(v) + ": non-numeric coordinate '" + (*l)[k] + "'";
      if(!std::isfinite(x)) return "vertex " + std::to_string(v) + " has a non-finite coordinate '" + (*l)[k] + "'";
    }
  }
  for(long long f = 0; f < nf; ++f)
  {
    l = next_nonempty();
    line_out = 0;
    if(!l)
      return "truncated file: the header announces " + std::to_string(nf) + " faces, found " + std::to_string(f);
    line_out = i;
    long long k = 0;
    if(!parse_long((*l)[0], k) || k < 0)
      return "face " + std::to_string(f) + ": non-numeric vertex count '" + (*l)[0] + "'";
    if(static_cast<long long>(l->size()) < k + 1)
      return "face " + std::to_string(f) + " announces " + std::to_string(k) + " vertices, found "
             + std::to_string(l->size() - 1);
    for(long long j = 1; j <= k; ++j)
    {
      long long v;
      if(!parse_long((*l)[static_cast<std::size_t>(j)], v))
        return "face " + std::to_string(f) + ": non-numeric vertex index '" + (*l)[static_cast<std::size_t>(j)] + "'";
      if(v < 0 || v >= nv)
        return "face " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", out of range 0.."
               + std::to_string(nv - 1);
    }
  }
  line_out = 0;
  return "";
}

// Same for OBJ ("v x y z", "f a b c" with a/b/c forms and negative indices).
inline std::string diagnose_obj(const std::string& filename, std::size_t& line_out)
{
  const auto lines = tokenized_lines(filename);
  long long nv = 0, nf = 0;
  for(std::size_t i = 0; i < lines.size(); ++i)
  {
    const auto& l = lines[i];
    line_out = i + 1;
    if(l.empty()) continue;
    if(l[0] == "v")
    {
      ++nv;
      if(l.size() < 4) return "vertex " + std::to_string(nv) + " has " + std::to_string(l.size() - 1) + " coordinates, expected 3";
      for(std::size_t k = 1; k < 4; ++k)
      {
        double x;
        if(!parse_double(l[k], x)) return "vertex " + std::to_string(nv) + ": non-numeric coordinate '" + l[k] + "'";
        if(!std::isfinite(x)) return "vertex " + std::to_string(nv) + " has a non-finite coordinate '" + l[k] + "'";
      }
    }
    else if(l[0] == "f")
    {
      ++nf;
      for(std::size_t k = 1; k < l.size(); ++k)
      {
        const std::string idx = l[k].substr(0, l[k].find('/'));
        long long v;
        if(!parse_long(idx, v)) return "face " + std::to_string(nf) + ": non-numeric vertex index '" + l[k] + "'";
        const long long resolved = v < 0 ? nv + 1 + v : v;
        if(resolved < 1 || resolved > nv)
          return "face " + std::to_string(nf) + " uses vertex " + std::to_string(v) + ", out of range 1.."
                 + std::to_string(nv) + " (vertices defined so far)";
      }
    }
  }
  line_out = 0;
  return "";
}

// How elements are named in messages: "vertex 12" (0- or 1-based) or "node <tag>".
struct Labels
{
  std::string vertex_word = "vertex";
  std::string face_word = "face";
  std::size_t base = 0;
  const std::vector<std::size_t>* vertex_tags = nullptr;
  const std::vector<std::size_t>* face_tags = nullptr;

  std::string vertex(std::size_t i) const
  {
    return vertex_word + " " + std::to_string(vertex_tags ? (*vertex_tags)[i] : i + base);
  }
  std::string face(std::size_t i) const
  {
    return face_word + " " + std::to_string(face_tags ? (*face_tags)[i] : i + base);
  }
};

// Union-find over 0..n-1.
struct Union_find
{
  std::vector<std::size_t> parent;
  explicit Union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t(0)); }
  std::size_t find(std::size_t x)
  {
    while(parent[x] != x) { parent[x] = parent[parent[x]]; x = parent[x]; }
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

typedef std::array<double, 3> P3;

inline P3 sub(const P3& a, const P3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline P3 cross(const P3& a, const P3& b)
{
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline double norm(const P3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// Ear clipping of a simple polygon, projected on the plane orthogonal to its Newell normal's
// dominant axis. Falls back to a fan if no ear is found (self-intersecting polygon).
inline std::vector<std::array<std::size_t, 3> > triangulate_polygon(const std::vector<P3>& pts,
                                                                   const std::vector<std::size_t>& poly)
{
  const std::size_t n = poly.size();
  P3 normal = {{0, 0, 0}};
  for(std::size_t i = 0; i < n; ++i)
  {
    const P3& p = pts[poly[i]];
    const P3& q = pts[poly[(i + 1) % n]];
    normal[0] += (p[1] - q[1]) * (p[2] + q[2]);
    normal[1] += (p[2] - q[2]) * (p[0] + q[0]);
    normal[2] += (p[0] - q[0]) * (p[1] + q[1]);
  }
  int axis = 0;
  for(int k = 1; k < 3; ++k)
    if(std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const double sign = normal[axis] >= 0 ? 1. : -1.;
  auto uv = [&](std::size_t i) { return std::array<double, 2>{{pts[poly[i]][u], sign * pts[poly[i]][w]}}; };
  auto orient = [](const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), std::size_t(0));
  std::vector<std::array<std::size_t, 3> > out;
  while(ring.size() > 3)
  {
    bool clipped = false;
    for(std::size_t i = 0; i < ring.size() && !clipped; ++i)
    {
      const std::size_t ia = ring[(i + ring.size() - 1) % ring.size()], ib = ring[i], ic = ring[(i + 1) % ring.size()];
      const auto a = uv(ia), b = uv(ib), c = uv(ic);
      if(orient(a, b, c) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for(std::size_t j : ring)
      {
        if(j == ia || j == ib || j == ic) continue;
        const auto p = uv(j);
        if(orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0) { empty = false; break; }
      }
      if(!empty) continue;
      out.push_back({{poly[ia], poly[ib], poly[ic]}});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if(!clipped)
    {
      for(std::size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({{poly[ring[0]], poly[ring[i]], poly[ring[i + 1]]}});
      return out;
    }
  }
  out.push_back({{poly[ring[0]], poly[ring[1]], poly[ring[2]]}});
  return out;
}

// Result of the topological checks: empty message when the soup is a valid connected manifold.
struct Topology_check
{
  std::string error;
  bool consistent_orientation = true;
};

// Checks non-manifold edges and vertices and connected components of triangles (indices into a
// point array of size nv). `origin[t]` is the input face of triangle t.
inline Topology_check check_topology(std::size_t nv, const std::vector<std::array<std::size_t, 3> >& tris,
                                     const std::vector<std::size_t>& origin, const Labels& labels)
{
  Topology_check result;
  const std::size_t nt = tris.size();

  // every triangle side as (smaller end, larger end, triangle, forward?), sorted so that the uses of
  // one edge are adjacent
  struct Side { std::size_t a, b, t; bool forward; };
  std::vector<Side> sides;
  sides.reserve(3 * nt);
  for(std::size_t t = 0; t < nt; ++t)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      sides.push_back(Side{std::min(a, b), std::max(a, b), t, a < b});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.t < y.t);
  });
  Union_find components(nt);
  for(std::size_t i = 0; i < sides.size();)
  {
    std::size_t j = i + 1;
    while(j < sides.size() && sides[j].a == sides[i].a && sides[j].b == sides[i].b) ++j;
    if(j - i > 2)
    {
      result.error = "non-manifold edge between " + labels.vertex(sides[i].a) + " and " + labels.vertex(sides[i].b)
                     + ": shared by " + std::to_string(j - i) + " faces";
      return result;
    }
    if(j - i == 2)
    {
      // two triangles that share an edge must use it in opposite directions
      if(sides[i].forward == sides[i + 1].forward) result.consistent_orientation = false;
      components.unite(sides[i].t, sides[i + 1].t);
    }
    i = j;
  }

  // triangles around each vertex (compressed adjacency)
  std::vector<std::size_t> first(nv + 1, 0), around(3 * nt);
  for(const auto& t : tris) for(std::size_t v : t) ++first[v + 1];
  for(std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for(std::size_t t = 0; t < nt; ++t) for(std::size_t v : tris[t]) around[fill[v]++] = t;
  }
  // non-manifold vertices: the triangles around a vertex must form a single fan, i.e. be connected
  // through the edges at the vertex
  std::vector<std::size_t> local_parent;
  std::vector<std::pair<std::size_t, std::size_t> > other_end;  // (vertex at the other end, local triangle)
  for(std::size_t v = 0; v < nv; ++v)
  {
    const std::size_t n = first[v + 1] - first[v];
    if(n < 2) continue;
    local_parent.resize(n);
    std::iota(local_parent.begin(), local_parent.end(), std::size_t(0));
    auto find = [&](std::size_t x) {
      while(local_parent[x] != x) x = local_parent[x] = local_parent[local_parent[x]];
      return x;
    };
    other_end.clear();
    for(std::size_t i = 0; i < n; ++i)
      for(std::size_t w : tris[around[first[v] + i]])
        if(w != v) other_end.push_back(std::make_pair(w, i));
    std::sort(other_end.begin(), other_end.end());
    for(std::size_t i = 1; i < other_end.size(); ++i)
      if(other_end[i].first == other_end[i - 1].first)
        local_parent[find(other_end[i].second)] = find(other_end[i - 1].second);
    std::size_t fans = 0;
    for(std::size_t i = 0; i < n; ++i)
      if(find(i) == i) ++fans;
    if(fans > 1)
    {
      result.error = "non-manifold " + labels.vertex(v) + ": " + std::to_string(fans)
                     + " separate fans of faces meet there";
      return result;
    }
  }

  // connected components (through edges; with manifold vertices that is the same as through vertices)
  std::vector<std::size_t> root(nt);
  std::size_t ncomponents = 0;
  for(std::size_t t = 0; t < nt; ++t)
  {
    root[t] = components.find(t);
    if(root[t] == t) ++ncomponents;
  }
  if(ncomponents > 1)
  {
    // sizes in input faces (a triangulated polygon counts once)
    std::vector<std::pair<std::size_t, std::size_t> > face_of_component;  // (root, input face)
    for(std::size_t t = 0; t < nt; ++t) face_of_component.push_back(std::make_pair(root[t], origin[t]));
    std::sort(face_of_component.begin(), face_of_component.end());
    face_of_component.erase(std::unique(face_of_component.begin(), face_of_component.end()), face_of_component.end());
    std::vector<std::size_t> sizes;
    for(std::size_t i = 0; i < face_of_component.size(); ++i)
    {
      if(i == 0 || face_of_component[i].first != face_of_component[i - 1].first) sizes.push_back(0);
      ++sizes.back();
    }
    std::sort(sizes.rbegin(), sizes.rend());
    std::string list;
    for(std::size_t i = 0; i < sizes.size() && i < 6; ++i) list += (i ? ", " : "") + std::to_string(sizes[i]);
    if(sizes.size() > 6) list += ", ...";
    result.error = std::to_string(sizes.size()) + " connected components (sizes " + list
                   + " faces); split the mesh and process each component separately";
  }
  return result;
}

// Validates a polygon soup and builds `out`; throws Invalid_input naming `file` on any problem.
template <class TriangleMesh, class Point_3>
void build_mesh_from_soup(const std::string& file, const Labels& labels, const std::vector<Point_3>& in_points,
                          const std::vector<std::vector<std::size_t> >& in_faces, TriangleMesh& out,
                          std::vector<std::string>& warnings)
{
  const std::size_t nv = in_points.size(), nf = in_faces.size();
  if(nf == 0) fail(file, "the mesh is empty (no faces)");

  std::vector<P3> pts(nv);
  for(std::size_t v = 0; v < nv; ++v)
  {
    pts[v] = {{CGAL::to_double(in_points[v].x()), CGAL::to_double(in_points[v].y()), CGAL::to_double(in_points[v].z())}};
    if(!std::isfinite(pts[v][0]) || !std::isfinite(pts[v][1]) || !std::isfinite(pts[v][2]))
    {
      std::ostringstream c;
      c << pts[v][0] << ' ' << pts[v][1] << ' ' << pts[v][2];
      fail(file, labels.vertex(v) + " has a non-finite coordinate (" + c.str() + ")");
    }
  }
  for(std::size_t f = 0; f < nf; ++f)
  {
    const auto& face = in_faces[f];
    if(face.size() < 3)
      fail(file, labels.face(f) + " has only " + std::to_string(face.size()) + " vertices");
    for(std::size_t i = 0; i < face.size(); ++i)
    {
      if(face[i] >= nv)
        fail(file, labels.face(f) + " uses vertex index " + std::to_string(face[i] + labels.base) + ", out of range "
                   + std::to_string(labels.base) + ".." + std::to_string(nv + labels.base - 1));
      for(std::size_t j = 0; j < i; ++j)
        if(face[j] == face[i])
          fail(file, labels.face(f) + " uses " + labels.vertex(face[i]) + " twice");
    }
  }

  // bounding-box diagonal, for the relative area tolerance
  P3 lo = pts[in_faces[0][0]], hi = lo;
  for(const auto& face : in_faces)
    for(std::size_t v : face)
      for(int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], pts[v][k]); hi[k] = std::max(hi[k], pts[v][k]); }
  const double diag = norm(sub(hi, lo));
  // a triangle is degenerate when twice its area is below this fraction of diag^2
  constexpr double relative_area_tolerance = 1e-14;
  const double area_tolerance = relative_area_tolerance * diag * diag;

  // points with equal coordinates: representative = the first one (keeps input numbers for messages)
  std::vector<std::size_t> representative(nv);
  std::size_t merged = 0;
  {
    std::vector<bool> used(nv, false);
    for(const auto& face : in_faces) for(std::size_t v : face) used[v] = true;
    std::vector<std::size_t> order(nv);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return pts[a] != pts[b] ? pts[a] < pts[b] : a < b;
    });
    for(std::size_t i = 0; i < nv; ++i)
    {
      const std::size_t v = order[i];
      representative[v] = (i > 0 && pts[order[i - 1]] == pts[v]) ? representative[order[i - 1]] : v;
      if(representative[v] != v && used[v]) ++merged;
    }
  }

  std::size_t polygons = 0, largest = 0;
  auto triangulate = [&](bool merge, std::vector<std::array<std::size_t, 3> >& tris, std::vector<std::size_t>& origin) {
    tris.clear();
    origin.clear();
    polygons = 0;
    largest = 0;
    for(std::size_t f = 0; f < nf; ++f)
    {
      std::vector<std::size_t> face = in_faces[f];
      if(merge)
        for(std::size_t i = 0; i < face.size(); ++i)
        {
          const std::size_t r = representative[face[i]];
          for(std::size_t j = 0; j < i; ++j)
            if(face[j] == r)
              fail(file, labels.face(f) + " is degenerate: its corners " + labels.vertex(in_faces[f][j]) + " and "
                         + labels.vertex(in_faces[f][i]) + " are at the same position");
          face[i] = r;
        }
      if(face.size() == 3)
      {
        tris.push_back({{face[0], face[1], face[2]}});
        origin.push_back(f);
      }
      else
      {
        ++polygons;
        largest = std::max(largest, face.size());
        for(const auto& t : triangulate_polygon(pts, face)) { tris.push_back(t); origin.push_back(f); }
      }
    }
    for(std::size_t t = 0; t < tris.size(); ++t)
    {
      const P3 n = cross(sub(pts[tris[t][1]], pts[tris[t][0]]), sub(pts[tris[t][2]], pts[tris[t][0]]));
      if(!(norm(n) > area_tolerance))
        fail(file, labels.face(origin[t]) + (in_faces[origin[t]].size() > 3 ? " (after triangulation)" : "")
                   + " is degenerate (zero area)");
    }
  };

  std::vector<std::array<std::size_t, 3> > tris;
  std::vector<std::size_t> origin;
  triangulate(merged > 0, tris, origin);
  Topology_check topo = check_topology(nv, tris, origin, labels);
  bool kept_duplicates = false;
  if(!topo.error.empty() && merged > 0)
  {
    // merging coincident vertices may glue parts that the input keeps apart: try without it
    std::vector<std::array<std::size_t, 3> > tris2;
    std::vector<std::size_t> origin2;
    triangulate(false, tris2, origin2);
    Topology_check topo2 = check_topology(nv, tris2, origin2, labels);
    if(topo2.error.empty())
    {
      tris.swap(tris2);
      origin.swap(origin2);
      topo = topo2;
      kept_duplicates = true;
    }
  }
  if(!topo.error.empty()) fail(file, topo.error);
  if(merged > 0)
  {
    if(kept_duplicates)
      warnings.push_back(file + ": " + std::to_string(merged) + " vertices have the same position as another vertex;"
                         " kept distinct, because merging them would make the surface non-manifold or split");
    else
      warnings.push_back(file + ": merged " + std::to_string(merged) + " duplicated vertices (same coordinates)");
  }
  if(polygons > 0)
    warnings.push_back(file + ": triangulated " + std::to_string(polygons) + " non-triangular faces (up to "
                       + std::to_string(largest) + " vertices) into triangles");

  // compact: keep the referenced vertices, in input order
  std::vector<std::size_t> new_index(nv, nv);
  std::vector<Point_3> points;
  for(const auto& t : tris)
    for(std::size_t v : t) new_index[v] = 0;
  for(std::size_t v = 0; v < nv; ++v)
    if(new_index[v] == 0) { new_index[v] = points.size(); points.push_back(in_points[v]); }
  std::size_t unused = 0;
  for(std::size_t v = 0; v < nv; ++v)
    if(new_index[v] == nv && (kept_duplicates || representative[v] == v)) ++unused;
  if(unused > 0)
    warnings.push_back(file + ": dropped " + std::to_string(unused) + " vertices that no face uses");
  std::vector<std::vector<std::size_t> > polys;
  polys.reserve(tris.size());
  for(const auto& t : tris) polys.push_back({new_index[t[0]], new_index[t[1]], new_index[t[2]]});

  if(!topo.consistent_orientation)
  {
    const std::vector<std::vector<std::size_t> > before = polys;
    const std::size_t n_before = points.size();
    if(!Polygon_mesh_processing::orient_polygon_soup(points, polys) || points.size() != n_before)
      fail(file, "the surface is not orientable (e.g. a Moebius strip)");
    std::size_t flipped = 0;
    std::vector<std::array<std::size_t, 3> > oriented;
    for(std::size_t t = 0; t < polys.size(); ++t)
    {
      if(polys[t] != before[t]) ++flipped;
      oriented.push_back({{polys[t][0], polys[t][1], polys[t][2]}});
    }
    if(!check_topology(points.size(), oriented, origin, labels).consistent_orientation)
      fail(file, "the face orientation is inconsistent and could not be fixed");
    warnings.push_back(file + ": the face orientation was inconsistent; reversed " + std::to_string(flipped)
                       + " of " + std::to_string(polys.size()) + " triangles");
  }

  // (the checks above are those of PMP::is_polygon_soup_a_polygon_mesh(), done once with messages)
  CGAL::clear(out);
  Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polys, out);
}

} // namespace soup
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief tells whether `filename` is a planar-domain file (Triangle `.poly`, see `read_poly()`), so that a
 * program can dispatch between `read_poly()` and `read_triangle_mesh()`.
 *
 * \tparam Kernel unused (kept so that calls can name the kernel they will read with)
 * \param filename a file name; only its extension is looked at (case-insensitive)
 * \return `true` for `.poly`
 */
template <class Kernel = void>
bool is_polygon_file(const std::string& filename)
{
  return internal::soup::lower_extension(filename) == "poly";
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads a triangulated surface (or planar triangulation) and checks that it is a single connected,
 * oriented, manifold triangle mesh.
 *
 * The format is chosen by the (case-insensitive) extension: `.msh` (Gmsh 2.2 or 4.1 ASCII, see
 * `read_msh()`), `.off`, `.obj`, `.ply`, `.stl` (read as a polygon soup with `CGAL::IO::read_polygon_soup()`),
 * `.mesh` (MFEM, see `read_mfem_mesh()`; its quadrilaterals are split into triangles) and `.xml` (DOLFIN, see
 * `read_dolfin_xml()`).
 * The soup is then validated; every error message names the file and, where it applies, the element
 * (vertices and faces are numbered from 0 in OFF/PLY/STL, from 1 in OBJ; `.msh` files use node and element tags):
 * - errors: missing or empty file, unknown extension, a file CGAL cannot parse ("cannot parse OFF
 *   (malformed or truncated)", made more precise for ASCII OFF and OBJ by a second look at the text: the line,
 *   a non-numeric or non-finite value, an index out of range, a truncated file), OFF vertex/face counts
 *   different from the header, non-finite coordinates, a face index out of range, a vertex repeated in a
 *   face, faces with fewer than 3 vertices, degenerate (zero-area, relative to the bounding-box diagonal)
 *   triangles, an edge shared by more than two faces, a non-manifold vertex (its faces form several fans),
 *   a non-orientable surface, more than one connected component ("N connected components (sizes ...);
 *   split the mesh": each component must be processed on its own), no faces at all;
 * - repaired with a warning: vertices with identical coordinates are merged (unless merging makes the
 *   surface non-manifold: they are then kept distinct), faces with more than 3 vertices are triangulated
 *   (ear clipping in their best-fit plane), an inconsistent orientation is fixed with
 *   `CGAL::Polygon_mesh_processing::orient_polygon_soup()`, unused vertices are dropped, and `.msh` elements
 *   of 2D/3D types other than triangles are ignored.
 *
 * \tparam TriangleMesh a model of `MutableFaceGraph` with an internal `vertex_point` property map whose
 *         value type is a 3D point of a CGAL kernel (e.g. `CGAL::Surface_mesh<K::Point_3>`)
 * \param filename the file to read
 * \param out the mesh, cleared first
 * \return the warnings (one line each, starting with the file name); empty if the input was clean
 * \throws Invalid_input with a one-line message naming the file and the problem.
 */
template <class TriangleMesh>
std::vector<std::string> read_triangle_mesh(const std::string& filename, TriangleMesh& out)
{
  typedef typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point_3;
  namespace S = internal::soup;

  const std::string ext = S::lower_extension(filename);
  if(ext == "poly")
    S::fail(filename, "is a planar domain (.poly), not a triangle mesh: read it with read_poly()");
  if(ext != "msh" && ext != "off" && ext != "obj" && ext != "ply" && ext != "stl" && ext != "mesh" && ext != "xml")
    S::fail(filename, ext.empty() ? std::string("no file extension (expected .msh, .off, .obj, .ply, .stl, .mesh or .xml)")
                                  : "unknown extension '." + ext + "' (expected .msh, .off, .obj, .ply, .stl, .mesh or .xml)");
  {
    std::error_code ec;
    if(!std::filesystem::exists(filename, ec)) S::fail(filename, "cannot open file (it does not exist)");
    if(std::filesystem::is_directory(filename, ec)) S::fail(filename, "cannot open file (it is a folder)");
    std::ifstream probe(filename);
    if(!probe) S::fail(filename, "cannot open file (unreadable)");
  }
  if(S::is_blank_file(filename)) S::fail(filename, "empty file");

  std::vector<std::string> warnings;
  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t> > faces;
  S::Labels labels;

  Msh_triangle_soup msh;
  if(ext == "msh")
  {
    msh = read_msh(filename);
    for(const auto& p : msh.points) points.push_back(Point_3(p[0], p[1], p[2]));
    for(const auto& t : msh.triangles) faces.push_back({t[0], t[1], t[2]});
    labels.vertex_word = "node";
    labels.face_word = "element";
    labels.vertex_tags = &msh.node_tags;
    labels.face_tags = &msh.element_tags;
    std::size_t other = 0;
    for(const auto& it : msh.ignored_elements)
      if(it.first != 1 && it.first != 8 && it.first != 15 && it.first != 26 && it.first != 27 && it.first != 28)
        other += it.second;  // not a point or a line
    if(other > 0)
      warnings.push_back(filename + ": ignored " + std::to_string(other) + " surface or volume elements that are not"
                         " 3-node triangles (element type 2)");
    if(faces.empty())
      S::fail(filename, "no triangles (element type 2) in $Elements");
  }
  else if(ext == "mesh" || ext == "xml")
  {
    const Fem_polygon_soup fem = ext == "mesh" ? read_mfem_mesh(filename) : read_dolfin_xml(filename);
    for(const auto& p : fem.points) points.push_back(Point_3(p[0], p[1], p[2]));
    faces = fem.faces;
    labels.face_word = "element";
  }
  else
  {
    const bool ok = CGAL::IO::read_polygon_soup(filename, points, faces, CGAL::parameters::verbose(false));
    std::string upper = ext;
    for(char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if(!ok)
    {
      std::size_t line = 0;
      std::string why;
      if(ext == "off") why = S::diagnose_off(filename, line);
      else if(ext == "obj") why = S::diagnose_obj(filename, line);
      if(why.empty()) why = "cannot parse " + upper + " (malformed or truncated)";
      else why = "cannot parse " + upper + ": " + why;
      S::fail(filename, why, line);
    }
    if(ext == "off")
    {
      long long nv = 0, nf = 0;
      if(S::off_header_counts(filename, nv, nf)
         && (nv != static_cast<long long>(points.size()) || nf != static_cast<long long>(faces.size())))
        S::fail(filename, "the OFF header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf)
                          + " faces, but " + std::to_string(points.size()) + " and " + std::to_string(faces.size())
                          + " were read");
    }
    if(ext == "obj") labels.base = 1;
    if(faces.empty())
      S::fail(filename, ext == "stl" ? std::string("no faces read (malformed or truncated STL?)")
                                     : std::string("the mesh is empty (no faces)"));
  }
  S::build_mesh_from_soup(filename, labels, points, faces, out, warnings);
  return warnings;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a polygon mesh, choosing the format by the (case-insensitive) extension of `filename`.
 *
 * - `.msh`: Gmsh 4.1 ASCII with the face entities and the face/vertex data of `a` (see `write_msh()`);
 *   faces must be triangles or quads;
 * - `.vtk`: legacy VTK ASCII with all of `a`, polylines and points included (see `write_vtk()`);
 * - `.off`, `.obj`: through `CGAL::IO::write_OFF()` / `CGAL::IO::write_OBJ()` with 17 significant
 *   digits; `a` is ignored.
 *
 * The file is written to a temporary file in the same folder and renamed at the end
 * (`write_file_atomically()`), so a failed write leaves nothing behind. An unknown extension or an
 * attachment array of the wrong size is reported before anything is written.
 *
 * \tparam PolygonMesh a model of `FaceListGraph` with an internal `vertex_point` property map
 * \param filename the output file
 * \param m the mesh
 * \param a the optional data to write with it
 * \throws Invalid_input naming `filename` and the problem.
 */
template <class PolygonMesh>
void write_mesh(const std::string& filename, const PolygonMesh& m, const Mesh_attachments& a = Mesh_attachments())
{
  namespace S = internal::soup;
  const std::string ext = S::lower_extension(filename);
  if(ext != "msh" && ext != "vtk" && ext != "off" && ext != "obj")
    S::fail(filename, ext.empty() ? std::string("no file extension (expected .msh, .vtk, .off or .obj)")
                                  : "unknown extension '." + ext + "' (expected .msh, .vtk, .off or .obj)");
  if(ext == "msh" || ext == "vtk")
  {
    const internal::Flat_polygon_mesh flat = internal::flatten_polygon_mesh(m);
    try  // before anything is written
    {
      if(ext == "msh")
        internal::msh::check_writable_as_msh(flat, a);
      else
        internal::check_attachment_sizes(a, flat.points.size(), flat.faces.size());
    }
    catch(const Invalid_input& e)
    {
      S::fail(filename, e.what());
    }
    if(ext == "msh")
      write_file_atomically(filename, [&](std::ostream& os) { internal::msh::write_flat_msh(os, flat, a); });
    else
      write_file_atomically(filename, [&](std::ostream& os) { internal::vtk::write_flat_vtk(os, flat, a); });
    return;
  }
  write_file_atomically(filename, [&](std::ostream& os) {
    const bool ok = (ext == "off") ? CGAL::IO::write_OFF(os, m, CGAL::parameters::stream_precision(17))
                                   : CGAL::IO::write_OBJ(os, m, CGAL::parameters::stream_precision(17));
    if(!ok) throw Invalid_input("cannot write: CGAL::IO::write_" + std::string(ext == "off" ? "OFF" : "OBJ") + " failed");
  });
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_IO_H
