//! Runs the reference scenario ([`grainwave_mpi::scenario::frictional_box`]) decomposed over
//! the ranks of `mpirun` and writes the end state (rank 0) for the tests to compare.
//!
//! `grainwave-mpi-check NX NY NZ STEPS EVERY OUT [--drop-history] [--free-piston]`: EVERY > 0
//! shares the particles out at least every EVERY steps; `--drop-history` loses the
//! contacts' history at each share-out (the tests check that this changes the result);
//! `--free-piston` makes the top wall a free plate; `--fling ID` gives particle ID a speed of
//! 1 km/s (its rank's step fails: the tests check that every rank stops); `--die RANK` makes
//! that rank exit at step 10 without a word (as a killed process); `--checkpoint PATH` writes
//! the whole state at the end as a checkpoint (rank 0, `grainwave_sim::checkpoint`);
//! `--resume PATH` continues such a checkpoint (written on any number of ranks) for STEPS
//! more steps.
//!
//! `grainwave-mpi-check --bench PACKING STEPS FRICTION`: `grainwave bench packing` decomposed
//! ([`grainwave_sim::bench_ranks::packing_ranks`]), its JSON on rank 0's stdout.
use grainwave_dem::domain::{Comm, Decomposed};
use grainwave_mpi::MpiComm;
use grainwave_mpi::scenario::{EndState, Piston, frictional_box_with};

fn main() {
    let Some(comm) = MpiComm::init() else {
        eprintln!("error: MPI was initialised already");
        std::process::exit(2);
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--bench") {
        bench(comm, &args[1..]);
        return;
    }
    let num = |k: usize| -> u64 {
        args.get(k).and_then(|s| s.parse().ok()).unwrap_or_else(|| {
            eprintln!("usage: grainwave-mpi-check NX NY NZ STEPS EVERY OUT [--drop-history] [--free-piston]");
            std::process::exit(2)
        })
    };
    let (nx, ny, nz, steps, every) = (num(0) as usize, num(1) as usize, num(2) as usize, num(3), num(4));
    let out = std::path::PathBuf::from(args.get(5).cloned().unwrap_or_default());
    let drop = args.iter().any(|a| a == "--drop-history");
    let flag = |name: &str| -> Option<u64> {
        args.iter()
            .position(|a| a == name)
            .and_then(|k| args.get(k + 1))
            .and_then(|v| v.parse().ok())
    };
    let (fling, die) = (flag("--fling"), flag("--die"));
    let path_after = |name: &str| -> Option<std::path::PathBuf> {
        args.iter()
            .position(|a| a == name)
            .and_then(|k| args.get(k + 1))
            .map(std::path::PathBuf::from)
    };
    let (write_cp, resume) = (path_after("--checkpoint"), path_after("--resume"));
    let piston = if args.iter().any(|a| a == "--free-piston") {
        Piston::Free
    } else {
        Piston::Driven
    };
    let run = || -> Result<(), String> {
        let mut b = frictional_box_with(nx, ny, nz, 7, piston).map_err(|e| e.to_string())?;
        if let Some(id) = fling {
            b.particles_mut().vel[0][id as usize] = 1000.0;
        }
        let mut d = match &resume {
            None => Decomposed::new(comm, b).map_err(|e| e.to_string())?,
            Some(path) => {
                let file = grainwave_sim::checkpoint::read(path).map_err(|e| e.to_string())?;
                let mut sys = b.clone().build().map_err(|e| e.to_string())?;
                sys.restore(&file.checkpoint).map_err(|e| e.to_string())?;
                Decomposed::resume(comm, b, sys).map_err(|e| e.to_string())?
            }
        };
        d.share_out_every(every);
        d.drop_history_at_share_out(drop);
        for s in 0..steps {
            if die == Some(d.comm().rank() as u64) && s == 10 {
                std::process::exit(9);
            }
            if let Err(e) = d.step() {
                // every rank stops at this step: each prints its message, and none exits
                // (which makes mpirun kill the others) before all have
                // one write, so that the ranks' lines do not interleave
                let line = format!("error: rank {}: {e}\n", d.comm().rank());
                let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
                d.comm().sum(&mut [0.0]);
                std::process::exit(1);
            }
        }
        if let Some(path) = &write_cp
            && let Some(sys) = d.gather_system().map_err(|e| e.to_string())?
        {
            let file = grainwave_sim::checkpoint::CheckpointFile {
                checkpoint: sys.checkpoint(),
                physics: Vec::new(),
                scenario: "grainwave-mpi-check".into(),
                threads: 1,
                version: env!("CARGO_PKG_VERSION").into(),
            };
            grainwave_sim::checkpoint::write(path, &file).map_err(|e| e.to_string())?;
        }
        let particles = d.gather();
        let contacts = d.gather_contacts();
        let l = d.ledger();
        let e = d.total_energy();
        let wall_forces = d.wall_forces();
        let wall_points = d.local().walls.iter().map(|w| w.point).collect();
        let report = d.rank_report();
        let stats = d.stats();
        let mut sum = [
            stats.migrated_in as f64,
            stats.contacts_attached as f64,
            stats.share_outs as f64,
        ];
        d.comm().sum(&mut sum);
        if let (Some(particles), Some(contacts), Some(report)) = (particles, contacts, report) {
            let st = EndState {
                particles,
                contacts,
                energy: [e, l.initial_j, l.work_in_j, l.dissipated_j],
                wall_forces,
                wall_points,
            };
            let tmp = out.with_extension("partial");
            std::fs::write(&tmp, st.to_text()).map_err(|e| format!("{}: {e}", tmp.display()))?;
            std::fs::rename(&tmp, &out).map_err(|e| format!("{}: {e}", out.display()))?;
            println!(
                "ranks {} migrated {} contacts_attached {} share_outs_per_rank {}",
                report.len(),
                sum[0],
                sum[1],
                sum[2] / report.len() as f64
            );
            for (r, x) in report.iter().enumerate() {
                println!("rank {r} owned {} ghosts {} waited_s {:.3}", x[0], x[1], x[2]);
            }
        }
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn bench(comm: MpiComm, args: &[String]) {
    let (Some(file), Some(steps), Some(mu)) = (
        args.first(),
        args.get(1).and_then(|s| s.parse().ok()),
        args.get(2).and_then(|s| s.parse().ok()),
    ) else {
        eprintln!("usage: grainwave-mpi-check --bench PACKING STEPS FRICTION");
        std::process::exit(2)
    };
    let opt = grainwave_sim::bench::PackingOptions {
        steps,
        friction: mu,
        ..Default::default()
    };
    match grainwave_sim::bench_ranks::packing_ranks(std::path::Path::new(file), &opt, comm) {
        Ok(Some(r)) => println!("{}", serde_json::to_string(&r).expect("serialisable")),
        Ok(None) => {}
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1)
        }
    }
}
