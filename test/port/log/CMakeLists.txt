tl_add_checks(LIBS travlearn_log INCLUDES ${PROJECT_SOURCE_DIR}/port/log)
