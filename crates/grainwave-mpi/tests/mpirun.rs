//! The decomposed run on 2 and 3 real MPI ranks (`mpirun`), against the undivided system
//! (issue 20's checks): trajectories and tangential histories to round-off, the energy
//! ledger, and a history test that fails when share-outs drop the history.
//!
//! Needs `mpirun` (Debian: `openmpi-bin`); without it these tests fail with a message that
//! says what to install (they never skip).
#![cfg(feature = "mpi")]
use grainwave_mpi::scenario::{Difference, EndState, Piston, compare, frictional_box_with};
use std::process::Command;

// 25 layers along x: the slab boundaries cut through a layer, so particles change rank
const NX: usize = 25;
const NY: usize = 14;
const NZ: usize = 12;

/// One `mpirun` at a time: ranks that wait spin on their cores, and the tests run on 2.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts the check binary on `ranks` MPI ranks (one `mpirun` at a time) and returns
/// whether it succeeded, its standard output, and standard output and error together.
fn run_check<S: AsRef<std::ffi::OsStr>>(ranks: usize, args: &[S]) -> (bool, String, String) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    // Open MPI refuses root without the first two; oversubscribing lets 3 ranks share 2 cores
    let o = Command::new("mpirun")
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .env("OMPI_MCA_rmaps_base_oversubscribe", "1")
        .args(["-np", &ranks.to_string(), env!("CARGO_BIN_EXE_grainwave-mpi-check")])
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot start `mpirun` ({e}): install Open MPI (Debian: apt-get install openmpi-bin libopenmpi-dev)")
        });
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let log = format!("{out}{}", String::from_utf8_lossy(&o.stderr));
    (o.status.success(), out, log)
}

/// A fresh folder for one run's files.
fn scratch(name: &str) -> std::path::PathBuf {
    static RUN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = RUN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("grainwave-mpirun-{name}-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The check scenario (NX × NY × NZ) on `ranks` ranks for `steps` steps: its end state.
fn mpirun(ranks: usize, steps: u64, every: u64, extra: &[&str]) -> (EndState, String) {
    let dir = scratch("run");
    let out = dir.join("end.txt");
    let mut args: Vec<String> = [NX, NY, NZ].map(|n| n.to_string()).to_vec();
    args.extend([steps.to_string(), every.to_string(), out.display().to_string()]);
    args.extend(extra.iter().map(|s| s.to_string()));
    let (ok, _, log) = run_check(ranks, &args);
    assert!(ok, "mpirun -np {ranks} failed:\n{log}");
    let st = EndState::from_text(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (st, log)
}

fn reference(steps: u64) -> EndState {
    reference_with(steps, Piston::Driven)
}

fn reference_with(steps: u64, piston: Piston) -> EndState {
    let mut sys = frictional_box_with(NX, NY, NZ, 7, piston)
        .unwrap()
        .build()
        .unwrap();
    sys.advance(steps).unwrap();
    EndState::of_system(&sys)
}

fn migrated(log: &str) -> f64 {
    log.split_whitespace()
        .skip_while(|w| *w != "migrated")
        .nth(1)
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no migration count in:\n{log}"))
}

fn assert_close(d: &Difference, what: &str) {
    assert_eq!(d.particles_unmatched, 0, "{what}: {d:?}");
    assert_eq!(d.contacts_unmatched, 0, "{what}: {d:?}");
    assert!(d.contacts > 1000, "{what}: {d:?}");
    // round-off of sums taken in another order, grown over the steps: the speeds are
    // ~0.5 m/s and the spins ~500 rad/s
    assert!(d.position_m < 1e-12, "{what}: {d:?}");
    assert!(d.velocity_m_per_s < 1e-8, "{what}: {d:?}");
    assert!(d.omega_rad_per_s < 1e-5, "{what}: {d:?}");
    assert!(d.tangential_relative < 1e-8, "{what}: {d:?}");
}

#[test]
fn two_and_three_ranks_follow_the_undivided_system() {
    let steps = 1500;
    let r = reference(steps);
    for ranks in [2, 3] {
        let (st, log) = mpirun(ranks, steps, 50, &[]);
        let d = compare(&r, &st);
        eprintln!("{ranks} ranks: {d:?}\n{log}");
        assert!(migrated(&log) > 0.0, "no particle changed rank:\n{log}");
        assert_close(&d, &format!("{ranks} ranks"));
        let e = (st.energy[0] - r.energy[0]).abs() / r.energy[0].abs();
        assert!(
            e < 1e-12,
            "{ranks} ranks: total energy {} vs {}",
            st.energy[0],
            r.energy[0]
        );
    }
}

fn ledger_error(e: &[f64; 4]) -> f64 {
    (e[0] - e[1] - e[2] + e[3]).abs()
}

#[test]
fn contacts_keep_their_history_across_ranks_and_the_ledger_closes() {
    let steps = 1500;
    let r = reference(steps);
    let (kept, _) = mpirun(2, steps, 50, &[]);
    let (dropped, log) = mpirun(2, steps, 50, &["--drop-history"]);
    let (dk, dd) = (compare(&r, &kept), compare(&r, &dropped));
    eprintln!("kept {dk:?}\ndropped {dd:?}\n{log}");
    assert_close(&dk, "history kept");
    // losing the history at the share-outs must show, far beyond round-off
    assert!(
        dd.tangential_relative > 1e-3,
        "dropping the history went unnoticed: {dd:?}"
    );
    assert!(
        dd.velocity_m_per_s > 1e-6,
        "dropping the history went unnoticed: {dd:?}"
    );
    // the ledger: E − E₀ − W + D as small as on one process
    let (e1, e2) = (ledger_error(&r.energy), ledger_error(&kept.energy));
    eprintln!(
        "ledger error: one process {e1:e} J, 2 ranks {e2:e} J, of E0 = {:e} J",
        r.energy[1]
    );
    assert!(
        r.energy[3] > 0.0 && r.energy[2] != 0.0,
        "no dissipation or no work: {:?}",
        r.energy
    );
    assert!(
        e2 <= 1.01 * e1 + 1e-12 * r.energy[1].abs(),
        "ledger error {e2:e} J on 2 ranks vs {e1:e} J"
    );
    for (a, b) in r.wall_forces.iter().zip(&kept.wall_forces) {
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() <= 1e-9 * a[c].abs().max(1e-6),
                "wall forces {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn more_ranks_than_slabs_are_refused_with_the_most_the_box_allows() {
    let dir = scratch("refuse");
    let out = dir.join("end.txt");
    // 2 layers of 2.06 mm in a box of 4 spacings along each axis (8.2 mm): a halo of
    // 2·1.03 mm + skin ≈ 2.25 mm allows 3 ranks
    let args = ["2", "2", "2", "10", "0", out.to_str().unwrap()];
    let (ok, _, log) = run_check(4, &args);
    assert!(!ok, "{log}");
    assert!(
        log.contains("4 ranks cannot split the box") && log.contains("at most 3 rank"),
        "{log}"
    );
    assert!(!out.exists(), "an output was written: {log}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_free_piston_moves_under_the_push_of_every_rank() {
    let steps = 1500;
    let r = reference_with(steps, Piston::Free);
    let z0 = (NZ as f64) * grainwave_mpi::scenario::SPACING_M;
    // the plate moved, and the particles pushed it
    assert!(r.wall_points[5][2] < z0 - 1e-4, "{:?}", r.wall_points[5]);
    assert!(r.wall_forces[5][2] > 0.0, "{:?}", r.wall_forces[5]);
    for ranks in [2, 3] {
        let (st, log) = mpirun(ranks, steps, 50, &["--free-piston"]);
        let d = compare(&r, &st);
        eprintln!(
            "{ranks} ranks, free piston: {d:?}, plate at {:?} vs {:?}\n{log}",
            st.wall_points[5], r.wall_points[5]
        );
        assert_close(&d, &format!("{ranks} ranks, free piston"));
        assert!(
            (st.wall_points[5][2] - r.wall_points[5][2]).abs() < 1e-12,
            "{:?} vs {:?}",
            st.wall_points[5],
            r.wall_points[5]
        );
        let f = (st.wall_forces[5][2] - r.wall_forces[5][2]).abs();
        assert!(
            f <= 1e-9 * r.wall_forces[5][2].abs(),
            "{:?} vs {:?}",
            st.wall_forces[5],
            r.wall_forces[5]
        );
        let (e1, e2) = (ledger_error(&r.energy), ledger_error(&st.energy));
        assert!(
            e2 <= 1.01 * e1 + 1e-12 * r.energy[1].abs(),
            "ledger error {e2:e} J vs {e1:e} J"
        );
    }
}

/// `grainwave bench packing`'s system decomposed over 2 ranks: the kinetic and elastic
/// energies of the undivided run (frictional, periodic in every axis: the ghosts include the
/// periodic images).
#[test]
fn the_packing_benchmark_on_two_ranks_gives_the_undivided_energies() {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/packing/packing.csv");
    let opt = grainwave_sim::bench::PackingOptions {
        steps: 20,
        friction: 0.5,
        ..Default::default()
    };
    let one = grainwave_sim::bench::packing(&file, &opt).unwrap();
    let args = ["--bench", file.to_str().unwrap(), "20", "0.5"];
    let (ok, out, log) = run_check(2, &args);
    assert!(ok, "{log}");
    let r: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let num = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
    assert_eq!(r["ranks"], 2);
    assert_eq!(r["particles"], 108_000);
    let ghosts: f64 = r["rank_ghosts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g.as_f64().unwrap())
        .sum();
    assert!(ghosts > 1000.0, "{r}");
    for (k, v) in [
        ("kinetic_energy_j", one.kinetic_energy_j),
        ("rotational_energy_j", one.rotational_energy_j),
        ("elastic_energy_j", one.elastic_energy_j),
    ] {
        assert!(
            (num(k) - v).abs() <= 1e-12 * v.abs(),
            "{k}: {} on 2 ranks vs {v}",
            num(k)
        );
    }
    assert!(num("relative_energy_error") < 1e-5, "{r}");
}

/// Runs the check binary and returns (success, output, whether the end state was written).
fn mpirun_raw(ranks: usize, extra: &[&str]) -> (bool, String, bool) {
    let dir = scratch("raw");
    let out = dir.join("end.txt");
    let mut args = vec!["25", "14", "12", "50", "0", out.to_str().unwrap()];
    args.extend(extra);
    let (ok, _, log) = run_check(ranks, &args);
    let written = out.exists() || out.with_extension("partial").exists();
    std::fs::remove_dir_all(&dir).ok();
    (ok, log, written)
}

#[test]
fn a_failing_rank_stops_every_rank_and_nothing_is_written() {
    // particle 24 ends the first row along x (x ≈ 0.98 L): rank 1 owns it and fails at the
    // first step
    let (ok, log, written) = mpirun_raw(2, &["--fling", "24"]);
    assert!(!ok, "{log}");
    assert!(!written, "{log}");
    assert!(
        log.contains("rank 1: particle 24 moved"),
        "the failing rank's own message: {log}"
    );
    assert!(
        log.contains("rank 0:") && log.contains("rank 1 stopped with an error at step 1"),
        "{log}"
    );
}

#[test]
fn a_rank_that_dies_stops_the_others_and_nothing_is_written() {
    let (ok, log, written) = mpirun_raw(2, &["--die", "1"]);
    assert!(!ok, "{log}");
    assert!(!written, "{log}");
}

/// Checkpoints written on 2 ranks restore on 3 ranks and on one process with the same bits,
/// and continue as the undivided run; a checkpoint of another box is refused.
#[test]
fn checkpoints_move_between_rank_counts() {
    let dir = std::env::temp_dir().join(format!("grainwave-mpirun-cp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cp = dir.join("cp.npz");
    let cps = cp.to_str().unwrap();
    let (at_700, _) = mpirun(2, 700, 50, &["--checkpoint", cps]);
    assert!(cp.exists());
    // on 3 ranks, no step: the restored state is the written one, bit for bit
    let (restored, log) = mpirun(3, 0, 50, &["--resume", cps]);
    assert_eq!(restored.particles, at_700.particles, "{log}");
    assert_eq!(restored.contacts, at_700.contacts, "{log}");
    // on one process
    let file = grainwave_sim::checkpoint::read(&cp).unwrap();
    let mut sys = frictional_box_with(NX, NY, NZ, 7, Piston::Driven)
        .unwrap()
        .build()
        .unwrap();
    sys.restore(&file.checkpoint).unwrap();
    let one = EndState::of_system(&sys);
    assert_eq!(one.particles, at_700.particles);
    assert_eq!(one.contacts, at_700.contacts);
    // and on: 800 more steps on 3 ranks and on one process follow the undivided 1,500 steps
    let r = reference(1500);
    let (st, log) = mpirun(3, 800, 50, &["--resume", cps]);
    assert_close(&compare(&r, &st), &format!("resumed on 3 ranks\n{log}"));
    sys.advance(800).unwrap();
    assert_close(&compare(&r, &EndState::of_system(&sys)), "resumed on one process");
    let (e1, e2) = (ledger_error(&r.energy), ledger_error(&st.energy));
    assert!(
        e2 <= 1.01 * e1 + 1e-12 * r.energy[1].abs(),
        "ledger error {e2:e} J vs {e1:e} J after resuming"
    );
    // another scenario's checkpoint: refused with the reason
    let mut other = frictional_box_with(NX - 1, NY, NZ, 7, Piston::Driven)
        .unwrap()
        .build()
        .unwrap();
    let e = other.restore(&file.checkpoint).unwrap_err().to_string();
    assert!(e.contains("checkpoint"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
