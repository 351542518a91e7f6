<launch>
  <!-- The harbour demo: sim.launch plus a rosbag of every topic the analysis needs
       (g500 analyse BAG). The bridge ends the launch when the mission is done. -->
  <arg name="bag" doc="output bag path (e.g. runs/20260101-120000/demo.bag)"/>
  <arg name="scenario" default="paper"/>
  <arg name="mission" default="$(find g500_onshore)/config/mission_harbour.yaml"/>
  <arg name="mode" default=""/>
  <arg name="time_factor" default="20.0"/>
  <arg name="link" default="true"/>
  <arg name="seed" default="1"/>
  <arg name="max_mission_time" default="900"/>
  <arg name="clock_step" default="0.05" doc="/clock every 50 ms of simulated time (lockstep adds one at every hold)"/>

  <include file="$(find g500_onshore)/launch_xml/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="time_factor" value="$(arg time_factor)"/>
    <arg name="clock_step" value="$(arg clock_step)"/>
    <arg name="link" value="$(arg link)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="exit_when_done" value="true"/>
    <arg name="max_mission_time" value="$(arg max_mission_time)"/>
  </include>

  <!-- vehicle-side COLA2 topics (what a rosbag record on the vehicle holds), the simulator's
       truth, the bridge's outputs, and the shore side of the link -->
  <node pkg="rosbag" type="record" name="recorder" output="log"
        args="--output-name=$(arg bag)
              /girona500/navigator/navigation
              /girona500/controller/thruster_setpoints
              /girona500/joy
              /girona500/safety_supervisor/status
              /girona500/sim/ground_truth
              /girona500/onshore/mission_progress
              /girona500/onshore/cross_track_error
              /girona500/onshore/desired_yaw
              /girona500/onshore/path
              /girona500/onshore/mission
              /shore/girona500/navigator/navigation
              /shore/girona500/controller/thruster_setpoints
              /diagnostics"/>
</launch>
