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
