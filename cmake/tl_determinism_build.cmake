# One cell of the determinism matrix, run by ctest as
#   cmake -DTL_SOURCE_DIR=<repo> -DTL_SUB_DIR=<build tree>
#         (-DTL_CC=gcc|clang | -DTL_TOOLCHAIN=<cmake/toolchain-*.cmake>)
#         -DTL_OPT=-O3 [-DTL_GENERATOR=..] [-DTL_WERROR=ON] [-DTL_CAPACITIES=A=1|B=2]
#         -P tl_determinism_build.cmake
# It configures a build of only the core, test/lib/tl_scenario.c and
# test/core/determinism_main.c (TL_DETERMINISM_ONLY=ON, TL_BUILD_PORT=OFF) with
# that compiler and optimisation level, builds it and runs its ctest: the
# golden-digest scenario (under qemu-user for a cross toolchain, through
# CMAKE_CROSSCOMPILING_EMULATOR) and the object checks of that archive.
# A missing compiler, emulator or input prints "TL_MATRIX_SKIP: <why>"; the
# calling test's SKIP_REGULAR_EXPRESSION turns that into a skip.
cmake_minimum_required(VERSION 3.18)

function(tl_skip why)
  message("TL_MATRIX_SKIP: ${why}")
  # cmake -P cannot choose its exit code (before CMake 3.29): fail, and let
  # the skip expression reclassify the result.
  message(FATAL_ERROR "skipped")
endfunction()

function(tl_run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc COMMAND_ECHO STDOUT)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
endfunction()

foreach(var TL_SOURCE_DIR TL_SUB_DIR TL_OPT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "tl_determinism_build.cmake: ${var} is not set")
  endif()
endforeach()

# A missing input is an error, not a skip: a moved file must not turn the
# matrix off without a word.
foreach(input test/core/determinism_main.c test/lib/tl_scenario.c src/tl_step.c)
  if(NOT EXISTS ${TL_SOURCE_DIR}/${input})
    message(FATAL_ERROR "tl_determinism_build.cmake: ${TL_SOURCE_DIR}/${input} does not exist")
  endif()
endforeach()

if(TL_REPLAY)
  # The golden replay instead: the real `travlearn` tool, built for the
  # target without OpenCV (it needs none to replay), runs
  # test/tools/golden_replay.sh under the emulator.
  set(args
    -DTL_DETERMINISM_ONLY=OFF -DTL_BUILD_PORT=ON -DTL_WITH_OPENCV=OFF -DBUILD_TESTING=OFF
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_FLAGS_RELEASE=${TL_OPT}")
else()
  set(args
    -DTL_DETERMINISM_ONLY=ON -DTL_BUILD_PORT=OFF -DBUILD_TESTING=ON
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_FLAGS_RELEASE=${TL_OPT}")
endif()
if(TL_WERROR)
  list(APPEND args -DTL_WERROR=ON)
else()
  list(APPEND args -DTL_WERROR=OFF)
endif()
# The capacity list goes through an initial-cache file: on a command line its
# ';' would split it into separate arguments.
string(REPLACE "|" ";" caps "${TL_CAPACITIES}")
file(MAKE_DIRECTORY ${TL_SUB_DIR})
file(WRITE ${TL_SUB_DIR}/tl-matrix-init.cmake
  "set(TL_CAPACITY_DEFINITIONS \"${caps}\" CACHE STRING \"\" FORCE)\n")
list(APPEND args -C ${TL_SUB_DIR}/tl-matrix-init.cmake)
if(TL_GENERATOR)
  list(APPEND args -G "${TL_GENERATOR}")
endif()

if(TL_TOOLCHAIN)
  # What the toolchain needs, read from the toolchain file itself.
  file(STRINGS ${TL_TOOLCHAIN} triple_line REGEX "^set\\(TL_CROSS_TRIPLE ")
  file(STRINGS ${TL_TOOLCHAIN} qemu_line REGEX "^set\\(TL_CROSS_QEMU ")
  string(REGEX REPLACE "^set\\(TL_CROSS_TRIPLE ([^ )]+)\\).*" "\\1" triple "${triple_line}")
  string(REGEX REPLACE "^set\\(TL_CROSS_QEMU ([^ )]+)\\).*" "\\1" qemu "${qemu_line}")
  if(NOT triple OR NOT qemu)
    message(FATAL_ERROR "${TL_TOOLCHAIN} does not set TL_CROSS_TRIPLE and TL_CROSS_QEMU")
  endif()
  find_program(cross_cc NAMES ${triple}-gcc)
  if(NOT cross_cc)
    tl_skip("${triple}-gcc is not installed (apt-get install gcc-${triple})")
  endif()
  if(NOT EXISTS /usr/${triple}/include/stdint.h)
    tl_skip("no C library for ${triple} in /usr/${triple}")
  endif()
  find_program(qemu_path NAMES ${qemu})
  if(NOT qemu_path)
    tl_skip("${qemu} is not installed (apt-get install qemu-user)")
  endif()
  list(APPEND args "-DCMAKE_TOOLCHAIN_FILE=${TL_TOOLCHAIN}")
elseif(TL_CC)
  find_program(cc_path NAMES ${TL_CC})
  if(NOT cc_path)
    tl_skip("${TL_CC} is not installed")
  endif()
  list(APPEND args "-DCMAKE_C_COMPILER=${cc_path}")
else()
  message(FATAL_ERROR "tl_determinism_build.cmake: set TL_CC or TL_TOOLCHAIN")
endif()

if(TL_REPLAY)
  if(NOT TL_TOOLCHAIN)
    message(FATAL_ERROR "TL_REPLAY needs TL_TOOLCHAIN")
  endif()
  tl_run("configure" ${CMAKE_COMMAND} -S ${TL_SOURCE_DIR} -B ${TL_SUB_DIR} ${args})
  tl_run("build" ${CMAKE_COMMAND} --build ${TL_SUB_DIR} --parallel 2 --target travlearn)
  # The replay script: the golden log's, or another (TL_REPLAY_SCRIPT,
  # e.g. test/tools/run_replay.sh for the live run's log).
  if(NOT TL_REPLAY_SCRIPT)
    set(TL_REPLAY_SCRIPT ${TL_SOURCE_DIR}/test/tools/golden_replay.sh)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "TL_TOOL=${TL_SUB_DIR}/travlearn"
      "TL_EMULATOR=${qemu_path} -L /usr/${triple}" "TL_SOURCE_DIR=${TL_SOURCE_DIR}"
      bash ${TL_REPLAY_SCRIPT}
    RESULT_VARIABLE rc)
  if(rc EQUAL 77)
    tl_skip("${TL_REPLAY_SCRIPT} skipped (see above)")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "golden replay under ${qemu} failed (${rc})")
  endif()
  return()
endif()
tl_run("configure" ${CMAKE_COMMAND} -S ${TL_SOURCE_DIR} -B ${TL_SUB_DIR} ${args})
tl_run("build" ${CMAKE_COMMAND} --build ${TL_SUB_DIR} --parallel 2)
if(NOT EXISTS ${TL_SUB_DIR}/CTestTestfile.cmake)
  message(FATAL_ERROR "the sub-build registered no tests")
endif()
# The scenario must be there and pass; then the object checks of this archive.
tl_run("determinism test" ${CMAKE_CTEST_COMMAND} --test-dir ${TL_SUB_DIR}
  --output-on-failure --no-tests=error -R "^determinism$")
tl_run("freestanding tests" ${CMAKE_CTEST_COMMAND} --test-dir ${TL_SUB_DIR}
  --output-on-failure -E "^determinism$")
