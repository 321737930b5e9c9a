# One target of the certification matrix, run by ctest as
#   cmake -DTL_SOURCE_DIR=<repo> -DTL_SUB_DIR=<build tree>
#         (-DTL_CC=gcc|clang | -DTL_TOOLCHAIN=<cmake/toolchain-*.cmake>)
#         -DTL_OPT=-O3 [-DTL_HOST_TOOL=<x86_64 travlearn>] [-DTL_GENERATOR=..]
#         [-DTL_WERROR=ON] [-DTL_CAPACITIES=A=1|B=2]
#         -P tl_determinism_build.cmake
# It configures ONE build tree for that compiler and optimisation level: the
# core, test/lib/tl_scenario.c, test/core/determinism_main.c and the port
# layer with the travlearn tool, without OpenCV (TL_DETERMINISM_ONLY=ON,
# TL_MATRIX_TOOL=ON), builds it once and runs every check of the target from
# it (under qemu-user for a cross toolchain: CMAKE_CROSSCOMPILING_EMULATOR
# for ctest, TL_EMULATOR for the scripts):
#  1. the golden-digest scenario (ctest `determinism`) and the object checks
#     of that core archive (ctest `freestanding_*`);
#  2. the golden log replay: test/tools/golden_replay.sh, i.e.
#     `travlearn replay test/golden/scenario8.mcap --verify` and the printed
#     digests equal to test/golden/scenario8.digests;
#  3. the cross check (cmake/tl_matrix_cross_check.sh, needs TL_HOST_TOOL):
#     a log and ground truth simulated by the x86_64 tool verify here, and
#     the same simulation run here gives byte-identical files.
# The core is compiled with TL_OPT alone (build type "Matrix": the -O3 that
# Release adds to the core would override an -O0).
# A missing compiler, C library or emulator prints "TL_MATRIX_SKIP: <why>";
# the calling test's SKIP_REGULAR_EXPRESSION turns that into a skip.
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
foreach(input test/core/determinism_main.c test/lib/tl_scenario.c src/tl_step.c
    test/tools/golden_replay.sh cmake/tl_matrix_cross_check.sh)
  if(NOT EXISTS ${TL_SOURCE_DIR}/${input})
    message(FATAL_ERROR "tl_determinism_build.cmake: ${TL_SOURCE_DIR}/${input} does not exist")
  endif()
endforeach()
if(TL_HOST_TOOL AND NOT EXISTS ${TL_HOST_TOOL})
  message(FATAL_ERROR "tl_determinism_build.cmake: the host tool ${TL_HOST_TOOL} is not built")
endif()

set(args
  -DTL_DETERMINISM_ONLY=ON -DTL_MATRIX_TOOL=ON -DBUILD_TESTING=ON
  -DCMAKE_BUILD_TYPE=Matrix "-DCMAKE_C_FLAGS_MATRIX=${TL_OPT}")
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

set(emulator "")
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
    tl_skip("${triple}-gcc is not installed (apt-get install gcc-${triple}; scripts/setup.sh does)")
  endif()
  if(NOT EXISTS /usr/${triple}/include/stdint.h)
    tl_skip("no C library for ${triple} in /usr/${triple} (its libc6-dev-*-cross package)")
  endif()
  find_program(qemu_path NAMES ${qemu})
  if(NOT qemu_path)
    tl_skip("${qemu} is not installed (apt-get install qemu-user)")
  endif()
  list(APPEND args "-DCMAKE_TOOLCHAIN_FILE=${TL_TOOLCHAIN}")
  set(emulator "${qemu_path} -L /usr/${triple}")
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
  # Only the tool and one replay script (TL_REPLAY_SCRIPT, e.g.
  # test/tools/run_replay.sh for the live run's log) in a target's tree:
  # the same tree and arguments as that target's matrix test, so the build
  # is already there when the matrix ran first.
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
    message(FATAL_ERROR "${TL_REPLAY_SCRIPT} under ${qemu} failed (${rc})")
  endif()
  return()
endif()
tl_run("configure" ${CMAKE_COMMAND} -S ${TL_SOURCE_DIR} -B ${TL_SUB_DIR} ${args})
tl_run("build" ${CMAKE_COMMAND} --build ${TL_SUB_DIR} --parallel 2)
if(NOT EXISTS ${TL_SUB_DIR}/CTestTestfile.cmake)
  message(FATAL_ERROR "the sub-build registered no tests")
endif()
if(NOT EXISTS ${TL_SUB_DIR}/travlearn)
  message(FATAL_ERROR "the sub-build has no travlearn tool")
endif()

# 1. The scenario must be there and pass; then the object checks of this archive.
tl_run("determinism test" ${CMAKE_CTEST_COMMAND} --test-dir ${TL_SUB_DIR}
  --output-on-failure --no-tests=error -R "^determinism$")
tl_run("freestanding tests" ${CMAKE_CTEST_COMMAND} --test-dir ${TL_SUB_DIR}
  --output-on-failure -E "^determinism$")

# 2 and 3: the scripts run the target's tool (under TL_EMULATOR). A script
# that skips (77: this build's capacities differ from the golden log's) is
# said in the output; the others still run.
set(script_env "TL_TOOL=${TL_SUB_DIR}/travlearn" "TL_EMULATOR=${emulator}"
  "TL_SOURCE_DIR=${TL_SOURCE_DIR}")
function(tl_script what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${script_env} ${ARGN} RESULT_VARIABLE rc)
  if(rc EQUAL 77)
    message("note: ${what} skipped (see above)")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
endfunction()
tl_script("golden log replay" bash ${TL_SOURCE_DIR}/test/tools/golden_replay.sh)
if(TL_HOST_TOOL)
  list(APPEND script_env "TL_HOST_TOOL=${TL_HOST_TOOL}")
  tl_script("cross check against x86_64"
    bash ${TL_SOURCE_DIR}/cmake/tl_matrix_cross_check.sh ${TL_SUB_DIR}/cross-check)
else()
  message(FATAL_ERROR "tl_determinism_build.cmake: TL_HOST_TOOL is not set (the cross check needs the x86_64 tool)")
endif()
message("matrix target done: scenario, golden replay and cross check passed")
