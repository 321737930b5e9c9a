# Tests. The folders mirror the source tree (core/, port/<subsystem>/,
# tools/<subsystem>/), each with a CMakeLists.txt that registers its Check
# suites (check_*.c) and scripts (*.sh) with tl_add_checks/tl_add_scripts,
# linking only the subsystem under test. Shared fixtures are in lib/.
# Labels (for ctest -L / -LE):
#   unit          Check suites (check_*.c), one per module
#   script        *.sh scripts
#   layering      the include check of the layers (cmake/tl_layering.cmake)
#   determinism   the golden-digest scenario in this build
#   freestanding  object checks of the core archive (no float, no libc but mem*, no mutable data)
#   matrix        certification matrix targets built with gcc/clang at -O0/-O3 (x86_64)
#   cross         certification matrix targets i686, aarch64, armhf, riscv64, s390x and
#                 powerpc (cross compilers), run under qemu-user
#   install       install + outside consumer
#   static        cppcheck and clang-tidy over src/, port/ and tools/ project
# A test that cannot run prints why and exits 77 (a skip). The matrix drivers
# are cmake -P scripts, which cannot pick an exit code: they print
# "TL_MATRIX_SKIP: <why>" instead.

get_filename_component(TL_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
set(TL_TEST_ENV
  "TL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "TL_SHARED_DIR=${TL_SHARED_DIR}"
  "TL_BUILD_DIR=${PROJECT_BINARY_DIR}"
  # Check's per-test default is 4 s; ASan builds are several times slower.
  "CK_DEFAULT_TIMEOUT=60")
if(TARGET travlearn)
  list(APPEND TL_TEST_ENV "TL_TOOL=$<TARGET_FILE:travlearn>")
endif()
if(TL_SANITIZE)
  list(APPEND TL_TEST_ENV
    # The suppressions cover third-party GUI libraries only (see the files).
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lib/asan.supp"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lib/lsan.supp"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
# Only an exit code marks a skip: an output pattern could hide a failing
# suite that also printed it.
set(TL_SKIP_PROPERTIES SKIP_RETURN_CODE 77)

# The scenario helper and the determinism program --------------------------
# Globs of exact names so that adding these files later re-runs cmake.
# lib/: fixtures shared by every folder (Check helpers, scratch
# directories, golden values, the 24-frame scenario, the tool preamble of the
# script tests, sanitizer suppressions).
add_library(tl_test_scenario STATIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/tl_scenario.c)
target_include_directories(tl_test_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_compile_options(tl_test_scenario PRIVATE ${TL_WARNINGS})
target_link_libraries(tl_test_scenario PUBLIC travlearn_core)

add_executable(tl_determinism ${CMAKE_CURRENT_SOURCE_DIR}/core/determinism_main.c)
target_compile_options(tl_determinism PRIVATE ${TL_WARNINGS})
target_link_libraries(tl_determinism PRIVATE tl_test_scenario travlearn_core)
# COMMAND names the target, so a cross build runs it under the emulator.
add_test(NAME determinism COMMAND tl_determinism)
set_tests_properties(determinism PROPERTIES
  ENVIRONMENT "${TL_TEST_ENV}" LABELS determinism TIMEOUT 600 ${TL_SKIP_PROPERTIES})

# Freestanding checks on the compiled core -----------------------------------
# Every compiler that can build the core with -mgeneral-regs-only (so any use
# of floating point is a compile error). Matrix sub-builds check their own
# archives below but leave this to the main build.
if(NOT TL_DETERMINISM_ONLY)
  set(TL_NOFP_COMPILERS "")
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    list(APPEND TL_NOFP_COMPILERS ${CMAKE_C_COMPILER})
  else()
    find_program(TL_NATIVE_GCC NAMES gcc)
    if(TL_NATIVE_GCC)
      list(APPEND TL_NOFP_COMPILERS ${TL_NATIVE_GCC})
    endif()
  endif()
  find_program(TL_AARCH64_GCC NAMES aarch64-linux-gnu-gcc)
  find_program(TL_ARMHF_GCC NAMES arm-linux-gnueabihf-gcc)
  foreach(cc IN ITEMS ${TL_AARCH64_GCC} ${TL_ARMHF_GCC})
    list(APPEND TL_NOFP_COMPILERS ${cc})
  endforeach()
  set(TL_NOFP_DEFS "")
  foreach(def IN LISTS TL_CAPACITY_DEFINITIONS)
    list(APPEND TL_NOFP_DEFS "-D${def}")
  endforeach()
  add_test(NAME freestanding_nofp
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/freestanding/nofp.sh
      ${PROJECT_SOURCE_DIR} ${TL_NOFP_COMPILERS} -- ${TL_NOFP_DEFS})
  set_tests_properties(freestanding_nofp PROPERTIES
    LABELS freestanding TIMEOUT 300 ${TL_SKIP_PROPERTIES})
endif()

set(TL_SANITIZER_ARG "")
if(TL_SANITIZE)
  set(TL_SANITIZER_ARG --sanitizer)
endif()
add_test(NAME freestanding_symbols
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/freestanding/symbols.sh
    ${CMAKE_NM} $<TARGET_FILE:travlearn_core> ${TL_SANITIZER_ARG})
add_test(NAME freestanding_data
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/freestanding/data.sh
    ${CMAKE_OBJDUMP} $<TARGET_FILE:travlearn_core> ${TL_SANITIZER_ARG})
set_tests_properties(freestanding_symbols freestanding_data PROPERTIES
  LABELS freestanding TIMEOUT 120 ${TL_SKIP_PROPERTIES})

if(TL_DETERMINISM_ONLY)
  return()   # a matrix sub-build: nothing else (no Check, no install)
endif()

# Check suites and script tests, folder by folder -----------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

# tl_add_checks(LIBS <targets>...): every check_<module>.c of the calling
# folder becomes a test linked with the fixtures, Check and only LIBS (the
# subsystem under test; it brings what it uses). Suites may reach their
# subsystem's internal headers: the folder's source twin is on the path.
function(tl_add_checks)
  cmake_parse_arguments(C "" "" "LIBS;INCLUDES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/check_*.c)
  foreach(src IN LISTS sources)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${TL_WARNINGS})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${C_INCLUDES})
    target_link_libraries(${name} PRIVATE tl_test_scenario ${C_LIBS} travlearn_core
      PkgConfig::CHECK)
    if(TL_LIBM)
      target_link_libraries(${name} PRIVATE ${TL_LIBM})
    endif()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "${TL_TEST_ENV}" LABELS unit TIMEOUT 600 ${TL_SKIP_PROPERTIES})
  endforeach()
endfunction()

# tl_add_scripts(): every *.sh of the calling folder, run by bash (TL_TOOL
# names the tool).
function(tl_add_scripts)
  file(GLOB scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
  foreach(script IN LISTS scripts)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME ${name} COMMAND bash ${script})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "${TL_TEST_ENV}" LABELS script TIMEOUT 600 ${TL_SKIP_PROPERTIES})
  endforeach()
endfunction()

add_subdirectory(core)
if(TL_BUILD_PORT)
  add_subdirectory(port)
  add_subdirectory(tools)
  add_subdirectory(interop)
  add_subdirectory(reliability)
  add_subdirectory(static)
endif()

# The layering check, on the sources as they are now (the configure-time
# check only sees them as they were at configure time), and its self-test on
# a tree that breaks the layering on purpose.
add_test(NAME layering
  COMMAND ${CMAKE_COMMAND} -DTL_MANIFEST=${TL_LAYER_MANIFEST}
    -P ${PROJECT_SOURCE_DIR}/cmake/tl_layering.cmake)
add_test(NAME layering_selftest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/selftest.sh ${CMAKE_COMMAND}
    ${PROJECT_SOURCE_DIR}/cmake/tl_layering.cmake)
# No circles between files, read off the compiled libraries of every layer.
get_property(tl_layers GLOBAL PROPERTY TL_LAYERS)
set(tl_layer_libs "")
foreach(l IN LISTS tl_layers)
  list(APPEND tl_layer_libs $<TARGET_FILE:travlearn_${l}>)
endforeach()
add_test(NAME file_cycles
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/file_cycles.sh ${CMAKE_NM} ${tl_layer_libs})
set_tests_properties(layering layering_selftest file_cycles PROPERTIES
  LABELS layering TIMEOUT 120 ${TL_SKIP_PROPERTIES})

# Fuzz targets: every test/fuzz/fuzz_<name>.c -------------------------------
# In ordinary CI each target runs as a regression test over its committed
# corpus (test/fuzz/corpus_<name>/) plus deterministic random inputs, via
# fuzz_main.c. With TL_FUZZ=ON and clang, real libFuzzer binaries are built
# too (<target>_libfuzzer, with ASan and UBSan) for scripts/fuzz.sh.
# Every target links the port layer and the tools' readers (ground truth,
# eval results), and may include the internal headers of the import and
# log layers (their decoders are fuzzed directly).
file(GLOB TL_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.c)
list(FILTER TL_FUZZ_SOURCES EXCLUDE REGEX "fuzz_main\\.c$")
set(TL_FUZZ_INCLUDES ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/port/import
  ${PROJECT_SOURCE_DIR}/port/log ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(TL_FUZZ_LIBS travlearn_port travlearn_eval travlearn_tools_common travlearn_core)
if(TL_LIBM)
  list(APPEND TL_FUZZ_LIBS ${TL_LIBM})
endif()
set(TL_FUZZ_NAMES "")
foreach(src IN LISTS TL_FUZZ_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" corpus ${name})
  list(APPEND TL_FUZZ_NAMES ${corpus})
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_main.c)
  target_compile_options(${name} PRIVATE ${TL_WARNINGS})
  target_include_directories(${name} PRIVATE ${TL_FUZZ_INCLUDES})
  target_link_libraries(${name} PRIVATE ${TL_FUZZ_LIBS})
  set(corpus_dir ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_${corpus})
  if(EXISTS ${corpus_dir})
    add_test(NAME ${name} COMMAND ${name} ${corpus_dir})
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${TL_TEST_ENV}" LABELS fuzz TIMEOUT 600 ${TL_SKIP_PROPERTIES})
  if(TL_FUZZ AND CMAKE_C_COMPILER_ID STREQUAL "Clang")
    add_executable(${name}_libfuzzer ${src})
    target_compile_options(${name}_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined
      -fno-sanitize-recover=all)
    target_link_options(${name}_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_include_directories(${name}_libfuzzer PRIVATE ${TL_FUZZ_INCLUDES})
    target_link_libraries(${name}_libfuzzer PRIVATE ${TL_FUZZ_LIBS})
  endif()
endforeach()
# Every parser and decoder has a target (scripts/fuzz.sh fuzzes each one):
# a missing one fails here rather than going unfuzzed.
foreach(required IN ITEMS core mcap_read nmea candump config camera_info gt_csv pose_csv
    options bag_decode eval_json log_read bag_import)
  if(NOT required IN_LIST TL_FUZZ_NAMES)
    message(FATAL_ERROR "test/fuzz/fuzz_${required}.c is missing")
  endif()
endforeach()

# Install + outside consumer (CMake package and pkg-config) --------------------
# An instrumented core needs the sanitizer runtimes in the consumer too.
set(TL_CONSUMER_FLAGS "")
if(TL_SANITIZE)
  set(TL_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh
    ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_C_COMPILER} "$<CONFIG>" "${TL_CONSUMER_FLAGS}")
set_tests_properties(install_consumer PROPERTIES
  LABELS install TIMEOUT 600 ${TL_SKIP_PROPERTIES})
# The same for aarch64: travlearn with its port layer cross-built and
# installed, the consumers built with the toolchain file and run under qemu.
if(TL_BUILD_PORT AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME install_consumer_aarch64
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/cross.sh
      ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer_aarch64 PROPERTIES
    LABELS "install;cross" TIMEOUT 1500 ${TL_SKIP_PROPERTIES})
endif()

# The certification matrix: one sub-build per target -----------------------
# Each target tree is built once (the core, the scenario and the travlearn
# tool without OpenCV) and runs all of that target's checks
# (cmake/tl_determinism_build.cmake): the golden-digest scenario, the golden
# log replay, and the cross check against this build's x86_64 tool (a log
# it simulated verifies there; the same simulation gives the same bytes).
# ';' would split a test argument: the list travels '|'-separated.
string(REPLACE ";" "|" TL_CAPACITY_ARG "${TL_CAPACITY_DEFINITIONS}")
set(TL_MATRIX_ARGS
  -DTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DTL_GENERATOR=${CMAKE_GENERATOR}
  -DTL_WERROR=${TL_WERROR}
  -DTL_CAPACITIES=${TL_CAPACITY_ARG}
  -DTL_HOST_TOOL=$<TARGET_FILE:travlearn>)
# x86_64 (this machine) with both compilers, unoptimised and fully optimised.
foreach(cc IN ITEMS gcc clang)
  foreach(opt IN ITEMS O0 O3)
    add_test(NAME determinism_${cc}_${opt}
      COMMAND ${CMAKE_COMMAND} ${TL_MATRIX_ARGS}
        -DTL_SUB_DIR=${PROJECT_BINARY_DIR}/determinism/${cc}-${opt}
        -DTL_CC=${cc} -DTL_OPT=-${opt}
        -P ${PROJECT_SOURCE_DIR}/cmake/tl_determinism_build.cmake)
    set_tests_properties(determinism_${cc}_${opt} PROPERTIES
      LABELS matrix TIMEOUT 1500 SKIP_REGULAR_EXPRESSION "TL_MATRIX_SKIP:")
  endforeach()
endforeach()
# Other architectures (Debian cross compilers, cmake/toolchain-<arch>.cmake)
# under qemu-user: 32-bit x86 (x87), 64- and 32-bit Arm, RISC-V, and the
# big-endian s390x and 32-bit PowerPC.
foreach(arch IN ITEMS i686 aarch64 armhf riscv64 s390x powerpc)
  add_test(NAME determinism_${arch}
    COMMAND ${CMAKE_COMMAND} ${TL_MATRIX_ARGS}
      -DTL_SUB_DIR=${PROJECT_BINARY_DIR}/determinism/${arch}
      -DTL_TOOLCHAIN=${PROJECT_SOURCE_DIR}/cmake/toolchain-${arch}.cmake
      -DTL_OPT=-O2
      -P ${PROJECT_SOURCE_DIR}/cmake/tl_determinism_build.cmake)
  set_tests_properties(determinism_${arch} PROPERTIES
    LABELS cross TIMEOUT 1500 SKIP_REGULAR_EXPRESSION "TL_MATRIX_SKIP:"
    RESOURCE_LOCK matrix_${arch})
endforeach()
# The log `travlearn run` recorded on every live source (check_run_live),
# verified by the same aarch64 build under qemu-user.
if(TL_BUILD_PORT)
  add_test(NAME run_replay_aarch64
    COMMAND ${CMAKE_COMMAND} -E env TL_RUN_LOG=${PROJECT_BINARY_DIR}/run_live.mcap
      ${CMAKE_COMMAND} ${TL_MATRIX_ARGS} -DTL_REPLAY=ON
      -DTL_REPLAY_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/tools/run_replay.sh
      -DTL_SUB_DIR=${PROJECT_BINARY_DIR}/determinism/aarch64
      -DTL_TOOLCHAIN=${PROJECT_SOURCE_DIR}/cmake/toolchain-aarch64.cmake
      -DTL_OPT=-O2
      -P ${PROJECT_SOURCE_DIR}/cmake/tl_determinism_build.cmake)
  set_tests_properties(run_replay_aarch64 PROPERTIES
    LABELS cross TIMEOUT 900 SKIP_REGULAR_EXPRESSION "TL_MATRIX_SKIP:"
    RESOURCE_LOCK matrix_aarch64 FIXTURES_REQUIRED run_live)
endif()
