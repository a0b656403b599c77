//! The TOML model-file format (serde). A file describes one mechanism: integrator settings, gravity,
//! ground markers, bodies with markers and initial conditions, joints, drivers, force elements,
//! compliant contacts and latch faces, rigid stops, event switches and the outputs to record.
//! Unknown fields are errors; a semantic error names the field (e.g. `joints[2].j`) and the reason.
//! The full reference with an example is `docs/model-format.md`; in short:
//!
//! ```toml
//! gravity = [0.0, -9.81]                 # m/s^2, default (0, -9.81)
//! output_interval = 1e-3                 # s, CSV sampling (default: 1000 rows over the run)
//! [settings]                             # integrator, see Settings (all optional)
//! rho_inf = 0.8
//! rtol = 1e-6
//! [ground.markers]
//! O = [0.0, 0.0]                         # m; or { point = [x, y], angle = rad }
//! [[bodies]]
//! name = "crank"
//! mass = 0.1                             # kg
//! inertia = 1e-4                         # kg m^2 about the centre of mass
//! position = [0.075, 0.0]                # m, initial centre of mass
//! angle = 0.0                            # rad; velocity = [m/s, m/s], omega = rad/s
//! markers = { O = [-0.075, 0.0], A = [0.075, 0.0] }   # body frame, m
//! [[joints]]                             # type = revolute | prismatic | fixed
//! name = "O"
//! type = "revolute"
//! i = "ground/O"
//! j = "crank/O"
//! [[drivers]]                            # type = revolute (rad) | prismatic (m)
//! name = "motor"
//! type = "revolute"
//! i = "ground/O"
//! j = "crank/O"
//! profile = { type = "polynomial", coeffs = [0.0, 150.0] }
//! [[outputs]]
//! type = "coordinate"
//! body = "crank"
//! coord = "theta"
//! ```
//!
//!
//! Flexible bodies are `[[flex_bodies]]` tables: a [`crate::flex::FlexBodySpec`] plus the placement
//! and options of [`FlexBodyEntry`]; their markers name FE nodes and follow the deformation:
//!
//! ```toml
//! [[flex_bodies]]
//! name = "rod"
//! nodes = [[0.0, 0.0], [0.3, 0.0]]      # body frame, m (frame origin = initial position)
//! subdivide = 8
//! sections = [{ E = 2.0e11, rho = 7870.0, A = 2.827e-5, I = 6.362e-11 }]
//! boundary_nodes = [0, 1]
//! modes = 4
//! position = [0.15, 0.0]                # m, initial frame origin; angle, velocity, omega as bodies
//! geometric_stiffening = true           # default true
//! markers = { A = 0, B = { node = 8, angle = 0.0 } }  # FE node index (vertex v = node v*subdivide)
//! ```

use super::body::RigidBody;
use super::contact::{Contact, DampingModel, Surface};
use super::error::MbdError;
use super::force::ForceElement;
use super::integrator::Settings;
use super::joint::{Constraint, ConstraintKind};
use super::problem::Direction;
use super::profile::Profile;
use super::system::{Condition, Switch, System};
use crate::flex::FlexBodySpec;
use crate::math::Vec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A marker: a point (m) or a point with an axis angle (rad).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MarkerSpec {
    /// `[x, y]`, m.
    Point([f64; 2]),
    /// `{ point = [x, y], angle = alpha }`.
    Full {
        /// Position, m.
        point: [f64; 2],
        /// Axis angle, rad.
        #[serde(default)]
        angle: f64,
    },
}

impl MarkerSpec {
    fn parts(&self) -> (Vec2, f64) {
        match self {
            MarkerSpec::Point(p) => (Vec2::new(p[0], p[1]), 0.0),
            MarkerSpec::Full { point, angle } => (Vec2::new(point[0], point[1]), *angle),
        }
    }
}

/// The ground: fixed markers in world coordinates.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Named markers, world frame.
    #[serde(default)]
    pub markers: BTreeMap<String, MarkerSpec>,
}

/// A rigid body with its initial conditions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Unique name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centroidal moment of inertia, kg m^2.
    pub inertia: f64,
    /// Initial centre-of-mass position, m.
    pub position: [f64; 2],
    /// Initial angle, rad.
    #[serde(default)]
    pub angle: f64,
    /// Initial centre-of-mass velocity, m/s.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Initial angular velocity, rad/s.
    #[serde(default)]
    pub omega: f64,
    /// Named markers, body frame (m, rad).
    #[serde(default)]
    pub markers: BTreeMap<String, MarkerSpec>,
}

/// A marker on a flexible body: an FE node index, or `{ node = n, angle = alpha }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum FlexMarkerSpec {
    /// FE node index.
    Node(usize),
    /// FE node index with an axis angle, rad.
    Full {
        /// FE node index.
        node: usize,
        /// Axis angle relative to the body frame, rad.
        #[serde(default)]
        angle: f64,
    },
}

fn yes_geo() -> bool {
    true
}

/// A flexible body of a model file: the flexible-body description plus placement and options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlexBodyEntry {
    /// Geometry, sections and reduction (see `flex::FlexBodySpec`).
    #[serde(flatten)]
    pub spec: FlexBodySpec,
    /// Initial frame origin, m.
    #[serde(default)]
    pub position: [f64; 2],
    /// Initial frame angle, rad.
    #[serde(default)]
    pub angle: f64,
    /// Initial frame-origin velocity, m/s.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Initial frame angular velocity, rad/s.
    #[serde(default)]
    pub omega: f64,
    /// Whether the geometric stiffness (centrifugal, preloads) is applied (default true).
    #[serde(default = "yes_geo")]
    pub geometric_stiffening: bool,
    /// Build the body flexible (default true); `false` builds a rigid body with the beam's mass,
    /// centre of mass and polar moment (the undeformed inertia of the flexible body) and its markers
    /// at the same material points, so the same file runs both ways.
    #[serde(default = "yes_geo")]
    pub flexible: bool,
    /// Constant axial forces of the `preloads` cases, N (one per case; missing ones are zero).
    #[serde(default)]
    pub preload_forces: Vec<f64>,
    /// Initial modal coordinates q_1..q_k (e.g. written by `flextrip settle`); empty = undeformed.
    /// Used only when their count equals the body's retained modes.
    #[serde(default)]
    pub modal: Vec<f64>,
    /// Named markers at FE nodes.
    #[serde(default)]
    pub markers: BTreeMap<String, FlexMarkerSpec>,
    /// Keys that are neither of the above nor of `FlexBodySpec`: rejected by [`ModelFile::build`].
    #[serde(flatten, default, skip_serializing)]
    pub unknown: BTreeMap<String, toml::Value>,
}

/// Joint types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// Pin joint.
    Revolute,
    /// Slider along the x axis of marker i.
    Prismatic,
    /// Weld.
    Fixed,
}

fn yes() -> bool {
    true
}

/// A joint between markers `i` and `j` (`body/marker` or `ground/marker`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Unique constraint name.
    pub name: String,
    /// Joint type.
    #[serde(rename = "type")]
    pub kind: JointType,
    /// Marker i.
    pub i: String,
    /// Marker j.
    pub j: String,
    /// Relative angle kept by prismatic and fixed joints, rad.
    #[serde(default)]
    pub offset: f64,
    /// Active at t = 0.
    #[serde(default = "yes")]
    pub active: bool,
}

/// Driver types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriverType {
    /// Relative angle of the markers = f(t), rad.
    Revolute,
    /// Displacement of j along the x axis of i = f(t), m.
    Prismatic,
}

/// A driver prescribing a joint coordinate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Unique constraint name.
    pub name: String,
    /// Driver type.
    #[serde(rename = "type")]
    pub kind: DriverType,
    /// Marker i.
    pub i: String,
    /// Marker j.
    pub j: String,
    /// f(t).
    pub profile: Profile,
    /// Active at t = 0.
    #[serde(default = "yes")]
    pub active: bool,
}

/// Frame of a point-force direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Frame {
    /// Fixed in the world.
    #[default]
    World,
    /// Turning with the body.
    Body,
}

/// A force element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ForceSpec {
    /// Translational spring-damper; tension = stiffness (L - free_length) + damping dL/dt + preload.
    Spring {
        /// Optional unique name ([`System::force_index`]).
        #[serde(default)]
        name: Option<String>,
        /// Marker i.
        i: String,
        /// Marker j.
        j: String,
        /// N/m.
        stiffness: f64,
        /// N s/m.
        #[serde(default)]
        damping: f64,
        /// m.
        free_length: f64,
        /// N.
        #[serde(default)]
        preload: f64,
    },
    /// Rotational spring-damper on the relative angle of markers i and j.
    RotationalSpring {
        /// Optional unique name ([`System::force_index`]).
        #[serde(default)]
        name: Option<String>,
        /// Marker i.
        i: String,
        /// Marker j.
        j: String,
        /// N m/rad.
        stiffness: f64,
        /// N m s/rad.
        #[serde(default)]
        damping: f64,
        /// rad.
        #[serde(default)]
        free_angle: f64,
        /// N m.
        #[serde(default)]
        preload: f64,
    },
    /// Point force of magnitude f(t) (N) along `direction` at a marker.
    Force {
        /// Optional unique name ([`System::force_index`]).
        #[serde(default)]
        name: Option<String>,
        /// Marker.
        marker: String,
        /// Direction (normalized on input).
        direction: [f64; 2],
        /// Frame of the direction.
        #[serde(default)]
        frame: Frame,
        /// Magnitude f(t), N.
        profile: Profile,
    },
    /// Torque f(t) (N m) on a body.
    Torque {
        /// Optional unique name ([`System::force_index`]).
        #[serde(default)]
        name: Option<String>,
        /// Body name.
        body: String,
        /// Torque f(t), N m.
        profile: Profile,
    },
}

/// Contact surface type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceType {
    /// Line through marker i along its x axis, free side along its y axis.
    Line,
    /// Circle around marker i.
    Circle,
}

fn default_exponent() -> f64 {
    1.5
}
fn default_friction_speed() -> f64 {
    1e-3
}
fn default_rest_speed() -> f64 {
    1e-3
}

/// A compliant contact (a latch face when `face` is given).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Unique name.
    pub name: String,
    /// Surface type.
    pub surface: SurfaceType,
    /// Surface marker.
    pub i: String,
    /// Point marker.
    pub j: String,
    /// Circle radius, m.
    #[serde(default)]
    pub radius: f64,
    /// The point moves inside the circle.
    #[serde(default)]
    pub inside: bool,
    /// Radius of the point, m.
    #[serde(default)]
    pub point_radius: f64,
    /// N/m^exponent.
    pub stiffness: f64,
    /// Force exponent (default 1.5).
    #[serde(default = "default_exponent")]
    pub exponent: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Damping law (`lankarani-nikravesh` or `flores`).
    #[serde(default)]
    pub damping: DampingModel,
    /// Coulomb coefficient.
    #[serde(default)]
    pub friction: f64,
    /// Friction regularization speed, m/s (default 1e-3).
    #[serde(default = "default_friction_speed")]
    pub friction_speed: f64,
    /// Latch face [s_min, s_max] along the surface, m.
    #[serde(default)]
    pub face: Option<[f64; 2]>,
    /// Rounded face-end length over which the force ramps to zero, m (default 0: sharp edge).
    #[serde(default)]
    pub edge: f64,
    /// Locate the gap's opening as an event (default true; its closing always is).
    #[serde(default = "yes")]
    pub opening_event: bool,
}

/// A rigid stop with Newton's impact law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Unique constraint name.
    pub name: String,
    /// Line marker (free side along its y axis).
    pub i: String,
    /// Point marker.
    pub j: String,
    /// Clearance subtracted from the gap, m.
    #[serde(default)]
    pub clearance: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Rebounds slower than this stay resting, m/s (default 1e-3).
    #[serde(default = "default_rest_speed")]
    pub rest_speed: f64,
    /// Resting (an active constraint row) at t = 0 (default false: free).
    #[serde(default)]
    pub active: bool,
}

/// A coordinate name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coord {
    /// x, m.
    X,
    /// y, m.
    Y,
    /// theta, rad.
    Theta,
}

impl Coord {
    fn index(self) -> usize {
        match self {
            Coord::X => 0,
            Coord::Y => 1,
            Coord::Theta => 2,
        }
    }
}

/// What a switch watches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ConditionSpec {
    /// t - t_switch.
    Time {
        /// s.
        t: f64,
    },
    /// Body coordinate minus level.
    Coordinate {
        /// Body name.
        body: String,
        /// Coordinate.
        coord: Coord,
        /// m or rad.
        level: f64,
    },
    /// Marker world position component minus level.
    Marker {
        /// Marker name.
        marker: String,
        /// `x` or `y`.
        axis: Coord,
        /// m.
        level: f64,
    },
}

/// An event switch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchSpec {
    /// Unique name.
    pub name: String,
    /// Watched function.
    pub when: ConditionSpec,
    /// Triggering direction (`rising`, `falling`, `both`).
    #[serde(default)]
    pub direction: Direction,
    /// Constraints switched on.
    #[serde(default)]
    pub activate: Vec<String>,
    /// Constraints switched off.
    #[serde(default)]
    pub deactivate: Vec<String>,
}

/// An output channel (one CSV column).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum OutputSpec {
    /// Body coordinate, m or rad.
    Coordinate {
        /// Body name.
        body: String,
        /// Coordinate.
        coord: Coord,
        /// Column name (default `body.coord`).
        #[serde(default)]
        name: Option<String>,
    },
    /// Body velocity, m/s or rad/s.
    Velocity {
        /// Body name.
        body: String,
        /// Coordinate.
        coord: Coord,
        /// Column name (default `body.coord_dot`).
        #[serde(default)]
        name: Option<String>,
    },
    /// Marker world position component, m.
    Marker {
        /// Marker name.
        marker: String,
        /// `x` or `y`.
        axis: Coord,
        /// Column name (default `marker.axis`).
        #[serde(default)]
        name: Option<String>,
    },
    /// Relative angle (theta_j + alpha_j) - (theta_i + alpha_i), rad.
    RelativeAngle {
        /// Marker i.
        i: String,
        /// Marker j.
        j: String,
        /// Column name.
        #[serde(default)]
        name: Option<String>,
    },
    /// Gap of a compliant contact, m.
    Gap {
        /// Contact name.
        contact: String,
        /// Column name.
        #[serde(default)]
        name: Option<String>,
    },
    /// Lagrange multiplier of a constraint row, N or N m.
    Multiplier {
        /// Constraint name.
        constraint: String,
        /// Row within the element (default 0).
        #[serde(default)]
        row: usize,
        /// Column name.
        #[serde(default)]
        name: Option<String>,
    },
    /// Mechanical energy (kinetic + gravity + springs), J.
    Energy {
        /// Column name (default `energy`).
        #[serde(default)]
        name: Option<String>,
    },
}

fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}

/// A whole model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Integrator settings.
    #[serde(default)]
    pub settings: Settings,
    /// Gravity, m/s^2 (default (0, -9.81)).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
    /// CSV sampling interval, s.
    #[serde(default)]
    pub output_interval: Option<f64>,
    /// Ground markers.
    #[serde(default)]
    pub ground: GroundSpec,
    /// Bodies.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Flexible bodies.
    #[serde(default)]
    pub flex_bodies: Vec<FlexBodyEntry>,
    /// Directory against which superelement paths are resolved (set by [`ModelFile::load`]).
    #[serde(skip)]
    pub base_dir: Option<std::path::PathBuf>,
    /// Joints.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    /// Drivers.
    #[serde(default)]
    pub drivers: Vec<DriverSpec>,
    /// Force elements.
    #[serde(default)]
    pub forces: Vec<ForceSpec>,
    /// Compliant contacts and latch faces.
    #[serde(default)]
    pub contacts: Vec<ContactSpec>,
    /// Rigid stops.
    #[serde(default)]
    pub stops: Vec<StopSpec>,
    /// Event switches.
    #[serde(default)]
    pub switches: Vec<SwitchSpec>,
    /// Output channels.
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
    /// Current path for the Lorentz force (kept for the breaker coupling; the engine ignores it).
    #[serde(default)]
    pub conductor: Option<ConductorSpec>,
}

/// The current path of a breaker pole as filament polylines in the case frame at the closed state,
/// m, each in the direction of the current (the `[conductor]` table; read by the breaker coupling,
/// not by the engine).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConductorSpec {
    /// Fixed path on the case: incoming terminal, the fixed-contact loop carrying the current in the
    /// reverse direction under the arm, ending at the fixed contact point, m.
    pub fixed: Vec<[f64; 2]>,
    /// Moving contact arm from the contact point K to its root near the shaft pivot, m (it moves
    /// with the arm).
    pub arm: Vec<[f64; 2]>,
    /// Flexible braid from the arm root to the outgoing terminal, fixed, m (empty: none).
    #[serde(default)]
    pub braid: Vec<[f64; 2]>,
    /// Conductor radius of the regularized Biot-Savart kernel, m (typ. 1.5e-3).
    pub radius: f64,
}

/// Options of [`ModelFile::build_with`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BuildOptions {
    /// Build every `[[flex_bodies]]` entry as a rigid body (except the names in `except`).
    pub all_rigid: bool,
    /// Bodies kept flexible under `all_rigid` (e.g. `["bimetal"]`, which must bend thermally).
    pub except: Vec<String>,
    /// Retained fixed-interface modes of every flexible beam body, overriding the file
    /// (`flex.modes`); `None` keeps the file's choice.
    pub modes: Option<usize>,
}

impl ForceSpec {
    /// The optional name of the element.
    #[must_use]
    pub fn name(&self) -> Option<&str> {
        match self {
            ForceSpec::Spring { name, .. }
            | ForceSpec::RotationalSpring { name, .. }
            | ForceSpec::Force { name, .. }
            | ForceSpec::Torque { name, .. } => name.as_deref(),
        }
    }
}

fn err(field: String, reason: impl Into<String>) -> MbdError {
    MbdError::Model {
        field,
        reason: reason.into(),
    }
}

fn positive(field: String, x: f64) -> Result<f64, MbdError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(err(field, format!("must be positive and finite, got {x}")))
    }
}

impl ModelFile {
    /// Parse TOML text; the error names the offending field and position.
    pub fn parse(text: &str) -> Result<Self, MbdError> {
        toml::from_str(text).map_err(|e| {
            let field = e.span().map_or_else(
                || "<file>".to_string(),
                |s| format!("<file> bytes {}..{}", s.start, s.end),
            );
            err(field, e.message().to_string())
        })
    }

    /// Read and parse a file.
    pub fn load(path: &str) -> Result<Self, MbdError> {
        let text = std::fs::read_to_string(path).map_err(|e| MbdError::Io {
            path: path.to_string(),
            reason: e.to_string(),
        })?;
        let mut m = Self::parse(&text).map_err(|e| match e {
            MbdError::Model { field, reason } => MbdError::Model {
                field: field.replace("<file>", path),
                reason,
            },
            other => other,
        })?;
        m.base_dir = std::path::Path::new(path)
            .parent()
            .map(std::path::Path::to_path_buf);
        Ok(m)
    }

    /// Build the system, checking names and values (default [`BuildOptions`]: every body as the file
    /// says).
    pub fn build(&self) -> Result<System, MbdError> {
        self.build_with(&BuildOptions::default())
    }

    /// Whether flexible-body entry `b` is built flexible under `opt`.
    #[must_use]
    pub fn is_flexible(&self, b: &FlexBodyEntry, opt: &BuildOptions) -> bool {
        b.flexible && (!opt.all_rigid || opt.except.contains(&b.spec.name))
    }

    /// Build the system with options: flexible bodies made rigid, mode counts overridden.
    pub fn build_with(&self, opt: &BuildOptions) -> Result<System, MbdError> {
        let mut sys = System::new(Vec2::new(self.gravity[0], self.gravity[1]));
        for (name, m) in &self.ground.markers {
            let (p, a) = m.parts();
            sys.add_marker(None, p, a, &format!("ground/{name}"));
        }
        for (k, b) in self.bodies.iter().enumerate() {
            let f = |s: &str| format!("bodies[{k}].{s}");
            if b.name.is_empty() || b.name == "ground" || b.name.contains('/') {
                return Err(err(
                    f("name"),
                    "must be non-empty, not `ground`, without `/`",
                ));
            }
            if sys.body_index(&b.name).is_some() {
                return Err(err(f("name"), format!("duplicate body `{}`", b.name)));
            }
            let body = RigidBody {
                name: b.name.clone(),
                mass: positive(f("mass"), b.mass)?,
                inertia: positive(f("inertia"), b.inertia)?,
            };
            let id = sys.add_body(
                body,
                [b.position[0], b.position[1], b.angle],
                [b.velocity[0], b.velocity[1], b.omega],
            );
            for (name, m) in &b.markers {
                let (p, a) = m.parts();
                sys.add_marker(Some(id), p, a, &format!("{}/{name}", b.name));
            }
        }
        for (k, b) in self.flex_bodies.iter().enumerate() {
            let f = |s: &str| format!("flex_bodies[{k}].{s}");
            let name = &b.spec.name;
            if name.is_empty() || name == "ground" || name.contains('/') {
                return Err(err(
                    f("name"),
                    "must be non-empty, not `ground`, without `/`",
                ));
            }
            if sys.body_index(name).is_some() {
                return Err(err(f("name"), format!("duplicate body `{name}`")));
            }
            if let Some(key) = b.unknown.keys().next() {
                return Err(err(f(key), "unknown field"));
            }
            let base = self.base_dir.clone().unwrap_or_default();
            let mut spec = b.spec.clone();
            if let (Some(n), None) = (opt.modes, &spec.superelement) {
                spec.modes = Some(n);
                spec.cutoff_hz = None;
            }
            let reduced = spec
                .build(&base)
                .map_err(|e| err(f("spec"), e.to_string()))?;
            let node_of = |m: &FlexMarkerSpec| match m {
                FlexMarkerSpec::Node(n) => (*n, 0.0),
                FlexMarkerSpec::Full { node, angle } => (*node, *angle),
            };
            if !self.is_flexible(b, opt) {
                // rigid body with the undeformed inertia of the flexible one: centre of mass
                // c = s0 / m in the body frame, centroidal moment J0 - m |c|^2
                let inv = &reduced.invariants;
                let c = inv.first_moment / inv.mass;
                let j_c = inv.polar_moment - inv.mass * c.norm_squared();
                let a = crate::math::rot(b.angle);
                let com = Vec2::new(b.position[0], b.position[1]) + a * c;
                let vel =
                    Vec2::new(b.velocity[0], b.velocity[1]) + crate::math::perp(a * c) * b.omega;
                let id = sys.add_body(
                    RigidBody {
                        name: name.clone(),
                        mass: inv.mass,
                        inertia: positive(f("inertia"), j_c)?,
                    },
                    [com.x, com.y, b.angle],
                    [vel.x, vel.y, b.omega],
                );
                sys.set_frame_offset(id, c);
                for (mname, m) in &b.markers {
                    let (node, angle) = node_of(m);
                    let shape = reduced.nodes.get(node).ok_or_else(|| {
                        err(
                            f(&format!("markers.{mname}")),
                            format!("node {node} out of range ({} nodes)", reduced.nodes.len()),
                        )
                    })?;
                    sys.add_marker(
                        Some(id),
                        shape.position - c,
                        angle,
                        &format!("{name}/{mname}"),
                    );
                }
                continue;
            }
            let beam = match &spec.superelement {
                None => Some(
                    spec.beam_model()
                        .map_err(|e| err(f("spec"), e.to_string()))?,
                ),
                Some(_) => None,
            };
            let id = sys.add_flex_body(
                reduced,
                [b.position[0], b.position[1], b.angle],
                [b.velocity[0], b.velocity[1], b.omega],
                b.geometric_stiffening,
                b.preload_forces.clone(),
            );
            if let Some(beam) = beam {
                sys.set_beam_model(id, beam)?;
            }
            let k = sys.flex_part(id).map_or(0, |p| p.reduced.mode_count());
            if b.modal.len() == k {
                let d = sys.body_dof(id) + 3;
                sys.q0[d..d + k].copy_from_slice(&b.modal);
            }
            for (mname, m) in &b.markers {
                let (node, angle) = node_of(m);
                sys.add_flex_marker(id, node, angle, &format!("{name}/{mname}"))
                    .map_err(|e| err(f(&format!("markers.{mname}")), e.to_string()))?;
            }
        }
        let marker = |sys: &System, field: String, name: &str| {
            sys.marker_index(name).ok_or_else(|| {
                err(
                    field,
                    format!("unknown marker `{name}` (write `body/marker` or `ground/marker`)"),
                )
            })
        };
        let body = |sys: &System, field: String, name: &str| {
            sys.body_index(name)
                .ok_or_else(|| err(field, format!("unknown body `{name}`")))
        };
        let check_name = |sys: &System, field: String, name: &str| {
            if sys.constraint_index(name).is_some() {
                Err(err(field, format!("duplicate constraint name `{name}`")))
            } else {
                Ok(())
            }
        };
        for (k, j) in self.joints.iter().enumerate() {
            let f = |s: &str| format!("joints[{k}].{s}");
            check_name(&sys, f("name"), &j.name)?;
            let (mi, mj) = (marker(&sys, f("i"), &j.i)?, marker(&sys, f("j"), &j.j)?);
            if sys.markers[mi].body == sys.markers[mj].body {
                return Err(err(f("j"), "both markers are on the same body"));
            }
            let kind = match j.kind {
                JointType::Revolute => ConstraintKind::Revolute,
                JointType::Prismatic => ConstraintKind::Prismatic,
                JointType::Fixed => ConstraintKind::Fixed,
            };
            sys.add_constraint(Constraint {
                name: j.name.clone(),
                kind,
                mi,
                mj,
                offset: j.offset,
                active: j.active,
            });
        }
        for (k, d) in self.drivers.iter().enumerate() {
            let f = |s: &str| format!("drivers[{k}].{s}");
            check_name(&sys, f("name"), &d.name)?;
            let (mi, mj) = (marker(&sys, f("i"), &d.i)?, marker(&sys, f("j"), &d.j)?);
            d.profile.validate().map_err(|r| err(f("profile"), r))?;
            let kind = match d.kind {
                DriverType::Revolute => ConstraintKind::RevoluteDriver(d.profile.clone()),
                DriverType::Prismatic => ConstraintKind::PrismaticDriver(d.profile.clone()),
            };
            sys.add_constraint(Constraint {
                name: d.name.clone(),
                kind,
                mi,
                mj,
                offset: 0.0,
                active: d.active,
            });
        }
        for (k, fs) in self.forces.iter().enumerate() {
            let f = |s: &str| format!("forces[{k}].{s}");
            let fe = match fs {
                ForceSpec::Spring {
                    i,
                    j,
                    stiffness,
                    damping,
                    free_length,
                    preload,
                    ..
                } => ForceElement::Spring {
                    mi: marker(&sys, f("i"), i)?,
                    mj: marker(&sys, f("j"), j)?,
                    k: *stiffness,
                    c: *damping,
                    free_length: *free_length,
                    preload: *preload,
                },
                ForceSpec::RotationalSpring {
                    i,
                    j,
                    stiffness,
                    damping,
                    free_angle,
                    preload,
                    ..
                } => ForceElement::RotationalSpring {
                    mi: marker(&sys, f("i"), i)?,
                    mj: marker(&sys, f("j"), j)?,
                    k: *stiffness,
                    c: *damping,
                    free_angle: *free_angle,
                    preload: *preload,
                },
                ForceSpec::Force {
                    marker: m,
                    direction,
                    frame,
                    profile,
                    ..
                } => {
                    profile.validate().map_err(|r| err(f("profile"), r))?;
                    let d = Vec2::new(direction[0], direction[1]);
                    let n = d.norm();
                    if !(n > 0.0 && n.is_finite()) {
                        return Err(err(f("direction"), "must be a non-zero vector"));
                    }
                    ForceElement::PointForce {
                        marker: marker(&sys, f("marker"), m)?,
                        direction: d / n,
                        body_frame: *frame == Frame::Body,
                        profile: profile.clone(),
                    }
                }
                ForceSpec::Torque {
                    body: b, profile, ..
                } => {
                    profile.validate().map_err(|r| err(f("profile"), r))?;
                    ForceElement::Torque {
                        body: body(&sys, f("body"), b)?,
                        profile: profile.clone(),
                    }
                }
            };
            match fs.name() {
                Some(n) if sys.force_index(n).is_some() => {
                    return Err(err(f("name"), format!("duplicate force name `{n}`")));
                }
                Some(n) => {
                    sys.add_named_force(n, fe);
                }
                None => sys.add_force(fe),
            }
        }
        for (k, c) in self.contacts.iter().enumerate() {
            let f = |s: &str| format!("contacts[{k}].{s}");
            let surface = match c.surface {
                SurfaceType::Line => Surface::Line,
                SurfaceType::Circle => Surface::Circle {
                    radius: positive(f("radius"), c.radius)?,
                    inside: c.inside,
                },
            };
            if !(c.restitution > 0.0 && c.restitution <= 1.0) {
                return Err(err(f("restitution"), "must lie in (0, 1]"));
            }
            if let Some([a, b]) = c.face
                && a >= b
            {
                return Err(err(f("face"), "needs s_min < s_max"));
            }
            sys.add_contact(Contact {
                name: c.name.clone(),
                mi: marker(&sys, f("i"), &c.i)?,
                mj: marker(&sys, f("j"), &c.j)?,
                surface,
                point_radius: c.point_radius,
                stiffness: positive(f("stiffness"), c.stiffness)?,
                exponent: positive(f("exponent"), c.exponent)?,
                restitution: c.restitution,
                damping: c.damping,
                friction: c.friction,
                friction_speed: positive(f("friction_speed"), c.friction_speed)?,
                face: c.face.map(|[a, b]| (a, b)),
                edge: c.edge,
                opening_event: c.opening_event,
            });
        }
        for (k, s) in self.stops.iter().enumerate() {
            let f = |x: &str| format!("stops[{k}].{x}");
            check_name(&sys, f("name"), &s.name)?;
            if !(0.0..=1.0).contains(&s.restitution) {
                return Err(err(f("restitution"), "must lie in [0, 1]"));
            }
            let (mi, mj) = (marker(&sys, f("i"), &s.i)?, marker(&sys, f("j"), &s.j)?);
            let id = sys.add_stop(&s.name, mi, mj, s.clearance, s.restitution, s.rest_speed);
            let c = sys.stops[id].constraint;
            sys.constraints[c].active = s.active;
        }
        for (k, s) in self.switches.iter().enumerate() {
            let f = |x: &str| format!("switches[{k}].{x}");
            let condition = match &s.when {
                ConditionSpec::Time { t } => Condition::Time(*t),
                ConditionSpec::Coordinate {
                    body: b,
                    coord,
                    level,
                } => Condition::Coordinate {
                    dof: sys.body_dof(body(&sys, f("when.body"), b)?) + coord.index(),
                    level: *level,
                },
                ConditionSpec::Marker {
                    marker: m,
                    axis,
                    level,
                } => {
                    if *axis == Coord::Theta {
                        return Err(err(f("when.axis"), "must be `x` or `y`"));
                    }
                    Condition::MarkerPosition {
                        marker: marker(&sys, f("when.marker"), m)?,
                        axis: axis.index(),
                        level: *level,
                    }
                }
            };
            let names = |list: &[String], what: &str| -> Result<Vec<usize>, MbdError> {
                list.iter()
                    .map(|n| {
                        sys.constraint_index(n)
                            .ok_or_else(|| err(f(what), format!("unknown constraint `{n}`")))
                    })
                    .collect()
            };
            let (activate, deactivate) = (
                names(&s.activate, "activate")?,
                names(&s.deactivate, "deactivate")?,
            );
            sys.add_switch(Switch {
                name: s.name.clone(),
                condition,
                direction: s.direction,
                activate,
                deactivate,
            });
        }
        Ok(sys)
    }
}
