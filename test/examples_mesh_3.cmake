# SPDX-License-Identifier: GPL-3.0-or-later
# The CGAL-interoperation examples, each on its default input (examples/data/n27_crop20.nrrd):
# they exit non-zero when this package's meshes fail the validator.
foreach(ex compare_with_mesh_3)
  if(TARGET ${ex})
    add_test(NAME example_${ex} COMMAND ${ex} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(example_${ex} PROPERTIES LABELS default TIMEOUT 300)
  endif()
endforeach()
