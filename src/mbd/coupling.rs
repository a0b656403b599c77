//! What a coupling to other physics needs from an assembled [`System`]: named force elements and
//! their preloads, the compliant contact force, body-fixed point loads on rigid and flexible bodies
//! (on a flexible beam interpolated with the Hermite shape functions of its elements and projected
//! on the modes, the virtual work f . (dR + S A (X + u) dtheta + A Phi(X) dq)), the modal force of a
//! uniform thermal curvature (bimetal), body frames and readable event names.

use super::contact::Contact;
use super::error::MbdError;
use super::force::ForceElement;
use super::problem::Topology;
use super::system::{EventSource, System};
use crate::flex::BeamModel;
use crate::math::{Vec2, cross, perp, rot};

fn model_err(field: String, reason: impl Into<String>) -> MbdError {
    MbdError::Model {
        field,
        reason: reason.into(),
    }
}

/// Displacement per unit modal coordinate j of the material point `p` (body frame, m) of a beam:
/// Hermite cubic transverse and linear axial interpolation on the nearest element, plus the
/// rotation of the point's offset from the element axis. Returns (element, xi) and fills `out`.
fn beam_point_shape(
    beam: &BeamModel,
    nodes: &[crate::flex::NodeShape],
    p: Vec2,
    out: &mut Vec<Vec2>,
) -> Option<(usize, f64)> {
    let mut best: Option<(f64, usize, f64)> = None;
    for (e, el) in beam.elements.iter().enumerate() {
        let [a, b] = el.nodes;
        let (pa, pb) = (beam.nodes[a], beam.nodes[b]);
        let d = pb - pa;
        let xi = ((p - pa).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let dist = (pa + d * xi - p).norm();
        if best.is_none_or(|(bd, _, _)| dist < bd) {
            best = Some((dist, e, xi));
        }
    }
    let (_, e, xi) = best?;
    let [a, b] = beam.elements[e].nodes;
    let (pa, pb) = (beam.nodes[a], beam.nodes[b]);
    let h = (pb - pa).norm();
    let ex = (pb - pa) / h;
    let ey = perp(ex);
    let offset = (p - (pa + (pb - pa) * xi)).dot(&ey);
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        h * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        h * (x3 - x2),
    ];
    let dn = [
        (-6.0 * xi + 6.0 * x2) / h,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / h,
        3.0 * x2 - 2.0 * xi,
    ];
    let (na, nb) = (nodes.get(a)?, nodes.get(b)?);
    out.clear();
    for j in 0..na.rotation.len() {
        let ta = Vec2::new(na.translation[0][j], na.translation[1][j]);
        let tb = Vec2::new(nb.translation[0][j], nb.translation[1][j]);
        let (ra, rb) = (na.rotation[j], nb.rotation[j]);
        let axial = ta.dot(&ex) * (1.0 - xi) + tb.dot(&ex) * xi;
        let (wa, wb) = (ta.dot(&ey), tb.dot(&ey));
        let w = n[0] * wa + n[1] * ra + n[2] * wb + n[3] * rb;
        let slope = dn[0] * wa + dn[1] * ra + dn[2] * wb + dn[3] * rb;
        out.push(ex * (axial - offset * slope) + ey * w);
    }
    Some((e, xi))
}

impl System {
    /// Index in [`System::forces`] of the force element named `name`.
    #[must_use]
    pub fn force_index(&self, name: &str) -> Option<usize> {
        self.force_names
            .iter()
            .position(|n| n.as_deref() == Some(name))
    }

    /// Name of force element `k`, if it has one.
    #[must_use]
    pub fn force_name(&self, k: usize) -> Option<&str> {
        self.force_names.get(k).and_then(|n| n.as_deref())
    }

    /// Set the preload (N for a translational spring, N m for a rotational one) of spring element
    /// `k`, e.g. the calibrated armature return-spring torque.
    ///
    /// # Errors
    /// [`MbdError::Model`] when `k` is not a spring or the value is not finite.
    pub fn set_force_preload(&mut self, k: usize, value: f64) -> Result<(), MbdError> {
        let field = format!("forces[{k}].preload");
        if !value.is_finite() {
            return Err(model_err(field, format!("must be finite, got {value}")));
        }
        match self.forces.get_mut(k) {
            Some(
                ForceElement::Spring { preload, .. }
                | ForceElement::RotationalSpring { preload, .. },
            ) => {
                *preload = value;
                Ok(())
            }
            _ => Err(model_err(field, "not a spring element")),
        }
    }

    /// Index of the compliant contact named `name`.
    #[must_use]
    pub fn contact_index(&self, name: &str) -> Option<usize> {
        self.contacts.iter().position(|c| c.name == name)
    }

    /// Normal force of compliant contact `c` at (q, v) with the contact memory of `topo`, N (0 when
    /// apart or off its face; Hunt-Crossley damping and the face-edge ramp included).
    #[must_use]
    pub fn contact_force(&self, c: usize, q: &[f64], v: &[f64], topo: &Topology) -> f64 {
        if topo.is_blocked(c) {
            return 0.0;
        }
        let ct: &Contact = &self.contacts[c];
        ct.force_at(&self.markers, q, v, topo.impact_speed[c])
    }

    /// Record that rigid body `k` stands for a flexible-body entry whose frame origin lies at `-c`
    /// from its centre of mass (`c` = centre of mass in the entry's body frame, m).
    pub fn set_frame_offset(&mut self, k: usize, c: Vec2) {
        self.frame_offset[k] = c;
    }

    /// Centre of mass of body `k` in its model-file body frame, m: zero for a rigid body of the file,
    /// the beam's centre of mass for a flexible-body entry built rigid (the frame of a flexible body
    /// is its own frame, zero).
    #[must_use]
    pub fn frame_offset(&self, k: usize) -> Vec2 {
        self.frame_offset[k]
    }

    /// Model-file frame of body `k` at positions q: origin (m) and angle (rad) (for a flexible-body
    /// entry built rigid, the beam frame, not the centre of mass).
    #[must_use]
    pub fn body_frame(&self, k: usize, q: &[f64]) -> (Vec2, f64) {
        let i = self.body_dof(k);
        let th = q[i + 2];
        (
            Vec2::new(q[i], q[i + 1]) - rot(th) * self.frame_offset[k],
            th,
        )
    }

    /// Attach the beam model that flexible body `k` was reduced from; precomputes the unit
    /// thermal-curvature load on its modes.
    ///
    /// # Errors
    /// [`MbdError::Model`] when the body is not flexible or the beam does not fit its modes.
    pub fn set_beam_model(&mut self, k: usize, beam: BeamModel) -> Result<(), MbdError> {
        let name = self.bodies[k].name.clone();
        let Some(i) = self.flex.iter().position(|p| p.body == k) else {
            return Err(model_err(name, "not a flexible body"));
        };
        let p = &mut self.flex[i];
        if beam.nodes.len() != p.reduced.nodes.len() {
            return Err(model_err(
                name,
                format!(
                    "beam has {} nodes, the reduced body {}",
                    beam.nodes.len(),
                    p.reduced.nodes.len()
                ),
            ));
        }
        let load = p
            .reduced
            .project_nodal_load(&beam.thermal_curvature_load(1.0))
            .map_err(|e| model_err(name, e.to_string()))?;
        p.unit_curvature = Some(load);
        p.beam = Some(beam);
        Ok(())
    }

    /// Add into `f` the generalized force of a uniform thermal curvature `kappa` (1/m, positive
    /// bends the beam towards the left of its axis, i.e. +y of the body frame for a beam along +x)
    /// of flexible body `k` at positions `q` ([`crate::flex::BeamModel::thermal_curvature_load`]
    /// projected on the body's modes; a self-equilibrated load, so only the modal entries of the
    /// body's slice change). Linear in kappa: the per-unit value times kappa.
    ///
    /// # Errors
    /// [`MbdError::Model`] when the body is not flexible or has no beam model.
    pub fn thermal_curvature_force(
        &self,
        k: usize,
        kappa: f64,
        q: &[f64],
        f: &mut [f64],
    ) -> Result<(), MbdError> {
        let p = self
            .flex_part(k)
            .ok_or_else(|| model_err(self.bodies[k].name.clone(), "not a flexible body"))?;
        let load = p.unit_curvature.as_ref().ok_or_else(|| {
            model_err(self.bodies[k].name.clone(), "no beam model (superelement)")
        })?;
        let i = self.body_dof(k);
        let n = 3 + p.reduced.mode_count();
        load.add_generalized_force(q[i + 2], &q[i + 3..i + n], kappa, &mut f[i..i + n]);
        Ok(())
    }

    /// Add into `f` the generalized force of a force `force` (N, body frame, turning with the body)
    /// acting at the material point `point` (m, model-file body frame: centroidal for a rigid body,
    /// the beam frame of a flexible-body entry, built flexible or rigid) of body `k`. On a flexible
    /// beam the point moves with the deformation interpolated on the nearest element, and the
    /// force enters the modal equations through the interpolated mode shapes; `scratch` holds the k
    /// shape vectors (reuse it to stay allocation-free).
    ///
    /// # Errors
    /// [`MbdError::Model`] for a flexible superelement body (no element interpolation).
    pub fn add_body_point_load(
        &self,
        k: usize,
        point: Vec2,
        force: Vec2,
        q: &[f64],
        f: &mut [f64],
        scratch: &mut Vec<Vec2>,
    ) -> Result<(), MbdError> {
        let i = self.body_dof(k);
        let a = rot(q[i + 2]);
        let fw = a * force;
        let Some(p) = self.flex_part(k) else {
            let s = a * (point - self.frame_offset[k]);
            f[i] += fw.x;
            f[i + 1] += fw.y;
            f[i + 2] += cross(s, fw);
            return Ok(());
        };
        let beam = p.beam.as_ref().ok_or_else(|| {
            model_err(self.bodies[k].name.clone(), "no beam model (superelement)")
        })?;
        beam_point_shape(beam, &p.reduced.nodes, point, scratch)
            .ok_or_else(|| model_err(self.bodies[k].name.clone(), "beam has no elements"))?;
        let qm = &q[i + 3..i + 3 + p.reduced.mode_count()];
        let mut u = point;
        for (phi, x) in scratch.iter().zip(qm) {
            u += *phi * *x;
        }
        f[i] += fw.x;
        f[i + 1] += fw.y;
        f[i + 2] += cross(a * u, fw);
        for (j, phi) in scratch.iter().enumerate() {
            f[i + 3 + j] += phi.dot(&force);
        }
        Ok(())
    }

    /// Readable name of event function `i`: `contact_K.gap`, `latch_face.face_start`,
    /// `latch_face.face_end`, `open_stop` (a rigid stop: impact or lift-off), or the switch name.
    #[must_use]
    pub fn event_name(&self, i: usize) -> String {
        match self.event_sources()[i] {
            EventSource::ContactGap(c) => format!("{}.gap", self.contacts[c].name),
            EventSource::FaceStart(c) => format!("{}.face_start", self.contacts[c].name),
            EventSource::FaceEnd(c) => format!("{}.face_end", self.contacts[c].name),
            EventSource::Stop(s) => self.constraints[self.stops[s].constraint].name.clone(),
            EventSource::Switch(w) => self.switches[w].name.clone(),
        }
    }
}
