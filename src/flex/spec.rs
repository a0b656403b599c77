//! The serde (TOML) description of a flexible body, [`FlexBodySpec`], as embedded in the multibody
//! model file (a top-level array `flex_bodies`, i.e. `[[flex_bodies]]` tables), and how it becomes a
//! beam model, a [`Reduction`] and finally a [`ReducedBody`].
//!
//! ```toml
//! [[flex_bodies]]
//! name = "contact_arm"
//! nodes = [[0.0, 0.0], [0.03, 0.0], [0.045, 0.004]]  # polyline vertices, body frame, m
//! subdivide = 8                       # elements per segment (vertex i is FE node i * subdivide)
//! sections = [{ E = 1.1e11, rho = 8900.0, A = 1.6e-5, I = 5.3e-12 }]  # one, or one per segment
//! boundary_nodes = [0, 2]             # vertex indices: joints, contacts, load points
//! clamped_nodes = []                  # vertex indices held in the body frame; empty = floating
//! modes = 4                           # fixed-interface modes, or: cutoff_hz = 5000.0
//! damping_ratios = [0.02]             # one for all modes, or one per retained mode
//! preloads = [{ node = 2, direction = [1.0, 0.0] }]  # axial end-load cases (geometric stiffness)
//! ```
//!
//! A body from an external code replaces `nodes`/`sections` with
//! `superelement = { mass = "arm_m.mtx", stiffness = "arm_k.mtx", nodes = [[0.0, 0.0], [0.04, 0.0]] }`
//! (paths relative to the model file; `boundary_nodes` is then implied and `clamped_nodes` index the
//! superelement's nodes).

use super::FlexError;
use super::body::ReducedBody;
use super::craig_bampton::{ModeSelection, to_hz};
use super::element::Section;
use super::fe::BeamModel;
use super::reduce::Reduction;
use super::superelement::Superelement;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Default number of fixed-interface modes per body (DESIGN section 4.3, `flex.modes`).
pub const DEFAULT_MODES: usize = 4;

fn one() -> usize {
    1
}

/// An axial end-load case for the geometric stiffness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PreloadSpec {
    /// Vertex index where the force acts.
    pub node: usize,
    /// Direction of the force in the body frame (normalized on use).
    pub direction: [f64; 2],
}

/// Files of an external superelement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SuperelementSpec {
    /// Reduced mass matrix, Matrix Market, relative to the model file.
    pub mass: PathBuf,
    /// Reduced stiffness matrix, Matrix Market.
    pub stiffness: PathBuf,
    /// Optional reduced skew mass (Coriolis invariant), Matrix Market.
    #[serde(default)]
    pub skew_mass: Option<PathBuf>,
    /// Boundary node positions in the body frame, m; their 3 DOFs lead the matrices.
    pub nodes: Vec<[f64; 2]>,
}

/// One flexible body of a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlexBodySpec {
    /// Body name, unique in the model.
    pub name: String,
    /// Polyline vertices in the body frame, m.
    #[serde(default)]
    pub nodes: Vec<[f64; 2]>,
    /// Elements per polyline segment.
    #[serde(default = "one")]
    pub subdivide: usize,
    /// One section for all segments, or one per segment.
    #[serde(default)]
    pub sections: Vec<Section>,
    /// Vertex indices whose DOFs are Craig-Bampton boundary DOFs.
    #[serde(default)]
    pub boundary_nodes: Vec<usize>,
    /// Vertex indices clamped to the body frame; empty for a floating body.
    #[serde(default)]
    pub clamped_nodes: Vec<usize>,
    /// Number of fixed-interface modes (default 4).
    #[serde(default)]
    pub modes: Option<usize>,
    /// Keep the fixed-interface modes below this frequency instead, Hz.
    #[serde(default)]
    pub cutoff_hz: Option<f64>,
    /// Modal damping ratios (empty: 2 %).
    #[serde(default)]
    pub damping_ratios: Vec<f64>,
    /// Axial end-load cases of the geometric stiffness.
    #[serde(default)]
    pub preloads: Vec<PreloadSpec>,
    /// Reduced matrices from an external FE code instead of a beam model.
    #[serde(default)]
    pub superelement: Option<SuperelementSpec>,
}

fn v2(p: &[f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

/// Puts the body name into an error that lacks it.
fn named(e: FlexError, name: &str) -> FlexError {
    match e {
        FlexError::InvalidSpec { body, reason } if body.is_empty() => FlexError::InvalidSpec {
            body: name.to_string(),
            reason,
        },
        other => other,
    }
}

impl FlexBodySpec {
    /// The mode selection: `modes`, or `cutoff_hz`, or the default 4.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] when both are given or the cut-off is not positive.
    pub fn mode_selection(&self) -> Result<ModeSelection, FlexError> {
        match (self.modes, self.cutoff_hz) {
            (Some(_), Some(_)) => Err(FlexError::spec(
                &self.name,
                "give either `modes` or `cutoff_hz`, not both",
            )),
            (Some(n), None) => Ok(ModeSelection::Count(n)),
            (None, Some(f)) if f > 0.0 && f.is_finite() => Ok(ModeSelection::CutoffHz(f)),
            (None, Some(f)) => Err(FlexError::spec(
                &self.name,
                format!("cutoff_hz = {f} must be > 0"),
            )),
            (None, None) => Ok(ModeSelection::Count(DEFAULT_MODES)),
        }
    }

    /// FE node index of polyline vertex `vertex`.
    #[must_use]
    pub fn fe_node(&self, vertex: usize) -> usize {
        vertex * self.subdivide
    }

    /// The beam model of the polyline.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for a superelement body or bad geometry and sections.
    pub fn beam_model(&self) -> Result<BeamModel, FlexError> {
        if self.superelement.is_some() {
            return Err(FlexError::spec(
                &self.name,
                "a superelement has no beam model",
            ));
        }
        let vertices: Vec<Vec2> = self.nodes.iter().map(v2).collect();
        BeamModel::polyline(&vertices, self.subdivide, &self.sections)
            .map_err(|e| named(e, &self.name))
    }

    fn vertices(&self, which: &str, list: &[usize]) -> Result<Vec<usize>, FlexError> {
        match list.iter().find(|v| **v >= self.nodes.len()) {
            Some(v) => Err(FlexError::spec(
                &self.name,
                format!(
                    "{which} vertex {v} out of range ({} vertices)",
                    self.nodes.len()
                ),
            )),
            None => Ok(list.iter().map(|&v| self.fe_node(v)).collect()),
        }
    }

    /// The reduction options in FE node numbering.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for vertex indices out of range or a bad mode selection.
    pub fn reduction(&self) -> Result<Reduction, FlexError> {
        let preload_nodes: Vec<usize> = self.preloads.iter().map(|p| p.node).collect();
        let preload_fe = self.vertices("preload", &preload_nodes)?;
        Ok(Reduction {
            clamped_nodes: self.vertices("clamped", &self.clamped_nodes)?,
            boundary_nodes: self.vertices("boundary", &self.boundary_nodes)?,
            modes: self.mode_selection()?,
            damping_ratios: self.damping_ratios.clone(),
            geometric: Some(
                preload_fe
                    .into_iter()
                    .zip(&self.preloads)
                    .map(|(n, p)| (n, v2(&p.direction)))
                    .collect(),
            ),
        })
    }

    /// Reads the superelement of this body, paths relative to `base_dir`.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] when the body has none; file and size errors.
    pub fn superelement(&self, base_dir: &Path) -> Result<Superelement, FlexError> {
        let se = self
            .superelement
            .as_ref()
            .ok_or_else(|| FlexError::spec(&self.name, "no superelement given"))?;
        Superelement::read(
            &base_dir.join(&se.mass),
            &base_dir.join(&se.stiffness),
            se.skew_mass.as_ref().map(|p| base_dir.join(p)).as_deref(),
            se.nodes.iter().map(v2).collect(),
        )
    }

    /// Builds the reduced body; `base_dir` resolves superelement paths.
    ///
    /// # Errors
    /// Any error of the geometry, the reduction or the superelement files.
    pub fn build(&self, base_dir: &Path) -> Result<ReducedBody, FlexError> {
        let beam_keys = !self.nodes.is_empty()
            || !self.sections.is_empty()
            || !self.boundary_nodes.is_empty()
            || !self.preloads.is_empty()
            || self.modes.is_some()
            || self.cutoff_hz.is_some();
        if self.superelement.is_some() && beam_keys {
            return Err(FlexError::spec(
                &self.name,
                "a superelement body takes only name, clamped_nodes, damping_ratios and superelement",
            ));
        }
        let r = if self.superelement.is_some() {
            self.superelement(base_dir)?.reduce(
                &self.name,
                &self.clamped_nodes,
                &self.damping_ratios,
            )
        } else {
            self.reduction()?.reduce(&self.name, &self.beam_model()?)
        };
        r.map_err(|e| named(e, &self.name))
    }

    /// Frequencies of the full FE model with the same supports (rigid modes dropped), Hz; `None` for a
    /// superelement.
    ///
    /// # Errors
    /// As [`FlexBodySpec::build`].
    pub fn full_fe_frequencies_hz(&self) -> Result<Option<Vec<f64>>, FlexError> {
        if self.superelement.is_some() {
            return Ok(None);
        }
        let w = self.reduction()?.full_fe_omegas(&self.beam_model()?)?;
        Ok(Some(to_hz(&w)))
    }
}

/// The part of a model file this library reads: every other table and key is ignored.
#[derive(Debug, Clone, Default, Deserialize)]
struct FlexSection {
    #[serde(default)]
    flex_bodies: Vec<FlexBodySpec>,
}

/// Parses the `[[flex_bodies]]` tables of model-file text; `label` names the source in errors.
///
/// # Errors
/// [`FlexError::Parse`] with the line of the TOML error.
pub fn parse_flex_bodies(text: &str, label: &str) -> Result<Vec<FlexBodySpec>, FlexError> {
    toml::from_str::<FlexSection>(text)
        .map(|s| s.flex_bodies)
        .map_err(|e| FlexError::Parse {
            path: label.to_string(),
            line: e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
                .unwrap_or(0),
            message: e.message().to_string(),
        })
}

/// Reads the `[[flex_bodies]]` tables of a model file.
///
/// # Errors
/// [`FlexError::Io`] or [`FlexError::Parse`].
pub fn read_flex_bodies(path: &Path) -> Result<Vec<FlexBodySpec>, FlexError> {
    let text = std::fs::read_to_string(path).map_err(|e| FlexError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse_flex_bodies(&text, &path.display().to_string())
}
