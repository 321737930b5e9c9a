/*
 * Message definitions of the log channels, in the ros2msg schema encoding
 * (../shared/mcap/registry.md): the top-level .msg text, then each
 * dependency after a line of 80 '=' and a line "MSG: pkg/Type".
 *
 * The MSG line names the type as .msg fields spell it ("std_msgs/Header",
 * not "std_msgs/msg/Header"): that is what rosbag2 writes (its
 * LocalMessageDefinitionSource uses the field's type name) and what
 * Foxglove's parser (@foxglove/rosmsg) matches field types against; with
 * "/msg/" there it cannot resolve "std_msgs/Header header". Schema record
 * names keep the full "pkg/msg/Type" form, as rosbag2's do.
 *
 * The standard definitions are the texts of ros2/common_interfaces,
 * ros2/rcl_interfaces and ros_canopen (Apache-2.0) as kept in
 * ../shared/ros2msg (also ros2/geometry2's tf2_msgs and navigation2's
 * nav2_msgs), embedded here so a log never depends on files at run
 * time. The travlearn_msgs definitions are ours.
 */
#include "log_internal.h"

#include <stdlib.h>
#include <string.h>

/* ---- travlearn_msgs -------------------------------------------------------- */

/* Changing any of these changes the log format: bump TL_LOG_FORMAT_VERSION. */
static const char def_travlearn_frame_input[] =
    "# The exact input of one tl_step call (travlearn/core.h tl_frame_t),\n"
    "# log format 4. Integers only: replay feeds these values back bit for bit.\n"
    "# The MCAP message sequence is the 0-based frame index.\n"
    "\n"
    "uint64 t_ns                 # frame time, nanoseconds\n"
    "\n"
    "# Colour image, RGB8: image_width * image_height * 3 bytes, rows packed,\n"
    "# top row first, stored in image_data as image_codec says:\n"
    "#   0 raw: those bytes as they are\n"
    "#   1 travlearn lossless, G, R-G, B-G predicted as in LOCO-I; the\n"
    "#     stream's first byte is its format: 2 (log format 4) static\n"
    "#     Huffman tables, port/codec/codec_image_huff.c; 1 (log format 3)\n"
    "#     JPEG-LS, port/codec/codec_image.c\n"
    "uint16 image_width\n"
    "uint16 image_height\n"
    "uint8 image_codec\n"
    "uint8[] image_data\n"
    "\n"
    "# Range points (tl_point_t), in the order tl_step saw them, stored in\n"
    "# points_data as points_codec says:\n"
    "#   0 raw: n_points records of 20 bytes, little endian: int32 x_mm,\n"
    "#     y_mm, z_mm (local ENU), uint16 u, v (pixel column, row), uint8\n"
    "#     label (0 none, 1 ground, 2 obstacle), uint8 patch (pixels per\n"
    "#     edge the point stands for; 0, 1: one), uint8[2] reserved\n"
    "#   1 travlearn range codec (pixel, label and x/y/z predicted from the\n"
    "#     points left of and above each one; port/codec/codec_points.c)\n"
    "uint32 n_points\n"
    "uint8 points_codec\n"
    "uint8[] points_data\n"
    "\n"
    "FramePose pose              # vehicle pose\n"
    "FrameBump[] bumps           # bumper events of this frame\n"
    "\n"
    "# Re-centre: before this frame the local ENU origin moved by this many\n"
    "# map extents (TL_MAP_SIZE * TL_CELL_MM mm) east and north; the pose\n"
    "# and points are in the new frame. 0, 0 for none.\n"
    "int32 recentre_x\n"
    "int32 recentre_y\n";

static const char def_travlearn_frame_pose[] =
    "# tl_pose_t: local ENU millimetres; heading is a binary angle\n"
    "# (65536 = one turn, 0 = east, counter-clockwise).\n"
    "int32 x_mm\n"
    "int32 y_mm\n"
    "int32 z_mm\n"
    "uint16 heading\n"
    "uint16 reserved\n";

static const char def_travlearn_frame_bump[] =
    "# tl_bump_t: one bumper hit in this frame.\n"
    "uint8 kind                  # 0 physical, 1 infrared\n"
    "uint8 side                  # 0 left, 1 centre, 2 right\n"
    "uint8[2] reserved\n";

static const char def_travlearn_vehicle_attitude[] =
    "# The INS's roll and pitch at a frame (travlearn/log.h tl_log_attitude_t),\n"
    "# which the core does not consume yet. Binary angles (65536 = one turn),\n"
    "# REP-103: roll positive with the right side down, pitch positive nose down.\n"
    "uint64 t_ns                 # the frame's time\n"
    "uint16 roll\n"
    "uint16 pitch\n";

static const char def_travlearn_step_digest[] =
    "# Digests of one tl_step (output FNV-1a 64, state XXH64: travlearn/core.h).\n"
    "uint32 frame                # 0-based frame index\n"
    "uint64 t_ns\n"
    "uint64 output_digest        # tl_output_digest\n"
    "uint64 state_digest         # tl_state_digest after the step\n"
    "uint16 n_models\n";

static const char def_travlearn_step_stats[] =
    "# What happened in one tl_step (tl_output_t counters).\n"
    "uint32 frame                # 0-based frame index\n"
    "uint64 t_ns\n"
    "uint16 n_models             # models after the step\n"
    "uint16 models_created\n"
    "uint16 models_merged\n"
    "uint16 models_evicted\n"
    "uint32 points_used\n"
    "uint32 points_unlabelled\n"
    "uint32 points_off_image\n"
    "uint32 points_off_map\n"
    "uint16 cells_traversed\n"
    "uint16 bumps_applied\n"
    "bool map_cleared\n";

/* ---- standard definitions (verbatim from ../shared/ros2msg) ------------------ */

static const char def_builtin_interfaces_time[] =
    "# This message communicates ROS Time defined here:\n"
    "# https://design.ros2.org/articles/clock_and_time.html\n"
    "\n"
    "# The seconds component, valid over all int32 values.\n"
    "int32 sec\n"
    "\n"
    "# The nanoseconds component, valid in the range [0, 1e9).\n"
    "uint32 nanosec\n";

static const char def_std_msgs_header[] =
    "# Standard metadata for higher-level stamped data types.\n"
    "# This is generally used to communicate timestamped data\n"
    "# in a particular coordinate frame.\n"
    "\n"
    "# Two-integer timestamp that is expressed as seconds and nanoseconds.\n"
    "builtin_interfaces/Time stamp\n"
    "\n"
    "# Transform frame with which this data is associated.\n"
    "string frame_id\n";

static const char def_geometry_msgs_point[] =
    "# This contains the position of a point in free space\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";

static const char def_geometry_msgs_quaternion[] =
    "# This represents an orientation in free space in quaternion form.\n"
    "\n"
    "float64 x 0\n"
    "float64 y 0\n"
    "float64 z 0\n"
    "float64 w 1\n";

static const char def_geometry_msgs_pose[] =
    "# A representation of pose in free space, composed of position and orientation.\n"
    "\n"
    "Point position\n"
    "Quaternion orientation\n";

static const char def_geometry_msgs_posestamped[] =
    "# A Pose with reference coordinate frame and timestamp\n"
    "\n"
    "std_msgs/Header header\n"
    "Pose pose\n";

static const char def_sensor_msgs_image[] =
    "# This message contains an uncompressed image\n"
    "# (0, 0) is at top-left corner of image\n"
    "\n"
    "std_msgs/Header header # Header timestamp should be acquisition time of image\n"
    "                             # Header frame_id should be optical frame of camera\n"
    "                             # origin of frame should be optical center of cameara\n"
    "                             # +x should point to the right in the image\n"
    "                             # +y should point down in the image\n"
    "                             # +z should point into to plane of the image\n"
    "                             # If the frame_id here and the frame_id of the CameraInfo\n"
    "                             # message associated with the image conflict\n"
    "                             # the behavior is undefined\n"
    "\n"
    "uint32 height                # image height, that is, number of rows\n"
    "uint32 width                 # image width, that is, number of columns\n"
    "\n"
    "# The legal values for encoding are in file include/sensor_msgs/image_encodings.hpp\n"
    "# If you want to standardize a new string format, join\n"
    "# ros-users@lists.ros.org and send an email proposing a new encoding.\n"
    "\n"
    "string encoding       # Encoding of pixels -- channel meaning, ordering, size\n"
    "                      # taken from the list of strings in include/sensor_msgs/image_encodings.hpp\n"
    "\n"
    "uint8 is_bigendian    # is this data bigendian?\n"
    "uint32 step           # Full row length in bytes\n"
    "uint8[] data          # actual matrix data, size is (step * rows)\n";

static const char def_sensor_msgs_pointfield[] =
    "# This message holds the description of one point entry in the\n"
    "# PointCloud2 message format.\n"
    "uint8 INT8    = 1\n"
    "uint8 UINT8   = 2\n"
    "uint8 INT16   = 3\n"
    "uint8 UINT16  = 4\n"
    "uint8 INT32   = 5\n"
    "uint8 UINT32  = 6\n"
    "uint8 FLOAT32 = 7\n"
    "uint8 FLOAT64 = 8\n"
    "\n"
    "# Common PointField names are x, y, z, intensity, rgb, rgba\n"
    "string name      # Name of field\n"
    "uint32 offset    # Offset from start of point struct\n"
    "uint8  datatype  # Datatype enumeration, see above\n"
    "uint32 count     # How many elements in the field\n";

static const char def_sensor_msgs_pointcloud2[] =
    "# This message holds a collection of N-dimensional points, which may\n"
    "# contain additional information such as normals, intensity, etc. The\n"
    "# point data is stored as a binary blob, its layout described by the\n"
    "# contents of the \"fields\" array.\n"
    "#\n"
    "# The point cloud data may be organized 2d (image-like) or 1d (unordered).\n"
    "# Point clouds organized as 2d images may be produced by camera depth sensors\n"
    "# such as stereo or time-of-flight.\n"
    "\n"
    "# Time of sensor data acquisition, and the coordinate frame ID (for 3d points).\n"
    "std_msgs/Header header\n"
    "\n"
    "# 2D structure of the point cloud. If the cloud is unordered, height is\n"
    "# 1 and width is the length of the point cloud.\n"
    "uint32 height\n"
    "uint32 width\n"
    "\n"
    "# Describes the channels and their layout in the binary data blob.\n"
    "PointField[] fields\n"
    "\n"
    "bool    is_bigendian # Is this data bigendian?\n"
    "uint32  point_step   # Length of a point in bytes\n"
    "uint32  row_step     # Length of a row in bytes\n"
    "uint8[] data         # Actual point data, size is (row_step*height)\n"
    "\n"
    "bool is_dense        # True if there are no invalid points\n";

static const char def_can_msgs_frame[] =
    "std_msgs/Header header\n"
    "uint32 id\n"
    "bool is_rtr\n"
    "bool is_extended\n"
    "bool is_error\n"
    "uint8 dlc\n"
    "uint8[8] data\n";

static const char def_nav_msgs_mapmetadata[] =
    "# This hold basic information about the characteristics of the OccupancyGrid\n"
    "\n"
    "# The time at which the map was loaded\n"
    "builtin_interfaces/Time map_load_time\n"
    "\n"
    "# The map resolution [m/cell]\n"
    "float32 resolution\n"
    "\n"
    "# Map width [cells]\n"
    "uint32 width\n"
    "\n"
    "# Map height [cells]\n"
    "uint32 height\n"
    "\n"
    "# The origin of the map [m, m, rad].  This is the real-world pose of the\n"
    "# bottom left corner of cell (0,0) in the map.\n"
    "geometry_msgs/Pose origin\n";

static const char def_nav_msgs_occupancygrid[] =
    "# This represents a 2-D grid map\n"
    "std_msgs/Header header\n"
    "\n"
    "# MetaData for the map\n"
    "MapMetaData info\n"
    "\n"
    "# The map data, in row-major order, starting with (0,0). \n"
    "# Cell (1, 0) will be listed second, representing the next cell in the x direction. \n"
    "# Cell (0, 1) will be at the index equal to info.width, followed by (1, 1).\n"
    "# The values inside are application dependent, but frequently, \n"
    "# 0 represents unoccupied, 1 represents definitely occupied, and\n"
    "# -1 represents unknown. \n"
    "int8[] data\n";

static const char def_geometry_msgs_vector3[] =
    "# This represents a vector in free space.\n"
    "\n"
    "# This is semantically different than a point.\n"
    "# A vector is always anchored at the origin.\n"
    "# When a transform is applied to a vector, only the rotational component is applied.\n"
    "\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";

static const char def_geometry_msgs_transform[] =
    "# A rigid transform: translation in metres, rotation as a unit quaternion.\n"
    "Vector3 translation\n"
    "Quaternion rotation\n";

static const char def_geometry_msgs_transformstamped[] =
    "# The pose of frame child_frame_id in frame header.frame_id at header.stamp.\n"
    "std_msgs/Header header\n"
    "string child_frame_id\n"
    "Transform transform\n";

static const char def_tf2_msgs_tfmessage[] =
    "# All transforms published at one time on /tf or /tf_static.\n"
    "geometry_msgs/TransformStamped[] transforms\n";

static const char def_sensor_msgs_roi[] =
    "# This message is used to specify a region of interest within an image.\n"
    "#\n"
    "# When used to specify the ROI setting of the camera when the image was\n"
    "# taken, the height and width fields should either match the height and\n"
    "# width fields for the associated image; or height = width = 0\n"
    "# indicates that the full resolution image was captured.\n"
    "\n"
    "uint32 x_offset  # Leftmost pixel of the ROI\n"
    "                 # (0 if the ROI includes the left edge of the image)\n"
    "uint32 y_offset  # Topmost pixel of the ROI\n"
    "                 # (0 if the ROI includes the top edge of the image)\n"
    "uint32 height    # Height of ROI\n"
    "uint32 width     # Width of ROI\n"
    "\n"
    "# True if a distinct rectified ROI should be calculated from the \"raw\"\n"
    "# ROI in this message. Typically this should be False if the full image\n"
    "# is captured (ROI not used), and True if a subwindow is captured (ROI\n"
    "# used).\n"
    "bool do_rectify\n";

static const char def_sensor_msgs_camerainfo[] =
    "# This message defines meta information for a camera. It should be in a\n"
    "# camera namespace on topic \"camera_info\" and accompanied by up to five\n"
    "# image topics named:\n"
    "#\n"
    "#   image_raw - raw data from the camera driver, possibly Bayer encoded\n"
    "#   image            - monochrome, distorted\n"
    "#   image_color      - color, distorted\n"
    "#   image_rect       - monochrome, rectified\n"
    "#   image_rect_color - color, rectified\n"
    "#\n"
    "# The image_pipeline contains packages (image_proc, stereo_image_proc)\n"
    "# for producing the four processed image topics from image_raw and\n"
    "# camera_info. The meaning of the camera parameters are described in\n"
    "# detail at http://www.ros.org/wiki/image_pipeline/CameraInfo.\n"
    "#\n"
    "# The image_geometry package provides a user-friendly interface to\n"
    "# common operations using this meta information. If you want to, e.g.,\n"
    "# project a 3d point into image coordinates, we strongly recommend\n"
    "# using image_geometry.\n"
    "#\n"
    "# If the camera is uncalibrated, the matrices D, K, R, P should be left\n"
    "# zeroed out. In particular, clients may assume that K[0] == 0.0\n"
    "# indicates an uncalibrated camera.\n"
    "\n"
    "#######################################################################\n"
    "#                     Image acquisition info                          #\n"
    "#######################################################################\n"
    "\n"
    "# Time of image acquisition, camera coordinate frame ID\n"
    "std_msgs/Header header # Header timestamp should be acquisition time of image\n"
    "                             # Header frame_id should be optical frame of camera\n"
    "                             # origin of frame should be optical center of camera\n"
    "                             # +x should point to the right in the image\n"
    "                             # +y should point down in the image\n"
    "                             # +z should point into the plane of the image\n"
    "\n"
    "\n";

/* (In parts: C99 promises string literals of 4095 characters only.) */
static const char def_sensor_msgs_camerainfo_2[] =
    "#######################################################################\n"
    "#                      Calibration Parameters                         #\n"
    "#######################################################################\n"
    "# These are fixed during camera calibration. Their values will be the #\n"
    "# same in all messages until the camera is recalibrated. Note that    #\n"
    "# self-calibrating systems may \"recalibrate\" frequently.              #\n"
    "#                                                                     #\n"
    "# The internal parameters can be used to warp a raw (distorted) image #\n"
    "# to:                                                                 #\n"
    "#   1. An undistorted image (requires D and K)                        #\n"
    "#   2. A rectified image (requires D, K, R)                           #\n"
    "# The projection matrix P projects 3D points into the rectified image.#\n"
    "#######################################################################\n"
    "\n"
    "# The image dimensions with which the camera was calibrated.\n"
    "# Normally this will be the full camera resolution in pixels.\n"
    "uint32 height\n"
    "uint32 width\n"
    "\n"
    "# The distortion model used. Supported models are listed in\n"
    "# sensor_msgs/distortion_models.hpp. For most cameras, \"plumb_bob\" - a\n"
    "# simple model of radial and tangential distortion - is sufficent.\n"
    "string distortion_model\n"
    "\n"
    "# The distortion parameters, size depending on the distortion model.\n"
    "# For \"plumb_bob\", the 5 parameters are: (k1, k2, t1, t2, k3).\n"
    "float64[] d\n"
    "\n"
    "# Intrinsic camera matrix for the raw (distorted) images.\n"
    "#     [fx  0 cx]\n"
    "# K = [ 0 fy cy]\n"
    "#     [ 0  0  1]\n"
    "# Projects 3D points in the camera coordinate frame to 2D pixel\n"
    "# coordinates using the focal lengths (fx, fy) and principal point\n"
    "# (cx, cy).\n"
    "float64[9]  k # 3x3 row-major matrix\n"
    "\n"
    "# Rectification matrix (stereo cameras only)\n"
    "# A rotation matrix aligning the camera coordinate system to the ideal\n"
    "# stereo image plane so that epipolar lines in both stereo images are\n"
    "# parallel.\n"
    "float64[9]  r # 3x3 row-major matrix\n"
    "\n"
    "# Projection/camera matrix\n"
    "#     [fx'  0  cx' Tx]\n"
    "# P = [ 0  fy' cy' Ty]\n"
    "#     [ 0   0   1   0]\n"
    "# By convention, this matrix specifies the intrinsic (camera) matrix\n"
    "#  of the processed (rectified) image. That is, the left 3x3 portion\n"
    "#  is the normal camera intrinsic matrix for the rectified image.\n"
    "# It projects 3D points in the camera coordinate frame to 2D pixel\n"
    "#  coordinates using the focal lengths (fx', fy') and principal point\n"
    "#  (cx', cy') - these may differ from the values in K.\n"
    "# For monocular cameras, Tx = Ty = 0. Normally, monocular cameras will\n"
    "#  also have R = the identity and P[1:3,1:3] = K.\n"
    "# For a stereo pair, the fourth column [Tx Ty 0]' is related to the\n"
    "#  position of the optical center of the second camera in the first\n"
    "#  camera's frame. We assume Tz = 0 so both cameras are in the same\n"
    "#  stereo image plane. The first camera always has Tx = Ty = 0. For\n"
    "#  the right (second) camera of a horizontal stereo pair, Ty = 0 and\n"
    "#  Tx = -fx' * B, where B is the baseline between the cameras.\n"
    "# Given a 3D point [X Y Z]', the projection (x, y) of the point onto\n"
    "#  the rectified image is given by:\n"
    "#  [u v w]' = P * [X Y Z 1]'\n"
    "#         x = u / w\n"
    "#         y = v / w\n"
    "#  This holds for both images of a stereo pair.\n"
    "float64[12] p # 3x4 row-major matrix\n"
    "\n";

static const char def_sensor_msgs_camerainfo_3[] =
    "\n"
    "\n"
    "#######################################################################\n"
    "#                      Operational Parameters                         #\n"
    "#######################################################################\n"
    "# These define the image region actually captured by the camera       #\n"
    "# driver. Although they affect the geometry of the output image, they #\n"
    "# may be changed freely without recalibrating the camera.             #\n"
    "#######################################################################\n"
    "\n"
    "# Binning refers here to any camera setting which combines rectangular\n"
    "#  neighborhoods of pixels into larger \"super-pixels.\" It reduces the\n"
    "#  resolution of the output image to\n"
    "#  (width / binning_x) x (height / binning_y).\n"
    "# The default values binning_x = binning_y = 0 is considered the same\n"
    "#  as binning_x = binning_y = 1 (no subsampling).\n"
    "uint32 binning_x\n"
    "uint32 binning_y\n"
    "\n"
    "# Region of interest (subwindow of full camera resolution), given in\n"
    "#  full resolution (unbinned) image coordinates. A particular ROI\n"
    "#  always denotes the same window of pixels on the camera sensor,\n"
    "#  regardless of binning settings.\n"
    "# The default setting of roi (all values 0) is considered the same as\n"
    "#  full resolution (roi.width = width, roi.height = height).\n"
    "RegionOfInterest roi\n";

static const char def_nav2_msgs_costmapmetadata[] =
    "# Size and placement of a nav2 Costmap.\n"
    "builtin_interfaces/Time map_load_time\n"
    "builtin_interfaces/Time update_time\n"
    "string layer\n"
    "float32 resolution        # metres per cell\n"
    "uint32 size_x             # cells along x\n"
    "uint32 size_y             # cells along y\n"
    "geometry_msgs/Pose origin # pose of the corner of cell (0, 0)\n";

static const char def_nav2_msgs_costmap[] =
    "# A 2-D cost grid as nav2 uses it: one uint8 cost per cell, row-major from cell (0, 0).\n"
    "# Values: 0 free, 1..252 graded, 253 inscribed, 254 lethal, 255 unknown.\n"
    "std_msgs/Header header\n"
    "CostmapMetaData metadata\n"
    "uint8[] data\n";

/* ---- assembly ------------------------------------------------------------ */

#define MAX_PARTS 3

typedef struct {
    const char *name;
    const char *text[MAX_PARTS]; /* the text, in parts when long; NULL after the last */
} msgdef_t;

enum {
    D_TIME, D_HEADER, D_POINT, D_QUATERNION, D_POSE, D_POSE_STAMPED, D_IMAGE,
    D_POINT_FIELD, D_POINT_CLOUD2, D_CAN_FRAME, D_MAP_META, D_OCC_GRID,
    D_FRAME_INPUT, D_FRAME_POSE, D_FRAME_BUMP, D_STEP_DIGEST, D_STEP_STATS,
    D_VECTOR3, D_TRANSFORM, D_TRANSFORM_STAMPED, D_TF_MESSAGE, D_ROI, D_CAMERA_INFO,
    D_COSTMAP_META, D_COSTMAP,
    D_VEHICLE_ATTITUDE,
    D_COUNT
};

static const msgdef_t defs[D_COUNT] = {
    {"builtin_interfaces/msg/Time", {def_builtin_interfaces_time}},
    {"std_msgs/msg/Header", {def_std_msgs_header}},
    {"geometry_msgs/msg/Point", {def_geometry_msgs_point}},
    {"geometry_msgs/msg/Quaternion", {def_geometry_msgs_quaternion}},
    {"geometry_msgs/msg/Pose", {def_geometry_msgs_pose}},
    {"geometry_msgs/msg/PoseStamped", {def_geometry_msgs_posestamped}},
    {"sensor_msgs/msg/Image", {def_sensor_msgs_image}},
    {"sensor_msgs/msg/PointField", {def_sensor_msgs_pointfield}},
    {"sensor_msgs/msg/PointCloud2", {def_sensor_msgs_pointcloud2}},
    {"can_msgs/msg/Frame", {def_can_msgs_frame}},
    {"nav_msgs/msg/MapMetaData", {def_nav_msgs_mapmetadata}},
    {"nav_msgs/msg/OccupancyGrid", {def_nav_msgs_occupancygrid}},
    {"travlearn_msgs/msg/FrameInput", {def_travlearn_frame_input}},
    {"travlearn_msgs/msg/FramePose", {def_travlearn_frame_pose}},
    {"travlearn_msgs/msg/FrameBump", {def_travlearn_frame_bump}},
    {"travlearn_msgs/msg/StepDigest", {def_travlearn_step_digest}},
    {"travlearn_msgs/msg/StepStats", {def_travlearn_step_stats}},
    {"geometry_msgs/msg/Vector3", {def_geometry_msgs_vector3}},
    {"geometry_msgs/msg/Transform", {def_geometry_msgs_transform}},
    {"geometry_msgs/msg/TransformStamped", {def_geometry_msgs_transformstamped}},
    {"tf2_msgs/msg/TFMessage", {def_tf2_msgs_tfmessage}},
    {"sensor_msgs/msg/RegionOfInterest", {def_sensor_msgs_roi}},
    {"sensor_msgs/msg/CameraInfo", {def_sensor_msgs_camerainfo, def_sensor_msgs_camerainfo_2, def_sensor_msgs_camerainfo_3}},
    {"nav2_msgs/msg/CostmapMetaData", {def_nav2_msgs_costmapmetadata}},
    {"nav2_msgs/msg/Costmap", {def_nav2_msgs_costmap}},
    {"travlearn_msgs/msg/VehicleAttitude", {def_travlearn_vehicle_attitude}},
};

#define MAX_DEPS 6
#define END (-1)

/* Top-level type, then every type it uses (transitively), each once. */
static const int schema_defs[TL_SCHEMA_COUNT][MAX_DEPS + 1] = {
    /* TL_SCHEMA_FRAME_INPUT */ {D_FRAME_INPUT, D_FRAME_POSE, D_FRAME_BUMP, END},
    /* TL_SCHEMA_STEP_DIGEST */ {D_STEP_DIGEST, END},
    /* TL_SCHEMA_STEP_STATS */ {D_STEP_STATS, END},
    /* TL_SCHEMA_IMAGE */ {D_IMAGE, D_HEADER, D_TIME, END},
    /* TL_SCHEMA_POINT_CLOUD2 */ {D_POINT_CLOUD2, D_HEADER, D_TIME, D_POINT_FIELD, END},
    /* TL_SCHEMA_POSE_STAMPED */
    {D_POSE_STAMPED, D_HEADER, D_TIME, D_POSE, D_POINT, D_QUATERNION, END},
    /* TL_SCHEMA_CAN_FRAME */ {D_CAN_FRAME, D_HEADER, D_TIME, END},
    /* TL_SCHEMA_OCCUPANCY_GRID */
    {D_OCC_GRID, D_HEADER, D_TIME, D_MAP_META, D_POSE, D_POINT, D_QUATERNION},
    /* TL_SCHEMA_TF_MESSAGE */
    {D_TF_MESSAGE, D_TRANSFORM_STAMPED, D_HEADER, D_TIME, D_TRANSFORM, D_VECTOR3, D_QUATERNION},
    /* TL_SCHEMA_CAMERA_INFO */ {D_CAMERA_INFO, D_HEADER, D_TIME, D_ROI, END},
    /* TL_SCHEMA_COSTMAP */
    {D_COSTMAP, D_HEADER, D_TIME, D_COSTMAP_META, D_POSE, D_POINT, D_QUATERNION},
    /* TL_SCHEMA_VEHICLE_ATTITUDE */ {D_VEHICLE_ATTITUDE, END},
};

static const char separator[] =
    "================================================================================\n";

/* "pkg/msg/Type" -> "pkg/Type" into out (which has room for name);
 * returns the length written. */
static size_t field_type_name(const char *name, char *out)
{
    const char *mid = strstr(name, "/msg/");
    size_t n;
    if (!mid) {
        n = strlen(name);
        memcpy(out, name, n);
        return n;
    }
    n = (size_t)(mid - name);
    memcpy(out, name, n);
    out[n] = '/';
    memcpy(out + n + 1, mid + 5, strlen(mid + 5));
    return n + 1 + strlen(mid + 5);
}

const char *tl_schema_name(tl_schema_id_t id)
{
    if ((unsigned)id >= TL_SCHEMA_COUNT)
        return "";
    return defs[schema_defs[id][0]].name;
}

int tl_schema_text(tl_schema_id_t id, char **text, size_t *len)
{
    size_t n = 0, i, at, k;
    const int *list;
    char *buf;
    *text = NULL;
    *len = 0;
    if ((unsigned)id >= TL_SCHEMA_COUNT)
        return TL_ERR_INPUT;
    list = schema_defs[id];
    for (i = 0; i <= MAX_DEPS && list[i] != END; i++) {
        const msgdef_t *d = &defs[list[i]];
        if (i > 0)
            n += sizeof separator - 1 + strlen("MSG: ") + strlen(d->name) + 1;
        for (k = 0; k < MAX_PARTS && d->text[k]; k++)
            n += strlen(d->text[k]);
    }
    buf = (char *)malloc(n + 1);
    if (!buf)
        return TL_ERR_NOMEM;
    at = 0;
    for (i = 0; i <= MAX_DEPS && list[i] != END; i++) {
        const msgdef_t *d = &defs[list[i]];
        if (i > 0) {
            memcpy(buf + at, separator, sizeof separator - 1);
            at += sizeof separator - 1;
            memcpy(buf + at, "MSG: ", 5);
            at += 5;
            at += field_type_name(d->name, buf + at);
            buf[at++] = '\n';
        }
        for (k = 0; k < MAX_PARTS && d->text[k]; k++) {
            size_t m = strlen(d->text[k]);
            memcpy(buf + at, d->text[k], m);
            at += m;
        }
    }
    buf[at] = '\0';
    *text = buf;
    *len = at;
    return TL_OK;
}
