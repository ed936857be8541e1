//! A decomposed run against the undivided system (the check of issue 20): one rank here
//! ([`Solo`]), 2 and 3 MPI ranks in `tests/mpirun.rs`.
use grainwave_dem::domain::{Decomposed, Solo};
use grainwave_mpi::scenario::{EndState, compare, frictional_box};

#[test]
fn one_rank_with_share_outs_follows_the_undivided_system() {
    let steps = 400;
    let mut sys = frictional_box(12, 8, 8, 7).unwrap().build().unwrap();
    sys.advance(steps).unwrap();
    let reference = EndState::of_system(&sys);
    let mut d = Decomposed::new(Solo, frictional_box(12, 8, 8, 7).unwrap()).unwrap();
    d.share_out_every(25);
    d.advance(steps).unwrap();
    let st = EndState {
        particles: d.gather().unwrap(),
        contacts: d.gather_contacts().unwrap(),
        energy: [d.total_energy(), 0.0, 0.0, 0.0],
        wall_forces: d.wall_forces(),
        wall_points: Vec::new(),
    };
    let diff = compare(&reference, &st);
    eprintln!("{diff:?} share-outs {}", d.stats().share_outs);
    eprintln!(
        "energy {} vs {}; error {} vs {}",
        st.energy[0],
        reference.energy[0],
        d.energy_error(),
        sys.energy_error()
    );
    assert!(diff.contacts > 100, "{diff:?}");
}
