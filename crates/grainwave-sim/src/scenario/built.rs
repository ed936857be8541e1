//! A scenario is built once: [`super::validate`] builds the chain spec or the packing (the
//! only complete check of lists, files and geometry), keeps it in the [`Loaded`] it checked,
//! and the run's plan takes it from there instead of building it again.
//!
//! [`builds_on_this_thread`] counts the builds (`to_chain_spec`, `to_packing`) so that a test
//! can show that loading and planning a scenario builds it exactly once.
use super::packing::PackingSetup;
use super::{Loaded, ScenarioError};
use grainwave_dem::chain::ChainSpec;
use std::any::Any;
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

thread_local! {
    static BUILDS: Cell<u64> = const { Cell::new(0) };
}

/// How many scenario builds (chain specs and packings) this thread has done.
pub fn builds_on_this_thread() -> u64 {
    BUILDS.with(|b| b.get())
}

/// Called by each builder.
pub(crate) fn count_build() {
    BUILDS.with(|b| b.set(b.get() + 1));
}

/// The built scenario [`super::validate`] kept: a chain spec, or a packing for one
/// dimension and base folder. A clone of [`Loaded`] starts empty (it is built anew if it is
/// ever run), so two runs never share one build.
#[derive(Default)]
pub struct BuildCache(Mutex<Option<(PathBuf, Box<dyn Any + Send>)>>);

impl Clone for BuildCache {
    fn clone(&self) -> Self {
        BuildCache::default()
    }
}

impl std::fmt::Debug for BuildCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let held = self.0.lock().map(|g| g.is_some()).unwrap_or(false);
        write!(f, "BuildCache({})", if held { "built" } else { "empty" })
    }
}

impl BuildCache {
    pub(crate) fn keep<T: Any + Send>(&self, base_dir: &Path, built: T) {
        if let Ok(mut g) = self.0.lock() {
            *g = Some((base_dir.to_path_buf(), Box::new(built)));
        }
    }

    fn take<T: Any + Send>(&self, base_dir: &Path) -> Option<T> {
        let mut g = self.0.lock().ok()?;
        match g.take() {
            Some((dir, b)) if dir == base_dir => match b.downcast::<T>() {
                Ok(t) => Some(*t),
                Err(b) => {
                    *g = Some((dir, b));
                    None
                }
            },
            other => {
                *g = other;
                None
            }
        }
    }
}

impl Loaded {
    /// The chain spec: the one [`super::validate`] built, else built now.
    pub fn chain_spec(&self) -> Result<ChainSpec, ScenarioError> {
        match self.built.take::<ChainSpec>(&self.base_dir()) {
            Some(spec) => Ok(spec),
            None => super::chain::to_chain_spec(self),
        }
    }

    /// The packing with files resolved against `base_dir`: the one [`super::validate`] built,
    /// else built now.
    pub fn packing<const D: usize>(&self, base_dir: &Path) -> Result<PackingSetup<D>, ScenarioError> {
        match self.built.take::<PackingSetup<D>>(base_dir) {
            Some(setup) => Ok(setup),
            None => super::packing::to_packing::<D>(self, base_dir),
        }
    }
}
