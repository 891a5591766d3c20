// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VALIDATOR_PARALLEL_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VALIDATOR_PARALLEL_3_H

// What the validator needs to run its passes in parallel and still give the same report for any
// number of threads: fixed chunks whose failures are merged in chunk order, and a union-find
// whose partition (hence every count made from it) does not depend on the order of the unions.

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// Failures found in one chunk: counts per kind and the first `keep` messages of each kind.
template <std::size_t K>
struct Chunk_failures_3
{
  std::array<std::size_t, K> counts{};
  std::vector<std::pair<int, std::string>> messages;
  static constexpr std::size_t keep = 5;
  bool wants(int c) const { return counts[std::size_t(c)] < keep; }
  void fail(int c, std::string m)
  {
    if(counts[std::size_t(c)]++ < keep) messages.emplace_back(c, std::move(m));
  }
  void count(int c) { ++counts[std::size_t(c)]; }
};

/// Calls `f(begin, end, chunk)` on [0, n) cut into chunks of `chunk_size`, in parallel when asked
/// and TBB is there; then `merge(chunk)` for every chunk in increasing order.
template <class F, class Merge>
void for_chunks(std::size_t n, std::size_t chunk_size, bool parallel, const F& f, const Merge& merge)
{
  const std::size_t chunks = (n + chunk_size - 1) / chunk_size;
  auto one = [&](std::size_t c) { f(c * chunk_size, std::min(n, (c + 1) * chunk_size), c); };
#ifdef CGAL_LINKED_WITH_TBB
  if(parallel && chunks > 1)
    tbb::parallel_for(std::size_t(0), chunks, one);
  else
#endif
  {
    (void)parallel;
    for(std::size_t c = 0; c < chunks; ++c) one(c);
  }
  for(std::size_t c = 0; c < chunks; ++c) merge(c);
}

/// Sorts [b, e) by `less`, in parallel when asked and TBB is there. `less` must be a total order
/// on the values (equal values indistinguishable), so the result does not depend on the threads.
template <class It, class Less>
void sort_values(It b, It e, const Less& less, bool parallel)
{
#ifdef CGAL_LINKED_WITH_TBB
  if(parallel && e - b > (1 << 16)) {
    tbb::parallel_sort(b, e, less);
    return;
  }
#endif
  (void)parallel;
  std::sort(b, e, less);
}

/// Per-thread accumulators of integer sums (order does not matter for them).
template <class T>
class Thread_sums
{
public:
  explicit Thread_sums(std::size_t n) : n_(n)
#ifdef CGAL_LINKED_WITH_TBB
    , ets_([n] { return std::vector<T>(n, T(0)); })
#else
    , one_(n, T(0))
#endif
  {}
  std::vector<T>& local()
  {
#ifdef CGAL_LINKED_WITH_TBB
    return ets_.local();
#else
    return one_;
#endif
  }
  std::vector<T> total()
  {
    std::vector<T> s(n_, T(0));
#ifdef CGAL_LINKED_WITH_TBB
    for(const auto& v : ets_)
      for(std::size_t i = 0; i < n_; ++i) s[i] += v[i];
#else
    s = one_;
#endif
    return s;
  }

private:
  std::size_t n_;
#ifdef CGAL_LINKED_WITH_TBB
  tbb::enumerable_thread_specific<std::vector<T>> ets_;
#else
  std::vector<T> one_;
#endif
};

/// Lock-free union-find: a root is linked below the smaller root, by compare-and-swap, so that
/// concurrent unions give the same partition as sequential ones. 4 bytes per element.
class Concurrent_union_find
{
public:
  explicit Concurrent_union_find(std::size_t n) : parent_(n)
  {
    for(std::size_t i = 0; i < n; ++i) parent_[i].store(std::uint32_t(i), std::memory_order_relaxed);
  }
  std::uint32_t find(std::uint32_t x)
  {
    for(;;) {
      std::uint32_t p = parent_[x].load(std::memory_order_relaxed);
      if(p == x) return x;
      const std::uint32_t g = parent_[p].load(std::memory_order_relaxed);
      if(g != p) parent_[x].compare_exchange_weak(p, g, std::memory_order_relaxed); // path halving
      x = g;
    }
  }
  void unite(std::uint32_t a, std::uint32_t b)
  {
    for(;;) {
      a = find(a);
      b = find(b);
      if(a == b) return;
      if(a > b) std::swap(a, b);
      std::uint32_t expected = b;
      if(parent_[b].compare_exchange_strong(expected, a, std::memory_order_relaxed)) return;
    }
  }
  bool is_root(std::uint32_t x) const { return parent_[x].load(std::memory_order_relaxed) == x; }

private:
  std::vector<std::atomic<std::uint32_t>> parent_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
