# port/opencv: image files and the labelling window (see README.md). The
# project's two C++ files, or their no-OpenCV twin.
if(TL_WITH_OPENCV)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_image.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cv_gui.cpp)
  target_link_libraries(travlearn_opencv
    PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
  # On X, the window watches for being destroyed under Qt (cv_gui.cpp).
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(TL_XCB QUIET IMPORTED_TARGET xcb)
  endif()
  if(TL_XCB_FOUND)
    target_compile_definitions(travlearn_opencv PRIVATE TL_HAVE_XCB=1)
    target_link_libraries(travlearn_opencv PRIVATE PkgConfig::TL_XCB)
  endif()
else()
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_none.c)
endif()
