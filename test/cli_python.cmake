# SPDX-License-Identifier: GPL-3.0-or-later
# CLI checks written in Python (no module needed): each test/python/cli_*.py runs ldcmesh and
# inspects its output. cli_report.py also runs with --chromium (headless Chromium renders the page)
# under the label slow: Debian's chromium is a ~400 MB install, too much for every CI run.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  file(GLOB LDC_CLI_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/python/cli_*.py)
  set(env "LDC_SOURCE_DIR=${PROJECT_SOURCE_DIR};LDC_TEST_DATA_DIR=${CMAKE_CURRENT_LIST_DIR}/data;LDC_LDCMESH=$<TARGET_FILE:ldcmesh>;LDC_PROJECT_VERSION=${PROJECT_VERSION}")
  foreach(py ${LDC_CLI_PY_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${py})
    set_tests_properties(${name} PROPERTIES LABELS default TIMEOUT 300 ENVIRONMENT "${env}")
  endforeach()
  add_test(NAME cli_report_chromium COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/python/cli_report.py --chromium)
  set_tests_properties(cli_report_chromium PROPERTIES LABELS slow TIMEOUT 600 ENVIRONMENT "${env}")
endif()
