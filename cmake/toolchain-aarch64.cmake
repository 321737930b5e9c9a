# Cross build for 64-bit Arm (aarch64) Linux: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
set(TL_CROSS_PROCESSOR aarch64)
set(TL_CROSS_TRIPLE aarch64-linux-gnu)
set(TL_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
