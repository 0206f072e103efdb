// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_ATOMIC_FILE_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_ATOMIC_FILE_H

#include <CGAL/Cross_field_quad_meshing/errors.h>

#include <atomic>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <random>
#include <string>
#include <system_error>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {

namespace internal {

// A name for a temporary file in the folder of `target`: ".<name>.tmp-<random>-<counter>".
// Same folder, so that the final rename stays on one file system and is atomic on POSIX.
inline std::filesystem::path temporary_path_next_to(const std::filesystem::path& target)
{
  static std::atomic<unsigned long> counter(0);
  std::random_device rd;
  const std::filesystem::path dir = target.parent_path();
  for(int attempt = 0; attempt < 100; ++attempt)
  {
    const std::string name = "." + target.filename().string() + ".tmp-" + std::to_string(rd() % 1000000007u)
                             + "-" + std::to_string(counter++);
    const std::filesystem::path p = dir.empty() ? std::filesystem::path(name) : dir / name;
    std::error_code ec;
    if(!std::filesystem::exists(p, ec))
      return p;
  }
  return target.string() + ".tmp";
}

inline void remove_quietly(const std::filesystem::path& p)
{
  std::error_code ec;
  std::filesystem::remove(p, ec);
}

// Prefixes `message` with the file name unless it already starts with it.
inline std::string message_naming(const std::string& filename, const std::string& message)
{
  if(message.compare(0, filename.size(), filename) == 0)
    return message;
  return Cross_field_quad_meshing::internal::located_message(filename, 0, message);
}

} // namespace internal

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief writes a file through a temporary file in the same folder, which is renamed onto `filename`
 * only when `writer` has succeeded.
 *
 * `writer` receives a stream opened in binary mode on the temporary file. If the temporary file cannot be
 * created, if `writer` throws, if the stream is in a failed state after `writer` returns (for example
 * because the disk is full), or if the final rename fails, the temporary file is removed, `filename` is left
 * as it was (absent or with its previous content), and an exception is thrown.
 *
 * \param filename the file to (over)write
 * \param writer a function that writes the whole content to the stream it receives; it reports its own
 *        failures by throwing (any `std::exception`) or by setting the stream's failbit
 *
 * \throws Invalid_input with a one-line message that names `filename` and the problem.
 */
inline void write_file_atomically(const std::string& filename, const std::function<void(std::ostream&)>& writer)
{
  namespace fs = std::filesystem;
  if(filename.empty())
    throw Invalid_input("cannot write a file with an empty name");
  const fs::path target(filename);
  std::error_code ec;
  const fs::path dir = target.parent_path();
  if(!dir.empty() && !fs::is_directory(dir, ec))
    throw Invalid_input(internal::message_naming(filename, "cannot write: folder '" + dir.string() + "' does not exist"));
  if(fs::is_directory(target, ec))
    throw Invalid_input(internal::message_naming(filename, "cannot write: it is a folder"));

  const fs::path tmp = internal::temporary_path_next_to(target);
  {
    std::ofstream os(tmp, std::ios::out | std::ios::binary | std::ios::trunc);
    if(!os)
    {
      internal::remove_quietly(tmp);
      throw Invalid_input(internal::message_naming(filename, "cannot write: cannot create a temporary file in '"
                                                   + (dir.empty() ? std::string(".") : dir.string()) + "'"));
    }
    try
    {
      writer(os);
      os.flush();
    }
    catch(const std::exception& e)
    {
      os.close();
      internal::remove_quietly(tmp);
      throw Invalid_input(internal::message_naming(filename, e.what()));
    }
    catch(...)
    {
      os.close();
      internal::remove_quietly(tmp);
      throw Invalid_input(internal::message_naming(filename, "cannot write: unknown error"));
    }
    if(!os)
    {
      os.close();
      internal::remove_quietly(tmp);
      throw Invalid_input(internal::message_naming(filename, "cannot write: output error (disk full?)"));
    }
    os.close();
    if(os.fail())
    {
      internal::remove_quietly(tmp);
      throw Invalid_input(internal::message_naming(filename, "cannot write: output error when closing the file"));
    }
  }
  fs::rename(tmp, target, ec);
  if(ec)
  {
    internal::remove_quietly(tmp);
    throw Invalid_input(internal::message_naming(filename, "cannot write: cannot rename the temporary file ("
                                                 + ec.message() + ")"));
  }
}

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_ATOMIC_FILE_H
