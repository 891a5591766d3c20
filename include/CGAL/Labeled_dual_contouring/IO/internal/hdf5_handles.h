// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Owning HDF5 identifiers, and HDF5's own error printing switched off while this package talks
// to the library: errors are reported as one line by the caller, not as HDF5's stack dump.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_HDF5_HANDLES_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_HDF5_HANDLES_H

#ifdef LDC_HAS_HDF5

#include <hdf5.h>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

class H5_handle
{
public:
  typedef herr_t (*Closer)(hid_t);
  H5_handle() = default;
  H5_handle(hid_t id, Closer close) : id_(id), close_(close) {}
  H5_handle(const H5_handle&) = delete;
  H5_handle& operator=(const H5_handle&) = delete;
  H5_handle(H5_handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5_handle& operator=(H5_handle&& o) noexcept
  {
    if(this != &o) { reset(); id_ = o.id_; close_ = o.close_; o.id_ = -1; }
    return *this;
  }
  ~H5_handle() { reset(); }
  void reset()
  {
    if(id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

class H5_quiet
{
public:
  H5_quiet()
  {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5_quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  H5_quiet(const H5_quiet&) = delete;
  H5_quiet& operator=(const H5_quiet&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif

#endif
