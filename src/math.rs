//! Shared aliases and small numerical helpers used by every layer.

/// A planar vector, m (or whatever unit the caller documents).
pub type Vec2 = nalgebra::Vector2<f64>;
/// A 2x2 matrix (planar rotation, planar inertia blocks).
pub type Mat2 = nalgebra::Matrix2<f64>;
/// A dense, heap-allocated column-major matrix for the finite-element and Newton systems.
pub type DMat = faer::Mat<f64>;

/// Vacuum permeability mu_0, H/m (CODATA 2018 value, 1.25663706212e-6).
pub const MU0: f64 = 1.256_637_062_12e-6;

/// (sin x, cos x) by the `libm` crate (a port of musl's, error below 1 ulp), for the angles of the
/// kinematics: the same bits on every host, and no rounding-mode save and restore per call as in
/// glibc's `sincos` (which `f64::sin_cos` calls on Linux).
#[must_use]
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Planar rotation matrix A(theta) = [[cos, -sin], [sin, cos]].
#[must_use]
pub fn rot(theta: f64) -> Mat2 {
    let (s, c) = sin_cos(theta);
    Mat2::new(c, -s, s, c)
}

/// The planar "cross" operator: rotates a vector by +90 degrees, S v = (-v.y, v.x).
#[must_use]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// Planar scalar cross product a x b = a.x b.y - a.y b.x.
#[must_use]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_orthonormal_and_perp_is_quarter_turn() {
        let a = rot(0.7);
        let i = a.transpose() * a;
        assert!((i - Mat2::identity()).norm() < 1e-15);
        let v = Vec2::new(0.3, -1.2);
        assert!((rot(std::f64::consts::FRAC_PI_2) * v - perp(v)).norm() < 1e-15);
        assert!((cross(v, perp(v)) - v.norm_squared()).abs() < 1e-15);
    }
}
