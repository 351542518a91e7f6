<launch>
  <!-- The operator's view on the quay: RViz (Debian's rviz) with config/onshore.rviz, against the
       running master ($ROS_MASTER_URI: the vehicle's at sea, the demo's in simulation).
       roslaunch g500_onshore rviz.launch     (or: make rviz) -->
  <arg name="config" default="$(find g500_onshore)/config/onshore.rviz"/>
  <!-- respawn: Debian's rviz under software OpenGL (e.g. Xvfb + llvmpipe) crashes now and then
       while it makes its GL context at start (about 1 start in 8 on the test machine) -->
  <node pkg="rviz" type="rviz" name="g500_onshore_rviz" args="-d $(arg config)" output="screen"
        respawn="true" respawn_delay="2"/>
</launch>
