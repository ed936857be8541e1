//! Shared statistics of the fits: parameters with standard errors and Student-t
//! confidence intervals, R², residuals, and a two-parameter Levenberg–Marquardt driver.
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DVector, Dyn, Matrix2, OMatrix, Owned, U2, Vector2};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Param {
    /// name (`c`, `k`, `b`, `c0`, `a_star`)
    pub name: String,
    /// unit
    pub unit: String,
    /// estimate
    pub value: f64,
    /// standard error (absent when the fit has no degrees of freedom left)
    pub std_error: Option<f64>,
    /// confidence interval at the configured level
    pub ci: Option<[f64; 2]>,
}

/// Two-sided Student-t quantile for `confidence` with `dof` degrees of freedom.
pub fn t_quantile(confidence: f64, dof: usize) -> Option<f64> {
    if dof == 0 {
        return None;
    }
    let t = StudentsT::new(0.0, 1.0, dof as f64).ok()?;
    let q = t.inverse_cdf(0.5 + confidence / 2.0);
    q.is_finite().then_some(q)
}

/// A parameter with a symmetric interval `value ± t·se`.
pub fn param(name: &str, unit: &str, value: f64, se: Option<f64>, confidence: f64, dof: usize) -> Param {
    let se = se.filter(|s| s.is_finite());
    let ci = match (se, t_quantile(confidence, dof)) {
        (Some(s), Some(t)) => Some([value - t * s, value + t * s]),
        _ => None,
    };
    Param {
        name: name.into(),
        unit: unit.into(),
        value,
        std_error: se,
        ci,
    }
}

/// Coefficient of determination `1 − SS_res/SS_tot` (1 when both are zero, 0 when only
/// SS_tot is).
pub fn r_squared(y: &[f64], residuals: &[f64]) -> f64 {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = residuals.iter().map(|r| r * r).sum();
    if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res == 0.0 {
        1.0
    } else {
        0.0
    }
}

/// A two-parameter model `y = f(x; p)` with its gradient in p.
pub trait Model2 {
    /// value and ∂/∂p₀, ∂/∂p₁ at x
    fn eval(&self, x: f64, p: &[f64; 2]) -> (f64, [f64; 2]);
}

struct Problem<'a, M: Model2> {
    x: &'a [f64],
    y: &'a [f64],
    p: Vector2<f64>,
    model: &'a M,
}

impl<M: Model2> LeastSquaresProblem<f64, Dyn, U2> for Problem<'_, M> {
    type ParameterStorage = Owned<f64, U2>;
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, U2>;

    fn set_params(&mut self, p: &Vector2<f64>) {
        self.p = *p;
    }
    fn params(&self) -> Vector2<f64> {
        self.p
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        let p = [self.p[0], self.p[1]];
        let r = DVector::from_iterator(
            self.x.len(),
            self.x
                .iter()
                .zip(self.y)
                .map(|(&x, &y)| self.model.eval(x, &p).0 - y),
        );
        r.iter().all(|v| v.is_finite()).then_some(r)
    }
    fn jacobian(&self) -> Option<OMatrix<f64, Dyn, U2>> {
        let p = [self.p[0], self.p[1]];
        let mut j = OMatrix::<f64, Dyn, U2>::zeros(self.x.len());
        for (i, &x) in self.x.iter().enumerate() {
            let (_, g) = self.model.eval(x, &p);
            j[(i, 0)] = g[0];
            j[(i, 1)] = g[1];
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Outcome of a two-parameter least-squares fit.
#[derive(Debug, Clone)]
pub struct Fit2 {
    /// parameters
    pub p: [f64; 2],
    /// standard errors `sqrt(diag(s²·(JᵀJ)⁻¹))`, `s² = SS_res/(n−2)`
    pub se: Option<[f64; 2]>,
    /// residuals `y − f(x)`
    pub residuals: Vec<f64>,
    /// whether the minimiser reported convergence
    pub converged: bool,
}

/// Levenberg–Marquardt from `p0`, then the covariance from the Jacobian at the optimum.
pub fn fit2<M: Model2>(model: &M, x: &[f64], y: &[f64], p0: [f64; 2]) -> Option<Fit2> {
    let prob = Problem {
        x,
        y,
        p: Vector2::new(p0[0], p0[1]),
        model,
    };
    let (prob, report) = LevenbergMarquardt::new().with_patience(200).minimize(prob);
    let p = [prob.p[0], prob.p[1]];
    if !(p[0].is_finite() && p[1].is_finite()) {
        return None;
    }
    let residuals: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(&xi, &yi)| yi - model.eval(xi, &p).0)
        .collect();
    let n = x.len();
    let se = if n > 2 {
        let ss: f64 = residuals.iter().map(|r| r * r).sum();
        let s2 = ss / (n - 2) as f64;
        let mut jtj: Matrix2<f64> = Matrix2::zeros();
        for &xi in x {
            let (_, g) = model.eval(xi, &p);
            jtj[(0, 0)] += g[0] * g[0];
            jtj[(0, 1)] += g[0] * g[1];
            jtj[(1, 1)] += g[1] * g[1];
        }
        jtj[(1, 0)] = jtj[(0, 1)];
        jtj.try_inverse()
            .map(|c: Matrix2<f64>| [(s2 * c[(0, 0)]).sqrt(), (s2 * c[(1, 1)]).sqrt()])
    } else {
        None
    };
    Some(Fit2 {
        p,
        se,
        residuals,
        converged: report.termination.was_successful(),
    })
}
