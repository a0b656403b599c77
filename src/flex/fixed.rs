//! The per-iteration kernels of a reduced body at a mode count known to the compiler: the mass
//! matrix, the quadratic-velocity forces and the elastic and damping forces of [`ReducedBody`], with
//! the same operations in the same order (so the same values bit for bit), over flat copies of the
//! invariants and loops of constant length.
//!
//! With four modes a body's loops run over four entries. Through the generic code of
//! [`ReducedBody`] (faer's checked accessors, iterators over slices of run-time length) such a loop
//! cost several times its arithmetic: in the 1.2 Ii trip the three kernels and the mass-matrix
//! product took 12 % of the instructions, 21 % in the arcing tail of scenario (c)
//! (`docs/mbd-benchmarks.md`, Session 28). A const size `NB` = 3 + k lets the compiler unroll them.
//! The multibody engine dispatches on the coordinate count ([`FIXED_SIZES`]) and keeps the generic
//! code for the others.

use super::body::{ReducedBody, dotv};
use crate::math::{Mat2, Vec2, perp, rot};

/// Coordinate counts 3 + k with a fixed-size kernel (k = 1 to 8 modes).
pub const FIXED_SIZES: std::ops::RangeInclusive<usize> = 4..=11;

/// Flat copies of a reduced body's invariants for the fixed-size kernels: the k x k matrices row by
/// row (entry (j, i) at `j * k + i`).
#[derive(Clone, Debug)]
pub struct FlatBody {
    k: usize,
    mass: f64,
    first_moment: Vec2,
    modal_first_moment: [Vec<f64>; 2],
    polar_moment: f64,
    polar_moment_modal: Vec<f64>,
    rotation_coupling: Vec<f64>,
    modal_mass: Vec<f64>,
    coriolis: Vec<f64>,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    geometric: Option<FlatGeometric>,
}

/// Row-major copies of a body's [`crate::flex::GeometricStiffness`] matrices (k x k each).
#[derive(Clone, Debug)]
struct FlatGeometric {
    centrifugal: Vec<f64>,
    acceleration: [Vec<f64>; 2],
    node_forces: Vec<Vec<f64>>,
}

impl FlatBody {
    /// The flat copies of `body`'s invariants.
    #[must_use]
    pub fn new(body: &ReducedBody) -> Self {
        let k = body.mode_count();
        let rows = |m: &crate::math::DMat| {
            (0..k)
                .flat_map(|j| (0..k).map(move |i| m[(j, i)]))
                .collect::<Vec<f64>>()
        };
        let inv = &body.invariants;
        Self {
            k,
            mass: inv.mass,
            first_moment: inv.first_moment,
            modal_first_moment: inv.modal_first_moment.clone(),
            polar_moment: inv.polar_moment,
            polar_moment_modal: inv.polar_moment_modal.clone(),
            rotation_coupling: inv.rotation_coupling.clone(),
            modal_mass: rows(&inv.modal_mass),
            coriolis: rows(&inv.coriolis),
            stiffness: rows(&body.modal_stiffness),
            damping: rows(&body.modal_damping),
            geometric: body.geometric.as_ref().map(|g| FlatGeometric {
                centrifugal: rows(&g.centrifugal),
                acceleration: [rows(&g.acceleration[0]), rows(&g.acceleration[1])],
                node_forces: g.node_forces.iter().map(|c| rows(&c.matrix)).collect(),
            }),
        }
    }

    /// [`crate::flex::GeometricStiffness::assemble`] row-major into `out[..k * k]` (entry (r, c) at
    /// r k + c), each entry the same sum in the same order: omega^2 K_c + a_x K_ax + a_y K_ay +
    /// sum_i F_i K_i. False (and `out` untouched) when the body has no geometric stiffness.
    pub fn geometric_stiffness(
        &self,
        omega: f64,
        accel: Vec2,
        forces: &[f64],
        out: &mut [f64],
    ) -> bool {
        let Some(g) = &self.geometric else {
            return false;
        };
        let kk = self.k * self.k;
        let o = &mut out[..kk];
        let terms = g.centrifugal[..kk]
            .iter()
            .zip(&g.acceleration[0][..kk])
            .zip(&g.acceleration[1][..kk]);
        for (x, ((kc, kx), ky)) in o.iter_mut().zip(terms) {
            *x = omega * omega * kc + accel.x * kx + accel.y * ky;
        }
        for (m, f) in g.node_forces.iter().zip(forces) {
            for (x, m) in o.iter_mut().zip(&m[..kk]) {
                *x += f * m;
            }
        }
        true
    }

    /// Number of modal coordinates k.
    #[must_use]
    pub fn mode_count(&self) -> usize {
        self.k
    }

    /// [`ReducedBody::first_moment`] (inlined into the kernels, where k is a constant).
    #[inline(always)]
    fn first_moment(&self, k: usize, q: &[f64]) -> Vec2 {
        let q = &q[..k];
        self.first_moment
            + Vec2::new(
                dotv(&self.modal_first_moment[0][..k], q),
                dotv(&self.modal_first_moment[1][..k], q),
            )
    }

    /// a^T M b of `body::quad` for the row-by-row k x k matrix `m`.
    #[inline(always)]
    fn quad(k: usize, m: &[f64], a: &[f64], b: &[f64]) -> f64 {
        let (m, a, b) = (&m[..k * k], &a[..k], &b[..k]);
        let mut s = 0.0;
        for i in 0..k {
            for j in 0..k {
                s += a[i] * m[i * k + j] * b[j];
            }
        }
        s
    }

    /// [`ReducedBody::mass_matrix`] at NB = 3 + k coordinates, column by column: `out[c][r]` is
    /// entry (r, c).
    ///
    /// # Panics
    /// When NB is not 3 + k or `q` has fewer than k entries.
    pub fn mass_columns<const NB: usize>(&self, theta: f64, q: &[f64], out: &mut [[f64; NB]; NB]) {
        assert_eq!(NB, 3 + self.k, "fixed-size kernel of the wrong size");
        let k = NB - 3;
        let q = &q[..k];
        let a = rot(theta);
        let ass = a * perp(self.first_moment(k, q));
        let polar = self.polar_moment
            + dotv(&self.polar_moment_modal[..k], q)
            + Self::quad(k, &self.modal_mass, q, q);
        out[0][..3].copy_from_slice(&[self.mass, 0.0, ass[0]]);
        out[1][..3].copy_from_slice(&[0.0, self.mass, ass[1]]);
        out[2][..3].copy_from_slice(&[ass[0], ass[1], polar]);
        let (mfm0, mfm1) = (
            &self.modal_first_moment[0][..k],
            &self.modal_first_moment[1][..k],
        );
        let (g0, cor, mm) = (
            &self.rotation_coupling[..k],
            &self.coriolis[..k * k],
            &self.modal_mass[..k * k],
        );
        for j in 0..k {
            let ae = a * Vec2::new(mfm0[j], mfm1[j]);
            let mut g = g0[j];
            for i in 0..k {
                g += cor[j * k + i] * q[i];
            }
            out[0][3 + j] = ae[0];
            out[1][3 + j] = ae[1];
            out[2][3 + j] = g;
            let col = &mut out[3 + j];
            col[..3].copy_from_slice(&[ae[0], ae[1], g]);
            for r in 0..k {
                col[3 + r] = mm[r * k + j];
            }
        }
    }

    /// [`ReducedBody::quadratic_velocity_forces`] at NB = 3 + k coordinates into `out[..NB]`, with
    /// the frame rotation `a` = A(theta) given (the engine has it from the body's markers).
    ///
    /// # Panics
    /// When NB is not 3 + k, or a slice is shorter than its k (or NB) entries.
    pub fn quadratic_velocity_forces<const NB: usize>(
        &self,
        a: Mat2,
        theta_dot: f64,
        q: &[f64],
        q_dot: &[f64],
        out: &mut [f64],
    ) {
        assert_eq!(NB, 3 + self.k, "fixed-size kernel of the wrong size");
        let k = NB - 3;
        let (q, q_dot, out) = (&q[..k], &q_dot[..k], &mut out[..NB]);
        let (mfm0, mfm1) = (
            &self.modal_first_moment[0][..k],
            &self.modal_first_moment[1][..k],
        );
        let ebar_qd = Vec2::new(dotv(mfm0, q_dot), dotv(mfm1, q_dot));
        let fr = a
            * (self.first_moment(k, q) * theta_dot * theta_dot - perp(ebar_qd) * (2.0 * theta_dot));
        out[0] = fr.x;
        out[1] = fr.y;
        let j1 = &self.polar_moment_modal[..k];
        let mut dj = dotv(j1, q_dot);
        dj += 2.0 * Self::quad(k, &self.modal_mass, q, q_dot);
        out[2] = -theta_dot * dj;
        let (mm, cor) = (&self.modal_mass[..k * k], &self.coriolis[..k * k]);
        for j in 0..k {
            let mut mq = 0.0;
            let mut gq = 0.0;
            for i in 0..k {
                mq += mm[j * k + i] * q[i];
                gq += cor[j * k + i] * q_dot[i];
            }
            out[3 + j] = theta_dot * theta_dot * (0.5 * j1[j] + mq) - 2.0 * theta_dot * gq;
        }
    }

    /// [`ReducedBody::elastic_forces`] at NB = 3 + k coordinates into `out[..k]`.
    ///
    /// # Panics
    /// When NB is not 3 + k, or a slice is shorter than k entries.
    pub fn elastic_forces<const NB: usize>(&self, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
        assert_eq!(NB, 3 + self.k, "fixed-size kernel of the wrong size");
        let k = NB - 3;
        let (q, q_dot, out) = (&q[..k], &q_dot[..k], &mut out[..k]);
        let (ks, ds) = (&self.stiffness[..k * k], &self.damping[..k * k]);
        for j in 0..k {
            let mut f = 0.0;
            for i in 0..k {
                f -= ks[j * k + i] * q[i] + ds[j * k + i] * q_dot[i];
            }
            out[j] = f;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flex::{BeamModel, ModeSelection, Reduction, Section};
    use crate::math::DMat;

    fn same_bits(x: &[f64], y: &[f64]) -> bool {
        x.len() == y.len() && x.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    fn kernels_match<const NB: usize>(body: &ReducedBody) {
        let flat = FlatBody::new(body);
        let k = NB - 3;
        // modal coordinates and rates of mixed signs and sizes, an angle off the axes
        let q: Vec<f64> = (0..k).map(|i| 1e-4 * (i as f64 - 1.3).sin()).collect();
        let qd: Vec<f64> = (0..k).map(|i| 0.3 * (2.0 * i as f64 + 0.4).cos()).collect();
        let (theta, theta_dot) = (0.7, -41.0);
        let mut m = DMat::zeros(NB, NB);
        body.mass_matrix(theta, &q, &mut m);
        let mut cols = [[0.0; NB]; NB];
        flat.mass_columns::<NB>(theta, &q, &mut cols);
        for (c, col) in cols.iter().enumerate() {
            assert!(
                same_bits(col, &m.col_as_slice(c)[..NB]),
                "k = {k}, column {c}"
            );
        }
        let (mut a, mut b) = (vec![0.0; NB], vec![0.0; NB]);
        body.quadratic_velocity_forces(theta, theta_dot, &q, &qd, &mut a);
        flat.quadratic_velocity_forces::<NB>(rot(theta), theta_dot, &q, &qd, &mut b);
        assert!(same_bits(&a, &b), "k = {k}: {a:?} against {b:?}");
        body.elastic_forces(&q, &qd, &mut a[..k]);
        flat.elastic_forces::<NB>(&q, &qd, &mut b[..k]);
        assert!(same_bits(&a[..k], &b[..k]), "k = {k}");
        // the geometric stiffness, row-major, with the frame-acceleration cases and one node force
        // fewer than the body has cases (a missing force counts as zero)
        let g = body
            .geometric
            .as_ref()
            .expect("the test body has geometric stiffness");
        assert!(g.node_forces.len() >= 2, "k = {k}: node-force cases");
        let forces: Vec<f64> = (0..g.node_forces.len() - 1)
            .map(|i| 3.0 - 1.7 * i as f64)
            .collect();
        let accel = Vec2::new(120.0, -35.0);
        let mut kg = DMat::zeros(k, k);
        g.assemble(theta_dot, accel, &forces, &mut kg);
        let mut flat_kg = vec![f64::NAN; k * k];
        assert!(flat.geometric_stiffness(theta_dot, accel, &forces, &mut flat_kg));
        let rows: Vec<f64> = (0..k)
            .flat_map(|r| (0..k).map(move |c| (r, c)))
            .map(|(r, c)| kg[(r, c)])
            .collect();
        assert!(same_bits(&rows, &flat_kg), "k = {k}: geometric stiffness");
    }

    #[test]
    fn the_fixed_size_kernels_give_the_generic_values_bit_for_bit() {
        // a cantilever with a kink, so that every invariant has nonzero entries
        let beam = BeamModel::polyline(
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(0.02, 0.003),
                Vec2::new(0.045, -0.002),
            ],
            4,
            &[Section::rectangle(210e9, 7850.0, 0.004, 0.002)],
        )
        .unwrap();
        for modes in 1..=8 {
            let mut red = Reduction::new(&[0], &[], ModeSelection::Count(modes));
            // axial end loads at the tip and at the kink, for the geometric stiffness
            red.geometric = Some(vec![(8, Vec2::new(1.0, 0.0)), (4, Vec2::new(0.6, 0.8))]);
            let body = red.reduce("beam", &beam).unwrap();
            assert_eq!(body.mode_count(), modes);
            match body.mode_count() + 3 {
                4 => kernels_match::<4>(&body),
                5 => kernels_match::<5>(&body),
                6 => kernels_match::<6>(&body),
                7 => kernels_match::<7>(&body),
                8 => kernels_match::<8>(&body),
                9 => kernels_match::<9>(&body),
                10 => kernels_match::<10>(&body),
                11 => kernels_match::<11>(&body),
                nb => panic!("{nb} coordinates"),
            }
        }
    }
}
