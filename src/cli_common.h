// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDCMESH_CLI_COMMON_H
#define LDCMESH_CLI_COMMON_H

#include <CGAL/Labeled_dual_contouring/IO/internal/file_names.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_atomically.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ldcmesh {

/// A wrong option or argument: reported on one line, exit code 2.
struct Usage_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

using CGAL::Labeled_dual_contouring::IO::internal::write_atomically;

/// A positive integer option value (at most 2^30, which no grid axis or cell size exceeds).
inline std::size_t parse_positive_size(const std::string& option, const char* text)
{
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if(errno != 0 || end == text || *end != '\0' || v == 0 || text[0] == '-' || v > (1ull << 30))
    throw Usage_error(option + " expects positive integers, got '" + text + "'");
  return std::size_t(v);
}

inline double parse_positive_double(const std::string& option, const char* text)
{
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if(end == text || *end != '\0' || !(v > 0) || !std::isfinite(v))
    throw Usage_error(option + " expects positive numbers, got '" + text + "'");
  return v;
}

inline std::string json_string(const std::string& s)
{
  std::string out = "\"";
  for(unsigned char c : s) {
    if(c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if(c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

/// Fails before the work starts when an output could not be written at the end (a mesh of a large
/// image takes a while; losing it to a typo in a directory name is not acceptable).
inline void check_writable(const std::string& path)
{
  const std::string::size_type slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if(::access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
}

using CGAL::Labeled_dual_contouring::IO::internal::ends_with_nocase;

} // namespace ldcmesh

#endif
