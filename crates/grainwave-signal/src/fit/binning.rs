//! Points binned by amplitude (thesis Figs. 3.10–3.11): per bin the count, mean amplitude,
//! mean speed, its sample standard deviation and standard error, and the speeds themselves
//! (for the histogram plot). Bins are logarithmic between the smallest and largest
//! amplitude unless edges are given; the last bin includes its upper edge.
use serde::Serialize;

/// One amplitude bin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bin {
    /// lower edge (amplitude unit)
    pub lo: f64,
    /// upper edge
    pub hi: f64,
    /// number of points
    pub n: usize,
    /// mean amplitude
    pub amplitude_mean: Option<f64>,
    /// mean speed [m/s]
    pub speed_mean: Option<f64>,
    /// sample standard deviation of the speed [m/s] (n ≥ 2)
    pub speed_std: Option<f64>,
    /// standard error of the mean speed [m/s] (n ≥ 2)
    pub speed_sem: Option<f64>,
    /// the speeds in the bin [m/s]
    #[serde(skip)]
    pub speeds: Vec<f64>,
}

/// Bins `(a, v)` into `n_bins` logarithmic bins, or by `edges` when given.
pub fn bin(a: &[f64], v: &[f64], n_bins: usize, edges: &[f64]) -> Vec<Bin> {
    if a.is_empty() {
        return vec![];
    }
    let edges: Vec<f64> = if edges.len() >= 2 {
        edges.to_vec()
    } else {
        let lo = a.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = a.iter().copied().fold(0.0, f64::max);
        if hi <= lo {
            vec![lo, hi]
        } else {
            let (l, h) = (lo.ln(), hi.ln());
            (0..=n_bins.max(1))
                .map(|i| (l + (h - l) * i as f64 / n_bins.max(1) as f64).exp())
                .collect()
        }
    };
    let nb = edges.len() - 1;
    let mut bins: Vec<Bin> = (0..nb)
        .map(|i| Bin {
            lo: edges[i],
            hi: edges[i + 1],
            n: 0,
            amplitude_mean: None,
            speed_mean: None,
            speed_std: None,
            speed_sem: None,
            speeds: vec![],
        })
        .collect();
    let mut asum = vec![0.0; nb];
    for (&x, &y) in a.iter().zip(v) {
        let last = nb - 1;
        let i = if x >= edges[last] && x <= edges[nb] * (1.0 + 1e-12) {
            Some(last)
        } else {
            (0..nb).find(|&i| x >= edges[i] && x < edges[i + 1])
        };
        if let Some(i) = i {
            bins[i].speeds.push(y);
            asum[i] += x;
        }
    }
    for (b, s) in bins.iter_mut().zip(asum) {
        b.n = b.speeds.len();
        if b.n == 0 {
            continue;
        }
        let n = b.n as f64;
        let mean = b.speeds.iter().sum::<f64>() / n;
        b.amplitude_mean = Some(s / n);
        b.speed_mean = Some(mean);
        if b.n >= 2 {
            let sd = (b.speeds.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            b.speed_std = Some(sd);
            b.speed_sem = Some(sd / n.sqrt());
        }
    }
    bins
}
