// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// For the determinism gates of test_mesh_2.cpp and test_mesh_3.cpp.
#ifndef LDC_TEST_TBB_THREADS_H
#define LDC_TEST_TBB_THREADS_H

#include <cstddef>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#endif

// Runs f with at most `threads` TBB threads: the meshers' loops, the repair and the statistics
// all run through TBB when the package is built with it.
template <class F>
void with_tbb_threads(int threads, const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  arena.execute(f);
#else
  (void)threads;
  f();
#endif
}

#endif
