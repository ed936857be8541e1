//! Per-pair dispatch for systems whose pairs use different laws.
use super::{LawKernel, PairKind, hertz::HertzKernel, line_log, linear::LinearKernel};

/// Dispatches on each pair's [`PairKind`].
#[derive(Debug, Clone, Copy, Default)]
pub struct MixedKernel;

impl LawKernel for MixedKernel {
    const KIND: u8 = u8::MAX;
    const MIXED: bool = true;
    #[inline(always)]
    fn elastic(&self, kind: u8, k: f64, delta: f64) -> (f64, f64) {
        if kind == PairKind::Power32 as u8 {
            HertzKernel.elastic(kind, k, delta)
        } else if line_log::is_line_log(kind) {
            // the law is the pair's own: `elastic_in`
            (f64::NAN, f64::NAN)
        } else {
            LinearKernel.elastic(kind, k, delta)
        }
    }
    #[inline(always)]
    fn damping_scale(&self, kind: u8, delta: f64) -> f64 {
        if kind == PairKind::Power32 as u8 {
            HertzKernel.damping_scale(kind, delta)
        } else {
            LinearKernel.damping_scale(kind, delta)
        }
    }
    #[inline(always)]
    fn tangent_stiffness(&self, kind: u8, k: f64, delta: f64) -> f64 {
        if kind == PairKind::Power32 as u8 {
            HertzKernel.tangent_stiffness(kind, k, delta)
        } else {
            LinearKernel.tangent_stiffness(kind, k, delta)
        }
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
