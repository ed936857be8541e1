//! Editing a system's state in place, for preparation protocols: an affine deformation of
//! the particles, box and walls, and a refresh after changes made through the public fields.
use super::System;
use crate::DemError;

impl<const D: usize> System<D> {
    /// Re-evaluates everything derived from the state after the public fields (positions,
    /// velocities, walls, box) were edited: rebuilds the neighbour lists (carrying the
    /// tangential history over, not advancing it), evaluates the forces and energies, and restarts the
    /// energy ledger from the current total. The clock is kept.
    pub fn refresh(&mut self) -> Result<(), DemError> {
        self.rebuild()?;
        self.pair_map = None;
        self.wall_maps = None;
        self.compute_setup_forces();
        if let Some((i, w)) = self.totals.escaped {
            return Err(DemError::invalid(
                format!("particle {}", self.particles.tag[i]),
                format!("lies outside wall `{}`", self.walls[w].name),
            ));
        }
        self.kinetic_j = self.particles.kinetic_energy() + self.particles.rotational_energy();
        self.ledger = super::EnergyLedger {
            initial_j: self.total_energy(),
            ..Default::default()
        };
        Ok(())
    }

    /// Deforms the system affinely, x ↦ o + s∘(x − o) per axis: particle centres, the box
    /// bounds and the walls (points moved, normals turned as n ↦ n∘s⁻¹, renormalised).
    /// Radii and velocities are kept. Then [`System::refresh`].
    pub fn deform_affine(&mut self, origin: [f64; D], scale: [f64; D]) -> Result<(), DemError> {
        if scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) || origin.iter().any(|o| !o.is_finite()) {
            return Err(DemError::invalid(
                "deformation",
                format!("scale {scale:?} about {origin:?}: factors must be finite and > 0"),
            ));
        }
        for c in 0..D {
            let (o, s) = (origin[c], scale[c]);
            self.particles.pos[c]
                .iter_mut()
                .for_each(|x| *x = o + s * (*x - o));
            for b in [&mut self.simbox.lo[c], &mut self.simbox.hi[c]] {
                if b.is_finite() {
                    *b = o + s * (*b - o);
                }
            }
        }
        for w in &mut self.walls {
            for c in 0..D {
                w.point[c] = origin[c] + scale[c] * (w.point[c] - origin[c]);
                w.point0[c] = origin[c] + scale[c] * (w.point0[c] - origin[c]);
            }
            let n: [f64; D] = std::array::from_fn(|c| w.normal[c] / scale[c]);
            if let Some(n) = crate::vector::normalized(&n) {
                w.normal = n;
            }
        }
        self.refresh()
    }
}
