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
    // materials per bead: explicit names, the dimer's odd beads, else the default material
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
    let shape = match c.shape {
        ShapeName::Sphere => {
            if c.length.is_some() {
                return Err(l.error_at(
                    "chain.length",
                    "a length applies to cylinders only (chain.shape = \"cylinder\")",
                ));
            }
            Shape::Sphere
        }
        ShapeName::Cylinder => {
            let len = c.length.ok_or_else(|| {
                l.error_at("chain.length", "cylinders need a length [m], e.g. length = 3e-3")
            })?;
            if !(len.is_finite() && len > 0.0) {
                return Err(l.error_at("chain.length", format!("{len} m; it must be > 0")));
            }
            Shape::Cylinder { length_m: len }
        }
    };
    let mut species: Vec<Species> = Vec::new();
    let mut bead_species = Vec::with_capacity(n);
    let mut default: Option<(String, MaterialSpec)> = None;
    for name in &names {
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
    // radii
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
    // masses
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
    // gaps
    let gaps: Vec<f64> = match &c.gap {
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
    };
    // contact
    let model = super::contact::normal_model(l)?;
    // excitation
    let excitation = match (&s.striker, &s.piston) {
        (Some(st), None) => {
            if !(st.velocity.is_finite() && st.velocity > 0.0) {
                return Err(l.error_at(
                    "striker.velocity",
                    format!("{} m/s; it must be > 0 (towards the chain)", st.velocity),
                ));
            }
            Excitation::Striker {
                velocity_m_s: st.velocity,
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
                velocity_m_s: p.velocity,
            }
        }
        _ => return Err(l.error_at("striker", "give exactly one of [striker] and [piston]")),
    };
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
    let spec = ChainSpec {
        species,
        bead_species,
        radii,
        masses,
        gaps,
        precompression_n: c.precompression,
        left_wall: end(c.left_wall),
        right_wall: end(c.right_wall),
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
