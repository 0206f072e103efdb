// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_VTK_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_VTK_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/IO/atomic_file.h>
#include <CGAL/Cross_field_quad_meshing/IO/Mesh_attachments.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {
namespace internal {
namespace vtk {

inline void put_real(std::ostream& os, double x)
{
  char buf[40];
  if(std::isnan(x))
    std::snprintf(buf, sizeof(buf), "nan");
  else
    std::snprintf(buf, sizeof(buf), "%.17g", x);
  os << buf;
}

// VTK array names cannot contain white space
inline std::string array_name(const std::string& s)
{
  std::string n = s.empty() ? std::string("unnamed") : s;
  for(char& c : n)
    if(c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return n;
}

// cell kinds of the "cell_kind" array
enum Cell_kind { FACE_CELL = 0, POLYLINE_CELL = 1, POINT_CELL = 2 };

inline void write_flat_vtk(std::ostream& os, const Flat_polygon_mesh& m, const Mesh_attachments& a)
{
  const std::size_t nv = m.points.size(), nf = m.faces.size();
  check_attachment_sizes(a, nv, nf);

  // all points: mesh vertices, then the polyline points, then the isolated points
  std::size_t npl_points = 0, nsegments = 0;
  for(const auto& pl : a.polylines)
  {
    npl_points += pl.size();
    if(pl.size() >= 2) nsegments += pl.size() - 1;
  }
  const std::size_t npoints = nv + npl_points + a.points.size();

  os << "# vtk DataFile Version 3.0\nCross_field_quad_meshing\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  os << "POINTS " << npoints << " double\n";
  auto put_point = [&](const std::array<double, 3>& p) {
    put_real(os, p[0]); os << ' '; put_real(os, p[1]); os << ' '; put_real(os, p[2]); os << "\n";
  };
  for(const auto& p : m.points) put_point(p);
  for(const auto& pl : a.polylines) for(const auto& p : pl) put_point(p);
  for(const auto& p : a.points) put_point(p);

  // cells: faces, then one line cell per polyline segment, then one vertex cell per point
  std::size_t ncells = nf + nsegments + a.points.size();
  std::size_t size = 0;
  for(const auto& f : m.faces) size += f.size() + 1;
  size += 3 * nsegments + 2 * a.points.size();
  os << "CELLS " << ncells << ' ' << size << "\n";
  for(const auto& f : m.faces)
  {
    os << f.size();
    for(std::size_t v : f) os << ' ' << v;
    os << "\n";
  }
  std::vector<std::size_t> segment_polyline;  // polyline of each line cell
  std::size_t offset = nv;
  for(std::size_t i = 0; i < a.polylines.size(); ++i)
  {
    for(std::size_t k = 0; k + 1 < a.polylines[i].size(); ++k)
    {
      os << "2 " << offset + k << ' ' << offset + k + 1 << "\n";
      segment_polyline.push_back(i);
    }
    offset += a.polylines[i].size();
  }
  for(std::size_t i = 0; i < a.points.size(); ++i) os << "1 " << offset + i << "\n";

  // 5 triangle, 9 quad, 7 polygon, 3 line, 1 vertex
  os << "CELL_TYPES " << ncells << "\n";
  for(const auto& f : m.faces) os << (f.size() == 3 ? 5 : (f.size() == 4 ? 9 : 7)) << "\n";
  for(std::size_t i = 0; i < nsegments; ++i) os << "3\n";
  for(std::size_t i = 0; i < a.points.size(); ++i) os << "1\n";

  // cell data; face arrays padded with NaN (vectors with 0) on line and vertex cells,
  // polyline/point values padded with NaN on the other cells, integer arrays with -1
  os << "CELL_DATA " << ncells << "\nSCALARS cell_kind int 1\nLOOKUP_TABLE default\n";
  for(std::size_t i = 0; i < nf; ++i) os << FACE_CELL << "\n";
  for(std::size_t i = 0; i < nsegments; ++i) os << POLYLINE_CELL << "\n";
  for(std::size_t i = 0; i < a.points.size(); ++i) os << POINT_CELL << "\n";
  auto scalar_header = [&](const std::string& name, const char* type) {
    os << "SCALARS " << array_name(name) << ' ' << type << " 1\nLOOKUP_TABLE default\n";
  };
  if(!a.face_entity.empty())
  {
    scalar_header(a.face_entity_name, "int");
    for(int e : a.face_entity) os << e << "\n";
    for(std::size_t i = 0; i < nsegments + a.points.size(); ++i) os << "-1\n";
  }
  for(const auto& s : a.face_scalars)
  {
    scalar_header(s.name, "double");
    for(double x : s.values) { put_real(os, x); os << "\n"; }
    for(std::size_t i = 0; i < nsegments + a.points.size(); ++i) os << "nan\n";
  }
  for(const auto& s : a.face_vectors)
  {
    os << "VECTORS " << array_name(s.name) << " double\n";
    for(const auto& x : s.values) put_point(x);
    for(std::size_t i = 0; i < nsegments + a.points.size(); ++i) os << "0 0 0\n";
  }
  if(!a.polylines.empty())
  {
    scalar_header("polyline_id", "int");
    for(std::size_t i = 0; i < nf; ++i) os << "-1\n";
    for(std::size_t p : segment_polyline) os << p << "\n";
    for(std::size_t i = 0; i < a.points.size(); ++i) os << "-1\n";
    if(!a.polyline_values.empty())
    {
      scalar_header(a.polyline_value_name, "double");
      for(std::size_t i = 0; i < nf; ++i) os << "nan\n";
      for(std::size_t p : segment_polyline) { put_real(os, a.polyline_values[p]); os << "\n"; }
      for(std::size_t i = 0; i < a.points.size(); ++i) os << "nan\n";
    }
  }
  if(!a.point_values.empty())
  {
    scalar_header(a.point_value_name, "double");
    for(std::size_t i = 0; i < nf + nsegments; ++i) os << "nan\n";
    for(double x : a.point_values) { put_real(os, x); os << "\n"; }
  }

  // point data: vertex arrays padded with NaN on the polyline and isolated points
  if(!a.vertex_scalars.empty())
  {
    os << "POINT_DATA " << npoints << "\n";
    for(const auto& s : a.vertex_scalars)
    {
      scalar_header(s.name, "double");
      for(double x : s.values) { put_real(os, x); os << "\n"; }
      for(std::size_t i = nv; i < npoints; ++i) os << "nan\n";
    }
  }
}

} // namespace vtk
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a polygon mesh with its attachments as a legacy VTK ASCII file (`DATASET UNSTRUCTURED_GRID`) to a stream.
 *
 * Points: the mesh vertices in `vertices(m)` order, then the points of `a.polylines`, then `a.points`
 * (all as `double`). Cells: the faces in `faces(m)` order (type 5 triangle, 9 quad, 7 polygon), then one
 * line cell (type 3) per segment of each polyline, then one vertex cell (type 1) per isolated point.
 *
 * Cell data: `cell_kind` (int; 0 face, 1 polyline segment, 2 point) is always written. Then, when present:
 * `a.face_entity_name` (int, from `a.face_entity`, -1 on non-face cells; "block" by default, which
 * is the name `quadcheck.py` looks for), each face scalar (double, `nan` on non-face
 * cells), each face vector (`VECTORS`, (0,0,0) on non-face cells), `polyline_id` (int, index of the
 * polyline of a line cell, -1 elsewhere), `a.polyline_value_name` (double, the polyline's value on its line
 * cells, `nan` elsewhere), `a.point_value_name` (double, on vertex cells, `nan` elsewhere). Point data:
 * each vertex scalar, `nan` on the polyline and isolated points. White space in array names becomes `_`.
 *
 * \tparam PolygonMesh a model of `FaceListGraph` with an internal `vertex_point` property map
 * \param os the output stream
 * \param m the mesh
 * \param a the optional data to write with it
 * \throws Invalid_input if an array of `a` has the wrong size.
 */
template <class PolygonMesh>
void write_vtk(std::ostream& os, const PolygonMesh& m, const Mesh_attachments& a = Mesh_attachments())
{
  internal::vtk::write_flat_vtk(os, internal::flatten_polygon_mesh(m), a);
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a polygon mesh with its attachments as a legacy VTK ASCII file, atomically.
 *
 * See `write_vtk(std::ostream&, const PolygonMesh&, const Mesh_attachments&)` for the content; the file
 * is written through `write_file_atomically()`.
 *
 * \tparam PolygonMesh a model of `FaceListGraph` with an internal `vertex_point` property map
 * \param filename the output file
 * \param m the mesh
 * \param a the optional data to write with it
 * \throws Invalid_input naming `filename` and the problem; no file is left behind.
 */
template <class PolygonMesh>
void write_vtk(const std::string& filename, const PolygonMesh& m, const Mesh_attachments& a = Mesh_attachments())
{
  const internal::Flat_polygon_mesh flat = internal::flatten_polygon_mesh(m);
  try
  {
    internal::check_attachment_sizes(a, flat.points.size(), flat.faces.size());  // before anything is written
  }
  catch(const Invalid_input& e)
  {
    throw Invalid_input(internal::message_naming(filename, e.what()));
  }
  write_file_atomically(filename, [&](std::ostream& os) { internal::vtk::write_flat_vtk(os, flat, a); });
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_VTK_H
