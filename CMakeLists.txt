# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Labeled_dual_contouring VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_program(LDC_CCACHE ccache)
if(LDC_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LDC_CCACHE})
endif()

option(LDC_BUILD_TESTS "Build the test suite" ON)
option(LDC_BUILD_EXAMPLES "Build the examples" ON)
option(LDC_BUILD_BENCH "Build the benchmarks (they compile CGAL Mesh_3)" ON)

# Sanitizer lane (scripts/test --sanitize, its own build dir): every target with address and
# undefined-behaviour checks, and any report fatal, so a finding fails its test.
option(LDC_SANITIZE "Build with -fsanitize=address,undefined -fno-sanitize-recover=all" OFF)
if(LDC_SANITIZE)
  # -O1 -g: readable reports at a bearable speed; use with CMAKE_BUILD_TYPE=None (asserts stay on).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# CGAL::CGAL carries -frounding-math, which the exact predicates of EPICK rely on.
find_package(CGAL REQUIRED COMPONENTS ImageIO)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB QUIET)
find_package(ZLIB REQUIRED)
find_package(TIFF QUIET)
# Debian's NIFTIConfig.cmake points at files that are not installed; look the library up directly.
find_path(LDC_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(LDC_NIFTI2_LIBRARY nifti2)
find_library(LDC_ZNZ_LIBRARY znz)
if(LDC_NIFTI_INCLUDE_DIR AND LDC_NIFTI2_LIBRARY AND LDC_ZNZ_LIBRARY)
  set(NIFTI_FOUND TRUE)
endif()
find_package(Teem QUIET CONFIG PATHS /usr/lib/Teem-1.12.0)
# HDF5 (optional): the XDMF writer and the DREAM3D reader. Looked up directly: FindHDF5 needs the
# C language enabled, and Debian installs the serial build under hdf5/serial.
find_path(LDC_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial)
find_library(LDC_HDF5_LIBRARY NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial)
if(LDC_HDF5_INCLUDE_DIR AND LDC_HDF5_LIBRARY)
  set(LDC_HDF5_FOUND TRUE)
endif()

include(GNUInstallDirs)

# The package itself is header-only.
add_library(Labeled_dual_contouring INTERFACE)
add_library(LDC::Labeled_dual_contouring ALIAS Labeled_dual_contouring)
target_include_directories(Labeled_dual_contouring INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(Labeled_dual_contouring INTERFACE CGAL::CGAL Eigen3::Eigen)
if(TBB_FOUND)
  target_link_libraries(Labeled_dual_contouring INTERFACE TBB::tbb)
  target_compile_definitions(Labeled_dual_contouring INTERFACE CGAL_LINKED_WITH_TBB)
endif()

# Image readers: a second interface target, so that a user who only meshes in memory
# does not need the reader libraries.
add_library(Labeled_dual_contouring_IO INTERFACE)
add_library(LDC::Labeled_dual_contouring_IO ALIAS Labeled_dual_contouring_IO)
target_link_libraries(Labeled_dual_contouring_IO INTERFACE Labeled_dual_contouring CGAL::CGAL_ImageIO ZLIB::ZLIB)
if(TIFF_FOUND)
  target_link_libraries(Labeled_dual_contouring_IO INTERFACE TIFF::TIFF)
  target_compile_definitions(Labeled_dual_contouring_IO INTERFACE LDC_HAS_TIFF)
endif()
if(NIFTI_FOUND)
  target_include_directories(Labeled_dual_contouring_IO INTERFACE ${LDC_NIFTI_INCLUDE_DIR})
  target_link_libraries(Labeled_dual_contouring_IO INTERFACE ${LDC_NIFTI2_LIBRARY} ${LDC_ZNZ_LIBRARY} ZLIB::ZLIB m)
  target_compile_definitions(Labeled_dual_contouring_IO INTERFACE LDC_HAS_NIFTI)
endif()
if(Teem_FOUND)
  target_include_directories(Labeled_dual_contouring_IO INTERFACE ${Teem_INCLUDE_DIRS})
  find_library(LDC_TEEM_LIBRARY teem HINTS ${Teem_LIBRARY_DIRS} /usr/lib)
  target_link_libraries(Labeled_dual_contouring_IO INTERFACE ${LDC_TEEM_LIBRARY})
  target_compile_definitions(Labeled_dual_contouring_IO INTERFACE LDC_HAS_TEEM)
endif()
if(LDC_HDF5_FOUND)
  target_include_directories(Labeled_dual_contouring_IO INTERFACE ${LDC_HDF5_INCLUDE_DIR})
  target_link_libraries(Labeled_dual_contouring_IO INTERFACE ${LDC_HDF5_LIBRARY})
  target_compile_definitions(Labeled_dual_contouring_IO INTERFACE LDC_HAS_HDF5)
endif()

add_subdirectory(src)

# Python module (optional): needs pybind11 and Python's headers. Debian's interpreter by default,
# since a python3 earlier on PATH (pyenv, conda) cannot see Debian's numpy and meshio.
option(LDC_BUILD_PYTHON "Build the Python module labeled_dual_contouring" ON)
if(LDC_BUILD_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "Python module not built (needs Python 3 headers and pybind11: scripts/install-deps)")
  endif()
endif()
if(LDC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LDC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LDC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# Installation and CMake package.
install(DIRECTORY include/CGAL DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Labeled_dual_contouring Labeled_dual_contouring_IO EXPORT LDCTargets)
install(EXPORT LDCTargets NAMESPACE LDC::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Labeled_dual_contouring)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/Labeled_dual_contouringConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/Labeled_dual_contouringConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Labeled_dual_contouring)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/Labeled_dual_contouringConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/Labeled_dual_contouringConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/Labeled_dual_contouringConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Labeled_dual_contouring)
