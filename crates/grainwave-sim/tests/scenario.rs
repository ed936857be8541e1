//! Scenario parsing: defaults, overrides, errors that name file/line/key, the key table.
use grainwave_sim::scenario::{self, keys};
use std::collections::BTreeSet;

const BASE: &str = r#"
[simulation]
duration = 0.05

[material]
young_modulus = 1.4e6
poisson_ratio = 0.4
density = 800.0

[chain]
count = 20
radius = 3e-3

[striker]
velocity = 1.0
"#;

#[test]
fn defaults_and_overrides() {
    let l = scenario::load_str(
        "s.toml",
        BASE,
        &[
            "chain.gap=-1e-4".into(),
            "contact.model=linear".into(),
            "contact.stiffness=1000".into(),
        ],
    )
    .unwrap();
    let s = &l.scenario;
    assert_eq!(s.chain.as_ref().unwrap().count, 20);
    assert!(matches!(s.chain.as_ref().unwrap().gap, scenario::schema::GapSpec::One(g) if g == -1e-4));
    assert_eq!(s.contact.model.name(), "linear");
    assert_eq!(s.measure.arrival_threshold, 0.01);
    // the resolved scenario reproduces itself
    let again = scenario::load_str("r.toml", &s.to_toml(), &[]).unwrap();
    assert_eq!(&again.scenario, s);
}

#[test]
fn unknown_key_names_line_and_key() {
    let text = BASE.replace("radius = 3e-3", "radius = 3e-3\nradiuss = 2");
    let e = scenario::load_str("s.toml", &text, &[]).unwrap_err().to_string();
    assert!(e.contains("s.toml:13"), "{e}");
    assert!(e.contains("radiuss"), "{e}");
}

#[test]
fn bad_value_names_line_and_valid_choices() {
    let text = BASE.replace("[striker]", "[contact]\nmodel = \"hook\"\n\n[striker]");
    let e = scenario::load_str("s.toml", &text, &[]).unwrap_err().to_string();
    assert!(
        e.contains("contact.model") && e.contains("\"hertz\"") && e.contains("s.toml:15"),
        "{e}"
    );
}

#[test]
fn semantic_errors_point_at_the_key() {
    let text = BASE.replace("poisson_ratio = 0.4", "poisson_ratio = 0.7");
    let e = scenario::load_str("s.toml", &text, &[]).unwrap_err().to_string();
    assert!(
        e.contains("poisson_ratio") && e.contains("s.toml:7") && e.contains("(−1, 0.5]"),
        "{e}"
    );
    let e = scenario::load_str("s.toml", BASE, &["chain.radius=-1".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set chain.radius=-1"), "{e}");
    let e = scenario::load_str("s.toml", BASE, &["measure.window=[5,2]".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("measure.window"), "{e}");
    let e = scenario::load_str("s.toml", BASE, &["measure.window=[5,40]".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("20 beads"), "{e}");
    let e = scenario::load_str(
        "s.toml",
        BASE,
        &["chain.gap=-1e-3".into(), "chain.precompression=0.1".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("precompression"), "{e}");
    let e = scenario::load_str("s.toml", BASE, &["chain.count=abc".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("--set chain.count=abc") && e.contains("chain.count"),
        "{e}"
    );
}

#[test]
fn piston_replaces_striker_with_a_note() {
    let l = scenario::load_str("s.toml", BASE, &["piston.velocity=0.1".into()]).unwrap();
    assert!(l.scenario.striker.is_none() && l.scenario.piston.is_some());
    assert!(l.notes.iter().any(|n| n.contains("[striker]")));
    let both = format!("{BASE}\n[piston]\nvelocity = 0.1\n");
    assert!(scenario::load_str("s.toml", &both, &[]).is_err());
}

#[test]
fn missing_file_names_it() {
    let e = scenario::load(std::path::Path::new("/no/such/scenario.toml"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("/no/such/scenario.toml"), "{e}");
}

#[test]
fn chain_spec_lists_and_dimers() {
    let text = BASE.replace(
        "radius = 3e-3",
        "radius = 3e-3\ndimer = { radius = 2e-3 }\ntaper = 0.99",
    );
    let l = scenario::load_str("s.toml", &text, &[]).unwrap();
    let spec = scenario::chain::to_chain_spec(&l).unwrap();
    assert!((spec.radii[1] - 2e-3).abs() < 1e-15);
    assert!((spec.radii[2] - 3e-3 * 0.99f64.powi(2)).abs() < 1e-15);
    let e = scenario::load_str("s.toml", BASE, &["chain.radius=[1e-3,2e-3]".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("one value per bead (20)"), "{e}");
    let l = scenario::load_str(
        "s.toml",
        BASE,
        &["chain.gap={ mean = 1e-4, spread = 5e-5, seed = 3 }".into()],
    )
    .unwrap();
    let a = scenario::chain::to_chain_spec(&l).unwrap();
    let b = scenario::chain::to_chain_spec(&l).unwrap();
    assert_eq!(a.gaps, b.gaps, "seeded gaps are reproducible");
    assert!(a.gaps.iter().all(|g| (*g - 1e-4).abs() <= 5e-5));
}

const FULL: &str = r#"
[simulation]
dimension = 1
integrator = "euler"
timestep = 1e-6
timestep_divisor = 100
duration = 0.01
seed = 7

[material]
young_modulus = 1.4e6
poisson_ratio = 0.4
density = 800.0

[materials.steel]
young_modulus = 2e11
poisson_ratio = 0.3
density = 7800.0

[chain]
count = 4
shape = "cylinder"
radius = [3e-3, 3e-3, 3e-3, 3e-3]
length = 3e-3
gap = { mean = 1e-4, spread = 1e-5, distribution = "normal", seed = 2 }
precompression = 0.0
left_wall = "none"
right_wall = "fixed"
material = ["material", "steel", "material", "steel"]
wall_material = "steel"
mass = [1e-4, 1e-4, 1e-4, 1e-4]
taper = 1.0
dimer = { radius = 3e-3, material = "steel", mass = 1e-4 }

[contact]
model = "linear"
stiffness = 1000.0
restitution = 0.9

[striker]
velocity = 1.0
mass = 2e-4

[measure]
window = [1, 3]
arrival_threshold = 0.02
front_level = 0.4

[output]
interval = 1e-5
frames = 100
vtk = false
vtk_frames = 10
csv = true
plots = false
profiles = [0, 1]
"#;

const FULL_2D: &str = r#"
[simulation]
dimension = 2
duration = 0.01
numerical_damping = 0.1

[materials.ps4]
young_modulus = 4e6
poisson_ratio = 0.45
density = 1050.0

[materials.steel]
young_modulus = 2e11
poisson_ratio = 0.3
density = 7800.0

[[species]]
name = "disk"
shape = "disk"
material = "ps4"
radius = 3e-3
length = 3e-3

[box]
lo = [0.0, 0.0]
size = [0.1, 0.15]
periodic = [false, false]
walls = true

[[walls]]
name = "shaker"
point = [0.0, 0.0]
normal = [0.0, -1.0]
kind = "sine"
amplitude = 1e-4
frequency = 50.0
direction = [0.0, 1.0]
material = "steel"

[[walls]]
point = [0.0, 0.0]
normal = [-1.0, 0.0]
kind = "velocity"
velocity = [0.0, 0.0]

[[walls]]
point = [0.1, 0.0]
normal = [1.0, 0.0]
kind = "profile"
profile = [[0.0, 0.0, 0.0], [1.0, -0.01, 0.0]]

[[walls]]
name = "plate"
point = [0.0, 0.15]
normal = [0.0, 1.0]
kind = "free"
mass = 0.0292
force = [0.0, -0.1]
drop_height = 0.01
drop_mass = 0.044

[[walls]]
name = "servo"
point = [0.0, 0.2]
normal = [0.0, 1.0]
kind = "servo"
target_pressure = 1000.0
area = 3e-4
gain = "auto"
alpha = 0.002
max_speed = 0.05

[[walls]]
point = [0.0, 0.2]
normal = [0.0, 1.0]
kind = "servo"
target_force = 1.0
speed = 0.0

[[walls]]
face = "x_hi"

[gravity]
vector = [0.0, -9.81]

[contact]
model = "hertz"
restitution = 0.8
tangential = "mindlin"
friction = 0.5
tangential_damping = 0.1
rolling = 0.01
rolling_omega0 = 2.0

[particles]
list = [
  { species = "disk", position = [0.05, 0.05], velocity = [0.0, 0.0], radius = 3e-3, fixed = false },
  { position = [0.06, 0.05], mass = 1e-4, id = 7 },
]
"#;

fn paths(v: &toml::Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let toml::Value::Table(t) = v {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            let key = key
                .replace("materials.steel", "materials.NAME")
                .replace("materials.ps4", "materials.NAME");
            match v {
                toml::Value::Table(_) => paths(v, &key, out),
                toml::Value::Array(a) if a.first().is_some_and(|x| x.is_table()) => {
                    for x in a {
                        paths(x, &key, out);
                    }
                }
                _ => {
                    out.insert(key);
                }
            }
        }
    }
}

/// Every `[prepare]` key (the scenario only loads: nothing runs).
const FULL_PREPARE: &str = r#"
[simulation]
dimension = 2
seed = 3

[materials.ps4]
young_modulus = 4e6
poisson_ratio = 0.45
density = 1050.0

[[species]]
name = "small"
shape = "disk"
material = "ps4"
radius = 3e-3
length = 3e-3

[[species]]
name = "large"
shape = "disk"
material = "ps4"
radius = 4.2e-3
length = 3e-3

[box]
size = [0.2, 0.2]
periodic = [true, false]
walls = true

[gravity]
vector = [0.0, -9.81]

[prepare]
seed = 7

[prepare.lattice]
kind = "square"
species = "large"
radius = 4.2e-3
spacing = 0.01
counts = [4, 2]
origin = [0.01, 0.01]
jitter = 1e-4

[prepare.mixture]
basis = "area"
count = 30
lo = [0.0, 0.05]
hi = [0.2, 0.2]
gap = 1e-5
max_attempts = 5000

[[prepare.mixture.components]]
species = "small"
radius = 3e-3
fraction = 0.7

[[prepare.mixture.components]]
species = "large"
radius_min = 4e-3
radius_max = 4.4e-3
fraction = 0.2

[[prepare.mixture.components]]
species = "small"
radius_mean = 3e-3
radius_std = 1e-4
fraction = 0.1

[[prepare.steps]]
kind = "deposit"
threshold = 1e-6
damping = 0.1
max_time = 5.0

[[prepare.steps]]
kind = "minimize"
force_tolerance = 1e-4
max_steps = 100000

[[prepare.steps]]
kind = "compress"
pressure = 100.0
walls = ["box_yhi"]
tolerance = 0.02
speed = 0.05

[[prepare.steps]]
kind = "compress"
reduced_pressure = 1e-5
deformation = "x"

[[prepare.steps]]
kind = "compress"
packing_fraction = 0.8

[[prepare.steps]]
kind = "tap"
taps = 2
speed = 0.05

[[prepare.steps]]
kind = "cycle"
cycles = 2
strain = 0.01

[[prepare.steps]]
kind = "cycle"
cycles = 2
pressure = 200.0
low_pressure = 100.0
walls = ["box_yhi"]

[[prepare.steps]]
kind = "strain_curve"
deformation = "x"
strains = [1e-5, 1e-4]

[[prepare.steps]]
kind = "strain_curve"
deformation = "y"
strain_range = [1e-6, 1e-3]
points = 4
"#;

#[test]
fn prepare_keys_are_checked_at_load() {
    let l = scenario::load_str("p.toml", FULL_PREPARE, &[]).expect("the prepare example loads");
    let setup = grainwave_sim::scenario::packing::to_packing::<2>(&l, std::path::Path::new(".")).unwrap();
    assert_eq!(setup.builder.particles().len(), 8 + 30);
    // the same seed gives the same placement; another seed another one
    let again = grainwave_sim::scenario::packing::to_packing::<2>(&l, std::path::Path::new(".")).unwrap();
    assert_eq!(again.builder.particles().pos, setup.builder.particles().pos);
    let l2 = scenario::load_str("p.toml", FULL_PREPARE, &["prepare.seed=8".into()]).unwrap();
    let other = grainwave_sim::scenario::packing::to_packing::<2>(&l2, std::path::Path::new(".")).unwrap();
    assert_ne!(other.builder.particles().pos, setup.builder.particles().pos);
    let bad = |sets: &[&str], want: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let e = scenario::load_str("p.toml", FULL_PREPARE, &sets).unwrap_err();
        let text = format!("{e:?} {e}");
        for w in want {
            assert!(text.contains(w), "{sets:?}: `{w}` not in {text}");
        }
    };
    bad(
        &["prepare.lattice.counts=[40, 2]"],
        &["prepare.lattice.counts", "outside the box"],
    );
    bad(&["prepare.lattice.kind=fcc"], &["prepare.lattice.kind", "2-D"]);
    bad(&["prepare.mixture.count=3000"], &["prepare.mixture"]);
    bad(
        &["prepare.mixture.components.1.radius=4e-3"],
        &["prepare.mixture.components.1.radius", "one of"],
    );
    bad(
        &["prepare.steps.2.walls=[\"roof\"]"],
        &["prepare.steps.2.walls", "no wall named \"roof\"", "box_yhi"],
    );
    bad(
        &["prepare.steps.3.deformation=z"],
        &["prepare.steps.3.deformation", "axis z"],
    );
    bad(&["prepare.steps.5.taps=-1"], &["taps", "usize"]);
    bad(
        &["prepare.steps.6.strain=0.7"],
        &["prepare.steps.6.strain", "(0, 0.5)"],
    );
    bad(
        &["prepare.steps.7.low_pressure=300"],
        &["prepare.steps.7.low_pressure", "below"],
    );
    bad(
        &["prepare.steps.8.deformation=isotropic"],
        &[
            "prepare.steps.8.deformation",
            "strain_curve step strains one axis",
        ],
    );
    bad(
        &["prepare.steps.8.strains=[1e-3, 1e-4]"],
        &["prepare.steps.8.strains", "entry 1", "increase"],
    );
    bad(
        &["prepare.steps.9.strain_range=[1e-3, 1e-6]"],
        &["prepare.steps.9.strain_range", "first < last"],
    );
    bad(
        &["prepare.steps.9.strains=[1e-3]"],
        &["prepare.steps.9.strain_range", "not both"],
    );
    bad(
        &["prepare.steps.4.pressure=5.0"],
        &["prepare.steps.4.pressure", "one target"],
    );
    bad(&["prepare.steps.0.kind=shake"], &["prepare.steps", "deposit"]);
    bad(
        &["prepare.mixture.components.0.species=medium"],
        &["no species named \"medium\""],
    );
}

#[test]
fn key_table_covers_the_schema() {
    let l = scenario::load_str("full.toml", FULL, &[]).expect("the full example parses");
    let mut found = BTreeSet::new();
    paths(
        &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
        "",
        &mut found,
    );
    let piston = FULL.replace(
        "[striker]\nvelocity = 1.0\nmass = 2e-4",
        "[piston]\nvelocity = 0.1",
    );
    let l = scenario::load_str("full.toml", &piston, &[]).expect("the piston variant parses");
    paths(
        &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
        "",
        &mut found,
    );
    // the power law's exponent (written only for that law)
    let power = FULL.replace(
        "model = \"linear\"\nstiffness = 1000.0",
        "model = \"power-law\"\nexponent = 2.0\nstiffness = 1000.0",
    );
    assert_ne!(power, FULL);
    let l = scenario::load_str("full.toml", &power, &[]).expect("the power-law variant parses");
    paths(
        &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
        "",
        &mut found,
    );
    let l = scenario::load_str("full2d.toml", FULL_2D, &[]).expect("the 2-D example parses");
    let text = l.scenario.to_toml();
    assert!(!text.starts_with("# could not"), "{text}");
    paths(&toml::Value::Table(text.parse().unwrap()), "", &mut found);
    // particles.file: a state file next to the scenario
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("state.csv"), "x,y,r\n0.05,0.05,0.003\n").unwrap();
    let with_file = FULL_2D.replace("[particles]\n", "[particles]\nfile = \"state.csv\"\n");
    let name = dir.path().join("s.toml");
    let with_file = with_file.replace(
        "vector = [0.0, -9.81]",
        "table = [[0.0, 0.0, -9.81], [1.0, 0.0, -17.7], [2.0, 0.0, 0.0]]",
    );
    let l = scenario::load_str(name.to_str().unwrap(), &with_file, &[]).expect("the state file loads");
    paths(
        &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
        "",
        &mut found,
    );
    for variant in [
        FULL_PREPARE.to_string(),
        FULL_PREPARE.replace("count = 30", "packing_fraction = 0.1"),
    ] {
        let l = scenario::load_str("p.toml", &variant, &[]).expect("the prepare example loads");
        paths(
            &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
            "",
            &mut found,
        );
    }
    // wave measurement: sensors of every kind, the record, a front, the network
    let waves = format!(
        "{FULL_2D}{}",
        r#"
[[sensors]]
name = "a1"
kind = "accelerometer"
particle = 0
axis = [0.0, 1.0]
rate = 2e5
sensitivity = 0.01

[[sensors]]
name = "a2"
kind = "accelerometer"
position = [0.05, 0.05]
radius = 0.01

[[sensors]]
name = "plate"
kind = "wall_force"
wall = "plate"

[[sensors]]
name = "s"
kind = "stress"
lo = [0.0, 0.0]
hi = [0.1, 0.05]
thickness = 3e-3

[record]
rate = 1e5
trigger_channel = "a2"
trigger_level = 0.1
slope = "either"
pre_samples = 100
post_samples = 1000
csv = false

[front]
wall = "shaker"
origin = [0.0, 0.0]
direction = [0.0, 1.0]
first = 0.01
width = 0.006
slabs = 10
quantity = "stress"
rate = 1e6
threshold = 0.05
method = "arrival"
window = [0.0, 0.05]
stress_strain = "auto"
"#
    )
    .replace("[simulation]\n", "[output]\nnetwork = true\n\n[simulation]\n");
    let l = scenario::load_str("waves.toml", &waves, &[]).expect("the wave sections parse");
    paths(
        &toml::Value::Table(l.scenario.to_toml().parse().unwrap()),
        "",
        &mut found,
    );
    let documented: BTreeSet<String> = keys::KEYS.iter().map(|k| k.key.to_string()).collect();
    let undocumented: Vec<_> = found.difference(&documented).collect();
    assert!(
        undocumented.is_empty(),
        "keys missing from keys.rs: {undocumented:?}"
    );
    // every documented leaf key exists in the full example (sub-keys of a table value count via their parent)
    let missing: Vec<_> = documented
        .iter()
        .filter(|k| !found.contains(*k) && !found.iter().any(|f| f.starts_with(&format!("{k}."))))
        .collect();
    assert!(
        missing.is_empty(),
        "documented keys the schema did not produce: {missing:?}"
    );
}

#[test]
fn scenario_doc_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario.md");
    let want = keys::markdown();
    if std::env::var_os("GRAINWAVE_UPDATE_DOCS").is_some() {
        std::fs::write(&path, &want).unwrap();
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        have == want,
        "docs/scenario.md is stale: run GRAINWAVE_UPDATE_DOCS=1 cargo test --release -p grainwave-sim scenario_doc"
    );
}
