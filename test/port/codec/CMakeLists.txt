tl_add_checks(LIBS travlearn_codec INCLUDES ${PROJECT_SOURCE_DIR}/port/codec)
