//! Planar rigid-flexible multibody engine with variable topology (paper Eqs. (6)-(9)): bodies, joints,
//! force elements, unilateral contacts, the generalized-alpha integrator with events.
//!
//! The equations of motion are the index-3 DAE of Eq. (6) in absolute coordinates
//! xi = (x, y, theta) per rigid body and floating-frame coordinates xi = (x, y, theta, q_1..q_k) per
//! flexible body ([`System::add_flex_body`], markers at FE nodes by [`System::add_flex_marker`]),
//!
//! ```text
//! M a - Q(t, q, v) + Psi_q^T lambda = 0,    Psi(q, t) = 0,
//! ```
//!
//! with the constraint rows split into permanent and event-switched ones (Eq. (7)), inequality
//! elements (Eq. (8)) as compliant contacts or rigid stops, and the constraint Jacobian Psi_q of
//! Eq. (9) computed analytically.
//!
//! # Building and running a system
//!
//! ```no_run
//! use flextrip::math::Vec2;
//! use flextrip::mbd::{Constraint, ConstraintKind, Integrator, RigidBody, Settings, Stop, System};
//! let mut sys = System::new(Vec2::new(0.0, -9.81));
//! let bob = sys.add_body(RigidBody { name: "bob".into(), mass: 1.0, inertia: 1e-3 }, [1.0, 0.0, 0.0], [0.0; 3]);
//! let o = sys.add_marker(None, Vec2::zeros(), 0.0, "ground/O");
//! let p = sys.add_marker(Some(bob), Vec2::new(-1.0, 0.0), 0.0, "bob/P");
//! sys.add_constraint(Constraint { name: "pin".into(), kind: ConstraintKind::Revolute, mi: o, mj: p, offset: 0.0, active: true });
//! let mut integ = Integrator::new(&mut sys, Settings::default())?;
//! while let Stop::Event { .. } = integ.advance_to(&mut sys, 1.0)? {}
//! let saved = integ.state().clone(); // or serde_json::to_string(integ.state())
//! # Ok::<(), flextrip::mbd::MbdError>(())
//! ```
//!
//! On a flexible body the mass matrix M(q) and the quadratic-velocity, elastic, modal damping, gravity
//! and geometric-stiffness forces come from [`crate::flex::ReducedBody`]; the force tangents and the
//! constraint Jacobian, its Hessian and the acceleration right-hand side are exact, while the
//! derivative of M(q) a with respect to q is left out of the Newton matrix (the residual stays exact;
//! only the Newton convergence rate is affected).
//!
//! Loads from other physics enter through [`ForceCallback`] ([`System::add_callback`]). Model files
//! (TOML) are described in [`model_file`] and `docs/model-format.md`.

mod body;
mod contact;
mod coupling;
mod equilibrium;
mod error;
mod force;
mod integrator;
mod joint;
mod lu;
pub mod model_file;
mod pair;
mod problem;
mod profile;
mod run;
mod settle;
mod system;

pub use body::{FlexNode, Marker, MarkerState, RigidBody};
pub use contact::{Contact, ContactState, DampingModel, StopData, Surface};
pub use equilibrium::{EquilibriumReport, static_equilibrium};
pub use error::{MbdError, SoftestMode};
pub use force::{CloneCallback, ForceCallback, ForceElement};
pub use integrator::{
    Coefficients, Integrator, JacobianStrategy, MatrixParts, NewtonMatrix, Settings, State, Stats,
    Stop,
};
pub use joint::{Constraint, ConstraintKind};
pub use lu::Lu;
pub use problem::{ConstraintEval, Direction, EventResponse, MbsProblem, Topology, row_dot};
pub use profile::Profile;
pub use run::{Recorder, RunResult, run_model, run_model_file};
pub use settle::{SETTLE_TOL, settle_text};
pub use system::{Condition, EventSource, FlexPart, Switch, System};
