"""Camera optical frame to robot frame for AprilTag detections (CSE 468/568 Lab 4 helper).

`rosrun lab4 transformation BAG` (lab4.localization.detections) prints a bag's detections with it.

The optical frame has z forward, x right and y down; the robot frame (base_footprint) has x
forward, y left and z up. (The course's C++ twin has the typo robot_y = -camera_z.)
"""


def camera2Robot(camera_x, camera_y, camera_z):
    """Return (robot_x, robot_y, robot_z) of a point given in the camera optical frame."""
    return camera_z, -camera_x, camera_y


def robot_frame_tag(tag_id, camera_x, camera_y, camera_z):
    """(id, x, y, z) in the robot frame of tag `tag_id` seen at (camera_x, camera_y, camera_z)."""
    return (int(tag_id),) + tuple(float(v) for v in camera2Robot(camera_x, camera_y, camera_z))


def transform_tags_to_robot_frame(detections):
    """Return [(id, x, y, z)] in the robot frame for AprilTagDetection messages."""
    result = []
    for detection in detections:
        p = detection.pose.pose.position
        result.append(robot_frame_tag(detection.id, p.x, p.y, p.z))
    return result
