from io import BytesIO

from lab4.localization.apriltag_msg import DEFINITION, MD5SUM, TYPE, detection_array_class


def test_class_has_lab4_bag_type_and_md5():
    array_class, detection_class = detection_array_class()
    assert array_class._type == TYPE and array_class._md5sum == MD5SUM
    assert detection_class._type == 'apriltags_ros/AprilTagDetection'
    assert array_class._full_text == DEFINITION


def test_definition_is_lab4_bags(lab4_bag):
    import rosbag
    with rosbag.Bag(lab4_bag) as bag:
        (connection,) = [c for c in bag._get_connections() if c.topic == '/tag_detections']
    assert (connection.datatype, connection.md5sum, connection.msg_def) == (TYPE, MD5SUM, DEFINITION)


def test_serialises_round_trip():
    array_class, detection_class = detection_array_class()
    detection = detection_class(id=30, size=0.163513)
    detection.pose.header.frame_id = 'camera_rgb_optical_frame'
    detection.pose.pose.position.z = 2.6
    buffer = BytesIO()
    array_class(detections=[detection]).serialize(buffer)
    back = array_class().deserialize(buffer.getvalue())
    assert back.detections[0].id == 30 and back.detections[0].pose.pose.position.z == 2.6
    assert back.detections[0].pose.header.frame_id == 'camera_rgb_optical_frame'
