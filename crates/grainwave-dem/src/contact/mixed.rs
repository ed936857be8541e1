//! Per-pair dispatch for systems whose pairs use different laws (cylinder/sphere layers):
//! the hot-loop [`MixedKernel`], and [`PairLaw`], one contact's law as a value for everything
//! outside the force loops (time scales, contact lists, chain layouts, theory).
//!
//! The power law is never mixed (every pair of a power-law system uses it): the force loops
//! run [`super::PowerLaw`] itself.
use super::law::NormalLaw;
use super::power_law::PowerLaw;
use super::{LawKernel, PairKind, hertz::HertzKernel, line_log, linear::LinearKernel};
use crate::DemError;
use grainwave_theory::collision::Collision;

/// One contact's law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairLaw {
    /// F = kδ
    Linear,
    /// F = kδ^{3/2}
    Hertz,
    /// the pair's own logarithmic line law
    Line(line_log::LogLineContact),
    /// F = kδⁿ
    Power(PowerLaw),
}

impl PairLaw {
    /// The law of a contact of `kind` (the power law's exponent `n`; the line law `line`):
    /// a contact with a line law uses it; `None` for a line contact without one.
    pub(crate) fn of_kind(kind: u8, n: f64, line: Option<&line_log::LogLineContact>) -> Option<Self> {
        if let Some(c) = line {
            return Some(PairLaw::Line(*c));
        }
        match kind {
            k if k == PairKind::Linear as u8 => Some(PairLaw::Linear),
            k if k == PairKind::Power32 as u8 => Some(PairLaw::Hertz),
            k if k == PairKind::PowerLaw as u8 => Some(PairLaw::Power(PowerLaw { n })),
            _ => None,
        }
    }
}

macro_rules! each {
    ($self:ident, $l:ident => $e:expr) => {
        match $self {
            PairLaw::Linear => {
                let $l = &LinearKernel;
                $e
            }
            PairLaw::Hertz => {
                let $l = &HertzKernel;
                $e
            }
            PairLaw::Line(c) => {
                let $l = c;
                $e
            }
            PairLaw::Power(p) => {
                let $l = p;
                $e
            }
        }
    };
}

impl NormalLaw for PairLaw {
    fn name(&self) -> &'static str {
        each!(self, l => NormalLaw::name(l))
    }
    fn force_energy(&self, k: f64, delta: f64) -> (f64, f64) {
        each!(self, l => NormalLaw::force_energy(l, k, delta))
    }
    fn stiffness(&self, k: f64, delta: f64) -> f64 {
        each!(self, l => NormalLaw::stiffness(l, k, delta))
    }
    fn overlap_at_force(&self, k: f64, f: f64) -> f64 {
        each!(self, l => NormalLaw::overlap_at_force(l, k, f))
    }
    fn exponent(&self) -> Option<f64> {
        each!(self, l => NormalLaw::exponent(l))
    }
    fn dashpot_scale(&self, delta: f64) -> f64 {
        each!(self, l => NormalLaw::dashpot_scale(l, delta))
    }
    fn damping_alpha(&self, e: f64) -> Result<f64, DemError> {
        each!(self, l => NormalLaw::damping_alpha(l, e))
    }
    fn collision(&self, k: f64, m: f64, v: f64) -> Option<Collision> {
        each!(self, l => NormalLaw::collision(l, k, m, v))
    }
    fn collision_time_bound(&self, k: f64, m: f64, v: f64) -> Option<f64> {
        each!(self, l => NormalLaw::collision_time_bound(l, k, m, v))
    }
    fn tangential_coefficient(&self, k: f64, g: f64, e_star: f64, r_star: f64) -> f64 {
        each!(self, l => NormalLaw::tangential_coefficient(l, k, g, e_star, r_star))
    }
    fn solitary_speed_from_velocity(&self, k: f64, spacing: f64, mass: f64, v_m: f64) -> Option<f64> {
        each!(self, l => NormalLaw::solitary_speed_from_velocity(l, k, spacing, mass, v_m))
    }
    fn solitary_speed_from_force(&self, k: f64, spacing: f64, mass: f64, f_m: f64) -> Option<f64> {
        each!(self, l => NormalLaw::solitary_speed_from_force(l, k, spacing, mass, f_m))
    }
}

/// Dispatches on each pair's [`PairKind`].
#[derive(Debug, Clone, Copy, Default)]
pub struct MixedKernel;

impl LawKernel for MixedKernel {
    const KIND: u8 = u8::MAX;
    const MIXED: bool = true;
    #[inline(always)]
    fn elastic(&self, kind: u8, k: f64, delta: f64) -> (f64, f64) {
        if kind == PairKind::Power32 as u8 {
            LawKernel::elastic(&HertzKernel, kind, k, delta)
        } else if line_log::is_line_log(kind) {
            // the law is the pair's own: `elastic_in`
            (f64::NAN, f64::NAN)
        } else {
            LawKernel::elastic(&LinearKernel, kind, k, delta)
        }
    }
    #[inline(always)]
    fn damping_scale(&self, kind: u8, delta: f64) -> f64 {
        if kind == PairKind::Power32 as u8 {
            LawKernel::damping_scale(&HertzKernel, kind, delta)
        } else {
            LawKernel::damping_scale(&LinearKernel, kind, delta)
        }
    }
    #[inline(always)]
    fn tangent_stiffness(&self, kind: u8, k: f64, delta: f64) -> f64 {
        if kind == PairKind::Power32 as u8 {
            LawKernel::tangent_stiffness(&HertzKernel, kind, k, delta)
        } else {
            LawKernel::tangent_stiffness(&LinearKernel, kind, k, delta)
        }
    }
    #[inline(always)]
    fn tangential_measure(&self, kind: u8, delta: f64) -> f64 {
        if kind == PairKind::Power32 as u8 {
            LawKernel::tangential_measure(&HertzKernel, kind, delta)
        } else {
            LawKernel::tangential_measure(&LinearKernel, kind, delta)
        }
    }
    #[inline(always)]
    fn tangential_scales(&self, kind: u8) -> bool {
        kind == PairKind::Power32 as u8
    }
    #[inline(always)]
    fn elastic_in(
        &self,
        kind: u8,
        k: f64,
        delta: f64,
        line: &[Option<line_log::LogLineContact>],
        q: usize,
    ) -> (f64, f64) {
        if line_log::is_line_log(kind) {
            line_log::elastic(line, q, delta)
        } else {
            self.elastic(kind, k, delta)
        }
    }
    #[inline(always)]
    fn tangent_stiffness_in(
        &self,
        kind: u8,
        k: f64,
        delta: f64,
        line: &[Option<line_log::LogLineContact>],
        q: usize,
    ) -> f64 {
        if line_log::is_line_log(kind) {
            line_log::tangent_stiffness(line, q, delta)
        } else {
            self.tangent_stiffness(kind, k, delta)
        }
    }
}
