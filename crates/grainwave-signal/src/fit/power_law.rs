//! Power laws `v = k·a^b`:
//! - fixed exponent (b = 1/6 for Hertzian contacts, Nesterenko's `V ∝ F^{1/6}`): linear
//!   least squares in k, `k = Σ v·g / Σ g²` with `g = a^b`, `se(k) = √(s²/Σg²)`;
//! - free exponent: Levenberg–Marquardt on (k, b) from the log–log regression, standard
//!   errors from `s²·(JᵀJ)⁻¹`, Student-t intervals.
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

/// Ordinary least squares of ln v on ln a: (prefactor, exponent).
pub fn loglog(a: &[f64], v: &[f64]) -> Option<(f64, f64)> {
    let n = a.len() as f64;
    let xs: Vec<f64> = a.iter().map(|x| x.ln()).collect();
    let ys: Vec<f64> = v.iter().map(|x| x.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let b = sxy / sxx;
    Some(((my - b * mx).exp(), b))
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
