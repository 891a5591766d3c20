# SPDX-License-Identifier: GPL-3.0-or-later
# One translation unit: each subcommand lives in its own header next to ldcmesh.cpp.
add_executable(ldcmesh ldcmesh.cpp)
target_link_libraries(ldcmesh PRIVATE LDC::Labeled_dual_contouring_IO CGAL::CGAL)
install(TARGETS ldcmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
