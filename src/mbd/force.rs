//! Applied forces Q(t, xi, xi_dot) of Eq. (6) and their tangent matrices K = -dQ/dxi, C = -dQ/dxi_dot
//! (the dissipation function F of Eq. (6) enters through the dampers): translational and rotational
//! spring-dampers with free length and preload, constant or tabulated point forces and torques, and the
//! [`ForceCallback`] trait through which electromagnetic, electrodynamic and thermal loads enter.

use super::body::Marker;
use super::pair::{self, Local};
use super::profile::Profile;
use crate::math::{Vec2, cross, perp};

/// User-supplied generalized forces, e.g. the breaker's magnetic, electrodynamic and bimetal loads.
///
/// Coordinates are those of the system: body k owns q[3k..3k+3] = (x, y, theta) (see
/// [`super::System::body_dof`]); forces are N on x, y and N m on theta.
pub trait ForceCallback {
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

/// Add local vector `g * s` into the global vector.
pub fn scatter(dofs: &[Option<usize>; 6], g: &[f64; 6], s: f64, f: &mut [f64]) {
    for (d, x) in dofs.iter().zip(g) {
        if let Some(k) = d {
            f[*k] += s * x;
        }
    }
}

/// Add s * a b^T (local outer product) into the global row-major n x n matrix.
pub fn scatter_outer(
    dofs: &[Option<usize>; 6],
    a: &[f64; 6],
    b: &[f64; 6],
    s: f64,
    n: usize,
    m: &mut [f64],
) {
    for (r, ar) in dofs.iter().zip(a) {
        let Some(r) = r else { continue };
        for (c, bc) in dofs.iter().zip(b) {
            if let Some(c) = c {
                m[r * n + c] += s * ar * bc;
            }
        }
    }
}

/// Add s * H (local 6x6) into the global row-major n x n matrix.
pub fn scatter_hess(dofs: &[Option<usize>; 6], h: &[[f64; 6]; 6], s: f64, n: usize, m: &mut [f64]) {
    for (a, r) in dofs.iter().enumerate() {
        let Some(r) = r else { continue };
        for (b, c) in dofs.iter().enumerate() {
            if let Some(c) = c {
                m[r * n + c] += s * h[a][b];
            }
        }
    }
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
    pub fn add(
        &self,
        markers: &[Marker],
        t: f64,
        q: &[f64],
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
                let (si, sj) = (a.eval(q, v), b.eval(q, v));
                let l = if matches!(self, ForceElement::Spring { .. }) {
                    pair::distance(&si, &sj, *free_length).0
                } else {
                    pair::relative_angle(&si, &sj, *free_length)
                };
                let dofs = pair::pair_dofs(a, b);
                let vl = pair::gather(&dofs, v);
                let rate = l.rate(&vl);
                let tension = k * l.value + c * rate + preload;
                scatter(&dofs, &l.grad, -tension, f);
                if let Some((n, km, cm)) = jac {
                    let hvl = hv(&l, &vl);
                    let mut dt = [0.0; 6];
                    for i in 0..6 {
                        dt[i] = k * l.grad[i] + c * hvl[i];
                    }
                    scatter_outer(&dofs, &l.grad, &dt, 1.0, n, km);
                    scatter_hess(&dofs, &l.hess, tension, n, km);
                    scatter_outer(&dofs, &l.grad, &l.grad, *c, n, cm);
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
                let s = m.eval(q, v);
                let mag = profile.eval(t).0;
                let fw = if *body_frame {
                    crate::math::rot(q[k0 + 2]) * direction * mag
                } else {
                    direction * mag
                };
                f[k0] += fw.x;
                f[k0 + 1] += fw.y;
                f[k0 + 2] += cross(s.w, fw);
                if let Some((n, km, _)) = jac {
                    if *body_frame {
                        let dp = perp(fw);
                        km[k0 * n + k0 + 2] -= dp.x;
                        km[(k0 + 1) * n + k0 + 2] -= dp.y;
                    } else {
                        km[(k0 + 2) * n + k0 + 2] += s.w.dot(&fw);
                    }
                }
            }
            ForceElement::Torque { body, profile } => {
                f[3 * body + 2] += profile.eval(t).0;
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
