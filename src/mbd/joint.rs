//! Bilateral constraint elements Psi(xi, t) = 0 of Eq. (6): revolute, prismatic and fixed joints, joint
//! drivers Psi = coordinate - f(t), and the resting rows of stops. Each element contributes rows that are
//! switched on and off as a whole (the variable-topology split Psi = (Psi_in, Psi_va) of Eq. (7)).

use super::body::{Marker, MarkerState};
use super::pair::{self, Local};
use super::profile::Profile;
use crate::math::Vec2;
use std::f64::consts::FRAC_PI_2;

/// What a constraint element enforces between marker i and marker j.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintKind {
    /// r_j = r_i (2 rows).
    Revolute,
    /// r_j moves along the x axis of marker i, no relative rotation (2 rows).
    Prismatic,
    /// r_j = r_i and no relative rotation (3 rows).
    Fixed,
    /// (theta_j + alpha_j) - (theta_i + alpha_i) = f(t), f in rad (1 row).
    RevoluteDriver(Profile),
    /// Displacement of r_j along the x axis of marker i = f(t), f in m (1 row).
    PrismaticDriver(Profile),
    /// Resting contact of a stop: the normal gap n_i . (r_j - r_i) - offset = 0 (1 row).
    Stop,
}

/// A constraint element: a kind between two markers, with its initial activity.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Name (model files, switches, outputs).
    pub name: String,
    /// What it enforces.
    pub kind: ConstraintKind,
    /// Marker index i (the reference side).
    pub mi: usize,
    /// Marker index j.
    pub mj: usize,
    /// Offset: relative angle of prismatic and fixed joints (rad) or stop clearance (m).
    pub offset: f64,
    /// Whether the element is active at t = 0.
    pub active: bool,
}

/// One evaluated constraint row: the local function plus its explicit time derivatives.
#[derive(Clone, Copy, Debug, Default)]
pub struct Row {
    /// Value, local gradient and Hessian (m or rad).
    pub f: Local,
    /// Partial time derivative dPsi/dt (m/s or rad/s).
    pub phi_t: f64,
    /// Second partial time derivative (m/s^2 or rad/s^2).
    pub phi_tt: f64,
}

impl Constraint {
    /// Number of rows this element contributes.
    #[must_use]
    pub fn rows(&self) -> usize {
        match self.kind {
            ConstraintKind::Revolute | ConstraintKind::Prismatic => 2,
            ConstraintKind::Fixed => 3,
            _ => 1,
        }
    }

    /// True when the row measures a length (m) rather than an angle (rad).
    #[must_use]
    pub fn row_is_length(&self, k: usize) -> bool {
        match self.kind {
            ConstraintKind::Revolute
            | ConstraintKind::PrismaticDriver(_)
            | ConstraintKind::Stop => true,
            ConstraintKind::Prismatic | ConstraintKind::Fixed => k < self.rows() - 1,
            ConstraintKind::RevoluteDriver(_) => false,
        }
    }

    /// Evaluate every row at time t (s), positions q and velocities v into `out[..rows()]`.
    pub fn eval(&self, markers: &[Marker], t: f64, q: &[f64], v: &[f64], out: &mut [Row]) {
        let si = markers[self.mi].eval(q, v);
        let sj = markers[self.mj].eval(q, v);
        self.eval_states(&si, &sj, t, out);
    }

    /// The values Psi alone of [`Constraint::eval_states`] into `out[..rows()]`, m or rad: the same
    /// operations, so the same bits, without the gradients and Hessians (the convergence test of
    /// a Newton iteration needs only the residual).
    pub fn values(&self, si: &MarkerState, sj: &MarkerState, t: f64, out: &mut [f64]) {
        let d = sj.r - si.r;
        match &self.kind {
            ConstraintKind::Revolute => {
                out[0] = d.x;
                out[1] = d.y;
            }
            ConstraintKind::Prismatic => {
                out[0] = pair::projection_value(si, sj, pair::body_axis(si, FRAC_PI_2), 0.0);
                out[1] = pair::relative_angle_value(si, sj, self.offset);
            }
            ConstraintKind::Fixed => {
                out[0] = d.x;
                out[1] = d.y;
                out[2] = pair::relative_angle_value(si, sj, self.offset);
            }
            ConstraintKind::RevoluteDriver(p) => {
                out[0] = pair::relative_angle_value(si, sj, p.eval(t).0);
            }
            ConstraintKind::PrismaticDriver(p) => {
                out[0] = pair::projection_value(si, sj, pair::body_axis(si, 0.0), p.eval(t).0);
            }
            ConstraintKind::Stop => {
                let a = pair::body_axis(si, FRAC_PI_2);
                out[0] = pair::projection_value(si, sj, a, self.offset);
            }
        }
    }

    /// The values, gradients and time derivatives of [`Constraint::eval_states`] into
    /// `out[..rows()]` (the same operations, so the same bits) without the Hessians: each row's
    /// `f.hess` is left as it was. For the evaluations that need neither the Hessian term of the
    /// Newton matrix nor the acceleration right-hand side (which takes the Hessian's quadratic
    /// form): most of a step's Newton iterations.
    pub fn gradients(&self, si: &MarkerState, sj: &MarkerState, t: f64, out: &mut [Row]) {
        let d = sj.r - si.r;
        let ex = Vec2::new(1.0, 0.0);
        let ey = Vec2::new(0.0, 1.0);
        let set = |o: &mut Row, (value, grad): (f64, [f64; 6]), phi_t: f64, phi_tt: f64| {
            o.f.value = value;
            o.f.grad = grad;
            o.phi_t = phi_t;
            o.phi_tt = phi_tt;
        };
        let sep = |value: f64, gd: Vec2| pair::separation_value_gradient(si, sj, value, gd);
        let angle = |offset: f64| {
            (
                pair::relative_angle_value(si, sj, offset),
                pair::RELATIVE_ANGLE_GRADIENT,
            )
        };
        let axis = |beta: f64, offset: f64| {
            pair::projection_value_gradient(si, sj, pair::body_axis(si, beta), offset)
        };
        match &self.kind {
            ConstraintKind::Revolute => {
                set(&mut out[0], sep(d.x, ex), 0.0, 0.0);
                set(&mut out[1], sep(d.y, ey), 0.0, 0.0);
            }
            ConstraintKind::Prismatic => {
                set(&mut out[0], axis(FRAC_PI_2, 0.0), 0.0, 0.0);
                set(&mut out[1], angle(self.offset), 0.0, 0.0);
            }
            ConstraintKind::Fixed => {
                set(&mut out[0], sep(d.x, ex), 0.0, 0.0);
                set(&mut out[1], sep(d.y, ey), 0.0, 0.0);
                set(&mut out[2], angle(self.offset), 0.0, 0.0);
            }
            ConstraintKind::RevoluteDriver(p) => {
                let (f, fd, fdd) = p.eval(t);
                set(&mut out[0], angle(f), -fd, -fdd);
            }
            ConstraintKind::PrismaticDriver(p) => {
                let (f, fd, fdd) = p.eval(t);
                set(&mut out[0], axis(0.0, f), -fd, -fdd);
            }
            ConstraintKind::Stop => {
                set(&mut out[0], axis(FRAC_PI_2, self.offset), 0.0, 0.0);
            }
        }
    }

    /// [`Constraint::eval`] with markers i and j already evaluated (`si`, `sj`).
    pub fn eval_states(&self, si: &MarkerState, sj: &MarkerState, t: f64, out: &mut [Row]) {
        let (si, sj) = (*si, *sj);
        let d = sj.r - si.r;
        let ex = Vec2::new(1.0, 0.0);
        let ey = Vec2::new(0.0, 1.0);
        let row = |f: Local| Row {
            f,
            phi_t: 0.0,
            phi_tt: 0.0,
        };
        match &self.kind {
            ConstraintKind::Revolute => {
                out[0] = row(pair::of_separation(&si, &sj, d.x, ex, [0.0; 4]));
                out[1] = row(pair::of_separation(&si, &sj, d.y, ey, [0.0; 4]));
            }
            ConstraintKind::Prismatic => {
                out[0] = row(pair::body_axis_projection(&si, &sj, FRAC_PI_2, 0.0));
                out[1] = row(pair::relative_angle(&si, &sj, self.offset));
            }
            ConstraintKind::Fixed => {
                out[0] = row(pair::of_separation(&si, &sj, d.x, ex, [0.0; 4]));
                out[1] = row(pair::of_separation(&si, &sj, d.y, ey, [0.0; 4]));
                out[2] = row(pair::relative_angle(&si, &sj, self.offset));
            }
            ConstraintKind::RevoluteDriver(p) => {
                let (f, fd, fdd) = p.eval(t);
                out[0] = Row {
                    f: pair::relative_angle(&si, &sj, f),
                    phi_t: -fd,
                    phi_tt: -fdd,
                };
            }
            ConstraintKind::PrismaticDriver(p) => {
                let (f, fd, fdd) = p.eval(t);
                out[0] = Row {
                    f: pair::body_axis_projection(&si, &sj, 0.0, f),
                    phi_t: -fd,
                    phi_tt: -fdd,
                };
            }
            ConstraintKind::Stop => {
                out[0] = row(pair::body_axis_projection(&si, &sj, FRAC_PI_2, self.offset));
            }
        }
    }
}
