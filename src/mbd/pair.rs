//! Scalar functions of a marker pair (i on one body, j on another) with their gradient and Hessian with
//! respect to the six local coordinates (x_i, y_i, theta_i, x_j, y_j, theta_j). Every constraint row of
//! Eq. (6) (Psi and its Jacobian Psi_xi of Eq. (9)), every gap of Eq. (8) and every spring length is one
//! of three kinds:
//! - a function g(d) of the separation d = r_j - r_i (distance, projection on a fixed axis);
//! - a projection a(theta_i) . d on an axis that turns with body i (prismatic joints, lines on bodies);
//! - the relative angle (theta_j + alpha_j) - (theta_i + alpha_i).
//!
//! With r_k = x_k + A(theta_k) s_k, dd/dtheta_i = -S w_i, dd/dtheta_j = S w_j and
//! d2d/dtheta_i2 = w_i, d2d/dtheta_j2 = -w_j (S the quarter turn, w the world offset).

use super::body::{Marker, MarkerState};
use crate::math::{Vec2, perp, sin_cos};

/// Value, local gradient and local Hessian of a scalar function of a marker pair.
#[derive(Clone, Copy, Debug, Default)]
pub struct Local {
    /// Function value (unit of the function: m or rad).
    pub value: f64,
    /// Gradient with respect to (x_i, y_i, theta_i, x_j, y_j, theta_j).
    pub grad: [f64; 6],
    /// Hessian with respect to the same coordinates (symmetric).
    pub hess: [[f64; 6]; 6],
}

/// Jacobian of d = r_j - r_i with respect to the local coordinates: column k is dd/dq_k.
fn jd(si: &MarkerState, sj: &MarkerState) -> [Vec2; 6] {
    [
        Vec2::new(-1.0, 0.0),
        Vec2::new(0.0, -1.0),
        -perp(si.w),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
        perp(sj.w),
    ]
}

#[allow(clippy::needless_range_loop)] // a, b index three parallel local arrays
/// g(d) with gradient `gd` = dg/dd and Hessian `hd` = d2g/dd2 (2x2, row-major).
#[must_use]
pub fn of_separation(
    si: &MarkerState,
    sj: &MarkerState,
    value: f64,
    gd: Vec2,
    hd: [f64; 4],
) -> Local {
    let j = jd(si, sj);
    let mut out = Local {
        value,
        grad: separation_gradient(&j, gd),
        ..Local::default()
    };
    // a function linear in d (joint rows, projections) has hd = 0: its Hessian is only the two
    // rotation terms below, and the 36 products of J^T hd J would all be zero
    let linear = hd == [0.0; 4];
    for a in 0..6 {
        if linear {
            continue;
        }
        let hj = Vec2::new(
            hd[0] * j[a].x + hd[1] * j[a].y,
            hd[2] * j[a].x + hd[3] * j[a].y,
        );
        for b in 0..6 {
            out.hess[b][a] = j[b].dot(&hj);
        }
    }
    out.hess[2][2] += gd.dot(&si.w);
    out.hess[5][5] -= gd.dot(&sj.w);
    out
}

/// The gradient of a function g(d) of the separation with dg/dd = `gd`, for `j` = [`jd`].
#[inline]
fn separation_gradient(j: &[Vec2; 6], gd: Vec2) -> [f64; 6] {
    j.map(|jk| gd.dot(&jk))
}

/// The value and gradient alone of [`of_separation`] (the same operations, so the same bits).
#[must_use]
#[inline]
pub fn separation_value_gradient(
    si: &MarkerState,
    sj: &MarkerState,
    value: f64,
    gd: Vec2,
) -> (f64, [f64; 6]) {
    (value, separation_gradient(&jd(si, sj), gd))
}

#[allow(clippy::needless_range_loop)] // k indexes the gradient, the Hessian and the Jacobian
/// Projection g = a . d - offset on the unit axis a = (cos(phi_i + beta), sin(phi_i + beta)) of
/// marker i (beta = 0: its x axis, beta = pi/2: its normal), turning with body i.
#[must_use]
pub fn body_axis_projection(si: &MarkerState, sj: &MarkerState, beta: f64, offset: f64) -> Local {
    projection_on_axis(si, sj, body_axis(si, beta), offset)
}

/// The unit axis (cos(phi_i + beta), sin(phi_i + beta)) of marker i.
#[must_use]
pub fn body_axis(si: &MarkerState, beta: f64) -> Vec2 {
    let (s, c) = sin_cos(si.phi + beta);
    Vec2::new(c, s)
}

/// The value alone of [`projection_on_axis`], a . d - offset (the same operations, so the same bits).
#[must_use]
pub fn projection_value(si: &MarkerState, sj: &MarkerState, a: Vec2, offset: f64) -> f64 {
    a.dot(&(sj.r - si.r)) - offset
}

/// The value alone of [`relative_angle`] (the same operations, so the same bits), rad.
#[must_use]
pub fn relative_angle_value(si: &MarkerState, sj: &MarkerState, offset: f64) -> f64 {
    sj.phi - si.phi - offset
}

#[allow(clippy::needless_range_loop)] // k indexes the gradient, the Hessian and the Jacobian
/// [`body_axis_projection`] for the unit axis `a` = (cos(phi_i + beta), sin(phi_i + beta)) already
/// evaluated.
#[must_use]
#[inline]
pub fn projection_on_axis(si: &MarkerState, sj: &MarkerState, a: Vec2, offset: f64) -> Local {
    let ap = perp(a);
    let d = sj.r - si.r;
    let j = jd(si, sj);
    let mut out = of_separation(si, sj, projection_value(si, sj, a, offset), a, [0.0; 4]);
    out.grad[2] += ap.dot(&d);
    for k in 0..6 {
        let c = ap.dot(&j[k]);
        out.hess[2][k] += c;
        out.hess[k][2] += c;
    }
    out.hess[2][2] += -a.dot(&d);
    out
}

/// The value and gradient alone of [`projection_on_axis`] (the same operations, so the same bits).
#[must_use]
#[inline]
pub fn projection_value_gradient(
    si: &MarkerState,
    sj: &MarkerState,
    a: Vec2,
    offset: f64,
) -> (f64, [f64; 6]) {
    let (value, mut grad) =
        separation_value_gradient(si, sj, projection_value(si, sj, a, offset), a);
    grad[2] += perp(a).dot(&(sj.r - si.r));
    (value, grad)
}

/// The gradient of [`relative_angle`] (a constant).
pub const RELATIVE_ANGLE_GRADIENT: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 1.0];

/// Relative angle (theta_j + alpha_j) - (theta_i + alpha_i) - offset, rad.
#[must_use]
pub fn relative_angle(si: &MarkerState, sj: &MarkerState, offset: f64) -> Local {
    let mut out = Local {
        value: relative_angle_value(si, sj, offset),
        ..Local::default()
    };
    out.grad = RELATIVE_ANGLE_GRADIENT;
    out
}

/// Distance |d| - offset with its unit direction n = d/|d| (falls back to e_x at coincidence).
#[must_use]
pub fn distance(si: &MarkerState, sj: &MarkerState, offset: f64) -> (Local, Vec2) {
    let d = sj.r - si.r;
    let l = distance_length(d);
    let (n, hd) = if l > 1e-300 {
        let n = d / l;
        (
            n,
            [
                (1.0 - n.x * n.x) / l,
                -n.x * n.y / l,
                -n.x * n.y / l,
                (1.0 - n.y * n.y) / l,
            ],
        )
    } else {
        (Vec2::new(1.0, 0.0), [0.0; 4])
    };
    (of_separation(si, sj, l - offset, n, hd), n)
}

/// |d| of [`distance`] (one expression for both).
fn distance_length(d: Vec2) -> f64 {
    d.norm()
}

/// The value |d| - offset and the direction alone of [`distance`] (the same operations, so the same
/// bits).
#[must_use]
pub fn distance_value(si: &MarkerState, sj: &MarkerState, offset: f64) -> (f64, Vec2) {
    let d = sj.r - si.r;
    let l = distance_length(d);
    let n = if l > 1e-300 {
        d / l
    } else {
        Vec2::new(1.0, 0.0)
    };
    (l - offset, n)
}

impl Local {
    /// Time derivative grad . v_local for local velocities (m/s, rad/s).
    #[must_use]
    pub fn rate(&self, vl: &[f64; 6]) -> f64 {
        self.grad.iter().zip(vl).map(|(g, v)| g * v).sum()
    }

    /// Quadratic velocity term v^T H v.
    #[must_use]
    pub fn quad(&self, vl: &[f64; 6]) -> f64 {
        let mut s = 0.0;
        for a in 0..6 {
            for b in 0..6 {
                s += vl[a] * self.hess[a][b] * vl[b];
            }
        }
        s
    }
}

/// The map between the six local coordinates of a marker pair and the global coordinates.
///
/// A rigid body's local (x, y, theta) are its own coordinates. A marker on a flexible body is seen as
/// a rigid point frozen at its current offset and axis; its local velocity is
/// (r_dot - S w phi_dot, phi_dot) and the body's columns are (x, y, theta) plus one column per mode
/// ([`Marker::modal_column`]), so gradients and rates are exact. In Hessians the second derivatives
/// of the node kinematics with respect to the modal coordinates are neglected (Newton matrix only);
/// the acceleration right-hand side gets the exact correction [`PairMap::bias_rate`].
#[derive(Clone, Copy, Debug)]
pub struct PairMap<'a> {
    m: [&'a Marker; 2],
    s: [MarkerState; 2],
    /// The columns of each side: its three frame columns (the unit vectors) and its first
    /// [`CACHED_MODES`] modal columns, computed once: every scatter (and each row and column of the
    /// matrix scatters) goes over them again.
    cols: [[[f64; 3]; 3 + CACHED_MODES]; 2],
}

/// Modal columns per marker kept in a [`PairMap`] (the default mechanism's bodies have 4 to 7
/// modes); further ones are computed where used.
const CACHED_MODES: usize = 8;

impl<'a> PairMap<'a> {
    /// The map for markers `mi`, `mj` evaluated at `si`, `sj`.
    #[must_use]
    pub fn new(mi: &'a Marker, si: MarkerState, mj: &'a Marker, sj: MarkerState) -> Self {
        // filled in place (a map is some 800 bytes: built in a local and moved, it was copied)
        let mut map = Self {
            m: [mi, mj],
            s: [si, sj],
            cols: [[[0.0; 3]; 3 + CACHED_MODES]; 2],
        };
        for k in 0..2 {
            let (m, s) = (map.m[k], &map.s[k]);
            let (frame, modal) = map.cols[k].split_at_mut(3);
            frame.copy_from_slice(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
            for (j, col) in modal.iter_mut().enumerate().take(m.modes()) {
                *col = m.modal_column(s, j);
            }
        }
        map
    }

    /// Evaluates both markers at (q, v) and builds the map.
    #[must_use]
    pub fn at(mi: &'a Marker, mj: &'a Marker, q: &[f64], v: &[f64]) -> Self {
        Self::new(mi, mi.eval(q, v), mj, mj.eval(q, v))
    }

    /// The evaluated markers i and j.
    #[must_use]
    pub fn states(&self) -> (&MarkerState, &MarkerState) {
        (&self.s[0], &self.s[1])
    }

    /// Global columns of side `k` (0 = i, 1 = j): (global index, local components).
    fn columns(&self, k: usize) -> impl Iterator<Item = (usize, [f64; 3])> + '_ {
        let m = self.m[k];
        let n = if m.body.is_some() { 3 + m.modes() } else { 0 };
        let cols = &self.cols[k];
        (0..n).map(move |c| {
            let col = match cols.get(c) {
                Some(col) => *col,
                None => m.modal_column(&self.s[k], c - 3),
            };
            (m.first_dof + c, col)
        })
    }

    /// Local velocities (m/s, rad/s).
    #[must_use]
    pub fn velocity(&self) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (k, s) in self.s.iter().enumerate() {
            let x = s.rdot - perp(s.w) * s.omega;
            out[3 * k] = x.x;
            out[3 * k + 1] = x.y;
            out[3 * k + 2] = s.omega;
        }
        out
    }

    /// g_r . bias over both markers for a local gradient `g`: what the second time derivative of the
    /// function has beyond `grad . (T a) + v_l^T H v_l` (m/s^2 or rad/s^2; zero for rigid bodies).
    #[must_use]
    pub fn bias_rate(&self, g: &[f64; 6]) -> f64 {
        (0..2)
            .map(|k| g[3 * k] * self.s[k].bias.x + g[3 * k + 1] * self.s[k].bias.y)
            .sum()
    }

    /// Add the global image of the local 3-vector `g * s` of side `k` (0 = i, 1 = j) into `f`.
    pub fn scatter_side(&self, k: usize, g: [f64; 3], s: f64, f: &mut [f64]) {
        for (d, c) in self.columns(k) {
            f[d] += s * (c[0] * g[0] + c[1] * g[1] + c[2] * g[2]);
        }
    }

    /// Add the global image of local vector `g * s` into `f`.
    pub fn scatter(&self, g: &[f64; 6], s: f64, f: &mut [f64]) {
        for k in 0..2 {
            for (d, c) in self.columns(k) {
                f[d] += s * (c[0] * g[3 * k] + c[1] * g[3 * k + 1] + c[2] * g[3 * k + 2]);
            }
        }
    }

    /// Add s * a b^T (local outer product) into the global row-major n x n matrix.
    pub fn scatter_outer(&self, a: &[f64; 6], b: &[f64; 6], s: f64, n: usize, m: &mut [f64]) {
        let proj = |g: &[f64; 6], k: usize, c: &[f64; 3]| {
            c[0] * g[3 * k] + c[1] * g[3 * k + 1] + c[2] * g[3 * k + 2]
        };
        for ka in 0..2 {
            for (r, cr) in self.columns(ka) {
                let ar = proj(a, ka, &cr);
                if ar == 0.0 {
                    continue;
                }
                for kb in 0..2 {
                    for (c, cc) in self.columns(kb) {
                        m[r * n + c] += s * ar * proj(b, kb, &cc);
                    }
                }
            }
        }
    }

    /// Add s (T^T a) (C v)^T into the global row-major n x n matrix, with C the flexible-side
    /// correction of [`PairMap::scatter_hess`] for gradient `g` and `v` the global velocities: with
    /// `scatter_outer(a, H_l v_l)` this gives s (T^T a) (H v)^T, the derivative of a rate (a damper
    /// force) with respect to q. Nothing on rigid bodies.
    pub fn scatter_outer_correction(
        &self,
        a: &[f64; 6],
        g: &[f64; 6],
        s: f64,
        v: &[f64],
        n: usize,
        m: &mut [f64],
    ) {
        for k in 0..2 {
            let mk = self.m[k];
            let Some(f) = &mk.flex else { continue };
            let st = &self.s[k];
            let gr = Vec2::new(g[3 * k], g[3 * k + 1]);
            let cw = gr.dot(&st.w);
            let d = mk.first_dof;
            let nm = f.rotation.len();
            let rot = st.rot;
            let cross = |i: usize| {
                gr.dot(&perp(
                    rot * Vec2::new(f.translation[0][i], f.translation[1][i]),
                ))
            };
            let vq = &v[d + 3..d + 3 + nm];
            let slope_rate: f64 = f.rotation.iter().zip(vq).map(|(r, x)| r * x).sum();
            // (C v) on the theta and modal columns
            let cv_theta: f64 = (0..nm)
                .map(|i| (cw * f.rotation[i] + cross(i)) * vq[i])
                .sum();
            for kr in 0..2 {
                for (r, cr) in self.columns(kr) {
                    let ar = cr[0] * a[3 * kr] + cr[1] * a[3 * kr + 1] + cr[2] * a[3 * kr + 2];
                    if ar == 0.0 {
                        continue;
                    }
                    m[r * n + d + 2] += s * ar * cv_theta;
                    for i in 0..nm {
                        let cvi = (cw * f.rotation[i] + cross(i)) * v[d + 2]
                            + cw * f.rotation[i] * slope_rate;
                        m[r * n + d + 3 + i] += s * ar * cvi;
                    }
                }
            }
        }
    }

    /// Add s times the global Hessian of a pair function with local Hessian `h` and local gradient
    /// `g` into the global row-major n x n matrix: T^T H T plus, on a flexible side with
    /// c = g_r . w, c (t t^T - e_theta e_theta^T) with t = (0, 0, 1, Phi_r) (the frozen-rigid view
    /// turns the offset with the slope, the body does not) and g_r . S A Phi_t,j in the
    /// (theta, q_j) entries (d2 r / d theta d q_j). Exact for rigid and flexible markers.
    pub fn scatter_hess(&self, h: &[[f64; 6]; 6], g: &[f64; 6], s: f64, n: usize, m: &mut [f64]) {
        // column by column: H T e_c (six local rows) first, then its image T^T H T e_c; a column
        // that H annihilates (the translations of most pair functions) costs nothing more
        for kb in 0..2 {
            for (c, cc) in self.columns(kb) {
                let mut hc = [0.0; 6];
                for (x, row) in hc.iter_mut().zip(h) {
                    *x = row[3 * kb] * cc[0] + row[3 * kb + 1] * cc[1] + row[3 * kb + 2] * cc[2];
                }
                if hc.iter().all(|x| *x == 0.0) {
                    continue;
                }
                for ka in 0..2 {
                    let hk = &hc[3 * ka..3 * ka + 3];
                    if hk.iter().all(|x| *x == 0.0) {
                        continue;
                    }
                    for (r, cr) in self.columns(ka) {
                        m[r * n + c] += s * (cr[0] * hk[0] + cr[1] * hk[1] + cr[2] * hk[2]);
                    }
                }
            }
        }
        for k in 0..2 {
            let mk = self.m[k];
            let Some(f) = &mk.flex else { continue };
            let st = &self.s[k];
            let gr = Vec2::new(g[3 * k], g[3 * k + 1]);
            let cw = s * gr.dot(&st.w);
            let d = mk.first_dof;
            let nm = f.rotation.len();
            let a = st.rot;
            let th = d + 2;
            for i in 0..nm {
                let ri = f.rotation[i];
                let cross = s * gr.dot(&perp(
                    a * Vec2::new(f.translation[0][i], f.translation[1][i]),
                ));
                m[th * n + d + 3 + i] += cw * ri + cross;
                m[(d + 3 + i) * n + th] += cw * ri + cross;
                for j in 0..nm {
                    m[(d + 3 + i) * n + d + 3 + j] += cw * ri * f.rotation[j];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    fn markers() -> (Marker, Marker) {
        let mi = Marker {
            body: Some(0),
            point: Vec2::new(0.3, -0.1),
            angle: 0.4,
            name: "a".into(),
            first_dof: 0,
            flex: None,
        };
        let mj = Marker {
            body: Some(1),
            point: Vec2::new(-0.2, 0.25),
            angle: -0.3,
            name: "b".into(),
            first_dof: 3,
            flex: None,
        };
        (mi, mj)
    }

    /// Analytic gradient and Hessian of every pair function against central differences.
    #[test]
    fn gradients_and_hessians_match_finite_differences() {
        let (mi, mj) = markers();
        let q0 = [0.1, 0.2, 0.7, 0.9, -0.4, -1.1];
        let v = [0.0; 6];
        type Func<'a> = &'a dyn Fn(&[f64]) -> Local;
        let funcs: [Func; 3] = [
            &|q| body_axis_projection(&mi.eval(q, &v), &mj.eval(q, &v), 0.5, 0.1),
            &|q| distance(&mi.eval(q, &v), &mj.eval(q, &v), 0.0).0,
            &|q| {
                let (si, sj) = (mi.eval(q, &v), mj.eval(q, &v));
                of_separation(&si, &sj, (sj.r - si.r).y, Vec2::new(0.0, 1.0), [0.0; 4])
            },
        ];
        let h = 1e-6;
        for f in funcs {
            let l0 = f(&q0);
            for k in 0..6 {
                let mut qp = q0;
                let mut qm = q0;
                qp[k] += h;
                qm[k] -= h;
                let (lp, lm) = (f(&qp), f(&qm));
                assert!(((lp.value - lm.value) / (2.0 * h) - l0.grad[k]).abs() < 1e-8);
                for m in 0..6 {
                    let fd = (lp.grad[m] - lm.grad[m]) / (2.0 * h);
                    assert!((fd - l0.hess[m][k]).abs() < 1e-7, "k={k} m={m}");
                }
            }
        }
    }
}
