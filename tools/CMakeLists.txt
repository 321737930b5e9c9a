# The `travlearn` command: tools/main.c dispatches to tools/cmd_<name>.c.
# The commands' building blocks are subsystems of their own (see
# tools/README.md): common/ (progress bar, ground-truth CSV), sim/ (the
# simulator) and eval/ (the evaluator and its report). Their internal
# headers are included from tools/ ("sim/sim_world.h").
set(TL_TOOLS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(eval)

# Everything but main.c is a library, so that tests link the same code the
# command runs (the subcommands themselves).
file(GLOB TL_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.c)
tl_add_subsystem(cmds SOURCES ${TL_CMD_SOURCES} INCLUDE_ROOT ${TL_TOOLS_DIR}
  USES sim eval tools_common import vehicle log mcap opencv common)

add_executable(travlearn ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
target_compile_options(travlearn PRIVATE ${TL_WARNINGS})
target_link_libraries(travlearn PRIVATE travlearn_cmds)
# ./build/travlearn, as the README runs it.
set_target_properties(travlearn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS travlearn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
