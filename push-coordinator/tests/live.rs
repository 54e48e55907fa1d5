//! The live view on loopback: a WebSocket client speaking Foxglove's protocol sees every
//! recorded topic advertised with its ROS 2 schema, subscribes to the robot's pose and
//! receives it as it happens, in CDR.
#![cfg(feature = "foxglove")]

use push_coordinator::{LiveView, Scenario, BAG_TOPICS};
use std::collections::BTreeMap;
use std::net::TcpStream;
use std::time::Duration;
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

type Client = WebSocket<MaybeTlsStream<TcpStream>>;

fn connect(port: u16) -> Client {
    let mut request = format!("ws://127.0.0.1:{port}")
        .into_client_request()
        .unwrap();
    let protocol = "foxglove.sdk.v1".parse().unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", protocol);
    let (client, _) = tungstenite::connect(request).unwrap();
    if let MaybeTlsStream::Plain(s) = client.get_ref() {
        s.set_read_timeout(Some(Duration::from_millis(50))).unwrap();
    }
    client
}

/// The next message within the read timeout, if any.
fn next(client: &mut Client) -> Option<Message> {
    match client.read() {
        Ok(m) => Some(m),
        Err(tungstenite::Error::Io(e))
            if matches!(
                e.kind(),
                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
            ) =>
        {
            None
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn a_client_on_loopback_sees_every_topic_and_receives_the_robots_pose() {
    let mut live = LiveView::serve(0).unwrap();
    let mut client = connect(live.port());
    // The channels, advertised with their schemas.
    let mut channels: BTreeMap<String, (u64, serde_json::Value)> = BTreeMap::new();
    for _ in 0..100 {
        if channels.len() == BAG_TOPICS.len() {
            break;
        }
        let m = next(&mut client);
        if let Some(Message::Text(text)) = m {
            let msg: serde_json::Value = serde_json::from_str(text.as_str()).unwrap();
            if msg["op"] == "advertise" {
                for c in msg["channels"].as_array().unwrap() {
                    let topic = c["topic"].as_str().unwrap().to_string();
                    channels.insert(topic, (c["id"].as_u64().unwrap(), c.clone()));
                }
            }
        }
    }
    for (topic, ty) in BAG_TOPICS {
        let (_, c) = channels
            .get(topic)
            .unwrap_or_else(|| panic!("{topic} not advertised"));
        assert_eq!(c["encoding"], "cdr");
        assert_eq!(c["schemaName"], ty);
        assert_eq!(c["schemaEncoding"], "ros2msg");
    }
    let robot = channels["/robot/pose"].0;
    let subscribe =
        serde_json::json!({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": robot}]});
    client
        .send(Message::Text(subscribe.to_string().into()))
        .unwrap();

    // Run the corridor until a pose arrives (the subscription takes effect within a few
    // steps); each step's robot pose by its log time.
    let (mut world, mut coordinator) = Scenario::default().build().unwrap();
    let mut sent = BTreeMap::new();
    let mut received = None;
    for k in 0..100u64 {
        let now = Duration::from_millis(100 * k);
        let report = coordinator.step(now).unwrap();
        live.record(now, &coordinator, &report).unwrap();
        sent.insert(now.as_nanos() as u64, coordinator.poses().0);
        world.advance(0.1).unwrap();
        while let Some(m) = next(&mut client) {
            if let Message::Binary(data) = m {
                received = Some(data.to_vec());
            }
        }
        if received.is_some() {
            break;
        }
    }
    // Message data: opcode 1, the subscription, the log time, then the CDR PoseStamped.
    let data = received.expect("no pose received in 10 s of task time");
    assert_eq!(data[0], 0x01);
    assert_eq!(u32::from_le_bytes(data[1..5].try_into().unwrap()), 7);
    let log_time = u64::from_le_bytes(data[5..13].try_into().unwrap());
    let pose = &data[13..];
    assert_eq!(&pose[..4], &[0, 1, 0, 0]);
    assert_eq!(&pose[12..20], b"\x04\0\0\0map\0");
    let x = f64::from_le_bytes(pose[20..28].try_into().unwrap());
    assert_eq!(
        x, sent[&log_time].x,
        "the pose of the step logged at {log_time} ns"
    );
}
