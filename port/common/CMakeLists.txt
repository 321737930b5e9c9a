# port/common: what every port subsystem and tool shares (see README.md).
tl_add_subsystem(common HEADERS port.h config_file.h USES core)
target_link_libraries(travlearn_common PUBLIC travlearn_core)
if(TL_LIBM)
  target_link_libraries(travlearn_common PUBLIC ${TL_LIBM})
endif()
