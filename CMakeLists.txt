cmake_minimum_required(VERSION 3.18)
# C only here: C++ is enabled below for the port layer, so a cross build of
# the core needs no C++ cross compiler.
project(travlearn VERSION 0.1.0 LANGUAGES C)

# Options --------------------------------------------------------------------
option(TL_WERROR "Treat warnings as errors" OFF)
option(TL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TL_BUILD_PORT "Build the port layer and tools" ON)
option(TL_WITH_OPENCV "Image I/O and the labelling window through OpenCV (OFF: those fail with a message; logs, replay, sim and eval still work)" ON)
option(TL_DETERMINISM_ONLY
  "Build only the core, the test scenario and tl_determinism (the determinism matrix sub-builds)" OFF)
option(TL_MATRIX_TOOL
  "With TL_DETERMINISM_ONLY: also the port layer and the travlearn tool, without OpenCV (a matrix cell's golden replay and cross checks)" OFF)
set(TL_CAPACITY_DEFINITIONS "" CACHE STRING
  "Capacity overrides for the core, e.g. TL_MAP_SIZE=400;TL_MAX_MODELS=512 (exported to consumers)")
include(CTest)   # provides BUILD_TESTING
# compile_commands.json: what clang-tidy reads (ctest clang_tidy).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(TL_DETERMINISM_ONLY AND TL_MATRIX_TOOL)
  set(TL_BUILD_PORT ON)
  set(TL_WITH_OPENCV OFF)
elseif(TL_DETERMINISM_ONLY)
  set(TL_BUILD_PORT OFF)
endif()
if(TL_BUILD_PORT AND TL_WITH_OPENCV)
  enable_language(CXX)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Warnings for every C target of the project (core, port, tools, tests).
set(TL_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
# The one C++ file, port/opencv/cv_opencv.cpp, wraps OpenCV, whose headers come in as system headers.
set(TL_CXX_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
if(TL_WERROR)
  list(APPEND TL_WARNINGS -Werror)
  list(APPEND TL_CXX_WARNINGS -Werror)
endif()
if(TL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# scripts/fuzz.sh: libFuzzer binaries of test/fuzz/ (clang, with TL_SANITIZE).
# Every library gets the coverage instrumentation libFuzzer steers by.
option(TL_FUZZ "Also build libFuzzer binaries of the fuzz targets (clang; see scripts/fuzz.sh)" OFF)
if(TL_FUZZ AND CMAKE_C_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# Determinism: never fuse multiply-adds (only matters for the port layer's floats).
add_compile_options(-ffp-contract=off)

include(GNUInstallDirs)

# The core -------------------------------------------------------------------
# Freestanding C99: no malloc, no float, no stdio, no clock, no static mutable
# data (test/freestanding/ checks the compiled objects for all of that).
file(GLOB_RECURSE TL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(travlearn_core STATIC ${TL_CORE_SOURCES})
add_library(travlearn::core ALIAS travlearn_core)
set_target_properties(travlearn_core PROPERTIES OUTPUT_NAME travlearn EXPORT_NAME core)
target_include_directories(travlearn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# src/learn/ and src/classify/ include the core's one internal header.
target_include_directories(travlearn_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(travlearn_core PRIVATE ${TL_WARNINGS} -ffreestanding)
# The hot loops (row texture, histogram distances) are written to be
# vectorised; -O3 does that on every optimised build. Results do not depend
# on it: the core is integer-only (see the determinism matrix).
target_compile_options(travlearn_core PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
if(TL_CAPACITY_DEFINITIONS)
  # PUBLIC: sizeof(tl_state_t) depends on them, so users must see the same values.
  target_compile_definitions(travlearn_core PUBLIC ${TL_CAPACITY_DEFINITIONS})
endif()

# Layers: the core, then the port layer's and the tools' subsystems, each a
# folder with its own CMakeLists.txt and static library; what each may use is
# declared there and checked (cmake/tl_layering.cmake) at configure time and
# by ctest (test `layering`). See docs/architecture.md.
include(cmake/tl_subsystem.cmake)
tl_declare_layer(core DIR ${CMAKE_CURRENT_SOURCE_DIR}/src HEADERS core.h
  SYSTEM stddef.h stdint.h string.h)

# The port layer and tools ---------------------------------------------------
if(TL_BUILD_PORT)
  find_library(TL_LIBM m)   # for port/ and tools/ only; the core never needs it
  add_subdirectory(port)
  add_subdirectory(tools)
endif()

set(TL_LAYER_MANIFEST ${PROJECT_BINARY_DIR}/tl_layers.cmake)
tl_write_layer_manifest(${TL_LAYER_MANIFEST})
if(NOT TL_DETERMINISM_ONLY)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -DTL_MANIFEST=${TL_LAYER_MANIFEST}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/tl_layering.cmake
    RESULT_VARIABLE tl_layering_rc OUTPUT_VARIABLE tl_layering_out ERROR_VARIABLE tl_layering_out)
  if(NOT tl_layering_rc EQUAL 0)
    message(FATAL_ERROR "${tl_layering_out}")
  endif()
endif()

# Install: travlearn::core with a package config, version file and .pc file.
if(NOT TL_DETERMINISM_ONLY)
  include(cmake/tl_install.cmake)
endif()

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
