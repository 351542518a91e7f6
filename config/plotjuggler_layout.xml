<?xml version='1.0' encoding='UTF-8'?>
<!-- PlotJuggler 3 layout for g500_onshore bags (the simulator's, the bridge's, `make demo`'s and a
     `rosbag record` of the same topics on a vehicle; topic names of config/topics.yaml).
     Open: plotjuggler -l config/plotjuggler_layout.xml, then load the bag (File > Load data).
     Tabs: track (north vs east, navigation and the simulator's truth), errors (Eq. 16 cross-track
     error, desired vs actual yaw), depth and speed, thruster setpoints (COLA2 order: surge port,
     surge starboard, heave bow, heave stern, sway). Curves of a topic a bag lacks stay empty.
     Array elements are named topic/field[i], PlotJuggler 3's convention.
     test/unit/test_plotjuggler_layout.py checks that it parses and names only what the bags carry. -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="track" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="1.000000" count="1">
     <DockArea name="...">
      <plot style="Lines" mode="XYPlot" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/navigator/navigation/position/[east;north]" color="#1f77b4" curve_x="/girona500/navigator/navigation/position/east" curve_y="/girona500/navigator/navigation/position/north"/>
       <curve name="/girona500/sim/ground_truth/position/[east;north]" color="#d62728" curve_x="/girona500/sim/ground_truth/position/east" curve_y="/girona500/sim/ground_truth/position/north"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="errors" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.500000;0.500000" count="2">
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/onshore/cross_track_error/data" color="#1f77b4"/>
      </plot>
     </DockArea>
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/onshore/desired_yaw/data" color="#1f77b4"/>
       <curve name="/girona500/navigator/navigation/orientation/yaw" color="#d62728"/>
       <curve name="/girona500/sim/ground_truth/orientation/yaw" color="#2ca02c"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="depth and speed" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.500000;0.500000" count="2">
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/navigator/navigation/position/depth" color="#1f77b4"/>
       <curve name="/girona500/sim/ground_truth/position/depth" color="#d62728"/>
       <curve name="/girona500/navigator/navigation/altitude" color="#2ca02c"/>
      </plot>
     </DockArea>
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/navigator/navigation/body_velocity/x" color="#1f77b4"/>
       <curve name="/girona500/navigator/navigation/body_velocity/y" color="#d62728"/>
       <curve name="/girona500/navigator/navigation/orientation_rate/yaw" color="#2ca02c"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="setpoints" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.333333;0.333333;0.333333" count="3">
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/controller/thruster_setpoints/setpoints[0]" color="#1f77b4"/>
       <curve name="/girona500/controller/thruster_setpoints/setpoints[1]" color="#d62728"/>
      </plot>
     </DockArea>
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/controller/thruster_setpoints/setpoints[2]" color="#1f77b4"/>
       <curve name="/girona500/controller/thruster_setpoints/setpoints[3]" color="#d62728"/>
      </plot>
     </DockArea>
     <DockArea name="...">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range left="0.000000" right="1.000000" top="1.000000" bottom="0.000000"/>
       <limitY/>
       <curve name="/girona500/controller/thruster_setpoints/setpoints[4]" color="#1f77b4"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
 <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="DataLoad ROS bags">
   <use_header_stamp value="false"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="100"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/girona500/navigator/navigation;/girona500/controller/thruster_setpoints;/girona500/sim/ground_truth;/girona500/onshore/cross_track_error;/girona500/onshore/desired_yaw"/>
  </plugin>
 </Plugins>
 <customMathEquations/>
 <snippets/>
</root>
