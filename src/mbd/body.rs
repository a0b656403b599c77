//! Rigid bodies in absolute planar coordinates q_k = (x, y, theta) of their centre of mass, and markers
//! (points with a direction) fixed on a body or on the ground. A marker's world position is
//! r = x + A(theta) s (the body-point kinematics behind the constraint equations Psi of Eq. (6)).

use crate::math::{Vec2, perp, rot};

/// A rigid body: mass and centroidal inertia. Its coordinates are q[3k..3k+3] = (x, y, theta).
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// Name used by model files and outputs.
    pub name: String,
    /// Mass m, kg (typ. 1e-3 .. 1 for a breaker part).
    pub mass: f64,
    /// Moment of inertia about the centre of mass, kg m^2 (typ. 1e-8 .. 1e-4).
    pub inertia: f64,
}

/// A point with a direction, attached to a body (or to the ground when `body` is `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Index of the carrying body, `None` for the ground.
    pub body: Option<usize>,
    /// Position s in the body frame (centroidal), m; on the ground it is the world position.
    pub point: Vec2,
    /// Direction angle alpha in the body frame, rad (the marker's x axis is A(theta + alpha) e_x).
    pub angle: f64,
    /// Name `body/marker` used in model files.
    pub name: String,
}

/// A marker evaluated at a configuration: world position, world offset from the body centre and the
/// absolute angle of its axis.
#[derive(Clone, Copy, Debug)]
pub struct MarkerState {
    /// World position r, m.
    pub r: Vec2,
    /// World offset w = A(theta) s from the body centre of mass, m (zero on the ground).
    pub w: Vec2,
    /// Absolute axis angle theta + alpha, rad.
    pub phi: f64,
    /// Velocity dr/dt, m/s.
    pub rdot: Vec2,
    /// Angular velocity of the carrying body, rad/s.
    pub omega: f64,
}

impl Marker {
    /// First generalized coordinate index of the carrying body, if any.
    #[must_use]
    pub fn dof(&self) -> Option<usize> {
        self.body.map(|b| 3 * b)
    }

    /// Evaluate at positions `q` (m, rad) and velocities `v` (m/s, rad/s).
    #[must_use]
    pub fn eval(&self, q: &[f64], v: &[f64]) -> MarkerState {
        match self.body {
            None => MarkerState {
                r: self.point,
                w: Vec2::zeros(),
                phi: self.angle,
                rdot: Vec2::zeros(),
                omega: 0.0,
            },
            Some(b) => {
                let k = 3 * b;
                let w = rot(q[k + 2]) * self.point;
                let omega = v[k + 2];
                MarkerState {
                    r: Vec2::new(q[k], q[k + 1]) + w,
                    w,
                    phi: q[k + 2] + self.angle,
                    rdot: Vec2::new(v[k], v[k + 1]) + perp(w) * omega,
                    omega,
                }
            }
        }
    }
}
