//! Static equilibrium of a mechanism (DESIGN section 6: the closed breaker starts in static
//! equilibrium): Newton on the static equations of Eq. (6) with zero velocities,
//!
//! ```text
//! R(q, lambda) = Q(t, q, 0) - Psi_q(q)^T lambda = 0,     Psi(q, t) = 0   (active rows),
//! ```
//!
//! with the tangent [[K + H, Psi_q^T], [Psi_q, 0]] (K = -dQ/dq of [`MbsProblem::force_jacobians`], H =
//! d(Psi_q^T lambda)/dq the constraint Hessian). Each trial point is projected back onto the
//! constraints (Gauss-Newton, minimum-norm) and the step halved until the force residual |R|^2
//! decreases, because compliant contacts are stiff and one-sided (a full Newton step can jump a Hertz
//! contact from deep penetration to apart, where its stiffness vanishes).

use super::error::MbdError;
use super::lu::Lu;
use super::problem::{ConstraintEval, MbsProblem, Topology};

/// Result of [`static_equilibrium`].
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumReport {
    /// Newton iterations used.
    pub iterations: usize,
    /// Largest generalized-force residual max |Q - Psi_q^T lambda|, N or N m.
    pub residual: f64,
    /// Largest scaled constraint residual max |Psi_i| / scale_i (dimensionless).
    pub constraint_residual: f64,
    /// Lagrange multipliers of all constraint rows (0 on inactive rows), N or N m (the sign of
    /// Eq. (6): a resting stop row pushes with a negative multiplier).
    pub lambda: Vec<f64>,
}

struct Eval {
    r: Vec<f64>,
    ce: ConstraintEval,
}

fn evaluate<P: MbsProblem>(
    p: &mut P,
    t: f64,
    q: &[f64],
    lambda: &[f64],
    topo: &Topology,
    e: &mut Eval,
) {
    let n = p.n_q();
    let v = vec![0.0; n];
    p.forces(t, q, &v, topo, &mut e.r);
    p.constraints(t, q, &v, Some(lambda), topo, &mut e.ce);
    for (row, l) in lambda.iter().enumerate() {
        if !e.ce.active[row] || *l == 0.0 {
            continue;
        }
        for (ri, j) in e.r.iter_mut().zip(&e.ce.jac[row * n..(row + 1) * n]) {
            *ri -= j * l;
        }
    }
}

fn merit(e: &Eval) -> f64 {
    e.r.iter().map(|x| x * x).sum()
}

/// Gauss-Newton projection of q onto the active constraints, dq = -J^T (J J^T)^-1 Psi (a few
/// iterations; the rows are those of `rows`).
fn project<P: MbsProblem>(
    p: &P,
    t: f64,
    q: &mut [f64],
    topo: &Topology,
    rows: &[usize],
    ce: &mut ConstraintEval,
) {
    let n = q.len();
    let m = rows.len();
    if m == 0 {
        return;
    }
    let v = vec![0.0; n];
    let mut a = vec![0.0; m * m];
    let (mut b, mut tmp) = (vec![0.0; m], vec![0.0; m]);
    let mut lu = Lu::new(m);
    for _ in 0..4 {
        p.constraints(t, q, &v, None, topo, ce);
        if ce.scaled_residual() <= 1e-14 {
            return;
        }
        for (i, &ri) in rows.iter().enumerate() {
            b[i] = ce.phi[ri];
            for (j, &rj) in rows.iter().enumerate() {
                a[i * m + j] = (0..n)
                    .map(|c| ce.jac[ri * n + c] * ce.jac[rj * n + c])
                    .sum();
            }
        }
        if lu.factor(&a).is_err() {
            return;
        }
        lu.solve(&mut b, &mut tmp);
        for (c, qc) in q.iter_mut().enumerate() {
            let d: f64 = rows
                .iter()
                .zip(&b)
                .map(|(&r, y)| ce.jac[r * n + c] * y)
                .sum();
            *qc -= d;
        }
    }
}

fn residuals(e: &Eval) -> (f64, f64) {
    let r = e.r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    (r, e.ce.scaled_residual())
}

/// Solve for the static equilibrium of `p` at time `t` in topology `topo`, starting from and
/// overwriting `q` (m, rad); velocities are zero. Converged when the force residual is at most
/// `tol` (N, N m) and the scaled constraint residual at most 1e-12.
///
/// # Errors
/// [`MbdError::Singular`] when the tangent is singular (a coordinate without stiffness: a body held
/// only by an open contact), [`MbdError::Inconsistent`] when `max_iter` iterations do not converge
/// (the residual reached is reported).
pub fn static_equilibrium<P: MbsProblem>(
    p: &mut P,
    t: f64,
    q: &mut [f64],
    topo: &Topology,
    tol: f64,
    max_iter: usize,
) -> Result<EquilibriumReport, MbdError> {
    let (n, nc) = (p.n_q(), p.n_c());
    let mut lambda = vec![0.0; nc];
    let mut e = Eval {
        r: vec![0.0; n],
        ce: ConstraintEval::new(n, nc),
    };
    let mut trial = Eval {
        r: vec![0.0; n],
        ce: ConstraintEval::new(n, nc),
    };
    let (mut km, mut cm) = (vec![0.0; n * n], vec![0.0; n * n]);
    let v0 = vec![0.0; n];
    let (mut q_try, mut l_try) = (q.to_vec(), lambda.clone());
    evaluate(p, t, q, &lambda, topo, &mut e);
    let mut it = 0;
    loop {
        let (res, cres) = residuals(&e);
        if res <= tol && cres <= 1e-12 {
            return Ok(EquilibriumReport {
                iterations: it,
                residual: res,
                constraint_residual: cres,
                lambda,
            });
        }
        if it == max_iter {
            return Err(MbdError::Inconsistent {
                t,
                residual: res.max(cres),
                iterations: it,
            });
        }
        // tangent with the active rows
        p.force_jacobians(t, q, &v0, topo, &mut km, &mut cm);
        let rows: Vec<usize> = (0..nc).filter(|&r| e.ce.active[r]).collect();
        let m = n + rows.len();
        let mut a = vec![0.0; m * m];
        for r in 0..n {
            for c in 0..n {
                a[r * m + c] = km[r * n + c] + e.ce.hess_lambda[r * n + c];
            }
        }
        for (k, &row) in rows.iter().enumerate() {
            for c in 0..n {
                let j = e.ce.jac[row * n + c];
                a[(n + k) * m + c] = j;
                a[c * m + n + k] = j;
            }
        }
        // unknowns (dq, lambda_new): (K + H) dq + J^T lambda_new = Q,  J dq = -Psi
        let mut b = vec![0.0; m];
        b[..n].copy_from_slice(&e.r);
        for (k, &row) in rows.iter().enumerate() {
            for (bc, j) in b[..n].iter_mut().zip(&e.ce.jac[row * n..(row + 1) * n]) {
                *bc += j * lambda[row];
            }
            b[n + k] = -e.ce.phi[row];
        }
        let mut lu = Lu::new(m);
        lu.factor(&a)
            .map_err(|column| MbdError::Singular { t, column })?;
        let mut tmp = vec![0.0; m];
        lu.solve(&mut b, &mut tmp);
        let f0 = merit(&e);
        let mut alpha = 1.0;
        loop {
            for i in 0..n {
                q_try[i] = q[i] + alpha * b[i];
            }
            l_try.copy_from_slice(&lambda);
            for (k, &row) in rows.iter().enumerate() {
                l_try[row] = lambda[row] + alpha * (b[n + k] - lambda[row]);
            }
            project(p, t, &mut q_try, topo, &rows, &mut trial.ce);
            evaluate(p, t, &q_try, &l_try, topo, &mut trial);
            let f1 = merit(&trial);
            if f1 < f0 || alpha < 1e-6 || f0 == 0.0 {
                break;
            }
            alpha *= 0.5;
        }
        q.copy_from_slice(&q_try);
        lambda.copy_from_slice(&l_try);
        std::mem::swap(&mut e, &mut trial);
        it += 1;
    }
}
