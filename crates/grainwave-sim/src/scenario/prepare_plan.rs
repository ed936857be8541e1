//! `[[prepare.steps]]` checked against the scenario: each step becomes a [`Plan`] (what it
//! needs from the built system, e.g. E* for a reduced pressure, still symbolic), with errors
//! that name the step's key. [`super::prepare::run_steps`] carries the plans out.
use super::prepare::{dem, positive};
use super::schema_prepare::*;
use super::{Loaded, ScenarioError};
use grainwave_dem::prepare::compress::{CompressOptions, CompressTarget, Deformation, WallCompressOptions};
use grainwave_dem::prepare::fire::FireOptions;
use grainwave_dem::prepare::{SettleOptions, strain_curve};

/// A step, checked, with what it needs from the system still symbolic.
#[derive(Debug, Clone)]
pub(super) enum Plan {
    Deposit(SettleOptions),
    Minimize(FireOptions),
    Affine(CompressOptions),
    Walls {
        walls: Vec<usize>,
        pressure: f64,
        opts: WallCompressOptions,
    },
    Tap {
        taps: usize,
        speed: f64,
        settle: SettleOptions,
    },
    CycleAffine {
        cycles: usize,
        strain: f64,
        deformation: Deformation,
        fire: FireOptions,
    },
    CycleWalls {
        cycles: usize,
        walls: Vec<usize>,
        high: f64,
        low: f64,
        opts: WallCompressOptions,
    },
    StrainCurve {
        axis: usize,
        strains: Vec<f64>,
        fire: FireOptions,
    },
}

/// One step of `[[prepare.steps]]` being checked: its section, its number (for the keys of
/// errors) and the names of the walls it may move.
struct Step<'a> {
    l: &'a Loaded,
    i: usize,
    s: &'a StepSection,
    wall_names: &'a [String],
}

impl Step<'_> {
    /// `prepare.steps.N.k`
    fn key(&self, k: &str) -> String {
        format!("prepare.steps.{}.{k}", self.i)
    }

    /// The value of `k` this kind of step needs, or an error naming `what` it is.
    fn need(&self, v: Option<f64>, k: &str, what: &str) -> Result<f64, ScenarioError> {
        v.ok_or_else(|| {
            self.l.error_at(
                &self.key(k),
                format!("a {} step needs `{k}` ({what})", self.s.kind.name()),
            )
        })
    }

    /// The settling options (`threshold`, `damping`, `max_time`) of a deposit or tap step.
    fn settle(&self) -> Result<SettleOptions, ScenarioError> {
        let (l, s) = (self.l, self.s);
        let d = SettleOptions::default();
        let o = SettleOptions {
            threshold: s.threshold.unwrap_or(d.threshold),
            damping: s.damping.unwrap_or(d.damping),
            min_time_s: None,
            max_time_s: s.max_time.unwrap_or(d.max_time_s),
            check_every: d.check_every,
        };
        positive(l, &self.key("threshold"), o.threshold, "")?;
        positive(l, &self.key("max_time"), o.max_time_s, "s")?;
        if !(0.0..1.0).contains(&o.damping) {
            return Err(l.error_at(
                &self.key("damping"),
                format!("{}; it must lie in [0, 1)", o.damping),
            ));
        }
        Ok(o)
    }

    /// The indices of the walls the step names (`walls`).
    fn walls(&self) -> Result<Vec<usize>, ScenarioError> {
        let wall_names = self.wall_names;
        self.s
            .walls
            .iter()
            .map(|n| {
                wall_names.iter().position(|w| w == n).ok_or_else(|| {
                    self.l.error_at(
                        &self.key("walls"),
                        format!(
                            "no wall named \"{n}\"; the walls are {}",
                            wall_names
                                .iter()
                                .map(|w| format!("\"{w}\""))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })
            })
            .collect()
    }

    /// The options of a servo-wall step moving `target` walls (their forces set when it runs).
    fn wall_opts(&self, target: usize) -> Result<WallCompressOptions, ScenarioError> {
        let (l, s) = (self.l, self.s);
        let o = WallCompressOptions {
            walls: Vec::new(),
            target_force_n: vec![0.0; target],
            damping: s.damping.unwrap_or(0.2),
            alpha: 0.002,
            max_speed_m_per_s: s.speed.unwrap_or(0.05),
            tolerance: s.tolerance,
            kinetic_tolerance: 1e-6,
            max_time_s: s.max_time.unwrap_or(10.0),
        };
        positive(l, &self.key("speed"), o.max_speed_m_per_s, "m/s")?;
        positive(l, &self.key("max_time"), o.max_time_s, "s")?;
        if !(0.0..1.0).contains(&o.damping) {
            return Err(l.error_at(
                &self.key("damping"),
                format!("{}; it must lie in [0, 1)", o.damping),
            ));
        }
        Ok(o)
    }
}

/// Checks step `i` (`s`) of `[[prepare.steps]]` in a `dim`-D scenario whose walls are
/// `wall_names`, and plans it.
pub(super) fn plan_step(
    l: &Loaded,
    i: usize,
    s: &StepSection,
    wall_names: &[String],
    dim: usize,
) -> Result<Plan, ScenarioError> {
    let st = Step { l, i, s, wall_names };
    let fire = FireOptions {
        force_tolerance: s.force_tolerance,
        max_steps: s.max_steps,
        ..FireOptions::default()
    };
    fire.validate()
        .map_err(|e| dem(l, &st.key("force_tolerance"), e))?;
    let deformation = match s.deformation {
        DeformationName::Isotropic => Deformation::Isotropic,
        DeformationName::X => Deformation::Uniaxial(0),
        DeformationName::Y => Deformation::Uniaxial(1),
        DeformationName::Z => Deformation::Uniaxial(2),
    };
    if let Deformation::Uniaxial(a) = deformation
        && a >= dim
    {
        return Err(l.error_at(
            &st.key("deformation"),
            format!("axis z in a {dim}-D scenario: use x or y"),
        ));
    }
    if !(s.tolerance > 0.0 && s.tolerance < 1.0) {
        return Err(l.error_at(
            &st.key("tolerance"),
            format!("{}; it must lie in (0, 1)", s.tolerance),
        ));
    }
    Ok(match s.kind {
        StepKind::Deposit => Plan::Deposit(st.settle()?),
        StepKind::Minimize => Plan::Minimize(fire),
        StepKind::Compress => plan_compress(&st, deformation, fire)?,
        StepKind::Tap => {
            let taps = s
                .taps
                .ok_or_else(|| l.error_at(&st.key("taps"), "a tap step needs `taps` (how many)"))?;
            let speed = positive(
                l,
                &st.key("speed"),
                st.need(s.speed, "speed", "kick speed [m/s]")?,
                "m/s",
            )?;
            Plan::Tap {
                taps,
                speed,
                settle: st.settle()?,
            }
        }
        StepKind::StrainCurve => plan_strain_curve(&st, deformation, fire)?,
        StepKind::Cycle => plan_cycle(&st, deformation, fire)?,
    })
}

/// A compress step: to one target (pressure, reduced pressure or packing fraction), affine
/// when it names no walls, else by servo walls (to a pressure only).
fn plan_compress(st: &Step, deformation: Deformation, fire: FireOptions) -> Result<Plan, ScenarioError> {
    let (l, s) = (st.l, st.s);
    let target = match (s.pressure, s.reduced_pressure, s.packing_fraction) {
        (Some(p), None, None) => CompressTarget::Pressure(positive(l, &st.key("pressure"), p, "Pa")?),
        (None, Some(r), None) => {
            // resolved against E* when the system exists; carried as a negative marker
            CompressTarget::Pressure(-positive(l, &st.key("reduced_pressure"), r, "")?)
        }
        (None, None, Some(f)) => {
            if !(f > 0.0 && f < 1.0) {
                return Err(l.error_at(&st.key("packing_fraction"), format!("{f}; it must lie in (0, 1)")));
            }
            CompressTarget::PackingFraction(f)
        }
        _ => {
            return Err(l.error_at(
                &st.key("pressure"),
                "a compress step needs one target: pressure [Pa], reduced_pressure (p/E*) or packing_fraction",
            ));
        }
    };
    Ok(if s.walls.is_empty() {
        let mut o = CompressOptions::new(target);
        o.deformation = deformation;
        o.pressure_tolerance = s.tolerance;
        o.fire = fire;
        Plan::Affine(o)
    } else {
        let pressure = match target {
            CompressTarget::Pressure(p) => p,
            CompressTarget::PackingFraction(_) => {
                return Err(l.error_at(
                    &st.key("packing_fraction"),
                    "servo walls compress to a pressure: give pressure or reduced_pressure, or drop `walls` for an affine compression",
                ));
            }
        };
        let w = st.walls()?;
        Plan::Walls {
            opts: st.wall_opts(w.len())?,
            walls: w,
            pressure,
        }
    })
}

/// A strain_curve step: strains (a list, or a log range) of one axis.
fn plan_strain_curve(st: &Step, deformation: Deformation, fire: FireOptions) -> Result<Plan, ScenarioError> {
    let (l, s) = (st.l, st.s);
    let axis = match deformation {
        Deformation::Uniaxial(a) => a,
        Deformation::Isotropic => {
            return Err(l.error_at(
                &st.key("deformation"),
                "a strain_curve step strains one axis: give deformation = \"x\", \"y\" or \"z\"",
            ));
        }
    };
    let strains = match (&s.strains, &s.strain_range) {
        (Some(v), None) => v.clone(),
        (None, Some(r)) if r.len() == 2 => strain_curve::log_strains(r[0], r[1], s.points.unwrap_or(12))
            .map_err(|e| dem(l, &st.key("strain_range"), e))?,
        (None, Some(r)) => {
            return Err(l.error_at(
                &st.key("strain_range"),
                format!("{} values; give [first, last]", r.len()),
            ));
        }
        (None, None) => {
            return Err(l.error_at(
                &st.key("strains"),
                "a strain_curve step needs `strains` (a list) or `strain_range` = [first, last]",
            ));
        }
        (Some(_), Some(_)) => {
            return Err(l.error_at(&st.key("strain_range"), "give strains or strain_range, not both"));
        }
    };
    strain_curve::check_strains(&strains).map_err(|e| dem(l, &st.key("strains"), e))?;
    Ok(Plan::StrainCurve { axis, strains, fire })
}

/// A cycle step: affine strain cycles when it names no walls, else servo walls between a
/// high and a low pressure.
fn plan_cycle(st: &Step, deformation: Deformation, fire: FireOptions) -> Result<Plan, ScenarioError> {
    let (l, s) = (st.l, st.s);
    let cycles = s
        .cycles
        .ok_or_else(|| l.error_at(&st.key("cycles"), "a cycle step needs `cycles` (how many)"))?;
    Ok(if s.walls.is_empty() {
        let strain = st.need(s.strain, "strain", "volumetric strain ΔV/V of each cycle")?;
        if !(strain > 0.0 && strain < 0.5) {
            return Err(l.error_at(&st.key("strain"), format!("{strain}; it must lie in (0, 0.5)")));
        }
        Plan::CycleAffine {
            cycles,
            strain,
            deformation,
            fire,
        }
    } else {
        let high = positive(
            l,
            &st.key("pressure"),
            st.need(s.pressure, "pressure", "loaded pressure [Pa]")?,
            "Pa",
        )?;
        let low = positive(
            l,
            &st.key("low_pressure"),
            st.need(s.low_pressure, "low_pressure", "unloaded pressure [Pa]")?,
            "Pa",
        )?;
        if low >= high {
            return Err(l.error_at(
                &st.key("low_pressure"),
                format!("{low} Pa; it must be below pressure = {high} Pa"),
            ));
        }
        let w = st.walls()?;
        Plan::CycleWalls {
            opts: st.wall_opts(w.len())?,
            cycles,
            walls: w,
            high,
            low,
        }
    })
}

/// Checks every step against the scenario (called when a scenario loads).
pub fn check_steps(l: &Loaded, wall_names: &[String], dim: usize) -> Result<(), ScenarioError> {
    if let Some(p) = &l.scenario.prepare {
        for (i, s) in p.steps.iter().enumerate() {
            plan_step(l, i, s, wall_names, dim)?;
        }
    }
    Ok(())
}
