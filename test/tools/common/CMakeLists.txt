# tools/common: the option parser and what is generated from its tables
# (help, man page, bash completion), the progress bar.
tl_add_checks(LIBS travlearn_tools_common)
tl_add_scripts()
