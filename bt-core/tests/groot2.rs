//! The Groot2 publisher against a ZMTP client written here from the ZeroMQ spec, and
//! against PyPI's `btview` (an independent Groot2-protocol client) when it is installed
//! (CI sets `BT_CORE_BTVIEW=require` and installs it).

use bt_core::groot2::{Groot2Options, Groot2Publisher};
use bt_core::{Node, Status, Tree};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

fn tree() -> Tree<u32> {
    Tree::new(Node::reactive_fallback(
        "Task",
        vec![
            Node::condition("Done?", |t: &u32| *t > 1_000_000),
            Node::reactive_sequence(
                "Work",
                vec![
                    Node::condition("Ready?", |_: &u32| true),
                    Node::action_fn("Push!", |t: &mut u32| {
                        *t += 1;
                        Status::Running
                    }),
                ],
            ),
        ],
    ))
    .unwrap()
}

/// Ticks `tree` every 10 ms, publishing, until the returned flag is set.
fn serve(mut tree: Tree<u32>) -> (u16, Arc<AtomicBool>, std::thread::JoinHandle<()>) {
    let publisher = Groot2Publisher::bind(&tree, ("127.0.0.1", 0)).unwrap();
    let port = publisher.port();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let handle = std::thread::spawn(move || {
        let mut ticks = 0;
        while !flag.load(Ordering::Relaxed) {
            tree.tick(&mut ticks);
            publisher.update(&tree);
            std::thread::sleep(Duration::from_millis(10));
        }
    });
    (port, stop, handle)
}

/// A ZeroMQ REQ socket, the least of it: greeting, NULL handshake, frames.
struct Req(TcpStream);

impl Req {
    fn connect(port: u16) -> Req {
        Req::connect_as(port, b"REQ", b"REP")
    }

    /// Connects as a ZMTP socket of type `ours` (three letters) to one of type `peer`.
    fn connect_as(port: u16, ours: &[u8; 3], peer: &[u8]) -> Req {
        let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut greeting = [0u8; 64];
        greeting[0] = 0xFF;
        greeting[9] = 0x7F;
        greeting[10] = 3;
        greeting[11] = 1;
        greeting[12..16].copy_from_slice(b"NULL");
        s.write_all(&greeting).unwrap();
        let mut theirs = [0u8; 64];
        s.read_exact(&mut theirs).unwrap();
        assert_eq!((theirs[0], theirs[9], theirs[10]), (0xFF, 0x7F, 3));
        let mut ready = b"\x05READY\x0bSocket-Type\x00\x00\x00\x03".to_vec();
        ready.extend_from_slice(ours);
        ready.insert(0, ready.len() as u8);
        ready.insert(0, 0x04);
        s.write_all(&ready).unwrap();
        let mut req = Req(s);
        let (flags, body) = req.frame();
        assert_eq!(flags & 0x04, 0x04, "a command");
        assert!(body.starts_with(b"\x05READY"));
        assert!(body.windows(3).any(|w| w == peer));
        req
    }

    fn frame(&mut self) -> (u8, Vec<u8>) {
        let mut head = [0u8; 2];
        self.0.read_exact(&mut head).unwrap();
        let size = if head[0] & 0x02 != 0 {
            let mut rest = [0u8; 7];
            self.0.read_exact(&mut rest).unwrap();
            let mut all = [0u8; 8];
            all[0] = head[1];
            all[1..].copy_from_slice(&rest);
            u64::from_be_bytes(all) as usize
        } else {
            head[1] as usize
        };
        let mut body = vec![0u8; size];
        self.0.read_exact(&mut body).unwrap();
        (head[0], body)
    }

    /// Sends a request (empty delimiter, then the frames) and returns the reply's frames
    /// after the delimiter.
    fn request(&mut self, frames: &[&[u8]]) -> Vec<Vec<u8>> {
        let mut out = vec![0x01u8, 0];
        for (k, f) in frames.iter().enumerate() {
            out.push(if k + 1 < frames.len() { 0x01 } else { 0x00 });
            out.push(f.len() as u8);
            out.extend_from_slice(f);
        }
        self.0.write_all(&out).unwrap();
        let mut reply = Vec::new();
        loop {
            let (flags, body) = self.frame();
            reply.push(body);
            if flags & 0x01 == 0 {
                break;
            }
        }
        assert!(reply[0].is_empty(), "the REQ envelope comes back first");
        reply.remove(0);
        reply
    }
}

fn header(kind: u8) -> [u8; 6] {
    [2, kind, 0x2a, 0, 0, 0]
}

#[test]
fn serves_the_tree_and_its_statuses_over_zmtp() {
    let (port, stop, handle) = serve(tree());
    let mut req = Req::connect(port);

    let reply = req.request(&[&header(b'T')]);
    assert_eq!(reply.len(), 2);
    assert_eq!(
        &reply[0][..6],
        &header(b'T'),
        "the request header is echoed"
    );
    assert_eq!(reply[0].len(), 22, "then a 16-byte tree UUID");
    let xml = String::from_utf8(reply[1].clone()).unwrap();
    for uid in 1..=5 {
        assert!(xml.contains(&format!("_uid=\"{uid}\"")), "{xml}");
    }
    assert!(
        xml.contains("<ReactiveFallback name=\"Task\" _uid=\"1\">"),
        "{xml}"
    );
    assert!(xml.contains("<Push name=\"Push!\" _uid=\"5\"/>"), "{xml}");

    let reply = req.request(&[&header(b'S')]);
    let records: Vec<(u16, u8)> = reply[1]
        .chunks(3)
        .map(|r| (u16::from_le_bytes([r[0], r[1]]), r[2]))
        .collect();
    // Task running, Done? failed, Work running, Ready? succeeded, Push! running.
    assert_eq!(records, [(1, 1), (2, 3), (3, 1), (4, 2), (5, 1)]);
    assert_eq!(
        &reply[0][6..],
        &req.request(&[&header(b'T')])[0][6..],
        "one UUID"
    );

    let reply = req.request(&[&header(b'H')]);
    assert_eq!(reply[0], b"error");
    let reply = req.request(&[&[9, b'T', 0, 0, 0, 0]]);
    assert_eq!(reply, [b"error".to_vec(), b"wrong protocol".to_vec()]);
    let reply = req.request(&[&header(b'B'), b"Main"]);
    assert_eq!(reply[1], b"\xde\x00\x01\xda\x00\x04Main\xc0", "Main -> nil");

    // Garbage on another connection does not disturb the server.
    let mut junk = TcpStream::connect(("127.0.0.1", port)).unwrap();
    let _ = junk.write_all(&[0u8; 200]);
    drop(junk);
    assert_eq!(req.request(&[&header(b'S')])[1].len(), 15);

    stop.store(true, Ordering::Relaxed);
    handle.join().unwrap(); // dropping the publisher stops and joins its threads
    assert!(TcpStream::connect(("127.0.0.1", port)).is_err() || Req::try_dead(port));
}

impl Req {
    /// After the publisher is dropped nothing answers on its port.
    fn try_dead(port: u16) -> bool {
        let Ok(mut s) = TcpStream::connect(("127.0.0.1", port)) else {
            return true;
        };
        s.set_read_timeout(Some(Duration::from_millis(300)))
            .unwrap();
        let _ = s.write_all(&[0xFF; 64]);
        let mut b = [0u8; 1];
        !matches!(s.read(&mut b), Ok(1))
    }
}

#[test]
fn a_taken_port_is_a_typed_error() {
    let t = tree();
    let first = Groot2Publisher::bind(&t, ("127.0.0.1", 0)).unwrap();
    let err = Groot2Publisher::bind(&t, ("127.0.0.1", first.port()))
        .err()
        .unwrap();
    assert!(matches!(err, bt_core::Error::Monitor(_)), "{err}");
}

#[test]
fn btview_shows_the_running_tree() {
    let required = std::env::var("BT_CORE_BTVIEW").is_ok_and(|v| v == "require");
    let probe = std::process::Command::new("btview").arg("--help").output();
    if !probe.is_ok_and(|o| o.status.success()) {
        assert!(
            !required,
            "BT_CORE_BTVIEW=require but btview is not installed"
        );
        eprintln!("btview not installed: skipped (pip install btview)");
        return;
    }
    let (port, stop, handle) = serve(tree());
    let out = std::process::Command::new("btview")
        .args(["snapshot", "--port", &port.to_string(), "--no-legend"])
        .env("COLUMNS", "100")
        .output()
        .unwrap();
    stop.store(true, Ordering::Relaxed);
    handle.join().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = |name: &str| {
        text.lines()
            .find(|l| l.contains(name))
            .unwrap_or_default()
            .to_string()
    };
    assert!(
        line("Task [ReactiveFallback]").contains("RUNNING"),
        "{text}"
    );
    assert!(line("Done? [Done]").contains("FAILURE"), "{text}");
    assert!(line("Ready? [Ready]").contains("SUCCESS"), "{text}");
    assert!(line("Push! [Push]").contains("RUNNING"), "{text}");
    assert!(text.contains("5 nodes"), "{text}");
}

/// Regression: the publisher had 16 slots and no deadline, so 200 silent connections locked
/// real Groot2 clients out. Now silent newcomers are dropped at the handshake deadline, a
/// client silent for a second gives its slot to a newcomer, and the tree keeps ticking.
#[test]
fn two_hundred_silent_connections_do_not_lock_a_real_client_out() {
    let (port, stop, handle) = serve(tree());
    // Every slot of both ports taken by clients that finish the handshake, then say nothing…
    let idle: Vec<Req> = (0..16).map(|_| Req::connect(port)).collect();
    let idle_subscribers: Vec<Req> = (0..16)
        .map(|_| Req::connect_as(port + 1, b"SUB", b"PUB"))
        .collect();
    // …and 200 more on each port that never even greet.
    let silent: Vec<TcpStream> = (0..400)
        .filter_map(|k| TcpStream::connect(("127.0.0.1", port + (k % 2) as u16)).ok())
        .collect();
    assert!(silent.len() >= 300, "{} connections made", silent.len());
    std::thread::sleep(Duration::from_millis(1200));
    // A real client is served, on both ports, with fresh statuses.
    let mut real = Req::connect(port);
    let statuses = real.request(&[&header(b'S')]);
    assert_eq!(statuses[1].len(), 15);
    let _subscriber = Req::connect_as(port + 1, b"SUB", b"PUB");
    assert_eq!(real.request(&[&header(b'S')])[1].len(), 15);
    drop((idle, idle_subscribers, silent));
    stop.store(true, Ordering::Relaxed);
    handle.join().unwrap();
}

#[test]
fn a_client_that_does_not_greet_or_ask_in_time_is_dropped() {
    let t = tree();
    let options = Groot2Options {
        handshake_timeout: Duration::from_millis(200),
        idle_timeout: Duration::from_millis(300),
        ..Groot2Options::default()
    };
    let publisher = Groot2Publisher::bind_with(&t, ("127.0.0.1", 0), options).unwrap();
    // No greeting: our greeting comes, then the end of the stream.
    let mut mute = TcpStream::connect(("127.0.0.1", publisher.port())).unwrap();
    mute.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let mut got = Vec::new();
    let _ = mute.read_to_end(&mut got);
    assert_eq!(got.len(), 64, "the server's greeting, then closed");
    // A handshake, then no request: closed after the idle timeout.
    let mut quiet = Req::connect(publisher.port());
    let mut byte = [0u8; 1];
    assert!(matches!(quiet.0.read(&mut byte), Ok(0) | Err(_)));
    for bad in [
        Groot2Options {
            max_clients: 0,
            ..Groot2Options::default()
        },
        Groot2Options {
            idle_timeout: Duration::ZERO,
            ..Groot2Options::default()
        },
    ] {
        assert!(Groot2Publisher::bind_with(&t, ("127.0.0.1", 0), bad).is_err());
    }
}

/// Regression: Groot2's FULLTREE renamed a loaded tree `MainTree` and dropped its leaves'
/// ports, so what Groot2 showed (and saved) lost the tree's inputs.
#[cfg(feature = "xml")]
#[test]
fn the_full_tree_keeps_a_loaded_trees_id_ports_and_models() {
    use bt_core::{Blackboard, Port, PortMap, Registry};
    let mut registry = Registry::<Blackboard>::new();
    registry.register_condition_with_ports(
        "Near",
        &[Port::input::<f64>("radius")
            .with_default(0.5)
            .describe("metres")],
        |_: &Blackboard, _: &PortMap| true,
    );
    let tree = registry
        .load_tree(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Approach">
              <Near radius="{r}"/></BehaviorTree></root>"#,
        )
        .unwrap();
    let publisher = Groot2Publisher::bind(&tree, ("127.0.0.1", 0)).unwrap();
    let mut req = Req::connect(publisher.port());
    let xml = String::from_utf8(req.request(&[&header(b'T')])[1].clone()).unwrap();
    assert!(xml.contains(r#"<BehaviorTree ID="Approach">"#), "{xml}");
    assert!(
        xml.contains(r#"<Near name="Near" radius="{r}" _uid="1"/>"#),
        "{xml}"
    );
    assert!(
        xml.contains(
            r#"<input_port name="radius" type="double" default="0.5">metres</input_port>"#
        ),
        "{xml}"
    );
}
