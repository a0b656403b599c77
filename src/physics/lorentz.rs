//! The loop (Lorentz) repulsion on the moving contact arm, paper Eq. (16), F = ∫ J x B dV, with B from
//! the Biot-Savart law over the whole current path (DESIGN 5.3).
//!
//! Planar model: the conductors are straight filaments in the x-y plane, the currents flow in that plane,
//! so B has only a z component and the force is in-plane. The fixed part of the loop lies on the case;
//! the moving arm lies on its body and turns about its pivot by the contact angle theta_K
//! (counterclockwise positive: lay the geometry out so that opening is counterclockwise). An optional
//! bridge (the arc column, or the contact spot itself while closed) joins a fixed point to a point of the
//! arm, so the path stays closed at every angle.
//!
//! Regularization: each filament has the finite conductor radius a, and the kernel is the
//! Rosenhead-Moore cut-off kernel dB = mu0 I dl x r / (4 pi (|r|^2 + a^2)^(3/2)) (Rosenhead, Proc. R.
//! Soc. A 127, 1930; Moore, J. Fluid Mech. 54, 1972; the same kernel regularizes vortex filaments).
//! Integrated in closed form along a straight segment of length L with unit tangent t, for a field
//! point at along-axis coordinate s and signed distance h = t x (P - A) from the axis,
//!
//!   B_z = mu0 I / (4 pi) h / (h^2 + a^2) [ (L - s) / sqrt((L - s)^2 + c^2) + s / sqrt(s^2 + c^2) ],
//!   c^2 = h^2 + a^2,
//!
//! which is the textbook finite-wire formula mu0 I (cos alpha_1 - cos alpha_2) / (4 pi h) for a = 0.
//! It is finite everywhere (|B_z| <= mu0 I / (4 pi a) per segment, zero on the filament's own axis), so
//! touching or coincident segments exert finite forces; far from a filament the relative error against
//! the bare kernel is a^2 / h^2. The force is Eq. (16) for a filament: dF = I dl x B, integrated over
//! the arm by composite three-point Gauss-Legendre quadrature on equal sub-intervals of each segment.
//! Everything is per unit i^2 (the same current flows through the whole loop): multiply by i^2.
//!
//! B is the field of the whole path, the arm's own segments included (Eq. (16) takes the total B). A
//! straight arm exerts nothing on itself (its points lie on its own axis, where its field is zero); the
//! segments of a bent arm do act on one another, and Grassmann's force between parts of an open path
//! need not cancel, so a bent arm carries a small self-load: it belongs to the model of Eq. (16) as
//! written, not to the quadrature. The field is computed on the undeformed arm: the elastic deflection
//! of a flexible arm (a fraction of a mm against gaps of several mm) is not fed back into the geometry.

use crate::math::{MU0, Mat2, Vec2, cross, rot};
use std::f64::consts::PI;

/// A straight current filament from `a` to `b` (the current flows from `a` to `b`), both in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point, m.
    pub a: Vec2,
    /// End point, m.
    pub b: Vec2,
}

impl Segment {
    /// A filament from `a` to `b` (m).
    #[must_use]
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    /// Length, m.
    #[must_use]
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// The segment turned by `theta` (rad, counterclockwise) about `pivot` (m).
    #[must_use]
    pub fn rotated(&self, pivot: Vec2, theta: f64) -> Self {
        self.turned(pivot, &rot(theta))
    }

    /// The segment turned by the rotation matrix `r` about `pivot` (m).
    fn turned(&self, pivot: Vec2, r: &Mat2) -> Self {
        Self {
            a: pivot + r * (self.a - pivot),
            b: pivot + r * (self.b - pivot),
        }
    }
}

/// B_z per ampere, T/A, of the filament `seg` at the in-plane point `p` (m), with the Rosenhead-Moore
/// kernel of conductor radius `radius` (m; 0 gives the bare Biot-Savart law, singular on the axis
/// line). Positive along +z (right-hand rule). A zero-length segment has no field.
#[must_use]
pub fn field_z(seg: &Segment, p: Vec2, radius: f64) -> f64 {
    let d = seg.b - seg.a;
    let len = d.norm();
    if len == 0.0 {
        return 0.0;
    }
    let t = d / len;
    let r = p - seg.a;
    let s = r.dot(&t);
    let h = cross(t, r);
    let c2 = h * h + radius * radius;
    if c2 == 0.0 {
        return 0.0;
    }
    let u = len - s;
    MU0 / (4.0 * PI) * h / c2 * (u / (u * u + c2).sqrt() + s / (s * s + c2).sqrt())
}

/// Abscissae of the three-point Gauss-Legendre rule on [0, 1].
const GAUSS_X: [f64; 3] = [
    0.5 - 0.387_298_334_620_741_7,
    0.5,
    0.5 + 0.387_298_334_620_741_7,
];
/// Weights of the three-point Gauss-Legendre rule on [0, 1] (5/18, 8/18, 5/18).
const GAUSS_W: [f64; 3] = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];

/// Force per i^2, N/A^2, that the filaments `sources` exert on the filaments `targets` (both in the
/// same frame, m), with conductor radius `radius` (m) and `subdivisions` equal sub-intervals per target
/// segment, each integrated by three-point Gauss-Legendre. Used for checks and by [`LorentzLoop`].
#[must_use]
pub fn mutual_force(
    sources: &[Segment],
    targets: &[Segment],
    radius: f64,
    subdivisions: usize,
) -> Vec2 {
    let n = subdivisions.max(1);
    let mut f = Vec2::zeros();
    for tg in targets {
        let d = tg.b - tg.a;
        let dl = d / n as f64;
        for k in 0..n {
            for (x, w) in GAUSS_X.iter().zip(GAUSS_W) {
                let p = tg.a + dl * (k as f64 + x);
                let bz: f64 = sources.iter().map(|s| field_z(s, p, radius)).sum();
                // dF = I dl x B z_hat = I B_z (dl_y, -dl_x)
                f += Vec2::new(dl.y, -dl.x) * (w * bz);
            }
        }
    }
    f
}

/// The join between the fixed path and the arm (the arc column while arcing, the contact spot while
/// closed): a straight filament from a fixed point to a point of the arm, or the reverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bridge {
    /// End on the fixed contact, m, case frame.
    pub fixed_end: Vec2,
    /// End on the moving contact, m, case frame at theta_K = 0 (it turns with the arm).
    pub arm_end: Vec2,
    /// True when the current flows from the fixed contact into the arm.
    pub into_arm: bool,
}

/// The conductor path of one pole.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopGeometry {
    /// Fixed filaments on the case (terminal, fixed contact loop), m, case frame, in current direction.
    pub fixed: Vec<Segment>,
    /// Filaments of the moving contact arm, m, case frame at theta_K = 0, in current direction.
    pub arm: Vec<Segment>,
    /// Pivot of the arm, m, case frame.
    pub pivot: Vec2,
    /// Optional join between fixed path and arm (no force on it is counted: it is not on the arm).
    pub bridge: Option<Bridge>,
    /// Conductor radius a of the regularized kernel, m (typical: half the bar thickness, 1...2 mm).
    pub radius: f64,
    /// Equal sub-intervals per arm segment, each with three Gauss points (typical 8...32).
    pub subdivisions: usize,
}

/// Why a loop or a table cannot be built or evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum LorentzError {
    /// The conductor radius is not positive and finite, m.
    BadRadius(f64),
    /// The arm has no segments.
    EmptyArm,
    /// A segment has zero length or non-finite ends.
    BadSegment {
        /// True for an arm segment, false for a fixed one.
        arm: bool,
        /// Index of the segment in its list.
        index: usize,
    },
    /// The pivot or the bridge has non-finite coordinates.
    BadPoint,
    /// Zero sub-intervals per segment.
    NoSubdivisions,
    /// The table range or the number of points is unusable (needs theta_max > 0, >= 5 points).
    BadTable {
        /// Requested upper end of the table, rad.
        theta_max: f64,
        /// Requested number of grid points.
        points: usize,
    },
    /// The output slice for the distributed load has the wrong length.
    OutputLength {
        /// Number of quadrature points of the arm.
        expected: usize,
        /// Length of the slice passed.
        got: usize,
    },
}

impl std::fmt::Display for LorentzError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadRadius(a) => write!(f, "lorentz: conductor radius {a} m is not positive"),
            Self::EmptyArm => write!(f, "lorentz: the moving arm has no segments"),
            Self::BadSegment { arm, index } => write!(
                f,
                "lorentz: {} segment {index} has zero length or non-finite ends",
                if *arm { "arm" } else { "fixed" }
            ),
            Self::BadPoint => write!(f, "lorentz: pivot or bridge is not finite"),
            Self::NoSubdivisions => write!(f, "lorentz: zero sub-intervals per segment"),
            Self::BadTable {
                theta_max: t,
                points: n,
            } => write!(
                f,
                "lorentz: table over 0..{t} rad with {n} points (needs > 0 rad, >= 5 points)"
            ),
            Self::OutputLength {
                expected: e,
                got: g,
            } => {
                write!(f, "lorentz: load slice has {g} entries, {e} expected")
            }
        }
    }
}

/// Resultant loop force and torque on the arm, per unit i^2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LorentzLoad {
    /// Resultant force on the arm, N/A^2, case frame.
    pub force: Vec2,
    /// Torque about the pivot (+z, counterclockwise = opening), N m/A^2.
    pub torque: f64,
}

/// The distributed load at one quadrature point of the arm, per unit i^2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadPoint {
    /// Position of the point in the arm's body frame: case frame at theta_K = 0, relative to the pivot, m.
    pub body_position: Vec2,
    /// Quadrature weight: the length of arm the point stands for, m.
    pub weight: f64,
    /// Load per unit length, N/(m A^2), case frame.
    pub q: Vec2,
    /// The same load in the arm's body frame, rot(-theta_K) q, N/(m A^2).
    pub q_body: Vec2,
}

/// One quadrature point of the arm, precomputed in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    /// Position relative to the pivot, m, body frame.
    x: Vec2,
    /// dl / ds times the weight: the oriented length element, m, body frame.
    dl: Vec2,
}

/// A validated conductor path with its quadrature points, ready for direct evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct LorentzLoop {
    geom: LoopGeometry,
    nodes: Vec<Node>,
}

fn finite(v: Vec2) -> bool {
    v.x.is_finite() && v.y.is_finite()
}

fn check_segments(segs: &[Segment], arm: bool) -> Result<(), LorentzError> {
    for (k, s) in segs.iter().enumerate() {
        if !(finite(s.a) && finite(s.b)) || s.length() == 0.0 {
            return Err(LorentzError::BadSegment { arm, index: k });
        }
    }
    Ok(())
}

impl LorentzLoop {
    /// Validates the geometry and lays out the quadrature points (allocates once).
    ///
    /// # Errors
    /// [`LorentzError`] for a non-positive radius, an empty arm, a degenerate segment, a non-finite
    /// pivot or bridge, or zero sub-intervals.
    pub fn new(geom: LoopGeometry) -> Result<Self, LorentzError> {
        if !(geom.radius.is_finite() && geom.radius > 0.0) {
            return Err(LorentzError::BadRadius(geom.radius));
        }
        if geom.arm.is_empty() {
            return Err(LorentzError::EmptyArm);
        }
        if geom.subdivisions == 0 {
            return Err(LorentzError::NoSubdivisions);
        }
        check_segments(&geom.fixed, false)?;
        check_segments(&geom.arm, true)?;
        let bridge_ok = geom
            .bridge
            .is_none_or(|b| finite(b.fixed_end) && finite(b.arm_end));
        if !finite(geom.pivot) || !bridge_ok {
            return Err(LorentzError::BadPoint);
        }
        let n = geom.subdivisions;
        let mut nodes = Vec::with_capacity(geom.arm.len() * n * 3);
        for s in &geom.arm {
            let dl = (s.b - s.a) / n as f64;
            for k in 0..n {
                for (x, w) in GAUSS_X.iter().zip(GAUSS_W) {
                    nodes.push(Node {
                        x: s.a + dl * (k as f64 + x) - geom.pivot,
                        dl: dl * w,
                    });
                }
            }
        }
        Ok(Self { geom, nodes })
    }

    /// The geometry this loop was built from.
    #[must_use]
    pub fn geometry(&self) -> &LoopGeometry {
        &self.geom
    }

    /// Number of quadrature points on the arm (the length [`Self::distributed_load`] wants).
    #[must_use]
    pub fn load_points(&self) -> usize {
        self.nodes.len()
    }

    /// B_z per ampere, T/A, of the whole loop (fixed path, bridge, arm at `theta` rad) at `p` (m, case
    /// frame). Allocation-free.
    #[must_use]
    pub fn field_at(&self, theta: f64, p: Vec2) -> f64 {
        self.field_turned(&rot(theta), p)
    }

    /// [`Self::field_at`] with the arm's rotation matrix A(theta_K) already formed.
    fn field_turned(&self, r: &Mat2, p: Vec2) -> f64 {
        let g = &self.geom;
        let a = g.radius;
        let mut bz: f64 = g.fixed.iter().map(|s| field_z(s, p, a)).sum();
        bz += g
            .arm
            .iter()
            .map(|s| field_z(&s.turned(g.pivot, r), p, a))
            .sum::<f64>();
        if let Some(b) = g.bridge {
            let moving = g.pivot + r * (b.arm_end - g.pivot);
            let seg = if b.into_arm {
                Segment::new(b.fixed_end, moving)
            } else {
                Segment::new(moving, b.fixed_end)
            };
            bz += field_z(&seg, p, a);
        }
        bz
    }

    /// Resultant force and torque about the pivot on the arm at contact angle `theta` (rad), per unit
    /// i^2, by Eq. (16) with B of the whole loop. Allocation-free; cost ~ points x segments.
    #[must_use]
    pub fn load(&self, theta: f64) -> LorentzLoad {
        self.accumulate(theta, |_, _| {})
    }

    /// Like [`Self::load`], and writes the distributed load at every quadrature point into `out`
    /// (length [`Self::load_points`]) for projection onto the modes of a flexible arm:
    /// the generalized force of mode phi is sum_k weight_k phi(body_position_k) . q_body_k.
    ///
    /// # Errors
    /// [`LorentzError::OutputLength`] when `out` has the wrong length.
    pub fn distributed_load(
        &self,
        theta: f64,
        out: &mut [LoadPoint],
    ) -> Result<LorentzLoad, LorentzError> {
        if out.len() != self.nodes.len() {
            return Err(LorentzError::OutputLength {
                expected: self.nodes.len(),
                got: out.len(),
            });
        }
        let back = rot(-theta);
        Ok(self.accumulate(theta, |k, p| {
            let node = &self.nodes[k];
            let w = node.dl.norm();
            out[k] = LoadPoint {
                body_position: node.x,
                weight: w,
                q: p / w,
                q_body: back * p / w,
            };
        }))
    }

    /// Sums the point forces; `each(k, dF)` sees the force of quadrature point k, N/A^2.
    fn accumulate(&self, theta: f64, mut each: impl FnMut(usize, Vec2)) -> LorentzLoad {
        let r = rot(theta);
        let mut force = Vec2::zeros();
        let mut torque = 0.0;
        for (k, node) in self.nodes.iter().enumerate() {
            let x = r * node.x;
            let dl = r * node.dl;
            let bz = self.field_turned(&r, self.geom.pivot + x);
            let df = Vec2::new(dl.y, -dl.x) * bz;
            force += df;
            torque += cross(x, df);
            each(k, df);
        }
        LorentzLoad { force, torque }
    }
}

/// Torque and force per i^2 and their angle derivatives at one contact angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LorentzSample {
    /// Torque about the pivot, N m/A^2 (counterclockwise = opening).
    pub torque: f64,
    /// Resultant force on the arm, N/A^2, case frame.
    pub force: Vec2,
    /// d torque / d theta_K, N m/(A^2 rad).
    pub dtorque: f64,
    /// d force / d theta_K, N/(A^2 rad).
    pub dforce: Vec2,
}

/// [`LorentzLoop::load`] tabulated on a uniform grid 0..theta_max once, then interpolated by cubic
/// Hermite polynomials whose slopes are fourth-order finite differences of the tabulated values
/// (central inside, one-sided at the ends): O(h^4) values, O(h^3) derivatives, C1 in theta_K.
/// Outside [0, theta_max] the end values are held and the derivatives are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct LorentzTable {
    theta_max: f64,
    step: f64,
    /// Per grid point: torque, force x, force y (values), N m/A^2 and N/A^2.
    values: Vec<[f64; 3]>,
    /// Per grid point: the three slopes d/dtheta.
    slopes: Vec<[f64; 3]>,
}

impl LorentzTable {
    /// Tabulates `lp` at `points` equally spaced angles from 0 to `theta_max` (rad).
    ///
    /// # Errors
    /// [`LorentzError::BadTable`] unless theta_max is positive and finite and points >= 5.
    pub fn new(lp: &LorentzLoop, theta_max: f64, points: usize) -> Result<Self, LorentzError> {
        if !(theta_max.is_finite() && theta_max > 0.0) || points < 5 {
            return Err(LorentzError::BadTable { theta_max, points });
        }
        let step = theta_max / (points - 1) as f64;
        let values: Vec<[f64; 3]> = (0..points)
            .map(|k| {
                let l = lp.load(step * k as f64);
                [l.torque, l.force.x, l.force.y]
            })
            .collect();
        let n = points - 1;
        let slopes = (0..points)
            .map(|k| {
                // five-point stencils, exact for quartics: central, or shifted to stay in the table
                let (j0, c): (usize, [f64; 5]) = match k {
                    0 => (0, [-25.0, 48.0, -36.0, 16.0, -3.0]),
                    1 => (0, [-3.0, -10.0, 18.0, -6.0, 1.0]),
                    _ if k == n - 1 => (n - 4, [-1.0, 6.0, -18.0, 10.0, 3.0]),
                    _ if k == n => (n - 4, [3.0, -16.0, 36.0, -48.0, 25.0]),
                    _ => (k - 2, [1.0, -8.0, 0.0, 8.0, -1.0]),
                };
                let mut d = [0.0; 3];
                for (m, cm) in c.iter().enumerate() {
                    for (dq, vq) in d.iter_mut().zip(values[j0 + m]) {
                        *dq += cm * vq / (12.0 * step);
                    }
                }
                d
            })
            .collect();
        Ok(Self {
            theta_max,
            step,
            values,
            slopes,
        })
    }

    /// Upper end of the table, rad.
    #[must_use]
    pub fn theta_max(&self) -> f64 {
        self.theta_max
    }

    /// Torque, force and their derivatives per i^2 at `theta` (rad). Allocation-free, O(1).
    #[must_use]
    pub fn at(&self, theta: f64) -> LorentzSample {
        let last = self.values.len() - 1;
        let (k, u, inside) = if theta.is_nan() || theta <= 0.0 {
            (0, 0.0, false)
        } else if theta >= self.theta_max {
            (last - 1, 1.0, false)
        } else {
            let x = theta / self.step;
            let k = (x.floor() as usize).min(last - 1);
            (k, x - k as f64, true)
        };
        let h = self.step;
        // cubic Hermite basis on [0, 1] and its derivative
        let (u2, u3) = (u * u, u * u * u);
        let b = [
            2.0 * u3 - 3.0 * u2 + 1.0,
            u3 - 2.0 * u2 + u,
            -2.0 * u3 + 3.0 * u2,
            u3 - u2,
        ];
        let db = [
            6.0 * u2 - 6.0 * u,
            3.0 * u2 - 4.0 * u + 1.0,
            -6.0 * u2 + 6.0 * u,
            3.0 * u2 - 2.0 * u,
        ];
        let (v0, v1, m0, m1) = (
            self.values[k],
            self.values[k + 1],
            self.slopes[k],
            self.slopes[k + 1],
        );
        let mut val = [0.0; 3];
        let mut der = [0.0; 3];
        for q in 0..3 {
            val[q] = b[0] * v0[q] + b[1] * h * m0[q] + b[2] * v1[q] + b[3] * h * m1[q];
            der[q] = (db[0] * v0[q] + db[1] * h * m0[q] + db[2] * v1[q] + db[3] * h * m1[q]) / h;
        }
        if !inside {
            der = [0.0; 3];
        }
        LorentzSample {
            torque: val[0],
            force: Vec2::new(val[1], val[2]),
            dtorque: der[0],
            dforce: Vec2::new(der[1], der[2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    /// The classic blow-open hairpin: the fixed leg runs under the arm at a distance `g` with the
    /// current towards the contact, rises to the fixed contact, and the arm carries it back to the pivot.
    fn hairpin() -> LoopGeometry {
        let (l, g) = (0.05, 0.008);
        LoopGeometry {
            fixed: vec![
                Segment::new(v(-0.02, -g), v(l, -g)),
                Segment::new(v(l, -g), v(l, -0.002)),
            ],
            arm: vec![Segment::new(v(l, 0.0), v(0.0, 0.0))],
            pivot: v(0.0, 0.0),
            bridge: Some(Bridge {
                fixed_end: v(l, -0.002),
                arm_end: v(l, 0.0),
                into_arm: true,
            }),
            radius: 1.5e-3,
            subdivisions: 16,
        }
    }

    #[test]
    fn long_parallel_filaments_match_mu0_i2_over_2_pi_d() {
        // DESIGN 7.1: F/L = mu0 i^2 / (2 pi d). Source 2 km, target 1 m at its middle, d = 10 mm,
        // a = 1 um: the end effects (d / 1 km)^2 and the kernel error (a / d)^2 are both ~1e-8.
        let d = 0.01;
        let src = [Segment::new(v(-1000.0, 0.0), v(1000.0, 0.0))];
        let same = [Segment::new(v(-0.5, d), v(0.5, d))];
        let anti = [Segment::new(v(0.5, d), v(-0.5, d))];
        let exact = MU0 / (2.0 * PI * d);
        let f = mutual_force(&src, &same, 1e-6, 4);
        // parallel currents attract: the force on the upper filament points down (-y)
        assert!((f.y + exact).abs() < 1e-4 * exact, "{} vs {}", f.y, -exact);
        assert!(f.x.abs() < 1e-12 * exact);
        let f = mutual_force(&src, &anti, 1e-6, 4);
        // antiparallel currents repel
        assert!((f.y - exact).abs() < 1e-4 * exact, "{} vs {exact}", f.y);
    }

    #[test]
    fn finite_segment_field_matches_the_closed_form() {
        // B = mu0 I (cos a1 - cos a2) / (4 pi h) with a1, a2 the angles at the two ends
        let seg = Segment::new(v(-0.01, 0.0), v(0.03, 0.0));
        for p in [
            v(0.0, 0.005),
            v(0.05, -0.02),
            v(-0.04, 0.001),
            v(0.01, -0.3),
        ] {
            let ra = p - seg.a;
            let rb = p - seg.b;
            let cos1 = ra.x / ra.norm();
            let cos2 = rb.x / rb.norm();
            let exact = MU0 / (4.0 * PI * p.y) * (cos1 - cos2);
            let got = field_z(&seg, p, 1e-9);
            assert!(
                (got - exact).abs() < 1e-9 * exact.abs(),
                "{p:?}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn regularized_field_is_the_integral_of_the_rosenhead_moore_kernel() {
        // midpoint rule with 2e5 points of mu0 / (4 pi) t x r / (|r|^2 + a^2)^(3/2), a comparable to h
        let seg = Segment::new(v(0.0, 0.0), v(0.02, 0.01));
        let a = 2e-3;
        let t = (seg.b - seg.a) / seg.length();
        for p in [v(0.01, 0.006), v(0.0, 0.0), v(0.03, 0.0), v(0.011, 0.0045)] {
            let n = 200_000;
            let ds = seg.length() / f64::from(n);
            let mut sum = 0.0;
            for k in 0..n {
                let x = seg.a + t * (ds * (f64::from(k) + 0.5));
                let r = p - x;
                sum += cross(t, r) / (r.norm_squared() + a * a).powf(1.5) * ds;
            }
            let quad = MU0 / (4.0 * PI) * sum;
            let got = field_z(&seg, p, a);
            assert!(
                (got - quad).abs() < 1e-8 * MU0 / (4.0 * PI * a),
                "{p:?}: {got} vs {quad}"
            );
        }
    }

    #[test]
    fn regularization_keeps_touching_and_coincident_segments_finite() {
        let a = 1e-3;
        let bound = MU0 / (4.0 * PI * a);
        let s = Segment::new(v(0.0, 0.0), v(0.01, 0.0));
        // on the filament, at its ends, just off its axis: finite and under the kernel's bound
        for p in [
            v(0.005, 0.0),
            v(0.0, 0.0),
            v(0.01, 0.0),
            v(0.005, 1e-9),
            v(0.005, a),
        ] {
            let b = field_z(&s, p, a);
            assert!(b.is_finite() && b.abs() <= bound, "{p:?}: {b}");
        }
        // coincident segments: zero (on-axis); an L corner and a crossing: finite, bounded
        let coincident = mutual_force(&[s], &[s], a, 8);
        assert_eq!(coincident, Vec2::zeros());
        let corner = [Segment::new(v(0.01, 0.0), v(0.01, 0.01))];
        let cross_seg = [Segment::new(v(0.005, -0.005), v(0.005, 0.005))];
        for tg in [&corner, &cross_seg] {
            let f = mutual_force(&[s], tg, a, 8);
            assert!(f.norm().is_finite() && f.norm() <= bound * 0.01, "{f:?}");
            assert!(f.norm() > 0.0);
        }
    }

    #[test]
    fn closed_loops_obey_action_equals_reaction() {
        // Grassmann's force between two closed loops is antisymmetric, with the regularized kernel too
        // (the term dl1 (dl2 . r) is an exact differential around the target loop).
        let poly = |pts: &[Vec2]| -> Vec<Segment> {
            (0..pts.len())
                .map(|k| Segment::new(pts[k], pts[(k + 1) % pts.len()]))
                .collect()
        };
        let pairs = [
            (
                poly(&[v(0.0, 0.0), v(0.03, 0.0), v(0.03, 0.02), v(0.0, 0.02)]),
                poly(&[v(0.01, 0.025), v(0.04, 0.03), v(0.02, 0.05)]),
            ),
            (
                poly(&[v(0.0, 0.0), v(0.05, 0.0), v(0.05, 0.004), v(0.0, 0.004)]),
                poly(&[v(0.0, 0.008), v(0.0, 0.012), v(0.05, 0.012), v(0.05, 0.008)]),
            ),
        ];
        for (la, lb) in &pairs {
            let ab = mutual_force(la, lb, 1e-3, 64);
            let ba = mutual_force(lb, la, 1e-3, 64);
            assert!(ab.norm() > 0.0);
            assert!((ab + ba).norm() < 1e-6 * ab.norm(), "{ab:?} vs {ba:?}");
        }
    }

    #[test]
    fn hairpin_pushes_the_arm_open_and_the_torque_falls_as_it_opens() {
        // With the arc bridge the column's own push on the arm tip flattens the torque near 0.55 rad in
        // this geometry (measured minimum about 0.58 rad); without it the fall is monotone further out.
        let bare = LoopGeometry {
            bridge: None,
            ..hairpin()
        };
        for (geom, range) in [(hairpin(), 25), (bare, 40)] {
            let lp = LorentzLoop::new(geom).unwrap();
            let mut last = f64::INFINITY;
            for k in 0..=range {
                let theta = 0.02 * f64::from(k);
                let l = lp.load(theta);
                assert!(l.torque > 0.0, "theta {theta}: {}", l.torque);
                assert!(l.torque < last, "theta {theta}: {} !< {last}", l.torque);
                assert!(
                    l.force.y > 0.0,
                    "theta {theta}: the arm is pushed away from the leg"
                );
                last = l.torque;
            }
        }
        // F/L = mu0 i^2 / (2 pi g) over the 50 mm arm at g = 8 mm is 500 N at 20 kA: the closed-loop
        // push must be of that order
        let l = LorentzLoop::new(hairpin()).unwrap().load(0.0);
        let f20k = l.force.y * 20e3_f64.powi(2);
        assert!(f20k > 250.0 && f20k < 1000.0, "{f20k} N");
    }

    #[test]
    fn distributed_load_sums_to_the_resultant() {
        let lp = LorentzLoop::new(hairpin()).unwrap();
        let mut out = vec![LoadPoint::default(); lp.load_points()];
        let theta = 0.17;
        let l = lp.distributed_load(theta, &mut out).unwrap();
        let mut f = Vec2::zeros();
        let mut t = 0.0;
        for p in &out {
            f += p.q * p.weight;
            t += cross(rot(theta) * p.body_position, p.q) * p.weight;
            assert!((rot(theta) * p.q_body - p.q).norm() < 1e-15 * p.q.norm().max(1e-300));
        }
        assert!((f - l.force).norm() < 1e-12 * l.force.norm());
        assert!((t - l.torque).abs() < 1e-12 * l.torque.abs());
        assert_eq!(l, lp.load(theta));
        let mut short = vec![LoadPoint::default(); 3];
        assert!(matches!(
            lp.distributed_load(theta, &mut short),
            Err(LorentzError::OutputLength { got: 3, .. })
        ));
    }

    #[test]
    fn table_interpolates_direct_evaluation_to_1e6() {
        let lp = LorentzLoop::new(hairpin()).unwrap();
        let table = LorentzTable::new(&lp, 0.6, 121).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..97 {
            // off-grid angles: the table step is 0.005 rad
            let theta = 0.6 * (f64::from(k) + 0.37) / 97.0;
            let direct = lp.load(theta);
            let s = table.at(theta);
            worst = worst.max((s.torque - direct.torque).abs() / direct.torque.abs());
            assert!(
                (s.force - direct.force).norm() < 1e-6 * direct.force.norm(),
                "{theta}"
            );
            // derivative against a central difference of the direct evaluation
            let e = 1e-5;
            let fd = (lp.load(theta + e).torque - lp.load(theta - e).torque) / (2.0 * e);
            assert!(
                (s.dtorque - fd).abs() < 1e-4 * fd.abs(),
                "{theta}: {} vs {fd}",
                s.dtorque
            );
        }
        assert!(worst < 1e-6, "worst relative torque error {worst}");
        // on the grid and held outside it
        assert!((table.at(0.3).torque - lp.load(0.3).torque).abs() < 1e-14);
        assert_eq!(table.at(-0.1).torque, table.at(0.0).torque);
        assert_eq!(table.at(0.7).dtorque, 0.0);
    }

    #[test]
    fn bad_geometry_is_rejected() {
        let mut g = hairpin();
        g.radius = 0.0;
        assert_eq!(
            LorentzLoop::new(g).unwrap_err(),
            LorentzError::BadRadius(0.0)
        );
        let mut g = hairpin();
        g.arm.push(Segment::new(v(0.0, 0.0), v(0.0, 0.0)));
        assert_eq!(
            LorentzLoop::new(g).unwrap_err(),
            LorentzError::BadSegment {
                arm: true,
                index: 1
            }
        );
        let lp = LorentzLoop::new(hairpin()).unwrap();
        assert!(LorentzTable::new(&lp, 0.5, 4).is_err());
    }
}
