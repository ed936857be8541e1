//! From a 2-D/3-D scenario (`[[species]]`, `[box]`, `[[walls]]`, `[gravity]`, `[contact]`,
//! `[particles]`) to the engine's [`SystemBuilder`].
use super::contact::contact_laws;
use super::schema::IntegratorName;
use super::schema_packing::*;
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::{
    Gravity, Integrator, Material, Servo, Shape, SimBox, Species, SystemBuilder, Wall, WallMotion,
};
use std::path::{Path, PathBuf};

/// A packing ready to be timed: the builder (time step still to set) and what the run
/// needs to know about it.
#[derive(Debug, Clone)]
pub struct PackingSetup<const D: usize> {
    /// the system, without its time step
    pub builder: SystemBuilder<D>,
    /// integrator
    pub integrator: Integrator,
    /// the fastest speed the excitation can give a particle [m/s] (for the automatic step)
    pub characteristic_speed_m_s: f64,
    /// where the particles came from
    pub source: String,
    /// the particles `[prepare.lattice]` / `[prepare.mixture]` placed, when any
    pub generated: Option<String>,
}

fn material_named(l: &Loaded, name: &str, key: &str) -> Result<Material, ScenarioError> {
    let s = &l.scenario;
    if let (Some(m), "material") = (&s.material, name) {
        return Ok(super::chain::material(m));
    }
    s.materials.get(name).map(super::chain::material).ok_or_else(|| {
        let known: Vec<String> = s.materials.keys().map(|k| format!("\"{k}\"")).collect();
        l.error_at(
            key,
            format!(
                "no material named \"{name}\"; define [materials.{name}]{}",
                if known.is_empty() {
                    String::new()
                } else {
                    format!(" or use one of {}", known.join(", "))
                }
            ),
        )
    })
}

fn default_material(l: &Loaded, key: &str) -> Result<Material, ScenarioError> {
    let s = &l.scenario;
    if let Some(m) = &s.material {
        return Ok(super::chain::material(m));
    }
    if s.materials.len() == 1 {
        return Ok(super::chain::material(s.materials.values().next().unwrap()));
    }
    Err(l.error_at(
        key,
        "name a material: add `material = \"NAME\"` (from [materials.NAME]) or a [material] section",
    ))
}

fn vec_d<const D: usize>(l: &Loaded, key: &str, v: &[f64]) -> Result<[f64; D], ScenarioError> {
    vector_of::<D>(v).ok_or_else(|| {
        l.error_at(
            key,
            format!(
                "{} values; this is a {D}-D scenario, so give {D} ({v:?})",
                v.len()
            ),
        )
    })
}

fn table_d<const D: usize>(
    l: &Loaded,
    key: &str,
    rows: &[Vec<f64>],
) -> Result<(Vec<f64>, Vec<[f64; D]>), ScenarioError> {
    let mut t = Vec::new();
    let mut v = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.len() != D + 1 {
            return Err(l.error_at(
                &format!("{key}.{i}"),
                format!(
                    "{} values; each row is [time, {D} components] ({} values)",
                    r.len(),
                    D + 1
                ),
            ));
        }
        t.push(r[0]);
        v.push(std::array::from_fn(|c| r[c + 1]));
    }
    Ok((t, v))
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

/// Builds the packing of a `dimension = D` scenario; `base_dir` resolves relative files.
pub fn to_packing<const D: usize>(l: &Loaded, base_dir: &Path) -> Result<PackingSetup<D>, ScenarioError> {
    super::built::count_build();
    let s = &l.scenario;
    let mut b = SystemBuilder::<D>::new();
    if s.species.is_empty() {
        return Err(l.error_at(
            "species",
            "a 2-D/3-D scenario needs at least one [[species]] (name, shape, material, radius)",
        ));
    }
    let mut radius_of = Vec::new();
    for (i, sp) in s.species.iter().enumerate() {
        let key = format!("species.{i}");
        if s.species[..i].iter().any(|o| o.name == sp.name) {
            return Err(l.error_at(
                &format!("{key}.name"),
                format!("a second species named \"{}\"", sp.name),
            ));
        }
        let material = match &sp.material {
            Some(n) => material_named(l, n, &format!("{key}.material"))?,
            None => default_material(l, &format!("{key}.material"))?,
        };
        let shape = match sp.shape {
            SpeciesShape::Sphere => {
                if sp.length.is_some() {
                    return Err(l.error_at(
                        &format!("{key}.length"),
                        "a length applies to cylinders and disks only",
                    ));
                }
                Shape::Sphere
            }
            SpeciesShape::Cylinder | SpeciesShape::Disk => {
                let len = sp.length.ok_or_else(|| {
                    l.error_at(
                        &format!("{key}.length"),
                        "cylinders and disks need a length (thickness) [m]",
                    )
                })?;
                if !(len.is_finite() && len > 0.0) {
                    return Err(l.error_at(&format!("{key}.length"), format!("{len} m; it must be > 0")));
                }
                if D == 3 {
                    return Err(l.error_at(
                        &format!("{key}.shape"),
                        "cylinders lie in a plane with their axes normal to it: use dimension = 2",
                    ));
                }
                Shape::Cylinder { length_m: len }
            }
        };
        if let Some(r) = sp.radius
            && !(r.is_finite() && r > 0.0)
        {
            return Err(l.error_at(&format!("{key}.radius"), format!("{r} m; it must be > 0")));
        }
        radius_of.push(sp.radius);
        let species = Species {
            name: sp.name.clone(),
            shape,
            material,
        };
        species.validate().map_err(|e| dem_error(l, e))?;
        b.add_species(species);
    }
    // box
    let mut simbox = SimBox::<D>::open();
    let mut box_walls = Vec::new();
    if let Some(bx) = &s.simbox {
        let size = vec_d::<D>(l, "box.size", &bx.size)?;
        let lo = match &bx.lo {
            Some(v) => vec_d::<D>(l, "box.lo", v)?,
            None => [0.0; D],
        };
        let periodic: [bool; D] = match &bx.periodic {
            Some(p) if p.len() == D => std::array::from_fn(|c| p[c]),
            Some(p) => return Err(l.error_at("box.periodic", format!("{} flags; give {D}", p.len()))),
            None => [false; D],
        };
        let hi: [f64; D] = std::array::from_fn(|c| lo[c] + size[c]);
        simbox = SimBox::new(lo, hi, periodic).map_err(|e| dem_error(l, e))?;
        if bx.walls {
            let names = ["x", "y", "z"];
            for c in 0..D {
                if periodic[c] {
                    continue;
                }
                for (side, p, sign) in [("lo", lo, -1.0), ("hi", hi, 1.0)] {
                    let mut n = [0.0; D];
                    n[c] = sign;
                    box_walls.push((format!("box_{}{side}", names[c]), p, n));
                }
            }
        }
    }
    b.simbox(simbox);
    let mut speed: f64 = 0.0;
    for (name, p, n) in box_walls {
        b.add_wall(Wall::new(name, p, n, WallMotion::Fixed, None).map_err(|e| dem_error(l, e))?);
    }
    // gravity
    let g: Gravity<D> = match &s.gravity {
        None => Gravity::default(),
        Some(gs) => match (&gs.vector, &gs.table) {
            (Some(v), None) => Gravity::Constant(vec_d::<D>(l, "gravity.vector", v)?),
            (None, Some(t)) => {
                let (times_s, values) = table_d::<D>(l, "gravity.table", t)?;
                Gravity::Table { times_s, values }
            }
            (None, None) => return Err(l.error_at("gravity", "give gravity.vector or gravity.table")),
            (Some(_), Some(_)) => {
                return Err(l.error_at("gravity.table", "give gravity.vector or gravity.table, not both"));
            }
        },
    };
    g.validate().map_err(|e| dem_error(l, e))?;
    let g_max = match &g {
        Gravity::Constant(v) => v.iter().map(|x| x * x).sum::<f64>().sqrt(),
        Gravity::Table { values, .. } => values
            .iter()
            .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
            .fold(0.0, f64::max),
    };
    b.gravity_profile(g);
    // walls
    let mut faces: Vec<(usize, usize, bool, String)> = Vec::new();
    for (i, w) in s.walls.iter().enumerate() {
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
                // placed on the final box below (a state file's box is read later)
                faces.push((b.walls_mut().len(), c, hi, format!("{key}.face")));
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
        let need = |v: Option<f64>, k: &str, what: &str| {
            v.ok_or_else(|| {
                l.error_at(
                    &format!("{key}.{k}"),
                    format!("a {} wall needs `{k}` ({what})", w.kind.name()),
                )
            })
        };
        let motion = match w.kind {
            WallKind::Fixed => WallMotion::Fixed,
            WallKind::Velocity => {
                let v = w.velocity.as_ref().ok_or_else(|| {
                    l.error_at(
                        &format!("{key}.velocity"),
                        "a velocity wall needs `velocity` [m/s]",
                    )
                })?;
                let v = vec_d::<D>(l, &format!("{key}.velocity"), v)?;
                speed = speed.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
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
                    speed = speed.max(v.iter().map(|x| x * x).sum::<f64>().sqrt());
                }
                WallMotion::Profile { times_s, velocities }
            }
            WallKind::Sine => {
                let amplitude_m = need(w.amplitude, "amplitude", "m")?;
                let frequency_hz = need(w.frequency, "frequency", "Hz")?;
                let direction = match &w.direction {
                    Some(d) => {
                        grainwave_dem::vector::normalized(&vec_d::<D>(l, &format!("{key}.direction"), d)?)
                            .ok_or_else(|| {
                                l.error_at(&format!("{key}.direction"), "must have non-zero length")
                            })?
                    }
                    None => std::array::from_fn(|c| -unit[c]),
                };
                speed = speed.max(2.0 * std::f64::consts::PI * frequency_hz * amplitude_m);
                WallMotion::Sine {
                    amplitude_m,
                    frequency_hz,
                    direction,
                }
            }
            WallKind::Free => {
                let own_mass_kg = need(w.mass, "mass", "kg")?;
                let drop_mass_kg = match (w.drop_mass, w.drop_height) {
                    (Some(m), Some(_)) if m.is_finite() && m > 0.0 => m,
                    (Some(m), Some(_)) => {
                        return Err(
                            l.error_at(&format!("{key}.drop_mass"), format!("{m} kg; it must be > 0"))
                        );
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
                            return Err(
                                l.error_at(&format!("{key}.drop_height"), format!("{h} m; it must be ≥ 0"))
                            );
                        }
                        if g_max == 0.0 {
                            return Err(
                                l.error_at(&format!("{key}.drop_height"), "a drop height needs gravity")
                            );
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
                speed = speed.max(initial.abs());
                WallMotion::Free {
                    mass_kg,
                    external_force_n,
                    initial_speed_m_s: initial,
                }
            }
            WallKind::Servo => {
                let target = match (w.target_force, w.target_pressure, w.area) {
                    (Some(f), None, _) => f,
                    (None, Some(p), Some(a)) => {
                        if !(a.is_finite() && a > 0.0) {
                            return Err(l.error_at(&format!("{key}.area"), format!("{a} m²; it must be > 0")));
                        }
                        p * a
                    }
                    (None, Some(_), None) => {
                        return Err(l.error_at(
                            &format!("{key}.area"),
                            "a target pressure needs the wall `area` [m²]",
                        ));
                    }
                    (Some(_), Some(_), _) => {
                        return Err(l.error_at(
                            &format!("{key}.target_pressure"),
                            "give target_force or target_pressure, not both",
                        ));
                    }
                    (None, None, _) => {
                        return Err(l.error_at(
                            &format!("{key}.target_force"),
                            "a servo wall needs target_force [N] or target_pressure [Pa] with area",
                        ));
                    }
                };
                let max = w.max_speed.unwrap_or(0.1);
                speed = speed.max(max);
                WallMotion::Servo(Servo {
                    target_force_n: target,
                    gain: w.gain.value(),
                    alpha: w.alpha,
                    max_speed_m_s: max,
                })
            }
        };
        let material = match &w.material {
            Some(n) => Some(material_named(l, n, &format!("{key}.material"))?),
            None => None,
        };
        let mut wall =
            Wall::new(key.clone(), point, normal, motion, material).map_err(|e| dem_error(l, e))?;
        wall.name = w.name.clone().unwrap_or(key);
        b.add_wall(wall);
    }
    // contact
    let (model, e, tangential, rolling) = contact_laws(l)?;
    b.contact(model, e).tangential(tangential, rolling);
    let nd = s.simulation.numerical_damping;
    if !(nd.is_finite() && (0.0..1.0).contains(&nd)) {
        return Err(l.error_at(
            "simulation.numerical_damping",
            format!("{nd}; it must lie in [0, 1)"),
        ));
    }
    b.numerical_damping(nd);
    // particles
    let parts = s.particles.clone().unwrap_or_default();
    let species_index = |name: Option<&str>, key: &str| -> Result<u16, ScenarioError> {
        match name {
            Some(n) => s
                .species
                .iter()
                .position(|sp| sp.name == n)
                .map(|i| i as u16)
                .ok_or_else(|| {
                    let known: Vec<String> = s.species.iter().map(|sp| format!("\"{}\"", sp.name)).collect();
                    l.error_at(
                        key,
                        format!("no species named \"{n}\"; the species are {}", known.join(", ")),
                    )
                }),
            None if s.species.len() == 1 => Ok(0),
            None => Err(l.error_at(key, "several species exist: name one")),
        }
    };
    let mut sources = Vec::new();
    if let Some(file) = &parts.file {
        let path: PathBuf = if Path::new(file).is_absolute() {
            PathBuf::from(file)
        } else {
            base_dir.join(file)
        };
        let t =
            grainwave_io::state::read(&path, D).map_err(|e| l.error_at("particles.file", e.to_string()))?;
        let names: Vec<&str> = s.species.iter().map(|sp| sp.name.as_str()).collect();
        for i in 0..t.len() {
            let sp = match t
                .species_index(i, &names)
                .map_err(|m| l.error_at("particles.file", format!("{}: {m}", path.display())))?
            {
                Some(k) => k as u16,
                None => species_index(None, "particles.file")?,
            };
            let pos: [f64; D] = std::array::from_fn(|c| t.pos[c][i]);
            let vel: [f64; D] = std::array::from_fn(|c| t.vel[c][i]);
            speed = speed.max(vel.iter().map(|x| x * x).sum::<f64>().sqrt());
            let k = b.add_particle(pos, vel, t.radius[i], sp, None);
            if let Some(&id) = t.id.get(i) {
                b.set_particle_id(k, id);
            }
            if t.fixed.get(i).copied().unwrap_or(false) {
                b.fix_particle(k);
            }
        }
        // a state's own box (a compressed packing's cell) when the scenario gives none
        if s.simbox.is_none()
            && let Some(sb) = &t.simbox
        {
            let lo: [f64; D] = std::array::from_fn(|c| sb.lo[c]);
            let hi: [f64; D] = std::array::from_fn(|c| sb.hi[c]);
            let per: [bool; D] = std::array::from_fn(|c| sb.periodic.as_ref().is_some_and(|p| p[c]));
            let bx = grainwave_dem::SimBox::new(lo, hi, per).map_err(|e| {
                l.error_at(
                    "particles.file",
                    format!("{}: the recorded box: {e}", path.display()),
                )
            })?;
            b.simbox(bx);
        }
        sources.push(format!("{} particles from {}", t.len(), path.display()));
    }
    let file_particles = b.particles().len();
    for (i, p) in parts.list.iter().enumerate() {
        let key = format!("particles.list.{i}");
        let sp = species_index(p.species.as_deref(), &format!("{key}.species"))?;
        let pos = vec_d::<D>(l, &format!("{key}.position"), &p.position)?;
        let vel = match &p.velocity {
            Some(v) => vec_d::<D>(l, &format!("{key}.velocity"), v)?,
            None => [0.0; D],
        };
        let r = p.radius.or(radius_of[sp as usize]).ok_or_else(|| {
            l.error_at(
                &format!("{key}.radius"),
                "give the particle a radius, or its species a default radius",
            )
        })?;
        speed = speed.max(vel.iter().map(|x| x * x).sum::<f64>().sqrt());
        if let Some(m) = p.mass
            && !(m.is_finite() && m > 0.0)
        {
            return Err(l.error_at(&format!("{key}.mass"), format!("{m} kg; a mass must be positive")));
        }
        if let Some(id) = p.id {
            super::ids::check_list_id(l, &b, &key, id, file_particles)?;
        }
        let k = b.add_particle(pos, vel, r, sp, p.mass);
        if let Some(id) = p.id {
            b.set_particle_id(k, id);
        }
        if p.fixed {
            b.fix_particle(k);
        }
    }
    if !parts.list.is_empty() {
        sources.push(format!("{} listed particles", parts.list.len()));
    }
    // walls on box faces, now that the box is final
    for (k, c, hi, key) in faces {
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
    let generated = super::prepare::generate(l, &mut b, &radius_of)?;
    if let Some(g) = &generated {
        sources.push(g.clone());
    }
    if b.particles().is_empty() {
        return Err(l.error_at(
            "particles",
            "the scenario has no particles: give [particles] file or list, or [prepare.lattice] / [prepare.mixture]",
        ));
    }
    let wall_names: Vec<String> = b.walls_mut().iter().map(|w| w.name.clone()).collect();
    super::prepare::check_steps(l, &wall_names, D)?;
    let integrator = match s.simulation.integrator {
        IntegratorName::VelocityVerlet => Integrator::VelocityVerlet,
        IntegratorName::Euler => Integrator::Euler,
    };
    b.integrator(integrator);
    Ok(PackingSetup {
        builder: b,
        integrator,
        characteristic_speed_m_s: speed,
        source: sources.join(", "),
        generated,
    })
}
