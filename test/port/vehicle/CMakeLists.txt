tl_add_checks(LIBS travlearn_vehicle)
tl_add_scripts()
