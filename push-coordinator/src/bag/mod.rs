//! Runs recorded as ROS 2 bags: a rosbag2 folder (`metadata.yaml` and one MCAP file of
//! ROS 2 CDR messages, MCAP's `ros2` profile) that `ros2 bag`, rosbags, Foxglove and
//! PlotJuggler open.
//!
//! | topic | type | when |
//! |---|---|---|
//! | `/robot/pose`, `/object/pose` | `geometry_msgs/msg/PoseStamped` (`map`) | every step: the poses the coordinator acts on |
//! | `/cmd_vel` | `geometry_msgs/msg/Twist` (`base_link`) | every control update |
//! | `/tf` | `tf2_msgs/msg/TFMessage` | every step: `map` → `base_link`, `map` → `object` |
//! | `/plan` | `nav_msgs/msg/Path` (`map`) | each new plan: the object's reference through all its pushes |
//! | `/mpc/prediction` | `nav_msgs/msg/Path` (`map`) | each new MPC solution: the object's predicted states |
//! | `/obstacles` | `visualization_msgs/msg/MarkerArray` (`map`) | at the start and whenever the obstacles change |
//! | `/footprints` | `visualization_msgs/msg/MarkerArray` (`base_link`, `object`) | once: the robot's and the object's outlines |
//! | `/tree/status`, `/tree/active_leaf` | `std_msgs/msg/String` | every tree tick |
//!
//! Frames follow REP 103/105: `map` is the world frame, `base_link` the robot's (x
//! forward), `object` the object's. Stamps and log times are task time from 0 (a
//! simulation's clock, as `/clock` would give it). The message definitions are ROS 2
//! Humble's.

mod cdr;
#[cfg(feature = "foxglove")]
mod live;
mod messages;

#[cfg(feature = "foxglove")]
pub use live::LiveView;

use crate::{Coordinator, Error, StepReport};
use messages::Outline;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The topics a recorded run holds, with their types.
pub const TOPICS: [(&str, &str); 10] = [
    ("/robot/pose", "geometry_msgs/msg/PoseStamped"),
    ("/object/pose", "geometry_msgs/msg/PoseStamped"),
    ("/cmd_vel", "geometry_msgs/msg/Twist"),
    ("/tf", "tf2_msgs/msg/TFMessage"),
    ("/plan", "nav_msgs/msg/Path"),
    ("/mpc/prediction", "nav_msgs/msg/Path"),
    ("/obstacles", "visualization_msgs/msg/MarkerArray"),
    ("/footprints", "visualization_msgs/msg/MarkerArray"),
    ("/tree/status", "std_msgs/msg/String"),
    ("/tree/active_leaf", "std_msgs/msg/String"),
];
const ROBOT: usize = 0;
const OBJECT: usize = 1;
const CMD_VEL: usize = 2;
const TF: usize = 3;
const PLAN: usize = 4;
const PREDICTION: usize = 5;
const OBSTACLES: usize = 6;
const FOOTPRINTS: usize = 7;
const STATUS: usize = 8;
const ACTIVE_LEAF: usize = 9;

/// Where a recorded run's messages go (a bag's MCAP file, a live server): each topic's
/// messages, by index into [`TOPICS`], with their task time.
pub(crate) trait Sink {
    fn write(&mut self, topic: usize, t: Duration, data: &[u8]) -> Result<(), Error>;
}

/// What each step puts on each topic, whatever the sink: the changes it has seen.
#[derive(Default)]
pub(crate) struct Topics {
    started: bool,
    plan_version: u32,
    /// When the last recorded MPC solution was computed.
    solved: Option<Duration>,
    obstacles_version: Option<u64>,
}

/// A run being recorded as a rosbag2 folder; [`RosBag::finish`] (or dropping it) writes
/// the MCAP file's summary and `metadata.yaml`.
///
/// ```no_run
/// use push_coordinator::{RosBag, Scenario};
/// let scenario = Scenario::from_file("examples/scenarios/corridor.json")?;
/// let mut bag = RosBag::create("corridor_bag".as_ref())?;
/// scenario.run_with_steps(|_, _, _| {}, |_, _, _, _| {}, |t, c, r| bag.record(t, c, r))?;
/// let counts = bag.finish()?;
/// assert!(counts.iter().any(|(topic, n)| *topic == "/robot/pose" && *n > 0));
/// # Ok::<(), push_coordinator::Error>(())
/// ```
pub struct RosBag {
    topics: Topics,
    file: McapFile,
}

/// The bag's MCAP file and what it holds so far.
struct McapFile {
    dir: PathBuf,
    file: String,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: Vec<u16>,
    counts: Vec<u64>,
    first: Option<Duration>,
    last: Duration,
}

fn io(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Record(format!("{what}: {e}"))
}

impl RosBag {
    /// Starts a bag in the folder `dir`, which must not exist or be empty (as `ros2 bag
    /// record -o` asks); its MCAP file is `<folder name>_0.mcap`.
    pub fn create(dir: &Path) -> Result<Self, Error> {
        if dir.exists() {
            let mut entries = std::fs::read_dir(dir).map_err(|e| io("bag folder", e))?;
            if entries.next().is_some() {
                return Err(Error::Record(format!(
                    "{} exists and is not empty: a bag needs a folder of its own",
                    dir.display()
                )));
            }
        }
        std::fs::create_dir_all(dir).map_err(|e| io("bag folder", e))?;
        let name = dir
            .file_name()
            .map_or("bag".into(), |n| n.to_string_lossy().into_owned());
        let file = format!("{name}_0.mcap");
        let out = File::create(dir.join(&file)).map_err(|e| io("bag file", e))?;
        let mut writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library("push-coordinator")
            .compression(None)
            .create(BufWriter::new(out))
            .map_err(|e| io("bag file", e))?;
        let mut schemas: BTreeMap<&str, u16> = BTreeMap::new();
        let mut channels = Vec::with_capacity(TOPICS.len());
        let qos = BTreeMap::from([("offered_qos_profiles".to_string(), String::new())]);
        for (topic, ty) in TOPICS {
            let schema = match schemas.get(ty) {
                Some(id) => *id,
                None => {
                    let definition = messages::definition(ty);
                    let id = writer
                        .add_schema(ty, "ros2msg", definition.as_bytes())
                        .map_err(|e| io("bag schema", e))?;
                    schemas.insert(ty, id);
                    id
                }
            };
            let channel = writer
                .add_channel(schema, topic, "cdr", &qos)
                .map_err(|e| io("bag channel", e))?;
            channels.push(channel);
        }
        Ok(RosBag {
            topics: Topics::default(),
            file: McapFile {
                dir: dir.to_path_buf(),
                file,
                writer: Some(writer),
                channels,
                counts: vec![0; TOPICS.len()],
                first: None,
                last: Duration::ZERO,
            },
        })
    }

    /// Records what the coordinator's step at task time `t` did (see the module docs for
    /// what each topic gets when).
    pub fn record(
        &mut self,
        t: Duration,
        coordinator: &Coordinator,
        report: &StepReport,
    ) -> Result<(), Error> {
        self.topics.record(&mut self.file, t, coordinator, report)
    }

    /// Ends the bag: the MCAP file's summary and index, then `metadata.yaml`. Returns how
    /// many messages each topic holds.
    pub fn finish(mut self) -> Result<Vec<(&'static str, u64)>, Error> {
        self.file.close()?;
        let counts = self.file.counts.clone();
        Ok(TOPICS.iter().map(|(t, _)| *t).zip(counts).collect())
    }
}

impl Sink for McapFile {
    fn write(&mut self, topic: usize, t: Duration, data: &[u8]) -> Result<(), Error> {
        let Some(writer) = self.writer.as_mut() else {
            return Err(Error::Record("the bag is finished".into()));
        };
        let nanos = u64::try_from(t.as_nanos()).unwrap_or(u64::MAX);
        let header = mcap::records::MessageHeader {
            channel_id: self.channels[topic],
            sequence: u32::try_from(self.counts[topic]).unwrap_or(u32::MAX),
            log_time: nanos,
            publish_time: nanos,
        };
        writer
            .write_to_known_channel(&header, data)
            .map_err(|e| io("bag message", e))?;
        self.counts[topic] += 1;
        self.first.get_or_insert(t);
        self.last = self.last.max(t);
        Ok(())
    }
}

impl Topics {
    /// Puts on `sink` what the coordinator's step at task time `t` did.
    pub(crate) fn record(
        &mut self,
        sink: &mut impl Sink,
        t: Duration,
        coordinator: &Coordinator,
        report: &StepReport,
    ) -> Result<(), Error> {
        if !self.started {
            self.started = true;
            footprints(sink, t, coordinator)?;
        }
        if self.obstacles_version != Some(coordinator.obstacles_version()) {
            self.obstacles_version = Some(coordinator.obstacles_version());
            let obstacles = coordinator.obstacles();
            let outlines: Vec<Outline> = obstacles
                .iter()
                .zip(0..)
                .map(|(o, id)| Outline {
                    ns: "obstacles",
                    id,
                    frame: "map",
                    points: o.vertices(),
                    color: [0.5, 0.5, 0.5, 1.0],
                })
                .collect();
            sink.write(OBSTACLES, t, &messages::marker_array(t, true, &outlines))?;
        }
        let (robot, object) = coordinator.poses();
        sink.write(ROBOT, t, &messages::pose_stamped(t, "map", robot))?;
        sink.write(OBJECT, t, &messages::pose_stamped(t, "map", object))?;
        let frames = [("map", "base_link", robot), ("map", "object", object)];
        sink.write(TF, t, &messages::transforms(t, &frames))?;
        if let Some(u) = report.command {
            sink.write(CMD_VEL, t, &messages::twist(u))?;
            let solved = coordinator.mpc_solution_time();
            if let (Some(s), true) = (coordinator.mpc_solution(), solved != self.solved) {
                self.solved = solved;
                let path = messages::path(t, "map", &s.prediction);
                sink.write(PREDICTION, t, &path)?;
            }
        }
        if coordinator.plan_version() != self.plan_version {
            self.plan_version = coordinator.plan_version();
            if let Some(plan) = coordinator.plan() {
                let states: Vec<_> = plan
                    .actions
                    .iter()
                    .flat_map(|a| a.trajectory.samples().iter().map(|s| s.state))
                    .collect();
                sink.write(PLAN, t, &messages::path(t, "map", &states))?;
            }
        }
        if let Some(status) = report.status {
            sink.write(STATUS, t, &messages::string(status.as_str()))?;
            sink.write(ACTIVE_LEAF, t, &messages::string(report.active))?;
        }
        Ok(())
    }
}

/// The robot's footprint and the object's outline, each in its own frame.
fn footprints(sink: &mut impl Sink, t: Duration, coordinator: &Coordinator) -> Result<(), Error> {
    let Some(contact) = coordinator.contacts().iter().flatten().next() else {
        return Ok(());
    };
    let outlines = [
        Outline {
            ns: "robot",
            id: 0,
            frame: "base_link",
            points: contact.pusher().footprint(),
            color: [0.1, 0.4, 0.9, 1.0],
        },
        Outline {
            ns: "object",
            id: 0,
            frame: "object",
            points: contact.shape().vertices(),
            color: [0.9, 0.5, 0.1, 1.0],
        },
    ];
    sink.write(FOOTPRINTS, t, &messages::marker_array(t, false, &outlines))
}

impl McapFile {
    fn close(&mut self) -> Result<(), Error> {
        let Some(mut writer) = self.writer.take() else {
            return Ok(());
        };
        writer.finish().map_err(|e| io("bag file", e))?;
        let yaml = self.metadata();
        let mut f =
            File::create(self.dir.join("metadata.yaml")).map_err(|e| io("bag metadata", e))?;
        f.write_all(yaml.as_bytes())
            .map_err(|e| io("bag metadata", e))
    }

    /// rosbag2's `metadata.yaml`, version 8.
    fn metadata(&self) -> String {
        let start = self.first.unwrap_or_default().as_nanos();
        let duration = self.last.as_nanos().saturating_sub(start);
        let total: u64 = self.counts.iter().sum();
        let mut y = String::from(
            "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n",
        );
        y += &format!("  duration:\n    nanoseconds: {duration}\n");
        y += &format!("  starting_time:\n    nanoseconds_since_epoch: {start}\n");
        y += &format!("  message_count: {total}\n  topics_with_message_count:\n");
        for ((topic, ty), n) in TOPICS.iter().zip(&self.counts) {
            y += &format!(
                "    - topic_metadata:\n        name: {topic}\n        type: {ty}\n        \
                 serialization_format: cdr\n        offered_qos_profiles: \"\"\n        \
                 type_description_hash: \"\"\n      message_count: {n}\n"
            );
        }
        y += "  compression_format: \"\"\n  compression_mode: \"\"\n";
        y += &format!("  relative_file_paths:\n    - {}\n", self.file);
        y += &format!(
            "  files:\n    - path: {}\n      starting_time:\n        nanoseconds_since_epoch: {start}\n      \
             duration:\n        nanoseconds: {duration}\n      message_count: {total}\n",
            self.file
        );
        y += "  custom_data: {}\n  ros_distro: humble\n";
        y
    }
}

impl Drop for McapFile {
    /// A bag dropped unfinished is finished (errors can no longer be reported).
    fn drop(&mut self) {
        let _ = self.close();
    }
}
