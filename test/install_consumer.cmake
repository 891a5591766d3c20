# SPDX-License-Identifier: GPL-3.0-or-later
#
# Installation check. Included from test/CMakeLists.txt, this file registers the CTest test
# "install_consumer"; run by that test (cmake -P), it installs the build tree into a fresh prefix,
# then configures, builds and runs test/consumer/ against that prefix only.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND}
      -DLDC_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DLDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DLDC_WORK_DIR=${PROJECT_BINARY_DIR}/install_consumer
      "-DLDC_GENERATOR=${CMAKE_GENERATOR}"
      -DLDC_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DLDC_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(install_consumer PROPERTIES LABELS default TIMEOUT 900)
else()
  function(run_step what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "install_consumer: ${what} failed (${rc}):\n${out}\n${err}")
    endif()
    set(step_output "${out}" PARENT_SCOPE)
  endfunction()

  set(prefix ${LDC_WORK_DIR}/prefix)
  set(build ${LDC_WORK_DIR}/build)
  file(REMOVE_RECURSE ${LDC_WORK_DIR})

  run_step("cmake --install" ${CMAKE_COMMAND} --install ${LDC_BUILD_DIR} --prefix ${prefix})
  foreach(f include/CGAL/Labeled_dual_contouring/Labeled_image_3.h
            include/CGAL/Labeled_dual_contouring/IO/read_label_image.h
            lib/cmake/Labeled_dual_contouring/Labeled_dual_contouringConfig.cmake
            lib/cmake/Labeled_dual_contouring/LDCTargets.cmake bin/ldcmesh)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "install_consumer: ${prefix}/${f} was not installed")
    endif()
  endforeach()

  set(launcher)
  if(LDC_LAUNCHER)
    set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LDC_LAUNCHER})
  endif()
  # CMAKE_FIND_USE_PACKAGE_REGISTRY=OFF: the package must come from the prefix, not from a registry
  # entry pointing back at the build tree.
  run_step("configuring the consumer" ${CMAKE_COMMAND} -S ${LDC_SOURCE_DIR}/test/consumer -B ${build}
           -G ${LDC_GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${LDC_CXX_COMPILER} ${launcher}
           -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DLDC_EXPECTED_PREFIX=${prefix})
  run_step("building the consumer" ${CMAKE_COMMAND} --build ${build})

  run_step("running the consumer" ${build}/app)
  if(NOT step_output MATCHES "label 42 read back")
    message(FATAL_ERROR "install_consumer: unexpected output of app: ${step_output}")
  endif()
  run_step("running the IO consumer" ${build}/app_io ${LDC_WORK_DIR}/roundtrip.nrrd)
  if(NOT step_output MATCHES "round trip of 60 voxels, 3 labels")
    message(FATAL_ERROR "install_consumer: unexpected output of app_io: ${step_output}")
  endif()
  run_step("running the installed ldcmesh" ${prefix}/bin/ldcmesh info ${LDC_WORK_DIR}/roundtrip.nrrd --json)
  if(NOT step_output MATCHES "\"dimensions\": \\[3, 4, 5\\]")
    message(FATAL_ERROR "install_consumer: unexpected output of the installed ldcmesh: ${step_output}")
  endif()
  message(STATUS "install_consumer: installed, built and ran the consumer against ${prefix}")
endif()
