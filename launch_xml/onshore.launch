<launch>
  <!-- The onshore bridge alone, against the ROS master that ROS_MASTER_URI names (the vehicle's,
       or anything publishing the COLA2 topics). `make onshore` runs this file.
       Every parameter comes from config/ and can be overridden below or with a
       <rosparam ns="..."> block: e.g. <rosparam ns="bridge">timeouts: {joystick: 1.0}</rosparam>. -->
  <arg name="mission" default="$(find g500_onshore)/config/mission_harbour.yaml" doc="mission YAML (coverage: or waypoints:)"/>
  <arg name="mode" default="" doc="control mode: paper | pathframe (empty: config/controller.yaml's)"/>
  <arg name="autostart" default="false" doc="start the mission at once (false: wait for ~start)"/>
  <arg name="state_file" default="auto" doc="persisted progress: auto = $ROS_HOME/g500_onshore/bridge_state.json; empty = none"/>
  <arg name="restore_state" default="true" doc="come back from a restart paused, on the saved waypoint"/>
  <arg name="bridge_file" default="$(find g500_onshore)/config/bridge.yaml"/>
  <arg name="use_sim_time" default="false" doc="true: set /use_sim_time (bag replay, simulators); false: leave the master's setting alone"/>
  <arg name="required" default="false"/>
  <arg name="output_mode" default="" doc="setpoints | body_force (empty: config/bridge.yaml's output.mode)"/>
  <arg name="thruster_check_required" default="true" doc="false: the operator overrides the pre-dive thruster check (autonomy allowed before it passed)"/>
  <arg name="enable_thrusters" default="false" doc="call the vehicle's controller/enable_thrusters when autonomy starts"/>
  <arg name="navigation_publishers" default="" doc="YAML list of the node names whose NavSts is fused, e.g. [/girona500/navigator] (empty: config/bridge.yaml's access.navigation_publishers)"/>

  <param if="$(arg use_sim_time)" name="/use_sim_time" value="true"/>
  <node pkg="g500_onshore" type="onshore_node" name="onshore" output="screen" required="$(arg required)">
    <rosparam command="load" file="$(find g500_onshore)/config/controller.yaml" ns="controller"/>
    <rosparam command="load" file="$(find g500_onshore)/config/topics.yaml" ns="topics"/>
    <rosparam command="load" file="$(arg mission)" ns="mission"/>
    <!-- bridge.yaml holds YAML nulls, which the parameter server cannot store: the node reads the
         file and merges ~bridge (overrides) over it -->
    <param name="bridge_file" value="$(arg bridge_file)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="state_file" value="$(arg state_file)"/>
    <param name="restore_state" value="$(arg restore_state)"/>
    <param name="output_mode" value="$(arg output_mode)"/>
    <param name="bridge/thruster_check/required" value="$(arg thruster_check_required)"/>
    <param name="bridge/cola2/enable_thrusters" value="$(arg enable_thrusters)"/>
    <rosparam if="$(eval navigation_publishers != '')" param="navigation_publishers" subst_value="true">$(arg navigation_publishers)</rosparam>
  </node>
</launch>
