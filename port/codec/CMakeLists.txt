# port/codec: lossless codecs of the log's FrameInput (see README.md).
tl_add_subsystem(codec HEADERS codec.h USES common)
