//! A [`StateTable`] from an engine [`System`]: the particles in input order with their ids,
//! the species table, the box (open axes take the extent of the walls or particles, see
//! [`grainwave_dem::prepare::cell::Cell`]) and the time.
use grainwave_dem::System;
use grainwave_dem::prepare::cell::Cell;
use grainwave_io::state::{StateBox, StateTable};

/// The state of `sys`, with every column (masses included, for the LAMMPS format).
///
/// Rows are in input order (the order the particles were read or added, whatever order the
/// engine keeps them in, e.g. along a Hilbert curve), and `id` is each particle's id, so a
/// state file read into a system and written back keeps its rows and ids.
pub fn table<const D: usize>(sys: &System<D>) -> StateTable {
    let p = &sys.particles;
    let rows = p.slots_in_input_order();
    let cell = Cell::of(sys);
    let b = &sys.simbox;
    let bound = |v: f64, alt: f64| if v.is_finite() { v } else { alt };
    let col = |v: &[f64]| -> Vec<f64> { rows.iter().map(|&i| v[i]).collect() };
    StateTable {
        // periodic axes wrapped into the box, so that every format holds the same numbers
        pos: (0..D)
            .map(|c| rows.iter().map(|&i| b.wrap(c, p.pos[c][i])).collect())
            .collect(),
        vel: (0..D).map(|c| col(&p.vel[c])).collect(),
        radius: col(&p.radius),
        species: rows
            .iter()
            .map(|&i| sys.species[p.species[i] as usize].name.clone())
            .collect(),
        fixed: rows.iter().map(|&i| p.inv_mass[i] == 0.0).collect(),
        omega: match &p.rot {
            Some(r) => r
                .omega
                .iter()
                .map(|w| {
                    if w.len() == rows.len() {
                        col(w)
                    } else {
                        vec![0.0; rows.len()]
                    }
                })
                .collect(),
            None => Vec::new(),
        },
        types: Vec::new(),
        id: rows.iter().map(|&i| p.tag[i]).collect(),
        mass: col(&p.mass),
        species_names: sys.species.iter().map(|s| s.name.clone()).collect(),
        simbox: Some(StateBox {
            lo: (0..D).map(|c| bound(b.lo[c], cell.lo[c])).collect(),
            hi: (0..D).map(|c| bound(b.hi[c], cell.hi[c])).collect(),
            periodic: Some(b.periodic.to_vec()),
        }),
        time_s: Some(sys.time),
    }
}
