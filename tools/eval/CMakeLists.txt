# tools/eval: the evaluation behind `travlearn eval` and its HTML report (see README.md).
tl_add_subsystem(eval INCLUDE_ROOT ${TL_TOOLS_DIR} USES tools_common log opencv common)
