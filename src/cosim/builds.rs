//! Builds of the breaker, kept for copying.
//!
//! Building a breaker (the calibration, the flexible bodies' reduction, the settled start state and
//! the thermal release point) takes some 0.1 s, and it is deterministic: a build from the same model
//! and parameters is the same breaker, bit for bit. So a build is made once and copied afterwards:
//! - every instance keeps its own last build ([`Simulation`](super::Simulation)'s `built`), for
//!   fmi2Reset and for deserializing a state of the same parameters;
//! - the process keeps the [`KEPT`] most recently used builds of models that read no file while they
//!   build (no superelement: [`shareable`]), for every instance. A master that instantiates the FMU
//!   several times, as a test suite or a design-of-experiments worker does, builds the default
//!   parameters once (fmi2Instantiate builds them, to refuse a model that does not build at once)
//!   and each other parameter set once.
//!
//! A copy is taken under the build's own lock, never under the list's.

use crate::breaker::{AdvanceError, Breaker};
use crate::mbd::model_file::ModelFile;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

/// How many builds the process keeps. A build shares its reduced bodies and load tables with its
/// copies: a Python process that made instances at ten parameter sets grew by 1.3 MiB with eight
/// of them kept, and by 0.7 MiB without (session 27).
pub const KEPT: usize = 8;

/// A freshly built breaker, with the model and the bits of the parameter values (table order) it was
/// built from, and the outcome of its release check once made. The breaker sits behind a lock: it is
/// only ever copied, but its scratch buffers are `RefCell`s, and instances that share it may live on
/// other threads.
#[derive(Debug)]
pub struct Built {
    model: Arc<ModelFile>,
    params: Vec<u64>,
    breaker: Mutex<Breaker>,
    release_check: OnceLock<Result<Option<f64>, AdvanceError>>,
}

impl Built {
    /// Keeps `breaker`, built from `model` at the parameter bits `params`.
    pub fn new(model: Arc<ModelFile>, params: Vec<u64>, breaker: Breaker) -> Arc<Self> {
        Arc::new(Self {
            model,
            params,
            breaker: Mutex::new(breaker),
            release_check: OnceLock::new(),
        })
    }

    /// Whether this is the build of `model` at `params`.
    fn is_of(&self, model: &Arc<ModelFile>, params: &[u64]) -> bool {
        self.params == params && (Arc::ptr_eq(&self.model, model) || *self.model == **model)
    }

    /// A copy of the breaker, if it was built from `model` at `params` (and no copy panicked).
    pub fn copy_for(&self, model: &Arc<ModelFile>, params: &[u64]) -> Option<Breaker> {
        if !self.is_of(model, params) {
            return None;
        }
        self.breaker.lock().ok().map(|b| b.clone())
    }

    /// [`Breaker::instantaneous_release_check`] of the breaker as built: the check runs on a copy
    /// that sets its own current, so its outcome is the build's, and it is made once.
    pub fn release_check(&self) -> Result<Option<f64>, AdvanceError> {
        self.release_check
            .get_or_init(|| {
                // on a copy, so that other instances copy the build meanwhile (a copy that panicked
                // left the breaker as it was: copying does not change it)
                let b = self
                    .breaker
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .clone();
                b.instantaneous_release_check()
            })
            .clone()
    }
}

/// Whether builds of `model` may be shared between instances: it reads no file while it builds (a
/// superelement's matrices are read from files, which may change between two instantiations).
#[must_use]
pub fn shareable(model: &ModelFile) -> bool {
    model
        .flex_bodies
        .iter()
        .all(|b| b.spec.superelement.is_none())
}

/// The builds of the process, most recently used first.
static SHARED: Mutex<Vec<Arc<Built>>> = Mutex::new(Vec::new());

/// The process's build of `model` at `params`, if it keeps one (it becomes the most recently used).
pub fn find(model: &Arc<ModelFile>, params: &[u64]) -> Option<Arc<Built>> {
    if !shareable(model) {
        return None;
    }
    let mut list = SHARED.lock().ok()?;
    let k = list.iter().position(|b| b.is_of(model, params))?;
    let built = list.remove(k);
    list.insert(0, built.clone());
    Some(built)
}

/// Keeps `built` for the process as the most recently used build (the least recently used beyond
/// [`KEPT`] are dropped).
pub fn keep(built: &Arc<Built>) {
    if !shareable(&built.model) {
        return;
    }
    if let Ok(mut list) = SHARED.lock() {
        list.retain(|b| !Arc::ptr_eq(b, built));
        list.insert(0, built.clone());
        list.truncate(KEPT);
    }
}
