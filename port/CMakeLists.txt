# travlearn_port: everything touching the outside world (logs, images, CAN,
# NMEA). C99 plus one C++ file wrapping OpenCV behind plain C functions.
file(GLOB TL_PORT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TL_PORT_SOURCES)
  message(STATUS "port/ has no sources yet: travlearn_port is not built")
  return()
endif()

if(TL_WITH_OPENCV)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
else()
  list(FILTER TL_PORT_SOURCES EXCLUDE REGEX "\\.cpp$")
  list(APPEND TL_PORT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/no_opencv/cv_none.c)
endif()

add_library(travlearn_port STATIC ${TL_PORT_SOURCES})
add_library(travlearn::port ALIAS travlearn_port)
target_include_directories(travlearn_port PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(travlearn_port PRIVATE
  "$<$<COMPILE_LANGUAGE:C>:${TL_WARNINGS}>"
  "$<$<COMPILE_LANGUAGE:CXX>:${TL_CXX_WARNINGS}>")
target_link_libraries(travlearn_port PUBLIC travlearn_core)
if(TL_WITH_OPENCV)
  target_link_libraries(travlearn_port
    PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
endif()
if(TL_LIBM)
  target_link_libraries(travlearn_port PUBLIC ${TL_LIBM})
endif()

# Compressed MCAP chunks (port/mcap_codec.c): zstd and lz4 (frame format)
# through pkg-config's libzstd and liblz4. A library that is not there for
# the target - cross builds, where the host's .pc files point at host
# libraries that find_library does not accept under CMAKE_FIND_ROOT_PATH -
# is left out: chunks in that format then read as UNSUPPORTED damage.
find_package(PkgConfig QUIET)
foreach(tl_codec IN ITEMS zstd lz4)
  string(TOUPPER ${tl_codec} tl_codec_up)
  set(tl_codec_pc_dirs "")
  set(tl_codec_pc_incs "")
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(TL_PC_${tl_codec_up} QUIET lib${tl_codec})
    set(tl_codec_pc_dirs ${TL_PC_${tl_codec_up}_LIBRARY_DIRS})
    set(tl_codec_pc_incs ${TL_PC_${tl_codec_up}_INCLUDE_DIRS})
  endif()
  if(tl_codec STREQUAL "lz4")
    set(tl_codec_header lz4frame.h)
  else()
    set(tl_codec_header zstd.h)
  endif()
  if(TL_PC_${tl_codec_up}_FOUND)
    find_library(TL_${tl_codec_up}_LIBRARY NAMES ${tl_codec} HINTS ${tl_codec_pc_dirs})
    find_path(TL_${tl_codec_up}_INCLUDE_DIR NAMES ${tl_codec_header} HINTS ${tl_codec_pc_incs})
  endif()
  if(TL_PC_${tl_codec_up}_FOUND AND TL_${tl_codec_up}_LIBRARY AND TL_${tl_codec_up}_INCLUDE_DIR)
    message(STATUS "MCAP: ${tl_codec} chunks supported (${TL_${tl_codec_up}_LIBRARY})")
    target_compile_definitions(travlearn_port PRIVATE TL_HAVE_${tl_codec_up}=1)
    target_include_directories(travlearn_port SYSTEM PRIVATE ${TL_${tl_codec_up}_INCLUDE_DIR})
    target_link_libraries(travlearn_port PRIVATE ${TL_${tl_codec_up}_LIBRARY})
  else()
    message(STATUS "MCAP: lib${tl_codec} not found for the target: ${tl_codec} chunks are "
                   "read as unsupported")
  endif()
endforeach()
