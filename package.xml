<?xml version="1.0"?>
<package format="3">
  <name>g500_onshore</name>
  <version>0.1.0</version>
  <description>
    Onshore guidance, navigation and control for the Girona500 AUV (COLA2): EKF navigation
    smoothing, coverage path, LOS guidance and PID control with joystick override, a simulated
    Girona500 (the identified 4-DOF model of Villa et al. 2021), trial-bag analysis and
    hydrodynamic parameter estimation.
  </description>
  <maintainer email="g500-onshore@example.org">g500_onshore developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>genpy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-numpy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-scipy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-yaml</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-matplotlib</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rostopic</test_depend>
</package>
