"""The shipped cola2_msgs definitions, the rospy classes and the rosbags typestore agree."""
from __future__ import annotations

import io
from pathlib import Path

import genmsg
import genmsg.msg_loader
import pytest

from g500_onshore import interfaces

# SPEC section 3: field lists of cola2_msgs (type, name; in this order).
EXPECTED_FIELDS = {
    "DecimalLatLon": [("float64", "latitude"), ("float64", "longitude")],
    "NED": [("float64", "north"), ("float64", "east"), ("float64", "depth")],
    "RPY": [("float32", "roll"), ("float32", "pitch"), ("float32", "yaw")],
    "NavSts": [
        ("std_msgs/Header", "header"), ("cola2_msgs/DecimalLatLon", "global_position"),
        ("cola2_msgs/DecimalLatLon", "origin"), ("cola2_msgs/NED", "position"),
        ("float32", "altitude"), ("geometry_msgs/Point", "body_velocity"),
        ("cola2_msgs/RPY", "orientation"), ("cola2_msgs/RPY", "orientation_rate"),
        ("cola2_msgs/NED", "position_variance"), ("cola2_msgs/RPY", "orientation_variance"),
    ],
    "Setpoints": [("std_msgs/Header", "header"), ("float64[]", "setpoints")],
    "Bool6Axis": [("bool", n) for n in ("x", "y", "z", "roll", "pitch", "yaw")],
    "GoalDescriptor": [("string", "requester"), ("uint32", "priority")],
    "BodyForceReq": [
        ("std_msgs/Header", "header"), ("cola2_msgs/GoalDescriptor", "goal"),
        ("geometry_msgs/Wrench", "wrench"), ("cola2_msgs/Bool6Axis", "disable_axis"),
    ],
    "RecoveryAction": [("std_msgs/Header", "header"), ("uint16", "error_level"), ("string", "error_string")],
    "SafetySupervisorStatus": [
        ("std_msgs/Header", "header"), ("uint32", "status_code"),
        ("cola2_msgs/RecoveryAction", "recovery_action"),
    ],
    "MissionState": [("string", "name"), ("int32", "current_step"), ("time", "last_active")],
    "CaptainStatus": [
        ("std_msgs/Header", "header"), ("uint8", "state"), ("string", "message"),
        ("cola2_msgs/MissionState[]", "loaded_missions"),
    ],
}
#: md5sums the SPEC gives (SPEC section 3), for the wire with a real vehicle.
EXPECTED_MD5 = {"CaptainStatus": "815ee2fcdca21935c6a469f91057679d"}
EXPECTED_CONSTANTS = {
    "GoalDescriptor": {"PRIORITY_TELEOPERATION_LOW": 0, "PRIORITY_SAFETY_LOW": 5, "PRIORITY_NORMAL": 10,
                       "PRIORITY_SAFETY": 30, "PRIORITY_TELEOPERATION": 40, "PRIORITY_SAFETY_HIGH": 50,
                       "PRIORITY_TELEOPERATION_HIGH": 60},
    "RecoveryAction": {"NONE": 0, "INFORMATIVE": 1, "ABORT": 2, "ABORT_AND_SURFACE": 3,
                       "EMERGENCY_SURFACE": 4, "DROP_WEIGHT": 5},
    "CaptainStatus": {"IDLE": 0, "GOTO": 1, "MISSION": 2, "KEEPPOSITION": 3, "SAFETYKEEPPOSITION": 4,
                      "EXTERNALMISSION": 5, "SECTION": 6},
}


@pytest.mark.parametrize("name", sorted(EXPECTED_MD5))
def test_md5_as_the_spec_gives(name: str) -> None:
    assert interfaces.rospy_class(name)._md5sum == EXPECTED_MD5[name]


def test_every_spec_type_is_shipped() -> None:
    assert set(interfaces.MESSAGE_NAMES) == set(EXPECTED_FIELDS)


@pytest.mark.parametrize("name", sorted(EXPECTED_FIELDS))
def test_rospy_class_fields_types_order(name: str) -> None:
    cls = interfaces.rospy_class(name)
    assert cls._type == f"cola2_msgs/{name}"
    got = list(zip(cls._slot_types, cls.__slots__))
    # genpy writes the std Header as std_msgs/Header
    assert got == EXPECTED_FIELDS[name]
    for const, value in EXPECTED_CONSTANTS.get(name, {}).items():
        assert getattr(cls, const) == value


@pytest.mark.parametrize("name", sorted(EXPECTED_FIELDS))
def test_md5_rospy_equals_rosbags_equals_genmsg(name: str) -> None:
    """Three independent md5 computations: genpy class, rosbags typestore, Debian's genmsg."""
    cls = interfaces.rospy_class(name)
    _, bags_md5 = interfaces.msg_definition(name)
    ctx = genmsg.MsgContext.create_default()
    search = {
        "cola2_msgs": [str(interfaces.MSG_DIR)],
        "std_msgs": ["/usr/share/std_msgs/msg"],
        "geometry_msgs": ["/usr/share/geometry_msgs/msg"],
    }
    spec = genmsg.msg_loader.load_msg_by_type(ctx, f"cola2_msgs/{name}", search)
    genmsg.msg_loader.load_depends(ctx, spec, search)
    assert cls._md5sum == bags_md5 == genmsg.compute_md5(ctx, spec)


def test_rosbags_field_order_matches_spec() -> None:
    store = interfaces.typestore()
    for name, fields in EXPECTED_FIELDS.items():
        msgdef = store.get_msgdef(interfaces.bag_typename(name))
        assert [f[0] for f in msgdef.fields] == [n for _, n in fields]


def _navsts():
    import genpy

    NavSts = interfaces.rospy_class("NavSts")
    m = NavSts()
    m.header.seq = 7
    m.header.stamp = genpy.Time(1234, 500_000_000)
    m.header.frame_id = "girona500/base_link"
    m.global_position.latitude, m.global_position.longitude = 41.7775, 3.0345
    m.origin.latitude, m.origin.longitude = 41.7770, 3.0340
    m.position.north, m.position.east, m.position.depth = 12.5, -3.25, 4.0
    m.altitude = 15.5
    m.body_velocity.x, m.body_velocity.y, m.body_velocity.z = 0.5, -0.1, 0.02
    m.orientation.roll, m.orientation.pitch, m.orientation.yaw = 0.0, 0.0, -2.5
    m.orientation_rate.yaw = 0.125
    m.position_variance.north = 0.01
    m.orientation_variance.yaw = 2.0 ** -13  # float32-exact
    return m


def _setpoints():
    import genpy

    Setpoints = interfaces.rospy_class("Setpoints")
    s = Setpoints()
    s.header.stamp = genpy.Time(1235, 0)
    s.header.frame_id = "open_loop"
    s.setpoints = [-0.5, -0.25, 0.0, 0.125, 1.0]
    return s


def test_rospy_serialisation_round_trip_and_rosbags_decodes_it() -> None:
    store = interfaces.typestore()
    for msg, name in ((_navsts(), "NavSts"), (_setpoints(), "Setpoints")):
        buf = io.BytesIO()
        msg.serialize(buf)
        raw = buf.getvalue()
        back = type(msg)().deserialize(raw)
        assert back == msg
        decoded = store.deserialize_ros1(raw, interfaces.bag_typename(name))
        assert store.serialize_ros1(decoded, interfaces.bag_typename(name)) == raw
    n = store.deserialize_ros1(_ser(_navsts()), "cola2_msgs/msg/NavSts")
    assert n.position.north == 12.5 and n.header.frame_id == "girona500/base_link"
    assert n.orientation.yaw == pytest.approx(-2.5)


def _ser(msg) -> bytes:
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


def test_rosbags_written_bag_reads_in_debian_rosbag(tmp_path: Path) -> None:
    import rosbag
    from rosbags.rosbag1 import Writer

    store = interfaces.typestore()
    path = tmp_path / "rb.bag"
    raws = {}
    with Writer(path) as w:
        for msg, name, topic in ((_navsts(), "NavSts", "/girona500/navigator/navigation"),
                                 (_setpoints(), "Setpoints", "/girona500/controller/thruster_setpoints")):
            typ = interfaces.bag_typename(name)
            conn = w.add_connection(topic, typ, typestore=store)
            raw = _ser(msg)
            raws[topic] = (msg, raw)
            w.write(conn, 1_000_000_000, raw)
    with rosbag.Bag(str(path)) as b:
        got = list(b.read_messages())
    assert len(got) == 2
    for topic, m, _t in got:
        want, raw = raws[topic]
        assert m._md5sum == want._md5sum
        assert _ser(m) == raw


def test_debian_rosbag_written_bag_reads_in_rosbags(tmp_path: Path) -> None:
    import genpy
    import rosbag
    from rosbags.rosbag1 import Reader

    path = tmp_path / "deb.bag"
    with rosbag.Bag(str(path), "w") as b:
        b.write("/nav", _navsts(), genpy.Time(10))
        b.write("/sp", _setpoints(), genpy.Time(11))
    store = interfaces.typestore()
    with Reader(path) as r:
        msgs = {c.topic: store.deserialize_ros1(raw, c.msgtype) for c, _t, raw in r.messages()}
        types = {c.topic: (c.msgtype, c.digest) for c in r.connections}
    assert types["/nav"] == ("cola2_msgs/msg/NavSts", interfaces.msg_definition("NavSts")[1])
    assert msgs["/nav"].position.east == -3.25
    assert list(msgs["/sp"].setpoints) == [-0.5, -0.25, 0.0, 0.125, 1.0]
    assert msgs["/sp"].header.frame_id == "open_loop"
