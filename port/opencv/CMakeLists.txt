# port/opencv: image files, camera capture and video files, and the
# labelling window (see README.md). The one C++ file of the project, or its
# no-OpenCV twin.
if(TL_WITH_OPENCV)
  set(TL_OPENCV_COMPONENTS core imgproc imgcodecs highgui videoio)
  find_package(OpenCV REQUIRED COMPONENTS ${TL_OPENCV_COMPONENTS})
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_image.cpp)
  list(TRANSFORM TL_OPENCV_COMPONENTS PREPEND opencv_ OUTPUT_VARIABLE tl_opencv_libs)
  target_link_libraries(travlearn_opencv PRIVATE ${tl_opencv_libs})
  # For the installed package's config and .pc file (cmake/tl_install.cmake).
  set_property(GLOBAL PROPERTY TL_OPENCV_COMPONENTS ${TL_OPENCV_COMPONENTS})
else()
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_none.c)
endif()
