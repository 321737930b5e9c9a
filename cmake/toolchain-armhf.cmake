# Cross build for 32-bit Arm hard-float (armhf) Linux: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-armhf.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-arm-linux-gnueabihf libc6-dev-armhf-cross qemu-user
set(TL_CROSS_PROCESSOR arm)
set(TL_CROSS_TRIPLE arm-linux-gnueabihf)
set(TL_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
