tl_add_checks(LIBS travlearn_vehicle)
tl_add_scripts()
# check_run_live records the log run_replay(_aarch64) verify.
set_tests_properties(check_run_live PROPERTIES FIXTURES_SETUP run_live)
