//! Errors of a run or sweep.

/// Why a run could not be set up, finished or written.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum RunError {
    /// The scenario is invalid.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The engine refused the setup or the run went unstable.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Dem(#[from] grainwave_dem::DemError),
    /// Writing outputs failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Io(#[from] grainwave_io::IoError),
    /// Drawing a plot failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plot(#[from] grainwave_io::plot::PlotError),
    /// The time step is too large for the contacts.
    #[error(
        "simulation.timestep = {dt_s:e} s is larger than a fifth of the shortest contact time ({contact_s:e} s)"
    )]
    #[diagnostic(
        code(grainwave::run::timestep),
        help("use timestep = \"auto\" or a step ≤ {limit_s:e} s; --force runs it anyway")
    )]
    Timestep {
        /// the step asked for [s]
        dt_s: f64,
        /// shortest contact time [s]
        contact_s: f64,
        /// largest accepted step [s]
        limit_s: f64,
    },
    /// A checkpoint cannot continue this run.
    #[error("cannot resume from `{}`: {message}", path.display())]
    #[diagnostic(
        code(grainwave::run::restart),
        help(
            "resume with the scenario (and --set overrides) that wrote the checkpoint; checkpoints come from `grainwave run --checkpoint-every`"
        )
    )]
    Restart {
        /// the checkpoint file
        path: std::path::PathBuf,
        /// what does not fit
        message: String,
    },
    /// A cluster sweep's folder or manifest is unusable ([`crate::sweep::cluster`]).
    #[error("{}: {message}", path.display())]
    #[diagnostic(code(grainwave::sweep::folder), help("{help}"))]
    Sweep {
        /// the sweep folder or the file in it
        path: std::path::PathBuf,
        /// what is wrong
        message: String,
        /// what would be valid
        help: String,
    },
    /// The run was interrupted.
    #[error("interrupted at step {step}")]
    #[diagnostic(code(grainwave::run::interrupted))]
    Interrupted {
        /// the step reached
        step: u64,
    },
}
