//! Fits of speed against amplitude, each in its own file, registered in [`FitKind`]:
//!
//! | kind | model | file |
//! |---|---|---|
//! | `constant` | `v = c` (points below `linear_max_amplitude`) | [`constant`] |
//! | `power_law_fixed` | `v = k·a^{1/6}` (exponent fixed) | [`power_law`] |
//! | `power_law` | `v = k·a^b` (free exponent, with its standard error and interval) | [`power_law`] |
//! | `crossover` | `v = c₀·(1 + a/a*)^{1/6}` | [`crossover`] |
//!
//! All minimise squared speed residuals, report residuals `v − v̂` and R², and give each
//! parameter a standard error and a Student-t confidence interval. [`binning`] groups the
//! points by amplitude.
pub mod binning;
pub mod constant;
pub mod crossover;
pub mod power_law;
pub mod stats;

pub use stats::Param;

use serde::{Deserialize, Serialize};

/// The registered models (the `[fit] models` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitKind {
    /// constant speed
    Constant,
    /// power law with fixed exponent
    PowerLawFixed,
    /// power law with free exponent
    PowerLaw,
    /// linear-to-Hertzian crossover
    Crossover,
}

impl FitKind {
    /// All models.
    pub const ALL: [FitKind; 4] = [
        FitKind::Constant,
        FitKind::PowerLawFixed,
        FitKind::PowerLaw,
        FitKind::Crossover,
    ];
}

/// Points to fit: amplitudes and speeds, with the indices of the records they came from.
#[derive(Debug, Clone)]
pub struct FitInput<'a> {
    /// amplitudes a_m
    pub a: &'a [f64],
    /// speeds [m/s]
    pub v: &'a [f64],
    /// index of each point's record in the results
    pub index: &'a [usize],
    /// unit of the amplitudes (`m/s^2`, or `V` without sensitivities)
    pub amplitude_unit: String,
    /// confidence level of the intervals
    pub confidence: f64,
}

/// A fitted model.
#[derive(Debug, Clone, Serialize)]
pub struct FitResult {
    /// model name
    pub model: String,
    /// formula
    pub formula: String,
    /// points used
    pub n_points: usize,
    /// smallest and largest amplitude used
    pub amplitude_range: [f64; 2],
    /// parameters
    pub params: Vec<Param>,
    /// 1 − SS_res/SS_tot
    pub r_squared: f64,
    /// root mean square residual [m/s]
    pub rmse_m_per_s: f64,
    /// residual v − v̂ of each point [m/s]
    pub residuals: Vec<f64>,
    /// the record (results row) of each residual
    pub record_index: Vec<usize>,
    /// the exponent held fixed by the model (power_law_fixed, crossover)
    pub fixed_exponent: Option<f64>,
    /// whether the minimiser converged
    pub converged: bool,
    /// a warning about the fit, if any
    pub message: Option<String>,
}

impl FitResult {
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: &str,
        formula: &str,
        inp: &FitInput,
        params: Vec<Param>,
        r_squared: f64,
        residuals: Vec<f64>,
        converged: bool,
        message: Option<String>,
    ) -> Self {
        let n = residuals.len();
        let rmse = (residuals.iter().map(|r| r * r).sum::<f64>() / n.max(1) as f64).sqrt();
        FitResult {
            model: model.into(),
            formula: formula.into(),
            n_points: n,
            amplitude_range: [
                inp.a.iter().copied().fold(f64::INFINITY, f64::min),
                inp.a.iter().copied().fold(0.0, f64::max),
            ],
            params,
            r_squared,
            rmse_m_per_s: rmse,
            residuals,
            record_index: inp.index.to_vec(),
            fixed_exponent: None,
            converged,
            message,
        }
    }

    /// The model's speed at amplitude `a` (for plotting).
    pub fn predict(&self, a: f64) -> f64 {
        let p = |n: &str| {
            self.params
                .iter()
                .find(|p| p.name == n)
                .map(|p| p.value)
                .unwrap_or(f64::NAN)
        };
        match self.model.as_str() {
            "constant" => p("c"),
            "power_law_fixed" | "power_law" => p("k") * a.powf(p("b")),
            "crossover" => p("c0") * (1.0 + a / p("a_star")).powf(self.fixed_exponent.unwrap_or(1.0 / 6.0)),
            _ => f64::NAN,
        }
    }
}

/// Runs one model on `inp` (already restricted to its amplitude range).
pub fn run(kind: FitKind, inp: &FitInput, fixed_exponent: f64) -> Result<FitResult, String> {
    match kind {
        FitKind::Constant => constant::fit(inp),
        FitKind::PowerLawFixed => power_law::fit_fixed(inp, fixed_exponent).map(|mut f| {
            f.fixed_exponent = Some(fixed_exponent);
            f
        }),
        FitKind::PowerLaw => power_law::fit_free(inp),
        FitKind::Crossover => crossover::fit(inp, fixed_exponent).map(|mut f| {
            f.fixed_exponent = Some(fixed_exponent);
            f
        }),
    }
}
