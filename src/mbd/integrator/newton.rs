//! One generalized-alpha step in the Arnold-Bruls form for the index-3 DAE (Arnold & Bruls 2007,
//! Multibody Syst. Dyn. 18:185, Eqs. (8)-(12)):
//!
//! ```text
//! q1 = q0 + h v0 + h^2 ((1/2 - beta) a~0 + beta a~1),   v1 = v0 + h ((1 - gamma) a~0 + gamma a~1),
//! (1 - alpha_m) a~1 + alpha_m a~0 = (1 - alpha_f) a1 + alpha_f a0,
//! M a1 - Q(t1, q1, v1) + Psi_q^T lambda1 = 0,   Psi(q1, t1) = 0,
//! ```
//!
//! solved by Newton on the position correction with the scaled iteration matrix (their Eq. (18), the
//! constraint scaling that keeps its condition number O(1) as h -> 0)
//!
//! ```text
//! [ M + (gamma'/beta') C + (K + (Psi_q^T lambda)_q)/beta'   Psi_q^T ] [dq        ]     [ r / beta' ]
//! [ Psi_q                                                   0       ] [dlambda/beta'] = -[ Psi      ]
//! ```
//!
//! with beta' = (1 - alpha_m)/(beta h^2 (1 - alpha_f)), gamma' = gamma/(beta h), dv = gamma' dq,
//! da = beta' dq. The factorized matrix is reused across iterations and steps (modified Newton),
//! with a convergence-rate monitor: the contraction theta of successive corrections gives the
//! remaining Newton error eta |dq|, eta = theta / (1 - theta), so that a step converges after one or
//! two corrections when the matrix is good, and the matrix is rebuilt for the next step when theta
//! exceeds `THETA_REFRESH`. Each iteration evaluates the constraints first and the forces only
//! when it goes on; once the corrections have converged, the constraint values alone decide
//! (`ConstraintEval::values_only`).

use super::settings::{Coefficients, JacobianStrategy, Settings};
use super::state::{MatrixParts, State};
use super::work::Work;
use crate::mbd::problem::MbsProblem;

/// Contraction factor of the reused matrix above which it is rebuilt for the next step: with the
/// sparse factorization a rebuild costs about as much as one or two iterations, and each iteration
/// evaluates the forces and constraints again. Measured (instructions per 10 us communication step,
/// benches/mbd.rs cases, 0.001 .. 0.2): 0.01 is the best on Andrews, the flexible slider-crank and
/// the 47-coordinate mechanism (0.2: +26 %, +13 %, +8 %).
const THETA_REFRESH: f64 = 0.01;

/// The rate-based test accepts when the estimated remaining error eta |dq| is below this fraction of
/// `newton_tol`. The accelerations move by beta' dq (beta' ~ 1/h^2), so a Newton error that is small
/// in positions still perturbs them; 1 loses accuracy on Andrews at rtol 1e-9 (1.2e-5 instead of
/// 2.8e-7 relative at 30 ms, tests/mbd_andrews.rs), 0.1 keeps it (4.1e-7) and saves 15-20 % of the
/// iterations.
const RATE_TOL_FACTOR: f64 = 0.1;

/// Why a step attempt failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum StepFail {
    /// Newton did not converge; `stale` if the matrix was not rebuilt during the attempt.
    NoConvergence { stale: bool },
    /// The Newton matrix was singular at this column.
    Singular(usize),
}

/// Attempt the step from the snapshot `ws.base` with size h (s) into `st`.
pub(crate) fn try_step<P: MbsProblem>(
    p: &mut P,
    st: &mut State,
    ws: &mut Work,
    set: &Settings,
    angle_r: &[f64],
    co: &Coefficients,
    h: f64,
) -> Result<(), StepFail> {
    let (n, nc, nt) = (ws.n, ws.nc, ws.nt);
    let Coefficients {
        alpha_m: am,
        alpha_f: af,
        gamma: g,
        beta: b,
    } = *co;
    let bp = (1.0 - am) / (b * h * h * (1.0 - af));
    let gp = g / (b * h);
    let t1 = ws.base.t + h;
    // a~ - a ~ (alpha_m - alpha_f) h a': rescale it to the new step size so that a step-size change does
    // not excite the parasitic acceleration mode
    // (clamped: the factor also multiplies the parasitic part of a~ - a; none at all when alpha_m = alpha_f)
    let scale = if st.h_last > 0.0 && am != af {
        (h / st.h_last).clamp(0.5, 2.0)
    } else {
        1.0
    };
    // predictor: accelerations extrapolated linearly from the last step (constant after a restart)
    let r = if st.h_last > 0.0 { h / st.h_last } else { 0.0 };
    for i in 0..n {
        let a0 = ws.base.a[i];
        let at0 = a0 + (ws.base.a_aux[i] - a0) * scale;
        let a1 = a0 + r * (a0 - st.a_prev[i]);
        let at1 = ((1.0 - af) * a1 + af * a0 - am * at0) / (1.0 - am);
        st.a_aux[i] = at1;
        st.a[i] = a1;
        st.q[i] = ws.base.q[i] + h * ws.base.v[i] + h * h * ((0.5 - b) * at0 + b * at1);
        st.v[i] = ws.base.v[i] + h * ((1.0 - g) * at0 + g * at1);
    }
    // and the multipliers alike, where the row carried a force at both ends of the last step (a row
    // that was inactive at either keeps its value: zero, or the first one after it engaged)
    for ((l, &l0), &lp) in st
        .lambda
        .iter_mut()
        .zip(&ws.base.lambda)
        .zip(&st.lambda_prev)
    {
        *l = if l0 != 0.0 && lp != 0.0 {
            l0 + r * (l0 - lp)
        } else {
            l0
        };
    }
    st.t = t1;
    // a matrix built for another step size is built again. For a longer step (the step-size
    // controller's growth) it is assembled from the parts of its last build from evaluated
    // Jacobians, at this step size's coefficients (its first build in this attempt). A shorter step
    // follows a rejected one or lands on the end time: the Jacobians evaluated at the present
    // iterate pay there. Measured on the flexible 1.2 Ii trip (examples/trip_profile.rs, session
    // 36): rescaling for shorter steps too took 2786 to 2917 Newton iterations and 474 to 521
    // builds instead of 2343 and 367; for longer ones only 2335 and 367, 87 of them rescaled
    let mut rescale = false;
    if st.newton.valid && (h / st.newton.h).max(st.newton.h / h) > set.jacobian_h_ratio {
        st.newton.valid = false;
        rescale = set.jacobian_rescale
            && h > st.newton.h
            && set.jacobian == JacobianStrategy::Reuse
            && !st.newton.parts.is_empty();
    }
    let mut fresh = false;
    let mut prev = f64::INFINITY;
    let mut dq_norm = f64::INFINITY;
    // convergence-rate monitor (Hairer & Wanner, Solving ODEs II, IV.8): eta = theta / (1 - theta)
    // with theta the contraction of successive corrections estimates the remaining Newton error as
    // eta |dq|; for the first correction the previous step's eta serves, relaxed towards 1
    // (only near the step size it was measured at: the contraction of the modified Newton iteration
    // depends on the mismatch between the step and the one the matrix was built for)
    let mut eta = if (h / st.newton.eta_h - 1.0).abs() < 0.2 {
        st.newton.eta.max(f64::EPSILON).powf(0.8)
    } else {
        1.0
    };
    // corrections that stop decreasing at a few newton_tol are round-off (at tiny steps the velocity
    // weights `weight_v` / gamma' fall below the round-off of the positions)
    let mut stalled = false;
    for it in 0..=set.max_newton {
        let need = !st.newton.valid || set.jacobian == JacobianStrategy::RefreshEveryIteration;
        let converged = dq_norm <= set.newton_tol
            || dq_norm * eta <= RATE_TOL_FACTOR * set.newton_tol
            || stalled;
        // once the corrections have converged only the constraint residual decides: the values
        // alone first (about a third of the constraint evaluations are these tests), and the whole
        // evaluation only if the residual is not met yet (it gives the same values)
        if it > 0 && converged {
            ws.ce.values_only = true;
            ws.ce.active_only = true;
            p.constraints(t1, &st.q, &st.v, None, &st.topology, &mut ws.ce);
            ws.ce.values_only = false;
            ws.ce.active_only = false;
            let res = ws.ce.scaled_residual();
            if res <= set.phi_tol {
                ws.residual = res;
                st.newton.eta = eta;
                st.newton.eta_h = h;
                if it > 1 && eta / (1.0 + eta) > THETA_REFRESH {
                    st.newton.valid = false;
                }
                return Ok(());
            }
        }
        // the multipliers' Hessian only where the settings keep its term in the matrix
        let lam = if need && !rescale && set.constraint_hessian {
            Some(&st.lambda[..])
        } else {
            None
        };
        // constraints first (the forces only when iterating on)
        ws.ce.with_gamma = false;
        ws.ce.active_only = true;
        p.constraints(t1, &st.q, &st.v, lam, &st.topology, &mut ws.ce);
        ws.ce.with_gamma = true;
        ws.ce.active_only = false;
        let res = ws.ce.scaled_residual();
        if it == set.max_newton || !res.is_finite() {
            break;
        }
        p.forces(t1, &st.q, &st.v, &st.topology, &mut ws.f);
        p.mass_times(&st.q, &st.a, &mut ws.rhs[..n]);
        for (r, f) in ws.rhs[..n].iter_mut().zip(&ws.f) {
            *r -= f;
        }
        // Psi_q^T lambda over the columns each row touches (the others add zeros)
        for r in 0..nc {
            let l = st.lambda[r];
            if ws.ce.active[r] && l != 0.0 {
                let jr = &ws.ce.jac[r * n..(r + 1) * n];
                for cols in ws.ce.cols[r].clone() {
                    for (x, j) in ws.rhs[cols.clone()].iter_mut().zip(&jr[cols]) {
                        *x += j * l;
                    }
                }
            }
        }
        for x in &mut ws.rhs[..n] {
            *x *= -1.0 / bp;
        }
        for r in 0..nc {
            ws.rhs[n + r] = if ws.ce.active[r] { -ws.ce.phi[r] } else { 0.0 };
        }
        if need && rescale {
            // the parts of the last evaluated build at this step size's coefficients; not fresh:
            // the Jacobians are those of an earlier iterate, as a reused matrix's are
            rescale = false;
            assemble_from_parts(&st.newton.parts, ws, gp / bp, 1.0 / bp);
            st.stats.rescaled_builds += 1;
        } else if need {
            p.mass(&st.q, &mut ws.mass);
            p.force_jacobians(t1, &st.q, &st.v, &st.topology, &mut ws.k, &mut ws.c);
            let (cs, ks) = (gp / bp, 1.0 / bp);
            let ce = &ws.ce;
            // row by row over slices (no index arithmetic or bounds checks in the inner loops)
            for (i, row) in ws.mat.chunks_exact_mut(nt).take(n).enumerate() {
                let span = i * n..(i + 1) * n;
                let terms = ws.mass[span.clone()]
                    .iter()
                    .zip(&ws.c[span.clone()])
                    .zip(&ws.k[span.clone()]);
                if set.constraint_hessian {
                    for (x, (((m, c), k), hl)) in
                        row[..n].iter_mut().zip(terms.zip(&ce.hess_lambda[span]))
                    {
                        *x = m + cs * c + ks * (k + hl);
                    }
                } else {
                    // (hess_lambda is not read: a workspace taken over from an integrator that
                    // keeps the term may still hold one)
                    for (x, ((m, c), k)) in row[..n].iter_mut().zip(terms) {
                        *x = m + cs * c + ks * k;
                    }
                }
            }
            assemble_constraint_rows(ws);
            if set.jacobian_rescale {
                keep_parts(&mut st.newton.parts, ws, set.constraint_hessian);
            }
            fresh = true;
        }
        if need {
            let kept = st
                .newton
                .lu
                .refactor(&mut ws.mat)
                .map_err(StepFail::Singular)?;
            st.stats.refactorizations += u64::from(kept);
            st.newton.valid = true;
            st.newton.h = h;
            st.stats.jacobian_evaluations += 1;
        }
        st.newton.lu.solve(&mut ws.rhs, &mut ws.tmp);
        st.stats.newton_iterations += 1;
        let mut s = 0.0;
        let inv_bh2 = 1.0 / (b * h * h);
        for i in 0..n {
            let dq = ws.rhs[i];
            st.q[i] += dq;
            st.v[i] += gp * dq;
            st.a[i] += bp * dq;
            st.a_aux[i] += dq * inv_bh2;
            // the correction is measured on positions and on the velocities it implies (gamma' dq):
            // the latter is amplified by 1/h and decides convergence at small steps
            // floors: corrections at the round-off level of q count as converged
            // (of |q| but at least of a unit coordinate: a small angle or modal coordinate still
            // carries the round-off of the forces that move it)
            let floor = 8.0 * f64::EPSILON * st.q[i].abs().max(1.0) / set.newton_tol;
            let wq = weight(set, angle_r, i, st.q[i].abs()).max(floor);
            let wv = (weight_v(set, angle_r, i, st.v[i].abs()) / gp).max(floor);
            s += (dq / wq).powi(2) + (dq / wv).powi(2);
        }
        for r in 0..nc {
            st.lambda[r] += bp * ws.rhs[n + r];
        }
        dq_norm = (s / (2 * n.max(1)) as f64).sqrt();
        if !dq_norm.is_finite() {
            break;
        }
        if it > 0 {
            let theta = dq_norm / prev;
            eta = if theta < 1.0 {
                theta / (1.0 - theta)
            } else {
                f64::INFINITY
            };
            stalled = theta > 0.9 && dq_norm <= 10.0 * set.newton_tol;
        }
        if it > 0 && dq_norm > 10.0 * set.newton_tol {
            if fresh {
                if dq_norm > 2.0 * prev {
                    break;
                }
            } else if dq_norm > 0.9 * prev || too_slow(dq_norm, prev, set.max_newton - it, set) {
                // the reused matrix will not get there: rebuild it at this iterate
                st.newton.valid = false;
            }
        }
        prev = dq_norm;
    }
    Err(StepFail::NoConvergence { stale: !fresh })
}

/// The Psi_q^T columns and the Psi_q rows of the Newton matrix `ws.mat` from the constraint
/// evaluation `ws.ce` (an inactive row's: zero, with a unit diagonal that keeps its multiplier's
/// correction zero).
fn assemble_constraint_rows(ws: &mut Work) {
    let (n, nc, nt) = (ws.n, ws.nc, ws.nt);
    let ce = &ws.ce;
    // Psi_q^T, read row by row of Psi_q (a column of it, read across the rows, is a strided
    // gather)
    for (r, jr) in ce.jac.chunks_exact(n).take(nc).enumerate() {
        let rows = ws.mat.chunks_exact_mut(nt).take(n);
        if ce.active[r] {
            for (row, &j) in rows.zip(jr) {
                row[n + r] = j;
            }
        } else {
            for row in rows {
                row[n + r] = 0.0;
            }
        }
    }
    for (r, row) in ws.mat.chunks_exact_mut(nt).skip(n).enumerate() {
        let (j, d) = row.split_at_mut(n);
        if ce.active[r] {
            j.copy_from_slice(&ce.jac[r * n..(r + 1) * n]);
            d.fill(0.0);
        } else {
            j.fill(0.0);
            d.fill(0.0);
            d[r] = 1.0;
        }
    }
}

/// Keeps the evaluated mass, damping and stiffness of `ws` (the stiffness with the multipliers'
/// term if `hessian`) as the parts of the matrix just built: the buffers are exchanged, and the
/// workspace gets the parts of the build before (the next evaluation overwrites them whole,
/// `MbsProblem::mass` and `MbsProblem::force_jacobians`). Where a copy of the state (a saved FMU
/// state) shares the parts of the build before, they are left to it and the workspace gets new
/// buffers.
fn keep_parts(parts: &mut MatrixParts, ws: &mut Work, hessian: bool) {
    let nn = ws.n * ws.n;
    if hessian {
        for (k, hl) in ws.k.iter_mut().zip(&ws.ce.hess_lambda) {
            *k += hl;
        }
    }
    match parts.unshared() {
        Some(d) if d.mass.len() == nn => {
            std::mem::swap(&mut d.mass, &mut ws.mass);
            std::mem::swap(&mut d.damping, &mut ws.c);
            std::mem::swap(&mut d.stiffness, &mut ws.k);
        }
        _ => {
            *parts = MatrixParts::new(
                std::mem::replace(&mut ws.mass, vec![0.0; nn]),
                std::mem::replace(&mut ws.c, vec![0.0; nn]),
                std::mem::replace(&mut ws.k, vec![0.0; nn]),
            );
        }
    }
}

/// The Newton matrix `ws.mat` from kept parts at the coefficients `cs` = gamma'/beta' and `ks` =
/// 1/beta' of a step size, with the constraint rows of the present evaluation `ws.ce`.
fn assemble_from_parts(parts: &MatrixParts, ws: &mut Work, cs: f64, ks: f64) {
    let (n, nt) = (ws.n, ws.nt);
    for (i, row) in ws.mat.chunks_exact_mut(nt).take(n).enumerate() {
        let span = i * n..(i + 1) * n;
        let terms = parts.mass()[span.clone()]
            .iter()
            .zip(&parts.damping()[span.clone()])
            .zip(&parts.stiffness()[span]);
        for (x, ((m, c), k)) in row[..n].iter_mut().zip(terms) {
            *x = m + cs * c + ks * k;
        }
    }
    assemble_constraint_rows(ws);
}

/// Error weight of coordinate `i` at magnitude `qa` (m or rad): atol_q + rtol qa, or for a body's
/// angle (`angle_r[i]` > 0, the body's radius in m) with [`Settings::scaled_angles`] atol_q / r +
/// rtol, the tolerance of the displacement the rotation causes at radius r, whatever the angle's
/// value.
#[inline]
pub(crate) fn weight(set: &Settings, angle_r: &[f64], i: usize, qa: f64) -> f64 {
    match angle_r.get(i) {
        Some(&r) if set.scaled_angles && r > 0.0 => set.atol_q / r + set.rtol,
        _ => set.atol_q + set.rtol * qa,
    }
}

/// Newton weight of the velocity of coordinate `i` at magnitude `va` (m/s or rad/s): atol_v + rtol
/// va, or for a body's angle (`angle_r[i]` = r > 0) with [`Settings::scaled_angles`] atol_v / r +
/// rtol va, the tolerance of the velocity the rotation rate causes at the body's radius r (a point
/// at r moves at r va, and gets the tolerance atol_v + rtol r va).
#[inline]
pub(crate) fn weight_v(set: &Settings, angle_r: &[f64], i: usize, va: f64) -> f64 {
    match angle_r.get(i) {
        Some(&r) if set.scaled_angles && r > 0.0 => set.atol_v / r + set.rtol * va,
        _ => set.atol_v + set.rtol * va,
    }
}

/// Whether a linear contraction at the rate of the last correction (`dq` after `prev`, weighted norms)
/// leaves a remaining error above the rate test's tolerance after the `left` corrections that
/// remain (Hairer & Wanner, Solving ODEs II, IV.8, Eq. (8.17)). Running out the iterations of a
/// slowly contracting reused matrix and then retrying the step with a fresh one costs more than
/// rebuilding it at once.
fn too_slow(dq: f64, prev: f64, left: usize, set: &Settings) -> bool {
    let theta = dq / prev;
    if theta.is_nan() || theta >= 1.0 {
        return true;
    }
    let left = i32::try_from(left).unwrap_or(i32::MAX);
    dq * theta.powi(left) / (1.0 - theta) > RATE_TOL_FACTOR * set.newton_tol
}

/// Weighted RMS local error estimate of the positions of the step just taken from `ws.base`.
///
/// The generalized-alpha positions have the local error c h^3 q^(3) with
/// c = beta + (alpha_m - alpha_f)/2 - 1/6 (Taylor expansion with a~ = a + (alpha_m - alpha_f) h a').
/// q^(3) is taken from the second divided difference of the velocities over this and the previous
/// step (velocities are smooth; the index-3 accelerations carry a parasitic, damped oscillation that
/// makes an acceleration-based estimate noisy), or from (a1 - a0)/h on the first step after a restart.
/// Weights are those of [`weight`]; the step is accepted when the estimate is <= 1.
pub(crate) fn error_norm(
    st: &State,
    ws: &Work,
    set: &Settings,
    angle_r: &[f64],
    co: &Coefficients,
    h: f64,
) -> f64 {
    let n = ws.n;
    let bs = &ws.base;
    let c = (co.beta + 0.5 * (co.alpha_m - co.alpha_f) - 1.0 / 6.0).abs();
    let hl = st.h_last;
    let mut s = 0.0;
    for i in 0..n {
        let jerk = if hl > 0.0 {
            2.0 * ((st.v[i] - bs.v[i]) / h - (bs.v[i] - st.v_prev[i]) / hl) / (h + hl)
        } else {
            (st.a[i] - bs.a[i]) / h
        };
        let eq = c * h * h * h * jerk;
        let wq = weight(set, angle_r, i, bs.q[i].abs().max(st.q[i].abs()));
        s += (eq / wq).powi(2);
    }
    (s / n.max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_angle_rate_is_weighted_as_the_velocity_it_causes_at_the_body_radius() {
        let set = Settings {
            atol_v: 1e-5,
            rtol: 1e-6,
            ..Settings::default()
        };
        // coordinate 0 a length, 1 the angle of a body of radius 20 mm
        let (r, omega) = (0.02, 3.0);
        let radii = [0.0, r];
        // the rate omega moves the point at r at r omega: its weight times r is that speed's weight
        let w_rate = weight_v(&set, &radii, 1, omega);
        let w_point = weight_v(&set, &radii, 0, r * omega);
        assert!(
            (w_rate * r - w_point).abs() <= 1e-15 * w_point,
            "{w_rate} {w_point}"
        );
        // 50 times looser than atol_v itself on a rate near zero
        assert!((weight_v(&set, &radii, 1, 0.0) / set.atol_v - 1.0 / r).abs() < 1e-9);
        // without scaled angles a rate is weighted as a speed, like any coordinate
        let unscaled = Settings {
            scaled_angles: false,
            ..set.clone()
        };
        assert_eq!(
            weight_v(&unscaled, &radii, 1, omega),
            weight_v(&unscaled, &radii, 0, omega)
        );
        // and a coordinate beyond the radii is not an angle
        assert_eq!(
            weight_v(&set, &radii, 5, omega),
            set.atol_v + set.rtol * omega
        );
    }
}
