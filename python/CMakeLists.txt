# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module, built into ${PROJECT_BINARY_DIR}/python (put that directory on PYTHONPATH).
# NO_EXTRAS: no LTO, which would double the compile time of the CGAL-heavy translation unit.
pybind11_add_module(labeled_dual_contouring MODULE NO_EXTRAS labeled_dual_contouring.cpp)
target_link_libraries(labeled_dual_contouring PRIVATE LDC::Labeled_dual_contouring_IO CGAL::CGAL)
set_target_properties(labeled_dual_contouring PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
set(LDC_PYTHON_MODULE_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
