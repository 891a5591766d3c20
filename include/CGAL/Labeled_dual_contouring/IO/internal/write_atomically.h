// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_ATOMICALLY_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_ATOMICALLY_H

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

/// Writes through a temporary file next to `path`, renamed over it only when everything was
/// written, so that a failed write never leaves a partial file behind.
inline void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer)
{
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if(!out) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    try {
      writer(out);
      out.flush();
      if(!out) throw std::runtime_error(path + ": write error");
    } catch(...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  if(std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
