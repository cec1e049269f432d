// The definitions and MD5s of the message types of a flight's bag, stored as constants so that
// cmpcc writes bags without ROS installed.
//
// Generated once on Debian 12 with its ROS 1 packages (python3-genmsg) from the .msg files under
// /usr/share/{std,geometry,nav,visualization}_msgs/msg, tf2_msgs/TFMessage.msg (one line,
// "geometry_msgs/TransformStamped[] transforms"; Debian ships it only inside its generated
// headers) and quadrotor_msgs/PositionCommand.msg of the authors' stack (uav_simulator/Utils/
// quadrotor_msgs in Fast-Planner, ego-planner and FUEL; its spelling TRAJECTROY_STATUS_ABORT
// kept):
//   ctx = genmsg.MsgContext.create_default()
//   spec = genmsg.msg_loader.load_msg_by_type(ctx, name, search_path)
//   genmsg.msg_loader.load_depends(ctx, spec, search_path)
//   md5 = genmsg.gentools.compute_md5(ctx, spec)
//   definition = genmsg.gentools.compute_full_text(ctx, spec)
// The texts keep the .msg files' trailing spaces. tests/cli/check_flight_bag.py recomputes each
// MD5 from the stored text with genpy and compares the texts with Debian's Python message
// classes where Debian has them.
//
// Each .msg text is stored once; a type's full definition is composed from its own and its
// dependencies' texts in genmsg's order.

#include "cmpcc/io/ros_message_types.hpp"

#include <initializer_list>
#include <string>

namespace cmpcc::io {

namespace {

// std_msgs/Header
constexpr const char* kHeaderMsg = R"msg(# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data 
# in a particular coordinate frame.
# 
# sequence ID: consecutively increasing ID 
uint32 seq
#Two-integer timestamp that is expressed as:
# * stamp.sec: seconds (stamp_secs) since epoch (in Python the variable is called 'secs')
# * stamp.nsec: nanoseconds since stamp_secs (in Python the variable is called 'nsecs')
# time-handling sugar is provided by the client library
time stamp
#Frame this data is associated with
string frame_id
)msg";

// geometry_msgs/PoseWithCovariance
constexpr const char* kPoseWithCovarianceMsg =
    R"msg(# This represents a pose in free space with uncertainty.

Pose pose

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
)msg";

// geometry_msgs/Pose
constexpr const char* kPoseMsg =
    R"msg(# A representation of pose in free space, composed of position and orientation. 
Point position
Quaternion orientation
)msg";

// geometry_msgs/Point
constexpr const char* kPointMsg = R"msg(# This contains the position of a point in free space
float64 x
float64 y
float64 z
)msg";

// geometry_msgs/Quaternion
constexpr const char* kQuaternionMsg =
    R"msg(# This represents an orientation in free space in quaternion form.

float64 x
float64 y
float64 z
float64 w
)msg";

// geometry_msgs/TwistWithCovariance
constexpr const char* kTwistWithCovarianceMsg =
    R"msg(# This expresses velocity in free space with uncertainty.

Twist twist

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
)msg";

// geometry_msgs/Twist
constexpr const char* kTwistMsg =
    R"msg(# This expresses velocity in free space broken into its linear and angular parts.
Vector3  linear
Vector3  angular
)msg";

// geometry_msgs/Vector3
constexpr const char* kVector3Msg = R"msg(# This represents a vector in free space. 
# It is only meant to represent a direction. Therefore, it does not
# make sense to apply a translation to it (e.g., when applying a 
# generic rigid transformation to a Vector3, tf2 will only apply the
# rotation). If you want your data to be translatable too, use the
# geometry_msgs/Point message instead.

float64 x
float64 y
float64 z)msg";

// geometry_msgs/PoseStamped
constexpr const char* kPoseStampedMsg = R"msg(# A Pose with reference coordinate frame and timestamp
Header header
Pose pose
)msg";

// visualization_msgs/Marker
constexpr const char* kMarkerMsg =
    R"msg(# See http://www.ros.org/wiki/rviz/DisplayTypes/Marker and http://www.ros.org/wiki/rviz/Tutorials/Markers%3A%20Basic%20Shapes for more information on using this message with rviz

uint8 ARROW=0
uint8 CUBE=1
uint8 SPHERE=2
uint8 CYLINDER=3
uint8 LINE_STRIP=4
uint8 LINE_LIST=5
uint8 CUBE_LIST=6
uint8 SPHERE_LIST=7
uint8 POINTS=8
uint8 TEXT_VIEW_FACING=9
uint8 MESH_RESOURCE=10
uint8 TRIANGLE_LIST=11

uint8 ADD=0
uint8 MODIFY=0
uint8 DELETE=2
uint8 DELETEALL=3

Header header                        # header for time/frame information
string ns                            # Namespace to place this object in... used in conjunction with id to create a unique name for the object
int32 id 		                         # object ID useful in conjunction with the namespace for manipulating and deleting the object later
int32 type 		                       # Type of object
int32 action 	                       # 0 add/modify an object, 1 (deprecated), 2 deletes an object, 3 deletes all objects
geometry_msgs/Pose pose                 # Pose of the object
geometry_msgs/Vector3 scale             # Scale of the object 1,1,1 means default (usually 1 meter square)
std_msgs/ColorRGBA color             # Color [0.0-1.0]
duration lifetime                    # How long the object should last before being automatically deleted.  0 means forever
bool frame_locked                    # If this marker should be frame-locked, i.e. retransformed into its frame every timestep

#Only used if the type specified has some use for them (eg. POINTS, LINE_STRIP, ...)
geometry_msgs/Point[] points
#Only used if the type specified has some use for them (eg. POINTS, LINE_STRIP, ...)
#number of colors must either be 0 or equal to the number of points
#NOTE: alpha is not yet used
std_msgs/ColorRGBA[] colors

# NOTE: only used for text markers
string text

# NOTE: only used for MESH_RESOURCE markers
string mesh_resource
bool mesh_use_embedded_materials
)msg";

// std_msgs/ColorRGBA
constexpr const char* kColorRGBAMsg = R"msg(float32 r
float32 g
float32 b
float32 a
)msg";

// geometry_msgs/TransformStamped
constexpr const char* kTransformStampedMsg =
    R"msg(# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id
#
# This message is mostly used by the 
# <a href="http://wiki.ros.org/tf">tf</a> package. 
# See its documentation for more information.

Header header
string child_frame_id # the frame id of the child frame
Transform transform
)msg";

// geometry_msgs/Transform
constexpr const char* kTransformMsg =
    R"msg(# This represents the transform between two coordinate frames in free space.

Vector3 translation
Quaternion rotation
)msg";

struct Dependency {
  const char* name;
  const char* text;
};

// compute_full_text: the type's .msg, then for each type it uses a line of 80 '=', "MSG: name"
// and that type's .msg.
std::string fullDefinition(const char* own, std::initializer_list<Dependency> dependencies) {
  std::string text = own;
  for (const Dependency& dependency : dependencies) {
    text += "\n" + std::string(80, '=') + "\nMSG: " + dependency.name + "\n" + dependency.text;
  }
  return text;
}

// nav_msgs/Odometry
constexpr const char* kOdometryOwn =
    R"msg(# This represents an estimate of a position and velocity in free space.  
# The pose in this message should be specified in the coordinate frame given by header.frame_id.
# The twist in this message should be specified in the coordinate frame given by the child_frame_id
Header header
string child_frame_id
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
)msg";

// quadrotor_msgs/PositionCommand
constexpr const char* kPositionCommandOwn = R"msg(std_msgs/Header header
geometry_msgs/Point position
geometry_msgs/Vector3 velocity
geometry_msgs/Vector3 acceleration
float64 yaw
float64 yaw_dot
float64[3] kx
float64[3] kv 

uint32 trajectory_id

uint8 TRAJECTORY_STATUS_EMPTY = 0
uint8 TRAJECTORY_STATUS_READY = 1
uint8 TRAJECTORY_STATUS_COMPLETED = 3
uint8 TRAJECTROY_STATUS_ABORT = 4
uint8 TRAJECTORY_STATUS_ILLEGAL_START = 5
uint8 TRAJECTORY_STATUS_ILLEGAL_FINAL = 6
uint8 TRAJECTORY_STATUS_IMPOSSIBLE = 7

# Its ID number will start from 1, allowing you comparing it with 0.
uint8 trajectory_flag
)msg";

// nav_msgs/Path
constexpr const char* kPathOwn =
    R"msg(#An array of poses that represents a Path for a robot to follow
Header header
geometry_msgs/PoseStamped[] poses
)msg";

// visualization_msgs/MarkerArray
constexpr const char* kMarkerArrayOwn = R"msg(Marker[] markers
)msg";

// tf2_msgs/TFMessage
constexpr const char* kTfMessageOwn = R"msg(geometry_msgs/TransformStamped[] transforms
)msg";

}  // namespace

const RosMessageType& odometryType() {
  static const std::string definition =
      fullDefinition(kOdometryOwn, {{"std_msgs/Header", kHeaderMsg},
                                    {"geometry_msgs/PoseWithCovariance", kPoseWithCovarianceMsg},
                                    {"geometry_msgs/Pose", kPoseMsg},
                                    {"geometry_msgs/Point", kPointMsg},
                                    {"geometry_msgs/Quaternion", kQuaternionMsg},
                                    {"geometry_msgs/TwistWithCovariance", kTwistWithCovarianceMsg},
                                    {"geometry_msgs/Twist", kTwistMsg},
                                    {"geometry_msgs/Vector3", kVector3Msg}});
  static const RosMessageType type{"nav_msgs/Odometry", "cd5e73d190d741a2f92e81eda573aca7",
                                   definition.c_str()};
  return type;
}

const RosMessageType& positionCommandType() {
  static const std::string definition =
      fullDefinition(kPositionCommandOwn, {{"std_msgs/Header", kHeaderMsg},
                                           {"geometry_msgs/Point", kPointMsg},
                                           {"geometry_msgs/Vector3", kVector3Msg}});
  static const RosMessageType type{"quadrotor_msgs/PositionCommand",
                                   "4712f0609ca29a79af79a35ca3e3967a", definition.c_str()};
  return type;
}

const RosMessageType& pathType() {
  static const std::string definition =
      fullDefinition(kPathOwn, {{"std_msgs/Header", kHeaderMsg},
                                {"geometry_msgs/PoseStamped", kPoseStampedMsg},
                                {"geometry_msgs/Pose", kPoseMsg},
                                {"geometry_msgs/Point", kPointMsg},
                                {"geometry_msgs/Quaternion", kQuaternionMsg}});
  static const RosMessageType type{"nav_msgs/Path", "6227e2b7e9cce15051f669a5e197bbf7",
                                   definition.c_str()};
  return type;
}

const RosMessageType& markerArrayType() {
  static const std::string definition =
      fullDefinition(kMarkerArrayOwn, {{"visualization_msgs/Marker", kMarkerMsg},
                                       {"std_msgs/Header", kHeaderMsg},
                                       {"geometry_msgs/Pose", kPoseMsg},
                                       {"geometry_msgs/Point", kPointMsg},
                                       {"geometry_msgs/Quaternion", kQuaternionMsg},
                                       {"geometry_msgs/Vector3", kVector3Msg},
                                       {"std_msgs/ColorRGBA", kColorRGBAMsg}});
  static const RosMessageType type{"visualization_msgs/MarkerArray",
                                   "d155b9ce5188fbaf89745847fd5882d7", definition.c_str()};
  return type;
}

const RosMessageType& tfMessageType() {
  static const std::string definition =
      fullDefinition(kTfMessageOwn, {{"geometry_msgs/TransformStamped", kTransformStampedMsg},
                                     {"std_msgs/Header", kHeaderMsg},
                                     {"geometry_msgs/Transform", kTransformMsg},
                                     {"geometry_msgs/Vector3", kVector3Msg},
                                     {"geometry_msgs/Quaternion", kQuaternionMsg}});
  static const RosMessageType type{"tf2_msgs/TFMessage", "94810edda583a504dfda3829e70d7eec",
                                   definition.c_str()};
  return type;
}

std::vector<const RosMessageType*> rosMessageTypes() {
  return {&odometryType(), &positionCommandType(), &pathType(), &markerArrayType(),
          &tfMessageType()};
}

}  // namespace cmpcc::io
