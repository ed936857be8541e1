//! The event hub: what the page is told, kept for clients that come late.
//!
//! Two kinds of event. An *appended* event (a record's row, a run's frame) joins a log that
//! every client receives in full, in order. A *latest* event (the fits, the watcher's state,
//! the last record's waveforms) replaces the previous one of its kind: a client receives only
//! the newest. Every event carries a sequence number; a client remembers how far it has read
//! and waits on [`tokio::sync::watch`] for more, so a slow client catches up from the log
//! instead of losing events, and publishing never waits for a client.
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};
use tokio::sync::watch;

/// One event: its kind and its data as JSON text.
type Frame = (Arc<str>, Arc<str>);

#[derive(Default)]
struct Inner {
    /// appended events in order
    log: Vec<Frame>,
    /// latest events by kind: (sequence number, frame)
    latest: BTreeMap<String, (u64, Frame)>,
    /// the sequence number of the newest event
    seq: u64,
    /// bytes held by the log
    log_bytes: usize,
    /// no more events: streams end once they have sent what there is
    closed: bool,
}

/// Where a client has read to.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Cursor {
    /// entries of the log sent
    log: usize,
    /// latest events with a sequence number up to this sent
    seq: u64,
}

/// The shared event store of one dashboard.
pub struct Hub {
    inner: Mutex<Inner>,
    notify: watch::Sender<u64>,
}

impl Default for Hub {
    fn default() -> Self {
        Hub {
            inner: Mutex::new(Inner::default()),
            notify: watch::channel(0).0,
        }
    }
}

fn frame(kind: &str, data: &serde_json::Value) -> Frame {
    let json = serde_json::to_string(data).unwrap_or_else(|_| "null".into());
    (kind.into(), json.into())
}

/// Appends `event: KIND\ndata: JSON\n\n` to `out` (JSON from serde_json holds no newline).
fn push_sse(out: &mut String, f: &Frame) {
    out.push_str("event: ");
    out.push_str(&f.0);
    out.push_str("\ndata: ");
    out.push_str(&f.1);
    out.push_str("\n\n");
}

fn sse_len(f: &Frame) -> usize {
    f.0.len() + f.1.len() + 16
}

impl Hub {
    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        // a panicking publisher leaves the data consistent (every change is one push)
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Appends an event that every client receives, late ones included.
    pub fn append(&self, kind: &str, data: &serde_json::Value) {
        let f = frame(kind, data);
        let seq = {
            let mut g = self.lock();
            g.seq += 1;
            g.log_bytes += sse_len(&f);
            g.log.push(f);
            g.seq
        };
        self.notify.send_replace(seq);
    }

    /// Sets the latest event of `kind` (replacing the previous one).
    pub fn set(&self, kind: &str, data: &serde_json::Value) {
        let f = frame(kind, data);
        let seq = {
            let mut g = self.lock();
            g.seq += 1;
            let seq = g.seq;
            g.latest.insert(kind.to_string(), (seq, f));
            seq
        };
        self.notify.send_replace(seq);
    }

    /// Ends every stream once it has sent what there is.
    pub fn close(&self) {
        let seq = {
            let mut g = self.lock();
            g.closed = true;
            g.seq
        };
        self.notify.send_replace(seq);
    }

    /// The number of appended events and the bytes they hold.
    pub fn log_size(&self) -> (usize, usize) {
        let g = self.lock();
        (g.log.len(), g.log_bytes)
    }

    /// Everything after `cursor`, as one chunk, with the new cursor (`None` when there is
    /// nothing new); whether the hub is closed; whether the new cursor is at the end of the
    /// log.
    pub(crate) fn since_to_end(
        &self,
        cursor: Cursor,
        max_bytes: usize,
    ) -> (Option<(String, Cursor)>, bool, bool) {
        let g = self.lock();
        let mut out = String::new();
        let mut c = cursor;
        // the log first, in pieces of at most max_bytes so that a late client with 100,000
        // records is sent them in several chunks
        while c.log < g.log.len() && (out.is_empty() || out.len() + sse_len(&g.log[c.log]) <= max_bytes) {
            push_sse(&mut out, &g.log[c.log]);
            c.log += 1;
        }
        if c.log == g.log.len() {
            for (seq, f) in g.latest.values() {
                if *seq > c.seq {
                    push_sse(&mut out, f);
                }
            }
            c.seq = g.seq;
        }
        let at_end = c.log == g.log.len();
        if out.is_empty() {
            (None, g.closed, at_end)
        } else {
            (Some((out, c)), g.closed, at_end)
        }
    }

    /// Everything published, as `{"log": [{"event", "data"}…], "latest": {kind: data}}`.
    pub fn history(&self) -> serde_json::Value {
        let g = self.lock();
        let parse = |f: &Frame| serde_json::from_str::<serde_json::Value>(&f.1).unwrap_or_default();
        let log: Vec<serde_json::Value> = g
            .log
            .iter()
            .map(|f| serde_json::json!({ "event": &*f.0, "data": parse(f) }))
            .collect();
        let latest: serde_json::Map<String, serde_json::Value> =
            g.latest.iter().map(|(k, (_, f))| (k.clone(), parse(f))).collect();
        serde_json::json!({ "log": log, "latest": latest })
    }

    /// A receiver that changes with every event.
    pub(crate) fn subscribe(&self) -> watch::Receiver<u64> {
        self.notify.subscribe()
    }
}
