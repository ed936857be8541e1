//! A scenario is built once: loading checks it by building it, and the plan takes that build
//! (`scenario::built`).
use grainwave_sim::chain::Options;
use grainwave_sim::scenario::{self, built::builds_on_this_thread};
use std::path::Path;

fn example(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(rel)
}

#[test]
fn a_chain_is_built_once_from_load_to_plan() {
    let before = builds_on_this_thread();
    let loaded = scenario::load(&example("thesis/hertz_chain.toml"), &[]).unwrap();
    assert_eq!(builds_on_this_thread() - before, 1, "load builds it to check it");
    let plan = grainwave_sim::chain::plan(&loaded, &Options::default()).unwrap();
    assert_eq!(
        builds_on_this_thread() - before,
        1,
        "the plan takes the checked build"
    );
    assert_eq!(plan.spec.count(), 100);
    // a second plan of the same Loaded builds anew (the build was consumed), and a clone
    // carries no build
    grainwave_sim::chain::plan(&loaded, &Options::default()).unwrap();
    assert_eq!(builds_on_this_thread() - before, 2);
    let clone = loaded.clone();
    assert!(format!("{:?}", clone.built).contains("empty"));
}

#[test]
fn a_packing_is_built_once_from_load_to_plan() {
    let before = builds_on_this_thread();
    let loaded = scenario::load(&example("waves/photoelastic_cell.toml"), &[]).unwrap();
    assert_eq!(builds_on_this_thread() - before, 1);
    let plan = grainwave_sim::packing::plan::<2>(&loaded, &Options::default()).unwrap();
    assert_eq!(builds_on_this_thread() - before, 1);
    assert!(plan.steps > 0);
}

#[test]
fn the_kept_build_is_the_one_a_fresh_build_gives() {
    let loaded = scenario::load(
        &example("thesis/hertz_chain.toml"),
        &["chain.count=7".into(), "measure.window=[2,6]".into()],
    )
    .unwrap();
    let kept = loaded.chain_spec().unwrap();
    let fresh = scenario::chain::to_chain_spec(&loaded).unwrap();
    assert_eq!(format!("{kept:?}"), format!("{fresh:?}"));
}
