//! `grainwave tof`: time of flight, speed and amplitude of sensor records (files, folders,
//! globs), fits of speed against amplitude, or live analysis of a folder (`--watch`).
//! See `docs/tof.md`.
use super::flags::{COMMAND_LINE, config_to_flag, flag_err as cli_err};
use grainwave_io::outdir::OutDir;
use grainwave_signal::batch::{self, Batch, FitSummary, Skipped};
use grainwave_signal::config::{Polarity, TofConfig};
use grainwave_signal::filter::registry as filter_registry;
use grainwave_signal::pick::registry as picker_registry;
use grainwave_signal::pressure::Context;
use grainwave_signal::summary::{self, RunInfo};
use grainwave_signal::tof::RecordResult;
use grainwave_signal::{plots, watch};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod live;

/// Arguments of `grainwave tof`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// record files, folders or glob patterns ('data/wave_*.csv')
    #[arg(required_unless_present = "watch", conflicts_with = "watch")]
    pub records: Vec<PathBuf>,
    /// configuration (default: tof.toml beside the first record, if present)
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// analyse every N-th record
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub every: Option<usize>,
    /// output folder (default: tof-results, or DIR/tof-live with --watch)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// replace an existing output folder
    #[arg(long)]
    pub overwrite: bool,
    #[arg(long, help = format!("picker: {}", picker_registry::picker_names().join(", ")))]
    pub picker: Option<String>,
    /// fraction of the first peak for the fraction picker (e.g. 0.5, 0.2)
    #[arg(long, value_parser = crate::cmd::flags::open_fraction)]
    pub fraction: Option<f64>,
    /// sensor separation [m]
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub distance_m: Option<f64>,
    /// sensor sensitivities [V/(m/s²)], one for both or A,B
    #[arg(long, value_delimiter = ',', value_parser = crate::cmd::flags::positive)]
    pub sensitivity: Option<Vec<f64>>,
    /// the two sensor channels, near first (e.g. A,B)
    #[arg(long, value_delimiter = ',')]
    pub channels: Option<Vec<String>>,
    #[arg(long, help = format!("filter: {}", filter_registry::filter_names().join(", ")))]
    pub filter: Option<String>,
    /// filter cutoff [Hz]
    #[arg(long, value_parser = crate::cmd::flags::positive)]
    pub cutoff_hz: Option<f64>,
    /// filter order
    #[arg(long, value_parser = crate::cmd::flags::filter_order)]
    pub order: Option<usize>,
    /// pulse polarity: positive, negative, absolute
    #[arg(long)]
    pub polarity: Option<String>,
    /// PicoLog pressure log to attach pressure and phase from
    #[arg(long)]
    pub pressure: Option<PathBuf>,
    /// phase table (CSV start,end,phase) to attach phases from
    #[arg(long)]
    pub phases: Option<PathBuf>,
    /// record whose traces are plotted (default: the first record without flags)
    #[arg(long)]
    pub plot_record: Option<PathBuf>,
    /// write no plots
    #[arg(long)]
    pub no_plots: bool,
    /// worker threads (default: all cores)
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub threads: Option<usize>,
    /// watch DIR and analyse each new record as it appears
    #[arg(long, value_name = "DIR")]
    pub watch: Option<PathBuf>,
    /// with --watch: stop after this many records analysed
    #[arg(long, requires = "watch", value_parser = crate::cmd::flags::count)]
    pub max_records: Option<usize>,
    /// with --watch: stop after this many seconds
    #[arg(long, requires = "watch", value_parser = crate::cmd::flags::non_negative)]
    pub timeout: Option<f64>,
    /// with --watch: a file counts as complete after this long without change [ms]
    #[arg(long, default_value_t = 500, requires = "watch", value_parser = crate::cmd::flags::natural_u64)]
    pub settle_ms: u64,
    /// with --watch: seconds between plot refreshes
    #[arg(long, default_value_t = 5.0, requires = "watch", value_parser = crate::cmd::flags::non_negative)]
    pub refresh_s: f64,
    /// no progress bar or summary on the console
    #[arg(long, short)]
    pub quiet: bool,
    /// with --watch: the live page (`--serve 127.0.0.1:8050`)
    #[command(flatten)]
    pub serve: crate::cmd::serve::ServeArgs,
}

/// The flag that sets each configuration key (for errors found after the flags are applied).
const FLAG_OF_KEY: [(&str, &str); 10] = [
    ("select.every", "--every"),
    ("picker.kind", "--picker"),
    ("picker.fraction", "--fraction"),
    ("sensors.distance_m", "--distance-m"),
    ("sensors.sensitivity_v_per_m_s2", "--sensitivity"),
    ("sensors.channels", "--channels"),
    ("filter.kind", "--filter"),
    ("filter.cutoff_hz", "--cutoff-hz"),
    ("filter.order", "--order"),
    ("sensors.polarity", "--polarity"),
];

/// The configuration: the file (given or discovered), then the flags.
fn config(args: &Args) -> miette::Result<(TofConfig, Option<PathBuf>)> {
    let first = args.watch.clone().or_else(|| args.records.first().cloned());
    let path = args
        .config
        .clone()
        .or_else(|| first.as_deref().and_then(TofConfig::discover));
    let mut cfg = match &path {
        Some(p) => TofConfig::load(p)?,
        None => TofConfig::default(),
    };
    if let Some(n) = args.every {
        cfg.select.every = n;
    }
    if let Some(p) = &args.picker {
        cfg.picker.kind = picker_registry::by_name(p).ok_or_else(|| {
            cli_err(
                "--picker",
                format!("unknown picker `{p}`"),
                &picker_registry::names_text(),
            )
        })?;
    }
    if let Some(f) = args.fraction {
        cfg.picker.fraction = f;
    }
    if let Some(d) = args.distance_m {
        cfg.sensors.distance_m = Some(d);
    }
    if let Some(s) = &args.sensitivity {
        cfg.sensors.sensitivity_v_per_m_s2 = s.clone();
    }
    if let Some(c) = &args.channels {
        cfg.sensors.channels = c.clone();
    }
    if let Some(f) = &args.filter {
        cfg.filter.kind = filter_registry::by_name(f).ok_or_else(|| {
            cli_err(
                "--filter",
                format!("unknown filter `{f}`"),
                &filter_registry::names_text(),
            )
        })?;
    }
    if let Some(c) = args.cutoff_hz {
        cfg.filter.cutoff_hz = c;
    }
    if let Some(o) = args.order {
        cfg.filter.order = o;
    }
    if let Some(p) = &args.polarity {
        cfg.sensors.polarity = match p.as_str() {
            "positive" => Polarity::Positive,
            "negative" => Polarity::Negative,
            "absolute" => Polarity::Absolute,
            _ => {
                return Err(cli_err(
                    "--polarity",
                    format!("unknown polarity `{p}`"),
                    "positive, negative or absolute",
                ));
            }
        };
    }
    if let Some(p) = &args.pressure {
        cfg.pressure.log = Some(p.clone());
    }
    if let Some(p) = &args.phases {
        cfg.pressure.phase_table = Some(p.clone());
    }
    cfg.validate(Path::new(COMMAND_LINE), "")
        .map_err(|e| config_to_flag(e, &FLAG_OF_KEY))?;
    Ok((cfg, path))
}

fn print_result_summary(results: &[RecordResult], skipped: &[Skipped], fits: &FitSummary, dir: &Path) {
    let flagged = results.iter().filter(|r| !r.flags.is_empty()).count();
    println!(
        "analysed {} record(s), {flagged} flagged; {} skipped",
        results.len(),
        skipped.len()
    );
    for s in skipped {
        println!("  skipped {}: {}", s.file, s.reason);
    }
    if let Some(f) = fits.fits.iter().find(|f| f.model == "power_law") {
        let b = &f.params[1];
        println!(
            "power law v = k·a^b: b = {:.4} ± {:.4} (n = {}, R² = {:.3})",
            b.value,
            b.std_error.unwrap_or(0.0),
            f.n_points,
            f.r_squared
        );
    }
    for (m, why) in &fits.failed {
        println!("  fit {m} not made: {why}");
    }
    println!("results in {}", dir.display());
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    let (cfg, cfg_path) = config(&args)?;
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .map_err(|e| cli_err("--threads", e.to_string(), "a positive number of threads"))?;
    }
    if args.serve.serve.is_some() && args.watch.is_none() {
        miette::bail!(
            "--serve shows a live analysis and needs --watch DIR; a finished batch's plots are in its output folder"
        );
    }
    if let Some(dir) = args.watch.clone() {
        return run_watch(&args, cfg, cfg_path, dir);
    }
    let started = Instant::now();
    let files = batch::expand_inputs(&args.records)?;
    if files.is_empty() {
        let given: Vec<String> = args
            .records
            .iter()
            .map(|p| format!("`{}`", p.display()))
            .collect();
        return Err(miette::miette!(
            help = format!(
                "give files, folders with {} records, or glob patterns",
                grainwave_signal::read::Format::extensions_text()
            ),
            "no record files found in {}",
            given.join(", ")
        ));
    }
    let n_files = files.len();
    let files = batch::every_nth(files, cfg.select.every);
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(files.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} records {per_sec} eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    let Batch { mut results, skipped } = batch::analyze_files(&files, &cfg, &|| bar.inc(1));
    bar.finish_and_clear();
    let analysed = results.len();
    let ctx = Context::load(&cfg.pressure)?;
    if let Some(c) = &ctx {
        c.attach_all(&mut results);
    }
    let results = batch::select(results, &cfg);
    let target = args.out.clone().unwrap_or_else(|| PathBuf::from("tof-results"));
    let out = OutDir::create(&target, args.overwrite)?;
    let info = RunInfo {
        mode: "batch",
        inputs: args.records.iter().map(|p| p.display().to_string()).collect(),
        config_file: cfg_path.as_ref().map(|p| p.display().to_string()),
        files: n_files,
        analysed,
    };
    let fits = match summary::write_folder(out.path(), &results, &skipped, &cfg, ctx.as_ref(), &info, started)
    {
        Ok(f) => f,
        Err(e) => {
            let e = miette::Report::new(e);
            out.fail(&format!("grainwave tof failed: {e}"))?;
            return Err(e);
        }
    };
    if analysed == 0 {
        let msg = format!(
            "no record could be analysed ({} skipped; see skipped.csv)",
            skipped.len()
        );
        let path = out.fail(&msg)?;
        for s in &skipped {
            eprintln!("skipped {}: {}", s.file, s.reason);
        }
        return Err(miette::miette!(
            help = format!("details in {}", path.join("skipped.csv").display()),
            "{msg}"
        ));
    }
    if !args.no_plots
        && let Err(e) = plots::tof_figures(out.path(), &results, &fits, &cfg, args.plot_record.as_deref())
    {
        let e = miette::Report::new(e);
        out.fail(&format!("plotting failed: {e}"))?;
        return Err(e);
    }
    let dir = out.commit()?;
    if !args.quiet {
        print_result_summary(&results, &skipped, &fits, &dir);
    }
    Ok(())
}

fn run_watch(args: &Args, cfg: TofConfig, cfg_path: Option<PathBuf>, dir: PathBuf) -> miette::Result<()> {
    let out = args.out.clone().unwrap_or_else(|| dir.join("tof-live"));
    let opts = watch::WatchOptions {
        dir: dir.clone(),
        out: out.clone(),
        every: cfg.select.every,
        settle: Duration::from_millis(args.settle_ms),
        poll: Duration::from_millis(200),
        retries: 5,
        max_records: args.max_records,
        timeout: args
            .timeout
            .filter(|t| t.is_finite() && *t >= 0.0)
            .map(Duration::from_secs_f64),
    };
    let ctx = Context::load(&cfg.pressure)?;
    let started = Instant::now();
    let mut last_plot: Option<Instant> = None;
    let refresh = Duration::from_secs_f64(args.refresh_s.max(0.0));
    if !args.quiet {
        eprintln!(
            "watching {} (results in {}); stop with Ctrl-C, restart to resume",
            dir.display(),
            out.display()
        );
    }
    let info = RunInfo {
        mode: "watch",
        inputs: vec![dir.display().to_string()],
        config_file: cfg_path.as_ref().map(|p| p.display().to_string()),
        files: 0,
        analysed: 0,
    };
    // results.csv and skipped.csv are written by the watch loop (State::save); here the
    // summary and the plots
    let write_all =
        |state: &watch::State, plots_now: bool| -> miette::Result<grainwave_signal::batch::FitSummary> {
            let results = state.attached_results(ctx.as_ref());
            let info = RunInfo {
                files: state.results.len() + state.skipped.len(),
                analysed: state.results.len(),
                ..info.clone()
            };
            let fits =
                summary::write_summary(&out, &results, &state.skipped, &cfg, ctx.as_ref(), &info, started)?;
            if plots_now && !args.no_plots && !results.is_empty() {
                let latest = results.last().map(|r| PathBuf::from(&r.file));
                plots::tof_figures(
                    &out,
                    &results,
                    &fits,
                    &cfg,
                    args.plot_record.as_deref().or(latest.as_deref()),
                )?;
            }
            Ok(fits)
        };
    // (a folder that is not there is refused by the watch itself, before any page)
    let mut page = match dir.is_dir() {
        true => live::TofLive::start(&args.serve, &dir, &out, &cfg, cfg_path.as_deref())?,
        false => None,
    };
    if let Some(p) = page.as_mut()
        && out.join("results.csv").is_file()
    {
        // a restart: the page starts with what the folder holds
        if let Ok(state) = watch::State::load(&out) {
            let fits = grainwave_signal::batch::fit_results(&state.attached_results(ctx.as_ref()), &cfg);
            p.update(&state, ctx.as_ref(), &fits, 0);
        }
    }
    let mut on_pass = |state: &watch::State, pass: &watch::Pass| -> grainwave_signal::Result<()> {
        if !args.quiet {
            for r in &pass.analysed {
                let f: Vec<&str> = r.flags.iter().map(|f| f.name()).collect();
                println!(
                    "{}  tof {}  v {}  a {}  {}",
                    r.file,
                    r.tof_s
                        .map(|t| format!("{:.3} µs", t * 1e6))
                        .unwrap_or_else(|| "-".into()),
                    r.speed_m_per_s
                        .map(|v| format!("{v:.1} m/s"))
                        .unwrap_or_else(|| "-".into()),
                    r.amplitude_m_per_s2
                        .map(|a| format!("{a:.4}"))
                        .unwrap_or_else(|| "-".into()),
                    f.join(";")
                );
            }
            for s in &pass.skipped {
                println!("skipped {}: {}", s.file, s.reason);
            }
        }
        let due = last_plot.is_none_or(|t| t.elapsed() >= refresh);
        let fits =
            write_all(state, due).map_err(|e| grainwave_signal::SignalError::invalid(e.to_string(), None))?;
        if let Some(p) = page.as_mut() {
            p.update(state, ctx.as_ref(), &fits, state.every_this_run);
        }
        if due {
            last_plot = Some(Instant::now());
        }
        Ok(())
    };
    let state = watch::run(&opts, &cfg, ctx.as_ref(), &|| false, &mut on_pass)?;
    let fits = write_all(&state, true)?;
    if let Some(mut p) = page {
        p.update(&state, ctx.as_ref(), &fits, state.every_this_run);
        p.finish(&args.serve);
    }
    if !args.quiet {
        println!(
            "analysed {} new record(s) ({} in total), {} passed over by --every, {} skipped; results in {}",
            state.analysed_this_run,
            state.results.len(),
            state.every_this_run,
            state.failed_this_run,
            out.display()
        );
    }
    Ok(())
}
