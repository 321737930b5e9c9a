# The port layer's suites, one folder per subsystem as in port/.
add_subdirectory(common)
add_subdirectory(mcap)
add_subdirectory(codec)
add_subdirectory(log)
add_subdirectory(opencv)
add_subdirectory(vehicle)
add_subdirectory(import)
