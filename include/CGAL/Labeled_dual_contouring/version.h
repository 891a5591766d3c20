// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_VERSION_H
#define CGAL_LABELED_DUAL_CONTOURING_VERSION_H

// Kept equal to project(... VERSION) in CMakeLists.txt (test/cli_version_help.cmake checks it).
#define CGAL_LABELED_DUAL_CONTOURING_VERSION_MAJOR 0
#define CGAL_LABELED_DUAL_CONTOURING_VERSION_MINOR 1
#define CGAL_LABELED_DUAL_CONTOURING_VERSION_PATCH 0
#define CGAL_LABELED_DUAL_CONTOURING_VERSION_STRING "0.1.0"

#endif
