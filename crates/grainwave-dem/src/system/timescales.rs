//! Contact time scales of a system, for the automatic time step: the shortest binary
//! collision time at a characteristic speed over the open contacts, and the shortest period
//! 2π√(m*/k) of the closed ones (linearised at their overlap).
use super::System;
use crate::contact::NormalLaw;
use crate::contact::mixed::PairLaw;
use crate::simbox::min_image;

/// The shortest time scales [s] (`None` where no contact of that kind exists).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactTimescales {
    /// shortest binary collision time at the characteristic speed (open contacts)
    pub collision_s: Option<f64>,
    /// shortest oscillation period of a closed contact
    pub static_period_s: Option<f64>,
}

impl ContactTimescales {
    /// min(collision time, static period).
    pub fn shortest(&self) -> Option<f64> {
        match (self.collision_s, self.static_period_s) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// The contact time a step is compared with: min(collision time, half a static period).
    pub fn contact_time(&self) -> Option<f64> {
        match (self.collision_s, self.static_period_s) {
            (Some(a), Some(b)) => Some(a.min(0.5 * b)),
            (a, b) => a.or(b.map(|b| 0.5 * b)),
        }
    }
}

impl<const D: usize> System<D> {
    /// Time scales of every pair in the neighbour list and every wall candidate, with open
    /// contacts colliding at `speed` [m/s].
    pub fn contact_timescales(&self, speed: f64) -> ContactTimescales {
        let p = &self.particles;
        let list = &self.neighbors.pairs;
        let (l, il) = (
            self.simbox.periodic_lengths(),
            self.simbox.inverse_periodic_lengths(),
        );
        let laws = &self.laws;
        let (mut coll, mut per) = (f64::INFINITY, f64::INFINITY);
        // closed contacts: the period of their tangent stiffness; open ones: the law's
        // collision time bound at `speed`
        let mut see = |law: Option<PairLaw>, k: f64, m: f64, delta: f64| {
            if delta > 0.0 {
                let kt = law.map_or(f64::NAN, |l| l.stiffness(k, delta));
                per = per.min(2.0 * std::f64::consts::PI * (m / kt).sqrt());
            } else if let Some(t) = law
                .filter(|_| speed > 0.0)
                .and_then(|l| l.collision_time_bound(k, m, speed))
            {
                coll = coll.min(t);
            }
        };
        for i in 0..p.len() {
            for q in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.j[q] as usize;
                let r2: f64 = (0..D)
                    .map(|c| min_image(p.pos[c][i] - p.pos[c][j], l[c], il[c]).powi(2))
                    .sum();
                let m = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                see(
                    laws.law_in(&list.kind, q, list.line.get(q).and_then(|c| c.as_ref())),
                    list.stiffness(q, i, j, &p.radius),
                    m,
                    list.radius_sum(q, i, j, &p.radius) - r2.sqrt(),
                );
            }
        }
        for (w, wl) in self.walls.iter().zip(&self.neighbors.walls) {
            for (q, &i) in wl.i.iter().enumerate() {
                let i = i as usize;
                see(
                    laws.law_in(&wl.kind, q, wl.line.get(q).and_then(|c| c.as_ref())),
                    wl.k[q],
                    p.mass[i],
                    p.radius[i] - w.distance(&p.position(i)),
                );
            }
        }
        // any particle may reach any wall at the characteristic speed
        for w in 0..self.walls.len() {
            for i in 0..p.len() {
                let c = self.laws.wall(w, p.species[i], p.radius[i], p.mass[i]);
                if let Some(t) = c.collision_time_bound(p.mass[i], speed).filter(|_| speed > 0.0) {
                    coll = coll.min(t);
                }
            }
        }
        ContactTimescales {
            collision_s: coll.is_finite().then_some(coll),
            static_period_s: per.is_finite().then_some(per),
        }
    }
}
