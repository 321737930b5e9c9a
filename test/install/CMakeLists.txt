# An outside project using an installed travlearn, as a user would:
#   cmake -S test/install -B <dir> -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.18)
project(travlearn_consumer LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(travlearn 0.1 REQUIRED)

add_executable(tl_consumer main.c)
# The public header must be warning-free for users with strict flags too.
target_compile_options(tl_consumer PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
target_link_libraries(tl_consumer PRIVATE travlearn::core)
