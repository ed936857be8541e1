//! `tof --watch --serve`: publishes the watcher's results to the live page. The events are
//! made by [`grainwave_signal::live`] from the same results and fits that the pass has just
//! written to `results.csv` and `summary.json`.
use grainwave_dashboard::{Dashboard, Hub, Page};
use grainwave_signal::batch::FitSummary;
use grainwave_signal::config::TofConfig;
use grainwave_signal::live;
use grainwave_signal::pressure::Context;
use grainwave_signal::watch::State;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::SystemTime;

/// The plots `grainwave tof` writes (`plots::tof_figures`), offered as downloads.
const PLOTS: [&str; 3] = ["speed_vs_amplitude", "speed_histograms", "traces"];

/// The live page of one watch.
pub struct TofLive {
    dash: Dashboard,
    hub: Arc<Hub>,
    /// results rows published
    records: usize,
    /// skipped files published
    skipped: usize,
    /// the record files in results order, for `/api/record/N`
    files: Arc<Mutex<Vec<String>>>,
    exclude: Vec<String>,
    cfg: TofConfig,
}

fn now_unix_s() -> f64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

impl TofLive {
    /// Starts the page when `--serve` was given.
    pub fn start(
        args: &crate::cmd::serve::ServeArgs,
        dir: &Path,
        out: &Path,
        cfg: &TofConfig,
        config_file: Option<&Path>,
    ) -> miette::Result<Option<TofLive>> {
        let Some(dash) = crate::cmd::serve::start(args, Page::Tof)? else {
            return Ok(None);
        };
        let mut downloads = vec![
            "results.csv".to_string(),
            "skipped.csv".into(),
            "summary.json".into(),
        ];
        for p in PLOTS {
            for ext in ["png", "svg"] {
                downloads.push(format!("{p}.{ext}"));
            }
        }
        for d in &downloads {
            dash.allow_download(d, out.join(d));
        }
        let files: Arc<Mutex<Vec<String>>> = Arc::default();
        let (f, c) = (files.clone(), cfg.clone());
        dash.set_record_loader(Arc::new(move |i| {
            let Some(file) = f.lock().unwrap_or_else(|p| p.into_inner()).get(i).cloned() else {
                return Ok(None);
            };
            grainwave_signal::tof::analyze_file_full(Path::new(&file), &c)
                .map(|a| Some(live::waveforms(i, &a)))
                .map_err(|e| format!("{file}: {e}"))
        }));
        let hub = dash.hub();
        hub.set(
            "meta",
            &json!({
                "dir": dir.display().to_string(),
                "out": out.display().to_string(),
                "config_file": config_file.map(|p| p.display().to_string()),
                "downloads": downloads,
                "time_kind": "unix",
            }),
        );
        Ok(Some(TofLive {
            dash,
            hub,
            records: 0,
            skipped: 0,
            files,
            exclude: cfg.fit.exclude_flags.clone(),
            cfg: cfg.clone(),
        }))
    }

    /// Publishes what is new in `state` (rows with pressure and phase attached from `ctx`,
    /// as `results.csv` has them: O(new rows) a pass), the fits, the last record's waveforms and the watcher's
    /// state. `passed_over` counts the files `--every` passed over in this run.
    pub fn update(&mut self, state: &State, ctx: Option<&Context>, fits: &FitSummary, passed_over: usize) {
        // only the new rows, with pressure and phase attached as State::save does
        let total = state.results.len();
        let mut new = state.results[self.records.min(total)..].to_vec();
        if let Some(c) = ctx {
            c.attach_all(&mut new);
        }
        {
            let mut files = self.files.lock().unwrap_or_else(|p| p.into_inner());
            files.extend(new.iter().map(|r| r.file.clone()));
        }
        for (k, r) in new.iter().enumerate() {
            self.hub
                .append("record", &live::record(self.records + k, r, &self.exclude));
        }
        for s in state.skipped.iter().skip(self.skipped) {
            self.hub
                .append("skipped", &json!({ "file": s.file, "reason": s.reason }));
        }
        let new_records = !new.is_empty();
        self.records = total;
        self.skipped = state.skipped.len();
        self.hub.set("fits", &live::fits(fits));
        let last = state.results.last();
        if new_records && let Some(r) = last {
            match grainwave_signal::tof::analyze_file_full(Path::new(&r.file), &self.cfg) {
                Ok(a) => self.hub.set("last", &live::waveforms(total - 1, &a)),
                Err(e) => eprintln!("warning: the live page could not show {}: {e}", r.file),
            }
        }
        // lag: from the newest analysed file's modification to now
        let lag = last
            .and_then(|r| std::fs::metadata(PathBuf::from(&r.file)).ok())
            .and_then(|m| m.modified().ok())
            .and_then(|t| SystemTime::now().duration_since(t).ok())
            .map(|d| d.as_secs_f64());
        self.hub.set(
            "state",
            &json!({
                "files_seen": total + state.skipped.len() + passed_over,
                "analysed": total,
                "skipped": state.skipped.len(),
                "passed_over": passed_over,
                "lag_s": lag,
                "last_error": state.skipped.last().map(|s| format!("{}: {}", s.file, s.reason)),
                "updated_unix_s": now_unix_s(),
            }),
        );
    }

    /// Tells the pages the watch has ended and stops the server (after Ctrl-C with
    /// `--serve-wait`).
    pub fn finish(self, args: &crate::cmd::serve::ServeArgs) {
        crate::cmd::serve::finish(args, self.dash);
    }
}
