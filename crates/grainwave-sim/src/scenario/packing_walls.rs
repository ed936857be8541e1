//! `[[walls]]` of a 2-D/3-D scenario: each wall's plane, motion and material (called by
//! [`super::packing::to_packing`]); walls given by a box `face` are placed once the box is
//! final ([`place_face_walls`]).
use super::packing::{material_named, table_d, vec_d};
use super::schema_packing::{WallKind, WallSection};
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::{Servo, SystemBuilder, Wall, WallMotion};

/// A wall given by `face = "x_lo"` etc., to be put on its face of the final box.
pub(crate) struct FaceWall {
    /// the wall's index in the builder's walls
    index: usize,
    /// the axis the face is normal to
    axis: usize,
    /// the upper (`_hi`) face, not the lower
    upper: bool,
    /// `walls.N.face`, for errors
    key: String,
}

/// `"x_lo"` → (axis 0, upper = false); errors name `key` and the valid faces.
fn parse_face<const D: usize>(l: &Loaded, key: &str, f: &str) -> Result<(usize, bool), ScenarioError> {
    let names = ["x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"];
    match names[..2 * D].iter().position(|n| *n == f) {
        Some(k) => Ok((k / 2, k % 2 == 1)),
        None => Err(l.error_at(
            key,
            format!(
                "\"{f}\" is not a face of a {D}-D box; valid: {}",
                names[..2 * D].join(", ")
            ),
        )),
    }
}

/// Adds every `[[walls]]` to `b`, in order; `g_max` is gravity's largest magnitude (for a
/// drop height) and `speed` is raised to the fastest speed a wall can give. Returns the
/// walls given by a face, still to be placed with [`place_face_walls`].
pub(crate) fn add_walls<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    g_max: f64,
    speed: &mut f64,
) -> Result<Vec<FaceWall>, ScenarioError> {
    let mut faces = Vec::new();
    for (i, w) in l.scenario.walls.iter().enumerate() {
        let key = format!("walls.{i}");
        let (point, normal) = match &w.face {
            Some(f) => {
                let (c, hi) = parse_face::<D>(l, &format!("{key}.face"), f)?;
                if !w.point.is_empty() || !w.normal.is_empty() {
                    return Err(
                        l.error_at(&format!("{key}.face"), "give face, or point and normal, not both")
                    );
                }
                let mut n = [0.0; D];
                n[c] = if hi { 1.0 } else { -1.0 };
                // placed on the final box later (a state file's box is read later)
                faces.push(FaceWall {
                    index: b.walls_mut().len(),
                    axis: c,
                    upper: hi,
                    key: format!("{key}.face"),
                });
                ([0.0; D], n)
            }
            None => (
                vec_d::<D>(l, &format!("{key}.point"), &w.point)?,
                vec_d::<D>(l, &format!("{key}.normal"), &w.normal)?,
            ),
        };
        let unit = grainwave_dem::vector::normalized(&normal).ok_or_else(|| {
            l.error_at(
                &format!("{key}.normal"),
                "the normal must be a finite vector of non-zero length",
            )
        })?;
        let motion = wall_motion::<D>(l, w, &key, &unit, g_max, speed)?;
        let material = match &w.material {
            Some(n) => Some(material_named(l, n, &format!("{key}.material"))?),
            None => None,
        };
        let mut wall =
            Wall::new(key.clone(), point, normal, motion, material).map_err(|e| dem_error(l, e))?;
        wall.name = w.name.clone().unwrap_or(key);
        b.add_wall(wall);
    }
    Ok(faces)
}

/// The value of `walls.N.k` a wall of this kind needs, or an error naming its unit `what`.
fn need(
    l: &Loaded,
    w: &WallSection,
    key: &str,
    v: Option<f64>,
    k: &str,
    what: &str,
) -> Result<f64, ScenarioError> {
    v.ok_or_else(|| {
        l.error_at(
            &format!("{key}.{k}"),
            format!("a {} wall needs `{k}` ({what})", w.kind.name()),
        )
    })
}

/// The motion of wall `key` (`walls.N`) with outward unit normal `unit`; raises `speed` to
/// the fastest speed it can have.
fn wall_motion<const D: usize>(
    l: &Loaded,
    w: &WallSection,
    key: &str,
    unit: &[f64; D],
    g_max: f64,
    speed: &mut f64,
) -> Result<WallMotion<D>, ScenarioError> {
    Ok(match w.kind {
        WallKind::Fixed => WallMotion::Fixed,
        WallKind::Velocity => {
            let v = w.velocity.as_ref().ok_or_else(|| {
                l.error_at(
                    &format!("{key}.velocity"),
                    "a velocity wall needs `velocity` [m/s]",
                )
            })?;
            let v = vec_d::<D>(l, &format!("{key}.velocity"), v)?;
            *speed = speed.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
            WallMotion::Velocity { velocity: v }
        }
        WallKind::Profile => {
            let rows = w.profile.as_ref().ok_or_else(|| {
                l.error_at(
                    &format!("{key}.profile"),
                    "a profile wall needs `profile` = [[t, vx, vy, ...], ...]",
                )
            })?;
            let (times_s, velocities) = table_d::<D>(l, &format!("{key}.profile"), rows)?;
            for v in &velocities {
                *speed = speed.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
            }
            WallMotion::Profile { times_s, velocities }
        }
        WallKind::Sine => {
            let amplitude_m = need(l, w, key, w.amplitude, "amplitude", "m")?;
            let frequency_hz = need(l, w, key, w.frequency, "frequency", "Hz")?;
            let direction = match &w.direction {
                Some(d) => grainwave_dem::vector::normalized(&vec_d::<D>(l, &format!("{key}.direction"), d)?)
                    .ok_or_else(|| l.error_at(&format!("{key}.direction"), "must have non-zero length"))?,
                None => std::array::from_fn(|c| -unit[c]),
            };
            *speed = speed.max(2.0 * std::f64::consts::PI * frequency_hz * amplitude_m);
            WallMotion::Sine {
                amplitude_m,
                frequency_hz,
                direction,
            }
        }
        WallKind::Free => free_motion::<D>(l, w, key, g_max, speed)?,
        WallKind::Servo => {
            let target = servo_target(l, w, key)?;
            let max = w.max_speed.unwrap_or(0.1);
            *speed = speed.max(max);
            WallMotion::Servo(Servo {
                target_force_n: target,
                gain: w.gain.value(),
                alpha: w.alpha,
                max_speed_m_per_s: max,
            })
        }
    })
}

/// A free wall's motion: its mass (plus a dropped weight's), external force and initial
/// speed (given, or from a drop height under gravity `g_max`); raises `speed` to it.
fn free_motion<const D: usize>(
    l: &Loaded,
    w: &WallSection,
    key: &str,
    g_max: f64,
    speed: &mut f64,
) -> Result<WallMotion<D>, ScenarioError> {
    let own_mass_kg = need(l, w, key, w.mass, "mass", "kg")?;
    let drop_mass_kg = match (w.drop_mass, w.drop_height) {
        (Some(m), Some(_)) if m.is_finite() && m > 0.0 => m,
        (Some(m), Some(_)) => {
            return Err(l.error_at(&format!("{key}.drop_mass"), format!("{m} kg; it must be > 0")));
        }
        (Some(_), None) => {
            return Err(l.error_at(
                &format!("{key}.drop_mass"),
                "a dropped weight needs `drop_height`, the height it falls from",
            ));
        }
        (None, _) => 0.0,
    };
    let mass_kg = own_mass_kg + drop_mass_kg;
    let external_force_n = match &w.force {
        Some(f) => vec_d::<D>(l, &format!("{key}.force"), f)?,
        None => [0.0; D],
    };
    let initial = match (w.speed, w.drop_height) {
        (Some(_), Some(_)) => {
            return Err(l.error_at(
                &format!("{key}.drop_height"),
                "give `speed` or `drop_height`, not both",
            ));
        }
        (Some(v), None) => v,
        (None, Some(h)) => {
            if !(h.is_finite() && h >= 0.0) {
                return Err(l.error_at(&format!("{key}.drop_height"), format!("{h} m; it must be ≥ 0")));
            }
            if g_max == 0.0 {
                return Err(l.error_at(&format!("{key}.drop_height"), "a drop height needs gravity"));
            }
            let impact = (2.0 * g_max * h).sqrt();
            if drop_mass_kg > 0.0 {
                // the weight sticks to the wall: m_d v = (m_w + m_d) v'
                -impact * drop_mass_kg / mass_kg
            } else {
                -impact
            }
        }
        (None, None) => 0.0,
    };
    *speed = speed.max(initial.abs());
    Ok(WallMotion::Free {
        mass_kg,
        external_force_n,
        initial_speed_m_per_s: initial,
    })
}

/// A servo wall's target force [N]: `target_force`, or `target_pressure` × `area`.
fn servo_target(l: &Loaded, w: &WallSection, key: &str) -> Result<f64, ScenarioError> {
    match (w.target_force, w.target_pressure, w.area) {
        (Some(f), None, _) => Ok(f),
        (None, Some(p), Some(a)) => {
            if !(a.is_finite() && a > 0.0) {
                return Err(l.error_at(&format!("{key}.area"), format!("{a} m²; it must be > 0")));
            }
            Ok(p * a)
        }
        (None, Some(_), None) => Err(l.error_at(
            &format!("{key}.area"),
            "a target pressure needs the wall `area` [m²]",
        )),
        (Some(_), Some(_), _) => Err(l.error_at(
            &format!("{key}.target_pressure"),
            "give target_force or target_pressure, not both",
        )),
        (None, None, _) => Err(l.error_at(
            &format!("{key}.target_force"),
            "a servo wall needs target_force [N] or target_pressure [Pa] with area",
        )),
    }
}

/// Puts the walls given by a face on their face of `b`'s final box, through the middle of
/// the face; refuses a periodic or open axis.
pub(crate) fn place_face_walls<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    faces: Vec<FaceWall>,
) -> Result<(), ScenarioError> {
    for FaceWall {
        index: k,
        axis: c,
        upper: hi,
        key,
    } in faces
    {
        let bx = *b.simbox_ref();
        if bx.periodic[c] {
            return Err(l.error_at(
                &key,
                format!(
                    "axis {} is periodic: a wall needs a bounded axis",
                    ["x", "y", "z"][c]
                ),
            ));
        }
        let at = if hi { bx.hi[c] } else { bx.lo[c] };
        if !at.is_finite() {
            return Err(l.error_at(
                &key,
                "the box is open on that axis: give a [box] (or a state file that records one)",
            ));
        }
        let w = &mut b.walls_mut()[k];
        let mut p = [0.0; D];
        for (d, v) in p.iter_mut().enumerate() {
            *v = if d == c { at } else { 0.5 * (bx.lo[d] + bx.hi[d]) };
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        w.point = p;
        w.point0 = p;
    }
    Ok(())
}
