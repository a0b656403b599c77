//! Applied forces Q(t, xi, xi_dot) of Eq. (6) and their tangent matrices K = -dQ/dxi, C = -dQ/dxi_dot
//! (the dissipation function F of Eq. (6) enters through the dampers): translational and rotational
//! spring-dampers with free length and preload, constant or tabulated point forces and torques, and the
//! [`ForceCallback`] trait through which electromagnetic, electrodynamic and thermal loads enter.

use super::body::{Marker, MarkerState};
use super::pair::{self, Local, PairMap};
use super::profile::Profile;
use crate::math::{Vec2, cross, perp};

/// User-supplied generalized forces, e.g. the breaker's magnetic, electrodynamic and bimetal loads.
///
/// Coordinates are those of the system: body k owns q[d..d+3] = (x, y, theta) with
/// d = [`super::System::body_dof`]`(k)`, followed on a flexible body by its modal coordinates
/// q_1..q_k; forces are N on x, y, N m on theta and modal forces on q (a distributed load on a
/// flexible body: [`crate::flex::ProjectedLoad::add_generalized_force`] on the body's slice
/// `f[d..d + 3 + k]`).
///
/// Callbacks are `Send` and `Clone` (through [`CloneCallback`], implemented for every `Clone` type), so
/// that a [`super::System`] can be cloned with them, e.g. for an FMU state snapshot.
pub trait ForceCallback: Send + CloneCallback {
    /// Add the generalized forces Q(t, q, v) into `f` (N, N m).
    fn add_forces(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]);

    /// Optionally add the tangent matrices K = -dQ/dq (row-major n x n, N/m ..) into `k` and
    /// C = -dQ/dv into `c` for the Newton matrix. Return `false` (the default) when not provided:
    /// the load is then treated explicitly in the Newton matrix (the residual stays exact).
    fn add_jacobians(
        &mut self,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
        _k: &mut [f64],
        _c: &mut [f64],
    ) -> bool {
        false
    }
}

/// Cloning a boxed [`ForceCallback`]; implemented for every `Clone` callback.
pub trait CloneCallback {
    /// A boxed copy.
    fn clone_box(&self) -> Box<dyn ForceCallback>;
}

impl<T: ForceCallback + Clone + 'static> CloneCallback for T {
    fn clone_box(&self) -> Box<dyn ForceCallback> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn ForceCallback> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// A built-in force element.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceElement {
    /// Translational spring-damper between markers i and j; tension T = k (L - l0) + c dL/dt + preload.
    Spring {
        /// Marker i.
        mi: usize,
        /// Marker j.
        mj: usize,
        /// Stiffness k, N/m (breaker main spring: 14.4e3).
        k: f64,
        /// Damping c, N s/m (breaker springs: 0.11).
        c: f64,
        /// Free length l0, m.
        free_length: f64,
        /// Preload (tension at free length), N.
        preload: f64,
    },
    /// Rotational spring-damper on the relative angle phi of markers i, j: T = k (phi - phi0) + c dphi/dt + preload.
    RotationalSpring {
        /// Marker i.
        mi: usize,
        /// Marker j.
        mj: usize,
        /// Stiffness k, N m/rad.
        k: f64,
        /// Damping c, N m s/rad.
        c: f64,
        /// Free angle phi0, rad.
        free_angle: f64,
        /// Preload torque at the free angle, N m.
        preload: f64,
    },
    /// Point force f(t) along a unit direction at a marker.
    PointForce {
        /// Marker where it acts.
        marker: usize,
        /// Unit direction (world frame or, if `body_frame`, the body frame).
        direction: Vec2,
        /// Whether `direction` turns with the body.
        body_frame: bool,
        /// Magnitude, N (constant or tabulated in time).
        profile: Profile,
    },
    /// Torque f(t) on a body.
    Torque {
        /// Body index.
        body: usize,
        /// Torque, N m (constant or tabulated in time).
        profile: Profile,
    },
}

/// H v for a local Hessian.
fn hv(l: &Local, v: &[f64; 6]) -> [f64; 6] {
    let mut o = [0.0; 6];
    for (a, oa) in o.iter_mut().enumerate() {
        *oa = (0..6).map(|b| l.hess[a][b] * v[b]).sum();
    }
    o
}

impl ForceElement {
    /// Add Q into `f`; when `jac` is given, add K = -dQ/dq and C = -dQ/dv (row-major n x n).
    /// `body_dofs[k]` is the first coordinate of body k ([`super::System::body_dofs`]).
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &self,
        markers: &[Marker],
        body_dofs: &[usize],
        t: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        jac: Option<(usize, &mut [f64], &mut [f64])>,
    ) {
        let state = |i: usize| markers[i].eval(q, v);
        self.add_with(markers, body_dofs, t, &state, v, f, jac);
    }

    /// [`ForceElement::add`] with the states of the markers at (q, v) from `state` (marker index
    /// -> [`MarkerState`]).
    #[allow(clippy::too_many_arguments)]
    pub fn add_with(
        &self,
        markers: &[Marker],
        body_dofs: &[usize],
        t: f64,
        state: &dyn Fn(usize) -> MarkerState,
        v: &[f64],
        f: &mut [f64],
        jac: Option<(usize, &mut [f64], &mut [f64])>,
    ) {
        match self {
            ForceElement::Spring {
                mi,
                mj,
                k,
                c,
                free_length,
                preload,
            }
            | ForceElement::RotationalSpring {
                mi,
                mj,
                k,
                c,
                free_angle: free_length,
                preload,
            } => {
                let (a, b) = (&markers[*mi], &markers[*mj]);
                let (si, sj) = (state(*mi), state(*mj));
                let l = if matches!(self, ForceElement::Spring { .. }) {
                    pair::distance(&si, &sj, *free_length).0
                } else {
                    pair::relative_angle(&si, &sj, *free_length)
                };
                let pm = PairMap::new(a, si, b, sj);
                let vl = pm.velocity();
                let rate = l.rate(&vl);
                let tension = k * l.value + c * rate + preload;
                pm.scatter(&l.grad, -tension, f);
                if let Some((n, km, cm)) = jac {
                    let hvl = hv(&l, &vl);
                    let mut dt = [0.0; 6];
                    for i in 0..6 {
                        dt[i] = k * l.grad[i] + c * hvl[i];
                    }
                    pm.scatter_outer(&l.grad, &dt, 1.0, n, km);
                    pm.scatter_outer_correction(&l.grad, &l.grad, *c, v, n, km);
                    pm.scatter_hess(&l.hess, &l.grad, tension, n, km);
                    pm.scatter_outer(&l.grad, &l.grad, *c, n, cm);
                }
            }
            ForceElement::PointForce {
                marker,
                direction,
                body_frame,
                profile,
            } => {
                let m = &markers[*marker];
                let Some(k0) = m.dof() else { return };
                let s = state(*marker);
                let mag = profile.eval(t).0;
                let fw = if *body_frame {
                    s.rot * direction * mag
                } else {
                    direction * mag
                };
                PairMap::new(m, s, m, s).scatter_side(0, [fw.x, fw.y, cross(s.w, fw)], 1.0, f);
                if let Some((n, km, _)) = jac {
                    if *body_frame {
                        let dp = perp(fw);
                        km[k0 * n + k0 + 2] -= dp.x;
                        km[(k0 + 1) * n + k0 + 2] -= dp.y;
                    } else {
                        km[(k0 + 2) * n + k0 + 2] += s.w.dot(&fw);
                    }
                    // on a flexible marker: Q_theta = cross(A u(q), f), Q_qj = (A Phi_t,j) . f
                    if let Some(fl) = &m.flex {
                        let a = s.rot;
                        for j in 0..fl.rotation.len() {
                            let aphi = a * Vec2::new(fl.translation[0][j], fl.translation[1][j]);
                            let col = k0 + 3 + j;
                            km[(k0 + 2) * n + col] -= cross(aphi, fw);
                            if !*body_frame {
                                km[col * n + k0 + 2] -= perp(aphi).dot(&fw);
                            }
                        }
                    }
                }
            }
            ForceElement::Torque { body, profile } => {
                f[body_dofs[*body] + 2] += profile.eval(t).0;
            }
        }
    }

    /// Potential energy stored in a spring element, J (zero for loads and dampers).
    #[must_use]
    pub fn potential(&self, markers: &[Marker], q: &[f64]) -> f64 {
        let v0 = q; // velocities are not needed for positions
        match self {
            ForceElement::Spring {
                mi,
                mj,
                k,
                free_length,
                preload,
                ..
            }
            | ForceElement::RotationalSpring {
                mi,
                mj,
                k,
                free_angle: free_length,
                preload,
                ..
            } => {
                let (si, sj) = (markers[*mi].eval(q, v0), markers[*mj].eval(q, v0));
                let x = if matches!(self, ForceElement::Spring { .. }) {
                    (sj.r - si.r).norm() - free_length
                } else {
                    sj.phi - si.phi - free_length
                };
                0.5 * k * x * x + preload * x
            }
            _ => 0.0,
        }
    }
}
