//! Filters and pickers against golden vectors computed by SciPy and ObsPy
//! (`scripts/gen_signal_fixtures.py`; fixtures in `tests/fixtures/*.npz`).
use grainwave_io::npy::NpyArray;
use grainwave_signal::filter::{Band, Sos};
use grainwave_signal::pick::aic::aic_simple;
use grainwave_signal::pick::sta_lta::{classic_sta_lta, recursive_sta_lta};
use grainwave_signal::pick::trigger::trigger_onset;
use std::collections::BTreeMap;
use std::path::PathBuf;

fn load(name: &str) -> BTreeMap<String, NpyArray> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    grainwave_io::npz::read(&p).unwrap()
}

fn f64s(m: &BTreeMap<String, NpyArray>, k: &str) -> Vec<f64> {
    m.get(k)
        .unwrap_or_else(|| panic!("fixture key {k}"))
        .to_f64()
        .unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

/// max |a − b| relative to max |b|
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    d / max_abs(b).max(f64::MIN_POSITIVE)
}

#[test]
fn butter_sos_matches_scipy_coefficients_and_pairing() {
    let m = load("butter.npz");
    let n = m["n_cases"].scalar().unwrap() as usize;
    assert!(n >= 16);
    for i in 0..n {
        let order = m[&format!("c{i}_order")].scalar().unwrap() as usize;
        let wn = f64s(&m, &format!("c{i}_wn"));
        let btype = m[&format!("c{i}_btype")].as_strings().unwrap()[0].clone();
        // normalised frequencies: fs = 2 so Wn is in Hz
        let band = match btype.as_str() {
            "lowpass" => Band::Lowpass(wn[0]),
            "highpass" => Band::Highpass(wn[0]),
            _ => Band::Bandpass(wn[0], wn[1]),
        };
        let sos = Sos::butter(order, band, 2.0).unwrap();
        let ours: Vec<f64> = sos.sections().iter().flatten().copied().collect();
        let theirs = f64s(&m, &format!("c{i}_sos"));
        assert_eq!(ours.len(), theirs.len(), "case {i}: number of sections");
        let e = rel_err(&ours, &theirs);
        assert!(
            e < 1e-11,
            "case {i} ({btype} order {order} {wn:?}): sos differs by {e:e}"
        );
    }
    let fs = Sos::butter(4, Band::Lowpass(20e3), 1e6).unwrap();
    let ours: Vec<f64> = fs.sections().iter().flatten().copied().collect();
    assert!(rel_err(&ours, &f64s(&m, "fs_sos")) < 1e-12);
}

#[test]
fn sosfiltfilt_matches_scipy_to_1e9_of_max() {
    let m = load("butter.npz");
    let x = f64s(&m, "x");
    let n = m["n_cases"].scalar().unwrap() as usize;
    let mut worst = 0.0f64;
    for i in 0..n {
        let sos_flat = f64s(&m, &format!("c{i}_sos"));
        let sections: Vec<[f64; 6]> = sos_flat.chunks_exact(6).map(|c| c.try_into().unwrap()).collect();
        let sos = Sos::new(sections).unwrap();
        let y = sos.filtfilt(&x, None).unwrap();
        let e = rel_err(&y, &f64s(&m, &format!("c{i}_filtfilt")));
        assert!(e < 1e-9, "case {i}: sosfiltfilt differs by {e:e} of max|y|");
        worst = worst.max(e);
        if let Some(r) = m.get(&format!("c{i}_sosfilt")) {
            let mut z = x.clone();
            sos.filter_in_place(&mut z, None);
            let e = rel_err(&z, &r.to_f64().unwrap());
            assert!(e < 1e-9, "case {i}: sosfilt differs by {e:e}");
        }
        // and with our own design
        let order = m[&format!("c{i}_order")].scalar().unwrap() as usize;
        let wn = f64s(&m, &format!("c{i}_wn"));
        let btype = m[&format!("c{i}_btype")].as_strings().unwrap()[0].clone();
        let band = match btype.as_str() {
            "lowpass" => Band::Lowpass(wn[0]),
            "highpass" => Band::Highpass(wn[0]),
            _ => Band::Bandpass(wn[0], wn[1]),
        };
        let y2 = Sos::butter(order, band, 2.0).unwrap().filtfilt(&x, None).unwrap();
        let e = rel_err(&y2, &f64s(&m, &format!("c{i}_filtfilt")));
        assert!(e < 1e-9, "case {i}: designed+filtered differs by {e:e}");
    }
    eprintln!("worst sosfiltfilt relative error {worst:e}");
}

#[test]
fn two_channel_filtering_equals_one_channel() {
    let m = load("butter.npz");
    let x = f64s(&m, "rec_x");
    let y: Vec<f64> = x.iter().rev().map(|v| 0.5 * v + 0.01).collect();
    for order in [1, 2, 4, 7, 12, 16] {
        let sos = Sos::butter(order, Band::Lowpass(20e3), 1e6).unwrap();
        let (mut w, mut oa, mut ob) = ([Vec::new(), Vec::new()], Vec::new(), Vec::new());
        sos.filtfilt_pair_into(&x, 0.25, &y, -0.5, &mut w, &mut oa, &mut ob)
            .unwrap();
        let xa: Vec<f64> = x.iter().map(|v| v - 0.25).collect();
        let yb: Vec<f64> = y.iter().map(|v| v + 0.5).collect();
        assert_eq!(oa, sos.filtfilt(&xa, None).unwrap(), "order {order}");
        assert_eq!(ob, sos.filtfilt(&yb, None).unwrap(), "order {order}");
    }
}

#[test]
fn sosfiltfilt_padding_rules_match_scipy() {
    let m = load("butter.npz");
    let sos = Sos::butter(4, Band::Lowpass(0.1), 2.0).unwrap();
    assert_eq!(sos.default_padlen(), 15);
    assert_eq!(
        Sos::butter(3, Band::Lowpass(0.1), 2.0).unwrap().default_padlen(),
        12
    );
    let short = f64s(&m, "short_x");
    assert_eq!(short.len(), 16);
    let y = sos.filtfilt(&short, None).unwrap();
    assert!(rel_err(&y, &f64s(&m, "short_filtfilt")) < 1e-9);
    // 15 samples are not enough for the default pad of 15
    assert!(sos.filtfilt(&short[..15], None).is_err());
    let x = f64s(&m, "x");
    let y5 = sos.filtfilt(&x[..50], Some(5)).unwrap();
    assert!(rel_err(&y5, &f64s(&m, "padlen5_filtfilt")) < 1e-9);
    let y0 = sos.filtfilt(&x[..50], Some(0)).unwrap();
    assert!(rel_err(&y0, &f64s(&m, "padlen0_filtfilt")) < 1e-9);
    // a realistic record: 20 kHz at 1 MHz
    let fs = Sos::butter(4, Band::Lowpass(20e3), 1e6).unwrap();
    let r = fs.filtfilt(&f64s(&m, "rec_x"), None).unwrap();
    let e = rel_err(&r, &f64s(&m, "rec_filtfilt"));
    assert!(e < 1e-9, "record: {e:e}");
}

#[test]
fn sta_lta_matches_obspy() {
    let m = load("sta_lta.npz");
    let a = f64s(&m, "a");
    for (nsta, nlta) in [(5, 10), (20, 100), (50, 400)] {
        let c = classic_sta_lta(&a, nsta, nlta).unwrap();
        let r = f64s(&m, &format!("classic_{nsta}_{nlta}"));
        let d = c.iter().zip(&r).fold(0.0f64, |x, (p, q)| x.max((p - q).abs()));
        assert!(d < 1e-9, "classic {nsta}/{nlta}: {d:e}");
        let c = recursive_sta_lta(&a, nsta, nlta).unwrap();
        let r = f64s(&m, &format!("recursive_{nsta}_{nlta}"));
        let d = c.iter().zip(&r).fold(0.0f64, |x, (p, q)| x.max((p - q).abs()));
        assert!(d < 1e-9, "recursive {nsta}/{nlta}: {d:e}");
    }
    assert!(classic_sta_lta(&a[..50], 5, 100).is_err());
}

#[test]
fn trigger_onset_matches_obspy() {
    let m = load("trigger.npz");
    let cf = f64s(&m, "cf");
    let n = m["n_cases"].scalar().unwrap() as usize;
    for i in 0..n {
        let p = f64s(&m, &format!("t{i}_params"));
        let ours = trigger_onset(&cf, p[0], p[1], p[2], p[3] != 0.0);
        let theirs: Vec<i64> = f64s(&m, &format!("t{i}_onsets"))
            .iter()
            .map(|v| *v as i64)
            .collect();
        let flat: Vec<i64> = ours.iter().flatten().copied().collect();
        assert_eq!(flat, theirs, "case {i} params {p:?}");
    }
    let c2 = f64s(&m, "cf2");
    let ours: Vec<i64> = trigger_onset(&c2, 3.0, 1.5, 9e99, false)
        .iter()
        .flatten()
        .copied()
        .collect();
    let theirs: Vec<i64> = f64s(&m, "cf2_onsets").iter().map(|v| *v as i64).collect();
    assert_eq!(ours, theirs);
    assert!(!theirs.is_empty());
}

#[test]
fn aic_simple_matches_obspy() {
    let m = load("aic.npz");
    for i in 0..m["n_cases"].scalar().unwrap() as usize {
        let x = f64s(&m, &format!("aic_x{i}"));
        let r = f64s(&m, &format!("aic_y{i}"));
        let y = aic_simple(&x);
        assert_eq!(y.len(), r.len());
        for (k, (p, q)) in y.iter().zip(&r).enumerate() {
            if q.is_infinite() {
                assert_eq!(p, q, "case {i} k {k}");
            } else {
                let tol = 1e-9 * q.abs().max(1.0);
                assert!((p - q).abs() < tol, "case {i} k {k}: {p} vs {q}");
            }
        }
    }
    // constant data gives -inf everywhere (ObsPy's test)
    assert!(aic_simple(&[2.0; 10]).iter().all(|v| *v == f64::NEG_INFINITY));
}
