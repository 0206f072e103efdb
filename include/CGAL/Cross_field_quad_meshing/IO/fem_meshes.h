// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_FEM_MESHES_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_FEM_MESHES_H

// Readers for the mesh files of two finite-element libraries, so that their 2D meshes can be quad-meshed
// without a conversion step: MFEM's ASCII `.mesh` (versions 1.0 and 1.1) and DOLFIN's (legacy FEniCS) XML.
// Both give a polygon soup; `read_triangle_mesh()` validates it like any other soup.

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/IO/msh.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief the 2D cells of a finite-element mesh file, as read by `read_mfem_mesh()` or `read_dolfin_xml()`.
 *
 * Vertices and cells keep the file's (0-based) numbering; a 2D mesh has z = 0.
 */
struct Fem_polygon_soup
{
  std::vector<std::array<double, 3> > points;      ///< vertex coordinates, in file order
  std::vector<std::vector<std::size_t> > faces;    ///< triangles and quadrilaterals, indices into `points`
  std::size_t quadrilaterals = 0;                  ///< how many of `faces` have 4 vertices
};

namespace internal {
namespace fem {

typedef msh::Reader Token_reader; // line reader with line numbers for messages (here with '#' comments)

// a non-negative count on a line of its own
inline std::size_t section_size(Token_reader& in, const std::string& section)
{
  std::vector<std::string> t;
  in.expect(t, "section '" + section + "'");
  const long long n = in.integer(t[0], "the size of section '" + section + "'");
  if(n < 0) in.fail("negative size " + t[0] + " of section '" + section + "'");
  return static_cast<std::size_t>(n);
}

[[noreturn]] inline void fail_at(const std::string& file, std::size_t line, const std::string& msg)
{
  throw Invalid_input(Cross_field_quad_meshing::internal::located_message(file, line, msg));
}

// Value of attribute `name` in an XML start tag (the text between '<' and '>'); false if absent.
inline bool xml_attribute(const std::string& tag, const std::string& name, std::string& value)
{
  std::size_t pos = 0;
  while((pos = tag.find(name, pos)) != std::string::npos)
  {
    // a whole attribute name: preceded by white space, followed by optional spaces and '='
    const bool starts = pos > 0 && std::isspace(static_cast<unsigned char>(tag[pos - 1]));
    std::size_t q = pos + name.size();
    while(q < tag.size() && std::isspace(static_cast<unsigned char>(tag[q]))) ++q;
    if(starts && q < tag.size() && tag[q] == '=')
    {
      ++q;
      while(q < tag.size() && std::isspace(static_cast<unsigned char>(tag[q]))) ++q;
      if(q < tag.size() && (tag[q] == '"' || tag[q] == '\''))
      {
        const std::size_t close = tag.find(tag[q], q + 1);
        if(close == std::string::npos) return false;
        value = tag.substr(q + 1, close - q - 1);
        return true;
      }
    }
    pos += name.size();
  }
  return false;
}

} // namespace fem
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads the 2D elements of an MFEM mesh file (ASCII, "MFEM mesh v1.0" or "v1.1").
 *
 * Sections `dimension`, `elements` (lines `attribute geometry v0 v1 ...`, geometry 2 = triangle, 3 = square) and
 * `vertices` (count, space dimension 2 or 3, then the coordinates) are read; `boundary` and the v1.1 end marker are
 * skipped. Quadrilaterals are returned as 4-vertex faces (`read_triangle_mesh()` splits them). The orientation is
 * the file's (MFEM allows clockwise meshes; the soup check makes it consistent).
 *
 * \param filename the file to read
 * \return the vertices and elements
 * \throws Invalid_input naming the file, the line and the problem: not an MFEM mesh, NURBS or non-conforming
 * (AMR) meshes, curved meshes given by a `nodes` section, dimension other than 2, element geometries other than
 * triangles and squares, a vertex index out of range, non-numeric values, a truncated file.
 */
inline Fem_polygon_soup read_mfem_mesh(const std::string& filename)
{
  namespace F = internal::fem;
  std::ifstream is(filename, std::ios::in | std::ios::binary);
  if(!is) F::fail_at(filename, 0, "cannot open file");
  F::Token_reader in(is, filename, true);
  std::vector<std::string> t;
  if(!in.next(t)) F::fail_at(filename, 0, "empty file");
  const std::string header = t.size() >= 3 ? t[0] + " " + t[1] + " " + t[2] : t[0];
  if(t.size() >= 2 && t[0] == "MFEM" && (t[1] == "NURBS" || t[1] == "NC"))
    in.fail("MFEM " + t[1] + " meshes are not supported (only plain 'MFEM mesh v1.0' or 'v1.1' with straight elements); "
            "convert it to a triangle mesh first");
  if(header != "MFEM mesh v1.0" && header != "MFEM mesh v1.1")
    in.fail("not a supported MFEM mesh: expected 'MFEM mesh v1.0' or 'MFEM mesh v1.1', found '" + header.substr(0, 40) + "'");

  Fem_polygon_soup soup;
  std::vector<std::vector<long long> > raw;   // element vertex numbers as read
  std::vector<std::size_t> raw_line;          // line of each element, for messages
  bool has_vertices = false;
  while(in.next(t))
  {
    const std::string& section = t[0];
    if(section == "mfem_mesh_end") break;
    if(section == "dimension")
    {
      in.expect(t, "section 'dimension'");
      if(in.integer(t[0], "section 'dimension'") != 2)
        in.fail("dimension " + t[0] + ": only 2D meshes (triangles and quadrilaterals) are read");
    }
    else if(section == "elements")
    {
      const std::size_t n = F::section_size(in, "elements");
      for(std::size_t i = 0; i < n; ++i)
      {
        in.expect(t, "section 'elements' (" + std::to_string(n) + " announced, " + std::to_string(i) + " read)");
        if(t.size() < 2) in.fail("element " + std::to_string(i) + ": expected 'attribute geometry vertices...'");
        const long long geometry = in.integer(t[1], "element " + std::to_string(i));
        const std::size_t nv = geometry == 2 ? 3 : geometry == 3 ? 4 : 0;
        if(nv == 0)
          in.fail("element " + std::to_string(i) + " has geometry " + t[1]
                  + ": only triangles (2) and squares (3) are read");
        if(t.size() != 2 + nv)
          in.fail("element " + std::to_string(i) + ": expected " + std::to_string(nv) + " vertices, found "
                  + std::to_string(t.size() - 2));
        std::vector<long long> f;
        for(std::size_t k = 0; k < nv; ++k) f.push_back(in.integer(t[2 + k], "element " + std::to_string(i)));
        raw.push_back(f);
        raw_line.push_back(in.line());
        if(nv == 4) ++soup.quadrilaterals;
      }
    }
    else if(section == "boundary")
    {
      const std::size_t n = F::section_size(in, "boundary");
      for(std::size_t i = 0; i < n; ++i) in.expect(t, "section 'boundary'");
    }
    else if(section == "vertices")
    {
      const std::size_t n = F::section_size(in, "vertices");
      std::vector<std::string> d;
      in.expect(d, "section 'vertices'");
      if(d.size() != 1)
        in.fail("the vertices of a curved MFEM mesh are given by a 'nodes' section, which is not supported");
      const long long dim = in.integer(d[0], "the space dimension of section 'vertices'");
      if(dim != 2 && dim != 3) in.fail("space dimension " + d[0] + " (expected 2 or 3)");
      for(std::size_t i = 0; i < n; ++i)
      {
        in.expect(t, "section 'vertices' (" + std::to_string(n) + " announced, " + std::to_string(i) + " read)");
        if(t.size() != static_cast<std::size_t>(dim))
          in.fail("vertex " + std::to_string(i) + ": expected " + std::to_string(dim) + " coordinates, found "
                  + std::to_string(t.size()));
        std::array<double, 3> p{{0., 0., 0.}};
        for(long long k = 0; k < dim; ++k) p[k] = in.real(t[k], "vertex " + std::to_string(i));
        soup.points.push_back(p);
      }
      has_vertices = true;
    }
    else if(section == "nodes")
      in.fail("curved MFEM meshes (a 'nodes' section) are not supported");
    else
      in.fail("unknown MFEM section '" + section.substr(0, 40) + "'");
  }
  if(raw.empty()) F::fail_at(filename, 0, "no elements (section 'elements' missing or empty)");
  if(!has_vertices) F::fail_at(filename, 0, "no 'vertices' section");
  for(std::size_t i = 0; i < raw.size(); ++i)
  {
    std::vector<std::size_t> f;
    for(long long v : raw[i])
    {
      if(v < 0 || static_cast<std::size_t>(v) >= soup.points.size())
        F::fail_at(filename, raw_line[i], "element " + std::to_string(i) + " uses vertex " + std::to_string(v) + ", out of range 0.."
                + std::to_string(static_cast<long long>(soup.points.size()) - 1));
      f.push_back(static_cast<std::size_t>(v));
    }
    soup.faces.push_back(f);
  }
  return soup;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads a triangle mesh in DOLFIN's (legacy FEniCS) XML format.
 *
 * `<mesh celltype="triangle" dim="2|3">` with `<vertex index=".." x=".." y=".." [z=".."]/>` and
 * `<triangle index=".." v0=".." v1=".." v2=".."/>` elements; each element must be on one line (as DOLFIN writes
 * them). Vertex and cell indices must be 0, 1, 2, ... in order.
 *
 * \param filename the file to read
 * \return the vertices and triangles
 * \throws Invalid_input naming the file, the line and the problem: not a DOLFIN mesh, a cell type other than
 * triangle, missing attributes, indices out of order or out of range, non-numeric values, no cells.
 */
inline Fem_polygon_soup read_dolfin_xml(const std::string& filename)
{
  namespace F = internal::fem;
  std::ifstream is(filename, std::ios::in | std::ios::binary);
  std::size_t line = 0;
  auto fail = [&](const std::string& msg) {
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(filename, line, msg));
  };
  if(!is) fail("cannot open file");
  Fem_polygon_soup soup;
  bool in_mesh = false;
  std::vector<std::size_t> triangle_line;
  std::string s;
  auto number = [&](const std::string& tag, const std::string& name, bool required, double& value) {
    std::string v;
    if(!F::xml_attribute(tag, name, v))
    {
      if(required) fail("missing attribute " + name + " in <" + tag.substr(0, 40) + ">");
      return false;
    }
    char* end = nullptr;
    value = std::strtod(v.c_str(), &end);
    if(end == v.c_str() || *end != '\0' || !std::isfinite(value))
      fail("attribute " + name + "=\"" + v.substr(0, 40) + "\" is not a finite number");
    return true;
  };
  auto index = [&](const std::string& tag, const std::string& name) {
    double x = 0.;
    number(tag, name, true, x);
    if(x < 0 || x != std::floor(x)) fail("attribute " + name + " is not a non-negative integer");
    return static_cast<std::size_t>(x);
  };
  while(std::getline(is, s))
  {
    ++line;
    for(std::size_t open = s.find('<'); open != std::string::npos; open = s.find('<', open + 1))
    {
      const std::size_t close = s.find('>', open);
      if(close == std::string::npos) fail("an XML tag spans several lines (not supported)");
      const std::string tag = s.substr(open + 1, close - open - 1);
      std::istringstream ts(tag);
      std::string name;
      ts >> name;
      if(name == "mesh")
      {
        std::string cell;
        if(!F::xml_attribute(tag, "celltype", cell)) fail("<mesh> without a celltype attribute");
        if(cell != "triangle")
          fail("cell type '" + cell + "': only triangle meshes are read");
        in_mesh = true;
      }
      else if(name == "vertex" && in_mesh)
      {
        const std::size_t i = index(tag, "index");
        if(i != soup.points.size())
          fail("vertex index " + std::to_string(i) + " out of order (expected " + std::to_string(soup.points.size()) + ")");
        std::array<double, 3> p{{0., 0., 0.}};
        number(tag, "x", true, p[0]);
        number(tag, "y", true, p[1]);
        number(tag, "z", false, p[2]);
        soup.points.push_back(p);
      }
      else if(name == "triangle" && in_mesh)
      {
        const std::size_t i = index(tag, "index");
        if(i != soup.faces.size())
          fail("triangle index " + std::to_string(i) + " out of order (expected " + std::to_string(soup.faces.size()) + ")");
        soup.faces.push_back({index(tag, "v0"), index(tag, "v1"), index(tag, "v2")});
        triangle_line.push_back(line);
      }
      else if(name == "/mesh")
        in_mesh = false;
    }
  }
  if(soup.faces.empty()) { line = 0; fail("no <mesh celltype=\"triangle\"> with triangles (not a DOLFIN triangle mesh?)"); }
  for(std::size_t f = 0; f < soup.faces.size(); ++f)
    for(std::size_t v : soup.faces[f])
      if(v >= soup.points.size())
      {
        line = triangle_line[f];
        fail("triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", out of range 0.."
             + std::to_string(static_cast<long long>(soup.points.size()) - 1));
      }
  return soup;
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_FEM_MESHES_H
