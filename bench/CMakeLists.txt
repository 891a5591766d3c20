# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB LDC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${LDC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE LDC::Labeled_dual_contouring_IO CGAL::CGAL)
  target_compile_definitions(${name} PRIVATE LDC_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  target_compile_definitions(${name} PRIVATE LDC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Mesh_3's Parallel_tag allocates through TBB's scalable allocator (libtbbmalloc).
  if(TBB_FOUND)
    target_link_libraries(${name} PRIVATE TBB::tbbmalloc)
  endif()
endforeach()
# bench_check runs the command-line tool as a user would.
if(TARGET bench_check AND TARGET ldcmesh)
  target_compile_definitions(bench_check PRIVATE LDC_LDCMESH="$<TARGET_FILE:ldcmesh>")
  add_dependencies(bench_check ldcmesh)
endif()
