tl_add_checks(LIBS travlearn_sim INCLUDES ${PROJECT_SOURCE_DIR}/src)
