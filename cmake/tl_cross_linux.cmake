# Shared part of cmake/toolchain-<arch>.cmake: a Debian cross compiler
# (<triple>-gcc with libc6-dev-<arch>-cross in /usr/<triple>) and qemu-user
# as the emulator, so ctest runs every target-built test under qemu.
# binfmt_misc is not assumed: the emulator is named explicitly, with -L
# pointing it at the target's dynamic loader and libraries.
# The including toolchain sets TL_CROSS_PROCESSOR, TL_CROSS_TRIPLE, TL_CROSS_QEMU.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${TL_CROSS_PROCESSOR})

set(CMAKE_C_COMPILER ${TL_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TL_CROSS_TRIPLE}-g++)   # only if the port layer is built

set(CMAKE_FIND_ROOT_PATH /usr/${TL_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(CMAKE_CROSSCOMPILING_EMULATOR "${TL_CROSS_QEMU};-L;/usr/${TL_CROSS_TRIPLE}")

# find_package/find_library look only under the target's root (ONLY above),
# which re-roots a user's install prefix (-DCMAKE_PREFIX_PATH=/opt/x becomes
# /usr/<triple>/opt/x) and hides a package installed there. A path inside a
# root is not re-rooted, so every prefix the user names (CMAKE_PREFIX_PATH,
# from the command line or the environment, and CMAKE_STAGING_PREFIX) is a
# root too: a cross-built travlearn installed into /opt/x is found there.
foreach(tl_prefix IN LISTS CMAKE_PREFIX_PATH CMAKE_STAGING_PREFIX)
  list(APPEND CMAKE_FIND_ROOT_PATH ${tl_prefix})
endforeach()
if(DEFINED ENV{CMAKE_PREFIX_PATH})
  string(REPLACE ":" ";" tl_env_prefixes "$ENV{CMAKE_PREFIX_PATH}")
  list(APPEND CMAKE_FIND_ROOT_PATH ${tl_env_prefixes})
endif()
list(REMOVE_DUPLICATES CMAKE_FIND_ROOT_PATH)
