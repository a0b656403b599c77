//! Consistent initial and post-event values: Newton projection of the positions onto Psi(q, t) = 0,
//! the mass-weighted projection of the velocities onto Psi_q v + Psi_t = 0 (which is also a perfectly
//! plastic or Newton-restitution impact), and the accelerations and multipliers of
//!
//! ```text
//! [ M      Psi_q^T ] [ a      ]   [ Q     ]
//! [ Psi_q  0       ] [ lambda ] = [ gamma ],   gamma = -(Psi_q v)_q v - Psi_tt.
//! ```

use super::state::State;
use super::work::Work;
use crate::mbd::error::MbdError;
use crate::mbd::problem::MbsProblem;

/// Assemble and factor [M J^T; J 0] over the active rows (plus `extra`), identity on the others.
fn factor_saddle<P: MbsProblem>(
    p: &P,
    st: &State,
    ws: &mut Work,
    extra: Option<usize>,
) -> Result<(), MbdError> {
    let (n, nc, nt) = (ws.n, ws.nc, ws.nt);
    p.mass(&st.q, &mut ws.mass);
    ws.mat.iter_mut().for_each(|x| *x = 0.0);
    for i in 0..n {
        ws.mat[i * nt..i * nt + n].copy_from_slice(&ws.mass[i * n..(i + 1) * n]);
    }
    for r in 0..nc {
        if ws.ce.active[r] || extra == Some(r) {
            for i in 0..n {
                let j = ws.ce.jac[r * n + i];
                ws.mat[i * nt + n + r] = j;
                ws.mat[(n + r) * nt + i] = j;
            }
        } else {
            ws.mat[(n + r) * nt + n + r] = 1.0;
        }
    }
    // factored anew every time (not `Lu::refactor`): this factorization lives in the workspace,
    // which a saved state does not carry, so a kept pivot order here would make a restored state
    // continue differently from the original
    ws.lu
        .factor(&mut ws.mat)
        .map_err(|column| MbdError::Singular { t: st.t, column })
}

/// Project positions onto the active constraints (Newton, mass-weighted minimal correction).
pub(crate) fn project_positions<P: MbsProblem>(
    p: &mut P,
    st: &mut State,
    ws: &mut Work,
    tol: f64,
) -> Result<(), MbdError> {
    let (n, nc) = (ws.n, ws.nc);
    let mut res = f64::INFINITY;
    for it in 0..50 {
        p.constraints(st.t, &st.q, &st.v, None, &st.topology, &mut ws.ce);
        res = ws.ce.scaled_residual();
        if res <= tol {
            return Ok(());
        }
        if !res.is_finite() {
            break;
        }
        factor_saddle(p, st, ws, None)?;
        ws.rhs[..n].iter_mut().for_each(|x| *x = 0.0);
        for r in 0..nc {
            ws.rhs[n + r] = if ws.ce.active[r] { -ws.ce.phi[r] } else { 0.0 };
        }
        ws.lu.solve(&mut ws.rhs, &mut ws.tmp);
        for i in 0..n {
            st.q[i] += ws.rhs[i];
        }
        if it == 49 {
            break;
        }
    }
    Err(MbdError::Inconsistent {
        t: st.t,
        residual: res,
        iterations: 50,
    })
}

/// Project velocities onto Psi_q v = -Psi_t; with `impact = (row, w)` the (inactive) row gets the
/// velocity w as well (Newton's impact law through a mass-weighted impulse).
pub(crate) fn project_velocities<P: MbsProblem>(
    p: &mut P,
    st: &mut State,
    ws: &mut Work,
    impact: Option<(usize, f64)>,
) -> Result<(), MbdError> {
    let (n, nc) = (ws.n, ws.nc);
    p.constraints(st.t, &st.q, &st.v, None, &st.topology, &mut ws.ce);
    factor_saddle(p, st, ws, impact.map(|x| x.0))?;
    ws.rhs[..n].iter_mut().for_each(|x| *x = 0.0);
    for r in 0..nc {
        let target = match impact {
            Some((row, w)) if row == r => Some(w),
            _ if ws.ce.active[r] => Some(-ws.ce.phi_t[r]),
            _ => None,
        };
        ws.rhs[n + r] = match target {
            Some(w) => {
                let jv: f64 = ws.ce.jac[r * n..(r + 1) * n]
                    .iter()
                    .zip(&st.v)
                    .map(|(j, v)| j * v)
                    .sum();
                w - jv
            }
            None => 0.0,
        };
    }
    ws.lu.solve(&mut ws.rhs, &mut ws.tmp);
    for i in 0..n {
        st.v[i] += ws.rhs[i];
    }
    Ok(())
}

/// Consistent accelerations and multipliers; resets the auxiliary variables a~ = a. `factored`:
/// the workspace's factors are already those of [M J^T; J 0] at these positions, time and active
/// rows (a velocity projection without an impact row just factored the same matrix: the same
/// entries, so the same factors bit for bit).
pub(crate) fn solve_accelerations<P: MbsProblem>(
    p: &mut P,
    st: &mut State,
    ws: &mut Work,
    factored: bool,
) -> Result<(), MbdError> {
    let (n, nc) = (ws.n, ws.nc);
    p.constraints(st.t, &st.q, &st.v, None, &st.topology, &mut ws.ce);
    p.forces(st.t, &st.q, &st.v, &st.topology, &mut ws.f);
    if !factored {
        factor_saddle(p, st, ws, None)?;
    }
    ws.rhs[..n].copy_from_slice(&ws.f);
    for r in 0..nc {
        ws.rhs[n + r] = if ws.ce.active[r] { ws.ce.gamma[r] } else { 0.0 };
    }
    ws.lu.solve(&mut ws.rhs, &mut ws.tmp);
    st.a.copy_from_slice(&ws.rhs[..n]);
    st.a_aux.copy_from_slice(&ws.rhs[..n]);
    st.lambda.copy_from_slice(&ws.rhs[n..n + nc]);
    st.newton.valid = false;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mbd::integrator::{Integrator, Settings};
    use crate::mbd::model_file::ModelFile;

    #[test]
    fn the_accelerations_after_a_velocity_projection_reuse_its_factors_bit_for_bit() {
        // the breaker (closed loops, stops, flexible bodies), its velocities disturbed so that the
        // projection has work to do: the accelerations and multipliers from the projection's
        // factors are those of a fresh factorization, bit for bit
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fmu/resources/mccb.toml");
        let mut sys = ModelFile::load(path).unwrap().build().unwrap();
        let mut integ = Integrator::new(&mut sys, Settings::default()).unwrap();
        let (st, ws) = (&mut integ.state, &mut integ.ws);
        for (k, v) in st.v.iter_mut().enumerate() {
            *v += 1e-2 * (1.7 * k as f64).sin();
        }
        project_velocities(&mut sys, st, ws, None).unwrap();
        let (mut st_fresh, mut ws_fresh) = (st.clone(), Work::new(ws.n, ws.nc, ws.ne));
        solve_accelerations(&mut sys, st, ws, true).unwrap();
        solve_accelerations(&mut sys, &mut st_fresh, &mut ws_fresh, false).unwrap();
        let bits = |x: &[f64]| x.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
        assert!(st.a.iter().any(|a| a.abs() > 1.0), "{:?}", st.a);
        assert_eq!(bits(&st.a), bits(&st_fresh.a));
        assert_eq!(bits(&st.lambda), bits(&st_fresh.lambda));
    }
}
