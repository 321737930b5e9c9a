# The port layer: everything that touches the outside world, one folder per
# subsystem (see port/README.md). Each folder's CMakeLists.txt declares its
# library travlearn_<name> and what it may use; the order here is the
# layering, lowest first.
add_subdirectory(common)    # errors, messages, files, numbers, config files
add_subdirectory(mcap)      # the MCAP file format
add_subdirectory(codec)     # lossless image and range-point codecs (log format 3)
add_subdirectory(log)       # travlearn logs on MCAP, CDR messages, replay
add_subdirectory(opencv)    # image files and the labelling window
add_subdirectory(vehicle)   # CAN, bumpers, NMEA, pose tracks
add_subdirectory(import)    # folders and ROS 2 bags into logs

# travlearn::port: the whole port layer in one name.
add_library(travlearn_port INTERFACE)
add_library(travlearn::port ALIAS travlearn_port)
target_link_libraries(travlearn_port INTERFACE
  travlearn_common travlearn_mcap travlearn_codec travlearn_log travlearn_opencv travlearn_vehicle
  travlearn_import)
