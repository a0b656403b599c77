//! Rigid bodies in absolute planar coordinates q_k = (x, y, theta) of their centre of mass, flexible
//! bodies in floating-frame coordinates (x, y, theta, q_1..q_k) and markers (points with a direction)
//! fixed on a body, at an FE node of a flexible body, or on the ground. A marker's world position is
//! r = x + A(theta) s (rigid) or r = x + A(theta) (s0 + Phi_t q) (flexible: it follows the node's
//! elastic translation; its axis turns with the node's slope Phi_r q) — the body-point kinematics
//! behind the constraint equations Psi of Eq. (6).

use crate::math::{Mat2, Vec2, perp, rot};
use std::sync::Arc;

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

/// Modal shape of the FE node carrying a marker on a flexible body.
#[derive(Clone, Debug, PartialEq)]
pub struct FlexNode {
    /// FE node index in the body.
    pub node: usize,
    /// Body-frame x and y displacement per unit modal coordinate, m.
    pub translation: [Vec<f64>; 2],
    /// Slope per unit modal coordinate, rad.
    pub rotation: Vec<f64>,
}

/// A point with a direction, attached to a body (or to the ground when `body` is `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Index of the carrying body, `None` for the ground.
    pub body: Option<usize>,
    /// Position s in the body frame (centroidal for a rigid body, the undeformed FE node position
    /// for a flexible one), m; on the ground it is the world position.
    pub point: Vec2,
    /// Direction angle alpha in the body frame, rad (the marker's x axis is A(theta + alpha) e_x).
    pub angle: f64,
    /// Name `body/marker` used in model files.
    pub name: String,
    /// First generalized coordinate of the carrying body (its x), see [`super::System::body_dof`].
    pub first_dof: usize,
    /// The FE node shape when the carrying body is flexible.
    pub flex: Option<Arc<FlexNode>>,
}

/// A marker evaluated at a configuration: world position, world offset from the body frame origin
/// and the absolute angle of its axis.
///
/// For a flexible marker the pair functions of the engine see it as a rigid point at the current
/// offset `w` turning with `omega` = d(phi)/dt; `bias` is the part of its acceleration that this
/// frozen-rigid view misses (zero on rigid bodies).
#[derive(Clone, Copy, Debug)]
pub struct MarkerState {
    /// World position r, m.
    pub r: Vec2,
    /// World offset w = A(theta) s from the body frame origin (centre of mass when rigid), m (zero on
    /// the ground).
    pub w: Vec2,
    /// Absolute axis angle theta + alpha (+ Phi_r q on a flexible body), rad.
    pub phi: f64,
    /// Velocity dr/dt, m/s.
    pub rdot: Vec2,
    /// Angular velocity of the marker axis d(phi)/dt (of the carrying body when rigid), rad/s.
    pub omega: f64,
    /// Frame angle theta of the carrying body, rad.
    pub theta: f64,
    /// Frame angular velocity theta_dot, rad/s.
    pub theta_dot: f64,
    /// Frame rotation A(theta) (evaluated once here so that the pair functions and the modal
    /// columns do not evaluate sin and cos again; the identity on the ground).
    pub rot: Mat2,
    /// Acceleration missed by the frozen-rigid view: w (omega^2 - theta_dot^2) + 2 theta_dot S A
    /// Phi_t q_dot, m/s^2 (zero on rigid bodies and the ground).
    pub bias: Vec2,
}

impl Marker {
    /// First generalized coordinate index of the carrying body, if any.
    #[must_use]
    pub fn dof(&self) -> Option<usize> {
        self.body.map(|_| self.first_dof)
    }

    /// Number of modal coordinates of the carrying body seen by this marker (0 unless flexible).
    #[must_use]
    pub fn modes(&self) -> usize {
        self.flex.as_ref().map_or(0, |f| f.rotation.len())
    }

    /// Column `j` of the map from the body's modal velocity q_dot_j to the marker's frozen-rigid
    /// local velocity (x, y, theta): (A Phi_t,j - S w Phi_r,j, Phi_r,j), at state `s`.
    #[must_use]
    #[inline]
    pub fn modal_column(&self, s: &MarkerState, j: usize) -> [f64; 3] {
        let Some(f) = &self.flex else {
            return [0.0; 3];
        };
        let t = s.rot * Vec2::new(f.translation[0][j], f.translation[1][j]);
        let r = f.rotation[j];
        let c = t - perp(s.w) * r;
        [c.x, c.y, r]
    }

    /// Evaluate at positions `q` (m, rad) and velocities `v` (m/s, rad/s).
    #[must_use]
    pub fn eval(&self, q: &[f64], v: &[f64]) -> MarkerState {
        if self.body.is_none() {
            return MarkerState {
                r: self.point,
                w: Vec2::zeros(),
                phi: self.angle,
                rdot: Vec2::zeros(),
                omega: 0.0,
                theta: 0.0,
                theta_dot: 0.0,
                rot: Mat2::identity(),
                bias: Vec2::zeros(),
            };
        }
        self.eval_with(q, v, rot(q[self.first_dof + 2]))
    }

    /// [`Marker::eval`] on a body with its frame rotation `a` = A(theta) already evaluated (the
    /// system evaluates each body's once per configuration: a body carries many markers).
    #[must_use]
    pub fn eval_with(&self, q: &[f64], v: &[f64], a: Mat2) -> MarkerState {
        if self.body.is_none() {
            return self.eval(q, v);
        }
        let k = self.first_dof;
        let theta = q[k + 2];
        let theta_dot = v[k + 2];
        match &self.flex {
            None => {
                let w = a * self.point;
                MarkerState {
                    r: Vec2::new(q[k], q[k + 1]) + w,
                    w,
                    phi: theta + self.angle,
                    rdot: Vec2::new(v[k], v[k + 1]) + perp(w) * theta_dot,
                    omega: theta_dot,
                    theta,
                    theta_dot,
                    rot: a,
                    bias: Vec2::zeros(),
                }
            }
            Some(f) => {
                let m = f.rotation.len();
                let (qm, vm) = (&q[k + 3..k + 3 + m], &v[k + 3..k + 3 + m]);
                // the six modal sums in one pass, each in the order (and from the -0.0) of
                // `Iterator::sum`: translation x, y and slope against q and q_dot (unrolled for the
                // default four modes)
                let t = &f.translation;
                let s = if m == 4 && t[0].len() == 4 && t[1].len() == 4 {
                    modal_sums(&t[0][..4], &t[1][..4], &f.rotation[..4], &qm[..4], &vm[..4])
                } else {
                    modal_sums(&t[0], &t[1], &f.rotation, qm, vm)
                };
                let u = self.point + Vec2::new(s[0], s[1]);
                let udot = a * Vec2::new(s[2], s[3]);
                let w = a * u;
                let omega = theta_dot + s[5];
                MarkerState {
                    r: Vec2::new(q[k], q[k + 1]) + w,
                    w,
                    phi: theta + self.angle + s[4],
                    rdot: Vec2::new(v[k], v[k + 1]) + perp(w) * theta_dot + udot,
                    omega,
                    theta,
                    theta_dot,
                    rot: a,
                    bias: w * (omega * omega - theta_dot * theta_dot)
                        + perp(udot) * (2.0 * theta_dot),
                }
            }
        }
    }
}

/// The six modal sums of a flexible marker (see [`Marker::eval_with`]) over the shortest of the
/// slices, as zipped iterators would.
#[inline(always)]
fn modal_sums(tx: &[f64], ty: &[f64], r: &[f64], qm: &[f64], vm: &[f64]) -> [f64; 6] {
    let mut s = [-0.0; 6];
    let shape = tx.iter().zip(ty).zip(r);
    for (((tx, ty), r), (qj, vj)) in shape.zip(qm.iter().zip(vm)) {
        s[0] += tx * qj;
        s[1] += ty * qj;
        s[2] += tx * vj;
        s[3] += ty * vj;
        s[4] += r * qj;
        s[5] += r * vj;
    }
    s
}
