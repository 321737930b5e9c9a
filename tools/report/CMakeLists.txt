# tools/report: the HTML report of an evaluation, `eval --report` (see README.md).
tl_add_subsystem(report INCLUDE_ROOT ${TL_TOOLS_DIR} USES eval opencv common)
