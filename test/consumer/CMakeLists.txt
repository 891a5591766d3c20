# SPDX-License-Identifier: GPL-3.0-or-later
# A project outside the source tree that uses the installed package (see ../install_consumer.cmake).
cmake_minimum_required(VERSION 3.16)
project(LDC_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Labeled_dual_contouring 0.1 REQUIRED)

# The headers must come from the installation, not from the source tree.
if(LDC_EXPECTED_PREFIX)
  get_target_property(inc LDC::Labeled_dual_contouring INTERFACE_INCLUDE_DIRECTORIES)
  foreach(dir ${inc})
    string(FIND "${dir}" "${LDC_EXPECTED_PREFIX}" at)
    if(NOT at EQUAL 0)
      message(FATAL_ERROR "LDC::Labeled_dual_contouring includes ${dir}, outside ${LDC_EXPECTED_PREFIX}")
    endif()
  endforeach()
endif()

add_executable(app main.cpp)
target_link_libraries(app LDC::Labeled_dual_contouring)

add_executable(app_io main_io.cpp)
target_link_libraries(app_io LDC::Labeled_dual_contouring_IO)
