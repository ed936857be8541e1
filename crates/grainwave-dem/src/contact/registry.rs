//! The normal contact laws, by name: the one table that maps a scenario's `contact.model` to
//! a [`NormalModel`] and lists the valid names. To add a law, write its file (implementing
//! [`super::law::NormalLaw`] and defining an `ENTRY`) and add one line to [`LAWS`].
use super::{NormalModel, hertz, line_log, linear, power_law};
use crate::DemError;

/// What a scenario gives a law (each law reads the keys of its [`Entry::keys`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawParams {
    /// `contact.stiffness`: a pair stiffness (N/m, or N/mⁿ for the power law); `None` =
    /// absent or "material"
    pub stiffness: Option<f64>,
    /// `contact.exponent`: n of F = kδⁿ
    pub exponent: Option<f64>,
}

/// One registered law.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// name in scenarios (`contact.model`) and summaries
    pub name: &'static str,
    /// one line for help texts and error messages
    pub description: &'static str,
    /// the scenario keys the law reads besides `contact.model` and `contact.restitution`
    pub keys: &'static [&'static str],
    /// the model from the scenario's values; errors name the key
    pub build: fn(&LawParams) -> Result<NormalModel, DemError>,
    /// true for models of this law
    pub is: fn(&NormalModel) -> bool,
}

/// Every law, in the order help texts list them.
pub const LAWS: &[Entry] = &[linear::ENTRY, hertz::ENTRY, line_log::ENTRY, power_law::ENTRY];

/// The law called `name`.
pub fn by_name(name: &str) -> Option<&'static Entry> {
    LAWS.iter().find(|e| e.name == name)
}

/// The valid names.
pub fn names() -> Vec<&'static str> {
    LAWS.iter().map(|e| e.name).collect()
}

/// The entry of a model.
pub fn of(model: &NormalModel) -> &'static Entry {
    LAWS.iter()
        .find(|e| (e.is)(model))
        .expect("every NormalModel has a registry entry")
}

/// The model called `name` from the scenario's values; an unknown name is an error on
/// `contact.model` that lists the valid names.
pub fn build(name: &str, params: &LawParams) -> Result<NormalModel, DemError> {
    match by_name(name) {
        Some(e) => (e.build)(params),
        None => Err(DemError::invalid(
            "contact.model",
            format!(
                "unknown contact law \"{name}\"; valid: {}",
                LAWS.iter()
                    .map(|e| format!("\"{}\" ({})", e.name, e.description))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}
