//! The arc between the contacts of the pole (DESIGN 5.6; paper Section 4 after Eq. (22): the arc that
//! every interruption causes, its voltage in the Kirchhoff balance of the circuit, and its energy).
//!
//! Phases: `Closed` (contacts touch; the caller owns the resistive drop), `Arcing`, `Open` (extinguished).
//! The arc ignites at contact separation while |i| exceeds the minimum arc current. Its voltage is
//!
//!   u = sign(i) m,   tau dm/dt = U(t) - m,   U = U_electrode + E_column gap + n(t) U_plate,
//!
//! a first-order lag of the magnitude m towards the static arc voltage U ("Cassie-like" only in that
//! one time constant governs the arc's response, as in Cassie's 1939 model; the conductance equation
//! of that model is not solved here); n(t) grows
//! linearly from 0 to the plate count over the entry time once the gap reaches a threshold or a delay
//! after ignition has passed (whichever comes first). Extinction happens at a current zero once the gap
//! is at least the minimum gap; below it the arc burns through the zero. A current above the minimum
//! arc current through an open pole is a re-strike: the arc burns again and one event is returned per
//! re-strike (the caller logs the first). Within the step of an extinction the rest of the step's
//! current is the master's extrapolation past the zero and does not re-strike; the next step may.
//! Contacts that touch again (gap back to 0 at a step end) short the arc: `Closed`.
//!
//! Over one step the current and the gap vary linearly. The step is cut at every kink and event
//! (current zero, plate-entry start and end, reclosing, re-strike), and on each piece U is linear in
//! time, so the lag is integrated exactly: m(s) = U(s) - beta tau + (m0 - U(0) + beta tau) exp(-s/tau)
//! with beta = dU/dt, stable for any step. The arc energy ∫ u i dt = ∫ m |i| dt is integrated exactly
//! on the same pieces.
//!
//! The alternative law [`ArcLaw::Opener`] is Modelica.Electrical.Analog.Ideal.OpenerWithArc (Modelica
//! Standard Library, `Interfaces.IdealSwitchWithArc`): u = min(Vmax, V0 + dVdt (t - tSwitch)) sign(i)
//! from the switching instant tSwitch until the arc quenches at the current zero, with no lag and no
//! minimum gap. Here tSwitch is the contact separation (or a re-strike); ignition and re-strike use the
//! same minimum arc current as the lagged law (Modelica ignites for any non-zero current: the
//! difference is below 1 A).

/// Which voltage law the arc follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArcLaw {
    /// The lagged electrode + column + splitter-plate law of DESIGN 5.6 (the fields of [`ArcParams`]).
    Lagged,
    /// Modelica `OpenerWithArc`: u = min(vmax, v0 + dvdt (t - t_ignition)) sign(i).
    Opener {
        /// Initial arc voltage V0, V (Modelica start value 30 V).
        v0: f64,
        /// Arc voltage slope dVdt, V/s (Modelica start value 10e3 V/s).
        dvdt: f64,
        /// Maximum arc voltage Vmax, V (Modelica start value 60 V).
        vmax: f64,
    },
}

/// Parameters of the arc model; [`ArcParams::default`] gives the defaults with their rationale.
#[derive(Clone, Debug, PartialEq)]
pub struct ArcParams {
    /// Minimum arc current, A: no ignition at separation below it, re-strike above it through an open
    /// pole. Default 0.5 A: the minimum arcing current of silver and copper contacts is about 0.4 A
    /// (Holm, Electric Contacts, 1967); it is also far above the leakage of the open pole.
    pub min_arc_current: f64,
    /// Sum of the anode and cathode falls at the contact roots, V. Default 20 V (DESIGN 5.6).
    pub u_electrode: f64,
    /// Field strength of the arc column, V/m, times the contact gap. Default 1.5e3 V/m: the order of a
    /// free-burning air arc column at kA currents (10...20 V/cm); it adds some 20 V at a 15 mm gap.
    pub e_column: f64,
    /// Voltage added by each splitter-plate gap (one more anode-cathode fall pair), V. Default 25 V
    /// (DESIGN 5.6).
    pub u_plate: f64,
    /// Number of splitter-plate gaps the arc is finally divided into. Default 12 (DESIGN 5.6: 10...12):
    /// with the defaults the arc voltage settles near 20 + 12 x 25 + 1.5e3 x 0.015 = 342.5 V at a 15 mm
    /// gap, inside the 300...450 V of DESIGN 5.6 and the order of the paper's 447.7 V measured peak.
    pub plates: u32,
    /// Gap at which the arc starts to enter the splitter plates, m. Default 4 mm: the arc roots commute
    /// onto the runners once the contacts are a few mm apart.
    pub plate_gap: f64,
    /// Time after ignition at which the arc starts to enter the plates even if the gap is smaller, s.
    /// Default 1 ms: the loop force drives the arc into the stack within about a millisecond, small
    /// against the paper's 8.475 ms arcing time.
    pub plate_delay: f64,
    /// Time the arc takes to enter the stack fully (n rises linearly over it), s. Default 0.5 ms.
    pub plate_entry_time: f64,
    /// Time constant tau of the first-order lag of the arc voltage, s. Default 50 us: short against
    /// the plate entry, long enough to smooth the steps at ignition (a modelling choice, of the order
    /// of the Cassie time constants of air arcs, 1e-5...1e-4 s).
    pub tau: f64,
    /// Minimum gap for extinction at a current zero, m. Default 2 mm: several times the cold-air gap
    /// that withstands the 566 V peak of a 400 V system (about 0.2 mm at 3 kV/mm), as margin for the
    /// hot post-arc gas (a modelling choice).
    pub min_gap: f64,
    /// Resistance of the open, extinguished pole, Ohm. Default 1e6 Ohm: 0.4 mA at 400 V, far below the
    /// minimum arc current (so leakage is never a re-strike), and not so large that an implicit master
    /// coupling through `resistance` becomes ill-conditioned.
    pub open_resistance: f64,
    /// The voltage law. Default [`ArcLaw::Lagged`].
    pub law: ArcLaw,
}

impl Default for ArcParams {
    fn default() -> Self {
        Self {
            min_arc_current: 0.5,
            u_electrode: 20.0,
            e_column: 1.5e3,
            u_plate: 25.0,
            plates: 12,
            plate_gap: 4e-3,
            plate_delay: 1e-3,
            plate_entry_time: 0.5e-3,
            tau: 50e-6,
            min_gap: 2e-3,
            open_resistance: 1e6,
            law: ArcLaw::Lagged,
        }
    }
}

/// Why the arc cannot be built or advanced.
#[derive(Clone, Debug, PartialEq)]
pub enum ArcError {
    /// A parameter is out of range (name, value).
    BadParam(&'static str, f64),
    /// A step input is not finite, or the step is not positive (name, value, step start time in s).
    BadInput(&'static str, f64, f64),
    /// The step had to be cut into more pieces than any linear current and gap can need (step start
    /// time, s): a defect, never expected.
    TooManyPieces(f64),
}

impl std::fmt::Display for ArcError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadParam(n, v) => write!(f, "arc: parameter {n} = {v} is out of range"),
            Self::BadInput(n, v, t) => write!(f, "arc: step at t = {t} s: {n} = {v} is not usable"),
            Self::TooManyPieces(t) => write!(f, "arc: step at t = {t} s needed too many pieces"),
        }
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), ArcError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ArcError::BadParam(name, v))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<(), ArcError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ArcError::BadParam(name, v))
    }
}

impl ArcParams {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`ArcError::BadParam`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), ArcError> {
        positive("min_arc_current", self.min_arc_current)?;
        non_negative("u_electrode", self.u_electrode)?;
        non_negative("e_column", self.e_column)?;
        non_negative("u_plate", self.u_plate)?;
        non_negative("plate_gap", self.plate_gap)?;
        non_negative("plate_delay", self.plate_delay)?;
        positive("plate_entry_time", self.plate_entry_time)?;
        positive("tau", self.tau)?;
        non_negative("min_gap", self.min_gap)?;
        positive("open_resistance", self.open_resistance)?;
        if let ArcLaw::Opener { v0, dvdt, vmax } = self.law {
            non_negative("v0", v0)?;
            positive("dvdt", dvdt)?;
            if !(vmax.is_finite() && vmax >= v0) {
                return Err(ArcError::BadParam("vmax", vmax));
            }
        }
        Ok(())
    }
}

/// Phase of the pole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcPhase {
    /// The contacts touch: no arc.
    Closed,
    /// An arc burns between the contacts.
    Arcing,
    /// The contacts are apart and the arc is extinguished (or never ignited).
    Open,
}

/// Something that happened inside a step, with its time in s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArcEvent {
    /// The arc ignited at contact separation (time s, current A).
    Ignition(f64, f64),
    /// The contacts separated with |i| below the minimum arc current: open without arc (time s).
    OpenedWithoutArc(f64),
    /// The arc began to enter the splitter plates (time s).
    PlatesEntered(f64),
    /// The arc went out at a current zero (time s, gap m).
    Extinction(f64, f64),
    /// Current through the open pole: the arc burns again (time s, current A, re-strike count).
    Restrike(f64, f64, u32),
    /// The contacts touched again, shorting the arc (time s).
    Reclosed(f64),
}

impl ArcEvent {
    /// When the event happened, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        match *self {
            Self::Ignition(t, _)
            | Self::OpenedWithoutArc(t)
            | Self::PlatesEntered(t)
            | Self::Extinction(t, _)
            | Self::Restrike(t, _, _)
            | Self::Reclosed(t) => t,
        }
    }
}

/// Capacity of [`ArcEvents`]; one step with a linear current needs at most six.
pub const EVENT_CAPACITY: usize = 8;

/// The events of one step, in time order, in a fixed-capacity list (no allocation).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArcEvents {
    items: [Option<ArcEvent>; EVENT_CAPACITY],
    len: usize,
    dropped: usize,
}

impl ArcEvents {
    /// An empty list.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Empties the list.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    fn push(&mut self, e: ArcEvent) {
        if self.len < EVENT_CAPACITY {
            self.items[self.len] = Some(e);
            self.len += 1;
        } else {
            self.dropped += 1;
        }
    }

    /// Number of events held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no event happened.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Events that did not fit (never expected; counted rather than lost silently).
    #[must_use]
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// The events in time order.
    pub fn iter(&self) -> impl Iterator<Item = &ArcEvent> {
        self.items[..self.len].iter().flatten()
    }
}

/// One step of the arc: current and gap vary linearly from the start to the end values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcStep {
    /// Start time of the step, s (only used to stamp events).
    pub t0: f64,
    /// Step length, s (> 0).
    pub h: f64,
    /// Pole current at the start, A.
    pub i0: f64,
    /// Pole current at the end, A.
    pub i1: f64,
    /// Contact gap at the start, m (0 while the contacts touch).
    pub gap0: f64,
    /// Contact gap at the end, m.
    pub gap1: f64,
}

impl ArcStep {
    fn current(&self, s: f64) -> f64 {
        self.i0 + (self.i1 - self.i0) * (s / self.h)
    }

    fn gap(&self, s: f64) -> f64 {
        self.gap0 + (self.gap1 - self.gap0) * (s / self.h)
    }

    /// Time in [s, h] at which the contacts touch again: only when the gap ends the step at zero.
    fn recloses(&self, s: f64) -> Option<f64> {
        if self.gap1 > 0.0 {
            None
        } else {
            self.gap_reaches(s, 0.0, false)
        }
    }

    /// First time in [s, h] at which the linear gap reaches `level` from below (`rising`) or above.
    fn gap_reaches(&self, s: f64, level: f64, rising: bool) -> Option<f64> {
        let g = self.gap(s);
        if (rising && g >= level) || (!rising && g <= level) {
            return Some(s);
        }
        let reached = if rising {
            self.gap1 >= level
        } else {
            self.gap1 <= level
        };
        reached.then(|| (s + (self.h - s) * (level - g) / (self.gap1 - g)).clamp(s, self.h))
    }
}

/// The complete arc state of a pole: a plain value the FMU snapshots and restores.
#[derive(Clone, Debug, PartialEq)]
pub struct ArcState {
    /// Phase of the pole.
    pub phase: ArcPhase,
    /// Arc voltage magnitude m, V (the lagged value; 0 unless arcing).
    pub magnitude: f64,
    /// Time since the latest ignition or re-strike, s.
    pub since_ignition: f64,
    /// Time since the arc began to enter the splitter plates, s, capped at the entry time; `None`
    /// before.
    pub in_plates: Option<f64>,
    /// Arc energy ∫ u i dt accumulated over all arcing, J.
    pub energy: f64,
    /// Total arcing time, s.
    pub duration: f64,
    /// Number of re-strikes so far.
    pub restrikes: u32,
}

impl Default for ArcState {
    fn default() -> Self {
        Self::new()
    }
}

/// What ended a piece of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Cut {
    End,
    Zero,
    Reclose,
    PlatesStart,
    PlatesFull,
    RampEnd,
}

/// Maximum number of pieces one step is cut into (a linear current and gap need far fewer).
const MAX_PIECES: usize = 24;

impl ArcState {
    /// A closed pole without arc history.
    #[must_use]
    pub fn new() -> Self {
        Self {
            phase: ArcPhase::Closed,
            magnitude: 0.0,
            since_ignition: 0.0,
            in_plates: None,
            energy: 0.0,
            duration: 0.0,
            restrikes: 0,
        }
    }

    /// True while an arc burns (`arc.active`).
    #[must_use]
    pub fn is_burning(&self) -> bool {
        self.phase == ArcPhase::Arcing
    }

    /// The arc's share of the pole voltage at current `i` (A), V: sign(i) m while arcing (0 at i = 0),
    /// i R_open when open, 0 when closed (the caller adds the resistive drop of the closed path).
    #[must_use]
    pub fn voltage(&self, p: &ArcParams, i: f64) -> f64 {
        match self.phase {
            ArcPhase::Closed => 0.0,
            ArcPhase::Arcing if i == 0.0 => 0.0,
            ArcPhase::Arcing => self.magnitude.copysign(i),
            ArcPhase::Open => i * p.open_resistance,
        }
    }

    /// Equivalent resistance u / i of the arc or the open pole at current `i` (A), Ohm: m / max(|i|,
    /// I_min) while arcing (finite through a current zero), R_open when open, 0 when closed.
    #[must_use]
    pub fn resistance(&self, p: &ArcParams, i: f64) -> f64 {
        match self.phase {
            ArcPhase::Closed => 0.0,
            ArcPhase::Arcing => self.magnitude / i.abs().max(p.min_arc_current),
            ArcPhase::Open => p.open_resistance,
        }
    }

    /// d u / d i of [`Self::voltage`] at fixed state, Ohm: 0 while arcing (u does not depend on the
    /// size of i), R_open when open, 0 when closed.
    #[must_use]
    pub fn dvoltage_dcurrent(&self, p: &ArcParams) -> f64 {
        match self.phase {
            ArcPhase::Open => p.open_resistance,
            _ => 0.0,
        }
    }

    fn ignite(&mut self, p: &ArcParams) {
        self.phase = ArcPhase::Arcing;
        self.since_ignition = 0.0;
        self.in_plates = None;
        self.magnitude = match p.law {
            ArcLaw::Lagged => 0.0,
            ArcLaw::Opener { v0, vmax, .. } => v0.min(vmax),
        };
    }

    fn go_out(&mut self, phase: ArcPhase) {
        self.phase = phase;
        self.magnitude = 0.0;
        self.in_plates = None;
    }

    /// Static voltage U and its rate dU/dt at piece start `s` of step `st`, V and V/s, and whether it
    /// is lagged.
    fn target(&self, p: &ArcParams, st: &ArcStep, s: f64) -> (f64, f64, bool) {
        match p.law {
            ArcLaw::Lagged => {
                let np = f64::from(p.plates);
                let (n, dn) = match self.in_plates {
                    None => (0.0, 0.0),
                    Some(tp) if tp >= p.plate_entry_time => (np, 0.0),
                    Some(tp) => (np * tp / p.plate_entry_time, np / p.plate_entry_time),
                };
                let dg = (st.gap1 - st.gap0) / st.h;
                let u = p.u_electrode + p.e_column * st.gap(s).max(0.0) + p.u_plate * n;
                (u, p.e_column * dg + p.u_plate * dn, true)
            }
            ArcLaw::Opener { v0, dvdt, vmax } => {
                let u = v0 + dvdt * self.since_ignition;
                if u >= vmax {
                    (vmax, 0.0, false)
                } else {
                    (u, dvdt, false)
                }
            }
        }
    }

    /// Integrates the arcing piece [s, e] of `st` exactly: the lag, the energy and the clocks.
    fn integrate(&mut self, p: &ArcParams, st: &ArcStep, s: f64, e: f64) {
        let d = e - s;
        if d <= 0.0 {
            return;
        }
        let (alpha, beta, lagged) = self.target(p, st, s);
        // m(x) = p0 + p1 x + c exp(-x / tau), x in [0, d]
        let (p0, p1, c) = if lagged {
            let bt = beta * p.tau;
            (alpha - bt, beta, self.magnitude - alpha + bt)
        } else {
            (alpha, beta, 0.0)
        };
        // |i| is linear on the piece: zeros of the current are cuts
        let (qa, qb) = (st.current(s).abs(), st.current(e).abs());
        let (q0, q1) = (qa, (qb - qa) / d);
        let mut energy =
            p0 * q0 * d + (p0 * q1 + p1 * q0) * d * d / 2.0 + p1 * q1 * d * d * d / 3.0;
        let m_end = if lagged {
            let tau = p.tau;
            let em1 = (-d / tau).exp_m1(); // exp(-d/tau) - 1
            let ex = em1 + 1.0;
            let i0 = -tau * em1; // ∫ exp(-x/tau) dx
            let i1 = tau * tau * (-em1) - tau * d * ex; // ∫ x exp(-x/tau) dx
            energy += c * (q0 * i0 + q1 * i1);
            p0 + p1 * d + c * ex
        } else {
            p0 + p1 * d
        };
        self.magnitude = m_end.max(0.0);
        self.energy += energy;
        self.duration += d;
        self.since_ignition += d;
        if let Some(tp) = self.in_plates {
            self.in_plates = Some((tp + d).min(p.plate_entry_time));
        }
    }

    /// Advances the arc over one step with linearly varying current and gap. `events` is cleared and
    /// receives what happened, in time order. Contacts that part during the step are taken to part at
    /// its start (the mechanism cuts its steps at separation). Allocation-free.
    ///
    /// # Errors
    /// [`ArcError::BadInput`] for a non-positive step or a non-finite input; the state is then
    /// unchanged. [`ArcError::TooManyPieces`] never for valid inputs.
    pub fn advance(
        &mut self,
        p: &ArcParams,
        st: &ArcStep,
        events: &mut ArcEvents,
    ) -> Result<(), ArcError> {
        events.clear();
        if !(st.h.is_finite() && st.h > 0.0) {
            return Err(ArcError::BadInput("h", st.h, st.t0));
        }
        for (name, v) in [
            ("t0", st.t0),
            ("i0", st.i0),
            ("i1", st.i1),
            ("gap0", st.gap0),
            ("gap1", st.gap1),
        ] {
            if !v.is_finite() {
                return Err(ArcError::BadInput(name, v, st.t0));
            }
        }
        let mut s = 0.0;
        let mut zero_done = false;
        // after an extinction the rest of the step's current is the master's extrapolation of a current
        // the arc has just stopped: re-strikes are judged from the next step on
        let mut quenched = false;
        for _ in 0..MAX_PIECES {
            if s >= st.h && self.phase != ArcPhase::Closed {
                return Ok(());
            }
            match self.phase {
                ArcPhase::Closed => {
                    if st.gap0 <= 0.0 && st.gap1 <= 0.0 {
                        return Ok(());
                    }
                    // the contacts part at the start of the step
                    let i = st.current(s);
                    if i.abs() > p.min_arc_current {
                        self.ignite(p);
                        events.push(ArcEvent::Ignition(st.t0 + s, i));
                    } else {
                        self.go_out(ArcPhase::Open);
                        events.push(ArcEvent::OpenedWithoutArc(st.t0 + s));
                    }
                }
                ArcPhase::Open => {
                    let reclose = st.recloses(s);
                    let strike = if quenched {
                        None
                    } else {
                        self.strike_time(p, st, s)
                    };
                    match (reclose, strike) {
                        (Some(r), k) if k.is_none_or(|k| r <= k) => {
                            self.go_out(ArcPhase::Closed);
                            events.push(ArcEvent::Reclosed(st.t0 + r));
                            return Ok(());
                        }
                        (_, Some(k)) => {
                            s = k;
                            self.restrikes += 1;
                            self.ignite(p);
                            let i = st.current(s);
                            events.push(ArcEvent::Restrike(st.t0 + s, i, self.restrikes));
                        }
                        _ => return Ok(()),
                    }
                }
                ArcPhase::Arcing => {
                    let (e, cut) = self.next_cut(p, st, s, zero_done);
                    self.integrate(p, st, s, e);
                    s = e;
                    match cut {
                        Cut::End => {}
                        Cut::Zero => {
                            zero_done = true;
                            let gap = st.gap(s);
                            let quench = matches!(p.law, ArcLaw::Opener { .. }) || gap >= p.min_gap;
                            if quench {
                                quenched = true;
                                self.go_out(ArcPhase::Open);
                                events.push(ArcEvent::Extinction(st.t0 + s, gap));
                            }
                        }
                        Cut::Reclose => {
                            self.go_out(ArcPhase::Closed);
                            events.push(ArcEvent::Reclosed(st.t0 + s));
                            return Ok(());
                        }
                        Cut::PlatesStart => {
                            self.in_plates = Some(0.0);
                            events.push(ArcEvent::PlatesEntered(st.t0 + s));
                        }
                        Cut::PlatesFull => self.in_plates = Some(p.plate_entry_time),
                        Cut::RampEnd => {
                            if let ArcLaw::Opener { v0, dvdt, vmax } = p.law {
                                self.since_ignition = self.since_ignition.max((vmax - v0) / dvdt);
                            }
                        }
                    }
                    if cut == Cut::End {
                        return Ok(());
                    }
                }
            }
        }
        Err(ArcError::TooManyPieces(st.t0))
    }

    /// First time in [s, h] at which |i| reaches the minimum arc current on its way up (or s when it is
    /// above it already).
    fn strike_time(&self, p: &ArcParams, st: &ArcStep, s: f64) -> Option<f64> {
        let (a, b) = (st.current(s), st.i1);
        if a.abs() > p.min_arc_current {
            return Some(s);
        }
        if b.abs() <= p.min_arc_current {
            return None;
        }
        let level = p.min_arc_current.copysign(b);
        Some((s + (st.h - s) * (level - a) / (b - a)).clamp(s, st.h))
    }

    /// The end of the arcing piece that starts at `s`, and what ends it.
    fn next_cut(&self, p: &ArcParams, st: &ArcStep, s: f64, zero_done: bool) -> (f64, Cut) {
        let zero = if zero_done {
            None
        } else {
            let (a, b) = (st.current(s), st.i1);
            if a == 0.0 {
                Some(s)
            } else if b == 0.0 {
                Some(st.h)
            } else if a.signum() != b.signum() {
                Some((s + (st.h - s) * a / (a - b)).clamp(s, st.h))
            } else {
                None
            }
        };
        // a zero exactly at the step end still counts: it outranks the plain end
        let mut best = if zero == Some(st.h) {
            (st.h, Cut::Zero)
        } else {
            (st.h, Cut::End)
        };
        let mut offer = |t: Option<f64>, c: Cut| {
            if let Some(t) = t
                && t < best.0
            {
                best = (t.max(s), c);
            }
        };
        offer(zero, Cut::Zero);
        offer(st.recloses(s), Cut::Reclose);
        match p.law {
            ArcLaw::Lagged => match self.in_plates {
                None => {
                    let by_gap = st.gap_reaches(s, p.plate_gap, true);
                    let by_time = s + (p.plate_delay - self.since_ignition).max(0.0);
                    let start = by_gap.map_or(by_time, |g| g.min(by_time));
                    offer(Some(start), Cut::PlatesStart);
                }
                Some(tp) if tp < p.plate_entry_time => {
                    offer(Some(s + (p.plate_entry_time - tp)), Cut::PlatesFull);
                }
                Some(_) => {}
            },
            ArcLaw::Opener { v0, dvdt, vmax } => {
                let ramp = (vmax - v0) / dvdt;
                if self.since_ignition < ramp {
                    offer(Some(s + (ramp - self.since_ignition)), Cut::RampEnd);
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(t0: f64, h: f64, i: (f64, f64), gap: (f64, f64)) -> ArcStep {
        ArcStep {
            t0,
            h,
            i0: i.0,
            i1: i.1,
            gap0: gap.0,
            gap1: gap.1,
        }
    }

    /// Lagged law with the plates out of the way: U = 20 V + 1.5 kV/m x 3 mm = 24.5 V.
    fn no_plates() -> ArcParams {
        ArcParams {
            plate_gap: 1.0,
            plate_delay: 1.0,
            ..ArcParams::default()
        }
    }

    fn events_of(ev: &ArcEvents) -> Vec<ArcEvent> {
        ev.iter().copied().collect()
    }

    #[test]
    fn lag_step_response_is_the_analytic_exponential_at_any_step() {
        let p = no_plates();
        let (u, tau, i) = (24.5, p.tau, 1000.0);
        for (h, n) in [(tau / 10.0, 80), (5.0 * tau, 2), (1000.0 * tau, 1)] {
            let mut a = ArcState::new();
            let mut ev = ArcEvents::new();
            for k in 0..n {
                a.advance(
                    &p,
                    &step(h * f64::from(k), h, (i, i), (3e-3, 3e-3)),
                    &mut ev,
                )
                .unwrap();
                if k == 0 {
                    assert_eq!(events_of(&ev), vec![ArcEvent::Ignition(0.0, i)]);
                }
            }
            let t = h * f64::from(n);
            let m = u * -(-t / tau).exp_m1();
            assert!(
                (a.magnitude - m).abs() < 1e-12 * u,
                "h {h}: {} vs {m}",
                a.magnitude
            );
            // energy ∫ m i dt = i U (t - tau (1 - exp(-t/tau)))
            let e = i * u * (t + tau * (-t / tau).exp_m1());
            assert!(
                (a.energy - e).abs() < 1e-11 * e,
                "h {h}: {} vs {e}",
                a.energy
            );
            assert!((a.duration - t).abs() < 1e-15);
            assert!(a.is_burning());
        }
    }

    #[test]
    fn voltage_follows_the_sign_of_the_current() {
        let p = no_plates();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        // gap 1 mm < min gap: the arc burns through the current zero at 0.5 ms
        a.advance(&p, &step(0.0, 1e-3, (500.0, -500.0), (1e-3, 1e-3)), &mut ev)
            .unwrap();
        assert!(a.is_burning());
        let m = a.magnitude;
        assert!(m > 20.0);
        assert_eq!(a.voltage(&p, -500.0), -m);
        assert_eq!(a.voltage(&p, 3.0), m);
        assert_eq!(a.voltage(&p, 0.0), 0.0);
        assert!((a.resistance(&p, -500.0) - m / 500.0).abs() < 1e-15);
        assert!(a.resistance(&p, 0.0).is_finite());
    }

    #[test]
    fn extinction_is_located_at_the_current_zero_inside_the_step() {
        let p = ArcParams::default();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        a.advance(&p, &step(0.0, 1e-4, (300.0, 300.0), (3e-3, 3e-3)), &mut ev)
            .unwrap();
        // i falls linearly from 300 A to -700 A over 0.1 ms: zero at 30 us into the step
        a.advance(
            &p,
            &step(1e-4, 1e-4, (300.0, -700.0), (3e-3, 3e-3)),
            &mut ev,
        )
        .unwrap();
        let t_zero = 1e-4 + 0.3e-4;
        let got: Vec<_> = events_of(&ev);
        assert_eq!(got.len(), 1, "{got:?}");
        let ArcEvent::Extinction(t, gap) = got[0] else {
            panic!("{got:?}")
        };
        assert!((t - t_zero).abs() < 1e-9, "{t} vs {t_zero}");
        assert_eq!(gap, 3e-3);
        assert_eq!(a.phase, ArcPhase::Open);
        // arcing time is 0.13 ms; no re-strike on the rest of the step's extrapolated current
        assert!((a.duration - 1.3e-4).abs() < 1e-12);
        assert_eq!(a.restrikes, 0);
        assert_eq!(a.voltage(&p, 1e-4), 1e-4 * p.open_resistance);
    }

    #[test]
    fn extinction_waits_for_the_first_zero_after_the_minimum_gap() {
        // 50 Hz, 1 kA peak, sampled every 0.1 ms (linear between samples); zeros at 2 ms and 12 ms.
        // The gap opens at 1 mm/ms from t = 1 ms: 1 mm at the first zero, 11 mm at the second.
        let p = ArcParams::default();
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let cur = |t: f64| 1e3 * (w * (t - 2e-3)).sin();
        let gap = |t: f64| (t - 1e-3).max(0.0);
        let h = 1e-4;
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        let mut log = Vec::new();
        for k in 10..200 {
            let t0 = h * f64::from(k);
            let st = step(t0, h, (cur(t0), cur(t0 + h)), (gap(t0), gap(t0 + h)));
            a.advance(&p, &st, &mut ev).unwrap();
            log.extend(ev.iter().copied());
            if a.phase == ArcPhase::Open {
                // the master's current stops with the arc; two more steps of zero current
                for j in 1..=2 {
                    let t1 = t0 + h * f64::from(j);
                    a.advance(
                        &p,
                        &step(t1, h, (0.0, 0.0), (gap(t1), gap(t1 + h))),
                        &mut ev,
                    )
                    .unwrap();
                    log.extend(ev.iter().copied());
                }
                break;
            }
        }
        let ext: Vec<_> = log
            .iter()
            .filter(|e| matches!(e, ArcEvent::Extinction(..)))
            .collect();
        assert_eq!(ext.len(), 1, "{log:?}");
        let ArcEvent::Extinction(t, g) = *ext[0] else {
            unreachable!()
        };
        // the zero at 12 ms falls on a sample; it is the first zero with gap >= 2 mm
        assert!((t - 12e-3).abs() < 1e-9, "{t}");
        assert!(g >= p.min_gap);
        assert!(matches!(log[0], ArcEvent::Ignition(..)));
        assert!(log.iter().any(|e| matches!(e, ArcEvent::PlatesEntered(_))));
        assert!(!log.iter().any(|e| matches!(e, ArcEvent::Restrike(..))));
        // arcing from 1 ms to 12 ms; the voltage settled at the full stack: 20 + 300 V + column
        assert!((a.duration - 11e-3).abs() < 1e-9, "{}", a.duration);
        assert!(a.energy > 0.0);
    }

    #[test]
    fn no_extinction_while_the_gap_is_below_the_minimum() {
        let p = no_plates();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        let mut i = 400.0;
        for k in 0..20 {
            // a current zero in every step, gap just below the minimum
            a.advance(
                &p,
                &step(1e-4 * f64::from(k), 1e-4, (i, -i), (1.999e-3, 1.999e-3)),
                &mut ev,
            )
            .unwrap();
            assert!(a.is_burning(), "step {k}");
            i = -i;
        }
        // the same zero with the gap at the minimum quenches
        a.advance(&p, &step(2e-3, 1e-4, (i, -i), (2e-3, 2e-3)), &mut ev)
            .unwrap();
        assert_eq!(a.phase, ArcPhase::Open);
    }

    #[test]
    fn a_restrike_is_reported_once() {
        let p = ArcParams::default();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        a.advance(&p, &step(0.0, 1e-4, (100.0, 0.0), (5e-3, 5e-3)), &mut ev)
            .unwrap();
        assert_eq!(a.phase, ArcPhase::Open);
        // leakage-sized current through the open pole is no re-strike
        a.advance(&p, &step(1e-4, 1e-4, (0.0, 1e-3), (5e-3, 5e-3)), &mut ev)
            .unwrap();
        assert!(ev.is_empty());
        // then 50 A keeps flowing for 20 steps: one re-strike event, at |i| = I_min
        let mut strikes = Vec::new();
        for k in 2..22 {
            let t0 = 1e-4 * f64::from(k);
            let i0 = if k == 2 { 1e-3 } else { 50.0 };
            a.advance(&p, &step(t0, 1e-4, (i0, 50.0), (5e-3, 5e-3)), &mut ev)
                .unwrap();
            strikes.extend(
                ev.iter()
                    .filter(|e| matches!(e, ArcEvent::Restrike(..)))
                    .copied(),
            );
        }
        assert_eq!(strikes.len(), 1, "{strikes:?}");
        let ArcEvent::Restrike(t, i, n) = strikes[0] else {
            unreachable!()
        };
        let t_exp = 2e-4 + 1e-4 * (0.5 - 1e-3) / (50.0 - 1e-3);
        assert!((t - t_exp).abs() < 1e-12, "{t} vs {t_exp}");
        assert!((i - 0.5).abs() < 1e-9 && n == 1, "{i} {n}");
        assert!(a.is_burning());
        assert_eq!(a.restrikes, 1);
    }

    #[test]
    fn opener_with_arc_reproduces_the_modelica_law() {
        // u = min(Vmax, V0 + dVdt (t - tSwitch)) sign(i), quenched at the current zero
        let (v0, dvdt, vmax) = (30.0, 10e3, 60.0);
        let p = ArcParams {
            law: ArcLaw::Opener { v0, dvdt, vmax },
            ..ArcParams::default()
        };
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        let h = 0.7e-3;
        for k in 0..8 {
            let t0 = h * f64::from(k);
            a.advance(&p, &step(t0, h, (-100.0, -100.0), (1e-4, 1e-4)), &mut ev)
                .unwrap();
            let law = vmax.min(v0 + dvdt * (t0 + h));
            assert!((a.voltage(&p, -100.0) + law).abs() < 1e-12 * law, "{t0}");
        }
        // ∫ u i dt over 5.6 ms: 100 A x (∫0^3ms (30 + 1e4 t) dt + 60 V x 2.6 ms) = 100 x 0.291 V s
        assert!((a.energy - 29.1).abs() < 1e-10, "{}", a.energy);
        // quenches at the first zero even with a 0.1 mm gap (no minimum gap in the Modelica law)
        a.advance(
            &p,
            &step(5.6e-3, 1e-4, (-100.0, 100.0), (1e-4, 1e-4)),
            &mut ev,
        )
        .unwrap();
        assert!(
            matches!(events_of(&ev)[..], [ArcEvent::Extinction(t, _)] if (t - 5.65e-3).abs() < 1e-12)
        );
    }

    #[test]
    fn energy_of_a_constant_voltage_and_a_linear_current_matches_the_hand_calculation() {
        // constant 50 V (V0 = Vmax), current 1000 A -> 200 A over 1 ms: 50 x 600 A x 1 ms = 30 J
        let p = ArcParams {
            law: ArcLaw::Opener {
                v0: 50.0,
                dvdt: 1.0,
                vmax: 50.0,
            },
            ..ArcParams::default()
        };
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        a.advance(&p, &step(0.0, 1e-3, (1000.0, 200.0), (1e-3, 2e-3)), &mut ev)
            .unwrap();
        assert!((a.energy - 30.0).abs() < 1e-12, "{}", a.energy);
        assert!((a.duration - 1e-3).abs() < 1e-18);
    }

    #[test]
    fn plates_enter_at_the_gap_threshold_and_the_voltage_reaches_the_full_stack() {
        let p = ArcParams::default();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        // gap opens at 10 mm/ms: 4 mm at 0.4 ms, before the 1 ms delay
        a.advance(&p, &step(0.0, 1e-3, (2e3, 2e3), (0.0, 10e-3)), &mut ev)
            .unwrap();
        let got = events_of(&ev);
        assert_eq!(got[0], ArcEvent::Ignition(0.0, 2e3));
        let ArcEvent::PlatesEntered(t) = got[1] else {
            panic!("{got:?}")
        };
        assert!((t - 0.4e-3).abs() < 1e-15);
        // then 2 ms at 10 mm: U = 20 + 12 x 25 + 1.5e3 x 0.01 = 335 V, reached through the lag
        for k in 1..=20 {
            a.advance(
                &p,
                &step(
                    1e-3 + 1e-4 * f64::from(k - 1),
                    1e-4,
                    (2e3, 2e3),
                    (10e-3, 10e-3),
                ),
                &mut ev,
            )
            .unwrap();
        }
        assert!((a.magnitude - 335.0).abs() < 1e-6, "{}", a.magnitude);
        assert_eq!(a.in_plates, Some(p.plate_entry_time));
    }

    #[test]
    fn separation_below_the_minimum_current_opens_without_arc_and_reclosing_shorts_the_arc() {
        let p = ArcParams::default();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        a.advance(&p, &step(0.0, 1e-4, (0.2, 0.1), (0.0, 1e-4)), &mut ev)
            .unwrap();
        assert_eq!(events_of(&ev), vec![ArcEvent::OpenedWithoutArc(0.0)]);
        let mut b = ArcState::new();
        b.advance(&p, &step(0.0, 1e-4, (900.0, 900.0), (0.0, 1e-4)), &mut ev)
            .unwrap();
        // bounce: the gap closes again at 0.15 ms
        b.advance(
            &p,
            &step(1e-4, 1e-4, (900.0, 900.0), (1e-4, -1e-4)),
            &mut ev,
        )
        .unwrap();
        assert!(
            matches!(events_of(&ev)[..], [ArcEvent::Reclosed(t)] if (t - 1.5e-4).abs() < 1e-15),
            "{ev:?}"
        );
        assert_eq!(b.phase, ArcPhase::Closed);
        assert!((b.duration - 1.5e-4).abs() < 1e-15);
        assert_eq!(b.voltage(&p, 900.0), 0.0);
    }

    #[test]
    fn one_large_step_equals_many_small_ones() {
        // i = 5 kA - 1 A/ns t and gap = 2 mm/ms t are linear in time, so one 6 ms step and 600 steps of
        // 10 us see the same inputs; the exact piecewise integration must agree up to rounding.
        let p = ArcParams::default();
        let run = |n: u32| {
            let h = 6e-3 / f64::from(n);
            let mut a = ArcState::new();
            let mut ev = ArcEvents::new();
            let mut log = Vec::new();
            for k in 0..n {
                let t0 = h * f64::from(k);
                let i = |t: f64| 5e3 - 1e6 * t;
                let g = |t: f64| 2.0 * t;
                a.advance(
                    &p,
                    &step(t0, h, (i(t0), i(t0 + h)), (g(t0), g(t0 + h))),
                    &mut ev,
                )
                .unwrap();
                log.extend(ev.iter().copied());
                if a.phase == ArcPhase::Open {
                    break;
                }
            }
            (a, log)
        };
        let (big, big_log) = run(1);
        let (small, small_log) = run(600);
        assert_eq!(big_log.len(), 3, "{big_log:?}");
        assert_eq!(small_log.len(), 3, "{small_log:?}");
        for (x, y) in big_log.iter().zip(&small_log) {
            assert_eq!(std::mem::discriminant(x), std::mem::discriminant(y));
            assert!((x.time() - y.time()).abs() < 1e-12, "{x:?} vs {y:?}");
        }
        // the 1 ms delay comes before the 4 mm gap (at 2 ms)
        assert!(matches!(big_log[1], ArcEvent::PlatesEntered(t) if (t - 1e-3).abs() < 1e-15));
        assert!(matches!(big_log[2], ArcEvent::Extinction(t, _) if (t - 5e-3).abs() < 1e-15));
        assert!((big.energy - small.energy).abs() < 1e-10 * big.energy);
        assert!((big.duration - small.duration).abs() < 1e-15);
        // order of magnitude: some 300 V over 5 ms of a 5 kA ramp to zero is a few kJ
        assert!(big.energy > 1e3 && big.energy < 1e4, "{}", big.energy);
    }

    #[test]
    fn bad_input_leaves_the_state_unchanged() {
        let p = ArcParams::default();
        let mut a = ArcState::new();
        let mut ev = ArcEvents::new();
        let before = a.clone();
        assert!(matches!(
            a.advance(&p, &step(0.0, 1e-4, (f64::NAN, 0.0), (0.0, 1e-3)), &mut ev),
            Err(ArcError::BadInput("i0", _, _))
        ));
        assert!(
            a.advance(&p, &step(0.0, 0.0, (1.0, 1.0), (0.0, 0.0)), &mut ev)
                .is_err()
        );
        assert_eq!(a, before);
        assert!(p.validate().is_ok());
        let bad = ArcParams {
            tau: 0.0,
            ..ArcParams::default()
        };
        assert_eq!(bad.validate(), Err(ArcError::BadParam("tau", 0.0)));
    }
}
