# Cross build for 64-bit RISC-V (riscv64) Linux: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-riscv64.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-riscv64-linux-gnu libc6-dev-riscv64-cross qemu-user
set(TL_CROSS_PROCESSOR riscv64)
set(TL_CROSS_TRIPLE riscv64-linux-gnu)
set(TL_CROSS_QEMU qemu-riscv64)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
