# port/vehicle: the vehicle's inputs: CAN, bumpers, NMEA, pose tracks, and in
# live/ the live sources and the vehicle loop, `travlearn run` (see README.md).
file(GLOB tl_vehicle_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.c ${CMAKE_CURRENT_SOURCE_DIR}/live/*.c)
tl_add_subsystem(vehicle HEADERS vehicle.h nmea.h run.h USES log opencv common
  SOURCES ${tl_vehicle_sources})
