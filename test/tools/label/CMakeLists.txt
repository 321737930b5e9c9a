tl_add_checks(LIBS travlearn_label)
