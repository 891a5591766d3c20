# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module's tests: each test/python/test_*.py runs under the interpreter the module was
# built for, with the module's build directory on PYTHONPATH, from the source root (the README
# example's paths are relative to it).
if(TARGET labeled_dual_contouring)
  set(LDC_PYTHON_TEST_ENV "")
  if(LDC_SANITIZE)
    # The interpreter is not instrumented: the sanitizer runtime must come first, and libstdc++ with
    # it (else ASan's __cxa_throw interceptor finds no real function when the module throws).
    # CPython does not free everything at exit, so leak detection is off for these tests only.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE LDC_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE LDC_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(LDC_PYTHON_TEST_ENV ";LD_PRELOAD=${LDC_LIBASAN} ${LDC_LIBSTDCXX};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:allocator_may_return_null=1")
  endif()
  file(GLOB LDC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/python/test_*.py)
  foreach(py ${LDC_PYTHON_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python3_EXECUTABLE} ${py} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS default TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LDC_TEST_DATA_DIR=${CMAKE_CURRENT_LIST_DIR}/data;LDC_LDCMESH=$<TARGET_FILE:ldcmesh>;LDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}${LDC_PYTHON_TEST_ENV}")
  endforeach()
endif()
