//! The JSON-lines recorder (feature `serde`): every observer event as one line.

use crate::{Event, Observer};
use std::io::Write;

/// Writes every event as one JSON object per line, e.g.
/// `{"event":"ticked","tick":3,"node":2,"name":"ProperContact?","previous":"Success","status":"Success"}`.
///
/// An I/O error stops the recording and is kept for [`JsonLinesRecorder::finish`]; it
/// never disturbs the tick.
///
/// ```
/// use bt_core::{JsonLinesRecorder, Node, Tree};
///
/// let mut tree = Tree::new(Node::condition("Ok?", |_: &()| true)).unwrap();
/// let mut recorder = JsonLinesRecorder::new(Vec::new());
/// tree.tick_with(&mut (), &mut recorder);
/// let text = String::from_utf8(recorder.finish().unwrap()).unwrap();
/// assert_eq!(text.lines().count(), 4); // started, ticked, status changed, finished
/// assert!(text.contains(r#""name":"Ok?""#));
/// ```
#[derive(Debug)]
pub struct JsonLinesRecorder<W: Write> {
    out: W,
    error: Option<std::io::Error>,
}

impl<W: Write> JsonLinesRecorder<W> {
    /// Records into `out` (wrap files in a `BufWriter`).
    pub fn new(out: W) -> Self {
        JsonLinesRecorder { out, error: None }
    }
    /// Flushes and returns the writer, or the first I/O error met.
    pub fn finish(mut self) -> std::io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Observer for JsonLinesRecorder<W> {
    fn on_event(&mut self, event: &Event<'_>) {
        if self.error.is_some() {
            return;
        }
        let written = serde_json::to_writer(&mut self.out, event)
            .map_err(std::io::Error::from)
            .and_then(|()| self.out.write_all(b"\n"));
        if let Err(e) = written {
            self.error = Some(e);
        }
    }
}
