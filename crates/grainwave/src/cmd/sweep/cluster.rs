//! `grainwave sweep ... --slurm` (a folder for a Slurm job array), `--variant K DIR` (one
//! variant, as an array task runs it), `sweep status DIR` and `sweep collect DIR`; the work
//! is in `grainwave_sim::sweep::cluster`.
use super::Args;
use grainwave_sim::sweep::cluster::{self, Manifest, Outcome, PlotRecord, SlurmOptions, State, Submitted};
use std::path::{Path, PathBuf};

/// The flags of a cluster sweep.
#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// write a Slurm job array into --out (manifest.json, sweep.sbatch) instead of running here
    #[arg(long)]
    pub slurm: bool,
    /// with --slurm: submit the array with sbatch and print its job id
    #[arg(long)]
    pub submit: bool,
    /// with --slurm: submit only the failed, interrupted and missing variants of a sweep
    /// submitted before (implies --submit)
    #[arg(long)]
    pub resubmit_failed: bool,
    /// with --slurm: the partition (#SBATCH --partition)
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// with --slurm: each task's time limit, e.g. 02:00:00 (#SBATCH --time)
    #[arg(long, value_name = "TIME")]
    pub time: Option<String>,
    /// with --slurm: CPUs of each task, the threads its variant runs on
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    pub cpus_per_task: usize,
    /// with --slurm: at most this many tasks at once (--array=...%M)
    #[arg(long, value_name = "M", value_parser = crate::cmd::flags::count)]
    pub max_parallel: Option<usize>,
    /// with --slurm: a file of extra #SBATCH lines (account, QoS, constraints)
    #[arg(long, value_name = "FILE")]
    pub sbatch_extra: Option<PathBuf>,
    /// with --slurm: 2-D/3-D variants write a checkpoint every STEPS steps (`5000`) or
    /// simulated time (`2ms`); a task killed at its time limit resumes from it when resubmitted
    #[arg(long, value_name = "STEPS|TIME")]
    pub checkpoint_every: Option<String>,
    /// run variant K of the sweep folder given instead of a scenario (what an array task
    /// runs): K, a list or range (0,3,5-7), or `all` (each variant not done, in turn)
    #[arg(long, value_name = "K")]
    pub variant: Option<String>,
}

impl SlurmArgs {
    /// The cluster flags are errors without --slurm.
    pub fn refuse_without_slurm(&self) -> miette::Result<()> {
        let used = [
            ("--submit", self.submit),
            ("--resubmit-failed", self.resubmit_failed),
            ("--partition", self.partition.is_some()),
            ("--time", self.time.is_some()),
            ("--max-parallel", self.max_parallel.is_some()),
            ("--sbatch-extra", self.sbatch_extra.is_some()),
            ("--cpus-per-task", self.cpus_per_task != 1),
            ("--checkpoint-every", self.checkpoint_every.is_some()),
        ];
        if let Some((flag, _)) = used.iter().find(|(_, u)| *u) {
            miette::bail!(
                help = "add --slurm to write the sweep for a Slurm job array",
                "{flag} applies to cluster sweeps (--slurm)"
            );
        }
        Ok(())
    }
}

/// `sweep status` and `sweep collect`.
#[derive(clap::Subcommand, Debug)]
pub enum Action {
    /// done / running / failed / pending of each variant of a --slurm sweep folder
    Status {
        /// the sweep folder
        dir: PathBuf,
        /// print JSON (one object per variant) instead of a table
        #[arg(long)]
        json: bool,
    },
    /// sweep.csv, the plots and the fit of a --slurm sweep folder: the files of a local sweep
    Collect {
        /// the sweep folder
        dir: PathBuf,
        /// no table on the console
        #[arg(long, short)]
        quiet: bool,
    },
}

/// Runs `status` or `collect`.
pub fn run_action(action: Action) -> miette::Result<()> {
    match action {
        Action::Status { dir, json } => {
            let (m, states, asked) = cluster::status(&dir)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&states).map_err(|e| miette::miette!("{e}"))?
                );
                return Ok(());
            }
            println!(
                "grainwave sweep status: {} variants of {}{}",
                states.len(),
                m.scenario.path,
                if asked {
                    ""
                } else {
                    " (no squeue here: from the files only)"
                }
            );
            for s in &states {
                println!(
                    "  {:>4}  {:<40}  {:<11}  {}",
                    s.index,
                    s.sets.join(" "),
                    s.state.as_str(),
                    s.note.lines().next().unwrap_or("")
                );
            }
            println!("  {}", counts(&states));
            Ok(())
        }
        Action::Collect { dir, quiet } => {
            let c = cluster::collect(&dir)?;
            if !quiet {
                println!("grainwave sweep collect: {}", counts(&c.states));
                super::print_rows(&c.rows);
                for f in &c.files {
                    println!("  wrote {}", f.display());
                }
            }
            let unfinished = c
                .states
                .iter()
                .filter(|s| !matches!(s.state, State::Done | State::Failed))
                .count();
            if unfinished > 0 {
                eprintln!(
                    "warning: {unfinished} variants have not finished: sweep.csv lists them without numbers; collect again when they have"
                );
            }
            if c.states.iter().all(|s| s.state != State::Done) {
                miette::bail!(
                    help = "grainwave sweep status DIR says why",
                    "every finished variant of {} failed",
                    dir.display()
                );
            }
            Ok(())
        }
    }
}

/// "3 done, 1 failed, ..." of the states present.
fn counts(states: &[cluster::VariantStatus]) -> String {
    let parts: Vec<String> = [
        State::Done,
        State::Failed,
        State::Running,
        State::Pending,
        State::Interrupted,
    ]
    .iter()
    .map(|st| (st, states.iter().filter(|s| s.state == *st).count()))
    .filter(|(_, n)| *n > 0)
    .map(|(st, n)| format!("{n} {}", st.as_str()))
    .collect();
    parts.join(", ")
}

/// The variants `which` names: `K`, `0,3,5-7`, or `all` (of `n`).
fn variant_list(which: &str, n: usize) -> miette::Result<Vec<usize>> {
    if which.trim() == "all" {
        return Ok((0..n).collect());
    }
    let bad = || {
        miette::miette!(
            help = "e.g. --variant 3, --variant 0,2,5-7 or --variant all",
            "--variant {which}: the sweep has {n} variants (0 to {}); give one index, a list or range, or `all`",
            n.saturating_sub(1)
        )
    };
    let mut out = Vec::new();
    for part in which.split(',') {
        let part = part.trim();
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (a.trim().parse::<usize>(), b.trim().parse::<usize>()),
            None => (part.parse::<usize>(), part.parse::<usize>()),
        };
        let (a, b) = (a.map_err(|_| bad())?, b.map_err(|_| bad())?);
        if a > b || b >= n {
            return Err(bad());
        }
        out.extend(a..=b);
    }
    Ok(out)
}

/// `grainwave sweep --variant K DIR`.
pub fn run_variants(dir: &Path, which: &str, threads: Option<usize>, quiet: bool) -> miette::Result<()> {
    let manifest = Manifest::read(dir)?;
    let list = variant_list(which, manifest.variants.len())?;
    // an array task runs on the CPUs Slurm gave it
    let threads = threads.or_else(|| {
        std::env::var("SLURM_CPUS_PER_TASK")
            .ok()
            .and_then(|s| s.parse().ok())
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| miette::miette!("cannot start threads: {e}"))?;
    let mut failed = Vec::new();
    for k in list {
        let sets = manifest.variants[k].sets.join(" ");
        if !quiet {
            eprintln!("variant {k} ({sets}) on {} threads", pool.current_num_threads());
        }
        match pool.install(|| cluster::run_variant(dir, k))? {
            Outcome::AlreadyDone(p) => {
                if !quiet {
                    println!("  {k:>4}  {sets:<40}  done already: {}", p.display())
                }
            }
            Outcome::Done(p) => {
                if !quiet {
                    println!("  {k:>4}  {sets:<40}  done: {}", p.display())
                }
            }
            Outcome::Failed(p, e) => {
                println!("  {k:>4}  {sets:<40}  FAILED: {}", e.lines().next().unwrap_or(""));
                failed.push((k, p));
            }
        }
    }
    if let Some((k, p)) = failed.first() {
        miette::bail!(
            help = "fix the cause, then rerun it (or --slurm --resubmit-failed)",
            "{} variant(s) failed; variant {k}: {}",
            failed.len(),
            p.join("failure.txt").display()
        );
    }
    Ok(())
}

/// `grainwave sweep SCENARIO --set ... --slurm --out DIR`.
pub fn write(
    args: &Args,
    scenario: &Path,
    base: &grainwave_sim::scenario::Loaded,
    fixed: &[String],
    axes: &[grainwave_sim::sweep::Axis],
    target: &Path,
) -> miette::Result<()> {
    let c = &args.cluster;
    if let Some(t) = &c.time {
        cluster::slurm::check_time(t).map_err(|m| miette::miette!("{m}"))?;
    }
    if let Some(p) = &c.partition
        && (p.is_empty() || p.contains(char::is_whitespace))
    {
        miette::bail!("--partition `{p}`: a partition name without spaces (sinfo lists them)");
    }
    if let Some(e) = &c.checkpoint_every {
        grainwave_sim::packing::restart::Every::parse(e).map_err(|m| miette::miette!("{m}"))?;
        if base.scenario.simulation.dimension == 1 {
            miette::bail!(
                "--checkpoint-every applies to 2-D/3-D sweeps; a chain variant runs in seconds and is rerun instead"
            );
        }
    }
    let extra = match &c.sbatch_extra {
        Some(f) => cluster::slurm::extra_lines(f)?,
        None => Vec::new(),
    };
    let text = std::fs::read_to_string(scenario)
        .map_err(|e| miette::miette!("cannot read {}: {e}", scenario.display()))?;
    let path = std::fs::canonicalize(scenario)
        .map_err(|e| miette::miette!("cannot resolve {}: {e}", scenario.display()))?;
    let manifest = Manifest::create(
        &path.display().to_string(),
        &text,
        fixed,
        axes,
        args.force,
        c.checkpoint_every.clone(),
        PlotRecord {
            scale: args.scale.clone(),
            against: args.against.clone(),
            reference_slopes: args.reference_slopes.clone(),
            fit_min: args.fit_min,
        },
    );
    let binary =
        std::env::current_exe().map_err(|e| miette::miette!("cannot find this grainwave binary: {e}"))?;
    let opts = SlurmOptions {
        partition: c.partition.clone(),
        time: c.time.clone(),
        cpus_per_task: c.cpus_per_task,
        max_parallel: c.max_parallel,
        extra,
        binary,
    };
    let (dir, kind) = cluster::prepare(target, &manifest, &opts, args.overwrite)?;
    let n = manifest.variants.len();
    let invalid: Vec<&cluster::manifest::Variant> =
        manifest.variants.iter().filter(|v| v.error.is_some()).collect();
    if !args.quiet {
        println!(
            "grainwave sweep --slurm: {n} variants of {} in {}{}",
            scenario.display(),
            dir.display(),
            if kind == cluster::Prepared::Existing {
                " (the same sweep was there: its results are kept)"
            } else {
                ""
            }
        );
        println!("  script: {}", dir.join(cluster::slurm::SCRIPT_FILE).display());
        for v in &invalid {
            println!(
                "  variant {} ({}) has invalid sets and will fail: {}",
                v.index,
                v.sets.join(" "),
                v.error.as_deref().unwrap_or("").lines().next().unwrap_or("")
            );
        }
    }
    if !(c.submit || c.resubmit_failed) {
        if !args.quiet {
            println!(
                "  submit: sbatch {}   (or add --submit)\n  try one here first: grainwave sweep --variant 0 {}\n  then: grainwave sweep status {}; grainwave sweep collect {}",
                dir.join(cluster::slurm::SCRIPT_FILE).display(),
                dir.display(),
                dir.display(),
                dir.display()
            );
        }
        return Ok(());
    }
    if !cluster::slurm::on_path("sbatch") {
        miette::bail!(
            help = format!(
                "submit it where Slurm is (sbatch {}), or run it here: grainwave sweep --variant all {}",
                dir.join(cluster::slurm::SCRIPT_FILE).display(),
                dir.display()
            ),
            "--submit: sbatch is not on the PATH; the sweep is written to {} (manifest.json, sweep.sbatch) but not submitted",
            dir.display()
        );
    }
    match cluster::submit(&dir, c.resubmit_failed, c.max_parallel)? {
        Submitted::Job { job_id, variants } => {
            println!(
                "submitted job {job_id}: {} variant{} ({})",
                variants.len(),
                if variants.len() == 1 { "" } else { "s" },
                cluster::slurm::array_spec(&variants, None)
            );
        }
        Submitted::Nothing => println!("nothing to submit: every variant is done, running or queued"),
        Submitted::AlreadySubmitted { jobs } => println!(
            "already submitted as job {}; nothing sent again (--resubmit-failed sends the failed and missing variants)",
            jobs.join(", ")
        ),
    }
    Ok(())
}
