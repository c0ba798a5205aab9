<launch>
  <!-- Publish a bag's AprilTag detections in the robot frame on /tags_robot, paced by the bag's
       stamps; the launch ends with the bag. -->
  <arg name="bag" default="$(find lab4)/data/lab4.bag"/>
  <!-- Bag seconds per wall second: 1 = real time (as rosbag play), 0 = as fast as possible. -->
  <arg name="rate" default="1"/>
  <!-- Debian's ROS runs on /usr/bin/python3; scripts use #!/usr/bin/env python3. -->
  <env name="PATH" value="/usr/bin:$(env PATH)"/>
  <node pkg="lab4" type="tag_frames" name="tag_frames" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <!-- Untyped: the node checks it and says what is wrong in one line. -->
    <param name="rate" value="$(arg rate)"/>
    <!-- A relative bag path is taken from where roslaunch was typed. -->
    <param name="launch_dir" value="$(optenv PWD)"/>
  </node>
</launch>
