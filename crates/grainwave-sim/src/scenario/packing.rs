//! From a 2-D/3-D scenario (`[[species]]`, `[box]`, `[[walls]]`, `[gravity]`, `[contact]`,
//! `[particles]`) to the engine's [`SystemBuilder`].
//!
//! The sections are read in this order (so are their errors): species
//! ([`super::packing_species`]), box and gravity ([`super::packing_box`]), walls
//! ([`super::packing_walls`]), contact, particles ([`super::packing_particles`]), walls on
//! box faces, then `[prepare]` ([`super::prepare::generate`]).
use super::contact::contact_laws;
use super::schema::IntegratorName;
use super::schema_packing::*;
use super::{Loaded, ScenarioError};
use super::{packing_box, packing_particles, packing_species, packing_walls};
use grainwave_dem::{Integrator, Material, SystemBuilder};
use std::path::Path;

/// A packing ready to be timed: the builder (time step still to set) and what the run
/// needs to know about it.
#[derive(Debug, Clone)]
pub struct PackingSetup<const D: usize> {
    /// the system, without its time step
    pub builder: SystemBuilder<D>,
    /// integrator
    pub integrator: Integrator,
    /// the fastest speed the excitation can give a particle [m/s] (for the automatic step)
    pub characteristic_speed_m_per_s: f64,
    /// where the particles came from
    pub source: String,
    /// the particles `[prepare.lattice]` / `[prepare.mixture]` placed, when any
    pub generated: Option<String>,
}

/// The material `[materials.NAME]` (or `[material]` for `"material"`); errors name `key`.
pub(super) fn material_named(l: &Loaded, name: &str, key: &str) -> Result<Material, ScenarioError> {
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

/// The material of a species or wall that names none: `[material]`, or the only
/// `[materials.NAME]`; errors name `key`.
pub(super) fn default_material(l: &Loaded, key: &str) -> Result<Material, ScenarioError> {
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

/// `v` as a vector of the scenario's dimension; errors name `key`.
pub(super) fn vec_d<const D: usize>(l: &Loaded, key: &str, v: &[f64]) -> Result<[f64; D], ScenarioError> {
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

/// Rows `[time, D components]` split into times and vectors; errors name `key.N`.
pub(super) fn table_d<const D: usize>(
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

/// Builds the packing of a `dimension = D` scenario; `base_dir` resolves relative files.
pub fn to_packing<const D: usize>(l: &Loaded, base_dir: &Path) -> Result<PackingSetup<D>, ScenarioError> {
    super::built::count_build();
    let s = &l.scenario;
    let mut b = SystemBuilder::<D>::new();
    let radius_of = packing_species::add_species(l, &mut b)?;
    packing_box::set_box(l, &mut b)?;
    let mut speed: f64 = 0.0;
    let g_max = packing_box::set_gravity(l, &mut b)?;
    let faces = packing_walls::add_walls(l, &mut b, g_max, &mut speed)?;
    // contact
    let (model, e, tangential, rolling) = contact_laws(l)?;
    b.contact(model, e)
        .tangential(tangential, rolling)
        .velocity_arm(l.scenario.contact.velocity_arm)
        .damping_rule(s.contact.damping_rule);
    if s.contact.damping_rule != Default::default() && e == 1.0 {
        return Err(l.error_at(
            "contact.damping_rule",
            format!(
                "\"{}\" sets the dashpot of damped contacts, but contact.restitution = 1 (elastic): give a restitution < 1 or remove the key",
                s.contact.damping_rule.name()
            ),
        ));
    }
    let nd = s.simulation.numerical_damping;
    if !(nd.is_finite() && (0.0..1.0).contains(&nd)) {
        return Err(l.error_at(
            "simulation.numerical_damping",
            format!("{nd}; it must lie in [0, 1)"),
        ));
    }
    b.numerical_damping(nd);
    let mut sources = Vec::new();
    packing_particles::add_particles(l, &mut b, base_dir, &radius_of, &mut speed, &mut sources)?;
    // walls on box faces, now that the box is final
    packing_walls::place_face_walls(l, &mut b, faces)?;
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
        characteristic_speed_m_per_s: speed,
        source: sources.join(", "),
        generated,
    })
}
