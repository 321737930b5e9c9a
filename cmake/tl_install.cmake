# Install rules: the core archive (libtravlearn.a) as travlearn::core, its
# headers, a CMake package (config + SameMajorVersion version file) and a
# pkg-config file. Included from the top-level CMakeLists.txt.
include(CMakePackageConfigHelpers)

set(TL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/travlearn)
set(TL_PKGCONFIG_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(TARGETS travlearn_core EXPORT travlearnTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/travlearn
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(EXPORT travlearnTargets
  NAMESPACE travlearn::
  DESTINATION ${TL_CMAKE_INSTALL_DIR})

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

# The .pc file finds its prefix from its own location (${pcfiledir}), so it
# stays right when the install prefix is chosen at install time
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
configure_file(${PROJECT_SOURCE_DIR}/travlearn.pc.in ${PROJECT_BINARY_DIR}/travlearn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/travlearn.pc DESTINATION ${TL_PKGCONFIG_INSTALL_DIR})
