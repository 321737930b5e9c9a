# port/log: travlearn logs on top of MCAP (see README.md).
tl_add_subsystem(log HEADERS log.h cdr.h USES mcap codec common)
