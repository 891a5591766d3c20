// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HUGE_PAGES_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HUGE_PAGES_H

// First touches of the mesh-sized arrays (hundreds of MB) cost a page fault per 4 kB, a tenth
// of the validator's time on a virtual machine; transparent huge pages, where the kernel offers
// them on request ("madvise" mode), cut that by 512. A hint only: nothing changes elsewhere.

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// Asks for huge pages on the 2 MB-aligned part of [p, p + bytes), not touched yet.
inline void advise_huge_pages(const void* p, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const std::uintptr_t huge = std::uintptr_t(1) << 21;
  if(bytes < 4 * huge) return;
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if(e > b) (void)madvise(reinterpret_cast<void*>(b), std::size_t(e - b), MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// `v.reserve(n)` with the hint above.
template <class Vector>
void reserve_huge(Vector& v, std::size_t n)
{
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(typename Vector::value_type));
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
