//! From a scenario's `[chain]`, `[contact]`, `[striker]`/`[piston]` to the engine's
//! [`ChainSpec`].
use super::schema::*;
use super::values::OneOrMany;
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::chain::{ChainSpec, EndWall, Excitation};
use grainwave_dem::{Material, Shape, Species};
use rand::SeedableRng;
use rand_distr::Distribution as _;

/// The engine material of a scenario material.
pub fn material(m: &MaterialSpec) -> Material {
    Material {
        young_modulus_pa: m.young_modulus,
        poisson_ratio: m.poisson_ratio,
        density_kg_m3: m.density,
    }
}

/// The material `[materials.NAME]`; errors name `key` and the known materials.
fn find_material<'a>(l: &'a Loaded, name: &str, key: &str) -> Result<&'a MaterialSpec, ScenarioError> {
    l.scenario.materials.get(name).ok_or_else(|| {
        let known: Vec<String> = l.scenario.materials.keys().map(|k| format!("\"{k}\"")).collect();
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

/// The chain's material when it names none: `[material]`, or the only `[materials.NAME]`.
fn default_material(l: &Loaded) -> Result<(String, MaterialSpec), ScenarioError> {
    if let Some(m) = &l.scenario.material {
        return Ok(("material".into(), *m));
    }
    if l.scenario.materials.len() == 1 {
        let (k, m) = l.scenario.materials.iter().next().unwrap();
        return Ok((k.clone(), *m));
    }
    Err(l.error_at(
        "material",
        "the chain needs a material: add a [material] section (young_modulus, poisson_ratio, density), or name one \
         of [materials.NAME] with chain.material",
    ))
}

/// Refuses a list `v` (at `key`) that does not have one value per `what` (`n` of them).
fn list_len_check<T: Clone>(
    l: &Loaded,
    key: &str,
    v: &OneOrMany<T>,
    n: usize,
    what: &str,
) -> Result<(), ScenarioError> {
    match v.list_len() {
        Some(len) if len != n => Err(l.error_at(
            key,
            format!("{len} values; a list needs one value per {what} ({n})"),
        )),
        _ => Ok(()),
    }
}

/// Builds the engine's chain description, checking every key.
pub fn to_chain_spec(l: &Loaded) -> Result<ChainSpec, ScenarioError> {
    super::built::count_build();
    let s = &l.scenario;
    let c = s
        .chain
        .as_ref()
        .ok_or_else(|| l.error_at("chain", "the scenario needs a [chain] section"))?;
    let n = c.count;
    if n < 2 {
        return Err(l.error_at("chain.count", format!("{n}; a chain needs at least 2 beads")));
    }
    if n > 50_000_000 {
        return Err(l.error_at("chain.count", format!("{n}; at most 50 million beads")));
    }
    let names = bead_material_names(l, c, n)?;
    let shape = bead_shape(l, c)?;
    let (species, bead_species) = bead_species(l, &names, shape)?;
    let radii = bead_radii(l, c, n)?;
    let masses = bead_masses(l, c, n)?;
    let gaps = bead_gaps(l, c, n)?;
    // contact
    let model = super::contact::normal_model(l)?;
    if s.contact.damping_rule != Default::default() {
        return Err(l.error_at(
            "contact.damping_rule",
            format!(
                "\"{}\": chains use the calibrated dashpot only (the rebound has contact.restitution); the LAMMPS rule is for 2-D and 3-D packings",
                s.contact.damping_rule.name()
            ),
        ));
    }
    let excitation = excitation(l)?;
    let (left_wall, right_wall, wall_material) = end_walls(l, c, &gaps, &excitation)?;
    let spec = ChainSpec {
        species,
        bead_species,
        radii,
        masses,
        gaps,
        precompression_n: c.precompression,
        left_wall,
        right_wall,
        wall_material,
        model,
        restitution: s.contact.restitution,
        excitation,
    };
    spec.validate().map_err(|e| dem_error(l, e))?;
    grainwave_dem::contact::ContactLaws::new(spec.model, spec.restitution, &spec.species, &[])
        .map_err(|e| dem_error(l, e))?;
    Ok(spec)
}

/// The material name of each of the `n` beads with the key that gave it: `chain.material`
/// (one or one per bead), the dimer's odd beads `chain.dimer.material`, else `None` (the
/// default material).
fn bead_material_names(
    l: &Loaded,
    c: &ChainSection,
    n: usize,
) -> Result<Vec<Option<(String, &'static str)>>, ScenarioError> {
    let mut names: Vec<Option<(String, &'static str)>> = vec![None; n];
    if let Some(m) = &c.material {
        list_len_check(l, "chain.material", m, n, "bead")?;
        for (i, name) in names.iter_mut().enumerate() {
            *name = Some((m.get(i), "chain.material"));
        }
    }
    if let Some(d) = &c.dimer
        && let Some(m) = &d.material
    {
        for (i, name) in names.iter_mut().enumerate() {
            if i % 2 == 1 {
                *name = Some((m.clone(), "chain.dimer.material"));
            }
        }
    }
    Ok(names)
}

/// The beads' shape (`chain.shape`, with `chain.length` for cylinders).
fn bead_shape(l: &Loaded, c: &ChainSection) -> Result<Shape, ScenarioError> {
    match c.shape {
        ShapeName::Sphere => {
            if c.length.is_some() {
                return Err(l.error_at(
                    "chain.length",
                    "a length applies to cylinders only (chain.shape = \"cylinder\")",
                ));
            }
            Ok(Shape::Sphere)
        }
        ShapeName::Cylinder => {
            let len = c.length.ok_or_else(|| {
                l.error_at("chain.length", "cylinders need a length [m], e.g. length = 3e-3")
            })?;
            if !(len.is_finite() && len > 0.0) {
                return Err(l.error_at("chain.length", format!("{len} m; it must be > 0")));
            }
            Ok(Shape::Cylinder { length_m: len })
        }
    }
}

/// One species per distinct material name (in order of first use) and each bead's species
/// index; `names` are [`bead_material_names`].
fn bead_species(
    l: &Loaded,
    names: &[Option<(String, &'static str)>],
    shape: Shape,
) -> Result<(Vec<Species>, Vec<u16>), ScenarioError> {
    let s = &l.scenario;
    let mut species: Vec<Species> = Vec::new();
    let mut bead_species = Vec::with_capacity(names.len());
    let mut default: Option<(String, MaterialSpec)> = None;
    for name in names {
        let (name, spec) = match name {
            Some((name, key)) => {
                let m = match (name.as_str(), &s.material) {
                    ("material", Some(m)) => *m,
                    _ => *find_material(l, name, key)?,
                };
                (name.clone(), m)
            }
            None => {
                if default.is_none() {
                    default = Some(default_material(l)?);
                }
                default.clone().unwrap()
            }
        };
        let idx = match species.iter().position(|sp| sp.name == name) {
            Some(i) => i,
            None => {
                species.push(Species {
                    name,
                    shape,
                    material: material(&spec),
                });
                species.len() - 1
            }
        };
        bead_species.push(idx as u16);
    }
    Ok((species, bead_species))
}

/// The `n` beads' radii: `chain.radius`, scaled by `chain.taper`^i, the dimer's odd beads
/// `chain.dimer.radius`.
fn bead_radii(l: &Loaded, c: &ChainSection, n: usize) -> Result<Vec<f64>, ScenarioError> {
    list_len_check(l, "chain.radius", &c.radius, n, "bead")?;
    let mut radii: Vec<f64> = (0..n).map(|i| c.radius.get(i)).collect();
    for (i, r) in radii.iter().enumerate() {
        if !(r.is_finite() && *r > 0.0) {
            let key = if c.radius.list_len().is_some() {
                format!("chain.radius.{i}")
            } else {
                "chain.radius".into()
            };
            return Err(l.error_at(&key, format!("{r} m; radii must be finite and > 0")));
        }
    }
    if let Some(q) = c.taper {
        if !(q.is_finite() && q > 0.0) {
            return Err(l.error_at(
                "chain.taper",
                format!("{q}; the taper ratio must be > 0 (e.g. 0.95)"),
            ));
        }
        for (i, r) in radii.iter_mut().enumerate() {
            *r *= q.powi(i as i32);
        }
    }
    if let Some(d) = &c.dimer
        && let Some(r) = d.radius
    {
        if !(r.is_finite() && r > 0.0) {
            return Err(l.error_at("chain.dimer.radius", format!("{r} m; it must be > 0")));
        }
        for (i, ri) in radii.iter_mut().enumerate() {
            if i % 2 == 1 {
                *ri = r;
            }
        }
    }
    Ok(radii)
}

/// The `n` beads' given masses (`chain.mass`, the dimer's odd beads `chain.dimer.mass`);
/// `None` where the material's density gives it.
fn bead_masses(l: &Loaded, c: &ChainSection, n: usize) -> Result<Vec<Option<f64>>, ScenarioError> {
    let mut masses: Vec<Option<f64>> = vec![None; n];
    if let Some(m) = &c.mass {
        list_len_check(l, "chain.mass", m, n, "bead")?;
        for (i, mi) in masses.iter_mut().enumerate() {
            *mi = Some(m.get(i));
        }
    }
    if let Some(d) = &c.dimer
        && let Some(m) = d.mass
    {
        for (i, mi) in masses.iter_mut().enumerate() {
            if i % 2 == 1 {
                *mi = Some(m);
            }
        }
    }
    Ok(masses)
}

/// The `n - 1` gaps between neighbours (`chain.gap`: one value, a list, or random draws
/// seeded with its seed or `simulation.seed`).
fn bead_gaps(l: &Loaded, c: &ChainSection, n: usize) -> Result<Vec<f64>, ScenarioError> {
    let s = &l.scenario;
    Ok(match &c.gap {
        GapSpec::One(g) => vec![*g; n - 1],
        GapSpec::Many(v) => {
            if v.len() != n - 1 {
                return Err(l.error_at(
                    "chain.gap",
                    format!(
                        "{} values; a list of gaps needs one value per neighbour pair ({})",
                        v.len(),
                        n - 1
                    ),
                ));
            }
            v.clone()
        }
        GapSpec::Random(r) => {
            if !(r.mean.is_finite() && r.spread.is_finite() && r.spread >= 0.0) {
                return Err(l.error_at("chain.gap", "mean must be finite and spread ≥ 0"));
            }
            let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(r.seed.unwrap_or(s.simulation.seed));
            match r.distribution {
                Distribution::Uniform => {
                    let u = rand_distr::Uniform::new_inclusive(r.mean - r.spread, r.mean + r.spread)
                        .map_err(|e| l.error_at("chain.gap", e.to_string()))?;
                    (0..n - 1).map(|_| u.sample(&mut rng)).collect()
                }
                Distribution::Normal => {
                    let d = rand_distr::Normal::new(r.mean, r.spread)
                        .map_err(|e| l.error_at("chain.gap", e.to_string()))?;
                    (0..n - 1).map(|_| d.sample(&mut rng)).collect()
                }
            }
        }
    })
}

/// The excitation: exactly one of `[striker]` and `[piston]`, moving towards the chain.
fn excitation(l: &Loaded) -> Result<Excitation, ScenarioError> {
    let s = &l.scenario;
    Ok(match (&s.striker, &s.piston) {
        (Some(st), None) => {
            if !(st.velocity.is_finite() && st.velocity > 0.0) {
                return Err(l.error_at(
                    "striker.velocity",
                    format!("{} m/s; it must be > 0 (towards the chain)", st.velocity),
                ));
            }
            Excitation::Striker {
                velocity_m_per_s: st.velocity,
                mass_kg: match st.mass {
                    StrikerMass::Bead => None,
                    StrikerMass::Value(m) => Some(m),
                },
            }
        }
        (None, Some(p)) => {
            if !(p.velocity.is_finite() && p.velocity > 0.0) {
                return Err(l.error_at(
                    "piston.velocity",
                    format!("{} m/s; it must be > 0 (into the chain)", p.velocity),
                ));
            }
            Excitation::Piston {
                velocity_m_per_s: p.velocity,
            }
        }
        _ => return Err(l.error_at("striker", "give exactly one of [striker] and [piston]")),
    })
}

/// The left and right end walls (`"auto"`: fixed when the chain is compressed, by
/// precompression or a negative gap) and the walls' material (`chain.wall_material`).
fn end_walls(
    l: &Loaded,
    c: &ChainSection,
    gaps: &[f64],
    excitation: &Excitation,
) -> Result<(EndWall, EndWall, Option<Material>), ScenarioError> {
    let compressed = c.precompression > 0.0 || gaps.iter().any(|g| *g < 0.0);
    let end = |w: WallChoice| match w {
        WallChoice::Fixed => EndWall::Fixed,
        WallChoice::None => EndWall::None,
        WallChoice::Auto => {
            if compressed {
                EndWall::Fixed
            } else {
                EndWall::None
            }
        }
    };
    if matches!(excitation, Excitation::Piston { .. }) && c.left_wall == WallChoice::Fixed {
        return Err(l.error_at(
            "chain.left_wall",
            "with a [piston] the left wall is the piston: use \"auto\"",
        ));
    }
    let wall_material = match &c.wall_material {
        None => None,
        Some(name) => Some(material(find_material(l, name, "chain.wall_material")?)),
    };
    Ok((end(c.left_wall), end(c.right_wall), wall_material))
}
