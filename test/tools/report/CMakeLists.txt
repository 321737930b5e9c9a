tl_add_checks(LIBS travlearn_cmds INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../eval)
tl_add_scripts()
