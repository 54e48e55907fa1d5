#!/usr/bin/env python3
"""Checks a recorded run's ROS 2 bag with two independent readers from PyPI.

  python3 examples/bag/check_bag.py BAG_DIR RUN_LOG

- rosbags (Ternaris) opens BAG_DIR as a rosbag2 bag and deserializes every message with
  its own ROS 2 Humble type store (not the definitions in the bag);
- mcap-ros2-support decodes every message of the MCAP file with the definitions the bag
  carries;
- both agree with the metadata's counts, and with the run log (JSON lines, one record per
  tree tick, written by the same run): one /tree/status per tick, the robot's and the
  object's poses at each tick, one /plan per plan version.

Exits 0 when everything holds, 1 with the first discrepancy.
"""

import json
import math
import sys
from collections import Counter
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

EXPECTED = {
    "/robot/pose": "geometry_msgs/msg/PoseStamped",
    "/object/pose": "geometry_msgs/msg/PoseStamped",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/plan": "nav_msgs/msg/Path",
    "/mpc/prediction": "nav_msgs/msg/Path",
    "/obstacles": "visualization_msgs/msg/MarkerArray",
    "/footprints": "visualization_msgs/msg/MarkerArray",
    "/tree/status": "std_msgs/msg/String",
    "/tree/active_leaf": "std_msgs/msg/String",
}


def fail(why):
    print(f"bag check failed: {why}")
    sys.exit(1)


def yaw(q):
    return 2.0 * math.atan2(q.z, q.w)


def main():
    bag_dir, run_log = Path(sys.argv[1]), Path(sys.argv[2])
    records = [json.loads(line) for line in run_log.read_text().splitlines() if line.strip()]
    store = get_typestore(Stores.ROS2_HUMBLE)

    # rosbags: the folder as a rosbag2 bag, every message through its own type store.
    by_rosbags = Counter()
    poses = {"/robot/pose": {}, "/object/pose": {}}
    statuses = []
    with Reader(bag_dir) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        if topics != EXPECTED:
            fail(f"topics {topics}")
        for connection, stamp, raw in reader.messages():
            msg = store.deserialize_cdr(raw, connection.msgtype)
            by_rosbags[connection.topic] += 1
            if connection.topic in poses:
                if msg.header.frame_id != "map":
                    fail(f"{connection.topic} in frame {msg.header.frame_id!r}")
                p = msg.pose
                poses[connection.topic][stamp] = (p.position.x, p.position.y, yaw(p.orientation))
            elif connection.topic == "/tree/status":
                statuses.append((stamp, msg.data))
            elif connection.topic == "/tf":
                frames = [(t.header.frame_id, t.child_frame_id) for t in msg.transforms]
                if frames != [("map", "base_link"), ("map", "object")]:
                    fail(f"/tf frames {frames}")
            elif connection.topic == "/footprints":
                if [m.header.frame_id for m in msg.markers] != ["base_link", "object"]:
                    fail("/footprints frames")
        metadata = {c.topic: c.msgcount for c in reader.connections}
    if dict(by_rosbags) != {t: n for t, n in metadata.items() if n}:
        fail(f"rosbags read {dict(by_rosbags)}, the metadata says {metadata}")

    # mcap-ros2-support: the MCAP file, decoded with the bag's own definitions.
    by_mcap = Counter()
    [mcap_file] = list(bag_dir.glob("*.mcap"))
    with mcap_file.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            by_mcap[channel.topic] += 1
            if channel.topic == "/cmd_vel" and not math.isfinite(decoded.linear.x):
                fail("a /cmd_vel is not finite")
    if by_mcap != by_rosbags:
        fail(f"mcap-ros2-support decoded {dict(by_mcap)}, rosbags {dict(by_rosbags)}")

    # The run log: one status per tick, the same poses at each tick, one plan per version.
    if len(statuses) != len(records):
        fail(f"{len(statuses)} /tree/status, {len(records)} ticks in the run log")
    for record, (stamp, status) in zip(records, statuses):
        if abs(stamp * 1e-9 - record["t"]) > 1e-6 or status != record["status"]:
            fail(f"tick at {record['t']} s: {status} at {stamp * 1e-9} s")
        for topic, key in (("/robot/pose", "robot"), ("/object/pose", "object")):
            x, y, theta = poses[topic][stamp]
            want = record[key]
            off = max(abs(x - want["x"]), abs(y - want["y"]),
                      abs(math.remainder(theta - want["theta"], math.tau)))
            if off > 1e-9:
                fail(f"{topic} at {record['t']} s is {off} off the run log")
    versions = {r["plan_version"] for r in records if r["plan_version"] > 0}
    if by_rosbags["/plan"] != len(versions):
        fail(f"{by_rosbags['/plan']} /plan messages, {len(versions)} plan versions")
    if by_rosbags["/footprints"] != 1 or by_rosbags["/obstacles"] < 1:
        fail("footprints once, obstacles at least once")
    print(f"bag ok: {sum(by_rosbags.values())} messages on {len(by_rosbags)} topics, "
          f"read by rosbags and mcap-ros2-support, {len(records)} ticks as the run log has them")


if __name__ == "__main__":
    main()
