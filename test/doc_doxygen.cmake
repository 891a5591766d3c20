# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the documentation (doc/Doxyfile) with doxygen when it is installed; any doxygen warning
# fails the test. Run by CTest as a script (cmake -P).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  find_program(LDC_DOXYGEN doxygen)
  if(LDC_DOXYGEN)
    add_test(NAME doc_doxygen
      COMMAND ${CMAKE_COMMAND} -DLDC_DOXYGEN=${LDC_DOXYGEN} -DLDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
              -DLDC_DOC_OUTPUT=${PROJECT_BINARY_DIR}/doc -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(doc_doxygen PROPERTIES LABELS default TIMEOUT 300)
  endif()
else()
  file(REMOVE_RECURSE ${LDC_DOC_OUTPUT})
  file(MAKE_DIRECTORY ${LDC_DOC_OUTPUT})
  set(ENV{LDC_DOC_OUTPUT} ${LDC_DOC_OUTPUT})
  execute_process(COMMAND ${LDC_DOXYGEN} doc/Doxyfile WORKING_DIRECTORY ${LDC_SOURCE_DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "doxygen failed (${rc}):\n${out}\n${err}")
  endif()
  file(READ ${LDC_DOC_OUTPUT}/doxygen_warnings.txt warnings)
  if(NOT warnings STREQUAL "")
    message(FATAL_ERROR "doxygen warnings:\n${warnings}")
  endif()
  if(NOT EXISTS ${LDC_DOC_OUTPUT}/html/index.html)
    message(FATAL_ERROR "doxygen wrote no html/index.html")
  endif()
  message(STATUS "documentation in ${LDC_DOC_OUTPUT}/html")
endif()
