//! `grainwave sweep SCENARIO.toml --set KEY=V1,V2,...`: a grid of variants in parallel.
use grainwave_io::outdir::OutDir;
use grainwave_sim::chain::Options;
use grainwave_sim::sweep::{self, Scale};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Arguments of `grainwave sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// scenario file (TOML)
    pub scenario: PathBuf,
    /// a swept key: KEY=V1,V2,... or KEY=lin:A:B:N or KEY=log:A:B:N; a single value is a fixed
    /// override; several swept keys form a Cartesian grid (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUES", required = true)]
    pub sets: Vec<String>,
    /// output folder (default: runs/<scenario stem>-sweep/)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// replace an existing output folder
    #[arg(long)]
    pub overwrite: bool,
    /// plot scale: log (log–log with a power-law fit) or linear
    #[arg(long, default_value = "log", value_parser = ["log", "linear"])]
    pub scale: String,
    /// x axis of the speed plot and fit: a numeric summary key instead of the first swept
    /// key (e.g. excitation_speed_m_per_s, the impact speed √(2gh) of a dropped weight)
    #[arg(long, value_name = "SUMMARY_KEY")]
    pub against: Option<String>,
    /// power-law exponents drawn as reference lines (log scale), e.g. 0.2,0.1667
    #[arg(long, value_delimiter = ',', value_parser = crate::cmd::flags::finite)]
    pub reference_slopes: Vec<f64>,
    /// fit the power law only over points with x ≥ this (e.g. above a crossover); the
    /// reference slopes pass through that fit
    #[arg(long, value_name = "X", value_parser = crate::cmd::flags::finite)]
    pub fit_min: Option<f64>,
    /// threads (default: all cores)
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub threads: Option<usize>,
    /// run even if a time step exceeds a fifth of the contact time
    #[arg(long)]
    pub force: bool,
    /// no progress bar or table on the console
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    let mut fixed = Vec::new();
    let mut axes = Vec::new();
    for raw in &args.sets {
        let axis = sweep::parse_axis(raw).map_err(|e| {
            miette::miette!(
                help = "e.g. --set striker.velocity=0.01,0.1,1 or --set chain.gap=lin:0:1e-3:5",
                "{e}"
            )
        })?;
        if axis.values.len() == 1 {
            fixed.push(format!("{}={}", axis.key, axis.values[0]));
        } else {
            axes.push(axis);
        }
    }
    if axes.is_empty() {
        miette::bail!(
            help = "e.g. --set striker.velocity=0.01,0.1,1",
            "no swept key: give at least one --set KEY with two or more values"
        );
    }
    // fail early on a broken scenario
    grainwave_sim::scenario::load(&args.scenario, &fixed)?;
    let stem = args
        .scenario
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "sweep".into());
    let target = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{stem}-sweep")));
    let out = OutDir::create(&target, args.overwrite)?;
    let total: usize = axes.iter().map(|a| a.values.len()).product();
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  eta {eta}").expect("valid template"),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| miette::miette!("cannot start threads: {e}"))?;
    let runs_dir = out.path().join("runs");
    let rows = pool.install(|| {
        sweep::run(
            &args.scenario,
            &fixed,
            &axes,
            &Options { force: args.force },
            Some(&runs_dir),
            &|| bar.inc(1),
        )
    });
    bar.finish_and_clear();
    let plot = sweep::SpeedPlot {
        scale: if args.scale == "linear" {
            Scale::Linear
        } else {
            Scale::Log
        },
        against: args.against.clone(),
        reference_slopes: args.reference_slopes.clone(),
        fit_min: args.fit_min,
    };
    if let Err(e) = sweep::write(&rows, &axes, &plot, out.path()) {
        out.fail(&format!("writing the sweep failed: {e}"))?;
        return Err(e.into());
    }
    let path = out.commit()?;
    if !args.quiet {
        println!(
            "grainwave sweep: {} variants of {}",
            rows.len(),
            args.scenario.display()
        );
        for r in &rows {
            let v = r.number("wave.speed_m_per_s");
            match (&r.error, v) {
                (Some(e), _) => println!(
                    "  {:>4}  {:<40}  {}: {}",
                    r.index,
                    r.sets.join(" "),
                    r.status.to_uppercase(),
                    e.lines().next().unwrap_or("")
                ),
                (None, Some(v)) => println!("  {:>4}  {:<40}  V = {v:.5} m/s", r.index, r.sets.join(" ")),
                (None, None) => println!("  {:>4}  {:<40}  no front", r.index, r.sets.join(" ")),
            }
        }
        println!("  output: {}", path.display());
    }
    let failed = rows.iter().filter(|r| r.status == "failed").count();
    if failed == rows.len() {
        miette::bail!("every variant failed; see {}", path.join("sweep.csv").display());
    }
    Ok(())
}
