# SPDX-License-Identifier: GPL-3.0-or-later
#
# Solver formats checked by their real readers. Included from test/CMakeLists.txt, this file
# registers the CTest test "mesh_formats_consumers"; run by that test (cmake -P), it meshes a real
# grain map (with background voxels, so that every kind of group occurs) into .mesh, binary and
# ASCII .msh, .inp and .xdmf, then test/consumers/check_mesh_formats.py loads them with gmsh's
# Python API, meshio and h5py. Skipped (CTest's "skipped:" rule) when those Python modules are
# missing or ldcmesh has no HDF5. The test "image_readers_python" runs test/consumers/check_readers.py:
# DREAM3D files written by h5py, an MGZ by Python's gzip, Neper tesr files, read by `ldcmesh info`.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME mesh_formats_consumers
    COMMAND ${CMAKE_COMMAND}
      -DLDC_LDCMESH=$<TARGET_FILE:ldcmesh>
      -DLDC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DLDC_WORK_DIR=${PROJECT_BINARY_DIR}/mesh_formats
      -DLDC_HAS_HDF5=${LDC_HDF5_FOUND}
      -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(mesh_formats_consumers PROPERTIES LABELS default TIMEOUT 300
                       SKIP_REGULAR_EXPRESSION "skipped: ")
  add_test(NAME image_readers_python
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/consumers/check_readers.py $<TARGET_FILE:ldcmesh>
            ${PROJECT_BINARY_DIR}/image_readers_python)
  set_tests_properties(image_readers_python PROPERTIES LABELS default TIMEOUT 120 SKIP_RETURN_CODE 77)
  if(NOT LDC_HDF5_FOUND)
    set_tests_properties(image_readers_python PROPERTIES DISABLED TRUE)
  endif()
else()
  if(NOT LDC_HAS_HDF5)
    message(FATAL_ERROR "skipped: ldcmesh was built without HDF5 (no .xdmf output)")
  endif()
  file(REMOVE_RECURSE ${LDC_WORK_DIR})
  file(MAKE_DIRECTORY ${LDC_WORK_DIR})
  set(image ${LDC_SOURCE_DIR}/test/data/labdct_al1050/al1050_grainid.nrrd)
  set(stem ${LDC_WORK_DIR}/al1050)
  foreach(run "-o;${stem}.mesh;-o;${stem}.msh;-o;${stem}.inp;-o;${stem}.xdmf" "-o;${stem}_ascii.msh;--msh-ascii")
    # --cell-size 8 keeps the files small for the consumers; it loses thin grains (so the mesh is
    # not valid against the full image, and --no-check): this test is about the formats.
    execute_process(COMMAND ${LDC_LDCMESH} mesh ${image} --cell-size 8 --no-check --quiet ${run}
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "mesh_formats: ldcmesh mesh failed (${rc}): ${err}")
    endif()
  endforeach()
  file(GLOB leftovers ${LDC_WORK_DIR}/*.tmp.* ${LDC_WORK_DIR}/*.staged)
  if(leftovers)
    message(FATAL_ERROR "mesh_formats: temporary files left behind: ${leftovers}")
  endif()
  execute_process(COMMAND /usr/bin/python3 ${LDC_SOURCE_DIR}/test/consumers/check_mesh_formats.py ${stem}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(rc EQUAL 77)
    message(FATAL_ERROR "${out}")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "mesh_formats: the consumers disagree (${rc}):\n${out}\n${err}")
  endif()
endif()
