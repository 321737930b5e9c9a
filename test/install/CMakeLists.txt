# An outside project using an installed travlearn, as a user would:
#   cmake -S test/install -B <dir> -DCMAKE_PREFIX_PATH=<install prefix> [-DTL_CONSUMER_PORT=ON]
# It builds tl_consumer against travlearn::core and, with TL_CONSUMER_PORT,
# tl_port_consumer against travlearn::port (and, when given
# TL_CONTROLLER_SOURCE, the README's controller loop).
cmake_minimum_required(VERSION 3.18)
project(travlearn_consumer LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
option(TL_CONSUMER_PORT "Also build the port layer's consumer" OFF)
set(TL_CONTROLLER_SOURCE "" CACHE FILEPATH "A controller program to build against travlearn::port")

# The public headers must be warning-free for users with strict flags too.
set(strict -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)

if(TL_CONSUMER_PORT)
  find_package(travlearn 0.1 REQUIRED COMPONENTS port)
  if(travlearn_PORT_LINK_CXX)
    enable_language(CXX)
  endif()
  add_executable(tl_port_consumer port_main.c)
  target_compile_options(tl_port_consumer PRIVATE ${strict})
  target_link_libraries(tl_port_consumer PRIVATE travlearn::port)
  if(TL_CONTROLLER_SOURCE)
    add_executable(tl_controller ${TL_CONTROLLER_SOURCE})
    target_compile_options(tl_controller PRIVATE ${strict})
    target_link_libraries(tl_controller PRIVATE travlearn::port)
  endif()
else()
  find_package(travlearn 0.1 REQUIRED)
endif()

add_executable(tl_consumer main.c)
target_compile_options(tl_consumer PRIVATE ${strict})
target_link_libraries(tl_consumer PRIVATE travlearn::core)
