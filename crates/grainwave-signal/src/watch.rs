//! Live analysis of a folder that an acquisition program is filling (`grainwave tof
//! --watch DIR`).
//!
//! - **Half-written files**: a file is taken only once its size and modification time have
//!   not changed for `settle` and it is not empty; names starting with `.` or ending in
//!   `.tmp`/`.part`/`.partial` are ignored. A file that still fails to read while it was
//!   modified within the last few settle periods is retried (up to `retries` times) before
//!   it is recorded as skipped.
//! - **Never twice**: every file seen is entered in the ledger `ledger.csv` in the output
//!   folder (`file, size, modified_unix_s, status`), written atomically after
//!   `results.csv`; on a restart the ledger and the files already in `results.csv` are
//!   skipped, so nothing is lost or duplicated even if the program was killed between two
//!   writes.
//! - **Every N-th**: new files are counted in name order across restarts; only every N-th is
//!   analysed (the others are entered as `every_n`).
//! - Events come from `notify` (with a debouncer) and wake the loop early; the folder is
//!   also rescanned every `poll` so that missed events cost only latency.
use crate::batch::{Skipped, natural_cmp};
use crate::config::TofConfig;
use crate::error::{Result, SignalError};
use crate::pressure::Context;
use crate::read::Format;
use crate::results;
use crate::summary;
use crate::tof::{self, RecordResult};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// Settings of the watch loop.
#[derive(Debug, Clone)]
pub struct WatchOptions {
    /// the folder written by the acquisition
    pub dir: PathBuf,
    /// the output folder (kept between runs)
    pub out: PathBuf,
    /// analyse every N-th new record
    pub every: usize,
    /// quiet time after the last change before a file counts as complete
    pub settle: Duration,
    /// rescan interval
    pub poll: Duration,
    /// retries of a file that fails to read while still young
    pub retries: usize,
    /// stop after this many records analysed in this run
    pub max_records: Option<usize>,
    /// stop after this long
    pub timeout: Option<Duration>,
}

/// Status of a ledger entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// analysed, in results.csv
    Analysed,
    /// passed over by `every`
    EveryN,
    /// could not be read or analysed (in skipped.csv)
    Failed,
}

impl Status {
    fn name(self) -> &'static str {
        match self {
            Status::Analysed => "analysed",
            Status::EveryN => "every_n",
            Status::Failed => "failed",
        }
    }
    fn parse(s: &str) -> Option<Self> {
        match s {
            "analysed" => Some(Status::Analysed),
            "every_n" => Some(Status::EveryN),
            "failed" => Some(Status::Failed),
            _ => None,
        }
    }
}

#[derive(Debug, Clone)]
struct Entry {
    size: u64,
    modified: f64,
    status: Status,
}

/// The persistent state in the output folder.
#[derive(Debug, Default)]
pub struct State {
    /// all results (earlier runs and this one), in processing order
    pub results: Vec<RecordResult>,
    /// all skipped files
    pub skipped: Vec<Skipped>,
    ledger: BTreeMap<String, Entry>,
    /// records analysed in this run
    pub analysed_this_run: usize,
    /// files passed over by `every` in this run
    pub every_this_run: usize,
    /// files skipped in this run
    pub failed_this_run: usize,
}

impl State {
    /// Loads `results.csv`, `skipped.csv` and `ledger.csv` from `out` (empty when absent).
    pub fn load(out: &Path) -> Result<Self> {
        let mut s = State::default();
        let rp = out.join("results.csv");
        if rp.exists() {
            s.results = results::read(&rp)?;
            // results.csv has no unit column: the unit of the peaks is the summary's, so a
            // restart keeps `amplitude_unit` (and the fits' unit) instead of losing it
            let unit = std::fs::read_to_string(out.join("summary.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .and_then(|v| v["amplitude_unit"].as_str().map(String::from));
            if let Some(u) = unit {
                for r in s.results.iter_mut().filter(|r| r.amplitude_unit.is_empty()) {
                    r.amplitude_unit = u.clone();
                }
            }
        }
        let sp = out.join("skipped.csv");
        if sp.exists() {
            s.skipped = results::read_skipped(&sp)?;
        }
        let lp = out.join("ledger.csv");
        if lp.exists() {
            let mut rd =
                csv::Reader::from_path(&lp).map_err(|e| SignalError::file(&lp, None, e.to_string()))?;
            for rec in rd.records() {
                let rec = rec.map_err(|e| {
                    SignalError::file(&lp, e.position().map(|p| p.line() as usize), e.to_string())
                })?;
                let line = rec.position().map(|p| p.line() as usize);
                let bad = || {
                    SignalError::file_help(
                        &lp,
                        line,
                        "malformed ledger row",
                        "the ledger has columns file,size,modified_unix_s,status",
                    )
                };
                let status = Status::parse(rec.get(3).unwrap_or("")).ok_or_else(bad)?;
                s.ledger.insert(
                    rec.get(0).ok_or_else(bad)?.to_string(),
                    Entry {
                        size: rec.get(1).and_then(|v| v.parse().ok()).ok_or_else(bad)?,
                        modified: rec.get(2).and_then(|v| v.parse().ok()).ok_or_else(bad)?,
                        status,
                    },
                );
            }
        }
        // results written but the ledger not yet (killed in between): count them as seen
        for r in &s.results {
            let name = Path::new(&r.file)
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            s.ledger.entry(name).or_insert(Entry {
                size: 0,
                modified: 0.0,
                status: Status::Analysed,
            });
        }
        Ok(s)
    }

    /// True when `name` was handled before.
    pub fn seen(&self, name: &str) -> bool {
        self.ledger.contains_key(name)
    }

    /// Number of files counted for `every` so far.
    fn counted(&self) -> usize {
        self.ledger
            .values()
            .filter(|e| matches!(e.status, Status::Analysed | Status::EveryN))
            .count()
    }

    /// The results with pressure and phase attached from `ctx` (as they are written).
    pub fn attached_results(&self, ctx: Option<&Context>) -> Vec<RecordResult> {
        let mut results = self.results.clone();
        if let Some(c) = ctx {
            c.attach_all(&mut results);
        }
        results
    }

    /// Writes `results.csv` (with pressure and phase from `ctx`) and `skipped.csv`
    /// through [`summary::write_tables`], the one writer of both.
    pub fn save_tables(&self, out: &Path, ctx: Option<&Context>) -> Result<()> {
        summary::write_tables(out, &self.attached_results(ctx), &self.skipped)
    }

    /// Writes results, skipped ([`State::save_tables`]) and the ledger (in that order),
    /// each atomically.
    pub fn save(&self, out: &Path, ctx: Option<&Context>) -> Result<()> {
        self.save_tables(out, ctx)?;
        let lp = out.join("ledger.csv");
        grainwave_io::atomic::write_with(&lp, |w| {
            let mut c = csv::Writer::from_writer(w);
            c.write_record(["file", "size", "modified_unix_s", "status"])
                .map_err(std::io::Error::other)?;
            for (k, e) in &self.ledger {
                c.write_record([
                    k.as_str(),
                    &e.size.to_string(),
                    &results::num(e.modified),
                    e.status.name(),
                ])
                .map_err(std::io::Error::other)?;
            }
            c.flush()
        })?;
        Ok(())
    }
}

fn ignored(name: &str) -> bool {
    name.starts_with('.')
        || [".tmp", ".part", ".partial", ".crdownload"]
            .iter()
            .any(|s| name.ends_with(s))
}

fn stamp(m: &std::fs::Metadata) -> (u64, f64) {
    let t = m
        .modified()
        .ok()
        .and_then(|t| t.duration_since(SystemTime::UNIX_EPOCH).ok())
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0);
    (m.len(), t)
}

struct Pending {
    size: u64,
    modified: f64,
    stable_since: Instant,
    tries: usize,
}

/// What one pass of the loop did, for the caller's display.
#[derive(Debug, Default)]
pub struct Pass {
    /// new results
    pub analysed: Vec<RecordResult>,
    /// newly skipped files
    pub skipped: Vec<Skipped>,
    /// files passed over by `every`
    pub every_n: usize,
}

/// A file ready to be taken: name, path, size and modification time.
type Ready = (String, PathBuf, u64, f64);

/// Scans the folder once: updates `pending` and returns the new files whose size and
/// modification time have not changed for `settle` (and that are not empty).
fn scan(opts: &WatchOptions, state: &State, pending: &mut HashMap<String, Pending>) -> Result<Vec<Ready>> {
    let mut ready: Vec<Ready> = Vec::new();
    let rd = std::fs::read_dir(&opts.dir).map_err(|e| grainwave_io::IoError::read(&opts.dir, e))?;
    let now = Instant::now();
    for e in rd.flatten() {
        let path = e.path();
        let name = e.file_name().to_string_lossy().to_string();
        if ignored(&name) || Format::of(&path).is_none() || state.seen(&name) {
            continue;
        }
        let Ok(meta) = e.metadata() else { continue };
        if !meta.is_file() {
            continue;
        }
        let (size, modified) = stamp(&meta);
        let p = pending.entry(name.clone()).or_insert(Pending {
            size,
            modified,
            stable_since: now,
            tries: 0,
        });
        if p.size != size || p.modified != modified {
            p.size = size;
            p.modified = modified;
            p.stable_since = now;
            continue;
        }
        if size > 0 && now.duration_since(p.stable_since) >= opts.settle {
            ready.push((name, path, size, modified));
        }
    }
    Ok(ready)
}

/// Takes one ready file: passes it over for `every`, or analyses it (a failure is retried
/// while the file is young, else the file is recorded as skipped), and enters it in the
/// ledger and in `pass`.
fn take(
    opts: &WatchOptions,
    cfg: &TofConfig,
    state: &mut State,
    pending: &mut HashMap<String, Pending>,
    pass: &mut Pass,
    file: Ready,
) {
    let (name, path, size, modified) = file;
    let every = opts.every.max(1);
    if !state.counted().is_multiple_of(every) {
        state.ledger.insert(
            name.clone(),
            Entry {
                size,
                modified,
                status: Status::EveryN,
            },
        );
        pending.remove(&name);
        state.every_this_run += 1;
        pass.every_n += 1;
        return;
    }
    match tof::analyze_file(&path, cfg) {
        Ok(r) => {
            state.results.push(r.clone());
            pass.analysed.push(r);
            state.ledger.insert(
                name.clone(),
                Entry {
                    size,
                    modified,
                    status: Status::Analysed,
                },
            );
            state.analysed_this_run += 1;
            pending.remove(&name);
        }
        Err(e) => {
            let young = SystemTime::now()
                .duration_since(SystemTime::UNIX_EPOCH)
                .map(|d| d.as_secs_f64() - modified)
                .unwrap_or(0.0)
                < 4.0 * opts.settle.as_secs_f64().max(0.25);
            let p = pending.get_mut(&name);
            let tries = p.as_ref().map(|p| p.tries).unwrap_or(0);
            if young && tries < opts.retries {
                if let Some(p) = p {
                    p.tries += 1;
                    p.stable_since = Instant::now();
                }
                return;
            }
            let s = Skipped {
                file: path.display().to_string(),
                reason: e.to_string(),
            };
            state.skipped.push(s.clone());
            pass.skipped.push(s);
            state.ledger.insert(
                name.clone(),
                Entry {
                    size,
                    modified,
                    status: Status::Failed,
                },
            );
            state.failed_this_run += 1;
            pending.remove(&name);
        }
    }
}

/// Runs the loop until `max_records`, `timeout` or `stop()`; after every pass that changed
/// something the state is saved (with pressure and phase attached from `ctx`) and `on_pass`
/// is called (summary, plots, messages). A run without any pass still writes the tables.
pub fn run(
    opts: &WatchOptions,
    cfg: &TofConfig,
    ctx: Option<&Context>,
    stop: &dyn Fn() -> bool,
    on_pass: &mut dyn FnMut(&State, &Pass) -> Result<()>,
) -> Result<State> {
    if !opts.dir.is_dir() {
        return Err(SignalError::file_help(
            &opts.dir,
            None,
            "not a folder",
            "--watch needs the folder the acquisition writes into",
        ));
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| grainwave_io::IoError::write(&opts.out, e))?;
    let mut state = State::load(&opts.out)?;
    let (tx, rx) = std::sync::mpsc::channel();
    // events only speed things up; polling alone also works (network drives, no inotify)
    let mut debouncer = notify_debouncer_full::new_debouncer(
        Duration::from_millis(100),
        None,
        move |_res: notify_debouncer_full::DebounceEventResult| {
            let _ = tx.send(());
        },
    )
    .ok();
    if let Some(d) = debouncer.as_mut() {
        let _ = d.watch(&opts.dir, notify::RecursiveMode::NonRecursive);
    }
    let start = Instant::now();
    let mut pending: HashMap<String, Pending> = HashMap::new();
    let mut saved = false;
    loop {
        if stop()
            || opts.timeout.is_some_and(|t| start.elapsed() >= t)
            || opts.max_records.is_some_and(|m| state.analysed_this_run >= m)
        {
            break;
        }
        if let Err(std::sync::mpsc::RecvTimeoutError::Disconnected) = rx.recv_timeout(opts.poll) {
            std::thread::sleep(opts.poll);
        }
        while rx.try_recv().is_ok() {}
        let mut ready = scan(opts, &state, &mut pending)?;
        if ready.is_empty() {
            continue;
        }
        ready.sort_by(|a, b| natural_cmp(&a.0, &b.0));
        let mut pass = Pass::default();
        for file in ready {
            // a long backlog is saved in steps, so an interruption loses little
            if pass.analysed.len() + pass.skipped.len() + pass.every_n >= 100 {
                state.save(&opts.out, ctx)?;
                saved = true;
                on_pass(&state, &pass)?;
                pass = Pass::default();
            }
            if opts.max_records.is_some_and(|m| state.analysed_this_run >= m) {
                break;
            }
            take(opts, cfg, &mut state, &mut pending, &mut pass, file);
        }
        if pass.analysed.is_empty() && pass.skipped.is_empty() && pass.every_n == 0 {
            continue;
        }
        state.save(&opts.out, ctx)?;
        saved = true;
        on_pass(&state, &pass)?;
    }
    if !saved {
        state.save_tables(&opts.out, ctx)?;
    }
    Ok(state)
}
