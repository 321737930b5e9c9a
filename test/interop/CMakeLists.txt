tl_add_scripts()
