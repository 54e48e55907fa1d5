//! A run recorded as a ROS 2 bag: the folder rosbag2 reads, every message in the MCAP file
//! on its topic, and the bytes of a pose where ROS 2's CDR puts them. (`.ci/run` also reads
//! the corridor's bag with rosbags and mcap-ros2-support: `examples/bag/check_bag.py`.)

use push_coordinator::{RosBag, Scenario, BAG_TOPICS};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("push-bag-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn a_recorded_corridor_run_is_a_rosbag2_folder_with_every_message_on_its_topic() {
    let dir = folder("corridor");
    let mut bag = RosBag::create(&dir).unwrap();
    let mut steps = 0u64;
    let mut first_robot = None;
    let episode = Scenario::default()
        .run_with_steps(
            |_, _, _| {},
            |_, _, _, _| {},
            |t, c, r| {
                steps += 1;
                first_robot.get_or_insert(c.poses().0);
                bag.record(t, c, r)
            },
        )
        .unwrap();
    assert!(episode.success, "{}", episode.reason);
    let counts: BTreeMap<_, _> = bag.finish().unwrap().into_iter().collect();
    assert_eq!(counts.len(), BAG_TOPICS.len());
    for topic in ["/robot/pose", "/object/pose", "/tf"] {
        assert_eq!(counts[topic], steps, "{topic}: one per step");
    }
    assert_eq!(counts["/tree/status"], episode.log.records.len() as u64);
    assert_eq!(counts["/footprints"], 1);
    assert!(counts["/plan"] >= 1 && counts["/mpc/prediction"] > 10 && counts["/cmd_vel"] > 100);

    // The MCAP file holds exactly these, on channels named as the metadata names them.
    let mcap = std::fs::read(dir.join(format!(
        "{}_0.mcap",
        dir.file_name().unwrap().to_string_lossy()
    )))
    .unwrap();
    let mut read: BTreeMap<String, u64> = BTreeMap::new();
    let mut first_pose = None;
    for message in mcap::MessageStream::new(&mcap).unwrap() {
        let message = message.unwrap();
        assert_eq!(message.channel.message_encoding, "cdr");
        let schema = message.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "ros2msg");
        *read.entry(message.channel.topic.clone()).or_default() += 1;
        if message.channel.topic == "/robot/pose" && first_pose.is_none() {
            first_pose = Some(message.data.to_vec());
        }
    }
    let read: BTreeMap<&str, u64> = read.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    let nonzero: BTreeMap<&str, u64> = counts
        .iter()
        .filter(|(_, n)| **n > 0)
        .map(|(k, v)| (*k, *v))
        .collect();
    assert_eq!(read, nonzero);

    // A PoseStamped in CDR: the encapsulation (little-endian), the stamp, the frame
    // "map" with its NUL, then position x at data offset 16, aligned to 8.
    let pose = first_pose.unwrap();
    assert_eq!(&pose[..4], &[0, 1, 0, 0]);
    assert_eq!(&pose[12..20], b"\x04\0\0\0map\0");
    let x = f64::from_le_bytes(pose[20..28].try_into().unwrap());
    assert_eq!(x, first_robot.unwrap().x);

    let metadata = std::fs::read_to_string(dir.join("metadata.yaml")).unwrap();
    assert!(metadata
        .starts_with("rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n"));
    assert!(metadata
        .contains("        name: /robot/pose\n        type: geometry_msgs/msg/PoseStamped\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bag_needs_a_folder_of_its_own() {
    let dir = folder("taken");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("other.txt"), "not a bag").unwrap();
    let err = RosBag::create(&dir).err().expect("refused");
    assert!(err.to_string().contains("exists and is not empty"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
