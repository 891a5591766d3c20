// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_MEMORY_LIMIT_ERROR_H
#define CGAL_LABELED_DUAL_CONTOURING_MEMORY_LIMIT_ERROR_H

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {

/// "3.2 GB", "512 MB", "40 kB": binary units (1 GB = 2^30 bytes), as `--max-memory 4G` reads them.
inline std::string memory_size_text(std::size_t bytes)
{
  char buf[48];
  const double b = double(bytes);
  if(b >= double(1ull << 30)) std::snprintf(buf, sizeof buf, "%.3g GB", b / double(1ull << 30));
  else if(b >= double(1ull << 20)) std::snprintf(buf, sizeof buf, "%.3g MB", b / double(1ull << 20));
  else std::snprintf(buf, sizeof buf, "%.3g kB", b / 1024.0);
  return buf;
}

/// \ingroup PkgLabeledDualContouringRef
/// Thrown by the meshers when `parameters::max_memory(limit)` is given and the peak they predict
/// from the cell, piece and element counts (before the large allocations) exceeds it.
/// `what()` is "WHO: needs about X GB, limit Y GB".
struct Memory_limit_error : std::runtime_error
{
  Memory_limit_error(const std::string& who, std::size_t needed, std::size_t limit)
    : std::runtime_error(who + ": needs about " + memory_size_text(needed) + ", limit " + memory_size_text(limit)),
      needed_bytes(needed), limit_bytes(limit) {}
  std::size_t needed_bytes;
  std::size_t limit_bytes;
};

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
