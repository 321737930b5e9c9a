# port/vehicle: the vehicle's inputs: CAN, bumpers, NMEA, pose tracks (see README.md).
tl_add_subsystem(vehicle HEADERS vehicle.h nmea.h USES log common)
