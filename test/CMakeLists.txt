# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test_*.cpp (default set) and per slow_*.cpp (large sweeps, CTest label
# "slow", left out of ./scripts/test; run them with  ctest --test-dir build -L slow).
# Each file is one translation unit: keep them few.
file(GLOB LDC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/slow_*.cpp)
# The sanitizer lane (LDC_SANITIZE) runs the default set only: the sweeps would take hours there.
if(LDC_SANITIZE)
  list(FILTER LDC_TEST_SOURCES EXCLUDE REGEX "/slow_[^/]*[.]cpp$")
endif()
foreach(src ${LDC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE LDC::Labeled_dual_contouring_IO CGAL::CGAL GTest::gtest_main)
  add_dependencies(${name} ldcmesh)
  target_compile_definitions(${name} PRIVATE
    LDC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LDC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    LDC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    LDC_LDCMESH="$<TARGET_FILE:ldcmesh>")
  if(name MATCHES "^slow_")
    set(label slow)
  else()
    set(label default)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endforeach()

# Shell-level checks (install + consumer project, CLI behaviour) register themselves in *.cmake here.
file(GLOB LDC_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${LDC_TEST_CMAKE})
  include(${f})
endforeach()
