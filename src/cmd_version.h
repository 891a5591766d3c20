// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDCMESH_CMD_VERSION_H
#define LDCMESH_CMD_VERSION_H

// ldcmesh --version: this package and the libraries it was built with (TBB also as loaded at run
// time, which can differ).

#include <CGAL/Labeled_dual_contouring/version.h>
#include <CGAL/version.h>
#include <Eigen/Core>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/version.h>
#endif

#include <ostream>

namespace ldcmesh {

inline void print_versions(std::ostream& out)
{
  out << "ldcmesh (Labeled_dual_contouring) " << CGAL_LABELED_DUAL_CONTOURING_VERSION_STRING << "\n"
      << "CGAL " << CGAL_VERSION_STR << "\n"
      << "Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\n";
#ifdef CGAL_LINKED_WITH_TBB
  out << "TBB " << TBB_VERSION_STRING << " (run time " << TBB_runtime_version() << ")\n";
#else
  out << "TBB none (built without TBB: single-threaded)\n";
#endif
}

} // namespace ldcmesh

#endif
