# The tools' tests: scripts that drive the travlearn command (here), and the
# suites of the shared code, the simulator and the evaluator (common/, sim/,
# eval/).
tl_add_scripts()
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(eval)
