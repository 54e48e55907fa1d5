//! The ROS 2 messages a recorded run holds: their definitions (`ros2msg`, each with the
//! types it uses, as MCAP's ros2 profile asks) and their CDR encodings from our types.
//! Poses are planar: z = 0, the heading a rotation about z.

use super::cdr::Cdr;
use push_mechanics::{Pose2, Unicycle, Vector2};
use std::time::Duration;

/// Every type used, with its fields (type names fully qualified, without `/msg/`).
const DEFINITIONS: &[(&str, &str)] = &[
    ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec"),
    ("builtin_interfaces/Duration", "int32 sec\nuint32 nanosec"),
    (
        "std_msgs/Header",
        "builtin_interfaces/Time stamp\nstring frame_id",
    ),
    ("std_msgs/String", "string data"),
    (
        "std_msgs/ColorRGBA",
        "float32 r\nfloat32 g\nfloat32 b\nfloat32 a",
    ),
    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z"),
    ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z"),
    (
        "geometry_msgs/Quaternion",
        "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    ),
    (
        "geometry_msgs/Pose",
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    ),
    (
        "geometry_msgs/PoseStamped",
        "std_msgs/Header header\ngeometry_msgs/Pose pose",
    ),
    (
        "geometry_msgs/Twist",
        "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    ),
    (
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    ),
    (
        "geometry_msgs/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform",
    ),
    (
        "tf2_msgs/TFMessage",
        "geometry_msgs/TransformStamped[] transforms",
    ),
    (
        "nav_msgs/Path",
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses",
    ),
    (
        "sensor_msgs/CompressedImage",
        "std_msgs/Header header\nstring format\nuint8[] data",
    ),
    ("visualization_msgs/UVCoordinate", "float32 u\nfloat32 v"),
    (
        "visualization_msgs/MeshFile",
        "string filename\nuint8[] data",
    ),
    (
        "visualization_msgs/Marker",
        "int32 LINE_STRIP=4\nint32 ADD=0\nint32 DELETEALL=3\n\
         std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n\
         geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n\
         builtin_interfaces/Duration lifetime\nbool frame_locked\n\
         geometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\n\
         string texture_resource\nsensor_msgs/CompressedImage texture\n\
         visualization_msgs/UVCoordinate[] uv_coordinates\nstring text\n\
         string mesh_resource\nvisualization_msgs/MeshFile mesh_file\n\
         bool mesh_use_embedded_materials",
    ),
    (
        "visualization_msgs/MarkerArray",
        "visualization_msgs/Marker[] markers",
    ),
];

fn fields(name: &str) -> &'static str {
    DEFINITIONS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, f)| f)
}

/// The `ros2msg` schema of `name` (`pkg/msg/Type`): its fields, then each type it uses
/// once, under `MSG: pkg/Type` after a line of 80 `=`.
pub(crate) fn definition(name: &str) -> String {
    let main = name.replace("/msg/", "/");
    let mut used: Vec<&str> = Vec::new();
    let mut todo = vec![fields(&main)];
    while let Some(f) = todo.pop() {
        for line in f.lines() {
            let ty = line.split_whitespace().next().unwrap_or("");
            let ty = ty.trim_end_matches("[]");
            if let Some((n, f)) = DEFINITIONS.iter().find(|(n, _)| *n == ty) {
                if !used.contains(n) {
                    used.push(n);
                    todo.push(f);
                }
            }
        }
    }
    let mut text = fields(&main).to_string();
    for n in used {
        text.push_str(&format!("\n{}\nMSG: {n}\n{}", "=".repeat(80), fields(n)));
    }
    text
}

fn time(c: &mut Cdr, t: Duration) {
    c.i32(i32::try_from(t.as_secs()).unwrap_or(i32::MAX));
    c.u32(t.subsec_nanos());
}

fn header(c: &mut Cdr, t: Duration, frame: &str) {
    time(c, t);
    c.string(frame);
}

fn point(c: &mut Cdr, x: f64, y: f64) {
    c.f64(x);
    c.f64(y);
    c.f64(0.0);
}

/// A heading as a rotation about z.
fn quaternion(c: &mut Cdr, theta: f64) {
    c.f64(0.0);
    c.f64(0.0);
    c.f64((0.5 * theta).sin());
    c.f64((0.5 * theta).cos());
}

fn pose(c: &mut Cdr, p: Pose2) {
    point(c, p.x, p.y);
    quaternion(c, p.theta);
}

fn pose_stamped_into(c: &mut Cdr, t: Duration, frame: &str, p: Pose2) {
    header(c, t, frame);
    pose(c, p);
}

/// `geometry_msgs/msg/PoseStamped`.
pub(crate) fn pose_stamped(t: Duration, frame: &str, p: Pose2) -> Vec<u8> {
    let mut c = Cdr::new();
    pose_stamped_into(&mut c, t, frame, p);
    c.into_bytes()
}

/// `geometry_msgs/msg/Twist`: v along x, ω about z.
pub(crate) fn twist(u: Unicycle) -> Vec<u8> {
    let mut c = Cdr::new();
    for v in [u.v, 0.0, 0.0, 0.0, 0.0, u.omega] {
        c.f64(v);
    }
    c.into_bytes()
}

/// `nav_msgs/msg/Path` through `poses`, each stamped `t` in `frame`.
pub(crate) fn path(t: Duration, frame: &str, poses: &[Pose2]) -> Vec<u8> {
    let mut c = Cdr::new();
    header(&mut c, t, frame);
    c.len(poses.len());
    for p in poses {
        pose_stamped_into(&mut c, t, frame, *p);
    }
    c.into_bytes()
}

/// `tf2_msgs/msg/TFMessage`: each `(parent, child, pose of child in parent)`.
pub(crate) fn transforms(t: Duration, frames: &[(&str, &str, Pose2)]) -> Vec<u8> {
    let mut c = Cdr::new();
    c.len(frames.len());
    for (parent, child, p) in frames {
        header(&mut c, t, parent);
        c.string(child);
        pose(&mut c, *p);
    }
    c.into_bytes()
}

/// `std_msgs/msg/String`.
pub(crate) fn string(s: &str) -> Vec<u8> {
    let mut c = Cdr::new();
    c.string(s);
    c.into_bytes()
}

/// A closed outline drawn as a line strip in `frame`.
pub(crate) struct Outline<'a> {
    pub ns: &'a str,
    pub id: i32,
    pub frame: &'a str,
    pub points: &'a [Vector2<f64>],
    pub color: [f32; 4],
}

/// A marker's fields after its header, ns, id, type and action.
fn marker_body(c: &mut Cdr, t: Duration, points: &[Vector2<f64>], color: [f32; 4]) {
    pose(c, Pose2::default());
    // A line strip's width is scale.x.
    for s in [0.005, 0.0, 0.0] {
        c.f64(s);
    }
    for v in color {
        c.f32(v);
    }
    time(c, Duration::ZERO); // lifetime: for ever
    c.bool(true); // frame_locked
    let closed = points.len() + usize::from(!points.is_empty());
    c.len(closed);
    for p in points.iter().chain(points.first()) {
        point(c, p.x, p.y);
    }
    c.len(0); // colors
    c.string(""); // texture_resource
    header(c, t, ""); // texture
    c.string("");
    c.len(0);
    c.len(0); // uv_coordinates
    c.string(""); // text
    c.string(""); // mesh_resource
    c.string(""); // mesh_file
    c.len(0);
    c.bool(false); // mesh_use_embedded_materials
}

/// `visualization_msgs/msg/MarkerArray`: with `clear`, a DELETEALL first (the outlines
/// replace every earlier one), then one line strip per outline.
pub(crate) fn marker_array(t: Duration, clear: bool, outlines: &[Outline]) -> Vec<u8> {
    const LINE_STRIP: i32 = 4;
    const ADD: i32 = 0;
    const DELETEALL: i32 = 3;
    let mut c = Cdr::new();
    c.len(outlines.len() + usize::from(clear));
    if clear {
        header(&mut c, t, "map");
        c.string("");
        c.i32(0);
        c.i32(LINE_STRIP);
        c.i32(DELETEALL);
        marker_body(&mut c, t, &[], [0.0; 4]);
    }
    for o in outlines {
        header(&mut c, t, o.frame);
        c.string(o.ns);
        c.i32(o.id);
        c.i32(LINE_STRIP);
        c.i32(ADD);
        marker_body(&mut c, t, o.points, o.color);
    }
    c.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_definition_holds_each_type_it_uses_once() {
        let d = definition("nav_msgs/msg/Path");
        assert!(d.starts_with("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n===="));
        for used in [
            "MSG: std_msgs/Header",
            "MSG: builtin_interfaces/Time",
            "MSG: geometry_msgs/PoseStamped",
            "MSG: geometry_msgs/Pose\n",
            "MSG: geometry_msgs/Point",
            "MSG: geometry_msgs/Quaternion",
        ] {
            assert_eq!(d.matches(used).count(), 1, "{used} in {d}");
        }
        assert!(!d.contains("Twist"));
    }
}
