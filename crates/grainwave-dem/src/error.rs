//! Engine errors: invalid setups (naming the offending item) and unstable runs.

/// An error from building or running a system.
#[derive(Debug, Clone, thiserror::Error, miette::Diagnostic)]
pub enum DemError {
    /// A parameter is out of its valid range.
    #[error("invalid {what}: {message}")]
    #[diagnostic(code(grainwave::dem::invalid))]
    Invalid {
        /// the item (key, particle, wall) that is wrong
        what: String,
        /// what is wrong and what would be valid
        message: String,
    },
    /// The integration went unstable.
    #[error("the run went unstable at step {step} (t = {time_s:.6e} s): {reason}")]
    #[diagnostic(
        code(grainwave::dem::unstable),
        help("use a smaller timestep (e.g. half the current one), or check overlaps and speeds")
    )]
    Unstable {
        /// step at which it was detected
        step: u64,
        /// simulated time [s]
        time_s: f64,
        /// what was detected
        reason: String,
    },
    /// A particle moved so far in one step that its contacts were not resolved (it may
    /// have passed through its neighbours unseen).
    #[error(
        "particle {id} moved {travel_m:.3e} m in step {step} (t = {time_s:.6e} s) at {speed_m_per_s:.3e} m/s: \
         {fraction:.3} of its radius {radius_m:.3e} m, more than the {limit} a step may move it"
    )]
    #[diagnostic(
        code(grainwave::dem::too_fast),
        help(
            "a particle that moves more than a tenth of its radius in one step can pass through its neighbours \
             without a contact being seen: give a smaller simulation.timestep, or a lower speed (striker, piston, \
             initial velocities); the automatic step keeps the excitation to a hundredth of the smallest radius per step"
        )
    )]
    TooFast {
        /// step at which it was detected
        step: u64,
        /// simulated time [s]
        time_s: f64,
        /// the particle's id
        id: u64,
        /// how far it moved in the step [m]
        travel_m: f64,
        /// its speed [m/s]
        speed_m_per_s: f64,
        /// its radius [m]
        radius_m: f64,
        /// travel / radius
        fraction: f64,
        /// the largest travel / radius allowed ([`crate::system::MAX_STEP_TRAVEL`])
        limit: f64,
    },
}

impl DemError {
    /// An invalid-parameter error.
    pub fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        DemError::Invalid {
            what: what.into(),
            message: message.into(),
        }
    }
}
