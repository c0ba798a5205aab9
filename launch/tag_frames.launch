<launch>
  <!-- Publish a bag's AprilTag detections in the robot frame on /tags_robot. -->
  <arg name="bag" default="$(find lab4)/data/lab4.bag"/>
  <!-- Debian's ROS runs on /usr/bin/python3; scripts use #!/usr/bin/env python3. -->
  <env name="PATH" value="/usr/bin:$(env PATH)"/>
  <node pkg="lab4" type="tag_frames" name="tag_frames" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <!-- A relative bag path is taken from where roslaunch was typed. -->
    <param name="launch_dir" value="$(optenv PWD)"/>
  </node>
</launch>
