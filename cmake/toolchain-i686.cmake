# Cross build for 32-bit x86 (i686) Linux: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-i686.cmake -DTL_BUILD_PORT=OFF
# Needs: apt-get install gcc-i686-linux-gnu libc6-dev-i386-cross qemu-user
# (gcc-multilib conflicts with the other cross compilers.) Debian's i686
# compiler does floating point on the x87 unit: the core has none, and the
# port layer's results must not depend on it either (the matrix checks that
# a simulation gives the same bytes here as on x86_64).
set(TL_CROSS_PROCESSOR i686)
set(TL_CROSS_TRIPLE i686-linux-gnu)
set(TL_CROSS_QEMU qemu-i386)
include(${CMAKE_CURRENT_LIST_DIR}/tl_cross_linux.cmake)
