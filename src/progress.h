// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDCMESH_PROGRESS_H
#define LDCMESH_PROGRESS_H

// One status line on stderr, redrawn in place, for stages that run longer than a second: the
// stage, its fraction done and the time left when the fraction is known, the time spent when it
// is not. Only on a terminal: a pipe or a log file gets nothing, whatever the options.

#include "cli_common.h"

#include <CGAL/Labeled_dual_contouring/IO/internal/write_atomically.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <mutex>
#include <ostream>
#include <streambuf>
#include <string>
#include <thread>
#include <unistd.h>

namespace ldcmesh {

class Progress_display
{
  typedef std::chrono::steady_clock Clock;

public:
  /// `command`: "ldcmesh mesh"; `enabled`: false for --quiet. Environment LDCMESH_PROGRESS_AFTER
  /// (seconds, default 1) moves the threshold, for tests.
  Progress_display(const std::string& command, bool enabled)
    : command_(command), enabled_(enabled && ::isatty(STDERR_FILENO) == 1)
  {
    if(const char* e = std::getenv("LDCMESH_PROGRESS_AFTER")) after_ = std::atof(e);
    if(enabled_) ticker_ = std::thread([this] { run(); });
  }
  ~Progress_display()
  {
    if(!enabled_) return;
    {
      std::lock_guard<std::mutex> lock(m_);
      // Leaving by an exception: the stage did not finish, its error line follows.
      if(std::uncaught_exceptions() > 0 && shown_) std::fputs("\n", stderr);
      else finish_line();
      stop_ = true;
    }
    cv_.notify_all();
    ticker_.join();
  }
  Progress_display(const Progress_display&) = delete;
  Progress_display& operator=(const Progress_display&) = delete;

  bool enabled() const { return enabled_; }

  /// A stage starts whose fraction is unknown (or not yet known).
  void begin(const std::string& stage) { set(stage, -1); }
  /// Fraction `f` in [0, 1] of `stage` done; a new name starts a new stage. Thread-safe.
  void update(const std::string& stage, double f) { set(stage, f); }
  /// The current stage is over.
  void end()
  {
    if(!enabled_) return;
    std::lock_guard<std::mutex> lock(m_);
    finish_line();
    stage_.clear();
  }
  /// For a library function that reports fractions of one stage: `update(stage, f)`, or an empty
  /// function when the display is off (so that the callee skips its reports).
  std::function<void(double)> reporter(const std::string& stage)
  {
    if(!enabled_) return {};
    return [this, stage](double f) { update(stage, f); };
  }
  /// Seconds a stage runs before it is shown (LDCMESH_PROGRESS_AFTER).
  double delay() const { return after_; }
  /// For `parameters::progress()` with `parameters::progress_delay(delay())`: the library reports a
  /// stage once it has run that long (so it is shown at once), and fraction 1 when it ends.
  std::function<void(const std::string&, double)> callback()
  {
    return [this](const std::string& s, double f) {
      set(s, f, true);
      if(f >= 1) end();
    };
  }

private:
  // `waited`: the caller only reports stages that already ran a second.
  void set(const std::string& stage, double f, bool waited = false)
  {
    if(!enabled_) return;
    std::lock_guard<std::mutex> lock(m_);
    const Clock::time_point now = Clock::now();
    if(stage != stage_) {
      finish_line();
      stage_ = stage;
      start_ = waited ? now - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(after_)) : now;
      f0_ = f;
      t0_ = now;
      waited_ = waited;
    }
    if(f >= 0 && f0_ < 0) { f0_ = f; t0_ = now; }
    f_ = f;
    if(!shown_ && (after_ <= 0 || waited_)) draw(false);  // shown at once
  }

  // Under m_: redraws the line once the stage has run `after_` seconds.
  void draw(bool final_line)
  {
    if(stage_.empty()) return;
    const Clock::time_point now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if(!shown_ && !waited_ && elapsed < after_) return;
    char buf[160];
    if(f_ >= 0) {
      const double f = final_line || f_ > 1 ? 1.0 : f_;
      const double rate_time = std::chrono::duration<double>(now - t0_).count();
      std::string left;
      if(final_line)
        left = "done in " + seconds_text(elapsed);
      else if(f >= f0_ + 0.01 && rate_time > 0.2)  // a header's few bytes say nothing of the rate
        left = seconds_text(rate_time / (f - f0_) * (1 - f)) + " left";
      else
        left = "estimating time left";
      std::snprintf(buf, sizeof buf, "\r%s: %-11s %3d%%  %-24s", command_.c_str(), stage_.c_str(),
                    int(f * 100 + (final_line ? 0.5 : 0)), left.c_str());
    } else {
      std::snprintf(buf, sizeof buf, "\r%s: %-11s %s%-22s", command_.c_str(), stage_.c_str(),
                    final_line ? "done in " : "", seconds_text(elapsed).c_str());
    }
    std::fputs(buf, stderr);
    if(final_line) std::fputs("\n", stderr);
    std::fflush(stderr);
    shown_ = !final_line;
  }
  void finish_line()
  {
    if(shown_) draw(true);
    shown_ = false;
  }
  static std::string seconds_text(double s)
  {
    char buf[32];
    if(s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s < 1 ? 1.0 : s);
    else if(s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%d h %02d min", int(s) / 3600, (int(s) / 60) % 60);
    return buf;
  }
  void run()
  {
    std::unique_lock<std::mutex> lock(m_);
    while(!stop_) {
      cv_.wait_for(lock, std::chrono::milliseconds(250));
      if(!stop_) draw(false);
    }
  }

  std::string command_;
  bool enabled_;
  double after_ = 1.0;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread ticker_;
  bool stop_ = false, shown_ = false, waited_ = false;
  std::string stage_;
  Clock::time_point start_, t0_;
  double f_ = -1, f0_ = -1;
};

/// Lets the library's stages report to `display` (nothing when it is off: no callback costs).
/// Returns `np`, so that it can end a chain of named parameters.
inline CGAL::Labeled_dual_contouring::parameters::Named_parameters&
attach_progress(Progress_display& display, CGAL::Labeled_dual_contouring::parameters::Named_parameters& np)
{
  if(display.enabled()) np.progress(display.callback()).progress_delay(display.delay());
  return np;
}

/// `options` (the image reader's) with their fraction read shown as `stage` on `display`.
template <class Read_options>
Read_options with_progress(Progress_display& display, const std::string& stage, Read_options options)
{
  options.progress = display.reporter(stage);
  return options;
}

/// Counts the bytes a writer puts through it, for the progress of the write stage.
class Counting_buffer : public std::streambuf
{
public:
  Counting_buffer(std::streambuf* to, const std::function<void(std::size_t)>& on_bytes)
    : to_(to), on_bytes_(on_bytes) {}

protected:
  int_type overflow(int_type c) override
  {
    if(traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    count(1);
    return to_->sputc(traits_type::to_char_type(c));
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override
  {
    count(std::size_t(n));
    return to_->sputn(s, n);
  }
  int sync() override { return to_->pubsync(); }

private:
  void count(std::size_t n)
  {
    bytes_ += n;
    if(bytes_ >= next_) {
      on_bytes_(bytes_);
      next_ = bytes_ + (1u << 20);
    }
  }
  std::streambuf* to_;
  std::function<void(std::size_t)> on_bytes_;
  std::size_t bytes_ = 0, next_ = 0;
};

/// A rough size of `path` for the write stage's progress (ASCII figures; binary formats are smaller,
/// which only makes the estimate of the time left pessimistic).
inline std::size_t estimated_output_bytes(const std::string& path, const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& m)
{
  if(ends_with_nocase(path, ".off") || ends_with_nocase(path, ".ply"))
    return 40 * m.points.size() + 30 * m.interface_triangles.size();
  if(ends_with_nocase(path, ".vtu")) return 24 * m.points.size() + 33 * m.tetrahedra.size();
  return 45 * m.points.size() + 38 * m.tetrahedra.size() + 32 * m.interface_triangles.size();
}

/// Runs `writer` on a stream that reports, through `display`, `done + bytes so far` out of
/// `total` expected bytes (an estimate; the fraction stops short of 1 until the end).
inline void write_with_progress(std::ostream& out, Progress_display& display, const std::string& stage,
                                std::size_t done, std::size_t total,
                                const std::function<void(std::ostream&)>& writer)
{
  if(!display.enabled()) { writer(out); return; }
  Counting_buffer buf(out.rdbuf(), [&](std::size_t n) {
    const double f = total ? double(done + n) / double(total) : 0.0;
    display.update(stage, f < 0.99 ? f : 0.99);
  });
  std::ostream counted(&buf);
  counted.exceptions(out.exceptions());
  writer(counted);
  counted.flush();
  if(!counted) out.setstate(std::ios::badbit);
}

/// Writes `mesh` to every path (format by extension) all or none, in the stage "write" of
/// `display`: `done` of `total` estimated bytes are already written (by earlier files).
inline void write_meshes_atomically(Progress_display& display, const std::vector<std::string>& paths,
                                    const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& mesh,
                                    const CGAL::Labeled_dual_contouring::IO::Mesh_write_options& options,
                                    std::size_t done, std::size_t total)
{
  namespace IO = CGAL::Labeled_dual_contouring::IO;
  std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> writes;
  for(const std::string& path : paths)
    writes.emplace_back(path, [&, path](std::ostream& s) {
      write_with_progress(s, display, "write", done, total,
                          [&](std::ostream& o) { IO::write_tetrahedral_mesh_3(o, path, mesh, options); });
      done += estimated_output_bytes(path, mesh);
    });
  IO::internal::write_all_atomically(writes);
}

} // namespace ldcmesh

#endif
