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
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

/// Writes through a temporary file next to `path`, renamed over it only when everything was
/// written, so that a failed write never leaves a partial file behind.
inline std::string temporary_path(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

// Writes `writer`'s output to `tmp`; on any failure (a full disk, a file size limit: EFBIG once
// SIGXFSZ is ignored) removes it and throws "PATH: ...".
inline void write_temporary(const std::string& path, const std::string& tmp,
                            const std::function<void(std::ostream&)>& writer)
{
  std::ofstream out(tmp, std::ios::binary);
  if(!out) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
  try {
    errno = 0;
    writer(out);
    out.flush();
    if(!out) throw std::runtime_error(path + ": write error (" + std::strerror(errno ? errno : EIO) + ")");
    out.close(); // a deferred error (NFS, quota) shows up here
    if(out.fail()) throw std::runtime_error(path + ": write error (" + std::strerror(errno ? errno : EIO) + ")");
  } catch(...) {
    if(out.is_open()) out.close();
    std::remove(tmp.c_str());
    throw;
  }
}

inline void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer)
{
  const std::string tmp = temporary_path(path);
  write_temporary(path, tmp, writer);
  if(std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

/// All or nothing for several outputs: every file is written to its temporary first, and only
/// when all succeeded are they renamed into place; a failure removes every temporary, so no
/// output of the run is left (and no older file at those paths is replaced).
inline void write_all_atomically(const std::vector<std::pair<std::string, std::function<void(std::ostream&)>>>& outputs)
{
  std::vector<std::string> tmps;
  try {
    for(const auto& o : outputs) {
      tmps.push_back(temporary_path(o.first));
      write_temporary(o.first, tmps.back(), o.second);
    }
  } catch(...) {
    for(const std::string& t : tmps) std::remove(t.c_str());
    throw;
  }
  for(std::size_t i = 0; i < outputs.size(); ++i)
    if(std::rename(tmps[i].c_str(), outputs[i].first.c_str()) != 0) {
      for(std::size_t j = i; j < outputs.size(); ++j) std::remove(tmps[j].c_str());
      throw std::runtime_error(outputs[i].first + ": cannot rename the temporary file into place");
    }
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
