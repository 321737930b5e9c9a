# port/opencv: image files and the labelling window (see README.md). The one
# C++ file of the project, or its no-OpenCV twin.
if(TL_WITH_OPENCV)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_image.cpp)
  target_link_libraries(travlearn_opencv
    PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
else()
  tl_add_subsystem(opencv HEADERS image.h USES common
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cv_none.c)
endif()
