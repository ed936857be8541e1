//! `grainwave prepare SCENARIO.toml --out state.npz`: place the particles of `[prepare]`,
//! run `[[prepare.steps]]`, write the state (CSV, `.npz` or LAMMPS data, by extension; `--out`
//! repeatable) and a report folder with `summary.json` (packing fraction, Z with and without
//! rattlers, stress, p/E*, overlap and force distributions, fabric, residual forces, every
//! step) and plots. The logic lives in `grainwave_sim::scenario::prepare` and
//! `grainwave_dem::prepare`.
use grainwave_dem::prepare::stats;
use grainwave_io::outdir::OutDir;
use grainwave_io::provenance::Provenance;
use grainwave_io::state::{self, Format};
use grainwave_sim::scenario::{self, Loaded, prepare};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `grainwave prepare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// scenario file (TOML) with [prepare]
    pub scenario: PathBuf,
    /// state file to write: .csv, .npz or .data (LAMMPS, atom_style sphere); repeatable
    #[arg(long, required = true)]
    pub out: Vec<PathBuf>,
    /// report folder (default: the first --out without its extension, e.g. state/ for state.npz)
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// override a scenario key: --set prepare.seed=3 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// replace existing outputs
    #[arg(long)]
    pub overwrite: bool,
    /// skip the plots
    #[arg(long)]
    pub no_plots: bool,
    /// no progress or summary on the console
    #[arg(long, short)]
    pub quiet: bool,
    /// threads (default: all cores); the summary says how many ran
    #[arg(long, value_parser = crate::cmd::flags::count)]
    pub threads: Option<usize>,
}

/// Runs the command.
pub fn run(args: Args) -> miette::Result<()> {
    crate::cmd::flags::use_threads(args.threads)?;
    let loaded = scenario::load(&args.scenario, &args.sets)?;
    for n in &loaded.notes {
        eprintln!("note: {n}");
    }
    for o in &args.out {
        Format::of(o)?;
        if o.exists() && !args.overwrite {
            return Err(miette::miette!(
                help = "pass --overwrite to replace it, or choose another --out",
                "{} exists",
                o.display()
            ));
        }
    }
    match loaded.scenario.simulation.dimension {
        2 => prepare_d::<2>(&args, &loaded),
        3 => prepare_d::<3>(&args, &loaded),
        _ => Err(loaded
            .error_at(
                "simulation.dimension",
                "grainwave prepare makes 2-D and 3-D packings: set simulation.dimension = 2 or 3 (chains are built by [chain])",
            )
            .into()),
    }
}

fn report_dir(args: &Args) -> PathBuf {
    args.report.clone().unwrap_or_else(|| {
        let o = &args.out[0];
        let stem = o
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "state".into());
        o.parent().unwrap_or(Path::new("")).join(stem)
    })
}

fn prepare_d<const D: usize>(args: &Args, loaded: &Loaded) -> miette::Result<()> {
    let started = Instant::now();
    let setup = loaded.packing::<D>(&loaded.base_dir())?;
    let out = OutDir::create(&report_dir(args), args.overwrite)?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new_spinner();
        b.set_style(
            ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}").expect("static template"),
        );
        b.enable_steady_tick(std::time::Duration::from_millis(200));
        b
    };
    let n_steps = loaded
        .scenario
        .prepare
        .as_ref()
        .map(|p| p.steps.len())
        .unwrap_or(0);
    let result = prepare::run_steps(loaded, &setup, setup.generated.clone(), &mut |i, kind| {
        bar.set_message(format!("step {}/{n_steps}: {kind}", i + 1));
    });
    bar.finish_and_clear();
    let (sys, report) = match result {
        Ok(r) => r,
        Err(e) => {
            let path = out.fail(&format!(
                "grainwave prepare {} failed:\n{e}",
                args.scenario.display()
            ))?;
            eprintln!("failure written to {}", path.join("failure.txt").display());
            return Err(e.into());
        }
    };
    if !sys.particles.all_finite() {
        let msg = "the prepared state has non-finite positions or velocities (unstable step): lower simulation.timestep_divisor's step or add damping";
        out.fail(msg)?;
        return Err(miette::miette!("{msg}"));
    }
    let st = stats::stats(&sys);
    let table = grainwave_sim::system_state::table(&sys);
    let mut written = Vec::new();
    for o in &args.out {
        state::write(o, &table)?;
        written.push(serde_json::json!({"path": o.display().to_string(), "format": Format::of(o)?.name()}));
    }
    let mut plots = Vec::new();
    if !args.no_plots {
        let f = grainwave_sim::packing_plots::force_distribution(&st, out.path(), "force_distribution")
            .map_err(miette::Report::new)?;
        plots.push(f.png.file_name().map(|s| s.to_string_lossy().to_string()));
        if sys.particles.len() <= 20_000 {
            let p = grainwave_sim::packing_plots::packing(&sys, out.path(), "packing")
                .map_err(miette::Report::new)?;
            plots.push(p.png.file_name().map(|s| s.to_string_lossy().to_string()));
        }
    }
    // a strain_curve step's curve travels with the packing as a CSV (read by a run's
    // [front] stress_strain)
    let curves: Vec<_> = report
        .steps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.kind == "strain_curve")
        .filter_map(|(i, s)| Some((i, state::stress_strain::StressStrain::from_report(&s.report)?)))
        .collect();
    let mut curve_files = Vec::new();
    for (i, c) in &curves {
        let stem = if curves.len() == 1 {
            "stress_strain".to_string()
        } else {
            format!("stress_strain_step{}", i + 1)
        };
        c.write(&out.file(&format!("{stem}.csv")))?;
        curve_files.push(format!("{stem}.csv"));
        if !args.no_plots {
            for s in c.plot(out.path(), &stem).map_err(miette::Report::new)? {
                plots.push(s.png.file_name().map(|s| s.to_string_lossy().to_string()));
            }
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    let summary = serde_json::json!({
        "kind": "prepare",
        "scenario": args.scenario.display().to_string(),
        "dimension": D,
        "seed": report.seed,
        "threads": rayon::current_num_threads(),
        "source": setup.source,
        "states": written,
        "steps": report.steps,
        "stats": st,
        "wall_time_s": wall_s,
        "plots": plots,
        "stress_strain": curve_files,
        "provenance": Provenance::current(),
    });
    grainwave_io::json::write_pretty(&out.file("summary.json"), &summary)?;
    grainwave_io::atomic::write(
        &out.file("scenario.resolved.toml"),
        loaded.scenario.to_toml().as_bytes(),
    )?;
    let dir = out.commit()?;
    if !args.quiet {
        println!("{}: {}", args.scenario.display(), setup.source);
        for (i, s) in report.steps.iter().enumerate() {
            println!(
                "  step {}: {:<9} φ = {:.5}  p = {:.4e} Pa",
                i + 1,
                s.kind,
                s.packing_fraction,
                s.pressure_pa
            );
        }
        println!(
            "N = {}  φ = {:.5}  Z = {:.3} ({:.3} without {} rattlers; isostatic {})  p = {:.4e} Pa (p/E* = {:.3e})  max residual/⟨f⟩ = {:.2e}",
            st.particles,
            st.packing_fraction,
            st.coordination,
            st.coordination_no_rattlers,
            st.rattlers,
            st.isostatic_coordination,
            st.pressure_pa,
            st.pressure_over_e_star,
            st.residual_ratio
        );
        for o in &args.out {
            println!("wrote {}", o.display());
        }
        println!("report {} ({wall_s:.1} s)", dir.display());
    }
    Ok(())
}
