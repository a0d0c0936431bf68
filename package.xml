<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- A colcon package of build type ament_cargo (colcon-ros-cargo + cargo-ament-build): the
     name is the Cargo package's, under which cargo-ament-build installs the executable
     (lib/vessel-sim/vessel-sim) and the ament index marker, so `ros2 run vessel-sim vessel-sim`
     finds it. The node speaks DDS itself and needs no ROS library to build or run; the
     exec_depends are what the launch file and the example controllers import. -->
<package format="3">
  <name>vessel-sim</name>
  <version>0.1.0</version>
  <description>Real-time 6-DOF marine craft simulator (Fossen's model) as a ROS 2 node: wind, waves, current, thrusters, fins and sensors; robot_description and rviz2 markers.</description>
  <maintainer email="vessel-sim@users.noreply.github.com">vessel-sim maintainers</maintainer>
  <license>MIT</license>

  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>

  <export>
    <build_type>ament_cargo</build_type>
  </export>
</package>
