# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module's tests: each test/python/test_*.py runs under the interpreter the module was
# built for, with the module's build directory on PYTHONPATH, from the source root (the README
# example's paths are relative to it).
if(TARGET labeled_dual_contouring)
  file(GLOB LDC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/python/test_*.py)
  foreach(py ${LDC_PYTHON_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python3_EXECUTABLE} ${py} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS default TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LDC_TEST_DATA_DIR=${CMAKE_CURRENT_LIST_DIR}/data;LDC_LDCMESH=$<TARGET_FILE:ldcmesh>;LDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
