# The `travlearn` command: tools/main.c dispatches to tools/cmd_<name>.c.
file(GLOB TL_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
file(GLOB TL_TOOL_MAIN CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
# Until tools/main.c (the subcommand table) exists there is nothing to link.
if(NOT TL_TOOL_MAIN)
  message(STATUS "tools/main.c does not exist yet: the travlearn command is not built")
  return()
endif()

# Everything but main.c is a library, so that tests link the same code the
# command runs (the simulator, the evaluator, the subcommands themselves).
list(REMOVE_ITEM TL_TOOL_SOURCES ${TL_TOOL_MAIN})
add_library(travlearn_tools STATIC ${TL_TOOL_SOURCES})
target_include_directories(travlearn_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(travlearn_tools PRIVATE ${TL_WARNINGS})
if(TARGET travlearn_port)
  target_link_libraries(travlearn_tools PUBLIC travlearn_port)
endif()
target_link_libraries(travlearn_tools PUBLIC travlearn_core)
if(TL_LIBM)
  target_link_libraries(travlearn_tools PUBLIC ${TL_LIBM})
endif()

add_executable(travlearn ${TL_TOOL_MAIN})
target_compile_options(travlearn PRIVATE ${TL_WARNINGS})
target_link_libraries(travlearn PRIVATE travlearn_tools)
# ./build/travlearn, as the README runs it.
set_target_properties(travlearn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS travlearn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
