# Install rules: the core archive (libtravlearn.a) as travlearn::core and,
# when the port layer is built, its archives as travlearn::port (one
# imported target per subsystem, travlearn::port_<name>, and the INTERFACE
# target travlearn::port over all of them); the headers; a CMake package
# (config with components core and port + SameMajorVersion version file)
# and two pkg-config files, travlearn.pc (core) and travlearn-port.pc.
# Included from the top-level CMakeLists.txt, after port/ and tools/.
#
# The port layer's outside dependencies travel by name, never as this
# machine's paths: libm as -lm, zstd and lz4 (when port/mcap found them)
# as travlearn::zstd / travlearn::lz4, which the installed config recreates
# with find_library, OpenCV (TL_WITH_OPENCV) through find_dependency(OpenCV).
include(CMakePackageConfigHelpers)

set(TL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/travlearn)
set(TL_PKGCONFIG_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

set(TL_PORT_SUBSYSTEMS "")
if(TL_BUILD_PORT)
  # Lowest layer last, so that a linker reading the archives once in this
  # order (pkg-config's Libs) resolves every reference.
  set(TL_PORT_SUBSYSTEMS import vehicle opencv log codec mcap common)
  foreach(sub IN LISTS TL_PORT_SUBSYSTEMS)
    set_target_properties(travlearn_${sub} PROPERTIES EXPORT_NAME port_${sub})
  endforeach()
  set_target_properties(travlearn_port PROPERTIES EXPORT_NAME port)
endif()
set(tl_install_targets travlearn_core)
foreach(sub IN LISTS TL_PORT_SUBSYSTEMS)
  list(APPEND tl_install_targets travlearn_${sub})
endforeach()
if(TL_BUILD_PORT)
  list(APPEND tl_install_targets travlearn_port)
endif()

install(TARGETS ${tl_install_targets} EXPORT travlearnTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/travlearn
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(EXPORT travlearnTargets
  NAMESPACE travlearn::
  DESTINATION ${TL_CMAKE_INSTALL_DIR})

# What the config must find again for travlearn::port.
get_property(TL_PORT_SYSTEM_LIBS GLOBAL PROPERTY TL_PORT_SYSTEM_LIBS)
get_property(TL_OPENCV_COMPONENTS GLOBAL PROPERTY TL_OPENCV_COMPONENTS)
set(TL_CONFIG_HAS_PORT ${TL_BUILD_PORT})
set(TL_CONFIG_OPENCV_COMPONENTS "")
set(TL_CONFIG_PORT_CXX FALSE)
if(TL_BUILD_PORT AND TL_WITH_OPENCV)
  set(TL_CONFIG_OPENCV_COMPONENTS "${TL_OPENCV_COMPONENTS}")
  set(TL_CONFIG_PORT_CXX TRUE)
endif()
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/travlearnConfig.cmake.in
  ${PROJECT_BINARY_DIR}/travlearnConfig.cmake
  INSTALL_DESTINATION ${TL_CMAKE_INSTALL_DIR})
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/travlearnConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/travlearnConfig.cmake
  ${PROJECT_BINARY_DIR}/travlearnConfigVersion.cmake
  DESTINATION ${TL_CMAKE_INSTALL_DIR})

# The .pc files find their prefix from their own location (${pcfiledir}),
# so they stay right when the install prefix is chosen at install time
# (cmake --install --prefix) rather than at configure time.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(TL_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(TL_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(TL_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH TL_PC_UP "/tl-prefix/${TL_PKGCONFIG_INSTALL_DIR}" "/tl-prefix")
  string(REGEX REPLACE "/$" "" TL_PC_UP "${TL_PC_UP}")
  set(TL_PC_PREFIX "\${pcfiledir}/${TL_PC_UP}")
  set(TL_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(TL_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
set(TL_PC_CFLAGS "")
foreach(def IN LISTS TL_CAPACITY_DEFINITIONS)
  string(APPEND TL_PC_CFLAGS " -D${def}")
endforeach()
set(TL_PC_NAME travlearn)
set(TL_PC_DESCRIPTION
  "Fixed-memory, deterministic terrain traversability learner (freestanding C99 core)")
set(TL_PC_REQUIRES "")
set(TL_PC_LIBS "-ltravlearn")
configure_file(${PROJECT_SOURCE_DIR}/travlearn.pc.in ${PROJECT_BINARY_DIR}/travlearn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/travlearn.pc DESTINATION ${TL_PKGCONFIG_INSTALL_DIR})

if(TL_BUILD_PORT)
  # Static archives only, so every dependency is in Libs (a plain
  # `pkg-config --libs travlearn-port` links), highest layer first.
  set(TL_PC_NAME travlearn-port)
  set(TL_PC_DESCRIPTION
    "travlearn's port layer: logs, MCAP, NMEA, CAN, camera capture, the vehicle loop")
  set(TL_PC_REQUIRES "travlearn = ${PROJECT_VERSION}")
  set(TL_PC_LIBS "")
  foreach(sub IN LISTS TL_PORT_SUBSYSTEMS)
    string(APPEND TL_PC_LIBS " -ltravlearn_${sub}")
  endforeach()
  if(TL_WITH_OPENCV)
    # The five OpenCV libraries cv_opencv.cpp uses (opencv4.pc would bring
    # every module); their headers are not needed: image.h is plain C.
    foreach(cv IN LISTS TL_OPENCV_COMPONENTS)
      string(APPEND TL_PC_LIBS " -lopencv_${cv}")
    endforeach()
  endif()
  foreach(lib IN LISTS TL_PORT_SYSTEM_LIBS)
    string(APPEND TL_PC_LIBS " -l${lib}")
  endforeach()
  string(APPEND TL_PC_LIBS " -ltravlearn")   # the core again, after what uses it
  if(TL_WITH_OPENCV)
    string(APPEND TL_PC_LIBS " -lstdc++")    # cv_opencv.cpp, for C programs
  endif()
  if(TL_LIBM)
    string(APPEND TL_PC_LIBS " -lm")
  endif()
  string(STRIP "${TL_PC_LIBS}" TL_PC_LIBS)
  configure_file(${PROJECT_SOURCE_DIR}/travlearn.pc.in ${PROJECT_BINARY_DIR}/travlearn-port.pc
    @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/travlearn-port.pc DESTINATION ${TL_PKGCONFIG_INSTALL_DIR})
endif()
