# Static analysis of src/, port/ and tools/: cppcheck (.cppcheck-suppressions)
# and clang-tidy (.clang-tidy), both clean. Label `static` (scripts/test.sh
# runs them in build/ only: the sanitizer tree analyses the same code).
foreach(tool IN ITEMS cppcheck clang_tidy)
  add_test(NAME ${tool} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${tool}.sh)
  set_tests_properties(${tool} PROPERTIES
    ENVIRONMENT "${TL_TEST_ENV}" LABELS static TIMEOUT 1800 ${TL_SKIP_PROPERTIES})
endforeach()
