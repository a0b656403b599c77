//! Geometric stiffening (DESIGN section 5.2): the axial force N(s) of unit load cases, solved once on
//! the full FE model, gives geometric stiffness matrices K_g = ∫ N H'^T H' ds that are projected onto
//! the modes (Phi^T K_g Phi) and scaled at run time by the actual load: the spin rate squared for the
//! centrifugal case, the frame acceleration, the axial end forces. Without it a linear floating-frame
//! beam spun above its first bending frequency diverges.
//!
//! Each unit load case is a static solution K u = f with the body's supports; a floating body is held
//! statically determinate at its first boundary node (its joint carries the reaction). Within an
//! element N(s) = N1 - ∫_0^s p ds', with N1 from the element's end forces and p the axial part of the
//! element's own distributed load, so N is exact for the linear loads used here.

use super::FlexError;
use super::eigen::{congruence, select, spd_solve};
use super::element;
use super::fe::BeamModel;
use crate::math::{DMat, Vec2};

/// A unit load case whose axial force stiffens the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UnitLoad {
    /// Spin about the body-frame origin at 1 rad/s: distributed load rho A r, N/m.
    Centrifugal,
    /// Frame acceleration of 1 m/s^2 along `direction` (body frame, unit vector): inertial load
    /// -rho A a, N/m.
    FrameAcceleration {
        /// Unit direction in the body frame.
        direction: Vec2,
    },
    /// A force of 1 N along `direction` (body frame, unit vector) at FE node `node`.
    NodeForce {
        /// FE node index.
        node: usize,
        /// Unit direction in the body frame.
        direction: Vec2,
    },
}

impl UnitLoad {
    /// Distributed body-frame load of the case on element `e` at `xi`, N/m.
    fn distributed(&self, fe: &BeamModel, e: usize, xi: f64) -> Vec2 {
        let mu = fe.elements[e].section.mass_per_length();
        match self {
            UnitLoad::Centrifugal => fe.point_on(e, xi) * mu,
            UnitLoad::FrameAcceleration { direction } => -direction * mu,
            UnitLoad::NodeForce { .. } => Vec2::zeros(),
        }
    }
}

/// Full-size (FE DOFs) geometric stiffness of one unit load case with the DOFs `supports` held, N/m.
///
/// # Errors
/// [`FlexError::NotPositiveDefinite`] when the supports do not restrain the body.
pub fn unit_geometric_stiffness(
    fe: &BeamModel,
    supports: &[usize],
    load: &UnitLoad,
) -> Result<DMat, FlexError> {
    let ne = fe.elements.len();
    let mut f = fe.distributed_load(0..ne, |e, xi| load.distributed(fe, e, xi));
    if let UnitLoad::NodeForce { node, direction } = load {
        fe.check_nodes("", &[*node])?;
        let p = fe.point_load(*node, *direction, 0.0);
        f.iter_mut().zip(p).for_each(|(a, b)| *a += b);
    }
    let free: Vec<usize> = (0..fe.dof_count())
        .filter(|i| !supports.contains(i))
        .collect();
    let k_ff = select(&fe.stiffness(), &free, &free);
    let f_f = DMat::from_fn(free.len(), 1, |i, _| f[free[i]]);
    let u_f = spd_solve(&k_ff, &f_f, "K (unit load case supports)")?;
    let mut u = vec![0.0; fe.dof_count()];
    for (i, &d) in free.iter().enumerate() {
        u[d] = u_f[(i, 0)];
    }
    // Axial force law per element: N(xi) = N1 - h (p0 xi + (p1 - p0) xi^2 / 2).
    let laws: Vec<(f64, f64, f64, f64)> = (0..ne)
        .map(|e| {
            let (h, dir) = fe.element_geometry(e);
            let f_local = element::local_load(h, |xi| {
                let w = load.distributed(fe, e, xi);
                Vec2::new(dir.dot(&w), dir.x * w.y - dir.y * w.x)
            });
            let n1 = fe.start_tension(e, &u, &f_local);
            let p0 = fe.axial_component(e, load.distributed(fe, e, 0.0));
            let p1 = fe.axial_component(e, load.distributed(fe, e, 1.0));
            (n1, h, p0, p1)
        })
        .collect();
    Ok(fe.geometric_stiffness(|e, xi| {
        let (n1, h, p0, p1) = laws[e];
        n1 - h * (p0 * xi + 0.5 * (p1 - p0) * xi * xi)
    }))
}

/// A node-force unit case reduced onto the modes.
#[derive(Debug, Clone)]
pub struct NodeForceStiffness {
    /// FE node where the force acts.
    pub node: usize,
    /// Unit direction of the force, body frame.
    pub direction: Vec2,
    /// Phi^T K_g Phi per newton of force, (N/m)/N.
    pub matrix: DMat,
}

/// The reduced geometric stiffness matrices of a body (k x k each), to be scaled by the loads.
#[derive(Debug, Clone)]
pub struct GeometricStiffness {
    /// Centrifugal case per (rad/s)^2 of spin.
    pub centrifugal: DMat,
    /// Frame acceleration along body x and body y, per m/s^2.
    pub acceleration: [DMat; 2],
    /// Axial end loads, per N.
    pub node_forces: Vec<NodeForceStiffness>,
}

impl GeometricStiffness {
    /// Builds the reduced matrices for `shapes` (FE DOFs x k) with the given supports and node-force
    /// cases `(node, unit direction)`.
    ///
    /// # Errors
    /// As [`unit_geometric_stiffness`].
    pub fn new(
        fe: &BeamModel,
        supports: &[usize],
        shapes: &DMat,
        node_forces: &[(usize, Vec2)],
    ) -> Result<Self, FlexError> {
        let reduce = |load: UnitLoad| -> Result<DMat, FlexError> {
            Ok(congruence(
                &unit_geometric_stiffness(fe, supports, &load)?,
                shapes,
            ))
        };
        let acc = |d: Vec2| reduce(UnitLoad::FrameAcceleration { direction: d });
        Ok(GeometricStiffness {
            centrifugal: reduce(UnitLoad::Centrifugal)?,
            acceleration: [acc(Vec2::x())?, acc(Vec2::y())?],
            node_forces: node_forces
                .iter()
                .map(|&(node, d)| {
                    let direction = d.normalize();
                    Ok(NodeForceStiffness {
                        node,
                        direction,
                        matrix: reduce(UnitLoad::NodeForce { node, direction })?,
                    })
                })
                .collect::<Result<_, FlexError>>()?,
        })
    }

    /// The matrices of the `n` lowest modes only.
    #[must_use]
    pub fn truncated(&self, n: usize) -> Self {
        let sq = |m: &DMat| DMat::from_fn(n, n, |i, j| m[(i, j)]);
        GeometricStiffness {
            centrifugal: sq(&self.centrifugal),
            acceleration: [sq(&self.acceleration[0]), sq(&self.acceleration[1])],
            node_forces: self
                .node_forces
                .iter()
                .map(|c| NodeForceStiffness {
                    node: c.node,
                    direction: c.direction,
                    matrix: sq(&c.matrix),
                })
                .collect(),
        }
    }

    /// out = omega^2 K_c + a_x K_ax + a_y K_ay + sum_i F_i K_i: the geometric stiffness for spin
    /// rate `omega` (rad/s), frame acceleration `accel` (body frame, m/s^2) and node forces `forces`
    /// (N, one per node-force case; missing ones count as zero). Allocation-free.
    pub fn assemble(&self, omega: f64, accel: Vec2, forces: &[f64], out: &mut DMat) {
        let k = self.centrifugal.nrows();
        // column by column over slices (faer stores columns contiguously); every entry is the
        // same sum as before
        for j in 0..k {
            let (kc, kx, ky) = (
                &self.centrifugal.col_as_slice(j)[..k],
                &self.acceleration[0].col_as_slice(j)[..k],
                &self.acceleration[1].col_as_slice(j)[..k],
            );
            let o = &mut out.col_as_slice_mut(j)[..k];
            for i in 0..k {
                o[i] = omega * omega * kc[i] + accel.x * kx[i] + accel.y * ky[i];
            }
            for (c, f) in self.node_forces.iter().zip(forces) {
                for (x, m) in o.iter_mut().zip(&c.matrix.col_as_slice(j)[..k]) {
                    *x += f * m;
                }
            }
        }
    }
}
