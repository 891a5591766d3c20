// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDC_BENCH_TBBMALLOC_SHIM_H
#define LDC_BENCH_TBBMALLOC_SHIM_H

// Mesh_3 with Parallel_tag allocates its work items with tbb::scalable_allocator, which lives in
// libtbbmalloc, and the bench targets link TBB::tbb only. Rather than compare a parallel mesher
// with a sequential Mesh_3, the two entry points are resolved here from libtbbmalloc at run time
// (the real TBB allocator, not a stand-in). When the build links TBB::tbbmalloc itself it defines
// LDC_BENCH_LINKED_WITH_TBBMALLOC and this file is empty. Include it in one translation unit.

#if defined(CGAL_LINKED_WITH_TBB) && !defined(LDC_BENCH_LINKED_WITH_TBBMALLOC)

#include <dlfcn.h>

#include <cstddef>
#include <cstdlib>

namespace ldc_bench {
namespace internal {

struct Tbbmalloc_entry_points
{
  void* (*malloc_fn)(std::size_t) = nullptr;
  void (*free_fn)(void*) = nullptr;
  bool from_tbbmalloc = false;

  Tbbmalloc_entry_points()
  {
    void* lib = dlopen("libtbbmalloc.so.2", RTLD_NOW | RTLD_GLOBAL);
    if(lib == nullptr) lib = dlopen("libtbbmalloc.so", RTLD_NOW | RTLD_GLOBAL);
    if(lib != nullptr) {
      malloc_fn = reinterpret_cast<void* (*)(std::size_t)>(dlsym(lib, "scalable_malloc"));
      free_fn = reinterpret_cast<void (*)(void*)>(dlsym(lib, "scalable_free"));
    }
    from_tbbmalloc = malloc_fn != nullptr && free_fn != nullptr;
    if(!from_tbbmalloc) { malloc_fn = &std::malloc; free_fn = &std::free; }
  }
};

// A function-local static: initialised once, thread-safely, on the first allocation.
inline const Tbbmalloc_entry_points& tbbmalloc_entry_points()
{
  static const Tbbmalloc_entry_points e;
  return e;
}

} // namespace internal

inline const char* scalable_allocator_origin()
{
  return internal::tbbmalloc_entry_points().from_tbbmalloc ? "libtbbmalloc (loaded at run time)"
                                                           : "malloc (libtbbmalloc not found)";
}

} // namespace ldc_bench

extern "C" void* scalable_malloc(std::size_t size)
{
  return ldc_bench::internal::tbbmalloc_entry_points().malloc_fn(size);
}

extern "C" void scalable_free(void* p)
{
  ldc_bench::internal::tbbmalloc_entry_points().free_fn(p);
}

#else

namespace ldc_bench {
inline const char* scalable_allocator_origin() { return "libtbbmalloc (linked)"; }
} // namespace ldc_bench

#endif

#endif
