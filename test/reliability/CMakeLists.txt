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
# The soak (test/reliability/soak_main.c): a benchmark, run by hand with
#   build/test/reliability/tl_soak             (100,000 frames, 3 repeats)
# ctest's soak_short checks only that memory stays flat over 3000 frames.
add_executable(tl_soak ${CMAKE_CURRENT_SOURCE_DIR}/soak_main.c)
target_compile_options(tl_soak PRIVATE ${TL_WARNINGS})
target_link_libraries(tl_soak PRIVATE travlearn_sim travlearn_core)
add_test(NAME soak_short COMMAND tl_soak --frames 3000 --memory-only)
set_tests_properties(soak_short PROPERTIES
  ENVIRONMENT "${TL_TEST_ENV}" LABELS unit TIMEOUT 600 ${TL_SKIP_PROPERTIES})
# Peak and resident memory under AddressSanitizer are the sanitizer's
# shadow and quarantine (the tool alone starts at ~140 MB there, and freed
# blocks are held back), not the tool's: the caps and the soak's flat
# memory are measured in the plain build only.
if(TL_SANITIZE)
  set_tests_properties(check_caps soak_short PROPERTIES DISABLED TRUE)
endif()
