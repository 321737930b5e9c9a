# Cross build for 64-bit IBM Z (s390x) Linux, big endian: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-s390x.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-s390x-linux-gnu libc6-dev-s390x-cross qemu-user
set(TL_CROSS_PROCESSOR s390x)
set(TL_CROSS_TRIPLE s390x-linux-gnu)
set(TL_CROSS_QEMU qemu-s390x)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
