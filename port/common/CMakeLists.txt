# port/common: what every port subsystem and tool shares (see README.md).
tl_add_subsystem(common HEADERS port.h config_file.h USES core)
target_link_libraries(travlearn_common PUBLIC travlearn_core)
if(TL_LIBM)
  # Installed as plain -lm: the build machine's path to it means nothing
  # to a user of the installed package.
  target_link_libraries(travlearn_common PUBLIC "$<BUILD_INTERFACE:${TL_LIBM}>"
    "$<INSTALL_INTERFACE:m>")
endif()
