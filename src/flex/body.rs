//! The reduced flexible body in the planar floating frame of reference: generalized coordinates
//! xi = (x, y, theta, q_1..q_k) with (x, y) the frame origin (m, ground frame), theta the frame angle
//! (rad) and q the orthonormal Craig-Bampton modal coordinates of Eq. (5). Everything evaluated per
//! time step is allocation-free and uses only the precomputed [`Invariants`].
//!
//! Mass matrix (s = s0 + E_bar q, J = J0 + J1 q + q^T M_qq q, g = g0 + G q, A = A(theta)):
//!
//! ```text
//! M(q) = [ m I2      A S s     A E_bar ]
//!        [ .         J         g^T     ]
//!        [ .         .         M_qq    ]
//! ```
//!
//! Quadratic-velocity forces Q_v = dT/dxi - M_dot xi_dot (Lagrange):
//! Q_v,R = A (s theta_dot^2 - 2 theta_dot S E_bar q_dot), Q_v,theta = -theta_dot (J1 + 2 M_qq q) q_dot,
//! Q_v,q = theta_dot^2 (J1 / 2 + M_qq q) - 2 theta_dot G q_dot.
//! Elastic and damping forces: Q_e = -K_qq q - D q_dot with D = diag(2 zeta_j omega_j) (orthonormal
//! modes).

use super::FlexError;
use super::craig_bampton::{ModalBasis, to_hz};
use super::eigen::congruence;
use super::geometric::GeometricStiffness;
use super::invariants::Invariants;
use super::space::ModalSpace;
use crate::math::{DMat, Vec2, perp, rot};

/// Default modal damping ratio (2 % of critical, DESIGN section 5.2).
pub const DEFAULT_DAMPING_RATIO: f64 = 0.02;

/// Modal shape of one node: undeformed position and the rows of Phi at its DOFs.
#[derive(Debug, Clone)]
pub struct NodeShape {
    /// Undeformed position in the body frame, m.
    pub position: Vec2,
    /// x and y displacement per unit modal coordinate, m.
    pub translation: [Vec<f64>; 2],
    /// Rotation (slope) per unit modal coordinate, rad.
    pub rotation: Vec<f64>,
    /// Indices of the node's x, y and rotation DOFs in the body's space (rows of `shapes`).
    pub dofs: [usize; 3],
}

impl NodeShape {
    /// Elastic displacement Phi_t q of the node, body frame, m.
    #[must_use]
    pub fn displacement(&self, q: &[f64]) -> Vec2 {
        Vec2::new(dotv(&self.translation[0], q), dotv(&self.translation[1], q))
    }
}

pub(crate) fn dotv(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A reduced flexible body ready for the multibody engine.
#[derive(Debug, Clone)]
pub struct ReducedBody {
    /// Name from the model file.
    pub name: String,
    /// The inertia invariants.
    pub invariants: Invariants,
    /// Circular frequency of each retained mode, rad/s.
    pub omegas: Vec<f64>,
    /// Damping ratio of each retained mode (1 = critical).
    pub damping_ratios: Vec<f64>,
    /// Modal stiffness K_qq = Phi^T K Phi, N/m per unit q^2 (diag omega^2 for orthonormal modes).
    pub modal_stiffness: DMat,
    /// Modal damping D = diag(2 zeta_j omega_j) (orthonormal modes), N.s/m per unit q^2.
    pub modal_damping: DMat,
    /// The modes (space dim x k) for projecting nodal loads.
    pub shapes: DMat,
    /// Node shapes, indexed like the space's nodes (FE nodes, or superelement boundary nodes).
    pub nodes: Vec<NodeShape>,
    /// Reduced geometric stiffness matrices, when computed.
    pub geometric: Option<GeometricStiffness>,
}

impl ReducedBody {
    /// Builds the body from its space and orthonormal modes. `damping_ratios`: empty for the 2 %
    /// default, one value for all modes, or one per mode (missing ones get the last given).
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for a negative or non-finite damping ratio, or shapes whose row
    /// count is not the space dimension.
    pub fn new(
        name: &str,
        space: &ModalSpace,
        basis: &ModalBasis,
        damping_ratios: &[f64],
    ) -> Result<Self, FlexError> {
        let phi = &basis.shapes;
        if phi.nrows() != space.dim() {
            return Err(FlexError::DimensionMismatch {
                what: format!("modes of body '{name}'"),
                expected: space.dim(),
                found: phi.nrows(),
            });
        }
        if damping_ratios.iter().any(|z| !z.is_finite() || *z < 0.0) {
            return Err(FlexError::spec(name, "damping ratios must be >= 0"));
        }
        let k = phi.ncols();
        let zeta: Vec<f64> = (0..k)
            .map(|j| {
                damping_ratios
                    .get(j)
                    .or(damping_ratios.last())
                    .copied()
                    .unwrap_or(DEFAULT_DAMPING_RATIO)
            })
            .collect();
        let modal_damping = DMat::from_fn(k, k, |i, j| {
            if i == j {
                2.0 * zeta[i] * basis.omegas[i]
            } else {
                0.0
            }
        });
        let nodes = space
            .nodes
            .iter()
            .map(|n| {
                let row = |d: usize| (0..k).map(|c| phi[(d, c)]).collect::<Vec<f64>>();
                NodeShape {
                    position: n.position,
                    translation: [row(n.dofs[0]), row(n.dofs[1])],
                    rotation: row(n.dofs[2]),
                    dofs: n.dofs,
                }
            })
            .collect();
        Ok(ReducedBody {
            name: name.to_string(),
            invariants: Invariants::new(space, phi),
            omegas: basis.omegas.clone(),
            damping_ratios: zeta,
            modal_stiffness: congruence(&space.stiffness, phi),
            modal_damping,
            shapes: phi.clone(),
            nodes,
            geometric: None,
        })
    }

    /// Number of modal coordinates k.
    #[must_use]
    pub fn mode_count(&self) -> usize {
        self.omegas.len()
    }

    /// Number of generalized coordinates 3 + k.
    #[must_use]
    pub fn coordinate_count(&self) -> usize {
        3 + self.mode_count()
    }

    /// Frequencies of the retained modes, Hz.
    #[must_use]
    pub fn frequencies_hz(&self) -> Vec<f64> {
        to_hz(&self.omegas)
    }

    /// First moment s(q) = s0 + E_bar q, body frame, kg.m.
    #[must_use]
    pub fn first_moment(&self, q: &[f64]) -> Vec2 {
        let inv = &self.invariants;
        inv.first_moment
            + Vec2::new(
                dotv(&inv.modal_first_moment[0], q),
                dotv(&inv.modal_first_moment[1], q),
            )
    }

    /// Polar moment J(q) = J0 + J1 q + q^T M_qq q about the frame origin, kg.m^2.
    #[must_use]
    pub fn polar_moment(&self, q: &[f64]) -> f64 {
        let inv = &self.invariants;
        inv.polar_moment + dotv(&inv.polar_moment_modal, q) + quad(&inv.modal_mass, q, q)
    }

    /// Writes the mass matrix M(theta, q) ((3+k) x (3+k), see the module doc) into `out`.
    pub fn mass_matrix(&self, theta: f64, q: &[f64], out: &mut DMat) {
        let inv = &self.invariants;
        let k = self.mode_count();
        let a = rot(theta);
        let ass = a * perp(self.first_moment(q));
        let polar = self.polar_moment(q);
        // column by column (faer stores columns contiguously): the frame columns get their first
        // three rows here and their modal rows in the loop below, with the symmetric entries
        let frame = [
            [inv.mass, 0.0, ass[0]],
            [0.0, inv.mass, ass[1]],
            [ass[0], ass[1], polar],
        ];
        for (c, top) in frame.iter().enumerate() {
            out.col_as_slice_mut(c)[..3].copy_from_slice(top);
        }
        for j in 0..k {
            let ae = a * Vec2::new(inv.modal_first_moment[0][j], inv.modal_first_moment[1][j]);
            let mut g = inv.rotation_coupling[j];
            for (i, qi) in q.iter().enumerate() {
                g += inv.coriolis.col_as_slice(i)[j] * qi;
            }
            out.col_as_slice_mut(0)[3 + j] = ae[0];
            out.col_as_slice_mut(1)[3 + j] = ae[1];
            out.col_as_slice_mut(2)[3 + j] = g;
            let col = &mut out.col_as_slice_mut(3 + j)[..3 + k];
            col[..3].copy_from_slice(&[ae[0], ae[1], g]);
            col[3..].copy_from_slice(&inv.modal_mass.col_as_slice(j)[..k]);
        }
    }

    /// Writes the quadratic-velocity forces Q_v (3+k entries, N, N.m, modal) into `out`.
    pub fn quadratic_velocity_forces(
        &self,
        theta: f64,
        theta_dot: f64,
        q: &[f64],
        q_dot: &[f64],
        out: &mut [f64],
    ) {
        let inv = &self.invariants;
        let k = self.mode_count();
        let ebar_qd = Vec2::new(
            dotv(&inv.modal_first_moment[0], q_dot),
            dotv(&inv.modal_first_moment[1], q_dot),
        );
        let fr = rot(theta)
            * (self.first_moment(q) * theta_dot * theta_dot - perp(ebar_qd) * (2.0 * theta_dot));
        out[0] = fr.x;
        out[1] = fr.y;
        let mut dj = dotv(&inv.polar_moment_modal, q_dot);
        dj += 2.0 * quad(&inv.modal_mass, q, q_dot);
        out[2] = -theta_dot * dj;
        for j in 0..k {
            let mut mq = 0.0;
            let mut gq = 0.0;
            for i in 0..k {
                mq += inv.modal_mass[(j, i)] * q[i];
                gq += inv.coriolis[(j, i)] * q_dot[i];
            }
            out[3 + j] = theta_dot * theta_dot * (0.5 * inv.polar_moment_modal[j] + mq)
                - 2.0 * theta_dot * gq;
        }
    }

    /// Writes the elastic and modal damping forces -K_qq q - D q_dot (k entries) into `out`.
    pub fn elastic_forces(&self, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate().take(self.mode_count()) {
            let mut f = 0.0;
            for i in 0..q.len() {
                f -= self.modal_stiffness[(j, i)] * q[i] + self.modal_damping[(j, i)] * q_dot[i];
            }
            *o = f;
        }
    }

    /// The body with only its `n` lowest modes (for a truncation chosen from the integrator's step).
    /// Exact: every invariant is linear or bilinear in the modes, so truncation is slicing.
    #[must_use]
    pub fn truncated(&self, n: usize) -> ReducedBody {
        let n = n.min(self.mode_count());
        let sq = |m: &DMat| DMat::from_fn(n, n, |i, j| m[(i, j)]);
        let cut = |v: &[f64]| v[..n].to_vec();
        let inv = &self.invariants;
        ReducedBody {
            name: self.name.clone(),
            invariants: Invariants {
                mass: inv.mass,
                first_moment: inv.first_moment,
                modal_first_moment: [
                    cut(&inv.modal_first_moment[0]),
                    cut(&inv.modal_first_moment[1]),
                ],
                polar_moment: inv.polar_moment,
                polar_moment_modal: cut(&inv.polar_moment_modal),
                rotation_coupling: cut(&inv.rotation_coupling),
                modal_mass: sq(&inv.modal_mass),
                coriolis: sq(&inv.coriolis),
            },
            omegas: cut(&self.omegas),
            damping_ratios: cut(&self.damping_ratios),
            modal_stiffness: sq(&self.modal_stiffness),
            modal_damping: sq(&self.modal_damping),
            shapes: DMat::from_fn(self.shapes.nrows(), n, |i, j| self.shapes[(i, j)]),
            nodes: self
                .nodes
                .iter()
                .map(|s| NodeShape {
                    position: s.position,
                    translation: [cut(&s.translation[0]), cut(&s.translation[1])],
                    rotation: cut(&s.rotation),
                    dofs: s.dofs,
                })
                .collect(),
            geometric: self.geometric.as_ref().map(|g| g.truncated(n)),
        }
    }

    /// Strain energy 1/2 q^T K_qq q, J.
    #[must_use]
    pub fn strain_energy(&self, q: &[f64]) -> f64 {
        0.5 * quad(&self.modal_stiffness, q, q)
    }
}

/// a^T M b for a small dense M.
pub(crate) fn quad(m: &DMat, a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (i, ai) in a.iter().enumerate() {
        for (j, bj) in b.iter().enumerate() {
            s += ai * m[(i, j)] * bj;
        }
    }
    s
}
