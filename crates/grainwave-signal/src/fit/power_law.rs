//! Power laws `v = k·a^b`:
//! - fixed exponent (b = 1/6 for Hertzian contacts, Nesterenko's `V ∝ F^{1/6}`): linear
//!   least squares in k, `k = Σ v·g / Σ g²` with `g = a^b`, `se(k) = √(s²/Σg²)`;
//! - free exponent: Levenberg–Marquardt on (k, b) from the log–log regression, standard
//!   errors from `s²·(JᵀJ)⁻¹`, Student-t intervals;
//! - the (weighted) log–log regression itself, [`loglog_weighted`], with standard errors
//!   scaled by the reduced χ² as SciPy's `curve_fit` (also the fit of `grainwave-video`).
use super::stats::{Model2, fit2, param, r_squared};
use super::{FitInput, FitResult};

/// Fits `v = k·a^b` with b fixed.
pub fn fit_fixed(inp: &FitInput, b: f64) -> Result<FitResult, String> {
    let n = inp.v.len();
    if n == 0 {
        return Err("no points".into());
    }
    let g: Vec<f64> = inp.a.iter().map(|a| a.powf(b)).collect();
    let sgg: f64 = g.iter().map(|x| x * x).sum();
    let k = g.iter().zip(inp.v).map(|(g, v)| g * v).sum::<f64>() / sgg;
    let residuals: Vec<f64> = inp.v.iter().zip(&g).map(|(v, g)| v - k * g).collect();
    let se = (n > 1).then(|| {
        let s2 = residuals.iter().map(|r| r * r).sum::<f64>() / (n - 1) as f64;
        (s2 / sgg).sqrt()
    });
    Ok(FitResult::new(
        "power_law_fixed",
        &format!("v = k·a^{b:.6}"),
        inp,
        vec![
            param(
                "k",
                &format!("m/s per ({})^{b:.4}", inp.amplitude_unit),
                k,
                se,
                inp.confidence,
                n.saturating_sub(1),
            ),
            param("b", "", b, None, inp.confidence, 0),
        ],
        r_squared(inp.v, &residuals),
        residuals,
        true,
        None,
    ))
}

struct Pow;

impl Model2 for Pow {
    fn eval(&self, a: f64, p: &[f64; 2]) -> (f64, [f64; 2]) {
        let g = a.powf(p[1]);
        (p[0] * g, [g, p[0] * g * a.ln()])
    }
}

/// Ordinary least squares of ln v on ln a: (prefactor, exponent) ([`loglog_weighted`]
/// with equal weights); `None` when all amplitudes are equal.
pub fn loglog(a: &[f64], v: &[f64]) -> Option<(f64, f64)> {
    let f = loglog_weighted(a, v, None);
    if f.sxx <= 0.0 {
        return None;
    }
    Some((f.prefactor(), f.exponent))
}

/// Fits `v = k·a^b` with b free.
pub fn fit_free(inp: &FitInput) -> Result<FitResult, String> {
    let n = inp.v.len();
    if n < 3 {
        return Err(format!("{n} points; at least 3 needed for two parameters"));
    }
    let (k0, b0) = loglog(inp.a, inp.v).ok_or("all amplitudes are equal")?;
    let f = fit2(&Pow, inp.a, inp.v, [k0, b0]).ok_or("the fit diverged")?;
    let dof = n - 2;
    let msg = (!f.converged).then(|| "the minimiser did not report convergence".to_string());
    Ok(FitResult::new(
        "power_law",
        "v = k·a^b",
        inp,
        vec![
            param(
                "k",
                &format!("m/s per ({})^b", inp.amplitude_unit),
                f.p[0],
                f.se.map(|s| s[0]),
                inp.confidence,
                dof,
            ),
            param("b", "", f.p[1], f.se.map(|s| s[1]), inp.confidence, dof),
        ],
        r_squared(inp.v, &f.residuals),
        f.residuals,
        f.converged,
        msg,
    ))
}

/// A (weighted) straight line `ln y = ln A + b·ln x` fitted by linear least squares in
/// log–log space ([`loglog_weighted`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogLogFit {
    /// ln A
    pub ln_prefactor: f64,
    /// b
    pub exponent: f64,
    /// Σwᵢ(ln xᵢ − x̄)², with x̄ = Σwᵢ ln xᵢ / Σwᵢ; the fit is only defined when it is
    /// positive and finite (at least two distinct x)
    pub sxx: f64,
    /// reduced χ² = Σwᵢ(ln yᵢ − ln A − b·ln xᵢ)²/(n − 2); 0 for n ≤ 2
    pub reduced_chi2: f64,
    /// variance of b, `χ²_red / sxx`
    pub var_exponent: f64,
    /// variance of ln A, `χ²_red·(1/Σwᵢ + x̄²/sxx)`
    pub var_ln_prefactor: f64,
}

impl LogLogFit {
    /// The prefactor A = exp(ln A).
    pub fn prefactor(&self) -> f64 {
        self.ln_prefactor.exp()
    }
}

/// Weighted least squares of `ln y` on `ln x` with weights `w` (all 1 when `None`).
///
/// `b = Σwᵢ(ln xᵢ − x̄)(ln yᵢ − ȳ) / Σwᵢ(ln xᵢ − x̄)²`, `ln A = ȳ − b·x̄` (weighted means).
/// The parameter covariance is `(XᵀWX)⁻¹` scaled by the reduced χ², as SciPy's `curve_fit`
/// does by default (`absolute_sigma=False`): for the centred design `var(b) = χ²_red/sxx`,
/// `var(ln A) = χ²_red·(1/Σw + x̄²/sxx)`. With relative errors σᵢ = σ_{y,i}/yᵢ of y the
/// weights are `wᵢ = 1/σᵢ²`. Nothing is checked here: `sxx` tells whether the line is
/// defined.
pub fn loglog_weighted(x: &[f64], y: &[f64], w: Option<&[f64]>) -> LogLogFit {
    let n = x.len();
    let wt = |i: usize| w.map_or(1.0, |w| w[i]);
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let sw: f64 = (0..n).map(wt).sum();
    let mx = (0..n).map(|i| wt(i) * lx[i]).sum::<f64>() / sw;
    let my = (0..n).map(|i| wt(i) * ly[i]).sum::<f64>() / sw;
    let sxx: f64 = (0..n).map(|i| wt(i) * (lx[i] - mx).powi(2)).sum();
    let sxy: f64 = (0..n).map(|i| wt(i) * (lx[i] - mx) * (ly[i] - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let chi2: f64 = (0..n).map(|i| wt(i) * (ly[i] - a - b * lx[i]).powi(2)).sum();
    let red = if n > 2 { chi2 / (n as f64 - 2.0) } else { 0.0 };
    LogLogFit {
        ln_prefactor: a,
        exponent: b,
        sxx,
        reduced_chi2: red,
        var_exponent: red / sxx,
        var_ln_prefactor: red * (1.0 / sw + mx * mx / sxx),
    }
}
