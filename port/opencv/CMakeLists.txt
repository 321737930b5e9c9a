# port/opencv: image files, camera capture and video files, and the
# labelling window (see README.md). The project's two C++ files, or their
# no-OpenCV twin.
if(TL_WITH_OPENCV)
  set(TL_OPENCV_COMPONENTS core imgproc imgcodecs highgui videoio)
  find_package(OpenCV REQUIRED COMPONENTS ${TL_OPENCV_COMPONENTS})
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_image.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cv_gui.cpp)
  list(TRANSFORM TL_OPENCV_COMPONENTS PREPEND opencv_ OUTPUT_VARIABLE tl_opencv_libs)
  target_link_libraries(travlearn_opencv PRIVATE ${tl_opencv_libs})
  # For the installed package's config and .pc file (cmake/tl_install.cmake).
  set_property(GLOBAL PROPERTY TL_OPENCV_COMPONENTS ${TL_OPENCV_COMPONENTS})
  # On X, the window watches for being destroyed under Qt (cv_gui.cpp).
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
else()
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_none.c)
endif()
