//! Constant speed (linear regime): `v = c`, the mean of the speeds of the points with
//! amplitude at most `linear_max_amplitude`; standard error `s/√n`.
use super::stats::{param, r_squared};
use super::{FitInput, FitResult};

/// Fits `v = c`.
pub fn fit(inp: &FitInput) -> Result<FitResult, String> {
    let n = inp.v.len();
    if n == 0 {
        return Err("no points".into());
    }
    let c = inp.v.iter().sum::<f64>() / n as f64;
    let residuals: Vec<f64> = inp.v.iter().map(|v| v - c).collect();
    let se = (n > 1).then(|| {
        let s2 = residuals.iter().map(|r| r * r).sum::<f64>() / (n - 1) as f64;
        (s2 / n as f64).sqrt()
    });
    Ok(FitResult::new(
        "constant",
        "v = c",
        inp,
        vec![param("c", "m/s", c, se, inp.confidence, n.saturating_sub(1))],
        r_squared(inp.v, &residuals),
        residuals,
        true,
        None,
    ))
}
