# The real development frames (../shared/devdata) as an evaluation set:
# the labels in test/data/devdata/, the labeller test on them, the script
# that imports and evaluates every folder, and the labelling aid that drew
# the crops the labels were made from (devdata_sheet, not a test).
add_executable(devdata_sheet devdata_sheet.c)
target_compile_options(devdata_sheet PRIVATE ${TL_WARNINGS})
target_link_libraries(devdata_sheet PRIVATE travlearn_opencv travlearn_common)
tl_add_checks(LIBS travlearn_import)
tl_add_scripts()
