// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDCMESH_CLI_COMMON_H
#define LDCMESH_CLI_COMMON_H

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ldcmesh {

/// A wrong option or argument: reported on one line, exit code 2.
struct Usage_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Writes through a temporary file in the same directory, renamed into place only when the writer
/// succeeded, so that a failed run never leaves a half-written file behind.
inline void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer)
{
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if(!out) throw std::runtime_error("cannot write '" + path + "'");
    try {
      writer(out);
      out.flush();
      if(!out) throw std::runtime_error("write error on '" + path + "'");
    } catch(...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  if(std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename temporary file to '" + path + "'");
  }
}

inline bool ends_with(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace ldcmesh

#endif
