//! Power-law fit `y = A·x^b` by (weighted) linear least squares in log–log space.
//!
//! `ln y = ln A + b·ln x`, weights `w_i = 1/σ_i²` with `σ_i = σ_{y,i}/y_i` (the relative
//! error of `y_i`). The parameter covariance is `(XᵀWX)⁻¹`, scaled by the reduced χ² as SciPy's
//! `curve_fit` does by default (`absolute_sigma=False`); `se(A) = A·se(ln A)`.
//!
//! The regression is the shared one of `grainwave-signal`
//! ([`grainwave_signal::fit::power_law::loglog_weighted`]); this file checks the input and
//! turns relative errors into weights.
use crate::error::{Result, VideoError};
use grainwave_signal::fit::power_law::loglog_weighted;
use serde::Serialize;

/// A fitted power law `y = prefactor · x^exponent`.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct PowerLawFit {
    /// exponent b
    pub exponent: f64,
    /// standard error of b
    pub exponent_se: f64,
    /// prefactor A
    pub prefactor: f64,
    /// standard error of A
    pub prefactor_se: f64,
    /// reduced χ² in log space (1 for an unweighted fit's own scale)
    pub reduced_chi2: f64,
    /// number of points
    pub n: usize,
    /// true when weighted by the given errors
    pub weighted: bool,
}

impl PowerLawFit {
    /// The fitted value at `x`.
    pub fn eval(&self, x: f64) -> f64 {
        self.prefactor * x.powf(self.exponent)
    }
}

/// Fits `y = A·x^b`. `y_sigma` (same length, all positive) weights the points; otherwise the
/// fit is unweighted. Needs at least 2 points with positive, finite `x` and `y`, and two
/// distinct `x`; standard errors need at least 3 points (they are 0 for 2).
pub fn fit_power_law(x: &[f64], y: &[f64], y_sigma: Option<&[f64]>) -> Result<PowerLawFit> {
    let n = x.len();
    if y.len() != n || y_sigma.is_some_and(|s| s.len() != n) {
        return Err(VideoError::invalid(
            "power-law fit: x, y and errors must have the same length",
        ));
    }
    if n < 2 {
        return Err(VideoError::invalid(format!(
            "power-law fit needs at least 2 points, got {n}"
        )));
    }
    if let Some(i) = (0..n).find(|&i| !(x[i].is_finite() && x[i] > 0.0 && y[i].is_finite() && y[i] > 0.0)) {
        return Err(VideoError::invalid(format!(
            "power-law fit: point {i} ({}, {}) is not positive and finite",
            x[i], y[i]
        )));
    }
    let weights: Option<Vec<f64>> = y_sigma.and_then(|s| {
        let w: Vec<f64> = (0..n).map(|i| (y[i] / s[i]).powi(2)).collect();
        w.iter().all(|v| v.is_finite() && *v > 0.0).then_some(w)
    });
    let f = loglog_weighted(x, y, weights.as_deref());
    if f.sxx <= 0.0 || !f.sxx.is_finite() {
        return Err(VideoError::invalid(
            "power-law fit needs at least two distinct x values",
        ));
    }
    let prefactor = f.prefactor();
    Ok(PowerLawFit {
        exponent: f.exponent,
        exponent_se: f.var_exponent.sqrt(),
        prefactor,
        prefactor_se: prefactor * f.var_ln_prefactor.sqrt(),
        reduced_chi2: if weights.is_some() { f.reduced_chi2 } else { 1.0 },
        n,
        weighted: weights.is_some(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_power_law() {
        let x: Vec<f64> = (1..8).map(|i| i as f64 * 0.4).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v.powf(1.0 / 6.0)).collect();
        let f = fit_power_law(&x, &y, None).unwrap();
        assert!((f.exponent - 1.0 / 6.0).abs() < 1e-12 && (f.prefactor - 3.0).abs() < 1e-12);
        assert!(f.exponent_se < 1e-12);
    }

    #[test]
    fn standard_error_matches_closed_form() {
        // ln y = ln x · 0.25 + residuals ±0.01 alternating: se(b) = sqrt(rss/(n-2)/sxx)
        let x = [1.0f64, 2.0, 4.0, 8.0, 16.0];
        let r = [0.01, -0.01, 0.01, -0.01, 0.01];
        let y: Vec<f64> = x.iter().zip(&r).map(|(v, e)| (0.25 * v.ln() + e).exp()).collect();
        let f = fit_power_law(&x, &y, None).unwrap();
        let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
        let m = lx.iter().sum::<f64>() / 5.0;
        let sxx: f64 = lx.iter().map(|v| (v - m).powi(2)).sum();
        let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
        let rss: f64 = (0..5)
            .map(|i| (ly[i] - f.prefactor.ln() - f.exponent * lx[i]).powi(2))
            .sum();
        assert!((f.exponent_se - (rss / 3.0 / sxx).sqrt()).abs() < 1e-12);
        // weights with equal relative errors give the same fit
        let s: Vec<f64> = y.iter().map(|v| 0.05 * v).collect();
        let g = fit_power_law(&x, &y, Some(&s)).unwrap();
        assert!((g.exponent - f.exponent).abs() < 1e-12 && (g.exponent_se - f.exponent_se).abs() < 1e-12);
        assert!(g.weighted);
    }

    #[test]
    fn bad_input() {
        assert!(fit_power_law(&[1.0], &[1.0], None).is_err());
        assert!(fit_power_law(&[1.0, -2.0], &[1.0, 2.0], None).is_err());
        assert!(fit_power_law(&[2.0, 2.0], &[1.0, 2.0], None).is_err());
        let f = fit_power_law(&[1.0, 2.0], &[1.0, 2.0], Some(&[0.0, 0.1])).unwrap();
        assert!(!f.weighted);
    }
}
