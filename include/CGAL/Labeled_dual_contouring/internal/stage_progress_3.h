// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_STAGE_PROGRESS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_STAGE_PROGRESS_3_H

#include <CGAL/Labeled_dual_contouring/internal/huge_pages.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Progress of a stage through `parameters::progress()`: a fraction of `total` steps, reported
// only once the stage has run `np.progress_delay_` seconds (short stages stay silent), and 1
// exactly once, when the stage is over, so that a display can tell the end from the last step.
class Stage_progress_3
{
public:
  Stage_progress_3(const parameters::Named_parameters& np, const char* name, std::size_t total)
    : cb_(np.progress_), name_(name), total_(total), delay_(np.progress_delay_), start_(std::chrono::steady_clock::now()) {}
  Stage_progress_3(const Stage_progress_3&) = delete;
  Stage_progress_3& operator=(const Stage_progress_3&) = delete;

  void step(std::size_t n = 1)
  {
    const std::size_t d = done_ += n;
    if(cb_) report(total_ ? double(d) / double(total_) : 0.0);
  }
  // For stages whose work is not a count of equal steps: at least `f` of it is done.
  void reach(double f)
  {
    if(cb_) report(f);
  }
  // The stage is over (before the object's end of scope, when the stage ends mid-block): 1 is
  // reported once, if anything was, and nothing after it.
  void finish()
  {
    std::lock_guard<std::mutex> lock(m_);
    if(cb_ && reported_ && !finished_) cb_(name_, 1.0);
    finished_ = true;
  }
  ~Stage_progress_3() { finish(); }

private:
  void report(double f)
  {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if(el < delay_) return;
    std::lock_guard<std::mutex> lock(m_);
    if(finished_) return;
    best_ = std::max(best_, std::min(f, 0.999));
    reported_ = true;
    cb_(name_, best_);
  }

  std::function<void(const std::string&, double)> cb_;
  std::string name_;
  std::size_t total_;
  double delay_;
  std::atomic<std::size_t> done_{0};
  std::mutex m_;
  double best_ = 0;
  bool reported_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

// Runs f(i) for i in [b, e), with TBB when asked and available. Callers write only to
// per-index storage, so the result never depends on the schedule.
class Layer_loop_3
{
public:
  explicit Layer_loop_3(bool parallel) : parallel_(parallel) {}
  template <class F>
  void operator()(std::size_t b, std::size_t e, const F& f) const
  {
    if(b >= e) return;
#ifdef CGAL_LINKED_WITH_TBB
    if(parallel_) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(b, e, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for(std::size_t i = r.begin(); i != r.end(); ++i) f(i);
      });
      return;
    }
#endif
    for(std::size_t i = b; i < e; ++i) f(i);
  }

private:
  bool parallel_;
};

// Wall time of each stage of a run, in the order the stages ran (Mesh_statistics_3::stage_seconds).
class Stage_clock_3
{
public:
  // Ends the running stage under `name` (added to a stage of that name that ran before: the
  // meshing passes of material_volumes_3.h), starts the next one, and returns the stage's seconds.
  double lap(const char* name)
  {
    const auto t = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t - last_).count();
    const auto it = std::find_if(times_.begin(), times_.end(), [name](const std::pair<std::string, double>& x) { return x.first == name; });
    if(it == times_.end()) times_.emplace_back(name, s);
    else it->second += s;
    last_ = t;
    return s;
  }
  // Seconds of the running stage so far.
  double running() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count(); }
  const std::vector<std::pair<std::string, double>>& times() const { return times_; }

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> times_;
};

// A layer loop that counts every finished layer into a stage's progress, so that a stage made of
// several loops reports one fraction over all of them.
template <class Loop>
struct Stepping_loop_3
{
  const Loop& loop;
  Stage_progress_3& progress;
  template <class F>
  void operator()(std::size_t b, std::size_t e, const F& f) const
  {
    loop(b, e, [&](std::size_t i) {
      f(i);
      progress.step();
    });
  }
};

// Grows `v` to `n` value-initialised elements in `steps` steps counted into `progress`: the first
// touch of a few hundred MB of fresh memory takes seconds on some machines (page faults; 4 s for
// 600 MB on the 2-core VMs of bench/README.md), which a single resize would spend silently. The
// huge-page hint (huge_pages.h) makes most of that cost go away where the kernel grants it.
template <class Vector>
void resize_with_progress_3(Vector& v, std::size_t n, std::size_t steps, Stage_progress_3& progress)
{
  steps = std::max<std::size_t>(1, steps);
  reserve_huge(v, n);
  for(std::size_t s = 1; s <= steps; ++s) {
    v.resize(n / steps * s + (s == steps ? n % steps : 0));
    progress.step();
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
