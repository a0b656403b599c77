//! Unilateral elements, the inequality constraints Psi_i > 0 of Eq. (8): point-on-line and
//! point-on-circle gaps and latch faces (a point-on-line gap limited to a face segment) with a compliant
//! Hunt-Crossley normal force F_n = k delta^e (1 + chi d(delta)/dt), chi from the coefficient of
//! restitution c_r and the impact speed v- (Lankarani & Nikravesh 1990: chi = 3 (1 - c_r^2) / (4 v-);
//! Flores et al. 2011: chi = 8 (1 - c_r) / (5 c_r v-)), and regularized Coulomb friction
//! F_t = -mu F_n tanh(v_t / v_reg). Rigid stops with Newton's impact law are constraint rows
//! ([`super::joint::ConstraintKind::Stop`]) switched by events; their data live here too.

use super::body::{Marker, MarkerState};
use super::pair::{self, Local, PairMap};
use crate::math::{Vec2, cross, perp, sin_cos};
use serde::{Deserialize, Serialize};

/// Shape of the surface carried by marker i.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// The line through marker i along its x axis; the free side is that of its normal (y axis).
    Line,
    /// A circle of radius `radius` (m) centred on marker i; `inside` for a point moving in a hole.
    Circle {
        /// Radius, m.
        radius: f64,
        /// Whether the point is kept inside the circle (hole) instead of outside (pin).
        inside: bool,
    },
}

/// How the damping factor chi follows from the restitution coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DampingModel {
    /// chi = 3 (1 - c_r^2) / (4 v-) (Lankarani & Nikravesh 1990), good for c_r near 1.
    #[default]
    LankaraniNikravesh,
    /// chi = 8 (1 - c_r) / (5 c_r v-) (Flores, Machado, Silva & Martins 2011), any c_r in (0, 1].
    Flores,
}

/// A compliant unilateral contact between a surface on marker i and a point on marker j.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Name (outputs, events).
    pub name: String,
    /// Surface marker index i.
    pub mi: usize,
    /// Point marker index j.
    pub mj: usize,
    /// Surface shape.
    pub surface: Surface,
    /// Radius of the point (a pin or rounded tip), m; shifts the gap.
    pub point_radius: f64,
    /// Contact stiffness k, N/m^e (steel-steel Hertz line contact: 1e8 .. 1e10).
    pub stiffness: f64,
    /// Force exponent e (1 linear, 1.5 Hertz).
    pub exponent: f64,
    /// Coefficient of restitution c_r in (0, 1].
    pub restitution: f64,
    /// Damping law.
    pub damping: DampingModel,
    /// Coulomb friction coefficient mu (steel on steel: 0.1 .. 0.2).
    pub friction: f64,
    /// Regularization speed v_reg of the friction law, m/s (typ. 1e-3).
    pub friction_speed: f64,
    /// Latch face: the contact acts only while the tangential coordinate s of [`ContactState::s`]
    /// (on a line s = u_i . (r_j - r_i); on a circle the arc length from marker i's x axis) is in
    /// [s_min, s_max], m; `None` for an unbounded surface.
    pub face: Option<(f64, f64)>,
    /// Edge length of a latch face, m (0 = sharp edge): within `edge` of either face end the
    /// contact forces are scaled by a smooth C1 ramp that reaches zero at the end, so that a point
    /// sliding off the face sees its force vanish continuously (a sharp edge makes the force jump
    /// from F_n to 0 and collapses the step size). Typ. 0.05 .. 0.2 mm (the radius of the edge).
    pub edge: f64,
    /// Whether the instant the gap opens is located as an event (its closing always is: it records
    /// the approach speed of the damping law). The opening changes no force (the force is zero
    /// there whatever its state), so it is needed only where someone wants the instant itself.
    pub opening_event: bool,
}

/// A contact evaluated at a configuration.
#[derive(Clone, Copy, Debug)]
pub struct ContactState {
    /// Gap g (m, negative when penetrating) with local gradient and Hessian.
    pub gap: Local,
    /// Tangential coordinate s along the surface, m (latch faces): on a line the distance along
    /// its axis from marker i, on a circle the arc length counter-clockwise from marker i's x axis.
    pub s: f64,
    /// Unit normal pushing the point away from the surface (world).
    pub n: Vec2,
    /// Unit tangent (world).
    pub t: Vec2,
}

/// Data of a rigid stop (a constraint row switched by impacts).
#[derive(Clone, Debug, PartialEq)]
pub struct StopData {
    /// Index of its [`super::joint::Constraint`].
    pub constraint: usize,
    /// Coefficient of restitution of Newton's impact law, in [0, 1].
    pub restitution: f64,
    /// Rebound speeds below this stay in resting contact, m/s (typ. 1e-3).
    pub rest_speed: f64,
}

impl Contact {
    /// Gap, tangential coordinate and directions at positions q (velocities only for marker rates).
    #[must_use]
    pub fn state(&self, markers: &[Marker], q: &[f64], v: &[f64]) -> ContactState {
        let si = markers[self.mi].eval(q, v);
        let sj = markers[self.mj].eval(q, v);
        self.state_of(&si, &sj)
    }

    /// [`Contact::state`] with markers i and j already evaluated (`si`, `sj`).
    #[must_use]
    pub fn state_of(&self, si: &MarkerState, sj: &MarkerState) -> ContactState {
        let (si, sj) = (*si, *sj);
        let d = sj.r - si.r;
        match self.surface {
            Surface::Line => {
                let (sn, cs) = sin_cos(si.phi);
                let u = Vec2::new(cs, sn);
                // the normal n = A(pi/2) u
                let gap = pair::projection_on_axis(&si, &sj, perp(u), self.point_radius);
                ContactState {
                    gap,
                    s: u.dot(&d),
                    n: perp(u),
                    t: u,
                }
            }
            Surface::Circle { radius, inside } => {
                let (mut l, n) = pair::distance(&si, &sj, 0.0);
                // arc length from the marker's x axis, counter-clockwise, the angle in (-pi, pi]
                let (sn, cs) = sin_cos(si.phi);
                let u = Vec2::new(cs, sn);
                let s = radius * cross(u, n).atan2(u.dot(&n));
                if inside {
                    l.value = radius - self.point_radius - l.value;
                    l.grad.iter_mut().for_each(|g| *g = -*g);
                    l.hess.iter_mut().flatten().for_each(|h| *h = -*h);
                    ContactState {
                        gap: l,
                        s,
                        n: -n,
                        t: perp(-n),
                    }
                } else {
                    l.value -= radius + self.point_radius;
                    ContactState {
                        gap: l,
                        s,
                        n,
                        t: perp(n),
                    }
                }
            }
        }
    }

    /// The gap (m) and the tangential coordinate s (m) alone of [`Contact::state_of`]: the same
    /// operations, so the same bits, without the gradient and Hessian (the event functions need
    /// only the values, and so does the forces' test for an open contact).
    #[must_use]
    pub fn gap_and_s(&self, si: &MarkerState, sj: &MarkerState) -> (f64, f64) {
        let d = sj.r - si.r;
        let (sn, cs) = sin_cos(si.phi);
        let u = Vec2::new(cs, sn);
        match self.surface {
            Surface::Line => (
                pair::projection_value(si, sj, perp(u), self.point_radius),
                u.dot(&d),
            ),
            Surface::Circle { radius, inside } => {
                let (l, n) = pair::distance_value(si, sj, 0.0);
                let s = radius * cross(u, n).atan2(u.dot(&n));
                if inside {
                    (radius - self.point_radius - l, s)
                } else {
                    (l - (radius + self.point_radius), s)
                }
            }
        }
    }

    /// Whether a point in state `cs` at a face end lies behind the face: it penetrates deeper than
    /// the edge radius (`edge`), so that coming onto the face from that end it has met the end of the
    /// part (not modelled by this contact), not the rounded edge. Always false for a contact without
    /// a face: its surface has no ends to pass.
    #[must_use]
    pub fn behind_face(&self, cs: &ContactState) -> bool {
        self.face.is_some() && cs.gap.value < -self.edge
    }

    /// Whether the face (if any) covers tangential coordinate s.
    #[must_use]
    pub fn on_face(&self, s: f64) -> bool {
        self.face.is_none_or(|(a, b)| s >= a && s <= b)
    }

    /// Force scale of the face edge at tangential coordinate s (m): 1 on the face, 0 off it, and a
    /// C1 smoothstep 3 x^2 - 2 x^3 of the distance x = d / `edge` to the nearer face end within
    /// `edge` of it (dimensionless).
    #[must_use]
    pub fn face_factor(&self, s: f64) -> f64 {
        let Some((a, b)) = self.face else {
            return 1.0;
        };
        if s < a || s > b {
            return 0.0;
        }
        if self.edge <= 0.0 {
            return 1.0;
        }
        let x = ((s - a).min(b - s) / self.edge).min(1.0);
        x * x * (3.0 - 2.0 * x)
    }

    /// Normal force F_n of the contact at (q, v), N (0 when apart or off the face), with the
    /// approach speed `impact_speed` (m/s) of [`super::Topology::impact_speed`].
    #[must_use]
    pub fn force_at(&self, markers: &[Marker], q: &[f64], v: &[f64], impact_speed: f64) -> f64 {
        let pm = PairMap::at(&markers[self.mi], &markers[self.mj], q, v);
        let (si, sj) = pm.states();
        let cs = self.state_of(si, sj);
        let w = self.face_factor(cs.s);
        if cs.gap.value >= 0.0 || w == 0.0 {
            return 0.0;
        }
        let delta_dot = -cs.gap.rate(&pm.velocity());
        w * self.normal_force(-cs.gap.value, delta_dot, impact_speed).0
    }

    /// Normal force F_n (N, >= 0) and dF_n/d(delta), dF_n/d(delta_dot) for penetration delta (m) and
    /// its rate (m/s); `impact_speed` v- is the approach speed recorded when the contact began (m/s).
    #[must_use]
    pub fn normal_force(&self, delta: f64, delta_dot: f64, impact_speed: f64) -> (f64, f64, f64) {
        if delta <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let vm = impact_speed.max(1e-6);
        let cr = self.restitution.clamp(1e-6, 1.0);
        let chi = match self.damping {
            DampingModel::LankaraniNikravesh => 3.0 * (1.0 - cr * cr) / (4.0 * vm),
            DampingModel::Flores => 8.0 * (1.0 - cr) / (5.0 * cr * vm),
        };
        let el = self.stiffness * delta.powf(self.exponent);
        let fnrm = el * (1.0 + chi * delta_dot);
        if fnrm <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let d_el = self.stiffness * self.exponent * delta.powf(self.exponent - 1.0);
        (fnrm, d_el * (1.0 + chi * delta_dot), el * chi)
    }

    /// Add the contact forces into `f`, and K = -dQ/dq, C = -dQ/dv (normal part, friction damping and
    /// the friction's dependence on the normal force; the derivatives of the face ramp and of the
    /// friction direction are left out: an approximation used only in the Newton matrix) when `jac`
    /// is given.
    pub fn add(
        &self,
        markers: &[Marker],
        q: &[f64],
        v: &[f64],
        impact_speed: f64,
        f: &mut [f64],
        jac: Option<(usize, &mut [f64], &mut [f64])>,
    ) {
        let (si, sj) = (markers[self.mi].eval(q, v), markers[self.mj].eval(q, v));
        self.add_states(markers, si, sj, impact_speed, f, jac);
    }

    /// [`Contact::add`] with markers i and j already evaluated at (q, v) (`si`, `sj`).
    pub fn add_states(
        &self,
        markers: &[Marker],
        si: MarkerState,
        sj: MarkerState,
        impact_speed: f64,
        f: &mut [f64],
        jac: Option<(usize, &mut [f64], &mut [f64])>,
    ) {
        let (a, b) = (&markers[self.mi], &markers[self.mj]);
        // the values alone first (the same bits as the state's): most contacts are open
        let (gap, s) = self.gap_and_s(&si, &sj);
        let w = self.face_factor(s);
        if gap >= 0.0 || w == 0.0 {
            return;
        }
        let cs = self.state_of(&si, &sj);
        let pm = PairMap::new(a, si, b, sj);
        let vl = pm.velocity();
        let delta = -cs.gap.value;
        let delta_dot = -cs.gap.rate(&vl);
        // the edge ramp scales the force; its s-derivative is left out of the tangents (residual exact)
        let (fnrm, dfd, dfdd) = self.normal_force(delta, delta_dot, impact_speed);
        let (fnrm, dfd, dfdd) = (w * fnrm, w * dfd, w * dfdd);
        if fnrm == 0.0 {
            return;
        }
        pm.scatter(&cs.gap.grad, fnrm, f);
        // friction at the contact point p = r_j: on body j +F_t t, on body i -F_t t at p
        let p = sj.r;
        let arm_i = p - (si.r - si.w);
        let vp_i = si.rdot - perp(si.w) * si.omega + perp(arm_i) * si.omega;
        let vt = cs.t.dot(&(sj.rdot - vp_i));
        let mut gt = [0.0; 6];
        if self.friction > 0.0 {
            gt = [
                -cs.t.x,
                -cs.t.y,
                -cross(arm_i, cs.t),
                cs.t.x,
                cs.t.y,
                cross(sj.w, cs.t),
            ];
            let th = (vt / self.friction_speed).tanh();
            pm.scatter(&gt, -self.friction * fnrm * th, f);
        }
        if let Some((n, km, cm)) = jac {
            pm.scatter_outer(&cs.gap.grad, &cs.gap.grad, dfd, n, km);
            pm.scatter_hess(&cs.gap.hess, &cs.gap.grad, -fnrm, n, km);
            pm.scatter_outer(&cs.gap.grad, &cs.gap.grad, dfdd, n, cm);
            if self.friction > 0.0 {
                let th = (vt / self.friction_speed).tanh();
                let s = self.friction * fnrm * (1.0 - th * th) / self.friction_speed;
                pm.scatter_outer(&gt, &gt, s, n, cm);
                // the friction force follows the normal force: F_t = -mu F_n th along gt, with
                // dF_n/dq = -dfd grad(gap) and dF_n/dv = -dfdd grad(gap); on a stiff face this is
                // mu th times the contact stiffness, far more than the friction's other derivatives
                let mu_th = self.friction * th;
                pm.scatter_outer(&gt, &cs.gap.grad, -mu_th * dfd, n, km);
                pm.scatter_outer(&gt, &cs.gap.grad, -mu_th * dfdd, n, cm);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hunt_crossley_force_is_elastic_at_zero_rate_and_never_pulls() {
        let c = Contact {
            name: "c".into(),
            mi: 0,
            mj: 1,
            surface: Surface::Line,
            point_radius: 0.0,
            stiffness: 1e6,
            exponent: 1.5,
            restitution: 0.8,
            damping: DampingModel::LankaraniNikravesh,
            friction: 0.0,
            friction_speed: 1e-3,
            face: None,
            edge: 0.0,
            opening_event: true,
        };
        let (f, dfd, dfdd) = c.normal_force(1e-4, 0.0, 1.0);
        assert!((f - 1e6 * 1e-6).abs() < 1e-12);
        assert!((dfd - 1.5 * 1e6 * 1e-2).abs() < 1e-9);
        assert!((dfdd - 1.0 * 0.75 * 0.36).abs() < 1e-12);
        // separating fast: the damping term would pull; the force is clamped to zero
        assert_eq!(c.normal_force(1e-4, -1e3, 1.0).0, 0.0);
    }
}
