//! Planar floating-frame inertia invariants of a reduced body, precomputed once from the mass matrix
//! of its [`ModalSpace`] and its modes Phi (k columns, Eq. (5) of the paper).
//!
//! With r = R + A(theta) (X + Phi q) and the kinetic energy T = 1/2 ∫ rho |r_dot|^2 dV:
//! - m = ∫ rho dV, s0 = ∫ rho X dV, J0 = ∫ rho |X|^2 dV (from the exactly represented rigid fields);
//! - modal first moment E_bar = ∫ rho Phi dV (2 x k), so s(q) = s0 + E_bar q;
//! - polar moment J(q) = J0 + J1 q + q^T M_qq q with J1 = 2 ∫ rho X . Phi dV;
//! - rotation-mode coupling g(q) = g0 + G q with g0 = ∫ rho Phi^T S X dV;
//! - modal mass M_qq = Phi^T M Phi (identity for orthonormal modes);
//! - Coriolis matrix G = ∫ rho Phi^T S Phi dV = Phi^T M_S Phi, skew-symmetric.
//!
//! S is the quarter-turn [[0, -1], [1, 0]].

use super::eigen::congruence;
use super::space::ModalSpace;
use crate::math::{DMat, Vec2};

/// The inertia invariants of one reduced body (k = number of modes).
#[derive(Debug, Clone)]
pub struct Invariants {
    /// Mass m, kg.
    pub mass: f64,
    /// First moment s0 = ∫ rho X dV about the frame origin, kg.m (m times the centre of mass).
    pub first_moment: Vec2,
    /// Modal first moment E_bar: `[x row, y row]`, k entries each, kg per unit modal coordinate.
    pub modal_first_moment: [Vec<f64>; 2],
    /// Polar moment of inertia J0 about the frame origin, kg.m^2.
    pub polar_moment: f64,
    /// First-order change of the polar moment J1 = 2 ∫ rho X . phi_j dV, kg.m per unit q_j.
    pub polar_moment_modal: Vec<f64>,
    /// Rotation-mode coupling g0 = ∫ rho phi_j . (S X) dV, kg.m per unit q_j.
    pub rotation_coupling: Vec<f64>,
    /// Modal mass M_qq = Phi^T M Phi (k x k), kg per unit q^2.
    pub modal_mass: DMat,
    /// Skew Coriolis matrix G = ∫ rho Phi^T S Phi dV (k x k).
    pub coriolis: DMat,
}

fn dot(a: &[f64], m: &DMat, b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (i, ai) in a.iter().enumerate() {
        if *ai == 0.0 {
            continue;
        }
        for (j, bj) in b.iter().enumerate() {
            s += ai * m[(i, j)] * bj;
        }
    }
    s
}

/// Row vector v^T M Phi (k entries).
fn row_times(v: &[f64], m: &DMat, phi: &DMat) -> Vec<f64> {
    (0..phi.ncols())
        .map(|c| {
            let col: Vec<f64> = (0..phi.nrows()).map(|r| phi[(r, c)]).collect();
            dot(v, m, &col)
        })
        .collect()
}

impl Invariants {
    /// Computes the invariants of the modes `phi` (space dim x k) in `space`.
    #[must_use]
    pub fn new(space: &ModalSpace, phi: &DMat) -> Self {
        let m = &space.mass;
        let ex = space.field(|_| [1.0, 0.0, 0.0]);
        let ey = space.field(|_| [0.0, 1.0, 0.0]);
        let xn = space.field(|p| [p.x, p.y, 0.0]);
        // Velocity field of a unit rigid rotation about the origin: (-Y, X, 1).
        let gamma0 = space.field(|p| [-p.y, p.x, 1.0]);
        let k = phi.ncols();
        let coriolis = match &space.skew_mass {
            Some(ms) => {
                let g = phi.transpose() * (ms * phi);
                DMat::from_fn(k, k, |i, j| 0.5 * (g[(i, j)] - g[(j, i)]))
            }
            None => DMat::zeros(k, k),
        };
        Invariants {
            mass: dot(&ex, m, &ex),
            first_moment: Vec2::new(dot(&ey, m, &gamma0), -dot(&ex, m, &gamma0)),
            modal_first_moment: [row_times(&ex, m, phi), row_times(&ey, m, phi)],
            polar_moment: dot(&gamma0, m, &gamma0),
            polar_moment_modal: row_times(&xn, m, phi).iter().map(|v| 2.0 * v).collect(),
            rotation_coupling: row_times(&gamma0, m, phi),
            modal_mass: congruence(m, phi),
            coriolis,
        }
    }

    /// Number of modal coordinates k.
    #[must_use]
    pub fn mode_count(&self) -> usize {
        self.polar_moment_modal.len()
    }
}
