# tools/sim: the LAGR-like simulator behind `travlearn sim` (see README.md).
tl_add_subsystem(sim INCLUDE_ROOT ${TL_TOOLS_DIR} USES tools_common log common)
