tl_add_checks(INCLUDES ${PROJECT_SOURCE_DIR}/src)
