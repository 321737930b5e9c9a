# tools/label: the labelling session behind `travlearn label` (see README.md):
# the points of each frame and the ground-truth file; the window is drawn by
# port/opencv.
tl_add_subsystem(label INCLUDE_ROOT ${TL_TOOLS_DIR} USES tools_common common)
