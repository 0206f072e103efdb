// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_ATTACHMENTS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_ATTACHMENTS_H

#include <CGAL/Cross_field_quad_meshing/errors.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief data written next to a polygon mesh by `write_mesh()`, `write_msh()` and `write_vtk()`.
 *
 * Per-face arrays are in `faces(mesh)` order, per-vertex arrays in `vertices(mesh)` order. Every member
 * may be empty. A `NaN` in a scalar array means "no value": `.msh` output leaves such entries out of the
 * view, VTK output writes `nan`.
 */
struct Mesh_attachments
{
  /// a named scalar per element
  struct Scalar_array
  {
    std::string name;            ///< array (view) name
    std::vector<double> values;  ///< one value per element
  };
  /// a named 3D vector per element
  struct Vector_array
  {
    std::string name;                            ///< array (view) name
    std::vector<std::array<double, 3> > values;  ///< one vector per element
  };

  std::vector<Scalar_array> face_scalars;    ///< per-face scalars (e.g. quality)
  std::vector<Vector_array> face_vectors;    ///< per-face vectors (e.g. a representative cross-field direction)
  std::vector<Scalar_array> vertex_scalars;  ///< per-vertex scalars
  std::vector<int> face_entity;              ///< per-face integer tag (e.g. block id), empty or one per face
  std::string face_entity_name = "block";    ///< name of `face_entity` in VTK output (`.msh` uses entities)

  std::vector<std::vector<std::array<double, 3> > > polylines;  ///< open polylines (e.g. separatrices), VTK only
  std::string polyline_value_name = "polyline_value";           ///< name of `polyline_values` in the output
  std::vector<double> polyline_values;                          ///< empty or one value per polyline

  std::vector<std::array<double, 3> > points;  ///< isolated points (e.g. singularities), VTK only
  std::string point_value_name = "point_value";///< name of `point_values` in the output
  std::vector<double> point_values;            ///< empty or one value per point (e.g. singularity index)
};

namespace internal {

// The mesh as plain arrays: coordinates in vertices(m) order, faces in faces(m) order as
// indices into the coordinates.
struct Flat_polygon_mesh
{
  std::vector<std::array<double, 3> > points;
  std::vector<std::vector<std::size_t> > faces;
};

template <class PolygonMesh>
Flat_polygon_mesh flatten_polygon_mesh(const PolygonMesh& m)
{
  typedef typename boost::graph_traits<PolygonMesh>::vertex_descriptor vertex_descriptor;
  Flat_polygon_mesh flat;
  auto vpm = get(CGAL::vertex_point, m);
  auto index = get(CGAL::dynamic_vertex_property_t<std::size_t>(), m);
  std::size_t n = 0;
  for(vertex_descriptor v : vertices(m))
  {
    put(index, v, n++);
    const auto& p = get(vpm, v);
    flat.points.push_back({{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}});
  }
  for(auto f : faces(m))
  {
    std::vector<std::size_t> face;
    for(vertex_descriptor v : vertices_around_face(halfedge(f, m), m))
      face.push_back(get(index, v));
    flat.faces.push_back(face);
  }
  return flat;
}

// Throws Invalid_input (without file name) when an array does not have one value per element.
inline void check_attachment_sizes(const Mesh_attachments& a, std::size_t nv, std::size_t nf)
{
  auto bad = [](const std::string& what, const std::string& name, std::size_t got, std::size_t expected,
                const std::string& elements) {
    throw Invalid_input(what + " '" + name + "' has " + std::to_string(got) + " values, but there are "
                        + std::to_string(expected) + " " + elements);
  };
  for(const auto& s : a.face_scalars)
    if(s.values.size() != nf) bad("face scalar array", s.name, s.values.size(), nf, "faces");
  for(const auto& s : a.face_vectors)
    if(s.values.size() != nf) bad("face vector array", s.name, s.values.size(), nf, "faces");
  for(const auto& s : a.vertex_scalars)
    if(s.values.size() != nv) bad("vertex scalar array", s.name, s.values.size(), nv, "vertices");
  if(!a.face_entity.empty() && a.face_entity.size() != nf)
    bad("face entity array", "face_entity", a.face_entity.size(), nf, "faces");
  if(!a.polyline_values.empty() && a.polyline_values.size() != a.polylines.size())
    bad("polyline value array", a.polyline_value_name, a.polyline_values.size(), a.polylines.size(), "polylines");
  if(!a.point_values.empty() && a.point_values.size() != a.points.size())
    bad("point value array", a.point_value_name, a.point_values.size(), a.points.size(), "points");
}

} // namespace internal

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_MESH_ATTACHMENTS_H
