//! `[contact]` of a 2-D/3-D scenario: the normal model, restitution, tangential and rolling laws.
use super::schema::StiffnessSpec;
use super::schema_packing::TangentialName;
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::contact::NormalModel;
use grainwave_dem::contact::registry::{self, LawParams};
use grainwave_dem::contact::tangential::{Rolling, TangentialModel};

/// The normal, tangential and rolling laws of `[contact]`.
pub fn contact_laws(
    l: &Loaded,
) -> Result<(NormalModel, f64, TangentialModel, Option<Rolling>), ScenarioError> {
    let c = &l.scenario.contact;
    let model = normal_model(l)?;
    let tangential = match c.tangential {
        TangentialName::None => {
            if c.friction != 0.0 {
                return Err(l.error_at(
                    "contact.friction",
                    "a friction coefficient needs tangential forces: set contact.tangential = \"mindlin\"",
                ));
            }
            TangentialModel::None
        }
        TangentialName::Mindlin => TangentialModel::Mindlin {
            friction: c.friction,
            damping_ratio: c.tangential_damping,
        },
    };
    tangential.validate().map_err(|e| dem_error(l, e))?;
    let rolling = (c.rolling != 0.0).then_some(Rolling {
        coefficient: c.rolling,
        omega0: c.rolling_omega0,
    });
    if let Some(r) = &rolling {
        r.validate().map_err(|e| dem_error(l, e))?;
    }
    Ok((model, c.restitution, tangential, rolling))
}

/// `contact.model` with its keys, for chains and packings alike: the law's registry entry
/// builds the model, and a key the law does not read (a stiffness number for Hertz, an
/// exponent for anything but the power law) is an error naming it.
pub fn normal_model(l: &Loaded) -> Result<NormalModel, ScenarioError> {
    let c = &l.scenario.contact;
    let entry = c.model.entry();
    let stiffness = match c.stiffness {
        StiffnessSpec::Material => None,
        StiffnessSpec::Value(k) => Some(k),
    };
    let takes = |key: &str| entry.keys.contains(&key);
    if stiffness.is_some() && !takes("contact.stiffness") {
        return Err(l.error_at(
            "contact.stiffness",
            format!(
                "a stiffness number applies to {} only; \"{}\" takes its stiffness from the material",
                laws_reading("contact.stiffness"),
                entry.name
            ),
        ));
    }
    if c.exponent.is_some() && !takes("contact.exponent") {
        return Err(l.error_at(
            "contact.exponent",
            format!(
                "an exponent applies to {} only, not to \"{}\"",
                laws_reading("contact.exponent"),
                entry.name
            ),
        ));
    }
    registry::build(
        entry.name,
        &LawParams {
            stiffness,
            exponent: c.exponent,
        },
    )
    .map_err(|e| dem_error(l, e))
}

/// The laws that read `key`, as `"a" or "b"` (contact.model = …).
fn laws_reading(key: &str) -> String {
    registry::LAWS
        .iter()
        .filter(|e| e.keys.contains(&key))
        .map(|e| format!("contact.model = \"{}\"", e.name))
        .collect::<Vec<_>>()
        .join(" or ")
}
