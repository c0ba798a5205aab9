"""The apriltags_ros/AprilTagDetectionArray message type of lab4.bag, without the apriltags_ros package.

The definition text is the one lab4.bag's connection header carries (apriltags_ros is not installed
here); genpy builds a class from it that serialises byte for byte like the recorder's.
"""
TYPE = 'apriltags_ros/AprilTagDetectionArray'
MD5SUM = '93c0a301ed9e6633dc34b8117d49ebd4'
# Kept verbatim, trailing spaces included, so a bag written with it carries lab4.bag's definition.
DEFINITION = """AprilTagDetection[] detections
================================================================================
MSG: apriltags_ros/AprilTagDetection
int32 id
float64 size
geometry_msgs/PoseStamped pose
================================================================================
MSG: geometry_msgs/PoseStamped
# A Pose with reference coordinate frame and timestamp
Header header
Pose pose

================================================================================
MSG: std_msgs/Header
# Standard metadata for higher-level stamped data types.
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
# 0: no frame
# 1: global frame
string frame_id

================================================================================
MSG: geometry_msgs/Pose
# A representation of pose in free space, composed of postion and orientation. 
Point position
Quaternion orientation

================================================================================
MSG: geometry_msgs/Point
# This contains the position of a point in free space
float64 x
float64 y
float64 z

================================================================================
MSG: geometry_msgs/Quaternion
# This represents an orientation in free space in quaternion form.

float64 x
float64 y
float64 z
float64 w
"""

_classes = {}


def detection_array_class():
    """Return (AprilTagDetectionArray, AprilTagDetection) classes built from DEFINITION."""
    if not _classes:
        import genpy.dynamic
        _classes.update(genpy.dynamic.generate_dynamic(TYPE, DEFINITION))
        if _classes[TYPE]._md5sum != MD5SUM:
            raise RuntimeError('AprilTag definition md5 %s != %s' % (_classes[TYPE]._md5sum, MD5SUM))
    return _classes[TYPE], _classes['apriltags_ros/AprilTagDetection']
