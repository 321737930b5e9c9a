# The tools' tests: scripts that drive the travlearn command (here), and the
# simulator's, the evaluator's, the report's and the labelling session's
# suites (sim/, eval/, report/, label/), the command line's (common/) and
# the development-data set's (devdata/).
tl_add_scripts()
# The live run's log, which check_run_live records.
set_tests_properties(run_replay PROPERTIES FIXTURES_REQUIRED run_live)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(report)
add_subdirectory(label)
add_subdirectory(common)
add_subdirectory(devdata)

# gui_label.sh closes the label window as a window manager would (Xvfb has
# none): a WM_DELETE_WINDOW message, sent by this helper.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(TL_TEST_XCB QUIET IMPORTED_TARGET xcb)
endif()
if(TL_TEST_XCB_FOUND)
  add_executable(tl_xclose xclose.c)
  target_compile_options(tl_xclose PRIVATE ${TL_WARNINGS})
  target_link_libraries(tl_xclose PRIVATE PkgConfig::TL_TEST_XCB)
endif()
