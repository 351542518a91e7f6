<?xml version="1.0" ?>
<!-- The default mission (config/mission_harbour.yaml) as a COLA2 mission, as COLA2's own
     tools write one: no <ned_origin>, so the bridge reads it about the navigator's NavSts.origin
     (cola2_setpoints_emergency.test; written with g500_onshore.params.cola2_mission about the
     simulator's origin 41.7775, 3.0345). -->
<mission>
  <version>2.0</version>
  <mission_step>
    <maneuver type="goto">
      <final_latitude>41.7775201322</final_latitude>
      <final_longitude>3.0344462088</final_longitude>
      <final_depth>4.0</final_depth>
      <final_altitude>0.0</final_altitude>
      <heave_mode>0</heave_mode>
      <surge_velocity>0.5</surge_velocity>
      <tolerance_xy>1.0</tolerance_xy>
      <no_altitude_goes_up>true</no_altitude_goes_up>
    </maneuver>
  </mission_step>
  <mission_step>
    <maneuver type="section">
      <initial_latitude>41.7775201322</initial_latitude>
      <initial_longitude>3.0344462088</initial_longitude>
      <initial_depth>4.0</initial_depth>
      <final_latitude>41.7778802687</final_latitude>
      <final_longitude>3.0346867716</final_longitude>
      <final_depth>4.0</final_depth>
      <final_altitude>0.0</final_altitude>
      <heave_mode>0</heave_mode>
      <surge_velocity>0.5</surge_velocity>
      <tolerance_xy>1.0</tolerance_xy>
      <no_altitude_goes_up>true</no_altitude_goes_up>
    </maneuver>
  </mission_step>
  <mission_step>
    <maneuver type="section">
      <initial_latitude>41.7778802687</initial_latitude>
      <initial_longitude>3.0346867716</initial_longitude>
      <initial_depth>4.0</initial_depth>
      <final_latitude>41.7779205333</final_latitude>
      <final_longitude>3.0345791885</final_longitude>
      <final_depth>4.0</final_depth>
      <final_altitude>0.0</final_altitude>
      <heave_mode>0</heave_mode>
      <surge_velocity>0.5</surge_velocity>
      <tolerance_xy>1.0</tolerance_xy>
      <no_altitude_goes_up>true</no_altitude_goes_up>
    </maneuver>
  </mission_step>
  <mission_step>
    <maneuver type="section">
      <initial_latitude>41.7779205333</initial_latitude>
      <initial_longitude>3.0345791885</initial_longitude>
      <initial_depth>4.0</initial_depth>
      <final_latitude>41.7775603966</final_latitude>
      <final_longitude>3.0343386262</final_longitude>
      <final_depth>4.0</final_depth>
      <final_altitude>0.0</final_altitude>
      <heave_mode>0</heave_mode>
      <surge_velocity>0.5</surge_velocity>
      <tolerance_xy>1.0</tolerance_xy>
      <no_altitude_goes_up>true</no_altitude_goes_up>
    </maneuver>
  </mission_step>
</mission>
