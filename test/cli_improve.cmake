# SPDX-License-Identifier: GPL-3.0-or-later
#
# CLI check of `ldcmesh improve` and `ldcmesh mesh --improve`. Included from test/CMakeLists.txt,
# this file registers the CTest test "cli_improve"; run by that test (cmake -P), it meshes a small
# image with background, improves the mesh file, and validates both improved meshes against the
# image with `ldcmesh check` (mesher-neutral checks: the improved files do not claim the lattice).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME cli_improve
    COMMAND ${CMAKE_COMMAND}
      -DLDC_LDCMESH=$<TARGET_FILE:ldcmesh>
      -DLDC_IMAGE=${CMAKE_CURRENT_SOURCE_DIR}/data/cgal_quad_domain_cube/quadDomainCube.inr
      -DLDC_WORK_DIR=${PROJECT_BINARY_DIR}/cli_improve
      -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(cli_improve PROPERTIES LABELS default TIMEOUT 300)
else()
  function(run_step what expect_rc)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL expect_rc)
      message(FATAL_ERROR "cli_improve: ${what}: exit ${rc}, expected ${expect_rc}:\n${out}\n${err}")
    endif()
    set(step_output "${out}" PARENT_SCOPE)
    set(step_error "${err}" PARENT_SCOPE)
  endfunction()
  file(REMOVE_RECURSE ${LDC_WORK_DIR})
  file(MAKE_DIRECTORY ${LDC_WORK_DIR})
  set(a ${LDC_WORK_DIR}/a.mesh)
  set(b ${LDC_WORK_DIR}/b.mesh)
  set(c ${LDC_WORK_DIR}/c.mesh)
  run_step("mesh" 0 ${LDC_LDCMESH} mesh ${LDC_IMAGE} -o ${a} --quiet)
  run_step("improve" 0 ${LDC_LDCMESH} improve ${a} -o ${b})
  if(NOT step_output MATCHES "min dihedral: worst ([0-9.]+) -> ([0-9.]+)")
    message(FATAL_ERROR "cli_improve: no quality report:\n${step_output}")
  endif()
  if(NOT CMAKE_MATCH_2 GREATER CMAKE_MATCH_1)
    message(FATAL_ERROR "cli_improve: worst min dihedral did not rise:\n${step_output}")
  endif()
  run_step("check improved file" 0 ${LDC_LDCMESH} check ${b} ${LDC_IMAGE})
  run_step("mesh --improve" 0 ${LDC_LDCMESH} mesh ${LDC_IMAGE} -o ${c} --improve --quiet)
  run_step("check mesh --improve" 0 ${LDC_LDCMESH} check ${c} ${LDC_IMAGE})
  file(READ ${c} text LIMIT 4000)
  if(text MATCHES "generator ldcmesh lattice")
    message(FATAL_ERROR "cli_improve: an improved mesh claims the lattice")
  endif()
  run_step("improve without output" 2 ${LDC_LDCMESH} improve ${a})
  run_step("improve of a missing file" 1 ${LDC_LDCMESH} improve ${LDC_WORK_DIR}/missing.mesh -o ${b})
endif()
