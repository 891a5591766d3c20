// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// --max-memory: parsing, the default (the machine's available memory) and what the process
// already holds, so that the mesher's prediction of its own peak can be compared with a limit on
// the whole process.
#ifndef LDCMESH_CLI_MEMORY_H
#define LDCMESH_CLI_MEMORY_H

#include "cli_common.h"

#include <CGAL/Labeled_dual_contouring/Memory_limit_error.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace ldcmesh {

/// "512M", "4G", "1.5G", "100000" (bytes), "none" (0: no limit). K, M, G, T are powers of 1024.
inline std::size_t parse_memory_size(const std::string& option, const char* text)
{
  const std::string t = text;
  if(t == "none") return 0;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  std::string unit = end ? std::string(end) : std::string();
  for(char& c : unit) c = char(std::toupper((unsigned char)c));
  if(!unit.empty() && unit.back() == 'B') unit.pop_back();
  double scale = 1;
  if(unit == "K") scale = 1024.0;
  else if(unit == "M") scale = 1024.0 * 1024;
  else if(unit == "G") scale = 1024.0 * 1024 * 1024;
  else if(unit == "T") scale = 1024.0 * 1024 * 1024 * 1024;
  else if(!unit.empty()) end = const_cast<char*>(text); // force the error below
  const double bytes = v * scale;
  if(errno != 0 || end == text || !(bytes >= 1) || bytes > 1e18 || t.empty() || t[0] == '-')
    throw Usage_error(option + " expects a size such as 512M, 4G or none, got '" + t + "'");
  return std::size_t(bytes);
}

/// A "Key:   N kB" line of a /proc file, in bytes; 0 when absent.
inline std::size_t proc_kilobytes(const char* file, const std::string& key)
{
  std::ifstream in(file);
  std::string line;
  while(std::getline(in, line))
    if(line.compare(0, key.size(), key) == 0 && line.size() > key.size() && line[key.size()] == ':') {
      std::istringstream s(line.substr(key.size() + 1));
      std::uint64_t kb = 0;
      if(s >> kb) return std::size_t(kb) * 1024;
    }
  return 0;
}

/// The default limit: MemAvailable of /proc/meminfo (0, no limit, when it cannot be read).
inline std::size_t available_memory_bytes() { return proc_kilobytes("/proc/meminfo", "MemAvailable"); }

/// What this process holds now (the image read, the libraries): VmRSS.
inline std::size_t resident_memory_bytes() { return proc_kilobytes("/proc/self/status", "VmRSS"); }

/// The part of `limit` left to the mesher, after what the process already holds. Throws the
/// refusal itself when nothing is left.
inline std::size_t mesher_memory_budget(const std::string& image_path, std::size_t limit, std::size_t in_use)
{
  if(limit == 0) return 0;
  if(in_use >= limit)
    throw std::runtime_error(image_path + ": needs about " + CGAL::Labeled_dual_contouring::memory_size_text(in_use)
                             + " before meshing, limit " + CGAL::Labeled_dual_contouring::memory_size_text(limit)
                             + " (--max-memory)");
  return limit - in_use;
}

/// The mesher's refusal restated for the whole process: "PATH: needs about X GB, limit Y GB".
inline std::runtime_error memory_refusal(const std::string& image_path,
                                         const CGAL::Labeled_dual_contouring::Memory_limit_error& e,
                                         std::size_t in_use)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  return std::runtime_error(image_path + ": needs about " + LDC::memory_size_text(e.needed_bytes + in_use) + ", limit "
                            + LDC::memory_size_text(e.limit_bytes + in_use) + " (--max-memory)");
}

} // namespace ldcmesh

#endif
