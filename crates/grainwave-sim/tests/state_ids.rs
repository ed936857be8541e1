//! Particle ids through every state format and the engine: a state file read into a
//! [`System`] (which may store its particles along a Hilbert curve) and written back keeps
//! each particle's id with its own position, velocity and radius; checkpoints carry the ids;
//! bad ids are refused with the file and the line.
use grainwave_dem::System;
use grainwave_io::state::{self, StateTable};
use grainwave_sim::checkpoint::{self, CheckpointFile};
use grainwave_sim::scenario::{self, packing::to_packing};
use std::path::Path;

const R: f64 = 1e-3;

/// A 2-D scenario of glass disks that reads `file`.
fn scenario_text(file: &Path) -> String {
    format!(
        r#"
[simulation]
dimension = 2
duration = 1e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "disk"
material = "glass"
radius = {R}
length = 2e-3

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "{}"
"#,
        file.display()
    )
}

/// The system `[particles] file = file` builds.
fn system_from(file: &Path) -> System<2> {
    let l = scenario::load_str("ids.toml", &scenario_text(file), &[]).unwrap();
    let setup = to_packing::<2>(&l, Path::new(".")).unwrap();
    let mut b = setup.builder.clone();
    b.dt(1e-8);
    b.build().unwrap()
}

/// The error loading `file` into a system gives, as text.
fn load_error(file: &Path) -> String {
    text_error(&scenario_text(file))
}

/// The error a scenario gives when it is loaded (which reads its state file) and built.
fn text_error(text: &str) -> String {
    let e = match scenario::load_str("ids.toml", text, &[]) {
        Ok(l) => to_packing::<2>(&l, Path::new(".")).unwrap_err(),
        Err(e) => e,
    };
    format!("{e} {e:?}")
}

/// Particles on a square grid, 3R apart (no contacts), with distinct velocities.
fn grid(n: usize, cols: usize) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let pos = (0..n)
        .map(|k| [3.0 * R * (k % cols) as f64, 3.0 * R * (k / cols) as f64])
        .collect();
    let vel = (0..n)
        .map(|k| [1e-3 * (k as f64 + 1.0), -2e-3 * k as f64])
        .collect();
    (pos, vel)
}

fn csv_text(pos: &[[f64; 2]], vel: &[[f64; 2]], ids: Option<&[u64]>) -> String {
    let mut s = String::from(if ids.is_some() {
        "x,y,r,vx,vy,id\n"
    } else {
        "x,y,r,vx,vy\n"
    });
    for (k, (p, v)) in pos.iter().zip(vel).enumerate() {
        s.push_str(&format!("{},{},{R},{},{}", p[0], p[1], v[0], v[1]));
        if let Some(ids) = ids {
            s.push_str(&format!(",{}", ids[k]));
        }
        s.push('\n');
    }
    s
}

/// Checks that `t` holds, row by row, the particles `ids` at `pos` with velocities `vel`.
fn assert_rows(t: &StateTable, ids: &[u64], pos: &[[f64; 2]], vel: &[[f64; 2]], what: &str) {
    assert_eq!(t.id, ids, "{what}: ids");
    for (k, (p, v)) in pos.iter().zip(vel).enumerate() {
        for c in 0..2 {
            assert_eq!(t.pos[c][k], p[c], "{what}: row {k} (id {}) position", ids[k]);
            assert_eq!(t.vel[c][k], v[c], "{what}: row {k} (id {}) velocity", ids[k]);
        }
    }
}

/// Writes the state of `sys` in every format, reads each back and checks the rows.
fn assert_every_format(sys: &System<2>, dir: &Path, ids: &[u64], pos: &[[f64; 2]], vel: &[[f64; 2]]) {
    let table = grainwave_sim::system_state::table(sys);
    assert_rows(&table, ids, pos, vel, "table");
    for ext in ["csv", "npz", "data"] {
        let p = dir.join(format!("written.{ext}"));
        state::write(&p, &table).unwrap();
        let back = state::read(&p, 2).unwrap();
        assert_rows(&back, ids, pos, vel, ext);
        // and once more through a system
        let again = grainwave_sim::system_state::table(&system_from(&p));
        assert_rows(&again, ids, pos, vel, &format!("{ext} → system"));
    }
}

#[test]
fn lammps_atom_ids_30_10_20_survive_a_system() {
    let tmp = tempfile::tempdir().unwrap();
    let data = "grainwave ids test\n\n3 atoms\n1 atom types\n\n-0.01 0.02 xlo xhi\n-0.01 0.02 ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n30 1 0.002 2500 0 0 0\n10 1 0.002 2500 0.004 0 0\n20 1 0.002 2500 0.008 0 0\n\nVelocities\n\n10 0.5 0 0 0 0 0\n20 0 0.25 0 0 0 0\n30 -1 0 0 0 0 0\n";
    let file = tmp.path().join("in.data");
    std::fs::write(&file, data).unwrap();
    let sys = system_from(&file);
    let out = tmp.path().join("out.data");
    state::write(&out, &grainwave_sim::system_state::table(&sys)).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let section = |name: &str| -> Vec<Vec<String>> {
        let start = text.find(&format!("\n{name}")).unwrap();
        text[start..]
            .lines()
            .skip(3)
            .take(3)
            .map(|l| l.split_whitespace().map(String::from).collect())
            .collect()
    };
    let atoms = section("Atoms");
    let ids: Vec<&str> = atoms.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ids, ["30", "10", "20"], "{text}");
    let x: Vec<f64> = atoms.iter().map(|r| r[4].parse().unwrap()).collect();
    assert_eq!(x, [0.0, 0.004, 0.008]);
    let vel = section("Velocities");
    for (row, (id, vx, vy)) in vel
        .iter()
        .zip([("30", -1.0, 0.0), ("10", 0.5, 0.0), ("20", 0.0, 0.25)])
    {
        assert_eq!(row[0], id, "{text}");
        assert_eq!(row[1].parse::<f64>().unwrap(), vx, "{text}");
        assert_eq!(row[2].parse::<f64>().unwrap(), vy, "{text}");
    }
    // grainwave's id is the atom-ID − 1, in every other format too
    let pos = [[0.0, 0.0], [0.004, 0.0], [0.008, 0.0]];
    let v = [[-1.0, 0.0], [0.5, 0.0], [0.0, 0.25]];
    assert_every_format(&sys, tmp.path(), &[29, 9, 19], &pos, &v);
}

#[test]
fn csv_ids_7_5_9_and_npz_ids_survive_a_system() {
    let tmp = tempfile::tempdir().unwrap();
    let (pos, vel) = grid(3, 3);
    let file = tmp.path().join("in.csv");
    std::fs::write(&file, csv_text(&pos, &vel, Some(&[7, 5, 9]))).unwrap();
    let sys = system_from(&file);
    assert_every_format(&sys, tmp.path(), &[7, 5, 9], &pos, &vel);
    // an .npz with int64 ids far from the row numbers
    let ids = [1_000_000_000_000u64, 3, 40];
    let t = StateTable {
        id: ids.to_vec(),
        ..state::read(&file, 2).unwrap()
    };
    let npz = tmp.path().join("in.npz");
    state::write(&npz, &t).unwrap();
    assert_every_format(&system_from(&npz), tmp.path(), &ids, &pos, &vel);
    // files without ids: 0, 1, 2, … in file order, as before
    std::fs::write(&file, csv_text(&pos, &vel, None)).unwrap();
    assert_every_format(&system_from(&file), tmp.path(), &[0, 1, 2], &pos, &vel);
}

#[test]
fn shuffled_ids_of_a_hilbert_ordered_system_survive_every_format_and_a_checkpoint() {
    let tmp = tempfile::tempdir().unwrap();
    let n = 4200;
    let (pos, vel) = grid(n, 70);
    // a permutation of 100..100 + n, far from the row numbers
    let ids: Vec<u64> = (0..n as u64).map(|k| 100 + (k * 2741 + 17) % n as u64).collect();
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), n, "the test's ids are a permutation");
    let file = tmp.path().join("big.csv");
    std::fs::write(&file, csv_text(&pos, &vel, Some(&ids))).unwrap();
    let sys = system_from(&file);
    let p = &sys.particles;
    assert!(
        p.id.iter().enumerate().filter(|&(s, &i)| s != i as usize).count() > n / 2,
        "the engine stores ≥ 4096 particles along a Hilbert curve: the slots must be shuffled for this test"
    );
    // each slot's id goes with that slot's own particle
    for s in 0..n {
        let row = p.id[s] as usize;
        assert_eq!(p.tag[s], ids[row], "slot {s}");
        assert_eq!(p.position(s), pos[row], "slot {s}");
    }
    assert_every_format(&sys, tmp.path(), &ids, &pos, &vel);

    // a checkpoint carries the ids: restored onto a system built from the same particles
    // without ids (0..n − 1), the ids are the checkpoint's
    let cp = tmp.path().join("checkpoint.npz");
    let f = CheckpointFile {
        checkpoint: sys.checkpoint(),
        physics: Vec::new(),
        scenario: "ids.toml".into(),
        threads: 1,
        version: "test".into(),
    };
    checkpoint::write(&cp, &f).unwrap();
    let back = checkpoint::read(&cp).unwrap();
    let plain = tmp.path().join("plain.csv");
    std::fs::write(&plain, csv_text(&pos, &vel, None)).unwrap();
    let mut resumed = system_from(&plain);
    assert_eq!(
        grainwave_sim::system_state::table(&resumed).id,
        (0..n as u64).collect::<Vec<_>>()
    );
    resumed.restore(&back.checkpoint).unwrap();
    assert_rows(
        &grainwave_sim::system_state::table(&resumed),
        &ids,
        &pos,
        &vel,
        "restored checkpoint",
    );
    // and a checkpoint of an older version, without `particle_id`: the scenario's ids
    let mut old = back.checkpoint.clone();
    old.arrays.remove("particle_id");
    let mut resumed = system_from(&file);
    resumed.restore(&old).unwrap();
    assert_rows(
        &grainwave_sim::system_state::table(&resumed),
        &ids,
        &pos,
        &vel,
        "checkpoint without ids",
    );
}

#[test]
fn bad_ids_name_the_file_and_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    let (pos, vel) = grid(3, 3);
    let csv = tmp.path().join("dup.csv");
    std::fs::write(&csv, csv_text(&pos, &vel, Some(&[4, 8, 4]))).unwrap();
    let e = load_error(&csv);
    assert!(
        e.contains("dup.csv") && e.contains("line 4") && e.contains("line 2") && e.contains("unique"),
        "{e}"
    );
    let text = csv_text(&pos, &vel, Some(&[4, 8, 1])).replace(",1\n", ",-1\n");
    std::fs::write(&csv, text).unwrap();
    let e = load_error(&csv);
    assert!(
        e.contains("line 4") && e.contains("`-1`") && e.contains("from 0"),
        "{e}"
    );
    let text = csv_text(&pos, &vel, Some(&[4, 8, 1])).replace(",1\n", ",1.5\n");
    std::fs::write(&csv, text).unwrap();
    assert!(load_error(&csv).contains("line 4"));
    // .npz: negative and duplicate ids name the particle
    let npz = tmp.path().join("bad.npz");
    for (ids, want) in [
        (vec![0i64, -3, 2], "particle 1"),
        (vec![6, 2, 6], "particles 0 and 2"),
    ] {
        let mut w = grainwave_io::npz::NpzWriter::new(&npz).unwrap();
        w.add_f64("position", &[3, 2], &pos.concat()).unwrap();
        w.add_f64("radius", &[3], &[R; 3]).unwrap();
        w.add("id", &[3], &ids).unwrap();
        w.finish().unwrap();
        let e = load_error(&npz);
        assert!(
            e.contains("bad.npz") && e.contains(want) && e.contains("`id`"),
            "{e}"
        );
    }
    // LAMMPS: an atom-ID twice
    let data = tmp.path().join("dup.data");
    std::fs::write(
        &data,
        "t\n\n2 atoms\n1 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # sphere\n\n5 1 0.002 2500 0.1 0.1 0\n5 1 0.002 2500 0.5 0.5 0\n",
    )
    .unwrap();
    let e = load_error(&data);
    assert!(
        e.contains("dup.data") && e.contains("line 13") && e.contains("twice"),
        "{e}"
    );
    // a listed particle whose id the file already gives
    std::fs::write(&csv, csv_text(&pos, &vel, Some(&[4, 8, 1]))).unwrap();
    let text = format!(
        "{}\n[[particles.list]]\nposition = [0.5, 0.5]\nid = 8\n",
        scenario_text(&csv)
    );
    let e = text_error(&text);
    assert!(
        e.contains("particles.list.0.id") && e.contains("id 8 is taken") && e.contains("particle 1 of"),
        "{e}"
    );
    // listed particles without ids count on from the file's largest id
    let text = format!(
        "{}\n[[particles.list]]\nposition = [0.5, 0.5]\n\n[[particles.list]]\nposition = [0.6, 0.5]\nid = 2\n",
        scenario_text(&csv)
    );
    let l = scenario::load_str("ids.toml", &text, &[]).unwrap();
    let mut b = to_packing::<2>(&l, Path::new(".")).unwrap().builder;
    b.dt(1e-8);
    let sys = b.build().unwrap();
    assert_eq!(grainwave_sim::system_state::table(&sys).id, [4, 8, 1, 9, 2]);
}
