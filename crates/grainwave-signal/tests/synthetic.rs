//! Synthetic records with a known delay (noise, a second larger peak, clipping, a sample
//! interval that is not 1 µs): every picker recovers the delay to a sample or better.
use grainwave_signal::config::TofConfig;
use grainwave_signal::filter::FilterKind;
use grainwave_signal::pick::PickerKind;
use grainwave_signal::synth::{TwoPulse, two_pulse};
use grainwave_signal::tof::{Flag, analyze};
use std::path::Path;

fn cfg(kind: PickerKind) -> TofConfig {
    let mut c = TofConfig::default();
    c.picker.kind = kind;
    c.sensors.distance_m = Some(0.05);
    c.sensors.sensitivity_v_per_m_s2 = vec![0.01, 0.1];
    c
}

fn tof_error_samples(p: &TwoPulse, c: &TofConfig) -> (f64, Vec<Flag>) {
    let rec = two_pulse(p).unwrap();
    let a = analyze(&rec, c, Path::new("synthetic")).unwrap();
    let r = a.result;
    let tof = r
        .tof_s
        .unwrap_or_else(|| panic!("no TOF: flags {:?} notes {:?}", r.flags, r.notes));
    ((tof - p.delay_s) / p.dt_s, r.flags)
}

fn base() -> TwoPulse {
    TwoPulse {
        dt_s: 1.008e-6,
        delay_s: 237.3e-6,
        ..TwoPulse::default()
    }
}

const ALL: [PickerKind; 6] = PickerKind::ALL;

fn onset(kind: PickerKind) -> bool {
    matches!(
        kind,
        PickerKind::StaLta | PickerKind::RecursiveStaLta | PickerKind::Aic
    )
}

#[test]
fn noise_free_records_every_picker_within_a_sample() {
    for kind in ALL {
        let p = TwoPulse {
            noise: 0.0,
            amplitude_b: if onset(kind) { 1.0 } else { 0.4 },
            ..base()
        };
        let (e, flags) = tof_error_samples(&p, &cfg(kind));
        assert!(e.abs() <= 1.0, "{kind:?}: TOF off by {e:.3} samples");
        assert!(flags.is_empty(), "{kind:?}: {flags:?}");
    }
}

#[test]
fn noisy_records_every_picker() {
    // 20 noise realisations at 0.5 % and 2 % of A's peak (B is 0.4 of A: SNR 80 and 20 on
    // B). Threshold pickers (fraction, peak, xcorr) stay within a sample (rms) and two
    // (max); onset pickers (STA/LTA, AIC) time the start of a smooth Hertz-like pulse, which
    // noise moves by a few samples: rms within 3, max within 7.
    for noise in [0.005, 0.02] {
        for kind in ALL {
            let mut errs = vec![];
            for seed in 0..20 {
                let p = TwoPulse {
                    noise,
                    amplitude_b: if onset(kind) { 1.0 } else { 0.4 },
                    seed,
                    ..base()
                };
                let (e, flags) = tof_error_samples(&p, &cfg(kind));
                assert!(flags.is_empty(), "{kind:?} seed {seed}: {flags:?}");
                errs.push(e);
            }
            let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
            let max = errs.iter().fold(0.0f64, |m, e| m.max(e.abs()));
            let (rms_tol, max_tol) = if onset(kind) { (3.0, 7.0) } else { (1.0, 2.0) };
            assert!(
                rms <= rms_tol && max <= max_tol,
                "{kind:?} noise {noise}: rms {rms:.2} max {max:.2} samples"
            );
        }
    }
}

#[test]
fn attenuated_far_sensor_threshold_pickers() {
    // the far pulse is 10x smaller: fraction, peak and cross-correlation are scale-free
    for kind in [PickerKind::Fraction, PickerKind::Peak, PickerKind::Xcorr] {
        let p = TwoPulse {
            amplitude_b: 0.1,
            noise: 0.002,
            ..base()
        };
        let (e, _) = tof_error_samples(&p, &cfg(kind));
        assert!(e.abs() <= 1.0, "{kind:?}: {e:.3} samples");
    }
}

#[test]
fn a_second_larger_peak_does_not_steal_the_pick() {
    for kind in ALL {
        let amp_b = match kind {
            PickerKind::StaLta | PickerKind::RecursiveStaLta | PickerKind::Aic => 1.0,
            _ => 0.4,
        };
        let p = TwoPulse {
            second_after_s: 180e-6,
            second_ratio: 1.6,
            amplitude_b: amp_b,
            noise: 0.005,
            ..base()
        };
        let (e, _) = tof_error_samples(&p, &cfg(kind));
        assert!(e.abs() <= 1.0, "{kind:?} with a second peak: {e:.3} samples");
    }
}

#[test]
fn clipping_is_flagged_and_the_delay_still_recovered() {
    let p = TwoPulse {
        amplitude_a: 1.0,
        amplitude_b: 1.0,
        clip: 0.8,
        noise: 0.003,
        ..base()
    };
    for kind in [PickerKind::Peak, PickerKind::Fraction, PickerKind::Xcorr] {
        let (e, flags) = tof_error_samples(&p, &cfg(kind));
        assert!(
            flags.contains(&Flag::SaturatedA) && flags.contains(&Flag::SaturatedB),
            "{flags:?}"
        );
        assert!(e.abs() <= 1.0, "{kind:?} clipped: {e:.3} samples");
    }
}

#[test]
fn speed_amplitude_and_units() {
    let p = base();
    let rec = two_pulse(&p).unwrap();
    let r = analyze(&rec, &cfg(PickerKind::Fraction), Path::new("s"))
        .unwrap()
        .result;
    let v = r.speed_m_per_s.unwrap();
    assert!((v - 0.05 / p.delay_s).abs() / v < 0.005, "{v}");
    // peaks 1.0 V / 0.01 and 0.4 V / 0.1 V/(m/s²), reduced slightly by the 50 kHz low-pass
    let (pa, pb) = (r.peak_a.unwrap(), r.peak_b.unwrap());
    assert!((pa - 100.0).abs() < 2.0 && (pb - 4.0).abs() < 0.1, "{pa} {pb}");
    assert!((r.amplitude_m_per_s2.unwrap() - (pa * pb).sqrt()).abs() < 1e-9);
    assert_eq!(r.amplitude_unit, "m/s^2");
}

#[test]
fn no_arrival_and_negative_tof_flags() {
    // B silent
    let p = TwoPulse {
        amplitude_b: 0.0,
        ..base()
    };
    let rec = two_pulse(&p).unwrap();
    let r = analyze(&rec, &cfg(PickerKind::Fraction), Path::new("s"))
        .unwrap()
        .result;
    assert!(r.flags.contains(&Flag::NoArrivalB), "{:?}", r.flags);
    assert!(r.speed_m_per_s.is_none() && r.tof_s.is_none());
    assert!(!r.notes.is_empty());
    // B before A
    let mut c = cfg(PickerKind::Fraction);
    c.sensors.channels = vec!["B".into(), "A".into()];
    let rec = two_pulse(&base()).unwrap();
    let r = analyze(&rec, &c, Path::new("s")).unwrap().result;
    assert!(r.flags.contains(&Flag::NegativeTof));
    assert!(r.speed_m_per_s.is_none());
}

#[test]
fn filters_and_polarity() {
    let mut c = cfg(PickerKind::Fraction);
    let p = TwoPulse {
        amplitude_a: -1.0,
        amplitude_b: -0.4,
        ..base()
    };
    c.sensors.polarity = grainwave_signal::config::Polarity::Negative;
    for kind in [FilterKind::None, FilterKind::Lowpass, FilterKind::Bandpass] {
        c.filter.kind = kind;
        let (e, _) = tof_error_samples(&p, &c);
        assert!(e.abs() <= 1.0, "{kind:?}: {e}");
    }
    // a cutoff above Nyquist is a clear error
    c.filter.kind = FilterKind::Lowpass;
    c.filter.cutoff_hz = 2e6;
    let e = analyze(&two_pulse(&p).unwrap(), &c, Path::new("rec.npz"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("rec.npz") && e.contains("Nyquist"), "{e}");
}
