# port/import: folders of images and ROS 2 bags into travlearn logs (see README.md).
tl_add_subsystem(import HEADERS import.h USES vehicle log mcap opencv common)
