//! Space–time maps and their 2-D Fourier transform: the dispersion map of a chain
//! (wavenumber × frequency), on which the lattice dispersion relation
//! ω = 2√(k/m)|sin(qℓ/2)| of a precompressed chain can be overlaid (physics.md §4).
use rustfft::{FftPlanner, num_complex::Complex};

/// Power of a field over wavenumber and frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct DispersionMap {
    /// wavenumbers q ≥ 0, columns [rad/m]
    pub q_rad_per_m: Vec<f64>,
    /// frequencies f ≥ 0, rows [Hz]
    pub f_hz: Vec<f64>,
    /// power, row-major: `power[row·q.len() + col]`, rows = frequency
    pub power: Vec<f64>,
}

/// 2-D power spectrum of `field` (`frames × n`, frame-major: `field[k·n + i]`) sampled every
/// `dt_s` in time and `spacing_m` in space. Each site's time mean is removed and a Hann window
/// applied in time; ±q are folded onto q ≥ 0.
pub fn dispersion_map(
    field: &[f64],
    frames: usize,
    n: usize,
    dt_s: f64,
    spacing_m: f64,
) -> Option<DispersionMap> {
    if frames < 4 || n < 4 || field.len() != frames * n || !(dt_s > 0.0) || !(spacing_m > 0.0) {
        return None;
    }
    let mut planner = FftPlanner::<f64>::new();
    let ft = planner.plan_fft_forward(frames);
    let fx = planner.plan_fft_forward(n);
    let hann: Vec<f64> = (0..frames)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / (frames - 1) as f64).cos())
        .collect();
    let nf = frames / 2 + 1;
    // spectra[i][f]: time FFT of site i
    let mut spec = vec![Complex::new(0.0, 0.0); n * nf];
    let mut buf = vec![Complex::new(0.0, 0.0); frames];
    for i in 0..n {
        let m = (0..frames).map(|k| field[k * n + i]).sum::<f64>() / frames as f64;
        for k in 0..frames {
            let v = field[k * n + i];
            buf[k] = Complex::new(if v.is_finite() { (v - m) * hann[k] } else { 0.0 }, 0.0);
        }
        ft.process(&mut buf);
        spec[i * nf..(i + 1) * nf].copy_from_slice(&buf[..nf]);
    }
    let nq = n / 2 + 1;
    let mut power = vec![0.0; nf * nq];
    let mut col = vec![Complex::new(0.0, 0.0); n];
    for f in 0..nf {
        for i in 0..n {
            col[i] = spec[i * nf + f];
        }
        fx.process(&mut col);
        for (j, c) in col.iter().enumerate() {
            let q = if j <= n / 2 { j } else { n - j };
            power[f * nq + q] += c.norm_sqr();
        }
    }
    let q_rad_per_m = (0..nq)
        .map(|j| 2.0 * std::f64::consts::PI * j as f64 / (n as f64 * spacing_m))
        .collect();
    let f_hz = (0..nf).map(|k| k as f64 / (frames as f64 * dt_s)).collect();
    Some(DispersionMap {
        q_rad_per_m,
        f_hz,
        power,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_travelling_wave_lands_on_its_wavenumber_and_frequency() {
        let (frames, n, dt, l) = (256, 64, 1e-4, 1e-2);
        let (q0, f0) = (
            2.0 * std::f64::consts::PI * 8.0 / (n as f64 * l),
            40.0 / (frames as f64 * dt),
        );
        let field: Vec<f64> = (0..frames * n)
            .map(|p| {
                let (k, i) = (p / n, p % n);
                (q0 * i as f64 * l - 2.0 * std::f64::consts::PI * f0 * k as f64 * dt).cos()
            })
            .collect();
        let m = dispersion_map(&field, frames, n, dt, l).unwrap();
        let nq = m.q_rad_per_m.len();
        let (imax, _) = m
            .power
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (i, &p)| if p > b.1 { (i, p) } else { b });
        let (row, col) = (imax / nq, imax % nq);
        assert_eq!(col, 8);
        assert_eq!(row, 40);
    }
}
