//! Waves in packings through the CLI: sensor records in the documented layout, read by
//! `grainwave tof`; fronts; a run without a clear front; the force network against the
//! virial stress.
use serde_json::Value;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Output};

fn grainwave(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(args)
        .output()
        .expect("grainwave runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

const R: f64 = 1e-3;
const COLS: usize = 6;
const ROWS: usize = 40;

/// Glass disks on a square lattice, touching, driven from below by a piston: columns of
/// independent chains, the front a chain's shock front.
fn lattice_scenario(dir: &Path, extra: &str) -> std::path::PathBuf {
    let mut csv = String::from("x,y,r\n");
    for k in 0..ROWS {
        for c in 0..COLS {
            csv.push_str(&format!(
                "{},{},{R}\n",
                (2 * c + 1) as f64 * R,
                (2 * k + 1) as f64 * R
            ));
        }
    }
    std::fs::write(dir.join("lattice.csv"), csv).unwrap();
    let path = dir.join("lattice.toml");
    std::fs::write(
        &path,
        format!(
            r#"
[simulation]
dimension = 2
duration = 4e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "disk"
material = "glass"
radius = 1e-3
length = 2e-3

[[walls]]
name = "piston"
point = [0.0, 0.0]
normal = [0.0, -1.0]
kind = "velocity"
velocity = [0.0, 0.1]

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "lattice.csv"

[output]
vtk = false
plots = false
{extra}
"#
        ),
    )
    .unwrap();
    path
}

#[test]
fn sensor_records_have_the_documented_layout_and_tof_recovers_the_front_speed() {
    // a line of glass spheres in 3-D, the first moving at 0.1 m/s: a Nesterenko solitary
    // wave, measured by slabs, by two accelerometers and `grainwave tof`, and predicted
    let tmp = tempfile::tempdir().unwrap();
    let n = 60;
    let (near, far) = (15usize, 45usize);
    let mut csv = String::from("x,y,z,r,vx,vy,vz\n");
    for k in 0..n {
        let v = if k == 0 { 0.1 } else { 0.0 };
        csv.push_str(&format!("0,0,{},{R},0,0,{v}\n", (2 * k + 1) as f64 * R));
    }
    std::fs::write(tmp.path().join("chain.csv"), csv).unwrap();
    let sc = tmp.path().join("chain.toml");
    std::fs::write(
        &sc,
        format!(
            r#"
[simulation]
dimension = 3
duration = 6e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "sphere"
material = "glass"
radius = 1e-3

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "chain.csv"

[output]
vtk = false
plots = false

[[sensors]]
name = "near"
kind = "accelerometer"
particle = {near}
axis = [0.0, 0.0, 1.0]

[[sensors]]
name = "far"
kind = "accelerometer"
particle = {far}
axis = [0.0, 0.0, 1.0]

[[sensors]]
name = "first"
kind = "accelerometer"
particle = 0
axis = [0.0, 0.0, 1.0]
rate = 1e6

[record]
rate = 1e7
pre_samples = 200
post_samples = 4000

[front]
origin = [0.0, 0.0, 0.0]
direction = [0.0, 0.0, 1.0]
width = 2e-3
window = [0.02, 0.1]
"#
        ),
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&out);
    let records: Vec<&str> = s["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        records,
        [
            "records/record_1000000Hz.npz",
            "records/record_1000000Hz.csv",
            "records/record_10000000Hz.npz",
            "records/record_10000000Hz.csv"
        ]
    );
    // the npz holds the documented arrays, one per channel
    let f = std::fs::File::open(out.join("records/record_10000000Hz.npz")).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    let mut names: Vec<String> = (0..z.len())
        .map(|k| z.by_index(k).unwrap().name().unwrap().to_string())
        .collect();
    names.sort();
    for k in [
        "format",
        "t_s",
        "channel_0",
        "channel_1",
        "channel_names",
        "units",
        "dt_s",
        "n_pretrigger",
        "sensor_positions_m",
        "start_simulated_s",
    ] {
        assert!(
            names.contains(&format!("{k}.npy")),
            "{k}.npy missing from {names:?}"
        );
    }
    let mut units = Vec::new();
    z.by_name("units.npy").unwrap().read_to_end(&mut units).unwrap();
    // NumPy `<U` arrays hold UTF-32: compare without the zero bytes
    let units: String = String::from_utf8_lossy(&units)
        .chars()
        .filter(|&c| c != '\0')
        .collect();
    assert!(units.contains("m/s^2"), "{units}");
    // read back through the analysis reader: names, trigger, the accelerometer's samples
    let rec =
        grainwave_signal::read::read_record(&out.join("records/record_10000000Hz.npz"), &Default::default())
            .unwrap();
    assert_eq!(rec.channel_names, ["near", "far"]);
    assert_eq!(rec.dt_s, 1e-7);
    assert_eq!(rec.t_s[rec.n_pretrigger], 0.0);
    // simulated time of the trigger, not a date
    assert!(rec.start_simulated_s.is_some_and(|t| t > 0.0 && t < 6e-4));
    assert_eq!(rec.start_unix_s, None);
    // the CSV is in PicoScope's layout: names, units, a blank line, data
    let csv = std::fs::read_to_string(out.join("records/record_10000000Hz.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().take(3).collect();
    assert_eq!(lines[0], "Time,near,far");
    assert!(lines[1].starts_with("(ms),"), "{}", lines[1]);
    assert_eq!(lines[2], "");
    // the front by slabs against Nesterenko's discrete solitary wave at the measured peak
    // bead velocity (physics.md §3)
    let v_front = s["wave"]["speed_m_per_s"].as_f64().expect("a front speed");
    let v_m = s["wave"]["peak_amplitude"].as_f64().unwrap();
    let mass = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let a = grainwave_theory::nesterenko::chain_force_constant(63e9, 0.23, 2.0 * R).unwrap();
    let v_theory = grainwave_theory::nesterenko::speed_from_velocity(
        grainwave_theory::nesterenko::Constants::Discrete,
        2.0 * R,
        a,
        mass,
        v_m,
    )
    .unwrap();
    assert!(
        (v_front - v_theory).abs() < 1e-3 * v_theory,
        "front {v_front} m/s, theory {v_theory} m/s at v_m = {v_m} m/s"
    );
    // time of flight between the two accelerometers, 2R per row apart
    let distance = ((far - near) as f64 * 2.0 * R).to_string();
    for picker in ["peak", "fraction"] {
        let tof_out = tmp.path().join("tof");
        let o = grainwave(&[
            "tof",
            out.join("records/record_10000000Hz.npz").to_str().unwrap(),
            "--channels",
            "near,far",
            "--distance-m",
            &distance,
            "--sensitivity",
            "1",
            "--picker",
            picker,
            "--fraction",
            "0.5",
            "--filter",
            "none",
            "--overwrite",
            "--out",
            tof_out.to_str().unwrap(),
            "--no-plots",
            "-q",
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let t = summary(&tof_out);
        let v_tof = t["speed"]["median_m_per_s"]
            .as_f64()
            .unwrap_or_else(|| panic!("no speed in {t}"));
        // a solitary wave keeps its shape: every picker sees the slabs' speed
        assert!(
            (v_tof - v_front).abs() < 1e-4 * v_front,
            "tof ({picker}) {v_tof} m/s against the slab front {v_front} m/s"
        );
    }
}

#[test]
fn a_front_buried_in_motion_is_reported_not_fitted() {
    // a 1 µm/s piston under a lattice whose beads rattle at ~1 mm/s: every slab exceeds the
    // threshold at once, long before any wave could arrive
    let tmp = tempfile::tempdir().unwrap();
    let sc = lattice_scenario(tmp.path(), "\n[front]\nwall = \"piston\"\nwidth = 2e-3\n");
    let toml = std::fs::read_to_string(&sc)
        .unwrap()
        .replace("velocity = [0.0, 0.1]", "velocity = [0.0, 1e-6]");
    let mut seed: u64 = 12345;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-3
    };
    let csv = std::fs::read_to_string(tmp.path().join("lattice.csv")).unwrap();
    let mut noisy = String::from("x,y,r,vx,vy\n");
    for line in csv.lines().skip(1) {
        noisy.push_str(&format!("{line},{},{}\n", noise(), noise()));
    }
    std::fs::write(tmp.path().join("lattice.csv"), noisy).unwrap();
    std::fs::write(&sc, toml).unwrap();
    let out = tmp.path().join("run");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&out);
    assert!(s["wave"]["speed_m_per_s"].is_null(), "{}", s["wave"]);
    let note = s["wave"]["note"].as_str().unwrap_or_default();
    assert!(note.contains("no clear front"), "{note}");
    assert!(
        s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("no clear front")),
        "{}",
        s["warnings"]
    );
}

#[test]
fn the_force_network_sums_to_the_virial_stress() {
    // a square lattice squeezed between walls: 1 % overlaps everywhere, static by symmetry
    let tmp = tempfile::tempdir().unwrap();
    let (nx, ny) = (5, 4);
    let d = 2.0 * R * 0.99;
    let mut csv = String::from("x,y,r\n");
    for k in 0..ny {
        for c in 0..nx {
            csv.push_str(&format!(
                "{},{},{R}\n",
                (c as f64 + 0.5) * d,
                (k as f64 + 0.5) * d
            ));
        }
    }
    std::fs::write(tmp.path().join("lattice.csv"), csv).unwrap();
    let (lx, ly) = (nx as f64 * d, ny as f64 * d);
    let sc = tmp.path().join("squeeze.toml");
    std::fs::write(
        &sc,
        format!(
            r#"
[simulation]
dimension = 2
duration = 1e-5
timestep = 1e-8

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "disk"
material = "glass"
radius = 1e-3
length = 2e-3

[box]
size = [{lx}, {ly}]
walls = true

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "lattice.csv"

[[sensors]]
name = "sxx"
kind = "stress"
lo = [0.0, 0.0]
hi = [{lx}, {ly}]
axis = [1.0, 0.0]
thickness = 2e-3
rate = 1e7

[record]
trigger_level = 1e300

[output]
network = true
vtk_frames = 2
plots = false
vtk = false
"#
        ),
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    // σ_xx = (1/V) Σ f_x b_x over particle pairs, from the last frame's CSV
    let frames = std::fs::read_to_string(out.join("network/frames.csv")).unwrap();
    let last = frames.lines().count() - 2;
    let contacts = std::fs::read_to_string(out.join(format!("network/contacts_{last:05}.csv"))).unwrap();
    let mut rows = contacts.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (cfn, cnx, cbx, cj) = (col("fn"), col("nx"), col("bx"), col("j"));
    let mut sum = 0.0;
    let mut pairs = 0;
    for line in rows {
        let v: Vec<&str> = line.split(',').collect();
        if v[cj].parse::<i64>().unwrap() < 0 {
            continue;
        }
        let f: f64 = v[cfn].parse().unwrap();
        let nx_: f64 = v[cnx].parse().unwrap();
        let bx: f64 = v[cbx].parse().unwrap();
        // force on j from i is along +n (repulsive), branch from i to j
        sum += f * nx_ * bx;
        pairs += 1;
    }
    assert_eq!(pairs, (nx - 1) * ny + nx * (ny - 1));
    let volume = lx * ly * 2e-3;
    let from_csv = sum / volume;
    // the stress sensor's record, read back
    let rec =
        grainwave_signal::read::read_record(&out.join("records/record_10000000Hz.npz"), &Default::default())
            .unwrap();
    let sensor = *rec.channels[0].last().unwrap();
    assert!(from_csv > 0.0, "{from_csv}");
    assert!(
        (sensor - from_csv).abs() < 1e-6 * from_csv,
        "network {from_csv} Pa, sensor {sensor} Pa"
    );
}

#[test]
fn bad_wave_keys_name_the_key_and_what_is_valid() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 5] = [
        (
            "\n[[sensors]]\nname = \"f\"\nkind = \"wall_force\"\nwall = \"lid\"\n",
            &["sensors.0.wall", "no wall named \"lid\"", "piston"],
        ),
        (
            "\n[[sensors]]\nname = \"a\"\nkind = \"accelerometer\"\n",
            &["sensors.0", "needs `particle`"],
        ),
        (
            "\n[[sensors]]\nname = \"s\"\nkind = \"stress\"\nlo = [0.0, 0.0]\nhi = [0.0, 1.0]\n",
            &["sensors.0.hi", "exceed lo"],
        ),
        (
            "\n[front]\nwall = \"piston\"\norigin = [0.0, 0.0]\n",
            &["front.wall", "`wall` or as `origin`"],
        ),
        (
            "\n[[sensors]]\nname = \"a\"\nkind = \"accelerometer\"\nparticle = 0\n\n[record]\ntrigger_channel = \"b\"\n",
            &["record.trigger_channel", "no sensor \"b\""],
        ),
    ];
    for (k, (extra, want)) in cases.iter().enumerate() {
        let dir = tmp.path().join(k.to_string());
        std::fs::create_dir_all(&dir).unwrap();
        let sc = lattice_scenario(&dir, extra);
        let out = dir.join("run");
        let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
        // miette wraps long messages: compare on the words
        let t: String = text(&o).replace(['│', '\n'], " ");
        let t = t.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(!o.status.success(), "case {k} ran: {t}");
        for w in want.iter() {
            assert!(t.contains(w), "case {k}: `{w}` missing from\n{t}");
        }
        assert!(!out.exists(), "case {k} made an output folder");
    }
}

#[test]
fn a_sensor_body_of_its_own_mass_records_the_momentum_it_takes() {
    // an accelerometer is a body several grains wide with its own mass (`particles.list.mass`):
    // a bead of mass m at v hitting it elastically hands it ΔV = 2mv/(m + M), which is the
    // integral of the recorded acceleration — with the listed mass, not the species' one
    let tmp = tempfile::tempdir().unwrap();
    let (r_bead, r_sensor, v0, mass): (f64, f64, f64, f64) = (1e-3, 5e-3, 0.1, 2e-4);
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r_bead.powi(3);
    let sc = tmp.path().join("sensor.toml");
    let gap = 1e-5;
    std::fs::write(
        &sc,
        format!(
            r#"
[simulation]
dimension = 3
duration = 3e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "sphere"
material = "glass"
radius = {r_bead}

[contact]
model = "hertz"
tangential = "none"

[[particles.list]]
position = [0.0, 0.0, 0.0]
velocity = [{v0}, 0.0, 0.0]

[[particles.list]]
position = [{x}, 0.0, 0.0]
radius = {r_sensor}
mass = {mass}

[[sensors]]
name = "body"
kind = "accelerometer"
particle = 1
axis = [1.0, 0.0, 0.0]

[record]
rate = 1e7
pre_samples = 100
post_samples = 1500

[output]
vtk = false
plots = false
"#,
            x = r_bead + r_sensor + gap
        ),
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let rec =
        grainwave_signal::read::read_record(&out.join("records/record_10000000Hz.npz"), &Default::default())
            .unwrap();
    let dv: f64 = rec.channels[0].iter().sum::<f64>() * rec.dt_s;
    let expect = 2.0 * m * v0 / (m + mass);
    assert!(
        (dv / expect - 1.0).abs() < 0.01,
        "∫a dt = {dv} m/s, 2mv/(m+M) = {expect} m/s"
    );
    // the trigger sits at the collision, gap/v0 after the start
    let t0 = rec.start_simulated_s.unwrap();
    assert!((t0 - gap / v0).abs() < 2e-6, "trigger at {t0} s");
    // a mass that is not positive is refused with its key
    let bad = std::fs::read_to_string(&sc)
        .unwrap()
        .replace(&format!("mass = {mass}"), "mass = -1.0");
    std::fs::write(&sc, bad).unwrap();
    let o = grainwave(&[
        "run",
        sc.to_str().unwrap(),
        "--out",
        tmp.path().join("bad").to_str().unwrap(),
        "-q",
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("particles.list.1.mass"), "{}", text(&o));
}

#[test]
fn an_accelerometer_follows_the_particle_with_its_id_not_its_row() {
    // the state file's rows are (bead, body) with ids (1, 0): `particle = 0` is the body on
    // row 1, so the record holds the momentum the body takes, ΔV = 2mv/(m + M) > 0, and the
    // body's position (on row 0 it would be the bead's loss, −2Mv/(m + M))
    let tmp = tempfile::tempdir().unwrap();
    let (r_bead, r_body, v0) = (1e-3, 2e-3, 0.1);
    let x_body = r_bead + r_body + 1e-5;
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let (m, big_m) = (2500.0 * vol(r_bead), 2500.0 * vol(r_body));
    std::fs::write(
        tmp.path().join("pair.csv"),
        format!("x,y,z,r,vx,vy,vz,id\n0,0,0,{r_bead},{v0},0,0,1\n{x_body},0,0,{r_body},0,0,0,0\n"),
    )
    .unwrap();
    let sc = tmp.path().join("pair.toml");
    std::fs::write(
        &sc,
        format!(
            r#"
[simulation]
dimension = 3
duration = 3e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "sphere"
material = "glass"
radius = {r_bead}

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "pair.csv"

[[sensors]]
name = "body"
kind = "accelerometer"
particle = 0
axis = [1.0, 0.0, 0.0]

[record]
rate = 1e7
pre_samples = 100
post_samples = 1500

[output]
vtk = false
plots = false
"#
        ),
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = grainwave(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let rec =
        grainwave_signal::read::read_record(&out.join("records/record_10000000Hz.npz"), &Default::default())
            .unwrap();
    assert_eq!(rec.sensor_positions_m, vec![[x_body, 0.0, 0.0]]);
    let dv: f64 = rec.channels[0].iter().sum::<f64>() * rec.dt_s;
    let expect = 2.0 * m * v0 / (m + big_m);
    assert!(
        (dv / expect - 1.0).abs() < 0.01,
        "∫a dt = {dv} m/s, the body's 2mv/(m+M) = {expect} m/s"
    );
    // the final state keeps the rows and the ids
    let fin = grainwave_io::state::read(&out.join("state_final.csv"), 3).unwrap();
    assert_eq!(fin.id, [1, 0]);
    assert!(
        fin.vel[0][1] > 0.0 && fin.vel[0][0] < fin.vel[0][1],
        "{:?}",
        fin.vel
    );
    // an id no particle has is refused with the key and the ids there are
    let bad = std::fs::read_to_string(&sc)
        .unwrap()
        .replace("particle = 0", "particle = 2");
    std::fs::write(&sc, bad).unwrap();
    let o = grainwave(&[
        "run",
        sc.to_str().unwrap(),
        "--out",
        tmp.path().join("bad").to_str().unwrap(),
        "-q",
    ]);
    assert!(!o.status.success());
    let raw = text(&o);
    let t = raw
        .split_whitespace()
        .filter(|w| *w != "│")
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        t.contains("sensors.body.particle") && t.contains("no particle has id 2") && t.contains("0 to 1"),
        "{t}"
    );
}
