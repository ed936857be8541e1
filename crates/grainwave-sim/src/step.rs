//! The one time-step rule of every run and preparation step (chains, 2-D and 3-D packings,
//! `[[prepare.steps]]`).
//!
//! - `timestep = "auto"`: dt = min(t_c, T₀)/divisor (grainwave-theory's
//!   [`auto_timestep`](grainwave_theory::timestep::auto_timestep)), where t_c is the shortest
//!   binary contact time at the excitation speed and T₀ = 2π/ω the shortest period of a
//!   statically closed contact; the divisor is `simulation.timestep_divisor` (default 50:
//!   physics.md §3 asks for dt ≤ t_c/50 to reproduce the discrete solitary-wave constants to
//!   ~0.2 %). The step is then shortened further so that the fastest body moves at most a
//!   hundredth of the smallest radius per step (a fast striker shrinks the step rather than
//!   passing through a particle): dt ≤ `travel_s`.
//! - A given step is refused when it exceeds a fifth of the contact time
//!   (min(t_c, T₀/2)): the contact would be resolved by fewer than five steps and the peak
//!   force and restitution would be wrong. `--force` runs it anyway with a warning.
//!
//! The step count of a run is checked by [`step_count`].

use crate::RunError;
use crate::scenario::Loaded;
use grainwave_dem::system::ContactTimescales;

/// The largest step accepted, as a fraction of the contact time: dt ≤ t_c/5.
pub const LARGEST_STEP_FRACTION: f64 = 0.2;

/// What a run or a preparation step asks of the rule.
#[derive(Debug, Clone, Copy)]
pub struct StepRequest {
    /// `simulation.timestep` [s], or `None` for `"auto"`
    pub requested_s: Option<f64>,
    /// `simulation.timestep_divisor`
    pub divisor: f64,
    /// the contacts' time scales at the excitation speed
    pub timescales: ContactTimescales,
    /// the travel bound [s]: the step in which the fastest body moves a hundredth of the
    /// smallest radius (∞ when nothing moves)
    pub travel_s: f64,
    /// `--force`: run a step longer than a fifth of the contact time, with a warning
    pub force: bool,
}

/// The chosen step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// the step [s] (finite and > 0 is for the caller to check against its own message)
    pub dt_s: f64,
    /// true when chosen by the rule (`timestep = "auto"`)
    pub auto: bool,
    /// true when the travel bound, not the contact time, set the automatic step
    pub travel_limited: bool,
    /// a warning for the console and the summary (a forced long step)
    pub warning: Option<String>,
}

/// Why the rule gives no step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepProblem {
    /// `"auto"`, but no contact closes and nothing is closed: nothing to time
    NothingToTime,
    /// the given step exceeds a fifth of the contact time (and no `--force`)
    TooLong {
        /// the step asked for [s]
        dt_s: f64,
        /// the contact time [s]
        contact_s: f64,
        /// the largest accepted step [s]
        limit_s: f64,
    },
}

/// Applies the rule (module docs).
pub fn choose(r: &StepRequest) -> Result<Step, StepProblem> {
    match r.requested_s {
        None => {
            let t = match grainwave_theory::timestep::auto_timestep(
                r.timescales.collision_s,
                r.timescales.static_period_s,
                r.divisor,
            ) {
                Ok(t) => t,
                // a time scale that came out 0 or NaN (a speed or modulus outside what f64
                // resolves) gives that step, which the caller reports naming the keys
                Err(_) => r.timescales.shortest().ok_or(StepProblem::NothingToTime)? / r.divisor,
            };
            Ok(Step {
                dt_s: t.min(r.travel_s),
                auto: true,
                travel_limited: r.travel_s < t,
                warning: None,
            })
        }
        Some(dt) => {
            let mut warning = None;
            if let Some(tc) = r.timescales.contact_time()
                && dt > tc * LARGEST_STEP_FRACTION
            {
                let limit_s = tc * LARGEST_STEP_FRACTION;
                if !r.force {
                    return Err(StepProblem::TooLong {
                        dt_s: dt,
                        contact_s: tc,
                        limit_s,
                    });
                }
                warning = Some(format!(
                    "WARNING: the time step {dt:e} s exceeds a fifth of the contact time {tc:e} s (--force): results are unreliable"
                ));
            }
            Ok(Step {
                dt_s: dt,
                auto: false,
                travel_limited: false,
                warning,
            })
        }
    }
}

/// The message of [`StepProblem::NothingToTime`].
pub const NOTHING_TO_TIME: &str = "nothing moves and no contact is closed, so there is no contact time to take the step \
     from: give a timestep in s";

/// A run's error for `problem` (the scenario's `simulation.timestep` key, or the
/// [`RunError::Timestep`] that `--force` overrides).
pub fn run_error(loaded: &Loaded, problem: StepProblem) -> RunError {
    match problem {
        StepProblem::NothingToTime => loaded.error_at("simulation.timestep", NOTHING_TO_TIME).into(),
        StepProblem::TooLong {
            dt_s,
            contact_s,
            limit_s,
        } => RunError::Timestep {
            dt_s,
            contact_s,
            limit_s,
        },
    }
}

/// The number of steps of `duration_s` in steps of `dt_s`: ⌈duration/dt⌉ ≥ 1, computed in
/// f64 so that a huge count is caught before it wraps; `Err(count)` when it exceeds
/// `max_steps`.
pub fn step_count(duration_s: f64, dt_s: f64, max_steps: f64) -> Result<u64, f64> {
    let steps_f = (duration_s / dt_s).ceil().max(1.0);
    if steps_f <= max_steps {
        Ok(steps_f as u64)
    } else {
        Err(steps_f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(requested_s: Option<f64>, collision: Option<f64>, period: Option<f64>) -> StepRequest {
        StepRequest {
            requested_s,
            divisor: 50.0,
            timescales: ContactTimescales {
                collision_s: collision,
                static_period_s: period,
            },
            travel_s: f64::INFINITY,
            force: false,
        }
    }

    #[test]
    fn auto_is_the_shortest_time_scale_over_the_divisor() {
        let s = choose(&request(None, Some(1e-4), Some(5e-5))).unwrap();
        assert_eq!(s.dt_s, 5e-5 / 50.0);
        assert!(s.auto && !s.travel_limited);
        let s = choose(&request(None, Some(1e-4), None)).unwrap();
        assert_eq!(s.dt_s, 1e-4 / 50.0);
    }

    #[test]
    fn a_fast_body_shortens_the_automatic_step() {
        let mut r = request(None, Some(1e-4), None);
        r.travel_s = 1e-7;
        let s = choose(&r).unwrap();
        assert_eq!(s.dt_s, 1e-7);
        assert!(s.travel_limited);
    }

    #[test]
    fn a_degenerate_time_scale_gives_its_step_for_the_caller_to_report() {
        // an underflowed contact time (1e-300 m/s): dt = 0, which the plans refuse by name
        assert_eq!(choose(&request(None, Some(0.0), None)).unwrap().dt_s, 0.0);
    }

    #[test]
    fn auto_without_a_time_scale_is_refused() {
        assert_eq!(
            choose(&request(None, None, None)),
            Err(StepProblem::NothingToTime)
        );
    }

    #[test]
    fn a_step_over_a_fifth_of_the_contact_time_is_refused_unless_forced() {
        // contact time = min(t_c, T₀/2) = 4e-5 s, so the limit is 8e-6 s
        let r = request(Some(1e-5), Some(1e-4), Some(8e-5));
        match choose(&r) {
            Err(StepProblem::TooLong {
                limit_s, contact_s, ..
            }) => {
                assert!((limit_s - 8e-6).abs() < 1e-20);
                assert!((contact_s - 4e-5).abs() < 1e-20);
            }
            other => panic!("{other:?}"),
        }
        let ok = choose(&request(Some(8e-6), Some(1e-4), Some(8e-5))).unwrap();
        assert!(ok.warning.is_none() && !ok.auto);
        let forced = choose(&StepRequest { force: true, ..r }).unwrap();
        assert_eq!(forced.dt_s, 1e-5);
        assert!(forced.warning.unwrap().contains("--force"));
    }

    #[test]
    fn step_counts_are_checked_in_f64() {
        assert_eq!(step_count(1.0, 0.3, 1e9), Ok(4));
        assert_eq!(step_count(0.0, 0.3, 1e9), Ok(1));
        assert_eq!(step_count(1.0, 1e-12, 2e9), Err(1e12));
    }
}
