# The core's suites, mirroring src/ (src/learn/, src/classify/).
tl_add_checks(INCLUDES ${PROJECT_SOURCE_DIR}/src)
add_subdirectory(learn)
add_subdirectory(classify)
