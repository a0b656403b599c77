//! Projection of body-fixed (follower) nodal loads onto the generalized coordinates: point loads,
//! consistent distributed loads and the uniform thermal curvature of a bimetal, all given as nodal
//! vectors f in the body's space (see [`super::BeamModel::distributed_load`],
//! [`super::BeamModel::point_load`], [`super::BeamModel::thermal_curvature_load`]). The virtual work
//! f . (E A^T dR + (Gamma0 + S Phi q) dtheta + Phi dq) gives the precomputed pieces below.

use super::FlexError;
use super::body::{ReducedBody, dotv};
use crate::math::{Vec2, cross, rot};

/// A body-frame load pattern reduced onto (x, y, theta, q), to be scaled at run time (for example by
/// i^2 for an electrodynamic force, or by the thermal curvature of the bimetal).
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectedLoad {
    /// Resultant force in the body frame, N.
    pub force: Vec2,
    /// Moment about the frame origin in the undeformed configuration, N.m.
    pub moment: f64,
    /// Change of that moment per unit modal coordinate (the load's points move with the
    /// deformation), N.m.
    pub moment_modal: Vec<f64>,
    /// Modal forces Phi^T f.
    pub modal: Vec<f64>,
}

impl ProjectedLoad {
    /// Adds `scale` times this load's generalized force at frame angle `theta` (rad) and modal
    /// coordinates `q` to `out` (3+k entries). Allocation-free.
    pub fn add_generalized_force(&self, theta: f64, q: &[f64], scale: f64, out: &mut [f64]) {
        let f = rot(theta) * self.force * scale;
        out[0] += f.x;
        out[1] += f.y;
        out[2] += scale * (self.moment + dotv(&self.moment_modal, q));
        for (o, m) in out[3..].iter_mut().zip(&self.modal) {
            *o += scale * m;
        }
    }
}

impl ReducedBody {
    /// Reduces the body-frame nodal load vector `f` (space dimension: N at translation DOFs, N.m at
    /// rotation DOFs) onto the generalized coordinates.
    ///
    /// # Errors
    /// [`FlexError::DimensionMismatch`] when `f` does not have the space dimension.
    pub fn project_nodal_load(&self, f: &[f64]) -> Result<ProjectedLoad, FlexError> {
        if f.len() != self.shapes.nrows() {
            return Err(FlexError::DimensionMismatch {
                what: format!("nodal load of body '{}'", self.name),
                expected: self.shapes.nrows(),
                found: f.len(),
            });
        }
        let k = self.mode_count();
        let mut force = Vec2::zeros();
        let mut moment = 0.0;
        let mut moment_modal = vec![0.0; k];
        for n in &self.nodes {
            let dofs = n.dofs;
            let fn_ = Vec2::new(f[dofs[0]], f[dofs[1]]);
            force += fn_;
            moment += cross(n.position, fn_) + f[dofs[2]];
            for (j, mm) in moment_modal.iter_mut().enumerate() {
                *mm += cross(Vec2::new(n.translation[0][j], n.translation[1][j]), fn_);
            }
        }
        let modal = (0..k)
            .map(|j| (0..f.len()).map(|r| self.shapes[(r, j)] * f[r]).sum())
            .collect();
        Ok(ProjectedLoad {
            force,
            moment,
            moment_modal,
            modal,
        })
    }
}
