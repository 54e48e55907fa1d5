//! The live view: the recorded topics served as they happen to the Foxglove app (or any
//! client of its WebSocket protocol), with Foxglove's own SDK.

use super::{messages, Sink, Topics, TOPICS};
use crate::{Coordinator, Error, StepReport};
use foxglove::{ChannelBuilder, Context, PartialMetadata, RawChannel, Schema, WebSocketServer};
use std::sync::Arc;
use std::time::Duration;

/// Serves a run live on `127.0.0.1:PORT` (Foxglove: *Open connection*,
/// `ws://localhost:PORT`): the same topics, messages and frames as a [`RosBag`](crate::RosBag)
/// holds, as the steps happen. Clients see the channels as soon as it starts; a message
/// goes to those subscribed to its topic (none: it costs nothing).
///
/// ```no_run
/// use push_coordinator::{LiveView, Scenario};
/// let scenario = Scenario::from_file("examples/scenarios/corridor.json")?;
/// let mut live = LiveView::serve(8765)?;
/// scenario.run_with_steps(|_, _, _| {}, |_, _, _, _| {}, |t, c, r| live.record(t, c, r))?;
/// # Ok::<(), push_coordinator::Error>(())
/// ```
pub struct LiveView {
    topics: Topics,
    channels: Channels,
    server: Option<foxglove::WebSocketServerHandle>,
    /// The channels' context: the server holds it weakly.
    _context: Arc<Context>,
}

struct Channels(Vec<Arc<RawChannel>>);

impl LiveView {
    /// Starts serving on `127.0.0.1:port` (0: any free port, see [`LiveView::port`]).
    pub fn serve(port: u16) -> Result<Self, Error> {
        let context = Context::new();
        let fail = |e: foxglove::FoxgloveError| Error::Record(format!("live view: {e}"));
        let mut channels = Vec::with_capacity(TOPICS.len());
        for (topic, ty) in TOPICS {
            let definition = messages::definition(ty);
            let channel = ChannelBuilder::new(topic)
                .context(&context)
                .message_encoding("cdr")
                .schema(Schema::new(ty, "ros2msg", definition.into_bytes()))
                .build_raw()
                .map_err(fail)?;
            channels.push(channel);
        }
        let server = WebSocketServer::new()
            .name("push-coordinator")
            .context(&context)
            .bind("127.0.0.1", port)
            .start_blocking()
            .map_err(fail)?;
        Ok(LiveView {
            topics: Topics::default(),
            channels: Channels(channels),
            server: Some(server),
            _context: context,
        })
    }

    /// The port it serves on.
    pub fn port(&self) -> u16 {
        self.server.as_ref().map_or(0, |s| s.port())
    }

    /// Serves what the coordinator's step at task time `t` did.
    pub fn record(
        &mut self,
        t: Duration,
        coordinator: &Coordinator,
        report: &StepReport,
    ) -> Result<(), Error> {
        self.topics
            .record(&mut self.channels, t, coordinator, report)
    }
}

impl Sink for Channels {
    fn write(&mut self, topic: usize, t: Duration, data: &[u8]) -> Result<(), Error> {
        let log_time = u64::try_from(t.as_nanos()).unwrap_or(u64::MAX);
        self.0[topic].log_with_meta(
            data,
            PartialMetadata {
                log_time: Some(log_time),
            },
        );
        Ok(())
    }
}

impl Drop for LiveView {
    /// Stops the server: clients are disconnected.
    fn drop(&mut self) {
        if let Some(server) = self.server.take() {
            server.stop().wait_blocking();
        }
    }
}
