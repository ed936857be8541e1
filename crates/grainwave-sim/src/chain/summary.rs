//! `summary.json`: the machine-readable result of a run. The keys listed in
//! `docs/summary.schema.json` are a contract; more may be added.
use super::Outcome;
use super::theory::{self, TheorySummary};
use grainwave_dem::contact::PairLaw;
use grainwave_dem::measure::{Body, fit};
use grainwave_io::provenance::Provenance;
use serde::Serialize;

/// Energy bookkeeping [J].
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EnergySummary {
    /// kinetic + elastic + gravitational energy at the start
    pub initial_j: f64,
    /// the same at the end
    pub final_j: f64,
    /// dissipated by the dashpots
    pub dissipated_j: f64,
    /// work done by moving walls
    pub work_in_j: f64,
    /// max over the run of |E(t) − E(0) − W_in(t) + D(t)| / max(E(0), W_in, peak kinetic energy)
    pub max_relative_drift: f64,
}

/// The measured wave.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WaveSummary {
    /// least-squares slope of position vs peak time over the window [m/s]
    pub speed_m_per_s: Option<f64>,
    /// standard error of that slope [m/s]
    pub speed_stderr_m_per_s: Option<f64>,
    /// "peak" (first velocity peaks); for monotone fronts "front" (crossings of
    /// `measure.front_level`) or "arrival" (threshold crossings)
    pub speed_method: Option<&'static str>,
    /// the same with threshold-arrival times [m/s]
    pub arrival_speed_m_per_s: Option<f64>,
    /// mean over the window of each bead's first velocity peak (largest velocity for a
    /// monotone front) [m/s]
    pub peak_velocity_m_per_s: Option<f64>,
    /// mean over the window of each contact's largest total force (static + dynamic) [N]
    pub peak_force_n: Option<f64>,
    /// [first, end) bead indices of the window
    pub window: [usize; 2],
    /// the prediction compared with the measured speed, and its value [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory: Option<String>,
    /// value of that prediction [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory_speed_m_per_s: Option<f64>,
    /// measured / predicted − 1
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_difference: Option<f64>,
    /// why a speed is missing, when it is
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// The striker.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StrikerSummary {
    /// initial velocity [m/s]
    pub initial_velocity_m_per_s: f64,
    /// velocity at the end (negative: it rebounded) [m/s]
    pub final_velocity_m_per_s: f64,
    /// mass [kg]
    pub mass_kg: f64,
}

/// Contact statistics.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ContactsSummary {
    /// number of contact events
    pub events: usize,
    /// mean duration of the events that ended [s]
    pub mean_duration_s: Option<f64>,
    /// the first contact event of the run: duration [s]
    pub first_duration_s: Option<f64>,
    /// largest overlap [m]
    pub first_max_overlap_m: Option<f64>,
    /// largest force [N]
    pub first_max_force_n: Option<f64>,
    /// bodies of the first event
    pub first_bodies: Option<[String; 2]>,
    /// largest overlap of any contact divided by the smaller radius
    pub max_overlap_ratio: f64,
}

/// A rerun at half the step (`--check-timestep`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TimestepCheck {
    /// the half step [s]
    pub half_timestep_s: f64,
    /// measured speed at the half step [m/s]
    pub half_step_speed_m_per_s: Option<f64>,
    /// |V(dt/2)/V(dt) − 1|
    pub relative_change: Option<f64>,
}

/// The whole summary.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// "ok", or "incomplete" when the wave was not measured (`wave.note` says why: it did
    /// not cross the window within the run, or no clear front); a failed run writes
    /// `failure.txt` instead
    pub status: &'static str,
    /// grainwave version
    pub version: String,
    /// git commit, if known
    pub git_commit: Option<String>,
    /// what was simulated, in words
    pub description: String,
    /// number of particles
    pub particles: usize,
    /// steps taken
    pub steps: u64,
    /// the time step used [s]
    pub timestep_s: f64,
    /// whether it was chosen automatically
    pub timestep_auto: bool,
    /// simulated time [s]
    pub duration_s: f64,
    /// wall-clock time of the integration [s]
    pub wall_seconds: f64,
    /// particles × steps / wall seconds
    pub particle_steps_per_second: f64,
    /// random seed
    pub seed: u64,
    /// integrator
    pub integrator: &'static str,
    /// contact model
    pub contact_model: String,
    /// restitution
    pub restitution: f64,
    /// neighbour-list builds
    pub neighbor_builds: u64,
    /// energies
    pub energy: EnergySummary,
    /// the wave
    pub wave: WaveSummary,
    /// the striker, when there is one
    #[serde(skip_serializing_if = "Option::is_none")]
    pub striker: Option<StrikerSummary>,
    /// the piston speed, when there is one [m/s]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piston_velocity_m_per_s: Option<f64>,
    /// contact statistics
    pub contacts: ContactsSummary,
    /// predictions where they apply
    pub theory: TheorySummary,
    /// half-step rerun, when asked for
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timestep_check: Option<TimestepCheck>,
    /// warnings (validity of the law, window, time step)
    pub warnings: Vec<String>,
    /// where the result came from
    pub provenance: Provenance,
}

/// Peak force per contact (i, i+1) over the run, by bead index i [N].
pub fn contact_peak_forces(o: &Outcome) -> Vec<Option<f64>> {
    let n = o.plan.spec.count();
    let mut out = vec![None; n.saturating_sub(1)];
    for e in &o.events.events {
        if let (Body::Particle(a), Body::Particle(b)) = (e.a, e.b)
            && b == a + 1
        {
            let slot = &mut out[a as usize];
            *slot = Some(slot.unwrap_or(0.0_f64).max(e.max_force_n));
        }
    }
    out
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// Speed from times over the window: the slope of position against time, fitted by least
/// squares; `None` with a note when beads are missing.
fn speed(x0: &[f64], times: &[Option<f64>], (a, b): (usize, usize)) -> Result<fit::LineFit, String> {
    let missing: Vec<usize> = (a..b).filter(|&i| times[i].is_none()).collect();
    if let Some(first) = missing.first() {
        return Err(format!(
            "the wave did not reach bead {first} within the run (raise simulation.duration or the excitation)"
        ));
    }
    let t: Vec<f64> = (a..b).map(|i| times[i].unwrap()).collect();
    let x: Vec<f64> = (a..b).map(|i| x0[i]).collect();
    fit::line(&t, &x).ok_or_else(|| "fewer than two distinct times in the window".to_string())
}

/// A short description of the chain.
pub fn describe(o: &Outcome) -> String {
    let s = &o.plan.spec;
    let shape = s.species[s.bead_species[1] as usize].shape.name();
    let exc = match s.excitation {
        grainwave_dem::chain::Excitation::Striker { velocity_m_per_s, .. } => {
            format!("struck at {velocity_m_per_s} m/s")
        }
        grainwave_dem::chain::Excitation::Piston { velocity_m_per_s } => {
            format!("driven by a piston at {velocity_m_per_s} m/s")
        }
    };
    let comp = if s.precompression_n > 0.0 {
        format!(", precompressed by {} N", s.precompression_n)
    } else {
        match s.gaps.first() {
            Some(g) if *g != 0.0 => format!(", gap {g:e} m"),
            _ => ", touching".to_string(),
        }
    };
    let law = match o.layout.pair_coeff.first().and_then(|c| c.law()) {
        Some(PairLaw::Line(_)) => " (logarithmic line contacts)".to_string(),
        Some(PairLaw::Power(p)) => format!(" (power-law contacts F = kδ^{})", p.n),
        _ => String::new(),
    };
    format!("{}-bead chain of {shape}s{law}{comp}, {exc}", s.count())
}

/// Assembles the summary.
pub fn build(o: &Outcome) -> Summary {
    let plan = &o.plan;
    let sys = &o.system;
    let (a, b) = plan.window;
    let x0 = &o.layout.x0;
    let mut warnings = plan.warnings.clone();
    let arrived = |i: usize| o.arrivals.arrival_s[i].is_some();
    let peak_fit = speed(x0, &o.arrivals.peak_s, (a, b));
    let arrival_fit = speed(x0, &o.arrivals.arrival_s, (a, b));
    let front_fit = speed(x0, &o.arrivals.level_s, (a, b));
    let all_arrived = (a..b).all(arrived);
    // the wave amplitude at each bead: its first peak, or for a monotone front its largest velocity
    let amplitude = |i: usize| o.arrivals.peak_velocity[i].unwrap_or(o.arrivals.max_velocity[i]);
    let peak_velocity = all_arrived.then(|| mean((a..b).map(amplitude))).flatten();
    let forces = contact_peak_forces(o);
    let peak_force = all_arrived
        .then(|| mean((a..b.saturating_sub(1).max(a)).filter_map(|i| forces.get(i).copied().flatten())))
        .flatten();
    let clear = peak_velocity
        .is_some_and(|v| v > plan.loaded.scenario.measure.arrival_threshold * plan.spec.excitation.speed());
    let theory = theory::report(&plan.spec, &o.layout, peak_velocity, peak_force);
    let fits = Fits {
        peak: &peak_fit,
        arrival: &arrival_fit,
        front: &front_fit,
    };
    let (speed_m_per_s, speed_stderr, speed_method, note) = measured_speed(o, &fits, clear, all_arrived);
    let (theory_name, theory_speed) = compared_theory(o, &theory);
    let relative_difference = match (speed_m_per_s, theory_speed) {
        (Some(m), Some(t)) => Some(m / t - 1.0),
        _ => None,
    };
    let contacts = contacts_summary(o);
    let ratio = contacts.max_overlap_ratio;
    let hertz = o
        .layout
        .pair_coeff
        .iter()
        .any(|c| c.law() == Some(PairLaw::Hertz));
    if hertz && ratio > 0.1 {
        warnings.push(format!(
            "overlaps reached δ/R = {ratio:.3}, beyond δ/R = 0.1 where the Hertz law is valid (small strains)"
        ));
    }
    let mut push_note = |n: &Option<String>| {
        if let Some(n) = n {
            warnings.push(n.clone());
        }
    };
    push_note(&note);
    let ledger = sys.ledger();
    let prov = Provenance::current();
    let n = sys.particles.len();
    Summary {
        status: if speed_m_per_s.is_some() {
            "ok"
        } else {
            "incomplete"
        },
        version: prov.version.clone(),
        git_commit: prov.git_commit.clone(),
        description: describe(o),
        particles: n,
        steps: sys.step_count,
        timestep_s: plan.dt_s,
        timestep_auto: plan.dt_auto,
        duration_s: sys.time,
        wall_seconds: o.wall_seconds,
        particle_steps_per_second: if o.wall_seconds > 0.0 {
            (n as f64 * sys.step_count as f64) / o.wall_seconds
        } else {
            0.0
        },
        seed: plan.loaded.scenario.simulation.seed,
        integrator: plan.integrator.name(),
        contact_model: plan.loaded.scenario.contact.model.name().to_string(),
        restitution: plan.spec.restitution,
        neighbor_builds: sys.neighbors().builds,
        energy: EnergySummary {
            initial_j: ledger.initial_j,
            final_j: sys.total_energy(),
            dissipated_j: ledger.dissipated_j,
            work_in_j: ledger.work_in_j,
            max_relative_drift: o.energy.max_relative_drift(sys),
        },
        wave: WaveSummary {
            speed_m_per_s,
            speed_stderr_m_per_s: speed_stderr,
            speed_method,
            arrival_speed_m_per_s: arrival_fit.ok().filter(|_| clear).map(|f| f.slope),
            peak_velocity_m_per_s: peak_velocity,
            peak_force_n: peak_force,
            window: [a, b],
            theory: theory_name,
            theory_speed_m_per_s: theory_speed,
            relative_difference,
            note,
        },
        striker: match plan.spec.excitation {
            grainwave_dem::chain::Excitation::Striker { .. } => Some(StrikerSummary {
                initial_velocity_m_per_s: o.striker_initial_velocity,
                final_velocity_m_per_s: sys.particles.vel[0][0],
                mass_kg: o.layout.masses[0],
            }),
            _ => None,
        },
        piston_velocity_m_per_s: match plan.spec.excitation {
            grainwave_dem::chain::Excitation::Piston { velocity_m_per_s } => Some(velocity_m_per_s),
            _ => None,
        },
        contacts,
        theory,
        timestep_check: None,
        warnings,
        provenance: prov,
    }
}

/// The three speed fits of the window: first velocity peaks, threshold arrivals and
/// crossings of `measure.front_level`.
struct Fits<'a> {
    peak: &'a Result<fit::LineFit, String>,
    arrival: &'a Result<fit::LineFit, String>,
    front: &'a Result<fit::LineFit, String>,
}

/// The measured speed, its standard error, the method that gave it and a note (why it is
/// missing, or how a monotone front was timed); `clear`: the front rose above the arrival
/// threshold; `all_arrived`: it reached every bead of the window.
#[allow(clippy::type_complexity)]
fn measured_speed(
    o: &Outcome,
    fits: &Fits,
    clear: bool,
    all_arrived: bool,
) -> (Option<f64>, Option<f64>, Option<&'static str>, Option<String>) {
    let plan = &o.plan;
    match (fits.peak, fits.arrival, clear) {
        (Ok(f), _, true) => (Some(f.slope), Some(f.slope_stderr), Some("peak"), None),
        (Err(_), _, true) if fits.front.is_ok() => {
            let f = fits.front.as_ref().unwrap();
            (
                Some(f.slope),
                Some(f.slope_stderr),
                Some("front"),
                Some(format!(
                    "the front rises monotonically (no velocity peaks): speed from the crossings of {} × the excitation speed",
                    plan.loaded.scenario.measure.front_level
                )),
            )
        }
        (Err(_), Ok(f), true) => (
            Some(f.slope),
            Some(f.slope_stderr),
            Some("arrival"),
            Some("the front rises monotonically and never reaches measure.front_level: speed from threshold arrivals".into()),
        ),
        (Err(e), _, _) if !all_arrived => (None, None, None, Some(e.clone())),
        _ => (None, None, None, Some("no clear front: the velocities in the window stay below the arrival threshold".into())),
    }
}

/// The theory the measured speed is compared with (the first of the candidates that has a
/// value; a piston compares with the shock speed first) and its speed [m/s].
fn compared_theory(o: &Outcome, theory: &TheorySummary) -> (Option<String>, Option<f64>) {
    let plan = &o.plan;
    let piston = matches!(
        plan.spec.excitation,
        grainwave_dem::chain::Excitation::Piston { .. }
    );
    let mut candidates = vec![
        (
            "discrete_speed_from_velocity",
            theory.discrete_speed_from_velocity_m_per_s,
        ),
        ("precompressed_speed", theory.precompressed_speed_m_per_s),
        ("gap_model_speed", theory.gap_model_speed_m_per_s),
        ("shock_speed", theory.shock_speed_m_per_s),
        ("sound_speed", theory.sound_speed_m_per_s),
    ];
    if piston {
        // a piston drives a shock: compare with Rankine–Hugoniot first
        candidates.rotate_left(3);
    }
    if matches!(
        plan.spec.model,
        grainwave_dem::contact::NormalModel::PowerLaw { .. }
    ) {
        // the power law has no discrete constants: Nesterenko's long-wave speed for its n
        // (the discrete chain runs ~2 % slower at n = 2, theory.md)
        candidates.push((
            "nesterenko_speed_from_velocity",
            theory.nesterenko_speed_from_velocity_m_per_s,
        ));
    }
    candidates
        .into_iter()
        .find_map(|(n, v)| v.map(|v| (Some(n.to_string()), Some(v))))
        .unwrap_or((None, None))
}

/// The contact events: counts, durations, the first contact and the largest overlap over
/// the smallest radius.
fn contacts_summary(o: &Outcome) -> ContactsSummary {
    let plan = &o.plan;
    let sys = &o.system;
    let released: Vec<f64> = o.events.events.iter().filter_map(|e| e.duration_s()).collect();
    let first = o.events.events.first();
    let body = |b: Body| match b {
        Body::Particle(i) => format!("particle {i}"),
        Body::Wall(w) => format!(
            "wall {}",
            sys.walls.get(w).map(|w| w.name.as_str()).unwrap_or("?")
        ),
    };
    let r_min = plan.spec.radii.iter().copied().fold(f64::INFINITY, f64::min);
    let max_ov = o
        .events
        .events
        .iter()
        .map(|e| e.max_overlap_m)
        .fold(0.0, f64::max);
    let ratio = max_ov / r_min;
    ContactsSummary {
        events: o.events.events.len(),
        mean_duration_s: mean(released.iter().copied()),
        first_duration_s: first.and_then(|e| e.duration_s()),
        first_max_overlap_m: first.map(|e| e.max_overlap_m),
        first_max_force_n: first.map(|e| e.max_force_n),
        first_bodies: first.map(|e| [body(e.a), body(e.b)]),
        max_overlap_ratio: ratio,
    }
}
