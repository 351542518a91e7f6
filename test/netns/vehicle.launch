<launch>
  <!-- The vehicle host of the network-namespace test (test/test_netns.py): the simulated
       Girona500 alone, behind the COLA2 topics, owning the graph's /clock in lockstep with the
       bridge (sim_vehicle_node: the clock waits for the bridge's setpoints to come back across
       the link, so a busy machine slows simulated time instead of starving the bridge). The
       master runs in this namespace too (the vehicle runs the ROS master, SPEC section 6); the
       onshore bridge joins from the other namespace with ROS_MASTER_URI/ROS_IP
       (launch_xml/onshore.launch use_sim_time:=true). -->
  <arg name="scenario" default="harsh" doc="current and navigation noise of the vehicle (its link entry is not used: the link is the veth pair)"/>
  <arg name="mission" default="$(find g500_onshore)/test/netns/short_mission.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="time_factor" default="2.0" doc="fastest simulated time runs (lockstep slows it down as needed)"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="g500_onshore" type="sim_vehicle_node" ns="girona500" name="navigator" output="log" required="true">
    <rosparam command="load" file="$(find g500_onshore)/config/topics.yaml" ns="topics"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_clock" value="true"/>
    <param name="lockstep" value="true"/>
    <param name="time_factor" value="$(arg time_factor)"/>
    <param name="mission_file" value="$(arg mission)"/>
  </node>
</launch>
