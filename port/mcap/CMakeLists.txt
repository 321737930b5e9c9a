# port/mcap: the MCAP file format: records, reader, writer, codecs, CRC (see README.md).
tl_add_subsystem(mcap HEADERS mcap.h USES common)

# Compressed MCAP chunks (mcap_codec.c): zstd and lz4 (frame format)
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
    target_compile_definitions(travlearn_mcap PRIVATE TL_HAVE_${tl_codec_up}=1)
    # Through an imported target of the same name as the installed package
    # recreates (cmake/travlearnConfig.cmake.in), so that the exported
    # travlearn::port_mcap names the library, not this machine's path to it.
    add_library(travlearn::${tl_codec} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(travlearn::${tl_codec} PROPERTIES
      IMPORTED_LOCATION ${TL_${tl_codec_up}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${TL_${tl_codec_up}_INCLUDE_DIR})
    target_link_libraries(travlearn_mcap PRIVATE travlearn::${tl_codec})
    set_property(GLOBAL APPEND PROPERTY TL_PORT_SYSTEM_LIBS ${tl_codec})
  else()
    message(STATUS "MCAP: lib${tl_codec} not found for the target: ${tl_codec} chunks are "
                   "read as unsupported")
  endif()
endforeach()
