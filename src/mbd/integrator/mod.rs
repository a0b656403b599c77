//! The generalized-alpha integrator of DESIGN section 6 for the index-3 DAE of Eq. (6): Newton on the
//! accelerations with Jacobian reuse ([`newton`]), a local error estimate with step-size control,
//! internal steps that land exactly on the requested end time, events located on the discrete solution
//! by the Illinois method to `event_tol` (Eq. (8) sign changes), the step cut there (taken again from
//! the start of the step; if that does not converge, the location's converged step of that size is
//! kept), the topology switched (Eq. (7)) and positions, velocities, accelerations and multipliers
//! made consistent again ([`consistent`]). The integrator knows only [`MbsProblem`].

mod consistent;
mod newton;
mod settings;
mod state;
mod work;

pub use settings::{Coefficients, JacobianStrategy, Settings};
pub use state::{NewtonMatrix, State, Stats};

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

    /// Illinois root finding of event i on (0, h]: returns the step size that just crosses. The end of
    /// the converged step of that size is left in `ws.cross` (which holds the step of size h on entry).
    ///
    /// Each iterate is a step of that size from the snapshot, not a point of the step's interpolant
    /// (DESIGN section 6 names the interpolant): on the breaker's contact gaps the cubic Hermite
    /// interpolant crosses 2e-10 to 1.6e-8 s away from the steps' crossing, and on a resting stop's
    /// multiplier up to 7e-7 s in a 1.3 us step, against the event tolerance of 1e-10 s. Starting the
    /// steps at the interpolant's crossing saved 1.6 % of the iterations of the flexible trip and
    /// cost 0.8 % on the rigid one (docs/mbd-benchmarks.md, session 16).
    fn locate<P: MbsProblem>(&mut self, p: &mut P, i: usize, h: f64, g0: f64, gh: f64) -> f64 {
        let old = self.state.event_sign[i];
        let crossed = |g: f64| sgn(g, -old) != old;
        let (mut a, mut fa, mut b, mut fb) = (0.0, g0, h, gh);
        let mut side = 0i8;
        for _ in 0..100 {
            if b - a <= self.settings.event_tol {
                break;
            }
            let mut tau = if fb != fa {
                b - fb * (b - a) / (fb - fa)
            } else {
                0.5 * (a + b)
            };
            if !(tau > a && tau < b) {
                tau = 0.5 * (a + b);
            }
            let Some(ft) = self.event_after(p, i, tau) else {
                tau = 0.5 * (a + b);
                match self.event_after(p, i, tau) {
                    Some(ft) if crossed(ft) => {
                        b = tau;
                        fb = ft;
                        self.ws.cross.take(&self.state, self.ws.residual);
                    }
                    Some(ft) => {
                        a = tau;
                        fa = ft;
                    }
                    None => break,
                }
                continue;
            };
            if crossed(ft) {
                b = tau;
                fb = ft;
                self.ws.cross.take(&self.state, self.ws.residual);
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                a = tau;
                fa = ft;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        b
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
        let mut best = (h, usize::MAX);
        for i in 0..ne {
            if self.ws.triggered[i] {
                self.ws.cross.clone_from(&self.ws.step_end);
                let tau = self.locate(p, i, h, self.ws.g_base[i], self.ws.g_step[i]);
                if tau < best.0 || best.1 == usize::MAX {
                    best = (tau, i);
                    std::mem::swap(&mut self.ws.cross, &mut self.ws.best);
                }
            }
        }
        let (tau, i) = best;
        let at_base = tau <= self.settings.event_tol;
        if at_base {
            // located at the start of the step (within the event tolerance): handle it there; a
            // step of a few ulps would only fail to converge
            self.restore_base();
        } else {
            if self.attempt(p, tau).is_err() {
                // the step of this size converged during the location, but not again now (the
                // reused Newton matrix and its rate estimate have moved on since): keep the end of
                // that converged step (this used to end the run with "step size below h_min")
                self.ws.residual = self.ws.best.put(&mut self.state);
                self.state.stats.event_step_fallbacks += 1;
            }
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
