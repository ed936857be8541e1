//! `grainwave sweep SCENARIO.toml --set KEY=V1,V2,...`: a grid of variants in parallel; with
//! `--slurm`, a folder for a Slurm job array instead ([`cluster`]: `--variant`, `status`,
//! `collect`).
use grainwave_io::outdir::OutDir;
use grainwave_sim::chain::Options;
use grainwave_sim::sweep::{self, Scale};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

mod cluster;

/// Arguments of `grainwave sweep`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// status or collect of a cluster sweep folder
    #[command(subcommand)]
    pub action: Option<cluster::Action>,
    /// scenario file (TOML); with --variant, the sweep folder that --slurm wrote
    #[arg(required = true)]
    pub scenario: Option<PathBuf>,
    /// a swept key: KEY=V1,V2,... or KEY=lin:A:B:N or KEY=log:A:B:N; a single value is a fixed
    /// override; several swept keys form a Cartesian grid (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUES", required_unless_present = "variant")]
    pub sets: Vec<String>,
    /// output folder (default: runs/<scenario stem>-sweep/)
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub cluster: cluster::SlurmArgs,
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
    if let Some(action) = args.action {
        return cluster::run_action(action);
    }
    let Some(scenario) = args.scenario.clone() else {
        miette::bail!("give a scenario file (or, with --variant, a sweep folder)");
    };
    if let Some(which) = &args.cluster.variant {
        if !args.sets.is_empty() || args.cluster.slurm || args.out.is_some() {
            miette::bail!(
                help = "grainwave sweep --variant K DIR [--threads N]",
                "--variant runs a variant of a sweep folder as its manifest has it: --set, --slurm and --out do not apply"
            );
        }
        return cluster::run_variants(&scenario, which, args.threads, args.quiet);
    }
    let (fixed, axes) = parse_sets(&args.sets)?;
    // fail early on a broken scenario
    let base = grainwave_sim::scenario::load(&scenario, &fixed)?;
    let stem = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "sweep".into());
    let target = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{stem}-sweep")));
    if args.cluster.slurm {
        return cluster::write(&args, &scenario, &base, &fixed, &axes, &target);
    }
    args.cluster.refuse_without_slurm()?;
    run_local(&args, &scenario, &fixed, &axes, &target)
}

/// The plot settings of the flags.
fn speed_plot(args: &Args) -> sweep::SpeedPlot {
    sweep::SpeedPlot {
        scale: if args.scale == "linear" {
            Scale::Linear
        } else {
            Scale::Log
        },
        against: args.against.clone(),
        reference_slopes: args.reference_slopes.clone(),
        fit_min: args.fit_min,
    }
}

/// `--set` flags into fixed overrides (one value) and swept axes (two or more).
fn parse_sets(sets: &[String]) -> miette::Result<(Vec<String>, Vec<sweep::Axis>)> {
    let mut fixed = Vec::new();
    let mut axes = Vec::new();
    for raw in sets {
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
    Ok((fixed, axes))
}

/// The sweep on this machine's cores.
fn run_local(
    args: &Args,
    scenario: &std::path::Path,
    fixed: &[String],
    axes: &[sweep::Axis],
    target: &std::path::Path,
) -> miette::Result<()> {
    let out = OutDir::create(target, args.overwrite)?;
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
            scenario,
            fixed,
            axes,
            &Options { force: args.force },
            Some(&runs_dir),
            &|| bar.inc(1),
        )
    });
    bar.finish_and_clear();
    let plot = speed_plot(args);
    if let Err(e) = sweep::write(&rows, axes, &plot, out.path()) {
        out.fail(&format!("writing the sweep failed: {e}"))?;
        return Err(e.into());
    }
    let path = out.commit()?;
    if !args.quiet {
        println!(
            "grainwave sweep: {} variants of {}",
            rows.len(),
            scenario.display()
        );
        print_rows(&rows);
        println!("  output: {}", path.display());
    }
    let failed = rows.iter().filter(|r| r.status == "failed").count();
    if failed == rows.len() {
        miette::bail!("every variant failed; see {}", path.join("sweep.csv").display());
    }
    Ok(())
}

/// The console table of a sweep's rows.
fn print_rows(rows: &[sweep::Row]) {
    for r in rows {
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
            (None, None) if r.summary.is_none() => {
                println!("  {:>4}  {:<40}  {}", r.index, r.sets.join(" "), r.status)
            }
            (None, None) => println!("  {:>4}  {:<40}  no front", r.index, r.sets.join(" ")),
        }
    }
}
