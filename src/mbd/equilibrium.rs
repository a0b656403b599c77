//! Static equilibrium of a mechanism (DESIGN section 6: the closed breaker starts in static
//! equilibrium): Newton on the static equations of Eq. (6) with zero velocities,
//!
//! ```text
//! R(q, lambda) = Q(t, q, 0) - Psi_q(q)^T lambda = 0,     Psi(q, t) = 0   (active rows),
//! ```
//!
//! with the tangent [[K + H + mu M, Psi_q^T], [Psi_q, 0]] (K = -dQ/dq of
//! [`MbsProblem::force_jacobians`], H = d(Psi_q^T lambda)/dq the constraint Hessian). Compliant
//! contacts are stiff and one-sided (a full Newton step can jump a Hertz contact from deep
//! penetration to apart, where its stiffness vanishes), so the step is globalized: every trial
//! point is projected back onto the constraints (Gauss-Newton, minimum norm in the mass metric),
//! the multipliers are the least-squares ones lambda = (J M^-1 J^T)^-1 J M^-1 Q, and a trial is
//! accepted when the merit R^T M^-1 R (the mass matrix makes translations, rotations and modal
//! coordinates commensurable) decreases; otherwise the Levenberg-Marquardt shift mu M (mu in 1/s^2)
//! is raised and the step retried, and lowered again after a success (mu = 0: plain Newton,
//! quadratic convergence near the solution). When no equilibrium is found, the error carries the
//! softest mode of the static stiffness at the configuration reached ([`SoftestMode`]): a negative
//! eigenvalue there marks a load past a limit point (buckling, snap-through).

use super::error::{MbdError, SoftestMode};
use super::lu::Lu;
use super::problem::{ConstraintEval, MbsProblem, Topology};
use nalgebra::DMatrix;

/// Result of [`static_equilibrium`].
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumReport {
    /// Newton iterations used.
    pub iterations: usize,
    /// Largest generalized-force residual max |Q - Psi_q^T lambda| relative to max(1, max |Q|)
    /// (dimensionless; the force units are N or N m).
    pub residual: f64,
    /// Largest scaled constraint residual max |Psi_i| / scale_i (dimensionless).
    pub constraint_residual: f64,
    /// Lagrange multipliers of all constraint rows (0 on inactive rows), N or N m (the sign of
    /// Eq. (6): a resting stop row pushes with a negative multiplier).
    pub lambda: Vec<f64>,
}

struct Eval {
    /// R = Q - J^T lambda with the least-squares multipliers, N, N m.
    r: Vec<f64>,
    /// Applied forces Q.
    f: Vec<f64>,
    /// Multipliers (zero on inactive rows).
    lambda: Vec<f64>,
    ce: ConstraintEval,
    /// Mass matrix (row-major) and its factorization, the metric of the merit.
    m: Vec<f64>,
    mlu: Lu,
    /// R^T M^-1 R, N^2/kg.
    merit: f64,
}

impl Eval {
    fn new(n: usize, nc: usize) -> Self {
        Eval {
            r: vec![0.0; n],
            f: vec![0.0; n],
            lambda: vec![0.0; nc],
            ce: ConstraintEval::new(n, nc),
            m: vec![0.0; n * n],
            mlu: Lu::new(n),
            merit: 0.0,
        }
    }
}

/// Buffers of [`evaluate`] and [`project`], allocated once per [`static_equilibrium`] (a creep path
/// of the breaker solves some 600 equilibria at each instantiation, and allocating and zeroing these
/// in every evaluation and projection took a fifth of it). Every buffer is overwritten before it is
/// read; none carries anything from one call to the next.
struct Scratch {
    /// Zero velocities, n.
    v: Vec<f64>,
    /// n-vectors: LU solve scratch, M^-1 Q and M^-1 R.
    tmp: Vec<f64>,
    minv: Vec<f64>,
    /// Y = M^-1 J^T of the active rows, column by column (rows x n).
    y: Vec<f64>,
    /// The rows x rows system J M^-1 J^T, its copy eliminated by the factorization, and the
    /// right-hand side and solve scratch.
    a: Vec<f64>,
    a_lu: Vec<f64>,
    b: Vec<f64>,
    t2: Vec<f64>,
    lu: Lu,
    /// The mass matrix eliminated by its factorization (n x n), and the factorization of
    /// [`project`].
    m_lu: Vec<f64>,
    mlu: Lu,
}

impl Scratch {
    fn new(n: usize, rows: usize) -> Self {
        Scratch {
            v: vec![0.0; n],
            tmp: vec![0.0; n],
            minv: vec![0.0; n],
            y: vec![0.0; rows * n],
            a: vec![0.0; rows * rows],
            a_lu: vec![0.0; rows * rows],
            b: vec![0.0; rows],
            t2: vec![0.0; rows],
            lu: Lu::new(rows),
            m_lu: vec![0.0; n * n],
            mlu: Lu::new(n),
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Forces, constraints and the least-squares multipliers at q, the residual R = Q - J^T lambda, its
/// merit R^T M^-1 R and the constraint Hessian for that lambda.
fn evaluate<P: MbsProblem>(
    p: &mut P,
    t: f64,
    q: &[f64],
    topo: &Topology,
    rows: &[usize],
    e: &mut Eval,
    w: &mut Scratch,
) -> Result<(), MbdError> {
    let n = q.len();
    let v = &w.v[..n];
    p.forces(t, q, v, topo, &mut e.f);
    p.constraints(t, q, v, None, topo, &mut e.ce);
    p.mass(q, &mut e.m);
    w.m_lu.copy_from_slice(&e.m);
    e.mlu
        .factor(&mut w.m_lu)
        .map_err(|column| MbdError::Singular { t, column })?;
    let tmp = &mut w.tmp[..n];
    let nr = rows.len();
    // Y = M^-1 J^T column by column
    let y = &mut w.y[..nr * n];
    for (k, &row) in rows.iter().enumerate() {
        let col = &mut y[k * n..(k + 1) * n];
        col.copy_from_slice(&e.ce.jac[row * n..(row + 1) * n]);
        e.mlu.solve(col, tmp);
    }
    let minv_f = &mut w.minv[..n];
    minv_f.copy_from_slice(&e.f);
    e.mlu.solve(minv_f, tmp);
    e.lambda.iter_mut().for_each(|x| *x = 0.0);
    if nr > 0 {
        let (a, b) = (&mut w.a[..nr * nr], &mut w.b[..nr]);
        for (i, &ri) in rows.iter().enumerate() {
            let ji = &e.ce.jac[ri * n..(ri + 1) * n];
            b[i] = dot(ji, minv_f);
            for j in 0..nr {
                a[i * nr + j] = dot(ji, &y[j * n..(j + 1) * n]);
            }
        }
        let a_lu = &mut w.a_lu[..nr * nr];
        a_lu.copy_from_slice(a);
        w.lu.factor(a_lu).map_err(|column| MbdError::Singular {
            t,
            column: n + column,
        })?;
        w.lu.solve(b, &mut w.t2[..nr]);
        for (k, &row) in rows.iter().enumerate() {
            e.lambda[row] = b[k];
        }
    }
    e.r.copy_from_slice(&e.f);
    for &row in rows {
        let l = e.lambda[row];
        for (ri, j) in e.r.iter_mut().zip(&e.ce.jac[row * n..(row + 1) * n]) {
            *ri -= j * l;
        }
    }
    let minv_r = &mut w.minv[..n];
    minv_r.copy_from_slice(&e.r);
    e.mlu.solve(minv_r, tmp);
    e.merit = dot(&e.r, minv_r);
    p.constraints(t, q, v, Some(&e.lambda), topo, &mut e.ce);
    Ok(())
}

/// Projection of q onto the active constraints in the metric of the mass matrix,
/// dq = -M^-1 J^T (J M^-1 J^T)^-1 Psi (a few iterations with M at the starting q; the rows are those
/// of `rows`). The metric matters for flexible bodies: a mass-normalized modal coordinate moves its
/// nodes by meters per unit, so the plain minimum-norm correction (M = I) put a rotation's
/// second-order constraint violation into the bodies' elastic coordinates, that is into strain. A
/// von Mises truss of two flexible bars (tests/models/von_mises_truss.toml) at 0.98 of its limit load
/// did not settle in 200 iterations that way: every full Newton step, projected, raised the merit by
/// four orders of magnitude. In the mass metric the violation goes into the rigid motion of the light
/// bodies.
fn project<P: MbsProblem>(
    p: &P,
    t: f64,
    q: &mut [f64],
    topo: &Topology,
    rows: &[usize],
    ce: &mut ConstraintEval,
    w: &mut Scratch,
) {
    let n = q.len();
    let m = rows.len();
    if m == 0 {
        return;
    }
    let v = &w.v[..n];
    let mass = &mut w.m_lu[..n * n];
    p.mass(q, mass);
    let mlu = &mut w.mlu;
    if mlu.factor(mass).is_err() {
        return;
    }
    let a = &mut w.a[..m * m];
    let (b, tmp) = (&mut w.b[..m], &mut w.t2[..m]);
    let y = &mut w.y[..m * n];
    let tmp_n = &mut w.tmp[..n];
    for _ in 0..4 {
        p.constraints(t, q, v, None, topo, ce);
        if ce.scaled_residual() <= 1e-14 {
            return;
        }
        // Y = M^-1 J^T column by column
        for (k, &row) in rows.iter().enumerate() {
            let col = &mut y[k * n..(k + 1) * n];
            col.copy_from_slice(&ce.jac[row * n..(row + 1) * n]);
            mlu.solve(col, tmp_n);
        }
        for (i, &ri) in rows.iter().enumerate() {
            b[i] = ce.phi[ri];
            for j in 0..m {
                a[i * m + j] = dot(&ce.jac[ri * n..(ri + 1) * n], &y[j * n..(j + 1) * n]);
            }
        }
        let a_lu = &mut w.a_lu[..m * m];
        a_lu.copy_from_slice(a);
        if w.lu.factor(a_lu).is_err() {
            return;
        }
        w.lu.solve(b, tmp);
        for (c, qc) in q.iter_mut().enumerate() {
            let d: f64 = (0..m).map(|k| y[k * n + c] * b[k]).sum();
            *qc -= d;
        }
    }
}

/// Rank threshold of the active constraint Jacobian (rows scaled to unit length): directions whose
/// eigenvalue of J^T J is below this fraction of the largest one are its null space. On the breaker's
/// mechanism the null-space eigenvalues are round-off (below 4e-16 of the largest) and the smallest
/// other one is 2.5e-5 of it.
const NULL_SPACE_TOL: f64 = 1e-10;

/// The softest mode ([`SoftestMode`]) of the static stiffness at `q` with the multipliers and mass
/// matrix of `e` (evaluated at `q`): the constrained generalized eigenproblem
/// Z^T S Z y = omega^2 Z^T M Z y with S the symmetric part of K + H and Z a basis of the null space of
/// the active rows. `None` when there is no free direction or the reduced mass is not positive
/// definite. Dense (O(n^3)): only for messages, on the failure path.
fn softest_mode<P: MbsProblem>(
    p: &mut P,
    t: f64,
    q: &[f64],
    topo: &Topology,
    rows: &[usize],
    e: &Eval,
) -> Option<SoftestMode> {
    let n = q.len();
    let v0 = vec![0.0; n];
    let (mut km, mut cm) = (vec![0.0; n * n], vec![0.0; n * n]);
    p.force_jacobians(t, q, &v0, topo, &mut km, &mut cm);
    let s = DMatrix::from_fn(n, n, |i, j| {
        let a = km[i * n + j] + e.ce.hess_lambda[i * n + j];
        let b = km[j * n + i] + e.ce.hess_lambda[j * n + i];
        0.5 * (a + b)
    });
    let mass = DMatrix::from_fn(n, n, |i, j| 0.5 * (e.m[i * n + j] + e.m[j * n + i]));
    let z = if rows.is_empty() {
        DMatrix::identity(n, n)
    } else {
        let jac = DMatrix::from_fn(rows.len(), n, |r, c| {
            let row = &e.ce.jac[rows[r] * n..(rows[r] + 1) * n];
            let norm = row
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
                .max(f64::MIN_POSITIVE);
            row[c] / norm
        });
        let eig = (jac.transpose() * &jac).symmetric_eigen();
        let top = eig.eigenvalues.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let free: Vec<usize> = (0..n)
            .filter(|&k| eig.eigenvalues[k].abs() <= NULL_SPACE_TOL * top)
            .collect();
        DMatrix::from_fn(n, free.len(), |i, k| eig.eigenvectors[(i, free[k])])
    };
    if z.ncols() == 0 {
        return None;
    }
    let l = (z.transpose() * &mass * &z).cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let reduced = &l_inv * (z.transpose() * &s * &z) * l_inv.transpose();
    let eig = reduced.symmetric_eigen();
    let k = (0..eig.eigenvalues.len())
        .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))?;
    let x = &z * (l_inv.transpose() * eig.eigenvectors.column(k));
    let energy = |r: std::ops::Range<usize>| -> f64 {
        r.clone()
            .map(|i| r.clone().map(|j| x[i] * mass[(i, j)] * x[j]).sum::<f64>())
            .sum()
    };
    let owners = p.coordinate_owners();
    let total: f64 = owners.iter().map(|(_, r)| energy(r.clone())).sum();
    let mut parts: Vec<(String, f64)> = owners
        .into_iter()
        .map(|(name, r)| (name, energy(r) / total))
        .filter(|(_, share)| *share >= 0.05)
        .collect();
    parts.sort_by(|a, b| b.1.total_cmp(&a.1));
    Some(SoftestMode {
        omega2: eig.eigenvalues[k],
        scale: eig.eigenvalues.iter().fold(0.0_f64, |m, x| m.max(x.abs())),
        parts,
    })
}

/// How many times a rejected Newton step of the static equilibrium is halved before the mass shift
/// is tried.
const BACKTRACK: i32 = 6;

/// Largest |R_i| relative to max(1, max |Q_i|) and the scaled constraint residual.
fn residuals(e: &Eval) -> (f64, f64) {
    let scale = e.f.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let r = e.r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    (r / scale, e.ce.scaled_residual())
}

/// Solve for the static equilibrium of `p` at time `t` in topology `topo`, starting from and
/// overwriting `q` (m, rad, modal coordinates); velocities are zero. Converged when the largest force
/// residual |Q - Psi_q^T lambda|_inf is at most `tol` times max(1, |Q|_inf) (N, N m; the relative
/// form because the modal rows of stiff flexible bodies carry large internal forces) and the scaled
/// constraint residual at most 1e-12.
///
/// # Errors
/// [`MbdError::Singular`] when the tangent is singular even with the mass shift (redundant
/// constraints), [`MbdError::NoEquilibrium`] when `max_iter` iterations do not converge or no damped
/// step reduces the residual (the residuals reached are reported).
pub fn static_equilibrium<P: MbsProblem>(
    p: &mut P,
    t: f64,
    q: &mut [f64],
    topo: &Topology,
    tol: f64,
    max_iter: usize,
) -> Result<EquilibriumReport, MbdError> {
    let (n, nc) = (p.n_q(), p.n_c());
    let mut e = Eval::new(n, nc);
    let mut trial = Eval::new(n, nc);
    let v0 = vec![0.0; n];
    p.constraints(t, q, &v0, None, topo, &mut e.ce);
    let rows: Vec<usize> = (0..nc).filter(|&r| e.ce.active[r]).collect();
    let mut w = Scratch::new(n, rows.len());
    project(p, t, q, topo, &rows, &mut e.ce, &mut w);
    evaluate(p, t, q, topo, &rows, &mut e, &mut w)?;
    let (mut km, mut cm) = (vec![0.0; n * n], vec![0.0; n * n]);
    let m = n + rows.len();
    let mut a = vec![0.0; m * m];
    let mut a_lu = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    let mut tmp = vec![0.0; m];
    let mut lu = Lu::new(m);
    let mut q_try = q.to_vec();
    let mut mu = 0.0_f64;
    let mut it = 0;
    loop {
        let (res, cres) = residuals(&e);
        if res <= tol && cres <= 1e-12 {
            return Ok(EquilibriumReport {
                iterations: it,
                residual: res,
                constraint_residual: cres,
                lambda: e.lambda.clone(),
            });
        }
        if it == max_iter {
            return Err(MbdError::NoEquilibrium {
                t,
                residual: res,
                constraint_residual: cres,
                iterations: it,
                stalled: false,
                softest: softest_mode(p, t, q, topo, &rows, &e),
            });
        }
        it += 1;
        p.force_jacobians(t, q, &v0, topo, &mut km, &mut cm);
        // a shift that is small against every diagonal stiffness-to-mass ratio
        let mu0 = (0..n)
            .map(|i| {
                (km[i * n + i] + e.ce.hess_lambda[i * n + i]).abs() / e.m[i * n + i].max(1e-30)
            })
            .fold(0.0_f64, f64::max)
            * 1e-8;
        let mut accepted = false;
        for _ in 0..60 {
            for r in 0..n {
                for c in 0..n {
                    a[r * m + c] =
                        km[r * n + c] + e.ce.hess_lambda[r * n + c] + mu * e.m[r * n + c];
                }
            }
            for (k, &row) in rows.iter().enumerate() {
                for c in 0..n {
                    let j = e.ce.jac[row * n + c];
                    a[(n + k) * m + c] = j;
                    a[c * m + n + k] = j;
                }
            }
            for r in n..m {
                for c in n..m {
                    a[r * m + c] = 0.0;
                }
            }
            // unknowns (dq, lambda_new): (K + H + mu M) dq + J^T lambda_new = Q,  J dq = -Psi
            b[..n].copy_from_slice(&e.f);
            for (k, &row) in rows.iter().enumerate() {
                b[n + k] = -e.ce.phi[row];
            }
            a_lu.copy_from_slice(&a);
            let ok = lu.factor(&mut a_lu).is_ok();
            if ok {
                lu.solve(&mut b, &mut tmp);
                // the full step; the Newton step (no shift) also halved up to BACKTRACK times before
                // the shift takes over: a shifted step converges only linearly (the breaker's
                // mechanism with both links five times softer, from zero modal coordinates: 15
                // iterations, most of them shifted, against 8 with the halving, and 5 since
                // `project` uses the mass metric; tests/mbd_equilibrium.rs)
                let tries = if mu == 0.0 { 1 + BACKTRACK } else { 1 };
                for k in 0..tries {
                    let alpha = 0.5_f64.powi(k);
                    for i in 0..n {
                        q_try[i] = q[i] + alpha * b[i];
                    }
                    project(p, t, &mut q_try, topo, &rows, &mut trial.ce, &mut w);
                    if evaluate(p, t, &q_try, topo, &rows, &mut trial, &mut w).is_ok()
                        && trial.merit < e.merit
                    {
                        accepted = true;
                        break;
                    }
                }
                if accepted {
                    break;
                }
            }
            mu = (mu * 4.0).max(mu0.max(1e-300));
        }
        if !accepted {
            return Err(MbdError::NoEquilibrium {
                t,
                residual: res,
                constraint_residual: cres,
                iterations: it,
                stalled: true,
                softest: softest_mode(p, t, q, topo, &rows, &e),
            });
        }
        q.copy_from_slice(&q_try);
        std::mem::swap(&mut e, &mut trial);
        mu = if mu > mu0 { mu / 16.0 } else { 0.0 };
    }
}
