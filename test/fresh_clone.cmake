# SPDX-License-Identifier: GPL-3.0-or-later
#
# Self-containment check. Included from test/CMakeLists.txt, this file registers the CTest test
# "fresh_clone" (label slow: it builds the whole package again); run by that test (cmake -P), it
# clones the committed repository into a folder with no sibling shared/ data and runs the default
# suite there, as a new user's `git clone && ./scripts/test` would.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME fresh_clone
    COMMAND ${CMAKE_COMMAND}
      -DLDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DLDC_WORK_DIR=${PROJECT_BINARY_DIR}/fresh_clone
      -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(fresh_clone PROPERTIES LABELS slow TIMEOUT 3600)
else()
  file(REMOVE_RECURSE ${LDC_WORK_DIR})
  file(MAKE_DIRECTORY ${LDC_WORK_DIR})
  set(clone ${LDC_WORK_DIR}/repo)
  execute_process(COMMAND git clone -q ${LDC_SOURCE_DIR} ${clone} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fresh_clone: git clone failed (${rc}): ${err}")
  endif()
  if(EXISTS ${LDC_WORK_DIR}/shared)
    message(FATAL_ERROR "fresh_clone: ${LDC_WORK_DIR}/shared exists; the clone must have no sibling data")
  endif()
  # The clone's own scripts; LDC_BUILD_DIR unset so it builds inside the clone.
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LDC_BUILD_DIR ./scripts/test
    WORKING_DIRECTORY ${clone} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fresh_clone: ./scripts/test failed in ${clone} (${rc})")
  endif()
  file(REMOVE_RECURSE ${LDC_WORK_DIR})
endif()
