# tools/common: what several commands share: the option parser and the
# option tables, the progress bar and the ground-truth CSV format (written
# by sim and label, read by eval).
tl_add_subsystem(tools_common INCLUDE_ROOT ${TL_TOOLS_DIR} USES common)
