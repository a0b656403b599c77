//! Integrator settings and the generalized-alpha coefficients (Chung & Hulbert 1993, J. Appl. Mech.
//! 60:371; Arnold & Bruls 2007, Multibody Syst. Dyn. 18:185): alpha_m = (2 rho - 1)/(rho + 1),
//! alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4.

use serde::{Deserialize, Serialize};

/// When the Newton matrix is rebuilt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum JacobianStrategy {
    /// Keep the factorized matrix across iterations and steps; rebuild when the contraction of the
    /// Newton corrections exceeds 0.01 (for the next step), when Newton converges slowly or fails,
    /// or when the step size changed by more than a factor `jacobian_h_ratio`.
    #[default]
    Reuse,
    /// Rebuild and refactor in every Newton iteration (full Newton; reference for benchmarks).
    RefreshEveryIteration,
}

/// Integrator settings (all optional in model files; defaults in [`Settings::default`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Spectral radius at infinity rho_inf in [0, 1] (1: no numerical damping), default 0.8.
    pub rho_inf: f64,
    /// Relative tolerance of the local error, default 1e-6.
    pub rtol: f64,
    /// Absolute tolerance on positions, m, default 1e-8 (and on angles, rad, without
    /// [`Settings::scaled_angles`]).
    pub atol_q: f64,
    /// Absolute tolerance on velocities in the Newton test (not in the error estimate), m/s, default
    /// 1e-6 (and on angular velocities, rad/s, without [`Settings::scaled_angles`]).
    pub atol_v: f64,
    /// First step size, and the largest step after an event (restart), s, default 1e-5.
    pub h_init: f64,
    /// Smallest step size before giving up, s, default 1e-14.
    pub h_min: f64,
    /// Largest step size, s, default 1e-2.
    pub h_max: f64,
    /// Newton stops when the weighted RMS of the position correction is below this (in units of the
    /// error tolerance), or when the remaining error estimated from the convergence rate is below a
    /// tenth of it, default 1e-3.
    pub newton_tol: f64,
    /// ... and the scaled constraint residual max |Psi_i| / scale_i is below this, default 1e-12.
    pub phi_tol: f64,
    /// Newton iterations per attempt, default 8.
    pub max_newton: usize,
    /// Event location accuracy in time, s, default 1e-10.
    pub event_tol: f64,
    /// Newton matrix strategy.
    pub jacobian: JacobianStrategy,
    /// Rebuild the reused matrix when the step size differs from the one it was built with by more
    /// than this factor, default 1.15. The stiff contact and modal rows scale with h^2, so a matrix
    /// kept across a change of 20-30 % (the landing rule's k -> k + 1) contracts slowly and costs more
    /// iterations than a rebuild. Measured against the former default 3 (callgrind instructions,
    /// docs/mbd-benchmarks.md, Session 11): the breaker's 1.2 Ii trip 0.92 x flexible, 0.97 x rigid;
    /// the flexible slider-crank 0.92 x; slider-crank 0.98 x; Andrews 1.00 x (worst error 5.9e-8
    /// instead of 3.4e-7); the quasi-static latch creep 139 instead of 187 builds.
    pub jacobian_h_ratio: f64,
    /// Where the step size grew past `jacobian_h_ratio` from the one the reused matrix was built
    /// for, assemble the matrix for the new step size from the mass, damping and stiffness parts
    /// of its last build from evaluated Jacobians ([`crate::mbd::MatrixParts`]) and factor it,
    /// instead of evaluating the Jacobians again at the present iterate, default false. The matrix
    /// is then exact in the step size and as old in the positions as the reused one was; a slow
    /// contraction rebuilds it from evaluated Jacobians, as a reused matrix's does. RADAU5 keeps
    /// its Jacobian across step-size changes alike and only decomposes again (Hairer & Wanner,
    /// Solving ODEs II, IV.8). A step that shrank (after a rejected step, or to land on the end
    /// time) gets a matrix from evaluated Jacobians either way: rescaling there too cost more
    /// iterations than it saved. Measured (docs/mbd-benchmarks.md, Session 36): the breaker's
    /// flexible 1.2 Ii trip 0.956 x the instructions, rigid 0.991 x (its model file sets it); the
    /// engine's benchmark models take 1.00 to 1.10 x the Newton iterations with it
    /// (tests/mbd_jacobian_rescale.rs), which is why it is not the default.
    pub jacobian_rescale: bool,
    /// Use the local error estimate to adapt the step (false: constant step `h_init`, cut by 4 when
    /// Newton fails and doubled back to `h_init` after each accepted step), default true.
    pub error_control: bool,
    /// After every accepted step, project the velocities onto the velocity constraints
    /// Psi_q v + Psi_t = 0 (mass-weighted; one extra factorization per step), default false.
    pub project_velocities: bool,
    /// Weigh the error of a body's angle by the displacement it causes at the body's radius r (the
    /// farthest marker or mesh node from the body frame's origin, at least 1 mm): the weight is
    /// atol_q / r + rtol rad instead of atol_q + rtol |theta|, default true. Without it an angle
    /// near zero gets the tolerance of a length (1e-9 rad moves a 10 mm lever's end by 1e-11 m, a
    /// hundred times less than `atol_q` allows a position), an angle near pi one three times
    /// looser than rtol, and the weight depends on where the model file put the angle's zero.
    /// Measured on the breaker (docs/mbd-benchmarks.md, Session 24): 0.66 x the steps and 0.80 x
    /// the instructions of the 1.2 Ii trip, with the contact angle as far from an rtol 1e-8
    /// reference as before; the latch release, located on the latch tip's position, 58 to 170 ns
    /// from it instead of 11 to 29 ns.
    ///
    /// The Newton test weighs the angle's rate alike, by the velocity it causes at r: atol_v / r +
    /// rtol |omega| rad/s instead of atol_v + rtol |omega| (session 26). With atol_v on the rates,
    /// an angle's rate was the largest term of the first correction's norm in 1282 of the 1336
    /// converged step attempts of the 1.2 Ii trip that took two corrections or more. Measured on
    /// the breaker (docs/mbd-benchmarks.md, Session 26): 0.885 x the Newton iterations and 0.912 x
    /// the instructions of the flexible 1.2 Ii trip, 0.825 x and 0.861 x rigid, with the contact
    /// angle about as far from an rtol 1e-8 reference as before.
    pub scaled_angles: bool,
    /// Keep the multipliers' term d(Psi_q^T lambda)/dq / beta' in the Newton matrix, default true.
    /// false leaves it out: the matrix is then an approximation of the iteration's Jacobian, as
    /// the reused matrix already is, and Newton converges to the same solution within its
    /// tolerance, only more slowly where the term matters. Against the mass term it weighs about
    /// beta h^2 lambda / (m r) for a row carrying a force lambda on a body of mass m at a lever r
    /// (an angle's row: its inertia m r^2 against lambda r): 1.8e-4 for the breaker's most loaded
    /// link at a 10 us step (133 N, 1.5 g, 15 mm), 0.018 at its longest step of 100 us. Leaving it
    /// out also spares the rows' Hessians at every rebuild (`docs/mbd-benchmarks.md`, Session 32).
    pub constraint_hessian: bool,
    /// Go on without a restart after a smooth event ([`crate::mbd::EventResponse::smooth`]: a
    /// compliant contact's gap closing or opening, a rounded face end), default true: its forces
    /// are continuous there, so the step to the located time is an ordinary step and the step
    /// history, accelerations and Newton matrix stay valid. false restarts after every event
    /// (consistent accelerations, a~ = a, no step history, h <= h_init), as before session 33.
    /// Measured on the breaker (docs/mbd-benchmarks.md, Session 33): 30 of the 48 events of the
    /// flexible 1.2 Ii trip were smooth (18 of 36 once its file no longer located the openings of
    /// ten contacts, `opening_event`), and it took 0.961 x the instructions, with the contact
    /// angle of the open-loop trips as close to rtol 1e-8 references as with the restarts or
    /// closer. A falling ball's compliant contact (tests/mbd_impact.rs) comes out as accurate
    /// either way; the latch hopping on its flank after a trip is resolved no better either way
    /// at the breaker's tolerances (rms 0.49 against 0.36 deg from a tight run).
    pub smooth_events: bool,
    /// Locate the events whose functions are gaps or face coordinates
    /// ([`crate::mbd::MbsProblem::event_on_interpolant`]) on the step's interpolant, as DESIGN
    /// section 6 has it, default true: positions cubic Hermite from both ends of the step,
    /// velocities their derivative; the step is then taken once to the crossing found there.
    /// false locates every event with steps (each iterate a step of that size from the start of
    /// the step, about five per event). A resting stop's lift-off is located with steps either
    /// way. An impact on a free stop is located on the interpolant first and, where the step to
    /// that crossing ends farther than `event_tol` from the step's own crossing, again with steps
    /// from there ([`crate::mbd::Stats::stop_refinements`]): the impact's place moves the motion
    /// after it, and the interpolant's crossing lay up to 6.2e-7 s off on a flexible frame
    /// rebounding on a stop.
    /// Measured on the breaker (docs/mbd-benchmarks.md, Session 34): the flexible 1.2 Ii trip
    /// 0.929 x session 33's instructions (2343 instead of 2530 Newton iterations), the same events
    /// in the same order as located with steps.
    pub interpolant_location: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            rho_inf: 0.8,
            rtol: 1e-6,
            atol_q: 1e-8,
            atol_v: 1e-6,
            h_init: 1e-5,
            h_min: 1e-14,
            h_max: 1e-2,
            newton_tol: 1e-3,
            phi_tol: 1e-12,
            max_newton: 8,
            event_tol: 1e-10,
            jacobian: JacobianStrategy::Reuse,
            jacobian_h_ratio: 1.15,
            jacobian_rescale: false,
            error_control: true,
            project_velocities: false,
            scaled_angles: true,
            constraint_hessian: true,
            smooth_events: true,
            interpolant_location: true,
        }
    }
}

/// The generalized-alpha coefficients derived from rho_inf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// alpha_m.
    pub alpha_m: f64,
    /// alpha_f.
    pub alpha_f: f64,
    /// gamma.
    pub gamma: f64,
    /// beta.
    pub beta: f64,
}

impl Coefficients {
    /// Chung-Hulbert coefficients for spectral radius `rho` (clamped to [0, 1]).
    #[must_use]
    pub fn new(rho: f64) -> Self {
        let rho = rho.clamp(0.0, 1.0);
        let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
        let alpha_f = rho / (rho + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5).powi(2);
        Self {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rho_one_is_the_trapezoidal_rule_and_rho_zero_is_asymptotically_annihilating() {
        let c = Coefficients::new(1.0);
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (0.5, 0.5, 0.5, 0.25)
        );
        let c = Coefficients::new(0.0);
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (-1.0, 0.0, 1.5, 1.0)
        );
    }
}
