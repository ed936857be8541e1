//! Crossover from the linear to the non-linear regime (the shape y = (a + x)^{1/6} of
//! the thesis's Fig. 1.4): `v = c₀·(1 + a/a*)^{1/6}`. Constant `c₀` well below the
//! transition amplitude `a*`, `∝ a^{1/6}` well above it.
//!
//! Fitted by Levenberg–Marquardt in (c₀, ln a*) so that a* stays positive, started from the
//! best of a logarithmic grid of a* (with c₀ in closed form). The interval of a* is
//! `exp(ln a* ± t·se(ln a*))`; its standard error is `a*·se(ln a*)` (delta method).
use super::stats::{Model2, fit2, param, r_squared, t_quantile};
use super::{FitInput, FitResult};

struct Cross {
    exponent: f64,
}

impl Model2 for Cross {
    fn eval(&self, a: f64, p: &[f64; 2]) -> (f64, [f64; 2]) {
        let s = p[1].exp();
        let u = 1.0 + a / s;
        let g = u.powf(self.exponent);
        // ∂/∂ln s of (1 + a/s)^e = e·(1 + a/s)^(e−1)·(−a/s)
        let dg = self.exponent * u.powf(self.exponent - 1.0) * (-a / s);
        (p[0] * g, [g, p[0] * dg])
    }
}

/// Fits the crossover model with exponent `exponent` (1/6).
pub fn fit(inp: &FitInput, exponent: f64) -> Result<FitResult, String> {
    let n = inp.v.len();
    if n < 3 {
        return Err(format!("{n} points; at least 3 needed for two parameters"));
    }
    let m = Cross { exponent };
    let amin = inp.a.iter().copied().fold(f64::INFINITY, f64::min);
    let amax = inp.a.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = ((amin / 100.0).ln(), (amax * 100.0).ln());
    let mut best = (f64::INFINITY, [0.0, 0.0]);
    for i in 0..=60 {
        let ls = lo + (hi - lo) * i as f64 / 60.0;
        let g: Vec<f64> = inp.a.iter().map(|a| m.eval(*a, &[1.0, ls]).0).collect();
        let c0 = g.iter().zip(inp.v).map(|(g, v)| g * v).sum::<f64>() / g.iter().map(|g| g * g).sum::<f64>();
        let ss: f64 = g.iter().zip(inp.v).map(|(g, v)| (v - c0 * g).powi(2)).sum();
        if ss < best.0 {
            best = (ss, [c0, ls]);
        }
    }
    let f = fit2(&m, inp.a, inp.v, best.1).ok_or("the fit diverged")?;
    let dof = n - 2;
    let a_star = f.p[1].exp();
    let se_ln = f.se.map(|s| s[1]);
    let mut p_a = param(
        "a_star",
        &inp.amplitude_unit,
        a_star,
        se_ln.map(|s| s * a_star),
        inp.confidence,
        dof,
    );
    p_a.ci = match (se_ln, t_quantile(inp.confidence, dof)) {
        (Some(s), Some(t)) if s.is_finite() => Some([(f.p[1] - t * s).exp(), (f.p[1] + t * s).exp()]),
        _ => None,
    };
    let mut msg = (!f.converged).then(|| "the minimiser did not report convergence".to_string());
    if a_star < amin || a_star > amax {
        msg = Some(format!(
            "a* = {a_star:.4e} lies outside the data ({amin:.4e} to {amax:.4e}): the data do not resolve the crossover"
        ));
    }
    Ok(FitResult::new(
        "crossover",
        &format!("v = c0·(1 + a/a*)^{exponent:.6}"),
        inp,
        vec![
            param("c0", "m/s", f.p[0], f.se.map(|s| s[0]), inp.confidence, dof),
            p_a,
        ],
        r_squared(inp.v, &f.residuals),
        f.residuals,
        f.converged,
        msg,
    ))
}
