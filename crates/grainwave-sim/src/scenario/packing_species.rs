//! `[[species]]` of a 2-D/3-D scenario: each one checked and added to the builder
//! (called by [`super::packing::to_packing`]).
use super::packing::{default_material, material_named};
use super::schema_packing::{SpeciesSection, SpeciesShape};
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::{Shape, Species, SystemBuilder};

/// Adds every `[[species]]` to `b`, in order, and returns each one's default radius (the
/// particles that give none take it); refuses a scenario without species.
pub(crate) fn add_species<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
) -> Result<Vec<Option<f64>>, ScenarioError> {
    let s = &l.scenario;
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
        let shape = species_shape::<D>(l, sp, &key)?;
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
    Ok(radius_of)
}

/// The shape of species `key` (`species.N`): a sphere takes no length; a cylinder or disk
/// needs a positive length and a 2-D scenario.
fn species_shape<const D: usize>(l: &Loaded, sp: &SpeciesSection, key: &str) -> Result<Shape, ScenarioError> {
    match sp.shape {
        SpeciesShape::Sphere => {
            if sp.length.is_some() {
                return Err(l.error_at(
                    &format!("{key}.length"),
                    "a length applies to cylinders and disks only",
                ));
            }
            Ok(Shape::Sphere)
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
            Ok(Shape::Cylinder { length_m: len })
        }
    }
}
