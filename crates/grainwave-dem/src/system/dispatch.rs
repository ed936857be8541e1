//! Choosing the force loops: the SIMD chain kernel for 1-D chains, the generic pair loop,
//! or the frictional loop when contacts carry tangential forces; each monomorphised for the
//! law, damping and recording.
use super::System;
use crate::contact::{LawKernel, PairLaw, hertz::HertzKernel, linear::LinearKernel, mixed::MixedKernel};
use crate::forces::frictional::{self, Friction};
use crate::forces::frictional_pairs;
use crate::forces::{self, ContactRecord, ForceTotals, simd::SimdLaw};

impl<const D: usize> System<D> {
    /// True when the pair forces come from the dense kernel: 2-D/3-D, one linear or Hertz
    /// law for every pair, no friction, no dashpot, no per-contact recording (it overwrites
    /// the forces instead of accumulating them).
    pub(super) fn dense_selected(&self) -> bool {
        self.dense_possible() && matches!(self.laws.uniform_law(), Some(PairLaw::Linear | PairLaw::Hertz))
    }

    fn dense_possible(&self) -> bool {
        (D == 2 || D == 3)
            && forces::dense::AVAILABLE
            && !self.laws.needs_rotation()
            && !self.neighbors.is_chain()
            && !self.laws.is_damped()
            && self.record.is_none()
            // the dense kernel counts every pair in full (no ghosts' halves)
            && self.owned() == self.particles.len()
    }

    /// The forces of the current state outside a step (build, refresh): as
    /// `compute_forces`, but the tangential springs keep their stored force (no
    /// −k_t v_t dt increment), as LAMMPS's setup force call (`historyupdate = 0`).
    pub(super) fn compute_setup_forces(&mut self) {
        self.setup_forces = true;
        self.compute_forces();
        self.setup_forces = false;
    }

    pub(super) fn compute_forces(&mut self) {
        let simd_chain = D == 1 && self.neighbors.is_chain();
        let frictional = self.laws.needs_rotation();
        let dense = self.dense_selected();
        let p = &mut self.particles;
        if !dense {
            for c in 0..D {
                p.force[c].iter_mut().for_each(|f| *f = 0.0);
            }
        }
        if let Some(r) = p.rot.as_mut() {
            for t in r.torque.iter_mut() {
                t.iter_mut().for_each(|x| *x = 0.0);
            }
        }
        match (
            self.laws.uniform_law(),
            self.laws.is_damped(),
            self.record.is_some(),
        ) {
            (Some(PairLaw::Linear), _, _) if dense => self.dense_for(&LinearKernel),
            (Some(PairLaw::Hertz), _, _) if dense => self.dense_for(&HertzKernel),
            (Some(PairLaw::Linear), d, r) if simd_chain => self.chain_1d_with(&LinearKernel, d, r),
            (Some(PairLaw::Hertz), d, r) if simd_chain => self.chain_1d_with(&HertzKernel, d, r),
            (Some(PairLaw::Linear), d, r) => self.forces_with(&LinearKernel, d, r, frictional),
            (Some(PairLaw::Hertz), d, r) => self.forces_with(&HertzKernel, d, r, frictional),
            // the power law has no SIMD kernel (its exponent is a runtime value): the scalar
            // loops, monomorphised for it
            (Some(PairLaw::Power(law)), d, r) => self.forces_with(&law, d, r, frictional),
            // the logarithmic line law is never uniform: per pair, below
            (None | Some(PairLaw::Line(_)), d, r) => self.forces_with(&MixedKernel, d, r, frictional),
        }
    }

    fn dense_for<L: LawKernel + SimdLaw>(&mut self, law: &L) {
        let team = self.team();
        let p = &mut self.particles;
        let mut tot = ForceTotals::default();
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let lists = &mut self.neighbors;
        let (build, skin) = (lists.builds, lists.skin);
        forces::dense::pair_forces_dense::<D, L>(
            p,
            &lists.pairs,
            l,
            il,
            law,
            &mut lists.dense,
            skin,
            build,
            &team,
            &mut tot,
        );
        let mut scratch = ContactRecord::default();
        forces::wall_forces::<D, L, false, false>(
            p,
            &mut self.walls,
            &lists.walls,
            law,
            &mut Vec::new(),
            self.dt,
            &mut scratch,
            &mut tot,
        );
        self.totals = tot;
    }

    fn chain_1d_with<L: LawKernel + SimdLaw>(&mut self, law: &L, damp: bool, record: bool) {
        match (damp, record) {
            (false, false) => self.chain_1d_for::<L, false, false>(law),
            (true, false) => self.chain_1d_for::<L, true, false>(law),
            (false, true) => self.chain_1d_for::<L, false, true>(law),
            (true, true) => self.chain_1d_for::<L, true, true>(law),
        }
    }

    fn chain_1d_for<L: LawKernel + SimdLaw, const DAMP: bool, const REC: bool>(&mut self, law: &L) {
        let p = &mut self.particles;
        let mut tot = ForceTotals::default();
        let mut scratch = ContactRecord::default();
        let rec = self.record.as_mut().unwrap_or(&mut scratch);
        let lists = &mut self.neighbors;
        let (pos, vel, force) = (&p.pos[0], &p.vel[0], &mut p.force[0]);
        forces::chain_forces_1d::<L, DAMP, REC>(
            pos,
            vel,
            force,
            &lists.pairs,
            law,
            &mut lists.scratch,
            rec,
            &mut tot,
        );
        forces::wall_forces::<D, L, DAMP, REC>(
            p,
            &mut self.walls,
            &lists.walls,
            law,
            &mut self.wall_dashpot,
            self.dt,
            rec,
            &mut tot,
        );
        self.totals = tot;
    }

    fn forces_with<L: LawKernel>(&mut self, law: &L, damp: bool, record: bool, frictional: bool) {
        match (damp, record, frictional) {
            (false, false, false) => self.forces_for::<L, false, false>(law),
            (true, false, false) => self.forces_for::<L, true, false>(law),
            (false, true, false) => self.forces_for::<L, false, true>(law),
            (true, true, false) => self.forces_for::<L, true, true>(law),
            (false, false, true) => self.frictional_for::<L, false, false>(law),
            (true, false, true) => self.frictional_for::<L, true, false>(law),
            (false, true, true) => self.frictional_for::<L, false, true>(law),
            (true, true, true) => self.frictional_for::<L, true, true>(law),
        }
    }

    fn forces_for<L: LawKernel, const DAMP: bool, const REC: bool>(&mut self, law: &L) {
        let p = &mut self.particles;
        let mut tot = ForceTotals::default();
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let mut scratch = ContactRecord::default();
        let rec = self.record.as_mut().unwrap_or(&mut scratch);
        let lists = &mut self.neighbors;
        if lists.is_chain() {
            forces::chain_forces::<D, L, DAMP, REC>(p, &lists.pairs, law, &mut lists.scratch, rec, &mut tot);
        } else {
            let dash = &mut self.dashpot;
            forces::pair_forces::<D, L, DAMP, REC>(p, &lists.pairs, l, il, law, dash, self.dt, rec, &mut tot);
        }
        forces::wall_forces::<D, L, DAMP, REC>(
            p,
            &mut self.walls,
            &lists.walls,
            law,
            &mut self.wall_dashpot,
            self.dt,
            rec,
            &mut tot,
        );
        self.totals = tot;
    }

    fn frictional_for<L: LawKernel, const DAMP: bool, const REC: bool>(&mut self, law: &L) {
        let team = self.team();
        let p = &mut self.particles;
        let mut tot = ForceTotals::default();
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let mut scratch = ContactRecord::default();
        let rec = self.record.as_mut().unwrap_or(&mut scratch);
        let t = self.laws.tangential();
        let fr = Friction {
            mu: t.friction(),
            damping_ratio: match t {
                crate::contact::tangential::TangentialModel::Mindlin { damping_ratio, .. } => damping_ratio,
                _ => 0.0,
            },
            rolling: self.laws.rolling(),
            arm: self.laws.velocity_arm(),
            spring_keeps_dashpot: self.laws.damping_rule()
                == crate::contact::damping::DampingRule::LammpsTsuji,
            // outside a step the springs are not advanced (compute_setup_forces)
            dt: if self.setup_forces { 0.0 } else { self.dt },
            lanes: self.frictional_lanes,
        };
        let lists = &self.neighbors;
        let mut no_history = frictional::History::default();
        let hist = self.history.as_mut().unwrap_or(&mut no_history);
        frictional_pairs::pair_forces_frictional::<D, L, DAMP, REC>(
            &team,
            p,
            &lists.pairs,
            lists.builds,
            hist,
            &mut self.friction_ws,
            l,
            il,
            law,
            &fr,
            rec,
            &mut tot,
        );
        self.wall_history
            .resize_with(self.walls.len(), frictional::History::default);
        frictional::wall_forces_frictional::<D, L, DAMP, REC>(
            p,
            &mut self.walls,
            &lists.walls,
            &mut self.wall_history,
            law,
            &fr,
            rec,
            &mut tot,
        );
        self.totals = tot;
    }
}
