# Reliability: power loss of the log writer, resource caps of the readers
# (peak memory of crafted files), the core's bounded resources (stack per
# function, no recursion, a bare-metal build's sizes) and the soak.
tl_add_checks(LIBS travlearn_log travlearn_eval)
tl_add_scripts()
# check_caps crafts a zstd chunk itself (skipped in a build without libzstd).
if(TL_ZSTD_LIBRARY AND TL_ZSTD_INCLUDE_DIR)
  target_compile_definitions(check_caps PRIVATE TL_CAPS_HAVE_ZSTD=1)
  target_include_directories(check_caps SYSTEM PRIVATE ${TL_ZSTD_INCLUDE_DIR})
  target_link_libraries(check_caps PRIVATE ${TL_ZSTD_LIBRARY})
endif()
