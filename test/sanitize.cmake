# SPDX-License-Identifier: GPL-3.0-or-later
#
# The full sanitizer lane as a CTest test "sanitize" (label slow: it builds ldcmesh and the default
# tests again with -fsanitize=address,undefined, several times the normal build, and runs them).
# CI runs only its subset, scripts/test --sanitize-subset. Not registered inside the lane itself.
if(NOT LDC_SANITIZE)
  add_test(NAME sanitize
    COMMAND ${CMAKE_COMMAND} -E env LDC_SANITIZE_BUILD_DIR=${PROJECT_BINARY_DIR}/sanitize
      ${PROJECT_SOURCE_DIR}/scripts/test --sanitize
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sanitize PROPERTIES LABELS slow TIMEOUT 7200)
endif()
