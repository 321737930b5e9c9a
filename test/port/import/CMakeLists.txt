tl_add_checks(LIBS travlearn_import)
# What a frame costs in a log (real and synthetic frames): a benchmark that
# prints its numbers; the ctest run is its quick smoke (one small frame,
# read back bit for bit).
add_executable(bench_log_size ${CMAKE_CURRENT_SOURCE_DIR}/bench_log_size.c)
target_compile_options(bench_log_size PRIVATE ${TL_WARNINGS})
target_link_libraries(bench_log_size PRIVATE travlearn_import)
add_test(NAME bench_log_size COMMAND bench_log_size --quick)
set_tests_properties(bench_log_size PROPERTIES
  ENVIRONMENT "${TL_TEST_ENV}" LABELS unit TIMEOUT 600)
