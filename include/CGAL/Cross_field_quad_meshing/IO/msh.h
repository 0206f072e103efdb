// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_MSH_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_MSH_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/IO/atomic_file.h>
#include <CGAL/Cross_field_quad_meshing/IO/Mesh_attachments.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief the triangles of a Gmsh `.msh` file, as read by `read_msh()`.
 *
 * Nodes are sorted by increasing node tag; `triangles` index into `points`.
 */
struct Msh_triangle_soup
{
  std::vector<std::array<double, 3> > points;         ///< node coordinates, by increasing node tag
  std::vector<std::size_t> node_tags;                  ///< the Gmsh tag of each point
  std::vector<std::array<std::size_t, 3> > triangles;  ///< triangles (element type 2), indices into `points`
  std::vector<std::size_t> element_tags;               ///< the Gmsh tag of each triangle
  std::vector<int> entity_tags;                        ///< the geometric entity (4.1) or elementary tag (2.2) of each triangle
  std::map<int, std::size_t> ignored_elements;         ///< number of elements of each other type (points, lines, quads, ...)
  std::string version;                                 ///< "2.2" or "4.1"
};

namespace internal {
namespace msh {

// Line-by-line reader of an ASCII .msh file, with line numbers for messages.
// (Also the line reader of IO/fem_meshes.h, with `hash_comments`: text from '#' to the end of a line is ignored.)
class Reader
{
public:
  Reader(std::istream& is, const std::string& name, bool hash_comments = false)
    : m_is(is), m_name(name), m_hash_comments(hash_comments) {}

  // next non-blank line split into tokens; false at end of input
  bool next(std::vector<std::string>& tokens)
  {
    std::string s;
    while(std::getline(m_is, s))
    {
      ++m_line;
      if(!s.empty() && s.back() == '\r') s.pop_back();
      if(m_hash_comments && s.find('#') != std::string::npos) s.erase(s.find('#'));
      tokens.clear();
      std::istringstream ls(s);
      std::string t;
      while(ls >> t) tokens.push_back(t);
      if(!tokens.empty()) return true;
    }
    return false;
  }

  void expect(std::vector<std::string>& tokens, const std::string& section)
  {
    if(!next(tokens))
      fail("truncated file: end of file reached inside " + section);
  }

  [[noreturn]] void fail(const std::string& msg) const
  {
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(m_name, m_line, msg));
  }
  [[noreturn]] void fail_no_line(const std::string& msg) const
  {
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(m_name, 0, msg));
  }

  long long integer(const std::string& t, const std::string& section) const
  {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if(end == t.c_str() || *end != '\0' || errno == ERANGE)
      fail("non-numeric value '" + t + "' in " + section + " (expected an integer)");
    return v;
  }

  double real(const std::string& t, const std::string& section) const
  {
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if(end == t.c_str() || *end != '\0')
      fail("non-numeric value '" + t + "' in " + section);
    return v;
  }

  void need(const std::vector<std::string>& tokens, std::size_t n, const std::string& what) const
  {
    if(tokens.size() < n)
      fail(what + ": expected " + std::to_string(n) + " values, found " + std::to_string(tokens.size()));
  }

  // skips to the line "$End<name>"
  void skip_section(const std::string& name)
  {
    std::vector<std::string> t;
    while(next(t))
      if(t[0] == "$End" + name) return;
    fail("truncated file: missing $End" + name);
  }

  void expect_end(const std::string& name)
  {
    std::vector<std::string> t;
    if(!next(t)) fail("truncated file: missing $End" + name);
    if(t[0] != "$End" + name)
      fail("expected $End" + name + ", found '" + t[0] + "' (wrong count in the section header?)");
  }

  std::size_t line() const { return m_line; }

private:
  std::istream& m_is;
  std::string m_name;
  bool m_hash_comments = false;
  std::size_t m_line = 0;
};

struct Node_table
{
  std::vector<std::pair<long long, std::array<double, 3> > > nodes;  // (tag, xyz) in file order
};

inline void add_triangle(Reader& in, Msh_triangle_soup& soup, std::vector<long long>& raw_nodes,
                         long long element_tag, long long n0, long long n1, long long n2, int entity)
{
  if(element_tag <= 0) in.fail("element tag " + std::to_string(element_tag) + " is not positive");
  soup.element_tags.push_back(static_cast<std::size_t>(element_tag));
  soup.entity_tags.push_back(entity);
  raw_nodes.push_back(n0);
  raw_nodes.push_back(n1);
  raw_nodes.push_back(n2);
}

} // namespace msh
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads the triangles of a Gmsh `.msh` file (ASCII, format 2.2 or 4.1) from a stream.
 *
 * Only 3-node triangles (element type 2) are kept; other element types are counted in
 * `Msh_triangle_soup::ignored_elements` (by type). Node tags may be non-contiguous. Sections other than
 * `$MeshFormat`, `$Nodes` and `$Elements` are skipped. The triangles are not validated as a surface
 * here: `read_triangle_mesh()` does that.
 *
 * \param is the input stream
 * \param name the name used in error messages
 * \return the nodes and triangles
 * \throws Invalid_input with a one-line message naming `name`, the line and the problem: empty or truncated
 * input, binary `.msh` ("binary .msh is not supported, save as ASCII"), unsupported version, non-numeric
 * values, duplicate node tags, a triangle using an undefined node.
 */
inline Msh_triangle_soup read_msh(std::istream& is, const std::string& name)
{
  internal::msh::Reader in(is, name);
  Msh_triangle_soup soup;
  std::vector<std::string> t;
  if(!in.next(t))
    in.fail_no_line("empty file");
  if(t[0] != "$MeshFormat")
    in.fail("not a Gmsh .msh file: expected $MeshFormat, found '" + t[0].substr(0, 40) + "'");
  in.expect(t, "$MeshFormat");
  in.need(t, 3, "$MeshFormat");
  const std::string version = t[0];
  const long long file_type = in.integer(t[1], "$MeshFormat");
  if(file_type != 0)
    in.fail("binary .msh is not supported, save as ASCII");
  int major = 0;
  if(version.compare(0, 2, "2.") == 0)
    major = 2;
  else if(version == "4.1")
    major = 4;
  else
    in.fail("unsupported .msh version " + version + " (supported: 2.2 and 4.1 ASCII)");
  soup.version = (major == 2) ? "2.2" : "4.1";
  in.expect_end("MeshFormat");

  internal::msh::Node_table table;
  std::vector<long long> raw_nodes;  // 3 node tags per triangle
  bool have_nodes = false, have_elements = false;
  while(in.next(t))
  {
    const std::string& s = t[0];
    if(s == "$Nodes")
    {
      if(have_nodes) in.fail("second $Nodes section");
      have_nodes = true;
      const std::string sec = "$Nodes";
      in.expect(t, sec);
      if(major == 2)
      {
        const long long n = in.integer(t[0], sec);
        if(n < 0) in.fail("negative node count");
        table.nodes.reserve(static_cast<std::size_t>(n));
        for(long long i = 0; i < n; ++i)
        {
          in.expect(t, sec + " (expected " + std::to_string(n) + " nodes, found " + std::to_string(i) + ")");
          in.need(t, 4, "node line");
          table.nodes.push_back({in.integer(t[0], sec),
                                 {{in.real(t[1], sec), in.real(t[2], sec), in.real(t[3], sec)}}});
        }
      }
      else
      {
        in.need(t, 4, "$Nodes header");
        const long long nblocks = in.integer(t[0], sec);
        const long long n = in.integer(t[1], sec);
        if(nblocks < 0 || n < 0) in.fail("negative count in the $Nodes header");
        table.nodes.reserve(static_cast<std::size_t>(n));
        for(long long b = 0; b < nblocks; ++b)
        {
          in.expect(t, sec + " (entity block " + std::to_string(b + 1) + " of " + std::to_string(nblocks) + ")");
          in.need(t, 4, "node entity block header");
          const long long edim = in.integer(t[0], sec);
          const long long parametric = in.integer(t[2], sec);
          const long long count = in.integer(t[3], sec);
          if(count < 0) in.fail("negative node count in an entity block");
          const std::size_t ncoords = 3 + (parametric ? static_cast<std::size_t>(std::max(0LL, edim)) : 0);
          std::vector<long long> tags;
          tags.reserve(static_cast<std::size_t>(count));
          // the tags, possibly several per line
          while(static_cast<long long>(tags.size()) < count)
          {
            in.expect(t, sec + " (node tags of entity block " + std::to_string(b + 1) + ")");
            for(const std::string& tok : t)
            {
              if(static_cast<long long>(tags.size()) == count)
                in.fail("too many node tags in entity block " + std::to_string(b + 1));
              tags.push_back(in.integer(tok, sec));
            }
          }
          for(long long i = 0; i < count; ++i)
          {
            in.expect(t, sec + " (coordinates of entity block " + std::to_string(b + 1) + ")");
            in.need(t, ncoords, "node coordinate line");
            table.nodes.push_back({tags[static_cast<std::size_t>(i)],
                                   {{in.real(t[0], sec), in.real(t[1], sec), in.real(t[2], sec)}}});
          }
        }
        if(static_cast<long long>(table.nodes.size()) != n)
          in.fail("$Nodes header announces " + std::to_string(n) + " nodes, the blocks hold "
                  + std::to_string(table.nodes.size()));
      }
      in.expect_end("Nodes");
    }
    else if(s == "$Elements")
    {
      if(have_elements) in.fail("second $Elements section");
      have_elements = true;
      const std::string sec = "$Elements";
      in.expect(t, sec);
      if(major == 2)
      {
        const long long n = in.integer(t[0], sec);
        if(n < 0) in.fail("negative element count");
        for(long long i = 0; i < n; ++i)
        {
          in.expect(t, sec + " (expected " + std::to_string(n) + " elements, found " + std::to_string(i) + ")");
          in.need(t, 3, "element line");
          const long long tag = in.integer(t[0], sec);
          const long long type = in.integer(t[1], sec);
          const long long ntags = in.integer(t[2], sec);
          if(ntags < 0) in.fail("negative number of element tags");
          if(type != 2) { ++soup.ignored_elements[static_cast<int>(type)]; continue; }
          const std::size_t first = 3 + static_cast<std::size_t>(ntags);
          if(t.size() != first + 3)
            in.fail("triangle element " + std::to_string(tag) + " has " + std::to_string(t.size())
                    + " values, expected " + std::to_string(first + 3));
          const int entity = ntags >= 2 ? static_cast<int>(in.integer(t[4], sec))
                                        : (ntags == 1 ? static_cast<int>(in.integer(t[3], sec)) : 0);
          internal::msh::add_triangle(in, soup, raw_nodes, tag, in.integer(t[first], sec),
                                      in.integer(t[first + 1], sec), in.integer(t[first + 2], sec), entity);
        }
      }
      else
      {
        in.need(t, 4, "$Elements header");
        const long long nblocks = in.integer(t[0], sec);
        const long long n = in.integer(t[1], sec);
        if(nblocks < 0 || n < 0) in.fail("negative count in the $Elements header");
        long long total = 0;
        for(long long b = 0; b < nblocks; ++b)
        {
          in.expect(t, sec + " (entity block " + std::to_string(b + 1) + " of " + std::to_string(nblocks) + ")");
          in.need(t, 4, "element entity block header");
          const int entity = static_cast<int>(in.integer(t[1], sec));
          const long long type = in.integer(t[2], sec);
          const long long count = in.integer(t[3], sec);
          if(count < 0) in.fail("negative element count in an entity block");
          total += count;
          for(long long i = 0; i < count; ++i)
          {
            in.expect(t, sec + " (entity block " + std::to_string(b + 1) + ": expected " + std::to_string(count)
                         + " elements, found " + std::to_string(i) + ")");
            if(type != 2) { ++soup.ignored_elements[static_cast<int>(type)]; continue; }
            if(t.size() != 4)
              in.fail("triangle element line has " + std::to_string(t.size()) + " values, expected 4 (tag n1 n2 n3)");
            internal::msh::add_triangle(in, soup, raw_nodes, in.integer(t[0], sec), in.integer(t[1], sec),
                                        in.integer(t[2], sec), in.integer(t[3], sec), entity);
          }
        }
        if(total != n)
          in.fail("$Elements header announces " + std::to_string(n) + " elements, the blocks hold "
                  + std::to_string(total));
      }
      in.expect_end("Elements");
    }
    else if(s.size() > 1 && s[0] == '$' && s.compare(0, 4, "$End") != 0)
      in.skip_section(s.substr(1));
    else
      in.fail("unexpected '" + s.substr(0, 40) + "' outside of a section");
  }
  if(!have_nodes) in.fail_no_line("no $Nodes section");
  if(!have_elements) in.fail_no_line("no $Elements section");

  // nodes by increasing tag
  std::stable_sort(table.nodes.begin(), table.nodes.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::unordered_map<long long, std::size_t> index;
  index.reserve(table.nodes.size());
  for(std::size_t i = 0; i < table.nodes.size(); ++i)
  {
    if(table.nodes[i].first <= 0)
      in.fail_no_line("node tag " + std::to_string(table.nodes[i].first) + " is not positive");
    if(i > 0 && table.nodes[i].first == table.nodes[i - 1].first)
      in.fail_no_line("duplicate node tag " + std::to_string(table.nodes[i].first));
    index.emplace(table.nodes[i].first, i);
    soup.points.push_back(table.nodes[i].second);
    soup.node_tags.push_back(static_cast<std::size_t>(table.nodes[i].first));
  }
  soup.triangles.resize(soup.element_tags.size());
  for(std::size_t f = 0; f < soup.triangles.size(); ++f)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const long long tag = raw_nodes[3 * f + k];
      const auto it = index.find(tag);
      if(it == index.end())
        in.fail_no_line("element " + std::to_string(soup.element_tags[f]) + " uses node " + std::to_string(tag)
                        + ", which is not defined in $Nodes");
      soup.triangles[f][k] = it->second;
    }
  return soup;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads the triangles of a Gmsh `.msh` file (ASCII 2.2 or 4.1).
 *
 * \param filename the file to read
 * \return the nodes and triangles, see `read_msh(std::istream&, const std::string&)`
 * \throws Invalid_input naming the file (and the line) if it is missing, binary, or malformed.
 */
inline Msh_triangle_soup read_msh(const std::string& filename)
{
  std::ifstream is(filename, std::ios::in | std::ios::binary);
  if(!is)
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(filename, 0, "cannot open file (missing or unreadable)"));
  return read_msh(is, filename);
}

namespace internal {
namespace msh {

inline void put_real(std::ostream& os, double x)
{
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  os << buf;
}

inline std::string quoted(const std::string& s)
{
  std::string q = "\"";
  for(char c : s) q += (c == '"' || c == '\n' || c == '\r') ? '_' : c;
  return q + "\"";
}

template <class Values>
void write_data_view(std::ostream& os, const std::string& section, const std::string& name,
                     const std::size_t ncomponents, const std::size_t nentries, const Values& write_entries)
{
  os << "$" << section << "\n1\n" << quoted(name) << "\n1\n0\n3\n0\n" << ncomponents << "\n" << nentries << "\n";
  write_entries();
  os << "$End" << section << "\n";
}

// Throws Invalid_input (without file name) if the mesh or the attachments cannot be written as .msh.
inline void check_writable_as_msh(const Flat_polygon_mesh& m, const Mesh_attachments& a)
{
  check_attachment_sizes(a, m.points.size(), m.faces.size());
  for(std::size_t f = 0; f < m.faces.size(); ++f)
    if(m.faces[f].size() != 3 && m.faces[f].size() != 4)
      throw Invalid_input("face " + std::to_string(f) + " has " + std::to_string(m.faces[f].size())
                          + " vertices; .msh output supports triangles and quads only");
}

inline void write_flat_msh(std::ostream& os, const Flat_polygon_mesh& m, const Mesh_attachments& a)
{
  const std::size_t nv = m.points.size(), nf = m.faces.size();
  check_writable_as_msh(m, a);

  // surface entities: one per distinct tag; tags must be positive in Gmsh, so shift them if needed
  std::vector<int> face_entity(nf, 1);
  if(!a.face_entity.empty())
  {
    const int lowest = *std::min_element(a.face_entity.begin(), a.face_entity.end());
    const int shift = lowest <= 0 ? 1 - lowest : 0;
    for(std::size_t f = 0; f < nf; ++f) face_entity[f] = a.face_entity[f] + shift;
  }
  std::map<int, std::size_t> entity_rank;  // sorted tags -> 0..k-1
  for(int e : face_entity) entity_rank.emplace(e, 0);
  if(entity_rank.empty()) entity_rank.emplace(1, 0);  // a mesh without faces still needs a host for its nodes
  std::vector<int> entities;
  for(auto& er : entity_rank) { er.second = entities.size(); entities.push_back(er.first); }

  // each node belongs to the entity of its first face (isolated vertices: the first entity)
  std::vector<std::size_t> node_entity(nv, std::numeric_limits<std::size_t>::max());
  for(std::size_t f = 0; f < nf; ++f)
    for(std::size_t v : m.faces[f])
      if(node_entity[v] == std::numeric_limits<std::size_t>::max()) node_entity[v] = entity_rank[face_entity[f]];
  for(std::size_t& e : node_entity)
    if(e == std::numeric_limits<std::size_t>::max()) e = 0;

  const std::size_t ne = entities.size();
  std::vector<std::array<double, 6> > bbox(ne, {{ std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                                  std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                                  -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() }});
  auto grow = [&](std::size_t e, std::size_t v) {
    for(int k = 0; k < 3; ++k)
    {
      bbox[e][k] = std::min(bbox[e][k], m.points[v][k]);
      bbox[e][k + 3] = std::max(bbox[e][k + 3], m.points[v][k]);
    }
  };
  for(std::size_t f = 0; f < nf; ++f)
    for(std::size_t v : m.faces[f]) grow(entity_rank[face_entity[f]], v);
  for(std::size_t v = 0; v < nv; ++v) grow(node_entity[v], v);
  for(auto& b : bbox)
    if(b[0] > b[3]) b = {{0, 0, 0, 0, 0, 0}};

  os << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  os << "$Entities\n0 0 " << ne << " 0\n";
  for(std::size_t e = 0; e < ne; ++e)
  {
    os << entities[e];
    for(double x : bbox[e]) { os << ' '; put_real(os, x); }
    os << " 0 0\n";  // no physical tag, no bounding curve
  }
  os << "$EndEntities\n";

  // nodes: tag = position in vertices(m) + 1, grouped by entity
  std::vector<std::vector<std::size_t> > nodes_of(ne);
  for(std::size_t v = 0; v < nv; ++v) nodes_of[node_entity[v]].push_back(v);
  std::size_t node_blocks = 0;
  for(const auto& b : nodes_of) if(!b.empty()) ++node_blocks;
  os << "$Nodes\n" << node_blocks << ' ' << nv << ' ' << (nv ? 1 : 0) << ' ' << nv << "\n";
  for(std::size_t e = 0; e < ne; ++e)
  {
    if(nodes_of[e].empty()) continue;
    os << "2 " << entities[e] << " 0 " << nodes_of[e].size() << "\n";
    for(std::size_t v : nodes_of[e]) os << v + 1 << "\n";
    for(std::size_t v : nodes_of[e])
    {
      put_real(os, m.points[v][0]); os << ' ';
      put_real(os, m.points[v][1]); os << ' ';
      put_real(os, m.points[v][2]); os << "\n";
    }
  }
  os << "$EndNodes\n";

  // elements: tag = position in faces(m) + 1, one block per (entity, type)
  std::vector<std::array<std::vector<std::size_t>, 2> > faces_of(ne);
  for(std::size_t f = 0; f < nf; ++f)
    faces_of[entity_rank[face_entity[f]]][m.faces[f].size() == 3 ? 0 : 1].push_back(f);
  std::size_t element_blocks = 0;
  for(const auto& b : faces_of) element_blocks += (b[0].empty() ? 0 : 1) + (b[1].empty() ? 0 : 1);
  os << "$Elements\n" << element_blocks << ' ' << nf << ' ' << (nf ? 1 : 0) << ' ' << nf << "\n";
  for(std::size_t e = 0; e < ne; ++e)
    for(int k = 0; k < 2; ++k)
    {
      if(faces_of[e][k].empty()) continue;
      os << "2 " << entities[e] << ' ' << (k == 0 ? 2 : 3) << ' ' << faces_of[e][k].size() << "\n";
      for(std::size_t f : faces_of[e][k])
      {
        os << f + 1;
        for(std::size_t v : m.faces[f]) os << ' ' << v + 1;
        os << "\n";
      }
    }
  os << "$EndElements\n";

  // data views; NaN entries are left out (a view may cover a subset of the elements)
  for(const auto& s : a.vertex_scalars)
  {
    std::size_t n = 0;
    for(double x : s.values) if(!std::isnan(x)) ++n;
    write_data_view(os, "NodeData", s.name, 1, n, [&]() {
      for(std::size_t v = 0; v < nv; ++v)
        if(!std::isnan(s.values[v])) { os << v + 1 << ' '; put_real(os, s.values[v]); os << "\n"; }
    });
  }
  for(const auto& s : a.face_scalars)
  {
    std::size_t n = 0;
    for(double x : s.values) if(!std::isnan(x)) ++n;
    write_data_view(os, "ElementData", s.name, 1, n, [&]() {
      for(std::size_t f = 0; f < nf; ++f)
        if(!std::isnan(s.values[f])) { os << f + 1 << ' '; put_real(os, s.values[f]); os << "\n"; }
    });
  }
  for(const auto& s : a.face_vectors)
  {
    auto ok = [](const std::array<double, 3>& x) { return !std::isnan(x[0]) && !std::isnan(x[1]) && !std::isnan(x[2]); };
    std::size_t n = 0;
    for(const auto& x : s.values) if(ok(x)) ++n;
    write_data_view(os, "ElementData", s.name, 3, n, [&]() {
      for(std::size_t f = 0; f < nf; ++f)
        if(ok(s.values[f]))
        {
          os << f + 1;
          for(double x : s.values[f]) { os << ' '; put_real(os, x); }
          os << "\n";
        }
    });
  }
}

} // namespace msh
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a polygon mesh whose faces are triangles or quads as a Gmsh 4.1 ASCII `.msh` to a stream.
 *
 * Node tags are the positions in `vertices(m)` plus one, element tags the positions in `faces(m)` plus one
 * (element types 2 and 3). Each distinct value of `a.face_entity` becomes one surface entity (so Gmsh shows
 * the blocks separately); Gmsh needs positive tags, so if the smallest given tag is \f$ t \le 0 \f$ all tags
 * are shifted by \f$ 1 - t \f$. Without `face_entity` there is one surface entity with tag 1. The
 * `$Entities` section has no points, curves or volumes, and gives each surface its bounding box. A node
 * belongs to the entity of the first face that uses it. `a.face_scalars` and `a.face_vectors` become
 * `$ElementData` views, `a.vertex_scalars` `$NodeData` views; NaN entries are left out of a view.
 * Polylines and isolated points of `a` are not written. Numbers use `%.17g`.
 *
 * \tparam PolygonMesh a model of `FaceListGraph` with an internal `vertex_point` property map
 * \param os the output stream
 * \param m the mesh
 * \param a the optional data to write with it
 * \throws Invalid_input if a face is neither a triangle nor a quad, or an array of `a` has the wrong size
 *         (message without file name: nothing names the stream)
 */
template <class PolygonMesh>
void write_msh(std::ostream& os, const PolygonMesh& m, const Mesh_attachments& a = Mesh_attachments())
{
  internal::msh::write_flat_msh(os, internal::flatten_polygon_mesh(m), a);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a triangle/quad mesh as a Gmsh 4.1 ASCII `.msh` file, atomically.
 *
 * See `write_msh(std::ostream&, const PolygonMesh&, const Mesh_attachments&)`. The file is written through
 * `write_file_atomically()`: on failure no file (and no temporary file) is left behind.
 *
 * \tparam PolygonMesh a model of `FaceListGraph` with an internal `vertex_point` property map
 * \param filename the output file
 * \param m the mesh
 * \param a the optional data to write with it
 * \throws Invalid_input naming `filename` and the problem.
 */
template <class PolygonMesh>
void write_msh(const std::string& filename, const PolygonMesh& m, const Mesh_attachments& a = Mesh_attachments())
{
  const internal::Flat_polygon_mesh flat = internal::flatten_polygon_mesh(m);
  try
  {
    internal::msh::check_writable_as_msh(flat, a);  // before anything is written
  }
  catch(const Invalid_input& e)
  {
    throw Invalid_input(internal::message_naming(filename, e.what()));
  }
  write_file_atomically(filename, [&](std::ostream& os) { internal::msh::write_flat_msh(os, flat, a); });
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_MSH_H
