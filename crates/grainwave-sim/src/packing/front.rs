//! The front measured by slabs: speed from arrivals or peaks, amplitude and its decay.
use crate::scenario::Loaded;
use crate::scenario::schema_waves::*;
use grainwave_dem::measure::fit;
use grainwave_dem::measure::slabs::{self, SlabQuantity, Slabs};
use serde::Serialize;

/// The measured front.
#[derive(Debug, Clone, Serialize)]
pub struct FrontSummary {
    /// least-squares slope of distance against first-peak time over the window [m/s]
    pub speed_m_per_s: Option<f64>,
    /// its standard error [m/s]
    pub speed_stderr_m_per_s: Option<f64>,
    /// "peak" or, for a monotone front, "arrival"
    pub speed_method: Option<&'static str>,
    /// the same with threshold arrivals [m/s]
    pub arrival_speed_m_per_s: Option<f64>,
    /// mean over the window of the slabs' first-peak heights (speed [m/s] or stress [Pa])
    pub peak_amplitude: Option<f64>,
    /// "speed" or "stress"
    pub quantity: &'static str,
    /// [near, far) distances fitted [m]
    pub window_m: [f64; 2],
    /// slabs with an arrival / in the window
    pub slabs_arrived: usize,
    /// slabs in the window
    pub slabs_in_window: usize,
    /// e-folding length of the peak amplitude with distance (fit of ln A against d) [m]
    pub decay_length_m: Option<f64>,
    /// exponent b of A ∝ d^b
    pub decay_exponent: Option<f64>,
    /// slabs whose first peak is left out because the record ends less than one rise
    /// time (the window's median of peak − arrival) after their arrival: the peak seen
    /// there is where the record stops, not the front's
    pub slabs_peak_truncated: usize,
    /// why a speed is missing
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// the fitted line, distance = slope·t + intercept [m/s, m] (for the plot)
    #[serde(skip)]
    pub fit_line: Option<(f64, f64)>,
    /// per slab: its first peak was left out (see `slabs_peak_truncated`)
    #[serde(skip)]
    pub peak_truncated: Vec<bool>,
    /// the theory beside the measured speed ("rankine_hugoniot": the packing's own
    /// stress–strain curve, `[front] stress_strain`)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory: Option<String>,
    /// its front speed [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_speed_m_per_s: Option<f64>,
    /// measured/theory − 1
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_difference: Option<f64>,
    /// the piston's speed into the packing, u_p [m/s] (with a Rankine–Hugoniot theory)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piston_speed_m_per_s: Option<f64>,
    /// compressive strain behind the predicted shock
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_strain_behind: Option<f64>,
    /// stress along the front behind the predicted shock [Pa]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_stress_behind_pa: Option<f64>,
    /// the stress–strain curve used
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_curve: Option<String>,
    /// why the theory has no speed (e.g. a piston too fast for the measured curve)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_note: Option<String>,
}

impl FrontSummary {
    /// Adds the Rankine–Hugoniot prediction `p`.
    pub fn with_shock_theory(mut self, p: &super::shock_theory::ShockPrediction) -> Self {
        self.theory = Some("rankine_hugoniot".into());
        self.piston_speed_m_per_s = Some(p.piston_speed_m_per_s);
        self.theory_curve = Some(p.curve.display().to_string());
        match &p.speed_m_per_s {
            Ok(u) => {
                self.theory_speed_m_per_s = Some(*u);
                self.relative_difference = self.speed_m_per_s.map(|v| v / u - 1.0);
                self.theory_strain_behind = p.strain_behind;
                self.theory_stress_behind_pa = p.stress_behind_pa;
            }
            Err(e) => self.theory_note = Some(e.clone()),
        }
        self
    }
}

/// Per slab: whether its first peak is cut by the end of the record at `t_end` [s], i.e.
/// its arrival comes less than one rise time before the end. The rise time is the median
/// of peak − arrival over the slabs with both; a slab that arrives later cannot show its
/// real first peak (the signal is still rising, or noise, when the record stops).
fn truncated_peaks(a: &slabs::SlabArrivals, t_end: f64) -> Vec<bool> {
    let mut rise: Vec<f64> = a
        .arrival_s
        .iter()
        .zip(&a.peak_s)
        .filter_map(|(ta, tp)| Some(tp.as_ref()? - ta.as_ref()?))
        .filter(|r| r.is_finite() && *r >= 0.0)
        .collect();
    if rise.is_empty() {
        return vec![false; a.arrival_s.len()];
    }
    rise.sort_by(f64::total_cmp);
    let median = rise[rise.len() / 2];
    a.arrival_s
        .iter()
        .zip(&a.peak_s)
        .map(|(ta, tp)| matches!((ta, tp), (Some(ta), Some(_)) if ta + median > t_end))
        .collect()
}

/// The slabs' arrivals so far: the first crossing of `[front] threshold` (a fraction of
/// the excitation speed for `speed` slabs, of the largest stress change for `stress`
/// slabs) and the peaks ([`slabs::analyse`]). The summary's front and the live page's both
/// come from here. Returns them with the threshold.
pub fn arrivals<const D: usize>(
    l: &Loaded,
    slabs: &Slabs<D>,
    excitation_speed: f64,
) -> (slabs::SlabArrivals, f64) {
    let f = l.scenario.front.as_ref().expect("a front section");
    let max_change = slabs
        .signals
        .iter()
        .map(|s| {
            let s0 = s.first().copied().unwrap_or(0.0);
            s.iter().map(|x| (x - s0).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let threshold = match slabs.spec.quantity {
        SlabQuantity::Speed => f.threshold * excitation_speed,
        SlabQuantity::Stress => f.threshold * max_change,
    };
    let a = slabs::analyse(
        slabs,
        threshold.max(f64::MIN_POSITIVE),
        grainwave_dem::measure::arrivals::PEAK_DROP,
    );
    (a, threshold)
}

/// Analyses the slabs; `excitation_speed` [m/s] sets the speed threshold.
pub fn front_summary<const D: usize>(
    l: &Loaded,
    slabs: &Slabs<D>,
    excitation_speed: f64,
) -> (FrontSummary, slabs::SlabArrivals) {
    let f = l.scenario.front.clone().expect("a front section");
    let (mut a, threshold) = arrivals(l, slabs, excitation_speed);
    let peak_truncated = truncated_peaks(&a, slabs.time_s.last().copied().unwrap_or(0.0));
    for (k, &cut) in peak_truncated.iter().enumerate() {
        if cut {
            a.peak_s[k] = None;
            a.peak_value[k] = None;
        }
    }
    let window = f.window.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    let inw: Vec<usize> = (0..a.distance_m.len())
        .filter(|&k| a.distance_m[k] >= window[0] && a.distance_m[k] < window[1])
        .collect();
    let pts = |times: &Vec<Option<f64>>| -> (Vec<f64>, Vec<f64>) {
        inw.iter()
            .filter_map(|&k| times[k].map(|t| (t, a.distance_m[k])))
            .unzip()
    };
    let (tp, dp) = pts(&a.peak_s);
    let (ta, da) = pts(&a.arrival_s);
    let arrived = inw.iter().filter(|&&k| a.arrival_s[k].is_some()).count();
    let need = (inw.len() / 2).max(3);
    let peak_fit = (tp.len() >= need).then(|| fit::line(&tp, &dp)).flatten();
    let arr_fit = (ta.len() >= need).then(|| fit::line(&ta, &da)).flatten();
    let (peak_fit_used, arr_fit_used) = match f.method {
        FrontMethod::Auto => (peak_fit, arr_fit),
        FrontMethod::Peak => (peak_fit, None),
        FrontMethod::Arrival => (None, arr_fit),
    };
    // a front is a straight line in the (t, d) plane: a positive slope known to 20 %
    let clean = |f: &fit::LineFit| f.slope > 0.0 && f.slope_stderr < 0.2 * f.slope && f.r2 > 0.8;
    let (speed, stderr, method, note, fit_line) = match (peak_fit_used, arr_fit_used) {
        _ if excitation_speed == 0.0 && slabs.spec.quantity == SlabQuantity::Speed => (
            None,
            None,
            None,
            Some("no excitation speed to set the arrival threshold from".to_string()),
            None,
        ),
        (Some(p), _) if clean(&p) => (
            Some(p.slope),
            Some(p.slope_stderr),
            Some("peak"),
            None,
            Some((p.slope, p.intercept)),
        ),
        (_, Some(q)) if clean(&q) => (
            Some(q.slope),
            Some(q.slope_stderr),
            Some("arrival"),
            (f.method == FrontMethod::Auto).then(|| {
                "the front has no clear peaks (their times do not line up with distance): speed from threshold arrivals".to_string()
            }),
            Some((q.slope, q.intercept)),
        ),
        _ => (
            None,
            None,
            None,
            Some(format!(
                "no clear front: {arrived} of {} slabs in the window saw the signal exceed the threshold {threshold:.3e}",
                inw.len()
            )),
            None,
        ),
    };
    let amps: Vec<(f64, f64)> = inw
        .iter()
        .filter_map(|&k| a.peak_value[k].map(|v| (a.distance_m[k], v)))
        .collect();
    let peak_amplitude =
        (!amps.is_empty()).then(|| amps.iter().map(|x| x.1).sum::<f64>() / amps.len() as f64);
    let (dd, aa): (Vec<f64>, Vec<f64>) = amps.iter().copied().filter(|x| x.0 > 0.0 && x.1 > 0.0).unzip();
    let ln: Vec<f64> = aa.iter().map(|v| v.ln()).collect();
    let decay_length_m = fit::line(&dd, &ln)
        .filter(|f| f.slope < 0.0)
        .map(|f| -1.0 / f.slope);
    let decay_exponent = fit::power_law(&dd, &aa).map(|f| f.slope);
    (
        FrontSummary {
            speed_m_per_s: speed,
            speed_stderr_m_per_s: stderr,
            speed_method: method,
            arrival_speed_m_per_s: arr_fit.filter(|f| f.slope > 0.0).map(|f| f.slope),
            peak_amplitude: if speed.is_some() { peak_amplitude } else { None },
            quantity: match slabs.spec.quantity {
                SlabQuantity::Speed => "speed",
                SlabQuantity::Stress => "stress",
            },
            window_m: [
                inw.first()
                    .map(|&k| a.distance_m[k] - 0.5 * slabs.spec.width_m)
                    .unwrap_or(0.0),
                inw.last()
                    .map(|&k| a.distance_m[k] + 0.5 * slabs.spec.width_m)
                    .unwrap_or(0.0),
            ],
            slabs_arrived: arrived,
            slabs_in_window: inw.len(),
            slabs_peak_truncated: peak_truncated.iter().filter(|&&c| c).count(),
            fit_line,
            peak_truncated,
            decay_length_m,
            theory: None,
            theory_speed_m_per_s: None,
            relative_difference: None,
            piston_speed_m_per_s: None,
            theory_strain_behind: None,
            theory_stress_behind_pa: None,
            theory_curve: None,
            theory_note: None,
            decay_exponent,
            note,
        },
        a,
    )
}
