//! The seeded generator behind every random choice of a preparation.
//!
//! One `Pcg64Mcg` seeded from the scenario's seed; every draw is made in a fixed order, so
//! the same seed gives the same packing. Uniform draws use only integer arithmetic and one
//! multiplication; normal draws (Marsaglia's polar method) add a square root and one
//! natural logarithm (Rust's `f64::ln`, correctly rounded on the platforms we build for).
use rand::Rng as _;
use rand::SeedableRng;

/// The generator type: `rand_pcg::Pcg64Mcg`.
pub type PrepRng = rand_pcg::Pcg64Mcg;

/// A generator seeded with `seed`.
pub fn seeded(seed: u64) -> PrepRng {
    PrepRng::seed_from_u64(seed)
}

/// A uniform number in [0, 1) with 53 random bits.
#[inline]
pub fn unit(rng: &mut PrepRng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform number in [a, b).
#[inline]
pub fn uniform(rng: &mut PrepRng, a: f64, b: f64) -> f64 {
    a + (b - a) * unit(rng)
}

/// A standard normal number (Marsaglia's polar method).
pub fn normal(rng: &mut PrepRng) -> f64 {
    loop {
        let u = 2.0 * unit(rng) - 1.0;
        let v = 2.0 * unit(rng) - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_numbers_and_sane_moments() {
        let (mut a, mut b) = (seeded(7), seeded(7));
        let xa: Vec<f64> = (0..1000).map(|_| unit(&mut a)).collect();
        let xb: Vec<f64> = (0..1000).map(|_| unit(&mut b)).collect();
        assert_eq!(xa, xb);
        assert!(xa.iter().all(|x| (0.0..1.0).contains(x)));
        let mean = xa.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.03, "{mean}");
        let mut r = seeded(3);
        let z: Vec<f64> = (0..20000).map(|_| normal(&mut r)).collect();
        let m = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / z.len() as f64;
        assert!(m.abs() < 0.03 && (var - 1.0).abs() < 0.03, "{m} {var}");
    }
}
