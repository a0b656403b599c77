//! The planar Euler-Bernoulli beam element: Hermite cubic bending plus linear axial displacement,
//! consistent mass (no rotary inertia), in element-local coordinates, and the rotation to the body
//! frame. Local DOF order `[u1, v1, phi1, u2, v2, phi2]` (axial, transverse, slope at each end).
//!
//! Besides the classic stiffness `K_e` and mass `M_e`, the element provides the integrals the
//! floating-frame formulation needs: the skew mass `M_S = ∫ rho A N^T S N ds` (source of the Coriolis
//! invariant, S the quarter-turn), the geometric stiffness `K_g = ∫ N(s) H'^T H' ds` for an axial force
//! varying along the element, and consistent load vectors. All integrals use 4-point Gauss-Legendre
//! quadrature, exact for the polynomial degrees involved (at most 7).

use crate::math::{Mat2, Vec2};
use nalgebra::{SMatrix, SVector};

/// 6x6 element matrix, local or body frame.
pub type Mat6 = SMatrix<f64, 6, 6>;
/// Element vector of the 6 element DOFs.
pub type Vec6 = SVector<f64, 6>;

/// Cross-section and material of one beam element.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    /// Young's modulus E, Pa (steel 2.1e11, copper 1.1e11).
    #[serde(rename = "E")]
    pub youngs_modulus: f64,
    /// Density rho, kg/m^3 (steel 7850, copper 8900).
    #[serde(rename = "rho")]
    pub density: f64,
    /// Cross-section area A, m^2 (a 2 mm x 8 mm strip: 1.6e-5).
    #[serde(rename = "A")]
    pub area: f64,
    /// Second moment of area I about the bending axis, m^4 (2 mm x 8 mm strip bent flat: 5.3e-12).
    #[serde(rename = "I")]
    pub second_moment: f64,
}

impl Section {
    /// A solid rectangular section `width` x `height` (bending in the `height` direction), both m.
    #[must_use]
    pub fn rectangle(youngs_modulus: f64, density: f64, width: f64, height: f64) -> Self {
        Section {
            youngs_modulus,
            density,
            area: width * height,
            second_moment: width * height.powi(3) / 12.0,
        }
    }

    /// Mass per unit length rho A, kg/m.
    #[must_use]
    pub fn mass_per_length(&self) -> f64 {
        self.density * self.area
    }

    /// Axial stiffness E A, N.
    #[must_use]
    pub fn axial_stiffness(&self) -> f64 {
        self.youngs_modulus * self.area
    }

    /// Bending stiffness E I, N.m^2.
    #[must_use]
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.second_moment
    }

    /// True when all four properties are finite and strictly positive.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        [
            self.youngs_modulus,
            self.density,
            self.area,
            self.second_moment,
        ]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
    }
}

/// 4-point Gauss-Legendre points on [0, 1] and their weights.
const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Local field matrix N(xi) (2x6): local displacement (axial, transverse) at `xi = s/h` in [0, 1].
#[must_use]
pub fn shape(xi: f64, h: f64) -> SMatrix<f64, 2, 6> {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let mut n = SMatrix::<f64, 2, 6>::zeros();
    n[(0, 0)] = 1.0 - xi;
    n[(0, 3)] = xi;
    n[(1, 1)] = 1.0 - 3.0 * x2 + 2.0 * x3;
    n[(1, 2)] = h * (xi - 2.0 * x2 + x3);
    n[(1, 4)] = 3.0 * x2 - 2.0 * x3;
    n[(1, 5)] = h * (x3 - x2);
    n
}

/// Slope row H'(xi) = d v / d s (1x6, per metre of s) of the transverse field.
#[must_use]
fn slope_row(xi: f64, h: f64) -> SMatrix<f64, 1, 6> {
    let x2 = xi * xi;
    let mut b = SMatrix::<f64, 1, 6>::zeros();
    b[1] = (-6.0 * xi + 6.0 * x2) / h;
    b[2] = 1.0 - 4.0 * xi + 3.0 * x2;
    b[4] = (6.0 * xi - 6.0 * x2) / h;
    b[5] = 3.0 * x2 - 2.0 * xi;
    b
}

/// Local stiffness K_e (axial E A / h and Hermite bending E I / h^3 blocks), N/m, N, N.m.
#[must_use]
pub fn local_stiffness(sec: &Section, h: f64) -> Mat6 {
    let ea = sec.axial_stiffness() / h;
    let ei = sec.bending_stiffness() / (h * h * h);
    let mut k = Mat6::zeros();
    k[(0, 0)] = ea;
    k[(3, 3)] = ea;
    k[(0, 3)] = -ea;
    k[(3, 0)] = -ea;
    let b = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
    ];
    let idx = [1, 2, 4, 5];
    for (r, row) in b.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            k[(idx[r], idx[c])] = ei * v;
        }
    }
    k
}

/// Local consistent mass M_e = ∫ rho A N^T N ds (no rotary inertia), kg, kg.m, kg.m^2.
#[must_use]
pub fn local_mass(sec: &Section, h: f64) -> Mat6 {
    let mu = sec.mass_per_length();
    let mut m = Mat6::zeros();
    for &(xi, w) in &GAUSS4 {
        let n = shape(xi, h);
        m += n.transpose() * n * (mu * h * w);
    }
    m
}

/// Local skew mass M_S = ∫ rho A N^T S N ds with S the quarter-turn `[[0, -1], [1, 0]]`, kg (skew).
#[must_use]
pub fn local_skew_mass(sec: &Section, h: f64) -> Mat6 {
    let mu = sec.mass_per_length();
    let s = Mat2::new(0.0, -1.0, 1.0, 0.0);
    let mut m = Mat6::zeros();
    for &(xi, w) in &GAUSS4 {
        let n = shape(xi, h);
        m += n.transpose() * s * n * (mu * h * w);
    }
    m
}

/// Local geometric stiffness K_g = ∫ N(s) H'^T H' ds for the axial force (tension positive, N)
/// `axial_force(xi)` along the element, N/m.
#[must_use]
pub fn local_geometric_stiffness(h: f64, axial_force: impl Fn(f64) -> f64) -> Mat6 {
    let mut k = Mat6::zeros();
    for &(xi, w) in &GAUSS4 {
        let b = slope_row(xi, h);
        k += b.transpose() * b * (axial_force(xi) * h * w);
    }
    k
}

/// Local consistent load vector ∫ N^T w(xi) ds for a distributed load `w(xi)` (local axial,
/// transverse components, N/m); result in N and N.m.
#[must_use]
pub fn local_load(h: f64, w: impl Fn(f64) -> Vec2) -> Vec6 {
    let mut f = Vec6::zeros();
    for &(xi, wt) in &GAUSS4 {
        f += shape(xi, h).transpose() * w(xi) * (h * wt);
    }
    f
}

/// Local load vector of a uniform thermal curvature `kappa` (1/m, positive bends towards local +y):
/// the end moments E I kappa, N.m.
#[must_use]
pub fn local_thermal_load(sec: &Section, kappa: f64) -> Vec6 {
    let m = sec.bending_stiffness() * kappa;
    Vec6::new(0.0, 0.0, -m, 0.0, 0.0, m)
}

/// Rotation T (6x6) from body-frame element DOFs to local ones, d_local = T d_body, for an element
/// whose axis has direction (cos, sin) = `dir` in the body frame.
#[must_use]
pub fn local_from_body(dir: Vec2) -> Mat6 {
    let (c, s) = (dir.x, dir.y);
    let mut t = Mat6::zeros();
    for o in [0, 3] {
        t[(o, o)] = c;
        t[(o, o + 1)] = s;
        t[(o + 1, o)] = -s;
        t[(o + 1, o + 1)] = c;
        t[(o + 2, o + 2)] = 1.0;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sec() -> Section {
        Section::rectangle(2.0e11, 7850.0, 0.01, 0.004)
    }

    #[test]
    fn quadrature_mass_matches_textbook_coefficients() {
        let h = 0.05;
        let m = local_mass(&sec(), h);
        let mu = sec().mass_per_length();
        let tol = 1e-14 * mu * h;
        assert!((m[(1, 1)] - mu * h * 156.0 / 420.0).abs() < tol);
        assert!((m[(1, 5)] + mu * h * 13.0 * h / 420.0).abs() < tol);
        assert!((m[(0, 3)] - mu * h / 6.0).abs() < tol);
    }

    #[test]
    fn skew_mass_is_skew_and_geometric_stiffness_matches_constant_force_matrix() {
        let h = 0.05;
        let ms = local_skew_mass(&sec(), h);
        assert!((ms + ms.transpose()).norm() < 1e-15);
        let kg = local_geometric_stiffness(h, |_| 10.0);
        assert!((kg[(1, 1)] - 10.0 * 6.0 / (5.0 * h)).abs() < 1e-9);
        assert!((kg[(2, 2)] - 10.0 * 2.0 * h / 15.0).abs() < 1e-12);
        assert!((kg[(2, 5)] + 10.0 * h / 30.0).abs() < 1e-12);
    }
}
