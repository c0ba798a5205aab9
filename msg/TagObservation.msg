# AprilTag detections of one camera frame, converted to the robot frame (base_footprint).
# header.stamp is the detections' own header stamp (not the bag receive time).
Header header
int32[] ids
geometry_msgs/Point[] positions
