tl_add_checks(LIBS travlearn_cmds)
tl_add_scripts()
