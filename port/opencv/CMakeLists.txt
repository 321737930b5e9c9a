# port/opencv: image files, camera capture and video files, and the
# labelling window (see README.md). The project's one C++ file (every
# OpenCV call) with the C files built on it, or their no-OpenCV twin; and
# cv_lazy.c, the command's loader of them as a module.
if(TL_WITH_OPENCV)
  set(TL_OPENCV_SOURCES cv_opencv.cpp img_file.c gui_render.c gui_window.c)
  list(TRANSFORM TL_OPENCV_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  set(TL_OPENCV_COMPONENTS core imgproc imgcodecs highgui videoio)
  find_package(OpenCV REQUIRED COMPONENTS ${TL_OPENCV_COMPONENTS})
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${TL_OPENCV_SOURCES})
  list(TRANSFORM TL_OPENCV_COMPONENTS PREPEND opencv_ OUTPUT_VARIABLE tl_opencv_libs)
  target_link_libraries(travlearn_opencv PRIVATE ${tl_opencv_libs})
  # For the installed package's config and .pc file (cmake/tl_install.cmake).
  set_property(GLOBAL PROPERTY TL_OPENCV_COMPONENTS ${TL_OPENCV_COMPONENTS})
  # On X, the window watches for being destroyed under Qt (gui_window.c).
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(TL_XCB QUIET IMPORTED_TARGET xcb)
  endif()
  if(TL_XCB_FOUND)
    find_library(TL_XCB_LIBRARY NAMES xcb HINTS ${TL_XCB_LIBRARY_DIRS})
  endif()
  if(TL_XCB_FOUND AND TL_XCB_LIBRARY)
    target_compile_definitions(travlearn_opencv PRIVATE TL_HAVE_XCB=1)
    # An imported target the installed package recreates by name
    # (cmake/travlearnConfig.cmake.in), as port/mcap does for its codecs:
    # the exported travlearn::port_opencv then names no path of this machine.
    add_library(travlearn::xcb UNKNOWN IMPORTED GLOBAL)
    set_target_properties(travlearn::xcb PROPERTIES
      IMPORTED_LOCATION ${TL_XCB_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES "${TL_XCB_INCLUDE_DIRS}")
    target_link_libraries(travlearn_opencv PRIVATE travlearn::xcb)
    set_property(GLOBAL APPEND PROPERTY TL_PORT_SYSTEM_LIBS xcb)
  endif()
  # The `travlearn` command loads OpenCV on first use instead of at start-up
  # (cv_lazy.c, compiled into the command by tools/CMakeLists.txt): the same
  # sources as a shared module, next to the command in the build tree
  # and in <libdir>/travlearn when installed. Library users and the tests
  # link travlearn_opencv as above.
  if(UNIX AND NOT APPLE)
    add_library(travlearn_opencv_module MODULE ${TL_OPENCV_SOURCES})
    set_target_properties(travlearn_opencv_module PROPERTIES OUTPUT_NAME travlearn-opencv
      PREFIX lib LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
    set_property(TARGET travlearn_common PROPERTY POSITION_INDEPENDENT_CODE ON)
    target_include_directories(travlearn_opencv_module PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(travlearn_opencv_module PRIVATE
      "$<$<COMPILE_LANGUAGE:C>:${TL_WARNINGS}>"
      "$<$<COMPILE_LANGUAGE:CXX>:${TL_CXX_WARNINGS}>")
    target_link_libraries(travlearn_opencv_module PRIVATE travlearn_common ${tl_opencv_libs})
    if(TL_XCB_FOUND AND TL_XCB_LIBRARY)
      target_compile_definitions(travlearn_opencv_module PRIVATE TL_HAVE_XCB=1)
      target_link_libraries(travlearn_opencv_module PRIVATE travlearn::xcb)
    endif()
    install(TARGETS travlearn_opencv_module
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/travlearn)
    set_property(GLOBAL PROPERTY TL_OPENCV_LAZY_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cv_lazy.c)
  endif()
else()
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_none.c)
endif()
