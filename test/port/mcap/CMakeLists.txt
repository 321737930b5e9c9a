# The check_mcap_*.c suites share mcap_fixture.c (the sample file, reading
# it back, the truncation and damage sweeps; see mcap_fixture.h).
add_library(tl_test_mcap STATIC mcap_fixture.c)
target_compile_options(tl_test_mcap PRIVATE ${TL_WARNINGS})
target_link_libraries(tl_test_mcap PUBLIC travlearn_mcap PkgConfig::CHECK)
tl_add_checks(LIBS travlearn_mcap tl_test_mcap)
