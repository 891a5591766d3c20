// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The fraction of an image read so far, for `Read_options::progress`.
//
// Most of the time of a read is spent inside one call of a decoder (teem's nrrdLoad, niftilib's
// nifti_image_read, ImageIO, HDF5's H5Dread), none of which tells how far it has got. What the
// kernel counts does not depend on the decoder: the bytes this process has read from files
// (`rchar` of /proc/self/io), against the bytes the reader's passes over the file will read,
// give the fraction while a decoder runs. Each reader declares those passes (`expect_file_bytes`)
// once it has checked the header; the conversion into a label image that follows reports by
// itself. Where /proc/self/io cannot be read, only the conversion moves the fraction.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_PROGRESS_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_PROGRESS_H

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <thread>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

/// Bytes this process has read through read(2)-like calls (page-cache hits included), or -1.
inline std::int64_t bytes_read_by_process()
{
#if defined(__linux__)
  std::FILE* f = std::fopen("/proc/self/io", "r");
  if(!f) return -1;
  char line[128];
  std::int64_t rchar = -1;
  while(std::fgets(line, sizeof line, f))
    if(std::strncmp(line, "rchar:", 6) == 0) {
      long long v = 0;
      if(std::sscanf(line + 6, "%lld", &v) == 1) rchar = v;
      break;
    }
  std::fclose(f);
  return rchar;
#else
  return -1;
#endif
}

class Read_progress
{
public:
  /// Share of the fraction given to reading the file(s); the conversion gets the rest. Measured
  /// on a 512^3 uint16 NRRD (raw: 0.45 s read, 0.15 s conversion) and its gzip twin.
  static constexpr double read_share = 0.75;

  /// Polls every `period` while the reader runs; does nothing without `report`.
  explicit Read_progress(std::function<void(double)> report,
                         std::chrono::milliseconds period = std::chrono::milliseconds(100))
    : report_(std::move(report)), start_(report_ ? bytes_read_by_process() : -1)
  {
    previous_ = active();
    active() = this;
    if(report_ && start_ >= 0)
      poller_ = std::thread([this, period] {
        std::unique_lock<std::mutex> lock(m_);
        while(!stop_) {
          cv_.wait_for(lock, period);
          if(!stop_) poll_locked();
        }
      });
  }
  ~Read_progress()
  {
    active() = previous_;
    if(poller_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(m_);
        stop_ = true;
      }
      cv_.notify_all();
      poller_.join();
    }
  }
  Read_progress(const Read_progress&) = delete;
  Read_progress& operator=(const Read_progress&) = delete;

  /// The read running on this thread, if it reports.
  static Read_progress*& active()
  {
    static thread_local Read_progress* p = nullptr;
    return p;
  }

  /// The reader will read `bytes` more from files (summed over its passes).
  void expect(std::uint64_t bytes)
  {
    std::lock_guard<std::mutex> lock(m_);
    expected_ += bytes;
  }
  /// Samples the bytes read now (the poller does this on its own; public for tests).
  void poll()
  {
    std::lock_guard<std::mutex> lock(m_);
    poll_locked();
  }
  /// For readers that know how far they are (page by page): fraction `f` of the file is read.
  void read_part(double f)
  {
    std::lock_guard<std::mutex> lock(m_);
    send(read_share * std::min(0.99, f));
  }
  /// `done` of the `n` voxels are converted: the file is read.
  void converted(std::uint64_t done, std::uint64_t n)
  {
    std::lock_guard<std::mutex> lock(m_);
    send(read_share + (1 - read_share) * (n == 0 ? 1.0 : double(done) / double(n)));
  }
  /// The image is complete.
  void finish()
  {
    std::lock_guard<std::mutex> lock(m_);
    send(1.0);
  }
  double last_fraction() const
  {
    std::lock_guard<std::mutex> lock(m_);
    return last_;
  }

private:
  void poll_locked()
  {
    if(start_ < 0 || expected_ == 0 || last_ >= read_share) return;
    const std::int64_t now = bytes_read_by_process();
    if(now < start_) return;
    // Headers and retries can read more than declared: never claim the read is over.
    const double f = std::min(0.99, double(now - start_) / double(expected_));
    send(read_share * f);
  }
  // Fractions only rise; a report of 1 is the last.
  void send(double f)
  {
    if(!report_ || f <= last_ || last_ >= 1) return;
    last_ = f;
    report_(f);
  }

  std::function<void(double)> report_;
  std::int64_t start_;
  std::uint64_t expected_ = 0;
  double last_ = 0;
  Read_progress* previous_ = nullptr;
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread poller_;
};

/// For readers whose passes are not whole files: `bytes` more will be read.
inline void expect_bytes(std::uint64_t bytes)
{
  if(Read_progress* p = Read_progress::active()) p->expect(bytes);
}

/// For readers that count themselves: fraction `f` of the file is read.
inline void report_read(double f)
{
  if(Read_progress* p = Read_progress::active()) p->read_part(f);
}

/// For the conversion loops: `done` of `n` voxels are in the label image.
inline void report_converted(std::uint64_t done, std::uint64_t n)
{
  if(Read_progress* p = Read_progress::active()) p->converted(done, n);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
