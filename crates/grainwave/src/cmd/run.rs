//! `grainwave run SCENARIO.toml`: simulate a scenario and write its run folder.
use grainwave_io::outdir::OutDir;
use grainwave_sim::chain::{
    self, Options,
    summary::{Summary, TimestepCheck},
};
use grainwave_sim::run::Plan;
use grainwave_sim::scenario;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Arguments of `grainwave run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// scenario file (TOML)
    pub scenario: PathBuf,
    /// output folder (default: runs/<scenario stem>/)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// override a scenario key: --set striker.velocity=0.1 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// replace an existing output folder
    #[arg(long)]
    pub overwrite: bool,
    /// run even if the time step exceeds a fifth of the contact time
    #[arg(long)]
    pub force: bool,
    /// rerun at half the time step and report how much the measured speed changes
    #[arg(long)]
    pub check_timestep: bool,
    /// no progress bar or summary on the console
    #[arg(long, short)]
    pub quiet: bool,
    /// threads (default: all cores); the summary says how many ran
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub threads: Option<usize>,
    /// 2-D/3-D: write checkpoint.npz into the run folder every STEPS steps (`5000`) or
    /// simulated seconds (`2e-3s`, `2ms`), and at the end
    #[arg(long, value_name = "STEPS|SECONDS")]
    pub checkpoint_every: Option<String>,
    /// 2-D/3-D: continue from a checkpoint.npz (same scenario physics; bit for bit at the
    /// same thread count); writes a new run folder
    #[arg(long, value_name = "CHECKPOINT")]
    pub resume: Option<PathBuf>,
    /// 2-D/3-D: the live page (`--serve 127.0.0.1:8051`): progress, energy, walls, sensors,
    /// front and space–time map
    #[command(flatten)]
    pub serve: crate::cmd::serve::ServeArgs,
}

fn default_out(path: &std::path::Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("runs").join(stem)
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    crate::cmd::flags::use_threads(args.threads)?;
    let loaded = scenario::load(&args.scenario, &args.sets)?;
    for n in &loaded.notes {
        eprintln!("note: {n}");
    }
    let opts = Options { force: args.force };
    if args.serve.serve.is_some() && loaded.scenario.simulation.dimension == 1 {
        miette::bail!(
            "--serve shows a 2-D/3-D run live; a chain (simulation.dimension = 1) runs in seconds: open its run folder's plots instead"
        );
    }
    // bound before the plan (which may prepare a packing for minutes): the page is there at once
    let dash = crate::cmd::serve::start(&args.serve, grainwave_dashboard::Page::Run)?;
    let plan = match Plan::new(&loaded, &opts)? {
        Plan::Packing2(plan) => return run_packing::<2>(&args, &loaded, *plan, dash),
        Plan::Packing3(plan) => return run_packing::<3>(&args, &loaded, *plan, dash),
        Plan::Chain(plan) => *plan,
    };
    if args.checkpoint_every.is_some() || args.resume.is_some() {
        miette::bail!(
            "--checkpoint-every and --resume apply to 2-D/3-D runs; a chain (simulation.dimension = 1) runs in seconds and is rerun instead"
        );
    }
    let target = args.out.clone().unwrap_or_else(|| default_out(&args.scenario));
    let out = OutDir::create(&target, args.overwrite)?;
    let bar = progress_bar(plan.steps, args.quiet);
    let result = chain::simulate(&plan, &mut |step, _| {
        bar.set_position(step);
        true
    });
    bar.finish_and_clear();
    let outcome = match result {
        Ok(o) => o,
        Err(e) => {
            use miette::Diagnostic;
            let help = e.help().map(|h| format!("\nhelp: {h}")).unwrap_or_default();
            let path = out.fail(&format!(
                "grainwave run {} failed:\n{e}{help}",
                args.scenario.display()
            ))?;
            eprintln!("failure written to {}", path.join("failure.txt").display());
            return Err(e.into());
        }
    };
    let mut summary = chain::summary::build(&outcome);
    if args.check_timestep {
        summary.timestep_check = Some(check_timestep(&plan, &summary, args.quiet)?);
    }
    if let Err(e) = chain::outputs::write(&outcome, &summary, out.path()) {
        let path = out.fail(&format!("writing the outputs failed: {e}"))?;
        eprintln!("failure written to {}", path.join("failure.txt").display());
        return Err(e.into());
    }
    let path = out.commit()?;
    if !args.quiet {
        print_summary(&summary, &path);
    }
    Ok(())
}

/// `grainwave run` for a 2-D/3-D scenario.
fn run_packing<const D: usize>(
    args: &Args,
    loaded: &scenario::Loaded,
    mut plan: grainwave_sim::packing::Plan<D>,
    dash: Option<grainwave_dashboard::Dashboard>,
) -> miette::Result<()> {
    use grainwave_sim::packing;
    use grainwave_sim::packing::restart::{Every, Resume};
    let every = args
        .checkpoint_every
        .as_deref()
        .map(Every::parse)
        .transpose()
        .map_err(|m| miette::miette!("{m}"))?;
    let resume = args.resume.as_deref().map(Resume::read).transpose()?;
    if args.check_timestep {
        eprintln!("note: --check-timestep compares wave speeds and applies to chains; ignored");
    }
    if let Some(r) = &resume {
        let warnings = r.check(&plan)?;
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        plan.warnings.extend(warnings);
    }
    packing::experiment::check(loaded, &plan)?;
    if let Some(r) = &resume {
        // the engine's own checks (particles, walls, laws, lists) before a folder exists
        r.restore(&mut packing::build(&plan)?)?;
    }
    let control = packing::experiment::Control {
        resume,
        checkpoint_every: every.map(|e| e.steps(plan.dt_s)),
        checkpoint_path: None,
    };
    let target = args.out.clone().unwrap_or_else(|| default_out(&args.scenario));
    let out = OutDir::create(&target, args.overwrite)?;
    if let (Some(every), false) = (control.checkpoint_every, args.quiet) {
        eprintln!(
            "checkpoints every {every} steps: {} while running (a killed run leaves it there), {} when done",
            out.file(packing::restart::CHECKPOINT_FILE).display(),
            out.target().join(packing::restart::CHECKPOINT_FILE).display()
        );
    }
    let mut sink = dash.as_ref().map(|d| crate::cmd::serve::HubSink(d.hub()));
    let bar = progress_bar(plan.steps, args.quiet);
    if let Some(r) = &control.resume {
        bar.set_position(r.step()?);
    }
    let result = packing::experiment::run_live(
        loaded,
        &plan,
        Some(out.path()),
        &control,
        sink.as_mut().map(|s| s as &mut dyn packing::live::LiveSink),
        &mut |step, _| {
            bar.set_position(step);
            true
        },
    );
    bar.finish_and_clear();
    // the folder is committed or failed before the page is told, so that its downloads exist
    let result: Result<_, miette::Report> = match result {
        Ok((_, summary)) => out.commit().map(|path| (summary, path)).map_err(Into::into),
        Err(e) => {
            use miette::Diagnostic;
            let help = e.help().map(|h| format!("\nhelp: {h}")).unwrap_or_default();
            let path = out.fail(&format!(
                "grainwave run {} failed:\n{e}{help}",
                args.scenario.display()
            ))?;
            eprintln!("failure written to {}", path.join("failure.txt").display());
            Err(e.into())
        }
    };
    if let Some(d) = dash {
        live_done(&d, &result);
        if let (Err(e), true) = (&result, args.serve.serve_wait) {
            // said now: with --serve-wait the command returns only at Ctrl-C
            eprintln!("{e:?}");
        }
        crate::cmd::serve::finish(&args.serve, d);
    }
    let (summary, path) = result?;
    if !args.quiet {
        println!("grainwave run: {}", summary.description);
        println!(
            "  {} steps of {:.4e} s{} = {:.4e} s simulated in {:.3} s ({:.1} M particle-steps/s on {} thread{})",
            summary.steps,
            summary.timestep_s,
            if summary.timestep_auto { " (auto)" } else { "" },
            summary.duration_s,
            summary.wall_seconds,
            summary.particle_steps_per_second / 1e6,
            summary.threads,
            if summary.threads == 1 { "" } else { "s" }
        );
        println!(
            "  energy: max relative drift {:.2e}, dissipated {:.4e} J, work in {:.4e} J",
            summary.energy.max_relative_drift, summary.energy.dissipated_j, summary.energy.work_in_j
        );
        for w in &summary.walls {
            println!(
                "  wall {:<12} {:>7}: force {:.4e} N (max {:.4e} N), moved {:.3e} m",
                w.name, w.kind, w.final_normal_force_n, w.max_normal_force_n, w.displacement_m
            );
        }
        if let Some(w) = &summary.wave {
            match w.speed_m_per_s {
                Some(v) => println!(
                    "  front ({}): {v:.5} ± {:.1e} m/s by {} over {:.3e}..{:.3e} m ({} of {} slabs)",
                    w.quantity,
                    w.speed_stderr_m_per_s.unwrap_or(0.0),
                    w.speed_method.unwrap_or(""),
                    w.window_m[0],
                    w.window_m[1],
                    w.slabs_arrived,
                    w.slabs_in_window
                ),
                None => println!("  front: none measured"),
            }
        }
        for r in &summary.records {
            println!("  record: {r}");
        }
        if let Some(r) = &summary.restart {
            if let Some(from) = r["resumed_from"].as_str() {
                println!(
                    "  resumed from {from} at step {} (t = {:.4e} s); records start there",
                    r["resumed_at_step"],
                    r["resumed_at_time_s"].as_f64().unwrap_or(0.0)
                );
            }
            if r["checkpoint"].is_object() {
                println!(
                    "  checkpoint: {} (step {})",
                    path.join(packing::restart::CHECKPOINT_FILE).display(),
                    r["checkpoint"]["at_step"]
                );
            }
        }
        for w in &summary.warnings {
            println!("  warning: {w}");
        }
        println!("  output: {}", path.display());
    }
    Ok(())
}

/// Tells the live page how the run ended, and offers the run folder's files for download.
fn live_done(
    d: &grainwave_dashboard::Dashboard,
    result: &miette::Result<(grainwave_sim::packing::summary::PackingSummary, PathBuf)>,
) {
    let (done, files) = grainwave_sim::packing::live::done_event(match result {
        Ok((s, path)) => Ok((s, Some(path.as_path()))),
        Err(e) => Err(e.to_string()),
    });
    for (name, path) in files {
        d.allow_download(&name, path);
    }
    d.hub().set("done", &done);
}

fn progress_bar(steps: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {bar:40} {pos}/{len} steps  {per_sec}  eta {eta}")
            .expect("valid template"),
    );
    bar
}

fn check_timestep(plan: &chain::Plan, summary: &Summary, quiet: bool) -> miette::Result<TimestepCheck> {
    let mut half = plan.clone();
    half.dt_s = plan.dt_s / 2.0;
    half.steps = plan.steps * 2;
    half.sample_every = plan.sample_every * 2;
    let bar = progress_bar(half.steps, quiet);
    let o = chain::simulate(&half, &mut |s, _| {
        bar.set_position(s);
        true
    })?;
    bar.finish_and_clear();
    let s2 = chain::summary::build(&o);
    let v2 = s2.wave.speed_m_per_s;
    Ok(TimestepCheck {
        half_timestep_s: half.dt_s,
        half_step_speed_m_per_s: v2,
        relative_change: match (summary.wave.speed_m_per_s, v2) {
            (Some(a), Some(b)) => Some((b / a - 1.0).abs()),
            _ => None,
        },
    })
}

fn pct(x: f64) -> String {
    format!("{:+.3} %", 100.0 * x)
}

/// The short human summary.
pub fn print_summary(s: &Summary, path: &std::path::Path) {
    println!("grainwave run: {}", s.description);
    println!(
        "  {} steps of {:.4e} s{} = {:.4e} s simulated in {:.3} s ({:.1} M particle-steps/s)",
        s.steps,
        s.timestep_s,
        if s.timestep_auto { " (auto)" } else { "" },
        s.duration_s,
        s.wall_seconds,
        s.particle_steps_per_second / 1e6
    );
    println!(
        "  energy: max relative drift {:.2e}, dissipated {:.4e} J, work in {:.4e} J",
        s.energy.max_relative_drift, s.energy.dissipated_j, s.energy.work_in_j
    );
    match s.wave.speed_m_per_s {
        Some(v) => {
            let theory = match (
                &s.wave.theory,
                s.wave.theory_speed_m_per_s,
                s.wave.relative_difference,
            ) {
                (Some(n), Some(t), Some(d)) => {
                    format!("   theory ({}): {t:.5} m/s ({})", n.replace('_', " "), pct(d))
                }
                _ => String::new(),
            };
            println!(
                "  wave speed: {v:.5} ± {:.1e} m/s over beads {}..{}{theory}",
                s.wave.speed_stderr_m_per_s.unwrap_or(0.0),
                s.wave.window[0],
                s.wave.window[1]
            );
        }
        None => println!(
            "  status: {}: the wave speed was not measured ({})",
            s.status,
            s.wave.note.as_deref().unwrap_or("no front")
        ),
    }
    if let (Some(vm), Some(fm)) = (s.wave.peak_velocity_m_per_s, s.wave.peak_force_n) {
        println!("  peak velocity {vm:.5} m/s, peak contact force {fm:.5} N");
    }
    if let (Some(d), Some(t)) = (s.contacts.first_duration_s, s.theory.contact_time_s) {
        if s.theory.gap_model_speed_m_per_s.is_some() || s.particles == 2 {
            println!(
                "  first contact: {d:.5e} s (binary theory {t:.5e} s, {})",
                pct(d / t - 1.0)
            );
        } else {
            println!(
                "  first contact: {d:.5e} s (bead 1 also pushes bead 2, so it outlasts the binary {t:.5e} s)"
            );
        }
    }
    if let Some(c) = &s.timestep_check {
        match c.relative_change {
            Some(r) => println!("  timestep check: speed changes by {:.2e} at half the step", r),
            None => println!("  timestep check: no speed to compare"),
        }
    }
    for w in &s.warnings {
        println!("  warning: {w}");
    }
    println!("  output: {}", path.display());
}
