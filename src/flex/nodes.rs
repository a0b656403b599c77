//! Kinematics of a node (marker) of a reduced body: position r = R + A(theta) (X + Phi_t q), section
//! angle theta + Phi_r q (relative to its undeformed orientation), their Jacobians with respect to
//! the generalized coordinates (x, y, theta, q) and the velocity-product part of the acceleration,
//! which the engine's constraint equations need. A point force at a node is applied through J^T.

use super::body::{ReducedBody, dotv};
use crate::math::{DMat, Vec2, perp, rot};

impl ReducedBody {
    /// Position of node `node` in the ground frame, m, for frame origin `origin` (m), frame angle
    /// `theta` (rad) and modal coordinates `q`.
    ///
    /// # Panics
    /// When `node` is out of range.
    #[must_use]
    pub fn node_position(&self, node: usize, origin: Vec2, theta: f64, q: &[f64]) -> Vec2 {
        let n = &self.nodes[node];
        origin + rot(theta) * (n.position + n.displacement(q))
    }

    /// Absolute section rotation of node `node`: theta + Phi_r q, rad (add the undeformed
    /// tangent angle for the absolute tangent direction).
    #[must_use]
    pub fn node_slope(&self, node: usize, theta: f64, q: &[f64]) -> f64 {
        theta + dotv(&self.nodes[node].rotation, q)
    }

    /// Writes the 3 x (3+k) Jacobian of (position x, position y, slope) of `node` with respect to
    /// (x, y, theta, q) into `out`.
    pub fn node_jacobian(&self, node: usize, theta: f64, q: &[f64], out: &mut DMat) {
        let n = &self.nodes[node];
        let a = rot(theta);
        let asp = a * perp(n.position + n.displacement(q));
        for r in 0..3 {
            for c in 0..3 {
                out[(r, c)] = 0.0;
            }
        }
        out[(0, 0)] = 1.0;
        out[(1, 1)] = 1.0;
        out[(0, 2)] = asp.x;
        out[(1, 2)] = asp.y;
        out[(2, 2)] = 1.0;
        for j in 0..self.mode_count() {
            let col = a * Vec2::new(n.translation[0][j], n.translation[1][j]);
            out[(0, 3 + j)] = col.x;
            out[(1, 3 + j)] = col.y;
            out[(2, 3 + j)] = n.rotation[j];
        }
    }

    /// Node acceleration terms that do not multiply the generalized accelerations:
    /// -theta_dot^2 A p + 2 theta_dot A S Phi_t q_dot, m/s^2 (the slope has none).
    #[must_use]
    pub fn node_acceleration_bias(
        &self,
        node: usize,
        theta: f64,
        theta_dot: f64,
        q: &[f64],
        q_dot: &[f64],
    ) -> Vec2 {
        let n = &self.nodes[node];
        let p = n.position + n.displacement(q);
        let v = n.displacement(q_dot);
        rot(theta) * (-p * theta_dot * theta_dot + perp(v) * (2.0 * theta_dot))
    }

    /// Adds the generalized force J^T (F, M) of a ground-frame force `force` (N) and moment `moment`
    /// (N.m) at `node` to `out` (3+k entries).
    pub fn add_node_force(
        &self,
        node: usize,
        theta: f64,
        q: &[f64],
        force: Vec2,
        moment: f64,
        out: &mut [f64],
    ) {
        let n = &self.nodes[node];
        let a = rot(theta);
        let asp = a * perp(n.position + n.displacement(q));
        out[0] += force.x;
        out[1] += force.y;
        out[2] += asp.dot(&force) + moment;
        let fb = a.transpose() * force;
        for j in 0..self.mode_count() {
            out[3 + j] +=
                n.translation[0][j] * fb.x + n.translation[1][j] * fb.y + n.rotation[j] * moment;
        }
    }
}
