//! Fits against SciPy's `curve_fit` (parameters and standard errors from the covariance)
//! and against closed forms.
use grainwave_signal::fit::{self, FitInput, FitKind, binning};
use std::path::PathBuf;

fn load() -> std::collections::BTreeMap<String, grainwave_io::npy::NpyArray> {
    grainwave_io::npz::read(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fits.npz"))
        .unwrap()
}

fn input<'a>(a: &'a [f64], v: &'a [f64], idx: &'a [usize]) -> FitInput<'a> {
    FitInput {
        a,
        v,
        index: idx,
        amplitude_unit: "m/s^2".into(),
        confidence: 0.95,
    }
}

fn close(x: f64, y: f64, rel: f64) -> bool {
    (x - y).abs() <= rel * y.abs()
}

#[test]
fn power_laws_match_curve_fit() {
    let m = load();
    let a = m["a"].to_f64().unwrap();
    let v = m["v_pow"].to_f64().unwrap();
    let idx: Vec<usize> = (0..a.len()).collect();
    let f = fit::run(FitKind::PowerLaw, &input(&a, &v, &idx), 1.0 / 6.0).unwrap();
    let p = m["pow_p"].to_f64().unwrap();
    let se = m["pow_se"].to_f64().unwrap();
    assert!(close(f.params[0].value, p[0], 1e-6), "{:?} vs {p:?}", f.params);
    assert!(close(f.params[1].value, p[1], 1e-6));
    assert!(
        close(f.params[0].std_error.unwrap(), se[0], 1e-4),
        "{:?} vs {se:?}",
        f.params
    );
    assert!(close(f.params[1].std_error.unwrap(), se[1], 1e-4));
    let ci = f.params[1].ci.unwrap();
    assert!(ci[0] < p[1] && p[1] < ci[1]);
    // t(0.975, 58) = 2.0017
    assert!(close((ci[1] - ci[0]) / 2.0 / se[1], 2.00172, 1e-4));
    assert!(f.r_squared > 0.9 && f.r_squared < 1.0);
    assert_eq!(f.residuals.len(), a.len());

    let f6 = fit::run(FitKind::PowerLawFixed, &input(&a, &v, &idx), 1.0 / 6.0).unwrap();
    assert!(close(f6.params[0].value, m["pow6_p"].to_f64().unwrap()[0], 1e-10));
    assert!(close(
        f6.params[0].std_error.unwrap(),
        m["pow6_se"].to_f64().unwrap()[0],
        1e-8
    ));
}

#[test]
fn crossover_matches_curve_fit() {
    let m = load();
    let a = m["a"].to_f64().unwrap();
    let v = m["v_cross"].to_f64().unwrap();
    let idx: Vec<usize> = (0..a.len()).collect();
    let f = fit::run(FitKind::Crossover, &input(&a, &v, &idx), 1.0 / 6.0).unwrap();
    let p = m["cross_p"].to_f64().unwrap();
    let se = m["cross_se"].to_f64().unwrap();
    assert_eq!(f.params[0].name, "c0");
    assert_eq!(f.params[1].name, "a_star");
    assert!(close(f.params[0].value, p[0], 1e-5), "{:?} vs {p:?}", f.params);
    assert!(close(f.params[1].value, p[1], 1e-4));
    assert!(
        close(f.params[0].std_error.unwrap(), se[0], 1e-3),
        "{:?} vs {se:?}",
        f.params
    );
    assert!(close(f.params[1].std_error.unwrap(), se[1], 1e-3));
    // recovers the generating values within the interval
    let ci = f.params[1].ci.unwrap();
    assert!(ci[0] < 120.0 && 120.0 < ci[1], "{ci:?}");
    assert!(f.message.is_none(), "{:?}", f.message);
    assert!((f.predict(p[1]) - p[0] * 2f64.powf(1.0 / 6.0)).abs() < 0.01);
}

#[test]
fn exact_data_give_exact_parameters() {
    let a: Vec<f64> = (1..=30).map(|i| i as f64 * 7.0).collect();
    let idx: Vec<usize> = (0..a.len()).collect();
    let v: Vec<f64> = a
        .iter()
        .map(|x| 150.0 * (1.0 + x / 40.0f64).powf(1.0 / 6.0))
        .collect();
    let f = fit::run(FitKind::Crossover, &input(&a, &v, &idx), 1.0 / 6.0).unwrap();
    assert!(
        close(f.params[0].value, 150.0, 1e-8) && close(f.params[1].value, 40.0, 1e-6),
        "{:?}",
        f.params
    );
    assert!(f.r_squared > 1.0 - 1e-12);
    let c = fit::run(FitKind::Constant, &input(&a, &[200.0; 30], &idx), 1.0 / 6.0).unwrap();
    assert_eq!(c.params[0].value, 200.0);
    assert_eq!(c.params[0].std_error, Some(0.0));
    assert_eq!(c.r_squared, 1.0);
    let too_few = fit::run(FitKind::PowerLaw, &input(&a[..2], &v[..2], &idx[..2]), 1.0 / 6.0);
    assert!(too_few.is_err());
}

#[test]
fn binning_counts_means_and_spread() {
    let a = [1.0, 2.0, 3.0, 11.0, 12.0, 100.0];
    let v = [10.0, 12.0, 14.0, 20.0, 22.0, 40.0];
    let b = binning::bin(&a, &v, 2, &[]);
    assert_eq!(b.len(), 2);
    assert_eq!(b[0].n + b[1].n, 6);
    assert_eq!(b[0].n, 3);
    assert_eq!(b[0].speed_mean, Some(12.0));
    assert!((b[0].speed_std.unwrap() - 2.0).abs() < 1e-12);
    let e = binning::bin(&a, &v, 0, &[0.5, 5.0, 50.0, 500.0]);
    assert_eq!(e.iter().map(|b| b.n).collect::<Vec<_>>(), vec![3, 2, 1]);
    assert_eq!(e[2].speed_std, None);
}
