<launch>
  <!-- The FAIRIS maze simulator, optionally with a Task 1 or Task 2 controller and rviz.
       Parameters: config/maze.yaml; docs/maze-simulator.md. -->
  <arg name="world" default="" doc="package world (task1, task2) or FAIRIS .xml path; empty: task2 for task:=2, else task1"/>
  <arg name="start" default="random" doc="random | cell:N | index:N (0-based into the world's start list)"/>
  <arg name="task" default="none" doc="none | 1 | 2"/>
  <arg name="seed" default="0" doc="seeds the random start and all sensor noise"/>
  <arg name="rate" default="1" doc="simulated seconds per wall second; 0 = as fast as possible"/>
  <arg name="rviz" default="auto" doc="auto (only when DISPLAY is set) | true | false"/>
  <arg name="robot" default="rosbot" doc="rosbot | hambot: the FAIRIS-Lite robot generation (the task controllers drive either)"/>
  <arg name="noise" default="" doc="sensor noise: default | noisy | {lidar_sigma: S, ...}; empty: config/maze.yaml's"/>
  <arg name="wait_for_controller" default="$(eval str(arg('task')) != 'none')"
       doc="true: the clock starts with the first step call (lockstep); default: true with a task"/>
  <arg name="world_used" value="$(eval arg('world') or ('task2' if str(arg('task')) == '2' else 'task1'))"/>
  <!-- arg() turns "true"/"false" into booleans, hence str().lower(). -->
  <arg name="show_rviz" value="$(eval str(arg('rviz')).lower() == 'true' or (str(arg('rviz')).lower() == 'auto' and optenv('DISPLAY', '') != ''))"/>

  <!-- Debian's ROS runs on /usr/bin/python3; scripts use #!/usr/bin/env python3. -->
  <env name="PATH" value="/usr/bin:$(env PATH)"/>
  <param name="/use_sim_time" value="true"/>
  <rosparam command="load" file="$(find lab4)/config/maze.yaml"/>

  <!-- On bad input (unknown world, bad start, ...) the simulator's "error: ..." line ends the launch. -->
  <node pkg="lab4" type="maze_simulator" name="maze_sim" output="screen" required="true"
        launch-prefix="$(find lab4)/scripts/repeat_last_line --on-failure-only">
    <param name="world" value="$(arg world_used)"/>
    <!-- Nodes run in ROS_HOME: relative world and output paths are taken from here (lab4.nodes.params.user_path). -->
    <param name="launch_dir" value="$(optenv PWD)"/>
    <param name="start" type="str" value="$(arg start)"/>
    <param name="task" type="str" value="$(arg task)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="rviz" type="str" value="$(arg rviz)"/>
    <param name="robot" type="str" value="$(arg robot)"/>
    <!-- As text, read as YAML by the node: a mapping set over config/maze.yaml's profile name
         would draw roslaunch's "conflicts with parent parameter" warning. -->
    <param if="$(eval arg('noise') != '')" name="noise" type="str" value="$(arg noise)"/>
    <!-- With a controller the clock starts with its first step call (lockstep). -->
    <param name="wait_for_controller" value="$(arg wait_for_controller)"/>
  </node>

  <!-- The launch ends with the controller. roslaunch prints its own shutdown lines last, so the
       controller runs under repeat_last_line, which prints the controller's closing line
       ("task ... finished") again once roslaunch has exited. -->
  <node if="$(eval str(arg('task')) == '1')" pkg="lab4" type="task1_controller" name="task1_controller"
        output="screen" required="true" launch-prefix="$(find lab4)/scripts/repeat_last_line">
    <param name="world" value="$(arg world_used)"/>
    <param name="launch_dir" value="$(optenv PWD)"/>
  </node>
  <node if="$(eval str(arg('task')) == '2')" pkg="lab4" type="task2_controller" name="task2_controller"
        output="screen" required="true" launch-prefix="$(find lab4)/scripts/repeat_last_line">
    <param name="world" value="$(arg world_used)"/>
    <param name="launch_dir" value="$(optenv PWD)"/>
  </node>

  <node if="$(arg show_rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find lab4)/config/maze.rviz"/>
</launch>
