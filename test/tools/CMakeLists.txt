# The tools' tests: scripts that drive the travlearn command (here), and the
# simulator's and the evaluator's suites (sim/, eval/), the command line's
# (common/) and the development-data set's (devdata/).
tl_add_scripts()
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(common)
add_subdirectory(devdata)
