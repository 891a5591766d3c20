# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB LDC_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${LDC_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE LDC::Labeled_dual_contouring_IO CGAL::CGAL)
  target_compile_definitions(${name} PRIVATE LDC_EXAMPLE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
