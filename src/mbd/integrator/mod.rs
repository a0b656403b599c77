//! The generalized-alpha integrator of DESIGN section 6 for the index-3 DAE of Eq. (6): Newton on the
//! accelerations with Jacobian reuse ([`newton`]), a local error estimate with step-size control,
//! internal steps that land exactly on the requested end time, events (Eq. (8) sign changes) located
//! by the Illinois method to `event_tol`, on the step's interpolant for gaps and face coordinates
//! (an impact's refined with steps where the step to it ends off the crossing) and with steps for
//! a resting stop's lift-off ([`Settings::interpolant_location`]), the step cut there (taken again
//! from the start of the step; if that does not converge, the steps' location and its converged
//! step of that size serve), the topology switched (Eq. (7)) and positions,
//! velocities, accelerations and multipliers made consistent again ([`consistent`]). The
//! integrator knows only [`MbsProblem`].

mod consistent;
mod newton;
mod settings;
mod state;
mod work;

pub use settings::{Coefficients, JacobianStrategy, Settings};
pub use state::{MatrixParts, NewtonMatrix, State, Stats};

use crate::mbd::error::MbdError;
use crate::mbd::lu::Lu;
use crate::mbd::problem::MbsProblem;
use newton::{StepFail, error_norm, try_step};
use work::Work;

/// Why [`Integrator::advance_to`] returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// The requested end time was reached exactly.
    Reached {
        /// Time, s (equal to the requested end time).
        t: f64,
    },
    /// An event was located, the step cut there and the event handled; call again to continue.
    Event {
        /// Located time, s.
        t: f64,
        /// Index of the event function.
        index: usize,
    },
}

/// The generalized-alpha integrator: settings, the complete [`State`] and workspaces.
pub struct Integrator {
    /// Settings (may be changed between calls; `rho_inf` changes take effect at the next step).
    pub settings: Settings,
    state: State,
    ws: Work,
    /// Per coordinate, the radius of the body whose angle it is (0: not an angle), from
    /// [`MbsProblem::angle_radii`].
    angle_r: Vec<f64>,
}

/// A copy carries the settings and the complete [`State`] (continuing from it is bit-identical); the
/// workspaces are allocated by its first step, since nothing in them survives a step (a copy that is
/// only kept, an FMU state, never allocates them).
impl Clone for Integrator {
    fn clone(&self) -> Self {
        Self {
            settings: self.settings.clone(),
            state: self.state.clone(),
            ws: Work::empty(self.ws.n, self.ws.nc, self.ws.ne),
            angle_r: self.angle_r.clone(),
        }
    }
}

/// Largest growth of the step size from one accepted step to the next (the error controller
/// proposes 0.9 err^(-1/3) times the step).
const GROWTH_MAX: f64 = 2.0;

/// Largest growth after the first step of a restart (an event, or the start), which is at most
/// `h_init` whatever the step before the event was: RADAU5's bound for every step (Hairer & Wanner,
/// Solving ODEs II, IV.8: 0.2 <= h_new / h_old <= 8). With 2, the steps came back from the 1 us
/// restart step of the breaker in three or four sizes, each a rebuild of the Newton matrix.
/// Measured on the 1.2 Ii trip (`examples/trip_profile.rs`, the 800 doSteps after the release):
/// flexible 651 builds instead of 672, 0.991 x the instructions; rigid 464 instead of 539, 0.940 x.
const RESTART_GROWTH_MAX: f64 = 8.0;

/// Penetration of an inactive stop, in units of `Settings::atol_q`, that counts as a missed crossing
/// (below it the gap of a stop just let go is round-off).
const PENETRATION_ATOL: f64 = 10.0;

fn sgn(x: f64, fallback: i8) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        fallback
    }
}

/// The bracket (a, b] of an event's crossing in a step, for the Illinois method (regula falsi that
/// halves the value kept at an end that stays twice in a row): the function is on its old side at a
/// (value fa) and has crossed at b (value fb); a and b are step sizes from the start of the step, s.
struct Bracket {
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    /// Which end moved last: 1 b, -1 a, 0 none yet.
    side: i8,
}

impl Bracket {
    /// From its ends (a, fa) and (b, fb).
    fn new(ends: [(f64, f64); 2]) -> Self {
        let [(a, fa), (b, fb)] = ends;
        Self {
            a,
            fa,
            b,
            fb,
            side: 0,
        }
    }

    fn width(&self) -> f64 {
        self.b - self.a
    }

    fn midpoint(&self) -> f64 {
        0.5 * (self.a + self.b)
    }

    /// The secant's zero, or the midpoint where that is not inside the bracket.
    fn next(&self) -> f64 {
        let (a, fa, b, fb) = (self.a, self.fa, self.b, self.fb);
        let tau = if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            self.midpoint()
        };
        if tau > a && tau < b {
            tau
        } else {
            self.midpoint()
        }
    }

    /// The iterate tau with value ft, on the crossed side or not, with the Illinois halving.
    fn update(&mut self, tau: f64, ft: f64, crossed: bool) {
        self.narrow(tau, ft, crossed);
        if crossed {
            if self.side == 1 {
                self.fa *= 0.5;
            }
            self.side = 1;
        } else {
            if self.side == -1 {
                self.fb *= 0.5;
            }
            self.side = -1;
        }
    }

    /// The iterate tau with value ft replaces the end on its side (no halving).
    fn narrow(&mut self, tau: f64, ft: f64, crossed: bool) {
        if crossed {
            self.b = tau;
            self.fb = ft;
        } else {
            self.a = tau;
            self.fa = ft;
        }
    }
}

impl Integrator {
    /// Build the integrator for `p` at t = 0: project the initial positions and velocities onto the
    /// constraints and solve for consistent accelerations and multipliers.
    pub fn new<P: MbsProblem>(p: &mut P, settings: Settings) -> Result<Self, MbdError> {
        let (n, nc, ne) = (p.n_q(), p.n_c(), p.n_events());
        let (q, v) = p.initial_state();
        if q.len() != n || v.len() != n {
            return Err(MbdError::StateMismatch {
                reason: format!("initial state has {} values, expected {n}", q.len()),
            });
        }
        let state = State {
            t: 0.0,
            q,
            v,
            a: vec![0.0; n],
            a_aux: vec![0.0; n],
            lambda: vec![0.0; nc],
            h: settings.h_init,
            h_last: 0.0,
            v_prev: vec![0.0; n],
            a_prev: vec![0.0; n],
            lambda_prev: vec![0.0; nc],
            topology: p.initial_topology(),
            event_sign: vec![1; ne],
            stats: Stats::default(),
            newton: NewtonMatrix {
                lu: Lu::new(n + nc),
                valid: false,
                h: settings.h_init,
                eta: 1.0,
                eta_h: 0.0,
                parts: MatrixParts::default(),
            },
        };
        let mut me = Self {
            settings,
            state,
            ws: Work::new(n, nc, ne),
            angle_r: p.angle_radii(),
        };
        me.make_consistent(p, None, true)?;
        // a stop given as active whose multiplier already pulls lets go now
        let released = me.release_pulling(p)?;
        p.events(
            0.0,
            &me.state.q,
            &me.state.v,
            &me.state.lambda,
            &me.state.topology,
            &mut me.ws.g_new,
        );
        for i in 0..ne {
            me.state.event_sign[i] = sgn(me.ws.g_new[i], 1);
        }
        for &k in &released {
            // its gap sits at the round-off level: the sign comes from the first accepted step
            me.state.event_sign[k] = 0;
            me.state.stats.events += 1;
        }
        Ok(me)
    }

    /// Takes over the workspaces of `other` when they are allocated and of this problem's size, and
    /// leaves `other` the unallocated ones of this integrator (nothing in them survives a step:
    /// a copy restored over a stepped integrator then does not allocate its own).
    pub fn adopt_workspace(&mut self, other: &mut Integrator) {
        let (a, b) = (&self.ws, &other.ws);
        if !a.is_allocated() && b.is_allocated() && (a.n, a.nc, a.ne) == (b.n, b.nc, b.ne) {
            std::mem::swap(&mut self.ws, &mut other.ws);
        }
    }

    /// The complete state (clone it to save, serialize it with serde).
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Restore a saved state; continuing from it is bit-identical to continuing from the original.
    pub fn set_state(&mut self, mut s: State) -> Result<(), MbdError> {
        if s.lambda_prev.is_empty() {
            // saved before the multipliers' history existed: none (the predictor then keeps them)
            s.lambda_prev = vec![0.0; s.lambda.len()];
        }
        let ok = s.q.len() == self.ws.n
            && s.v.len() == self.ws.n
            && s.a.len() == self.ws.n
            && s.a_aux.len() == self.ws.n
            && s.v_prev.len() == self.ws.n
            && s.a_prev.len() == self.ws.n
            && s.lambda.len() == self.ws.nc
            && s.lambda_prev.len() == self.ws.nc
            && s.event_sign.len() == self.ws.ne
            && s.newton.lu.n == self.ws.nt;
        if !ok {
            return Err(MbdError::StateMismatch {
                reason: "dimensions differ from the problem".into(),
            });
        }
        if !s.newton.lu.is_well_formed() || (s.newton.valid && !s.newton.lu.is_factored()) {
            return Err(MbdError::StateMismatch {
                reason: "the Newton matrix's factors are malformed".into(),
            });
        }
        if !s.newton.parts.fits(self.ws.n) {
            return Err(MbdError::StateMismatch {
                reason: "the Newton matrix's kept parts do not fit the problem".into(),
            });
        }
        self.state = s;
        Ok(())
    }

    /// Re-project positions (if `positions`), velocities (with an optional impact row) and solve for
    /// consistent accelerations and multipliers; zero multipliers of inactive rows.
    fn make_consistent<P: MbsProblem>(
        &mut self,
        p: &mut P,
        impact: Option<(usize, f64)>,
        positions: bool,
    ) -> Result<(), MbdError> {
        let (st, ws) = (&mut self.state, &mut self.ws);
        if positions {
            consistent::project_positions(p, st, ws, self.settings.phi_tol * 0.1)?;
        }
        consistent::project_velocities(p, st, ws, impact)?;
        // without an impact row the projection factored the accelerations' matrix
        consistent::solve_accelerations(p, st, ws, impact.is_none())?;
        st.h_last = 0.0; // restart: no step history
        Ok(())
    }

    /// Releases the active stops whose multipliers pull (their lift-off functions already start past
    /// zero and would never fire), re-projecting after each round; returns their event indices.
    fn release_pulling<P: MbsProblem>(&mut self, p: &mut P) -> Result<Vec<usize>, MbdError> {
        let mut released = Vec::new();
        for _ in 0..=self.ws.g_new.len() {
            let r = p.release_pulling(&self.state.lambda, &mut self.state.topology);
            if r.is_empty() {
                break;
            }
            self.make_consistent(p, None, true)?;
            released.extend(r);
        }
        Ok(released)
    }

    fn save_base(&mut self) {
        self.ws.base.take(&self.state, 0.0);
    }

    fn restore_base(&mut self) {
        self.ws.base.put(&mut self.state);
    }

    /// A step of size h from the snapshot, retrying once with a fresh matrix if the reused one failed.
    fn attempt<P: MbsProblem>(&mut self, p: &mut P, h: f64) -> Result<(), StepFail> {
        let co = Coefficients::new(self.settings.rho_inf);
        match try_step(
            p,
            &mut self.state,
            &mut self.ws,
            &self.settings,
            &self.angle_r,
            &co,
            h,
        ) {
            Err(StepFail::NoConvergence { stale: true }) => {
                self.state.newton.valid = false;
                try_step(
                    p,
                    &mut self.state,
                    &mut self.ws,
                    &self.settings,
                    &self.angle_r,
                    &co,
                    h,
                )
            }
            r => r,
        }
    }

    /// Evaluates the event functions at the current state into `ws.g_new`.
    fn eval_events<P: MbsProblem>(&mut self, p: &mut P) {
        let st = &self.state;
        p.events(
            st.t,
            &st.q,
            &st.v,
            &st.lambda,
            &st.topology,
            &mut self.ws.g_new,
        );
    }

    /// Event function i after a step of size tau from the snapshot (s).
    fn event_after<P: MbsProblem>(&mut self, p: &mut P, i: usize, tau: f64) -> Option<f64> {
        self.attempt(p, tau).ok()?;
        self.eval_events(p);
        Some(self.ws.g_new[i])
    }

    /// Illinois root finding of event i on (a, b] with steps, its function `fa` at a and `fb` at b
    /// (step sizes from the snapshot, s; not crossed at a, crossed at b): returns the step size that
    /// just crosses. Each iterate is a step of that size from the snapshot; the end of the converged
    /// step of the size returned is left in `ws.cross` (which holds the step of size b on entry).
    /// The location of a function of the multipliers (a resting stop's lift-off), and of every
    /// event without [`Settings::interpolant_location`]; the others are located on the step's
    /// interpolant ([`Integrator::locate_on_interpolant`]), an impact's then refined with steps.
    fn locate<P: MbsProblem>(&mut self, p: &mut P, i: usize, ends: [(f64, f64); 2]) -> f64 {
        let old = self.state.event_sign[i];
        let crossed = |g: f64| sgn(g, -old) != old;
        let mut br = Bracket::new(ends);
        for _ in 0..100 {
            if br.width() <= self.settings.event_tol {
                break;
            }
            let tau = br.next();
            let Some(ft) = self.event_after(p, i, tau) else {
                // the step did not converge: bisect instead
                let tau = br.midpoint();
                match self.event_after(p, i, tau) {
                    Some(ft) => {
                        if crossed(ft) {
                            self.ws.cross.take(&self.state, self.ws.residual);
                        }
                        br.narrow(tau, ft, crossed(ft));
                    }
                    None => break,
                }
                continue;
            };
            if crossed(ft) {
                self.ws.cross.take(&self.state, self.ws.residual);
            }
            br.update(tau, ft, crossed(ft));
        }
        br.b
    }

    /// Illinois root finding of event i on (0, h] on the interpolant of the step from `ws.base` to
    /// `ws.step_end` (DESIGN section 6; `Snapshot::interpolate`: positions cubic Hermite,
    /// velocities their derivative, multipliers linear): each iterate evaluates the event functions
    /// at a point of the interpolant, no Newton solve. Returns the step size to the crossing found,
    /// to `event_tol` on the interpolant. The interpolant's own error is that of the step's
    /// positions, O(h^4): on the breaker's contact gaps its crossing lay 2e-10 to 1.6e-8 s from the
    /// one steps find (docs/mbd-benchmarks.md, session 16).
    fn locate_on_interpolant<P: MbsProblem>(
        &mut self,
        p: &P,
        i: usize,
        h: f64,
        g0: f64,
        gh: f64,
    ) -> f64 {
        let old = self.state.event_sign[i];
        let crossed = |g: f64| sgn(g, -old) != old;
        let mut br = Bracket::new([(0.0, g0), (h, gh)]);
        for _ in 0..100 {
            if br.width() <= self.settings.event_tol {
                break;
            }
            let tau = br.next();
            let Work {
                base,
                step_end,
                interp,
                g_interp,
                ..
            } = &mut self.ws;
            interp.interpolate(base, step_end, h, tau);
            p.events(
                interp.t,
                &interp.q,
                &interp.v,
                &interp.lambda,
                &self.state.topology,
                g_interp,
            );
            let ft = g_interp[i];
            br.update(tau, ft, crossed(ft));
        }
        br.b
    }

    /// Advance with internal adaptive steps until `t_end` (s) is reached exactly or an event occurs.
    pub fn advance_to<P: MbsProblem>(&mut self, p: &mut P, t_end: f64) -> Result<Stop, MbdError> {
        self.ws.ensure();
        loop {
            let t = self.state.t;
            let remaining = t_end - t;
            if remaining <= 4.0 * f64::EPSILON * t.abs().max(1e-3) {
                return Ok(Stop::Reached { t });
            }
            let proposal = self.state.h.clamp(self.settings.h_min, self.settings.h_max);
            // the rest of the interval in k equal steps of at most the proposal: a communication
            // interval is then covered by steps of one size, and the same size again in the next
            // one while the proposal holds, so that the Newton matrix and its convergence rate stay
            // valid from step to step (a matrix built for another step size converges slowly on the
            // stiff contact and modal rows); land when within round-off of the end time
            let k = (remaining / proposal * (1.0 - 1e-9)).ceil().max(1.0);
            let (h, landing) = if k <= 1.0 {
                (remaining, true)
            } else {
                (remaining / k, false)
            };
            self.save_base();
            let outcome = self.attempt(p, h);
            let err = match outcome {
                Ok(()) if self.settings.error_control => error_norm(
                    &self.state,
                    &self.ws,
                    &self.settings,
                    &self.angle_r,
                    &Coefficients::new(self.settings.rho_inf),
                    h,
                ),
                Ok(()) => 0.0,
                Err(StepFail::Singular(column)) => {
                    self.restore_base();
                    return Err(MbdError::Singular { t, column });
                }
                Err(StepFail::NoConvergence { .. }) => f64::INFINITY,
            };
            if err > 1.0 {
                self.restore_base();
                self.state.stats.rejected_steps += 1;
                let fac = if err.is_finite() {
                    (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 0.9)
                } else {
                    0.25
                };
                self.state.h = h * fac;
                if self.state.h < self.settings.h_min {
                    return Err(MbdError::StepSizeTooSmall {
                        t,
                        h: self.state.h,
                        rejected: self.state.stats.rejected_steps,
                    });
                }
                continue;
            }
            if self.settings.error_control {
                // (h_last is still that of the step before this one: 0 on a restart's first step)
                let growth = if self.state.h_last == 0.0 {
                    RESTART_GROWTH_MAX
                } else {
                    GROWTH_MAX
                };
                let mut fac = (0.9 * err.max(1e-10).powf(-1.0 / 3.0)).clamp(0.2, growth);
                if (1.0..1.2).contains(&fac) {
                    fac = 1.0; // hysteresis: small increases are not worth a step-size change
                }
                let hn = (h * fac).min(self.settings.h_max);
                self.state.h = if landing {
                    hn.max(proposal.min(self.settings.h_max))
                } else {
                    hn
                };
            } else {
                // constant step: after a cut for a Newton failure, back towards h_init by doubling
                // (without this the cut step was kept for the rest of the run)
                self.state.h = (proposal * 2.0).min(self.settings.h_init.min(self.settings.h_max));
            }
            if landing {
                self.state.t = t_end;
            }
            // events
            let ne = self.ws.g_new.len();
            if ne > 0 {
                self.eval_events(p);
                let mut any = false;
                for i in 0..ne {
                    let old = self.state.event_sign[i];
                    // old == 0: sign not yet known after an impact, nothing to trigger
                    let mut trig = old != 0
                        && p.event_direction(i)
                            .triggers(old, sgn(self.ws.g_new[i], old));
                    // an inactive stop's gap below zero by more than the coordinate tolerance,
                    // while its sign was never recorded on the free side (released at the
                    // round-off level and pushed straight back in): a crossing all the same, located
                    // from the free side; before, the stop let the body pass (a 1.2 Ii trip's
                    // armature, released from its rest stop by a spurious lift-off while the
                    // returning trip bar pressed it on, turned 200 deg on its return spring)
                    if !trig
                        && old <= 0
                        && self.ws.g_new[i] < -PENETRATION_ATOL * self.settings.atol_q
                        && p.is_inactive_gap(i, &self.state.topology)
                    {
                        self.state.event_sign[i] = 1;
                        self.state.stats.penetrations += 1;
                        trig = true;
                    }
                    self.ws.triggered[i] = trig;
                    any |= trig;
                }
                if any {
                    return self.handle_events(p, h);
                }
                for i in 0..ne {
                    self.state.event_sign[i] = sgn(self.ws.g_new[i], self.state.event_sign[i]);
                }
            }
            self.accept(h);
            if self.settings.project_velocities {
                consistent::project_velocities(p, &mut self.state, &mut self.ws, None)?;
            }
        }
    }

    fn accept(&mut self, h: f64) {
        self.state.h_last = h;
        self.state.v_prev.copy_from_slice(&self.ws.base.v);
        self.state.a_prev.copy_from_slice(&self.ws.base.a);
        self.state.lambda_prev.copy_from_slice(&self.ws.base.lambda);
        let s = &mut self.state.stats;
        s.steps += 1;
        s.max_constraint_residual = s.max_constraint_residual.max(self.ws.residual);
    }

    /// Locate the earliest triggered event in the step (0, h], cut the step there and handle it.
    fn handle_events<P: MbsProblem>(&mut self, p: &mut P, h: f64) -> Result<Stop, MbdError> {
        let ne = self.ws.g_new.len();
        self.ws.g_step.copy_from_slice(&self.ws.g_new);
        {
            let b = &self.ws.base;
            p.events(
                b.t,
                &b.q,
                &b.v,
                &b.lambda,
                &self.state.topology,
                &mut self.ws.g_base,
            );
        }
        // the converged step that triggered: where every location starts from
        self.ws.step_end.take(&self.state, self.ws.residual);
        // (step size to the crossing, event, located on the interpolant)
        let mut best = (h, usize::MAX, false);
        for i in 0..ne {
            if self.ws.triggered[i] {
                let (g0, gh) = (self.ws.g_base[i], self.ws.g_step[i]);
                if self.settings.interpolant_location
                    && p.event_on_interpolant(i, &self.state.topology)
                {
                    let tau = self.locate_on_interpolant(p, i, h, g0, gh);
                    if tau < best.0 || best.1 == usize::MAX {
                        best = (tau, i, true);
                    }
                } else {
                    self.ws.cross.clone_from(&self.ws.step_end);
                    let tau = self.locate(p, i, [(0.0, g0), (h, gh)]);
                    if tau < best.0 || best.1 == usize::MAX {
                        best = (tau, i, false);
                        std::mem::swap(&mut self.ws.cross, &mut self.ws.best);
                    }
                }
            }
        }
        let (mut tau, i, on_interpolant) = best;
        let tol = self.settings.event_tol;
        if on_interpolant && tau > tol && self.attempt(p, tau).is_err() {
            // the step to the interpolant's crossing does not converge: locate with steps, which
            // leaves a converged step of the size it finds
            self.ws.cross.clone_from(&self.ws.step_end);
            tau = self.locate(p, i, [(0.0, self.ws.g_base[i]), (h, self.ws.g_step[i])]);
            std::mem::swap(&mut self.ws.cross, &mut self.ws.best);
            if tau > tol && self.attempt(p, tau).is_err() {
                self.ws.residual = self.ws.best.put(&mut self.state);
                self.state.stats.event_step_fallbacks += 1;
            }
        } else if on_interpolant && tau > tol && p.is_inactive_gap(i, &self.state.topology) {
            // a free stop, an impact to follow: the step to the interpolant's crossing ends off the
            // steps' crossing by the interpolant's error, the body short of the stop or inside it,
            // and the impact there moves the motion after it by as much (a rebound from inside
            // may not even clear the stop within the next step). Where the end is off by more than
            // the event tolerance (estimated on the secant), the crossing is located with steps,
            // on the side of the end where it lies, to the steps' accuracy
            self.eval_events(p);
            let (g0, gt, gh) = (self.ws.g_base[i], self.ws.g_new[i], self.ws.g_step[i]);
            let old = self.state.event_sign[i];
            let past = sgn(gt, -old) != old;
            let off = if past {
                tau * gt / (gt - g0)
            } else {
                (h - tau) * gt / (gt - gh)
            };
            if off > tol {
                let ends = if past {
                    self.ws.cross.take(&self.state, self.ws.residual);
                    [(0.0, g0), (tau, gt)]
                } else {
                    self.ws.cross.clone_from(&self.ws.step_end);
                    [(tau, gt), (h, gh)]
                };
                tau = self.locate(p, i, ends);
                self.ws.residual = self.ws.cross.put(&mut self.state);
                self.state.stats.stop_refinements += 1;
            }
        } else if !on_interpolant && tau > tol && self.attempt(p, tau).is_err() {
            // the step of this size converged during the location, but not again now (the
            // reused Newton matrix and its rate estimate have moved on since): keep the end of
            // that converged step (this used to end the run with "step size below h_min")
            self.ws.residual = self.ws.best.put(&mut self.state);
            self.state.stats.event_step_fallbacks += 1;
        }
        let at_base = tau <= tol;
        if at_base {
            // located at the start of the step (within the event tolerance): handle it there; a
            // step of a few ulps would only fail to converge
            self.restore_base();
        } else {
            self.accept(tau);
        }
        self.state.stats.events += 1;
        let before = self.state.topology.clone();
        let st = &mut self.state;
        let resp = p.handle_event(i, st.t, &st.q, &st.v, &st.lambda, &mut st.topology);
        let smooth = self.settings.smooth_events
            && resp.smooth
            && !resp.topology_changed
            && resp.impact.is_none();
        if resp.topology_changed || resp.impact.is_some() {
            self.make_consistent(p, resp.impact, resp.topology_changed)?;
        } else if !smooth {
            // forces may jump (a latch face ends): consistent accelerations and a~ = a
            consistent::solve_accelerations(p, &mut self.state, &mut self.ws, false)?;
        }
        // a stop the event left active (or made active) although its multiplier now pulls
        let released = self.release_pulling(p)?;
        self.eval_events(p);
        // the handled event is across, also where its value is not: handled at the start of the
        // step, or a round-off short of zero after the step to the located time was taken again
        // (its Newton iteration starts from another matrix than the one of the location; read from
        // its sign, the same crossing fired a second time). Not when the topology changed: a stop's
        // function is then another one (its multiplier instead of its gap), and its sign counts.
        let across = at_base || !resp.topology_changed;
        for k in 0..ne {
            let old = self.state.event_sign[k];
            let fallback = if k == i { -old } else { old };
            let now = sgn(self.ws.g_new[k], fallback);
            self.state.event_sign[k] = match (k == i, resp.rearm, across) {
                (true, true, _) => old,
                (true, false, true) => -old,
                // handled at the start of the step: the others keep the signs recorded for that
                // state (read again there, one that had just been handled at this instant sits at
                // the round-off level and could read on its old side: it fired again, and two
                // events of one corner took turns at one instant for ever)
                (false, _, _) if at_base && !resp.topology_changed => old,
                // another event of the step that has crossed by the located time too (within the
                // event tolerance of it: two surfaces that meet at one corner, a latch face's end and
                // the flank that continues it): its old sign is kept, so that the next step finds
                // it across at its start and handles it there. Taking its new sign passed it over
                // unhandled (the latch release was not seen when the flank's gap won the location).
                // Not a stop that the handled event switched: its function is now another one
                (false, _, _)
                    if self.ws.triggered[k]
                        && p.event_direction(k).triggers(old, now)
                        && p.is_inactive_gap(k, &before)
                            == p.is_inactive_gap(k, &self.state.topology) =>
                {
                    old
                }
                _ => now,
            };
        }
        if resp.impact.is_some() && !resp.rearm {
            // the impact reversed the approach: g_i sits at the round-off level on the crossed side and
            // moves back; its sign is taken from the next accepted step (a rebound and a new approach
            // within one step would otherwise be missed)
            self.state.event_sign[i] = 0;
        }
        for &k in &released {
            // the gap of a released stop sits at the round-off level: its sign comes from the next
            // accepted step
            self.state.event_sign[k] = 0;
            self.state.stats.events += 1;
        }
        // restart: forces, accelerations or the topology may jump at an event, so the step history
        // is void and the step starts small again (at most h_init); it grows back from there. Not
        // after a smooth event that released nothing: the step to the located time is then a step
        // like any other (its accelerations satisfy the equations of motion at its end, which the
        // event left as they were), and the next one follows it at the proposed size
        if smooth && released.is_empty() {
            self.state.stats.smooth_events += 1;
        } else {
            self.state.h_last = 0.0;
            self.state.h = self.state.h.min(self.settings.h_init);
        }
        Ok(Stop::Event {
            t: self.state.t,
            index: i,
        })
    }
}
