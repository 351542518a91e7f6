<launch>
  <!-- Simulated Girona500 + WiFi link emulator + onshore bridge, in simulated time.
       roslaunch g500_onshore sim.launch scenario:=harsh time_factor:=10 -->
  <arg name="scenario" default="paper" doc="paper | harsh | a scenario YAML: current, navigation noise, link, control mode"/>
  <arg name="mission" default="$(find g500_onshore)/config/mission_harbour.yaml" doc="mission YAML, or a COLA2 mission (.xml; one stating no NED origin is read about the navigator's NavSts.origin)"/>
  <arg name="mode" default="" doc="control mode override (empty: the scenario's, else controller.yaml's)"/>
  <arg name="time_factor" default="10.0" doc="simulated seconds per wall second, at most (lockstep slows it where the graph cannot keep up)"/>
  <arg name="use_sim_time" default="true" doc="the sim vehicle publishes /clock; every node runs on it"/>
  <arg name="clock_step" default="0.01" doc="simulated seconds between two /clock messages (lockstep adds one at every hold; 0.05: five times fewer /clock messages for every node, whose clocks then step by 50 ms)"/>
  <arg name="lockstep" default="$(arg use_sim_time)" doc="the sim vehicle holds /clock until the bridge has answered each cycle (needs use_sim_time)"/>
  <arg name="link" default="true" doc="route navigation and setpoints through the link emulator"/>
  <arg name="initial_state" default="" doc="[N, E, D, psi] at t = 0 (empty: the scenario's start, else the mission's first waypoint facing the first leg)"/>
  <arg name="seed" default="1"/>
  <arg name="vehicle_side" default="cola2" doc="cola2: the vehicle's COLA2 software (selector, co-publishing controller, heartbeat, captain, safety; SPEC 12) | passive: obeys whatever arrives"/>
  <arg name="heartbeat_rule" default="true" doc="the vehicle's 60 s no-answer heartbeat rule (ABORT_AND_SURFACE); the bridge answers the heartbeat while healthy"/>
  <arg name="autostart" default="true"/>
  <arg name="exit_when_done" default="false" doc="the bridge ends the launch once the mission is done"/>
  <arg name="max_mission_time" default="0" doc="bridge ends the launch after this much time (0: never)"/>
  <arg name="state_file" default="" doc="bridge state file ('' = no persistence: every run starts afresh)"/>
  <arg name="restore_state" default="false" doc="a (re)started bridge restores the state file's unfinished mission, paused"/>
  <arg name="resume_after_restart" default="false" doc="a restarted bridge resumes by itself when its state is fresh and the vehicle near the path (opt-in)"/>
  <arg name="bridge_output" default="screen"/>
  <arg name="output_mode" default="setpoints" doc="setpoints | body_force (empty: config/bridge.yaml's, body_force). setpoints by default here (most rostests watch the setpoints topic); the lockstep works in both (body_force: the requests, and the progress of a cycle that sent nothing, answer the cycle)"/>
  <arg name="thruster_check_required" default="false" doc="the simulated vehicle starts without the pre-dive check"/>
  <arg name="bridge_prefix" default="" doc="launch-prefix of the bridge (tests: start it late)"/>
  <arg name="bridge_respawn" default="false" doc="roslaunch restarts the bridge when it dies (the crash test)"/>
  <arg name="navigation_publishers" default="$(eval '[/link_emulator]' if arg('link') else '[/girona500/navigator]')"
       doc="the nodes whose navigation the bridge fuses (issue 21): the simulated vehicle publishes as COLA2's navigator /girona500/navigator; through the link emulator the shore side hears it from /link_emulator"/>

  <!-- shore-side topic names when the link emulator sits in between -->
  <arg name="shore_nav" value="/shore/girona500/navigator/navigation"/>
  <arg name="shore_sp" value="/shore/girona500/controller/thruster_setpoints"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="g500_onshore" type="sim_vehicle_node" ns="girona500" name="navigator" output="log" required="true">
    <rosparam command="load" file="$(find g500_onshore)/config/topics.yaml" ns="topics"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="time_factor" value="$(arg time_factor)"/>
    <param name="publish_clock" value="$(arg use_sim_time)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="clock_step" value="$(arg clock_step)"/>
    <param name="initial_state" value="$(arg initial_state)"/>
    <param name="mission_file" value="$(arg mission)"/>
    <param name="vehicle_side" value="$(arg vehicle_side)"/>
    <param name="heartbeat_rule" value="$(arg heartbeat_rule)"/>
  </node>

  <node if="$(arg link)" pkg="g500_onshore" type="link_emulator_node" name="link_emulator" output="log">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node pkg="g500_onshore" type="onshore_node" name="onshore" output="$(arg bridge_output)"
        required="$(eval not arg('bridge_respawn'))" respawn="$(arg bridge_respawn)" respawn_delay="0.5"
        launch-prefix="$(arg bridge_prefix)">
    <rosparam command="load" file="$(find g500_onshore)/config/controller.yaml" ns="controller"/>
    <rosparam command="load" file="$(find g500_onshore)/config/topics.yaml" ns="topics"/>
    <rosparam unless="$(eval arg('mission').lower().endswith('.xml'))" command="load" file="$(arg mission)" ns="mission"/>
    <param if="$(eval arg('mission').lower().endswith('.xml'))" name="mission_file" value="$(arg mission)"/>
    <param name="bridge_file" value="$(find g500_onshore)/config/bridge.yaml"/>
    <param if="$(arg link)" name="topics/navigation" value="$(arg shore_nav)"/>
    <param if="$(arg link)" name="topics/thruster_setpoints" value="$(arg shore_sp)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="state_file" value="$(arg state_file)"/>
    <param name="restore_state" value="$(arg restore_state)"/>
    <param name="resume_after_restart" value="$(arg resume_after_restart)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <param name="max_mission_time" value="$(arg max_mission_time)"/>
    <param name="output_mode" value="$(arg output_mode)"/>
    <!-- the simulated vehicle: thrusters enabled on start (COLA2 starts them disabled) -->
    <param name="bridge/cola2/enable_thrusters" value="true"/>
    <param name="bridge/thruster_check/required" value="$(arg thruster_check_required)"/>
    <rosparam param="navigation_publishers" subst_value="true">$(arg navigation_publishers)</rosparam>
    <!-- the simulated vehicle co-publishes COLA2's controller output under its own name -->
    <rosparam param="output_expected_nodes">[/girona500/navigator]</rosparam>
  </node>
</launch>
