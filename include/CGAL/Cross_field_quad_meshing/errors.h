// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_ERRORS_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_ERRORS_H

#include <stdexcept>
#include <string>

namespace CGAL {
namespace Cross_field_quad_meshing {

/*!
 * \ingroup PkgCrossFieldQuadMeshingRef
 * \brief is thrown by the readers and by the domain functions when an input cannot be processed.
 *
 * `what()` is a single line that names the file (when there is one), the place in it (line or
 * element, when it applies) and the problem, e.g. `"plate.poly: line 7: segment 3 uses vertex 12, out of range 1..10"`.
 */
class Invalid_input : public std::runtime_error
{
public:
  explicit Invalid_input(const std::string& message) : std::runtime_error(message) {}
};

namespace internal {
// "file: line N: message" (line omitted when 0, file omitted when empty)
inline std::string located_message(const std::string& file, std::size_t line, const std::string& message)
{
  std::string s;
  if(!file.empty()) s += file + ": ";
  if(line > 0) s += "line " + std::to_string(line) + ": ";
  return s + message;
}
} // namespace internal

} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_ERRORS_H
