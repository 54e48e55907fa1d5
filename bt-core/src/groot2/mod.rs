//! A live monitor for Groot2 (feature `groot2`): [`Groot2Publisher`] serves a running
//! tree with BehaviorTree.CPP 4's Groot2 protocol, so Groot2, Nav2's tooling and other
//! clients (PyPI's `btview`) connect to a bt-core tree as to a BT.CPP one.
//!
//! Like BT.CPP's `Groot2Publisher`, it binds two TCP ports: `port` answers requests
//! (a ZeroMQ REP socket: the tree's XML with a `_uid` per node, the status of every
//! node) and `port + 1` is the PUB socket Groot2 subscribes to for breakpoints (none are
//! published: breakpoints and blackboard editing are not supported; such requests get
//! an error reply). It needs no ZeroMQ library: the handful of ZMTP 3 it speaks is
//! written here, over `std::net`, one thread per port and per client.
//!
//! The tree is not shared with the server threads: call [`Groot2Publisher::update`]
//! after each tick. With no client connected it returns after one atomic load.
//!
//! Connections are bounded ([`Groot2Options`]): a handshake deadline, an idle timeout on
//! the request port, and slots that a client silent for a second gives up to a newcomer,
//! so that silent or abandoned connections cannot lock Groot2 out (a test holds 400 of
//! them). [`Groot2Publisher::bind`] takes the address to serve on (`127.0.0.1`: this
//! machine only); [`Groot2Publisher::new`] serves every interface, as BT.CPP does.

mod zmtp;

use crate::{Error, Status, Tree};
use std::hash::{BuildHasher, Hasher};
use std::io;
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Groot2's protocol id (`BT::Monitor::kProtocolID`).
const PROTOCOL_ID: u8 = 2;
/// How long a client must have sent nothing before it gives its slot to a newcomer on a
/// full port (a monitoring Groot2 asks for statuses several times a second).
const GIVE_WAY_AFTER: Duration = Duration::from_secs(1);
/// How long a new client's first status request waits for the tree's next update.
const FRESH_WAIT: Duration = Duration::from_millis(500);
/// How often idle threads look at the stop flag.
const POLL: Duration = Duration::from_millis(50);

/// How the publisher treats its clients: bounds that keep silent or slow connections from
/// locking real clients out. The defaults are written once, here.
///
/// ```
/// use bt_core::groot2::Groot2Options;
/// let o = Groot2Options::default();
/// assert_eq!((o.max_clients, o.idle_timeout.as_secs(), o.handshake_timeout.as_secs()), (16, 30, 2));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Groot2Options {
    /// Clients served at once per port: 16. On a full port a newcomer takes the slot of
    /// the client silent longest, if it has sent nothing for a second; else it is refused.
    pub max_clients: usize,
    /// A request-port client that sends no request for this long is dropped: 30 s.
    /// (Subscribers on the PUB port send nothing after subscribing and are never timed out.)
    pub idle_timeout: Duration,
    /// A client must finish the ZMTP greeting and handshake within this: 2 s.
    pub handshake_timeout: Duration,
}

impl Default for Groot2Options {
    fn default() -> Self {
        Groot2Options {
            max_clients: 16,
            idle_timeout: Duration::from_secs(30),
            handshake_timeout: Duration::from_secs(2),
        }
    }
}

/// One connection's slot: when it last sent a whole message (or connected), and whether it
/// must give way to a newcomer.
struct Client {
    last_active: Mutex<Instant>,
    give_way: AtomicBool,
}

impl Client {
    fn idle_for(&self) -> Duration {
        self.last_active
            .lock()
            .map(|t| t.elapsed())
            .unwrap_or_default()
    }
    fn touch(&self) {
        if let Ok(mut t) = self.last_active.lock() {
            *t = Instant::now();
        }
    }
}

struct Shared {
    options: Groot2Options,
    xml: String,
    uuid: [u8; 16],
    /// Status records, 3 bytes per node: uid (u16, little-endian) and status.
    statuses: Mutex<Vec<u8>>,
    clients: AtomicUsize,
    /// Updates published so far (while a client was connected).
    updates: AtomicU64,
    stop: AtomicBool,
}

/// Serves a tree to Groot2 (see the [module](self) docs).
///
/// ```
/// use bt_core::{groot2::Groot2Publisher, Node, Status, Tree};
/// let mut tree = Tree::new(Node::reactive_sequence("Root", vec![
///     Node::condition("Ready?", |_: &()| true),
///     Node::action_fn("Work!", |_: &mut ()| Status::Running),
/// ]))?;
/// // Port 0 picks free ports (Nav2 uses 1667); clients connect to `publisher.port()`.
/// let publisher = Groot2Publisher::bind(&tree, ("127.0.0.1", 0))?;
/// for _ in 0..3 {
///     tree.tick(&mut ());
///     publisher.update(&tree);
/// }
/// assert_eq!(publisher.clients(), 0);
/// # Ok::<(), bt_core::Error>(())
/// ```
pub struct Groot2Publisher {
    shared: Arc<Shared>,
    port: u16,
    /// Last status each node had before it became idle (Groot2 shows it greyed).
    previous: Mutex<Vec<u8>>,
    threads: Vec<JoinHandle<()>>,
}

fn io_error(what: &str, e: io::Error) -> Error {
    Error::Monitor(format!("{what}: {e}"))
}

impl Groot2Publisher {
    /// Serves `tree` on `port` and `port + 1` of every interface, as BT.CPP does.
    pub fn new<C>(tree: &Tree<C>, port: u16) -> Result<Self, Error> {
        Groot2Publisher::bind(tree, ("0.0.0.0", port))
    }

    /// Serves `tree` on `address` (its port, and the next one for the PUB socket; bind
    /// `127.0.0.1` to serve this machine only); port 0 picks a free pair.
    pub fn bind<C>(tree: &Tree<C>, address: impl ToSocketAddrs) -> Result<Self, Error> {
        Groot2Publisher::bind_with(tree, address, Groot2Options::default())
    }

    /// [`Groot2Publisher::bind`] with `options`.
    pub fn bind_with<C>(
        tree: &Tree<C>,
        address: impl ToSocketAddrs,
        options: Groot2Options,
    ) -> Result<Self, Error> {
        if options.max_clients == 0
            || options.idle_timeout.is_zero()
            || options.handshake_timeout.is_zero()
        {
            return Err(Error::Monitor(
                "Groot2Options: max_clients and both timeouts must be positive".into(),
            ));
        }
        let address = address
            .to_socket_addrs()
            .map_err(|e| io_error("address", e))?
            .next()
            .ok_or_else(|| Error::Monitor("the address resolves to nothing".into()))?;
        let (server, publisher) = bind_pair(address)?;
        let port = server
            .local_addr()
            .map_err(|e| io_error("address", e))?
            .port();
        if tree.len() > usize::from(u16::MAX) {
            return Err(Error::Monitor(format!(
                "{} nodes: Groot2 addresses at most {} (16-bit uids)",
                tree.len(),
                u16::MAX
            )));
        }
        let statuses = (0..tree.len()).flat_map(|i| record(i, 0)).collect();
        let shared = Arc::new(Shared {
            options,
            xml: tree_xml(tree),
            uuid: uuid(),
            statuses: Mutex::new(statuses),
            clients: AtomicUsize::new(0),
            updates: AtomicU64::new(0),
            stop: AtomicBool::new(false),
        });
        let threads = vec![
            spawn_listener(server, shared.clone(), serve_requests),
            spawn_listener(publisher, shared.clone(), serve_subscriber),
        ];
        Ok(Groot2Publisher {
            shared,
            port,
            previous: Mutex::new(vec![0; tree.len()]),
            threads,
        })
    }

    /// The request port (the PUB socket is the next one).
    pub fn port(&self) -> u16 {
        self.port
    }

    /// Clients connected to the request port now.
    pub fn clients(&self) -> usize {
        self.shared.clients.load(Ordering::Relaxed)
    }

    /// Publishes the tree's statuses after a tick. Costs one atomic load when no client
    /// is connected. A tree other than the one served (another size) is ignored.
    pub fn update<C>(&self, tree: &Tree<C>) {
        if self.shared.clients.load(Ordering::Relaxed) == 0 {
            return;
        }
        let (Ok(mut buffer), Ok(mut previous)) =
            (self.shared.statuses.lock(), self.previous.lock())
        else {
            return;
        };
        if previous.len() != tree.len() {
            return;
        }
        for (i, id) in tree.ids().enumerate() {
            let byte = match tree.status(id) {
                Some(s) => {
                    previous[i] = status_byte(s);
                    previous[i]
                }
                // Idle: BT.CPP sends 10 + the status it had before.
                None if previous[i] != 0 => 10 + previous[i],
                None => 0,
            };
            buffer[3 * i + 2] = byte;
        }
        self.shared.updates.fetch_add(1, Ordering::Release);
    }
}

impl Drop for Groot2Publisher {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// BT.CPP's `NodeStatus` values.
fn status_byte(s: Status) -> u8 {
    match s {
        Status::Running => 1,
        Status::Success => 2,
        Status::Failure => 3,
        Status::Skipped => 4,
    }
}

/// BT.CPP's uids start at 1, in the same pre-order as [`crate::NodeId`]s.
fn record(index: usize, status: u8) -> [u8; 3] {
    let uid = (index + 1) as u16;
    let [lo, hi] = uid.to_le_bytes();
    [lo, hi, status]
}

/// The tree's BT.CPP XML with `_uid` on every node element, as BT.CPP's publisher sends.
fn tree_xml<C>(tree: &Tree<C>) -> String {
    tree.write_document(tree.tree_id().unwrap_or(crate::xml::MAIN_TREE), true)
}

/// The tree's identity for clients (random per publisher: the clock seeds an identifier,
/// never a result).
fn uuid() -> [u8; 16] {
    let state = std::collections::hash_map::RandomState::new();
    let mut out = [0u8; 16];
    for (k, chunk) in out.chunks_mut(8).enumerate() {
        let mut h = state.build_hasher();
        h.write_usize(k);
        h.write_u128(
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos())
                .unwrap_or_default(),
        );
        chunk.copy_from_slice(&h.finish().to_le_bytes());
    }
    out
}

/// Binds `address` and the next port (retrying with a fresh pair when port 0 asked for
/// any free one and the next was taken).
fn bind_pair(address: SocketAddr) -> Result<(TcpListener, TcpListener), Error> {
    for _ in 0..20 {
        let server = TcpListener::bind(address).map_err(|e| io_error("bind", e))?;
        let port = server.local_addr().map_err(|e| io_error("bind", e))?.port();
        let Some(next) = port.checked_add(1) else {
            return Err(Error::Monitor(format!("port {port} has no next port")));
        };
        match TcpListener::bind(SocketAddr::new(address.ip(), next)) {
            Ok(publisher) => return Ok((server, publisher)),
            Err(e) if address.port() != 0 => return Err(io_error("bind the PUB port", e)),
            Err(_) => continue,
        }
    }
    Err(Error::Monitor("no free pair of consecutive ports".into()))
}

type Serve = fn(&mut TcpStream, &Shared, &Client) -> io::Result<()>;

fn spawn_listener(listener: TcpListener, shared: Arc<Shared>, serve: Serve) -> JoinHandle<()> {
    std::thread::spawn(move || {
        if listener.set_nonblocking(true).is_err() {
            return;
        }
        let mut clients: Vec<(Arc<Client>, JoinHandle<()>)> = Vec::new();
        while !shared.stop.load(Ordering::Relaxed) {
            clients.retain(|(_, t)| !t.is_finished());
            let (mut stream, _) = match listener.accept() {
                Ok(accepted) => accepted,
                Err(_) => {
                    std::thread::sleep(POLL);
                    continue;
                }
            };
            let serving: Vec<&Arc<Client>> = clients
                .iter()
                .map(|(c, _)| c)
                .filter(|c| !c.give_way.load(Ordering::Relaxed))
                .collect();
            if serving.len() >= shared.options.max_clients {
                // Full: the client silent longest gives way, if silent long enough; else
                // every client is active and the newcomer is dropped.
                match serving.into_iter().max_by_key(|c| c.idle_for()) {
                    Some(c) if c.idle_for() >= GIVE_WAY_AFTER => {
                        c.give_way.store(true, Ordering::Relaxed)
                    }
                    _ => continue,
                }
            }
            let client = Arc::new(Client {
                last_active: Mutex::new(Instant::now()),
                give_way: AtomicBool::new(false),
            });
            let (shared, mine) = (shared.clone(), client.clone());
            let thread = std::thread::spawn(move || {
                let _ = stream
                    .set_nonblocking(false)
                    .and_then(|_| stream.set_read_timeout(Some(POLL)))
                    .and_then(|_| stream.set_write_timeout(Some(Duration::from_secs(2))))
                    .and_then(|_| serve(&mut stream, &shared, &mine));
            });
            clients.push((client, thread));
        }
        for (_, t) in clients {
            let _ = t.join();
        }
    })
}

/// Reads until a whole message arrives, giving up when the publisher stops, the client
/// must give way, or `deadline` passes.
fn next_message(
    stream: &mut TcpStream,
    shared: &Shared,
    client: &Client,
    deadline: Option<Instant>,
) -> io::Result<Vec<Vec<u8>>> {
    let message = zmtp::read_message(&mut Bounded {
        stream,
        shared,
        client,
        deadline,
    })?;
    client.touch();
    Ok(message)
}

/// A stream whose reads retry timeouts (so that a message arriving in pieces is not cut)
/// until the publisher stops, the client must give way, or the deadline passes.
struct Bounded<'a> {
    stream: &'a mut TcpStream,
    shared: &'a Shared,
    client: &'a Client,
    deadline: Option<Instant>,
}

impl io::Read for Bounded<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            let why = if self.shared.stop.load(Ordering::Relaxed) {
                Some("publisher stopped")
            } else if self.client.give_way.load(Ordering::Relaxed) {
                Some("gave way to a newcomer")
            } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
                Some("deadline passed")
            } else {
                None
            };
            if let Some(why) = why {
                return Err(io::Error::new(io::ErrorKind::ConnectionAborted, why));
            }
            match self.stream.read(buf) {
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                    ) => {}
                other => return other,
            }
        }
    }
}

impl io::Write for Bounded<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.stream.write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.stream.flush()
    }
}

/// The ZMTP handshake, within the handshake timeout.
fn handshake(
    stream: &mut TcpStream,
    shared: &Shared,
    client: &Client,
    ours: &str,
    theirs: &[&str],
) -> io::Result<()> {
    let deadline = Some(Instant::now() + shared.options.handshake_timeout);
    zmtp::handshake(
        &mut Bounded {
            stream,
            shared,
            client,
            deadline,
        },
        ours,
        theirs,
    )?;
    client.touch();
    Ok(())
}

/// The REP socket: one reply per request, the REQ envelope (frames up to the empty
/// delimiter) echoed first.
fn serve_requests(stream: &mut TcpStream, shared: &Shared, client: &Client) -> io::Result<()> {
    handshake(stream, shared, client, "REP", &["REQ", "DEALER"])?;
    shared.clients.fetch_add(1, Ordering::Relaxed);
    // Statuses are only copied while a client is connected: the first request waits for
    // the next update (one tick), so that a new client does not see stale ones. (Wall-clock
    // time here paces the monitor's reply only; it never reaches the tree or its results.)
    let connected_at = shared.updates.load(Ordering::Acquire);
    let result = (|| loop {
        let idle = Some(Instant::now() + shared.options.idle_timeout);
        let frames = next_message(stream, shared, client, idle)?;
        let split = frames
            .iter()
            .position(|f| f.is_empty())
            .map_or(0, |p| p + 1);
        let (envelope, body) = frames.split_at(split);
        if body.first().and_then(|h| h.get(1)) == Some(&b'S') {
            let deadline = std::time::Instant::now() + FRESH_WAIT;
            while shared.updates.load(Ordering::Acquire) == connected_at
                && std::time::Instant::now() < deadline
            {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        let reply = answer(body, shared);
        let mut out: Vec<&[u8]> = envelope.iter().map(Vec::as_slice).collect();
        out.extend(reply.iter().map(Vec::as_slice));
        zmtp::write_message(stream, &out)?;
    })();
    shared.clients.fetch_sub(1, Ordering::Relaxed);
    result
}

/// The PUB socket: after the handshake, subscriptions are read and ignored.
fn serve_subscriber(stream: &mut TcpStream, shared: &Shared, client: &Client) -> io::Result<()> {
    handshake(stream, shared, client, "PUB", &["SUB", "XSUB"])?;
    loop {
        next_message(stream, shared, client, None)?;
    }
}

fn error_reply(message: &str) -> Vec<Vec<u8>> {
    vec![b"error".to_vec(), message.as_bytes().to_vec()]
}

/// The reply frames to one request (header, then payload).
fn answer(body: &[Vec<u8>], shared: &Shared) -> Vec<Vec<u8>> {
    let Some(header) = body.first().filter(|h| h.len() >= 6) else {
        return error_reply("wrong header size");
    };
    if header[0] != PROTOCOL_ID {
        return error_reply("wrong protocol");
    }
    let mut reply_header = header[..6].to_vec();
    reply_header.extend_from_slice(&shared.uuid);
    let payload = match header[1] {
        b'T' => shared.xml.as_bytes().to_vec(),
        b'S' => match shared.statuses.lock() {
            Ok(s) => s.clone(),
            Err(_) => return error_reply("status unavailable"),
        },
        // No blackboard in an engine whose context is typed: every asked-for name maps to
        // nil, as BT.CPP answers for an empty one (a MessagePack map).
        b'B' => empty_blackboards(body.get(1).map(Vec::as_slice).unwrap_or_default()),
        _ => return error_reply("Request not recognized"),
    };
    vec![reply_header, payload]
}

/// A MessagePack map from each `;`-separated name to nil.
fn empty_blackboards(names: &[u8]) -> Vec<u8> {
    let names: Vec<&[u8]> = names
        .split(|&b| b == b';')
        .filter(|n| !n.is_empty())
        .take(u16::MAX as usize)
        .collect();
    let mut out = vec![0xde];
    out.extend_from_slice(&(names.len() as u16).to_be_bytes());
    for name in names {
        let name = &name[..name.len().min(u16::MAX as usize)];
        out.push(0xda);
        out.extend_from_slice(&(name.len() as u16).to_be_bytes());
        out.extend_from_slice(name);
        out.push(0xc0);
    }
    out
}
