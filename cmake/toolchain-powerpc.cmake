# Cross build for 32-bit PowerPC Linux, big endian: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-powerpc.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-powerpc-linux-gnu libc6-dev-powerpc-cross qemu-user
set(TL_CROSS_PROCESSOR powerpc)
set(TL_CROSS_TRIPLE powerpc-linux-gnu)
set(TL_CROSS_QEMU qemu-ppc)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
