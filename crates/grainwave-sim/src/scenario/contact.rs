//! `[contact]` of a 2-D/3-D scenario: the normal model, restitution, tangential and rolling laws.
use super::schema::{ModelName, StiffnessSpec};
use super::schema_packing::TangentialName;
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::contact::tangential::{Rolling, TangentialModel};
use grainwave_dem::contact::{LinearStiffness, NormalModel};

/// The normal, tangential and rolling laws of `[contact]`.
pub fn contact_laws(
    l: &Loaded,
) -> Result<(NormalModel, f64, TangentialModel, Option<Rolling>), ScenarioError> {
    let c = &l.scenario.contact;
    let model = match c.model {
        ModelName::Hertz | ModelName::HertzCylinderLog => {
            if let StiffnessSpec::Value(_) = c.stiffness {
                return Err(l.error_at(
                    "contact.stiffness",
                    "a stiffness number applies to the linear law only",
                ));
            }
            if c.model == ModelName::Hertz {
                NormalModel::Hertz
            } else {
                NormalModel::HertzCylinderLog
            }
        }
        ModelName::Linear => NormalModel::Linear(match c.stiffness {
            StiffnessSpec::Material => LinearStiffness::Material,
            StiffnessSpec::Value(k) => LinearStiffness::Pair(k),
        }),
    };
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
