"""Trial bags: writing (:class:`BagWriter`) and fast bulk reading (:func:`read_trial`).

Formats: ROS 1 bags (read through their index by hand, or recovered by a scan when the index
is missing), rosbag2 folders with sqlite3 or MCAP storage and single MCAP files (through
``rosbags``' readers, types from the bag's own definitions; MCAP files of ROS 1 messages,
which rosbags refuses, through the ``mcap`` library); :class:`BagWriter` writes ROS 1,
or MCAP when the path ends in ``.mcap``; :func:`convert_bag` converts a ROS 1 bag to MCAP or
rosbag2 (e.g. the demo's bag for Foxglove or PlotJuggler).

Bag layout (SPEC section 3 and ``config/topics.yaml``; the simulator, the bridge's recording
and the tests follow it):

=====================  ==========================  ==========================================
topic key              type                        content
=====================  ==========================  ==========================================
navigation             cola2_msgs/NavSts           ``header.stamp`` = the navigation's own time;
                                                   bag (record) time = when the bridge got it
ground_truth           cola2_msgs/NavSts           the simulator's true state (sim bags only)
thruster_setpoints     cola2_msgs/Setpoints        5 values; ``header.frame_id`` = COLA2 key
mission_progress       std_msgs/String             one JSON object per control cycle
cross_track_error      std_msgs/Float64            e [m] (Eq. 16)
desired_yaw            std_msgs/Float64            psi_d [rad] (Eq. 13)
joy                    sensor_msgs/Joy             operator joystick
path                   nav_msgs/Path               the waypoints, once (x = N, y = E, z = D)
=====================  ==========================  ==========================================

Modules, one concern each: :mod:`.wire` (ROS 1 packing of the hot types), :mod:`.writer`,
:mod:`.series` (the array records read back), :mod:`.rawbag` (ROS 1 records),
:mod:`.index` (the index reader), :mod:`.recover` (the scan of bags without a usable index),
:mod:`.decode` (bulk decoders), :mod:`.read` (:func:`read_trial`), :mod:`.formats` (what a
path holds), :mod:`.viarosbags` (rosbag2 and MCAP through rosbags), :mod:`.mcap1` (ROS 1 MCAP),
:mod:`.convert`,
:mod:`.synthetic` (the benchmark's one-hour bag), :mod:`.topics` (topic names; moving to the
configuration package).

Times: bag times and stamps are float seconds (ROS time). Nothing here imports rospy.
"""
from __future__ import annotations

from .convert import convert_bag
from .decode import decode_navsts
from .errors import BagError
from .read import read_trial
from .series import JoySeries, NavSeries, ProgressSeries, ScalarSeries, SetpointSeries, TopicInfo, TrialData
from .wire import TELEOP_FRAMES, serialize_navsts
from .writer import BagWriter

__all__ = [
    "BagError",
    "BagWriter",
    "convert_bag",
    "NavSeries",
    "SetpointSeries",
    "ProgressSeries",
    "ScalarSeries",
    "JoySeries",
    "TrialData",
    "TopicInfo",
    "read_trial",
    "serialize_navsts",
    "decode_navsts",
    "TELEOP_FRAMES",
]
