// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_POLY_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_POLY_H

#include <CGAL/Cross_field_quad_meshing/errors.h>
#include <CGAL/Cross_field_quad_meshing/Planar_domain.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {
namespace internal {
namespace poly {

// One non-empty line of a .poly file, with '#' comments removed, split at white space.
struct Record
{
  std::size_t line = 0;
  std::vector<std::string> tokens;
};

class Reader
{
public:
  Reader(std::istream& is, const std::string& name) : m_is(is), m_name(name) {}

  // false at the end of the input
  bool next(Record& r)
  {
    std::string s;
    while(std::getline(m_is, s))
    {
      ++m_line;
      const std::size_t hash = s.find('#');
      if(hash != std::string::npos) s.erase(hash);
      std::istringstream ls(s);
      r.tokens.clear();
      std::string t;
      while(ls >> t) r.tokens.push_back(t);
      if(!r.tokens.empty())
      {
        r.line = m_line;
        ++m_records;
        return true;
      }
    }
    return false;
  }

  [[noreturn]] void fail(std::size_t line, const std::string& msg) const
  {
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(m_name, line, msg));
  }

  // next record, or an error saying which section was cut short
  Record expect(const std::string& what)
  {
    Record r;
    if(!next(r))
      fail(m_line, "truncated file: end of file reached while reading " + what);
    return r;
  }

  long long integer(const Record& r, std::size_t i, const std::string& what) const
  {
    const std::string& t = r.tokens[i];
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if(end == t.c_str() || *end != '\0' || errno == ERANGE)
    {
      // Triangle writes counts and ids as integers; accept "3.0" but not "3.5"
      const double d = std::strtod(t.c_str(), &end);
      if(end != t.c_str() && *end == '\0' && std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 1e15)
        return static_cast<long long>(d);
      fail(r.line, "non-numeric " + what + " '" + t + "' (expected an integer)");
    }
    return v;
  }

  double real(const Record& r, std::size_t i, const std::string& what) const
  {
    const std::string& t = r.tokens[i];
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if(end == t.c_str() || *end != '\0')
      fail(r.line, "non-numeric " + what + " '" + t + "'");
    if(!std::isfinite(v))
      fail(r.line, "non-finite " + what + " '" + t + "'");
    return v;
  }

  std::size_t records() const { return m_records; }
  std::size_t line() const { return m_line; }

private:
  std::istream& m_is;
  std::string m_name;
  std::size_t m_line = 0;
  std::size_t m_records = 0;
};

} // namespace poly
} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads a planar straight-line graph in Triangle's `.poly` format from a stream.
 *
 * The format (J. R. Shewchuk's Triangle): a vertex section (`count dimension #attributes #markers`, then
 * one line `id x y [attributes] [marker]` per vertex), a segment section (`count #markers`, then
 * `id a b [marker]`), a hole section (`count`, then `id x y`), and an optional regional-attribute section,
 * which is ignored, as are attributes and markers. `#` starts a comment anywhere on a line; blank lines are
 * skipped. Vertex ids are 0- or 1-based: the first vertex id gives the base, and the ids must then be
 * consecutive. A missing hole section (as in files written by CGAL's Mesh_2 demo) means no holes.
 * A vertex count of 0 (vertices stored in a separate `.node` file) is not supported.
 *
 * \tparam Kernel a CGAL kernel; `Kernel::Point_2` is built from two `double`s
 * \param is the input stream
 * \param name the name used in error messages (and stored in `Planar_domain::source`)
 * \return the domain: points in file order, segments as 0-based index pairs, hole seeds
 *
 * \throws Invalid_input with a one-line message naming `name`, the line and the problem: empty or truncated
 * input, non-numeric tokens, non-finite coordinates, dimension other than 2, duplicate or non-consecutive
 * vertex ids, a segment endpoint out of range, a segment whose two ends are the same vertex.
 */
template <class Kernel>
Planar_domain<Kernel> read_poly(std::istream& is, const std::string& name)
{
  typedef typename Kernel::Point_2 Point_2;
  internal::poly::Reader in(is, name);
  Planar_domain<Kernel> domain;
  domain.source = name;

  internal::poly::Record r;
  if(!in.next(r))
    in.fail(0, "empty file (no vertex section)");

  // vertex section header: <#vertices> <dimension> <#attributes> <#boundary markers>
  const long long nv = in.integer(r, 0, "vertex count");
  const long long dim = r.tokens.size() > 1 ? in.integer(r, 1, "dimension") : 2;
  const long long nattr = r.tokens.size() > 2 ? in.integer(r, 2, "attribute count") : 0;
  const long long nmark = r.tokens.size() > 3 ? in.integer(r, 3, "boundary marker flag") : 0;
  if(nv < 0) in.fail(r.line, "negative vertex count " + std::to_string(nv));
  if(nv == 0)
    in.fail(r.line, "vertex count is 0: the vertices are in a separate .node file, which is not supported "
                    "(put the vertices in the .poly file)");
  if(dim != 2) in.fail(r.line, "dimension is " + std::to_string(dim) + ", expected 2");
  if(nattr < 0) in.fail(r.line, "negative attribute count " + std::to_string(nattr));
  if(nmark != 0 && nmark != 1) in.fail(r.line, "boundary marker flag is " + std::to_string(nmark) + ", expected 0 or 1");
  if(r.tokens.size() > 4) in.fail(r.line, "too many values on the vertex section header (expected at most 4)");

  const std::size_t max_tokens = 3 + static_cast<std::size_t>(nattr) + static_cast<std::size_t>(nmark);
  long long base = 0;
  domain.points.reserve(static_cast<std::size_t>(nv));
  for(long long i = 0; i < nv; ++i)
  {
    r = in.expect("vertex " + std::to_string(i + 1) + " of " + std::to_string(nv));
    if(r.tokens.size() < 3)
      in.fail(r.line, "vertex line has " + std::to_string(r.tokens.size()) + " values, expected 'id x y'");
    if(r.tokens.size() > max_tokens)
      in.fail(r.line, "vertex line has " + std::to_string(r.tokens.size()) + " values, expected at most "
                      + std::to_string(max_tokens) + " (id x y, " + std::to_string(nattr) + " attributes, "
                      + std::to_string(nmark) + " marker)");
    const long long id = in.integer(r, 0, "vertex id");
    if(i == 0)
    {
      if(id != 0 && id != 1)
        in.fail(r.line, "first vertex id is " + std::to_string(id) + ", expected 0 or 1");
      base = id;
    }
    else if(id != base + i)
    {
      if(id >= base && id < base + i)
        in.fail(r.line, "duplicate vertex id " + std::to_string(id));
      in.fail(r.line, "vertex id " + std::to_string(id) + " is out of sequence (expected "
                      + std::to_string(base + i) + ")");
    }
    const double x = in.real(r, 1, "x coordinate of vertex " + std::to_string(id));
    const double y = in.real(r, 2, "y coordinate of vertex " + std::to_string(id));
    for(std::size_t k = 3; k < r.tokens.size(); ++k)
      in.real(r, k, "attribute or marker of vertex " + std::to_string(id));
    domain.points.push_back(Point_2(x, y));
  }

  // segment section header: <#segments> <#boundary markers>
  r = in.expect("the segment section header");
  const long long ns = in.integer(r, 0, "segment count");
  const long long smark = r.tokens.size() > 1 ? in.integer(r, 1, "segment marker flag") : 0;
  if(ns < 0) in.fail(r.line, "negative segment count " + std::to_string(ns));
  if(smark != 0 && smark != 1) in.fail(r.line, "segment marker flag is " + std::to_string(smark) + ", expected 0 or 1");
  if(r.tokens.size() > 2) in.fail(r.line, "too many values on the segment section header (expected at most 2)");
  domain.segments.reserve(static_cast<std::size_t>(ns));
  const std::string range = std::to_string(base) + ".." + std::to_string(base + nv - 1);
  for(long long i = 0; i < ns; ++i)
  {
    r = in.expect("segment " + std::to_string(i + 1) + " of " + std::to_string(ns));
    if(r.tokens.size() < 3)
      in.fail(r.line, "segment line has " + std::to_string(r.tokens.size()) + " values, expected 'id a b'");
    if(r.tokens.size() > 3 + static_cast<std::size_t>(smark))
      in.fail(r.line, "segment line has " + std::to_string(r.tokens.size()) + " values, expected at most "
                      + std::to_string(3 + smark));
    const long long id = in.integer(r, 0, "segment id");
    const long long a = in.integer(r, 1, "segment endpoint");
    const long long b = in.integer(r, 2, "segment endpoint");
    if(r.tokens.size() > 3) in.integer(r, 3, "segment marker");
    for(long long v : {a, b})
      if(v < base || v >= base + nv)
        in.fail(r.line, "segment " + std::to_string(id) + " uses vertex " + std::to_string(v)
                        + ", out of range " + range);
    if(a == b)
      in.fail(r.line, "segment " + std::to_string(id) + " has both ends at vertex " + std::to_string(a));
    domain.segments.push_back({{static_cast<std::size_t>(a - base), static_cast<std::size_t>(b - base)}});
  }

  // hole section (optional): <#holes>, then <id> <x> <y>
  if(!in.next(r))
    return domain;
  const long long nh = in.integer(r, 0, "hole count");
  if(nh < 0) in.fail(r.line, "negative hole count " + std::to_string(nh));
  if(r.tokens.size() > 1) in.fail(r.line, "too many values on the hole section header (expected 1)");
  for(long long i = 0; i < nh; ++i)
  {
    r = in.expect("hole " + std::to_string(i + 1) + " of " + std::to_string(nh));
    if(r.tokens.size() < 3)
      in.fail(r.line, "hole line has " + std::to_string(r.tokens.size()) + " values, expected 'id x y'");
    in.integer(r, 0, "hole id");
    const double x = in.real(r, 1, "x coordinate of hole " + std::to_string(i + 1));
    const double y = in.real(r, 2, "y coordinate of hole " + std::to_string(i + 1));
    domain.hole_seeds.push_back(Point_2(x, y));
  }
  // an optional regional-attribute section may follow: ignored
  return domain;
}

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief reads a planar straight-line graph from a Triangle `.poly` file.
 *
 * See `read_poly(std::istream&, const std::string&)` for the format.
 *
 * \tparam Kernel a CGAL kernel
 * \param filename the file to read
 * \return the domain, with `source == filename`
 * \throws Invalid_input naming the file (and the line) if the file is missing, unreadable, or malformed.
 */
template <class Kernel>
Planar_domain<Kernel> read_poly(const std::string& filename)
{
  std::ifstream is(filename);
  if(!is)
    throw Invalid_input(Cross_field_quad_meshing::internal::located_message(filename, 0, "cannot open file (missing or unreadable)"));
  return read_poly<Kernel>(is, filename);
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_POLY_H
