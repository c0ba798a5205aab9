"""Camera optical frame to robot frame for AprilTag detections (CSE 468/568 Lab 4 helper).

The optical frame has z forward, x right and y down; the robot frame (base_footprint) has x
forward, y left and z up. (The course's C++ twin has the typo robot_y = -camera_z.)
"""
import argparse
import sys


def camera2Robot(camera_x, camera_y, camera_z):
    """Return (robot_x, robot_y, robot_z) of a point given in the camera optical frame."""
    return camera_z, -camera_x, camera_y


def transform_tags_to_robot_frame(detections):
    """Return [(id, x, y, z)] in the robot frame for AprilTagDetection messages."""
    result = []
    for detection in detections:
        p = detection.pose.pose.position
        result.append((int(detection.id),) + tuple(float(v) for v in camera2Robot(p.x, p.y, p.z)))
    return result


def main(argv=None):
    """Print every tag detection of a bag in the robot frame, one line per detection."""
    from lab4.bag_reader import DEFAULT_TOPICS, BagError, TagEvent, read_bag

    parser = argparse.ArgumentParser(
        prog='transformation', description='Print the AprilTag detections of a bag in the robot frame.')
    parser.add_argument('bag', help='path to a lab4-style bag')
    parser.add_argument('--tag-topic', default=DEFAULT_TOPICS['tag_topic'])
    args = parser.parse_args(argv)
    try:
        # Detections only: a bag without odometry is fine here.
        stream = read_bag(args.bag, odom_topic=None, tag_topic=args.tag_topic)
    except BagError as err:
        print('error: %s' % err, file=sys.stderr)
        return 2
    print('stamp,id,x,y,z')
    for event in stream.events:
        if isinstance(event, TagEvent):
            for tag_id, x, y, z in event.tags:
                print('%.6f,%d,%.4f,%.4f,%.4f' % (event.stamp, tag_id, x, y, z))
    print(stream.summary(), file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
