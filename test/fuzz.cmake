# SPDX-License-Identifier: GPL-3.0-or-later
#
# Fuzzing of the file readers (test/fuzz/fuzz_readers.cpp, one driver for every reader).
# - Default CTest test "fuzz_readers_replay": the driver built with this compiler and a replay
#   main(), fed every seed of test/fuzz/corpus/<target>/ and every file of
#   test/fuzz/regressions/<target>/ once, so a fixed crash stays fixed without clang.
# - LDC_FUZZ=ON with clang (scripts/fuzz): the libFuzzer executable "fuzz_readers".
set(LDC_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
add_executable(fuzz_readers_replay ${LDC_FUZZ_DIR}/fuzz_readers.cpp)
target_link_libraries(fuzz_readers_replay PRIVATE LDC::Labeled_dual_contouring_IO)
target_compile_definitions(fuzz_readers_replay PRIVATE LDC_FUZZ_REPLAY_MAIN)
add_test(NAME fuzz_readers_replay
  COMMAND fuzz_readers_replay ${LDC_FUZZ_DIR}/corpus ${LDC_FUZZ_DIR}/regressions)
set_tests_properties(fuzz_readers_replay PROPERTIES LABELS default TIMEOUT 300)

option(LDC_FUZZ "Build the libFuzzer driver fuzz_readers (needs clang)" OFF)
if(LDC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LDC_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); see scripts/fuzz")
  endif()
  add_executable(fuzz_readers ${LDC_FUZZ_DIR}/fuzz_readers.cpp)
  target_link_libraries(fuzz_readers PRIVATE LDC::Labeled_dual_contouring_IO)
  target_compile_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
  target_link_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
