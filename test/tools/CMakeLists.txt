# The tools' tests: scripts that drive the travlearn command (here), and the
# simulator's and the evaluator's suites (sim/, eval/).
tl_add_scripts()
# The live run's log, which check_run_live records.
set_tests_properties(run_replay PROPERTIES FIXTURES_REQUIRED run_live)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(common)
