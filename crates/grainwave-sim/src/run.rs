//! The one dimension dispatch: a scenario's [`Plan`] is a chain (1-D), or a packing in 2-D
//! or 3-D, chosen here from `simulation.dimension` and nowhere else. Callers (the CLI's
//! `run`, sweeps, Python) match on the plan's variant, whose types carry the dimension, and
//! call the chain or packing pipeline with it.
use crate::RunError;
use crate::chain::{self, Options};
use crate::packing;
use crate::scenario::Loaded;

/// A planned run of any dimension.
#[derive(Debug, Clone)]
pub enum Plan {
    /// a 1-D chain
    Chain(Box<chain::Plan>),
    /// a 2-D packing of disks (or cylinders seen end-on)
    Packing2(Box<packing::Plan<2>>),
    /// a 3-D packing
    Packing3(Box<packing::Plan<3>>),
}

impl Plan {
    /// Plans `loaded` (builds it once, resolves the step and duration, checks them).
    pub fn new(loaded: &Loaded, opts: &Options) -> Result<Plan, RunError> {
        Ok(match loaded.scenario.simulation.dimension {
            2 => Plan::Packing2(Box::new(packing::plan::<2>(loaded, opts)?)),
            3 => Plan::Packing3(Box::new(packing::plan::<3>(loaded, opts)?)),
            // scenario::validate admits 1, 2 and 3 only
            _ => Plan::Chain(Box::new(chain::plan(loaded, opts)?)),
        })
    }

    /// 1, 2 or 3.
    pub fn dimension(&self) -> usize {
        match self {
            Plan::Chain(_) => 1,
            Plan::Packing2(_) => 2,
            Plan::Packing3(_) => 3,
        }
    }

    /// The number of steps the run takes.
    pub fn steps(&self) -> u64 {
        match self {
            Plan::Chain(p) => p.steps,
            Plan::Packing2(p) => p.steps,
            Plan::Packing3(p) => p.steps,
        }
    }

    /// The time step [s].
    pub fn dt_s(&self) -> f64 {
        match self {
            Plan::Chain(p) => p.dt_s,
            Plan::Packing2(p) => p.dt_s,
            Plan::Packing3(p) => p.dt_s,
        }
    }
}
