// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_FILE_NAMES_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_FILE_NAMES_H

#include <cctype>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline std::string lower(std::string s)
{
  for(char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Formats are chosen by extension, whatever its case (".NII.GZ" is common on scanners' exports).
inline bool ends_with_nocase(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == lower(suffix);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
