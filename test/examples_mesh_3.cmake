# SPDX-License-Identifier: GPL-3.0-or-later
# The CGAL-interoperation examples on small inputs of the repository (examples/data/quad_cube_crop.nrrd;
# on n27_crop20.nrrd, Mesh_3 with our domain leaves a non-manifold vertex, which the plugin example
# reports as INVALID, unless facets are refined where their vertices lie on two surface patches,
# --same-patch; see doc/Labeled_dual_contouring/cgal_interoperation.md; on the image domain that
# criterion refines without end, and the vertex limit the examples then set must stop it). Included from
# test/CMakeLists.txt, this file registers one CTest test per run; run by such a test (cmake -P),
# it runs the example and fails unless it exits 0 and prints what the run must show (the
# validator's verdict, "verdict: VALID", for the examples that print one).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(ldc_ex_data ${PROJECT_SOURCE_DIR}/examples/data)
  # name@example@expected output (a CMake regex)@arguments (separated by commas)
  set(ldc_ex_runs
    "compare_with_mesh_3@compare_with_mesh_3@\\| \\(b\\) Mesh_3, our domain \\|[^\n]*\\| VALID \\| 0 \\| 0 / 0 \\| 0 \\|@${ldc_ex_data}/quad_cube_crop.nrrd"
    "compare_with_mesh_3_vertex_limit@compare_with_mesh_3@\\| \\(a\\) Mesh_3 on the image \\(stopped at 8192 vertices\\) \\|@--voronoi,16,10,--rows,a,--skip-remesh,--same-patch"
    "mesh_with_mesh_3_plugin@mesh_with_mesh_3_plugin@verdict: VALID@${ldc_ex_data}/quad_cube_crop.nrrd,-o,${PROJECT_BINARY_DIR}/examples/plugin_quad_cube_crop.mesh,--optimise"
    "mesh_with_mesh_3_plugin_same_patch@mesh_with_mesh_3_plugin@verdict: VALID@${ldc_ex_data}/n27_crop20.nrrd,-o,${PROJECT_BINARY_DIR}/examples/plugin_n27_crop20_same_patch.mesh,--same-patch"
    "mesh_with_mesh_3_plugin_size3@mesh_with_mesh_3_plugin@verdict: VALID@${ldc_ex_data}/quad_cube_crop.nrrd,-o,${PROJECT_BINARY_DIR}/examples/plugin_quad_cube_crop_s3.mesh,--size,3"
    "to_c3t3_and_remesh_background@to_c3t3_and_remesh@verdict: VALID@${ldc_ex_data}/quad_cube_crop.nrrd"
    "to_c3t3_and_remesh_background_remeshed@to_c3t3_and_remesh@verdict: VALID@${ldc_ex_data}/quad_cube_crop.nrrd,--remesh-background")
  foreach(run ${ldc_ex_runs})
    string(REPLACE "@" ";" fields "${run}")
    list(GET fields 0 name)
    list(GET fields 1 ex)
    list(GET fields 2 expect)
    list(LENGTH fields n)
    set(args_joined "")
    if(n GREATER 3)
      list(GET fields 3 args)
      string(REPLACE "," "|" args_joined "${args}")
    endif()
    if(TARGET ${ex})
      add_test(NAME example_${name}
        COMMAND ${CMAKE_COMMAND} -DLDC_EXAMPLE=$<TARGET_FILE:${ex}> "-DLDC_ARGS=${args_joined}"
          "-DLDC_EXPECT=${expect}" -P ${CMAKE_CURRENT_LIST_FILE}
        WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
      set_tests_properties(example_${name} PROPERTIES LABELS default TIMEOUT 300)
    endif()
  endforeach()
else()
  string(REPLACE "|" ";" args "${LDC_ARGS}")
  execute_process(COMMAND ${LDC_EXAMPLE} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${LDC_EXAMPLE} exited with ${rc}:\n${err}")
  endif()
  if(NOT out MATCHES "${LDC_EXPECT}")
    message(FATAL_ERROR "${LDC_EXAMPLE}: the output does not show \"${LDC_EXPECT}\":\n${err}")
  endif()
endif()
