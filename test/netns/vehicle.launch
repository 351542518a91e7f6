<launch>
  <!-- The vehicle host of the network-namespace test (test/test_netns.py): the simulated
       Girona500 alone, on the wall clock (no /clock: both hosts share the kernel's clock, as
       NTP-synchronised machines would), behind the COLA2 topics. The master runs in this
       namespace too (the vehicle runs the ROS master, SPEC section 6); the onshore bridge
       joins from the other namespace with ROS_MASTER_URI/ROS_IP (launch_xml/onshore.launch). -->
  <arg name="scenario" default="harsh" doc="current and navigation noise of the vehicle (its link entry is not used: the link is the veth pair)"/>
  <arg name="mission" default="$(find g500_onshore)/test/netns/short_mission.yaml"/>
  <arg name="seed" default="1"/>

  <param name="/use_sim_time" value="false"/>
  <node pkg="g500_onshore" type="sim_vehicle_node" name="sim_vehicle" output="log" required="true">
    <rosparam command="load" file="$(find g500_onshore)/config/topics.yaml" ns="topics"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_clock" value="false"/>
    <param name="mission_file" value="$(arg mission)"/>
  </node>
</launch>
