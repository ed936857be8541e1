//! `[particles]` of a 2-D/3-D scenario: a state file and explicit particles (called by
//! [`super::packing::to_packing`]).
use super::packing::vec_d;
use super::schema_packing::ParticlesSection;
use super::{Loaded, ScenarioError};
use grainwave_dem::SystemBuilder;
use std::path::{Path, PathBuf};

/// The index of species `name` (the only species when `None`); errors name `key`.
fn species_index(l: &Loaded, name: Option<&str>, key: &str) -> Result<u16, ScenarioError> {
    let s = &l.scenario;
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
}

/// Adds the particles of `[particles]` to `b`: those of the state file (resolved against
/// `base_dir`; its box becomes `b`'s when the scenario gives none), then the listed ones
/// (`radius_of`: each species' default radius). Raises `speed` to the fastest particle and
/// pushes a description of each source onto `sources`.
pub(crate) fn add_particles<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    base_dir: &Path,
    radius_of: &[Option<f64>],
    speed: &mut f64,
    sources: &mut Vec<String>,
) -> Result<(), ScenarioError> {
    let parts = l.scenario.particles.clone().unwrap_or_default();
    if let Some(file) = &parts.file {
        sources.push(add_file_particles::<D>(l, b, base_dir, file, speed)?);
    }
    add_listed_particles::<D>(l, b, &parts, radius_of, speed)?;
    if !parts.list.is_empty() {
        sources.push(format!("{} listed particles", parts.list.len()));
    }
    Ok(())
}

/// Adds the particles of state file `file` (`particles.file`) to `b`, with their ids and
/// fixed flags, and the file's box when the scenario gives none; returns "N particles from
/// PATH".
fn add_file_particles<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    base_dir: &Path,
    file: &str,
    speed: &mut f64,
) -> Result<String, ScenarioError> {
    let s = &l.scenario;
    let path: PathBuf = if Path::new(file).is_absolute() {
        PathBuf::from(file)
    } else {
        base_dir.join(file)
    };
    let t = grainwave_io::state::read(&path, D).map_err(|e| l.error_at("particles.file", e.to_string()))?;
    let names: Vec<&str> = s.species.iter().map(|sp| sp.name.as_str()).collect();
    for i in 0..t.len() {
        let sp = match t
            .species_index(i, &names)
            .map_err(|m| l.error_at("particles.file", format!("{}: {m}", path.display())))?
        {
            Some(k) => k as u16,
            None => species_index(l, None, "particles.file")?,
        };
        let pos: [f64; D] = std::array::from_fn(|c| t.pos[c][i]);
        let vel: [f64; D] = std::array::from_fn(|c| t.vel[c][i]);
        *speed = speed.max(vel.iter().map(|x| x * x).sum::<f64>().sqrt());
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
    Ok(format!("{} particles from {}", t.len(), path.display()))
}

/// Adds the particles of `[[particles.list]]` to `b`, after those of the state file.
fn add_listed_particles<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
    parts: &ParticlesSection,
    radius_of: &[Option<f64>],
    speed: &mut f64,
) -> Result<(), ScenarioError> {
    let file_particles = b.particles().len();
    for (i, p) in parts.list.iter().enumerate() {
        let key = format!("particles.list.{i}");
        let sp = species_index(l, p.species.as_deref(), &format!("{key}.species"))?;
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
        *speed = speed.max(vel.iter().map(|x| x * x).sum::<f64>().sqrt());
        if let Some(m) = p.mass
            && !(m.is_finite() && m > 0.0)
        {
            return Err(l.error_at(&format!("{key}.mass"), format!("{m} kg; a mass must be positive")));
        }
        if let Some(id) = p.id {
            super::ids::check_list_id(l, b, &key, id, file_particles)?;
        }
        let k = b.add_particle(pos, vel, r, sp, p.mass);
        if let Some(id) = p.id {
            b.set_particle_id(k, id);
        }
        if p.fixed {
            b.fix_particle(k);
        }
    }
    Ok(())
}
