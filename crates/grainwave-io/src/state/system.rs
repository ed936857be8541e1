//! A [`StateTable`] from an engine [`System`]: the particles, the species table, the box
//! (open axes take the extent of the walls or particles, see
//! [`grainwave_dem::prepare::cell::Cell`]) and the time.
use super::{StateBox, StateTable};
use grainwave_dem::System;
use grainwave_dem::prepare::cell::Cell;

/// The state of `sys`, with every column (masses included, for the LAMMPS format).
pub fn table<const D: usize>(sys: &System<D>) -> StateTable {
    let p = &sys.particles;
    let n = p.len();
    let cell = Cell::of(sys);
    let b = &sys.simbox;
    let bound = |v: f64, alt: f64| if v.is_finite() { v } else { alt };
    StateTable {
        // periodic axes wrapped into the box, so that every format holds the same numbers
        pos: (0..D)
            .map(|c| p.pos[c].iter().map(|&x| b.wrap(c, x)).collect())
            .collect(),
        vel: (0..D).map(|c| p.vel[c].clone()).collect(),
        radius: p.radius.clone(),
        species: p
            .species
            .iter()
            .map(|&s| sys.species[s as usize].name.clone())
            .collect(),
        fixed: (0..n).map(|i| p.inv_mass[i] == 0.0).collect(),
        omega: match &p.rot {
            Some(r) => r
                .omega
                .iter()
                .map(|w| if w.len() == n { w.clone() } else { vec![0.0; n] })
                .collect(),
            None => Vec::new(),
        },
        types: Vec::new(),
        id: p.id.iter().map(|&k| k as u64).collect(),
        mass: p.mass.clone(),
        species_names: sys.species.iter().map(|s| s.name.clone()).collect(),
        simbox: Some(StateBox {
            lo: (0..D).map(|c| bound(b.lo[c], cell.lo[c])).collect(),
            hi: (0..D).map(|c| bound(b.hi[c], cell.hi[c])).collect(),
            periodic: Some(b.periodic.to_vec()),
        }),
        time_s: Some(sys.time),
    }
}
