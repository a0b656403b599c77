//! The trip mechanism of the pole (DESIGN 5.1) as the rigid-flexible multibody system of the model file
//! `fmu/resources/mccb.toml`, driven by the breaker's loads:
//!
//! - the armature pull F_em(i, gap) of Eq. (10) at `armature/pole`, towards `ground/core`, with the air
//!   gap taken from the armature's position (the return-spring preload is calibrated from Ii);
//! - the Holm repulsion of Eq. (15) at the contact point `arm/K` along the contact normal, with the contact
//!   force F_K of the compliant contact `contact_K` (the mechanism's, not a constant);
//! - the loop (Lorentz) force of Eq. (16), Biot-Savart over the conductor path of the model file's
//!   `[conductor]` table, tabulated over the contact angle once per instantiation, as resultant force and
//!   torque on the arm and, on a flexible arm, as modal forces of the distributed load;
//! - the uniform thermal curvature of the bimetal cantilever, kappa = 2 f(T) / l^2 with the free tip
//!   deflection f(T) of Eq. (11), so that the cantilever's free tip moves by f(T) and its blocked tip
//!   force is that of Eq. (11).
//!
//! Three modes keep long thermal runs cheap without giving up the dynamics where they matter:
//!
//! - **Static**: latched and closed, the configuration is a static equilibrium of the loads. While the
//!   bimetal's free tip has not reached the trip bar, and the armature pull and the electrodynamic force
//!   stay below the loads that would move anything (the armature preload; half the contact force), that
//!   equilibrium does not change and nothing is computed. Once the bimetal pushes, the mechanism
//!   follows its path of latched static equilibria by continuation in the bimetal curvature
//!   (`Mechanism::creep`; quasi-static creep of bimetal, trip bar and latch: their inertia is
//!   negligible against the thermal time scale of seconds), with the latch-face Coulomb friction at
//!   impending slip. The path ends where T reaches the rounded edge of the latch face (located by
//!   the secant in the curvature; [`LimitReason::EdgeReached`] says why the path is not followed into
//!   the contact law's edge ramp): the latch lets the cradle go there, and the mechanism switches to
//!   dynamics from the last equilibrium.
//! - **Dynamic**: the generalized-alpha integration of the multibody engine, with events for contact
//!   separation, latch release and the open stop.
//! - **Rest**: after a trip, once the mechanism has come to rest, its configuration is held.
//!
//! A dynamic phase of a latched mechanism that has come to rest with all loads below their thresholds
//! (a blow-open that re-closed, an armature pull that fell back) returns to Static.

use crate::breaker::params::Springs;
use crate::flex::{FlexBodySpec, ProjectedLoad, Section};
use crate::math::{Vec2, cross, rot};
use crate::mbd::model_file::{BuildOptions, ForceSpec, ModelFile};
use crate::mbd::{
    ConstraintEval, ConstraintKind, Direction, EventResponse, EventSource, ForceElement,
    Integrator, MbdError, MbsProblem, Settings, Stop, System, Topology,
};
use crate::physics::bimetal::Bimetal;
use crate::physics::contact::ContactPair;
use crate::physics::lorentz::{LoopGeometry, LorentzError, LorentzLoop, LorentzTable, Segment};
use crate::physics::magnetic::MagneticCircuit;
use serde::{Deserialize, Serialize};

/// Smallest air gap used in the magnet law, m (the armature's closed stop leaves more).
const MIN_AIR_GAP: f64 = 2e-5;
/// Contact angle range of the Lorentz table, rad (beyond the open stop of any plausible model).
const LORENTZ_THETA_MAX: f64 = 1.4;
/// Grid points of the Lorentz table.
const LORENTZ_POINTS: usize = 57;
/// Kinetic energy below which the mechanism counts as at rest, J (a 10 g arm at 1.4 mm/s).
const REST_ENERGY: f64 = 1e-8;
/// Time the mechanism must stay at rest before it is held, s.
const REST_TIME: f64 = 2e-3;
/// Fraction of the closed contact force that the electrodynamic force may reach before the dynamics
/// are integrated (below it the contact stays closed with a statically reduced contact force).
pub const BLOW_OPEN_WAKE: f64 = 0.5;
/// Tolerance of the static equilibrium: largest generalized-force residual, N or N m (forces in the
/// mechanism are 1-100 N; stiff Hertz contacts leave a round-off floor near 1e-9 N).
const STATIC_TOL: f64 = 1e-7;
/// Newton iterations allowed for a static equilibrium.
const STATIC_ITER: usize = 60;
/// Free-deflection tolerance of the limit point of the creep path, m (a push of 2e-5 N on the
/// 22 kN/m bimetal tip).
const CREEP_TOL: f64 = 1e-9;
/// Largest slide of T on the latch face in one accepted increment of the creep path, m: a larger one
/// is a jump to another branch, not a neighbour.
const CREEP_MAX_SLIDE: f64 = 2e-5;
/// Largest change of the bimetal push in one accepted increment of the creep path, N.
const CREEP_MAX_PUSH: f64 = 0.2;
/// Fraction of the continuity bounds ([`CREEP_MAX_SLIDE`], [`CREEP_MAX_PUSH`]) that the next
/// increment of the creep path aims at, at the rates of the last one.
const CREEP_SAFETY: f64 = 0.8;
/// Most increments (static solves) one continuation of the creep path may take: a backstop that
/// makes every continuation end. With a bimetal bent far beyond what the mechanism allows (a specific
/// deflection 1000 times the default, found by a parameter fuzz; the calibration now refuses it) the
/// halving and doubling of the increment went on for minutes inside fmi2ExitInitializationMode.
/// Measured in tests/breaker_creep.rs and tests/breaker_release.rs: at most 73 increments per
/// continuation, the diagnostic frictionless path into the latch face's edge ramp included (104, and
/// 1687 in that path, with the halving and doubling before session 25's step control).
const CREEP_MAX_INCREMENTS: usize = 10_000;
/// Free-deflection change below which the held creep equilibrium is not solved again, m (a push of
/// 0.45 mN on the bimetal tip): the release is then located to within this much deflection.
const CREEP_SKIP: f64 = 2e-8;
/// Time after the latch release after which an opened mechanism is held open even if parts still
/// move (the bimetal still pushing the loose trip bar), s, provided the arm lies on its open stop and
/// K moves slower than [`HOLD_SPEED`]: the opening takes 3-8 ms (DESIGN 5.1), nothing the outputs
/// show changes afterwards.
const HOLD_AFTER: f64 = 30e-3;
/// Speed of K below which an arm on its open stop counts as resting there, m/s.
const HOLD_SPEED: f64 = 1e-3;
/// Largest internal step of the mechanism integrator, s: slow phases (the bimetal pushing the trip bar
/// and latch over seconds) take steps this long; the error control shortens them for the fast ones.
const MAX_STEP: f64 = 1e-4;

/// How the mechanism is built.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Flexible bodies as in the model file (`true`) or all rigid except the bimetal (`false`).
    pub flexible: bool,
    /// Retained fixed-interface modes per flexible body (`None`: as in the file).
    pub modes: Option<usize>,
    /// Relative tolerance of the integrator's error control.
    pub rtol: f64,
    /// Spectral radius at infinity of generalized-alpha.
    pub rho_inf: f64,
    /// The main and contact springs, replacing the file's `main_spring` and `contact_spring`
    /// (`None`: as in the file).
    pub springs: Option<Springs>,
}

/// The loads' parameters that the breaker owns.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadParams {
    /// The main contacts (Holm force).
    pub contact: ContactPair,
    /// The magnetic circuit of the instantaneous release.
    pub magnet: MagneticCircuit,
    /// Air gap of the armature at rest, m (from the model geometry: the calibration uses it).
    pub armature_gap: f64,
}

/// Why the mechanism cannot be built or advanced.
#[derive(Clone, Debug, PartialEq)]
pub enum MechanismError {
    /// The model file is invalid or lacks a part the breaker needs.
    Model(String),
    /// The engine failed.
    Engine(MbdError),
    /// The conductor path is invalid.
    Lorentz(LorentzError),
    /// The mechanism has no static equilibrium on its stops (the springs and loads push it off a
    /// stop it should rest on): the parameters, not the model file.
    NotHeld(String),
}

impl std::fmt::Display for MechanismError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Model(m) => write!(f, "mechanism model: {m}"),
            Self::Engine(e) => write!(f, "mechanism: {e}"),
            Self::Lorentz(e) => write!(f, "conductor path: {e}"),
            Self::NotHeld(m) => write!(f, "mechanism not in static equilibrium on its stops: {m}"),
        }
    }
}

impl From<MbdError> for MechanismError {
    fn from(e: MbdError) -> Self {
        Self::Engine(e)
    }
}

/// The mode of the mechanism.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Latched and closed: held in static equilibrium.
    Static,
    /// Integrated in time.
    Dynamic,
    /// Tripped and at rest: held.
    Rest,
}

/// Indices of the parts the breaker drives and reads.
#[derive(Clone, Debug)]
struct Parts {
    arm: usize,
    arm_dof: usize,
    arm_modes: usize,
    k_marker: usize,
    contact_k: usize,
    latch_face: usize,
    /// Direction along the latch face in which T slides off it: +1 when the release end is the face's
    /// s_max, -1 when it is s_min (the nearer end to T in the closed state).
    latch_dir: f64,
    pole: usize,
    core: usize,
    bimetal_dof: usize,
    bimetal_modes: usize,
    bimetal_bar: usize,
    /// The open stop of the arm as a rigid stop (its constraint row) ...
    open_stop: Option<usize>,
    /// ... or as a compliant contact (its contact index).
    open_pad: Option<usize>,
    /// Constraint row of the armature's rest stop.
    armature_rest: Option<usize>,
    /// Constraint indices of the stops that may change their state on the latched creep path (the
    /// rest stops of trip bar and latch); any other stop changing ends the path.
    creep_stops: Vec<usize>,
}

/// Modal forces of the Lorentz load on a flexible arm per unit i^2, tabulated over theta_K (linear
/// interpolation: the modal share is a small correction to the resultant of [`LorentzTable`]).
#[derive(Clone, Debug)]
struct ModalLorentz {
    step: f64,
    /// Per grid point, one value per mode, N/A^2 per unit modal coordinate.
    rows: Vec<Vec<f64>>,
}

impl ModalLorentz {
    fn add(&self, theta: f64, scale: f64, out: &mut [f64]) {
        let x = (theta / self.step).clamp(0.0, (self.rows.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.rows.len() - 2);
        let w = x - k as f64;
        for (j, o) in out.iter_mut().enumerate() {
            *o += scale * ((1.0 - w) * self.rows[k][j] + w * self.rows[k + 1][j]);
        }
    }
}

/// The load model: everything needed to evaluate the breaker's forces on the mechanism.
#[derive(Clone, Debug)]
struct Loads {
    p: LoadParams,
    /// |core - pole| at rest, m.
    dist_rest: f64,
    lorentz: LorentzTable,
    arm_modal: Option<ModalLorentz>,
    /// Pivot of the arm (the shaft axis), m.
    pivot: Vec2,
    /// Frame angle of the arm in the closed state, rad.
    arm_theta0: f64,
    /// Bimetal load per unit thermal curvature.
    thermal: ProjectedLoad,
    /// Free length of the bimetal, m.
    bimetal_length: f64,
}

/// The time-dependent inputs of one advance: i(t) = i0 + di (t - t0) and the bimetal curvature.
#[derive(Clone, Copy, Debug)]
struct Drive {
    /// Breaker time of the engine's t = 0, s.
    t_offset: f64,
    t0: f64,
    i0: f64,
    di: f64,
    /// Thermal curvature of the bimetal, 1/m.
    kappa: f64,
    /// Coulomb friction of the latch face at impending slip (the quasi-static creep path, where the
    /// regularized law of the engine sees zero speed): T slides towards the face end.
    slip: bool,
}

impl Drive {
    fn current(&self, t_engine: f64) -> f64 {
        self.i0 + self.di * (t_engine + self.t_offset - self.t0)
    }
}

/// Adds a point force `force` (N, world) at marker `m` to the generalized forces.
fn add_point_force(sys: &System, m: usize, q: &[f64], v: &[f64], force: Vec2, f: &mut [f64]) {
    let mk = &sys.markers[m];
    let Some(d) = mk.dof() else { return };
    let ms = mk.eval(q, v);
    f[d] += force.x;
    f[d + 1] += force.y;
    let moment = cross(ms.w, force);
    f[d + 2] += moment;
    for j in 0..mk.modes() {
        let c = mk.modal_column(&ms, j);
        f[d + 3 + j] += c[0] * force.x + c[1] * force.y + c[2] * moment;
    }
}

/// Normal force of compliant contact `c` at positions `q` without its damping part, N (0 when apart).
fn contact_force(sys: &System, c: usize, q: &[f64], v: &[f64]) -> f64 {
    let ct = &sys.contacts[c];
    let st = ct.state(&sys.markers, q, v);
    let inside = ct.face.is_none_or(|(a, b)| (a..=b).contains(&st.s));
    let delta = -st.gap.value;
    if delta > 0.0 && inside {
        ct.stiffness * delta.powf(ct.exponent)
    } else {
        0.0
    }
}

/// Adds a point force `force` (N, world) acting at world point `p` on the body of marker `m` (the
/// point moves with the marker's frame, on a flexible body with its FE node) to the generalized forces.
fn add_force_at(sys: &System, m: usize, q: &[f64], v: &[f64], p: Vec2, force: Vec2, f: &mut [f64]) {
    let mk = &sys.markers[m];
    let Some(d) = mk.dof() else { return };
    let ms = mk.eval(q, v);
    let offset = p - ms.r;
    f[d] += force.x;
    f[d + 1] += force.y;
    let moment = cross(ms.w + offset, force);
    f[d + 2] += moment;
    for j in 0..mk.modes() {
        let c = mk.modal_column(&ms, j);
        f[d + 3 + j] += c[0] * force.x + c[1] * force.y + c[2] * moment;
    }
}

/// Adds the Coulomb friction of the latch face at impending slip of T towards the face's release end
/// (`dir` of [`Parts::latch_dir`]) into `f`: mu F_n along the face tangent, on the cradle at T against
/// the slip and on the latch at the contact point T, with F_n the
/// elastic normal force scaled by the face edge ramp, as in [`crate::mbd::Contact::add`] at a saturated
/// tanh (the engine regularizes the friction with tanh(v_t / v_reg), v_reg = 1 mm/s, so that at the
/// creep speeds of a thermal release, micrometres per second, it would carry almost none of it).
fn add_latch_friction(sys: &System, c: usize, dir: f64, q: &[f64], f: &mut [f64]) {
    let ct = &sys.contacts[c];
    if ct.friction <= 0.0 {
        return;
    }
    let zero = vec![0.0; q.len()];
    let st = ct.state(&sys.markers, q, &zero);
    let delta = -st.gap.value;
    let w = ct.face_factor(st.s);
    if delta <= 0.0 || w == 0.0 {
        return;
    }
    let ft = dir * ct.friction * w * ct.stiffness * delta.powf(ct.exponent);
    let p = sys.markers[ct.mj].eval(q, &zero).r;
    add_point_force(sys, ct.mj, q, &zero, st.t * (-ft), f);
    add_force_at(sys, ct.mi, q, &zero, p, st.t * ft, f);
}

impl Loads {
    /// Adds the breaker's loads at engine time `t` into `f`.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &self,
        sys: &System,
        ix: &Parts,
        dr: &Drive,
        t: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
    ) {
        let i = dr.current(t);
        let i2 = i * i;
        // armature pull, Eq. (10)
        let pole = sys.markers[ix.pole].eval(q, v).r;
        let d = sys.markers[ix.core].point - pole;
        let dist = d.norm();
        if dist > 0.0 && i != 0.0 {
            let gap = (self.p.armature_gap + dist - self.dist_rest).max(MIN_AIR_GAP);
            let pull = self.p.magnet.force(i, gap);
            add_point_force(sys, ix.pole, q, v, d * (pull / dist), f);
        }
        if i2 > 0.0 {
            // Holm repulsion at K, Eq. (15), along the contact normal; carried on through the molten
            // bridge over the first micrometres of separation (`ContactPair::repulsion`)
            let st = sys.contacts[ix.contact_k].state(&sys.markers, q, v);
            if st.gap.value < self.p.contact.bridge_length {
                let fk = contact_force(sys, ix.contact_k, q, v);
                let holm = self.p.contact.repulsion(i, fk, st.gap.value);
                add_point_force(sys, ix.k_marker, q, v, st.n * holm, f);
            }
            // loop force, Eq. (16): resultant on the frame, modal share on a flexible arm
            let d0 = ix.arm_dof;
            let theta = q[d0 + 2] - self.arm_theta0;
            let s = self.lorentz.at(theta);
            let force = s.force * i2;
            let origin = Vec2::new(q[d0], q[d0 + 1]);
            f[d0] += force.x;
            f[d0 + 1] += force.y;
            f[d0 + 2] += s.torque * i2 + cross(self.pivot - origin, force);
            if let Some(m) = &self.arm_modal {
                m.add(theta, i2, &mut f[d0 + 3..d0 + 3 + ix.arm_modes]);
            }
        }
        if dr.slip {
            add_latch_friction(sys, ix.latch_face, ix.latch_dir, q, f);
        }
        // thermal curvature of the bimetal
        if dr.kappa != 0.0 {
            let b = ix.bimetal_dof;
            let k = ix.bimetal_modes;
            let (qb, fb) = (&q[b + 3..b + 3 + k], &mut f[b..b + 3 + k]);
            self.thermal
                .add_generalized_force(q[b + 2], qb, dr.kappa, fb);
        }
    }

    /// Curvature of the bimetal whose free tip deflection is `deflection` (m), 1/m.
    fn kappa(&self, deflection: f64) -> f64 {
        2.0 * deflection / (self.bimetal_length * self.bimetal_length)
    }
}

/// The system with the breaker's loads: what the integrator and the static solver see.
struct Driven<'a> {
    sys: &'a mut System,
    ix: &'a Parts,
    loads: &'a Loads,
    drive: Drive,
}

impl MbsProblem for Driven<'_> {
    fn n_q(&self) -> usize {
        self.sys.n_q()
    }
    fn n_c(&self) -> usize {
        self.sys.n_c()
    }
    fn n_events(&self) -> usize {
        self.sys.n_events()
    }
    fn initial_topology(&self) -> Topology {
        self.sys.initial_topology()
    }
    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        self.sys.initial_state()
    }
    fn mass(&self, q: &[f64], m: &mut [f64]) {
        self.sys.mass(q, m);
    }
    fn mass_times(&self, q: &[f64], a: &[f64], out: &mut [f64]) {
        self.sys.mass_times(q, a, out);
    }
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], topo: &Topology, f: &mut [f64]) {
        self.sys.forces(t, q, v, topo, f);
        self.loads.add(self.sys, self.ix, &self.drive, t, q, v, f);
    }
    fn force_jacobians(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        topo: &Topology,
        k: &mut [f64],
        c: &mut [f64],
    ) {
        self.sys.force_jacobians(t, q, v, topo, k, c);
        if self.drive.slip {
            // the friction of the creep path: K = -dQ/dq by central differences (only static
            // solves use it). It depends on the coordinates of the latch face's two bodies alone:
            // the other columns of the difference are exactly zero and are not formed
            let n = q.len();
            let c_latch = self.ix.latch_face;
            let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
            let mut qe = q.to_vec();
            let face = &self.sys.contacts[c_latch];
            let dofs = |mk: usize| {
                let m = &self.sys.markers[mk];
                m.body
                    .map_or(0..0, |_| m.first_dof..m.first_dof + 3 + m.modes())
            };
            let (ri, rj) = (dofs(face.mi), dofs(face.mj));
            let cols = ri.clone().chain(rj.filter(|c| !ri.contains(c)));
            for col in cols {
                let h = 1e-9 * q[col].abs().max(1e-3);
                fp.iter_mut().for_each(|x| *x = 0.0);
                fm.iter_mut().for_each(|x| *x = 0.0);
                qe[col] = q[col] + h;
                add_latch_friction(self.sys, c_latch, self.ix.latch_dir, &qe, &mut fp);
                qe[col] = q[col] - h;
                add_latch_friction(self.sys, c_latch, self.ix.latch_dir, &qe, &mut fm);
                qe[col] = q[col];
                for row in 0..n {
                    k[row * n + col] -= (fp[row] - fm[row]) / (2.0 * h);
                }
            }
        }
    }
    fn constraints(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: Option<&[f64]>,
        topo: &Topology,
        out: &mut ConstraintEval,
    ) {
        self.sys.constraints(t, q, v, lambda, topo, out);
    }
    fn events(&self, t: f64, q: &[f64], v: &[f64], lambda: &[f64], topo: &Topology, g: &mut [f64]) {
        self.sys.events(t, q, v, lambda, topo, g);
    }
    fn event_direction(&self, i: usize) -> Direction {
        self.sys.event_direction(i)
    }
    fn handle_event(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        topo: &mut Topology,
    ) -> EventResponse {
        self.sys.handle_event(i, t, q, v, lambda, topo)
    }
    fn release_pulling(&mut self, lambda: &[f64], topo: &mut Topology) -> Vec<usize> {
        self.sys.release_pulling(lambda, topo)
    }
    fn is_inactive_gap(&self, i: usize, topo: &Topology) -> bool {
        self.sys.is_inactive_gap(i, topo)
    }
    fn event_on_interpolant(&self, i: usize, topo: &Topology) -> bool {
        self.sys.event_on_interpolant(i, topo)
    }
    fn coordinate_owners(&self) -> Vec<(String, std::ops::Range<usize>)> {
        self.sys.coordinate_owners()
    }

    fn angle_radii(&self) -> Vec<f64> {
        self.sys.angle_radii()
    }
}

/// Something the mechanism did inside an advance (breaker time, s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MechEvent {
    /// The latch face let go of the cradle.
    LatchReleased(f64),
    /// The contacts parted.
    Separated(f64),
    /// The contacts touched again.
    Touched(f64),
    /// The contact arm reached its open stop (speed of K, m/s).
    OpenStop(f64, f64),
    /// The mechanism came to rest after a trip.
    AtRest(f64),
    /// The armature left its rest stop.
    ArmatureMoving(f64),
}

/// One static equilibrium of the latched creep path (see `Mechanism::creep`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CreepPoint {
    /// Thermal curvature of the bimetal, 1/m.
    pub kappa: f64,
    /// Free tip deflection of the bimetal for that curvature, m.
    pub free_deflection: f64,
    /// Push of the bimetal tip on the trip bar, N.
    pub push: f64,
    /// Force of the trip bar on the latch lift point, N.
    pub bar_latch: f64,
    /// Normal force of the latch face on T (with the edge ramp), N.
    pub latch_force: f64,
    /// Position of T on the latch face, m, counted towards its release end (the face coordinate s,
    /// with its sign reversed when T slides off at the model file's s_min instead of s_max).
    pub latch_s: f64,
    /// Penetration of T into the latch face, m.
    pub latch_penetration: f64,
}

/// The equilibrium found by one increment of the creep path (kept or not) against the held one:
/// T's position on the latch face before and after and the start of the face's edge (m, counted as
/// [`CreepPoint::latch_s`]), and the change of the bimetal push (N).
#[derive(Clone, Copy, Debug)]
struct Trial {
    s_before: f64,
    s_after: f64,
    edge_start: f64,
    push: f64,
}

impl Trial {
    /// The larger of T's slide and the push's change as fractions of their continuity bounds
    /// ([`CREEP_MAX_SLIDE`], [`CREEP_MAX_PUSH`]): above 1 the increment is a jump.
    fn used(self) -> f64 {
        ((self.s_after - self.s_before).abs() / CREEP_MAX_SLIDE).max(self.push / CREEP_MAX_PUSH)
    }
}

/// Why the latched creep path ends.
#[derive(Clone, Debug, PartialEq)]
pub enum LimitReason {
    /// The static solver finds no equilibrium next to the last one, even from a start within the
    /// curvature tolerance (the message of the solver).
    NoEquilibrium(String),
    /// The equilibrium next to the last one no longer has the latch face carrying T (off the face, or
    /// a stop of cradle, shaft or arm changed: the cradle is not held).
    Unlatched,
    /// The solver converged to an equilibrium that is not a neighbour of the last one (a jump of T on
    /// the face or of the push beyond the continuity bounds).
    Jump,
    /// T has slid to the start of the rounded edge of the latch face. The flat face ends there; the
    /// contact law's edge ramp (a smoothing for the dynamics: the force fades with s, its normal does
    /// not turn with the edge) would carry the cradle further on a penetration that grows without
    /// bound, where the rounded edge of the real latch turns its normal and pushes the latch open.
    /// Integrating from here with the model's face does not give that snap either: below 1 mm/s its
    /// regularized friction mu F_n tanh(v_t / v_reg) is a viscous damper of mu F_n / v_reg = 1.2 kN s/m
    /// at T, and the latch creeps through the 0.2 mm edge at the bimetal's pace (measured at 2 Ir:
    /// 11.5 s, T from 0.800 to 0.981 mm, the push rising from 6.28 to 6.58 N). So the latch face is
    /// taken out at this point and the opening is integrated from the last equilibrium.
    EdgeReached,
}

/// How a creep along the latched static path ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Creep {
    /// The latch holds at the target curvature.
    Held,
    /// The path has a limit point below the target: the first curvature without a latched
    /// neighbouring equilibrium (1/m, within [`Mechanism::creep_tolerance`] of the last one that has
    /// it, which is the held state).
    Limit {
        /// Curvature of the limit point, 1/m.
        kappa: f64,
        /// Why the path ends there.
        reason: LimitReason,
    },
    /// The continuation took the most increments allowed (10 000) without reaching the target: the
    /// held state is the last equilibrium, at curvature `kappa` (1/m).
    Stalled {
        /// Curvature of the last equilibrium, 1/m.
        kappa: f64,
    },
}

/// Kinematic outputs of the mechanism at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// Opening angle theta_K of the arm about its pivot, rad.
    pub angle: f64,
    /// Contact gap, m (0 while touching).
    pub gap: f64,
    /// Distance of K from its closed position, m.
    pub displacement: f64,
    /// Speed of K, m/s.
    pub velocity: f64,
    /// Magnitude of the acceleration of K, m/s^2.
    pub acceleration: f64,
    /// Mechanical contact force at K (compliant contact law, without the static electrodynamic
    /// correction of the Static mode), N.
    pub contact_force: f64,
    /// Elastic deflection of K normal to the arm's frame axis, m (0 when rigid).
    pub tip_deflection: f64,
    /// Armature air gap, m.
    pub armature_gap: f64,
    /// Push of the bimetal tip on the trip bar, N.
    pub bimetal_push: f64,
    /// The latch face still carries the cradle.
    pub latched: bool,
    /// The contacts touch.
    pub closed: bool,
}

/// The mechanism's complete variable state (what an FMU snapshot must carry).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MechState {
    /// Mode.
    pub mode: Mode,
    /// Breaker time of the engine's t = 0, s.
    pub t_offset: f64,
    /// Held configuration (Static, Rest), m, rad.
    pub q_held: Vec<f64>,
    /// Topology of the held configuration.
    pub topo_held: Topology,
    /// Integrator state: filled by [`Mechanism::snapshot`] (the live state is in the integrator).
    pub integrator: Option<crate::mbd::State>,
    /// Breaker time since which the dynamic mechanism has been at rest, s (-1 when moving).
    pub quiet_since: f64,
    /// The latch has released.
    pub released: bool,
    /// The open stop has been reached once.
    pub at_open_stop: bool,
    /// The latch face has been taken out at the limit point of the thermal creep path.
    pub latch_disengaged: bool,
    /// Breaker time of the latch release, s (-1 before).
    pub release_time: f64,
    /// The armature has left its rest stop in this dynamic phase.
    #[serde(default)]
    pub armature_moved: bool,
    /// Thermal curvature of the bimetal at the held equilibrium of the creep path, 1/m.
    #[serde(default)]
    pub creep_kappa: f64,
    /// Steps, rejected steps and Newton iterations of integrators before the present one.
    pub stats_base: [u64; 3],
    /// Kinematic outputs.
    pub kin: Kinematics,
}

/// The mechanism: the system, its integrator, the load model and the state.
#[derive(Clone)]
pub struct Mechanism {
    sys: System,
    integ: Integrator,
    ix: Parts,
    /// The load model: fixed once the mechanism is built, so copies share it (its Lorentz tables
    /// took a copy of the breaker about 2 us).
    loads: std::sync::Arc<Loads>,
    /// The variable state.
    pub st: MechState,
    /// Closed position of K, m.
    k0: Vec2,
    /// Contact force of the closed mechanism without current, N.
    fk0: f64,
    /// Distance of K from the arm pivot, m.
    r_k: f64,
    /// Calibrated armature pull at which the armature leaves its rest stop, N.
    armature_threshold: f64,
    /// Free length of the bimetal, m.
    bimetal_length: f64,
    /// Stiffness of the latch face contact as in the model, N/m^e.
    latch_stiffness: f64,
    /// The state of the last checkpoint.
    backup: Option<Backup>,
    /// The creep path goes on into the edge ramp of the latch face instead of ending at its start
    /// (diagnosis only: [`Mechanism::creep_path`]).
    follow_edge: bool,
}

/// A checkpoint of the mechanism's state (the integrator's without a valid factorization).
#[derive(Clone)]
struct Backup {
    st: MechState,
    integ: crate::mbd::State,
}

/// Writes the FMU's spring parameters into the model's `main_spring` and `contact_spring`. A model
/// without one of them (the minimal test model has no contact spring) runs with its own springs as
/// long as the parameters keep their start values.
fn set_springs(model: &mut ModelFile, sp: &Springs) -> Result<(), MechanismError> {
    let mut main = false;
    let mut contact = false;
    for f in &mut model.forces {
        match f {
            ForceSpec::Spring {
                name: Some(n),
                stiffness,
                damping,
                preload,
                ..
            } if n == "main_spring" => {
                *stiffness = sp.main_stiffness;
                *damping = sp.main_damping;
                *preload = sp.main_initial_tension;
                main = true;
            }
            ForceSpec::RotationalSpring {
                name: Some(n),
                stiffness,
                preload,
                ..
            } if n == "contact_spring" => {
                *stiffness = sp.contact_stiffness;
                *preload = sp.contact_preload;
                contact = true;
            }
            _ => {}
        }
    }
    // a model without the named spring keeps its own springs; a value other than the start value
    // would then act on nothing, which is an error rather than silently ignored
    let d = Springs::default();
    let main_set = (sp.main_stiffness, sp.main_initial_tension, sp.main_damping)
        != (d.main_stiffness, d.main_initial_tension, d.main_damping);
    if !main && main_set {
        return Err(MechanismError::Model(
            "spring.main.* differ from their start values, but the model has no spring `main_spring` \
             (type \"spring\") to apply them to"
                .into(),
        ));
    }
    let contact_set =
        (sp.contact_stiffness, sp.contact_preload) != (d.contact_stiffness, d.contact_preload);
    if !contact && contact_set {
        return Err(MechanismError::Model(
            "spring.contact.* differ from their start values, but the model has no rotational \
             spring `contact_spring` (type \"rotational_spring\") to apply them to"
                .into(),
        ));
    }
    Ok(())
}

fn need<T>(x: Option<T>, what: &str) -> Result<T, MechanismError> {
    x.ok_or_else(|| MechanismError::Model(format!("the breaker needs {what}")))
}

fn v2(p: &[f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

fn polyline(points: &[[f64; 2]]) -> Vec<Segment> {
    points
        .windows(2)
        .map(|w| Segment::new(v2(&w[0]), v2(&w[1])))
        .collect()
}

impl Mechanism {
    /// Builds the mechanism from `model` with `opt`, sets the armature preload (force at the pole, N)
    /// and the thermal dial gap (m), and settles the closed state into static equilibrium.
    ///
    /// # Errors
    /// [`MechanismError`] when the model lacks a part, the conductor path is invalid or the closed state
    /// has no static equilibrium.
    pub fn new(
        model: &ModelFile,
        opt: &Options,
        lp: LoadParams,
        bimetal: &Bimetal,
    ) -> Result<Self, MechanismError> {
        let mut model = model.clone();
        model.settings.rtol = opt.rtol;
        model.settings.rho_inf = opt.rho_inf;
        model.settings.h_max = model.settings.h_max.max(MAX_STEP);
        if let Some(sp) = &opt.springs {
            set_springs(&mut model, sp)?;
        }
        let bim_entry = need(
            model
                .flex_bodies
                .iter_mut()
                .find(|b| b.spec.name == "bimetal"),
            "a flexible body `bimetal`",
        )?;
        // the strip's section from the breaker's parameters (Eq. (11) uses the same), its density
        // from the file
        let density = bim_entry
            .spec
            .sections
            .first()
            .map_or(8000.0, |s| s.density);
        bim_entry.spec.sections = vec![Section::rectangle(
            bimetal.youngs_modulus,
            density,
            bimetal.width,
            bimetal.thickness,
        )];
        let bimetal_length = polyline_length(&bim_entry.spec);
        let bimetal_spec = bim_entry.spec.clone();
        let options = BuildOptions {
            all_rigid: !opt.flexible,
            except: vec!["bimetal".to_string()],
            modes: opt.modes,
        };
        let mut sys = model.build_with(&options)?;
        let body = |n: &str| need(sys.body_index(n), &format!("a body `{n}`"));
        let marker = |n: &str| need(sys.marker_index(n), &format!("a marker `{n}`"));
        let contact = |n: &str| {
            need(
                sys.contacts.iter().position(|c| c.name == n),
                &format!("a contact `{n}`"),
            )
        };
        let arm = body("arm")?;
        let bimetal = body("bimetal")?;
        let modes = |b: usize| sys.flex_part(b).map_or(0, |p| p.reduced.mode_count());
        let latch_face = contact("latch_face")?;
        let contact_k = contact("contact_K")?;
        // the latch release is read from the latch face's opening and the contact separation from
        // the main contacts' (`Mechanism::on_event`): both must be located
        for c in [latch_face, contact_k] {
            let ct = &sys.contacts[c];
            if !ct.opening_event {
                return Err(MechanismError::Model(format!(
                    "contact `{}`: opening_event = false, but the breaker locates the {} on its \
                     opening",
                    ct.name,
                    if c == latch_face {
                        "latch release"
                    } else {
                        "contact separation"
                    }
                )));
            }
        }
        let latch_dir = {
            let face = &sys.contacts[latch_face];
            let zero = vec![0.0; sys.q0.len()];
            let s0 = face.state(&sys.markers, &sys.q0, &zero).s;
            match face.face {
                Some((a, b)) if s0 - a < b - s0 => -1.0,
                _ => 1.0,
            }
        };
        let ix = Parts {
            arm,
            arm_dof: sys.body_dof(arm),
            arm_modes: modes(arm),
            k_marker: marker("arm/K")?,
            contact_k,
            latch_face,
            latch_dir,
            pole: marker("armature/pole")?,
            core: marker("ground/core")?,
            bimetal_dof: sys.body_dof(bimetal),
            bimetal_modes: modes(bimetal),
            bimetal_bar: contact("bimetal_bar")?,
            open_stop: sys.constraint_index("open_stop"),
            open_pad: sys.contact_index("open_stop"),
            armature_rest: sys.constraint_index("armature_rest"),
            creep_stops: ["trip_bar_rest", "latch_rest"]
                .iter()
                .filter_map(|n| sys.constraint_index(n))
                .collect(),
        };
        let pivot = sys.markers[marker("ground/R")?].point;
        let cond = need(model.conductor.as_ref(), "a `[conductor]` table")?;
        let mut fixed = polyline(&cond.fixed);
        let arm_path = polyline(&cond.arm);
        fixed.extend(polyline(&cond.braid));
        let lloop = LorentzLoop::new(LoopGeometry {
            fixed,
            arm: arm_path,
            pivot,
            bridge: None,
            radius: cond.radius,
            subdivisions: 16,
        })
        .map_err(MechanismError::Lorentz)?;
        let lorentz = LorentzTable::new(&lloop, LORENTZ_THETA_MAX, LORENTZ_POINTS)
            .map_err(MechanismError::Lorentz)?;
        let q0 = sys.q0.clone();
        let zero = vec![0.0; q0.len()];
        let arm_theta0 = q0[ix.arm_dof + 2];
        let arm_modal = if ix.arm_modes > 0 {
            Some(modal_lorentz(&sys, &model, &ix, &lloop, arm_theta0)?)
        } else {
            None
        };
        let thermal = thermal_load(&sys, bimetal, &bimetal_spec)?;
        let pole0 = sys.markers[ix.pole].eval(&q0, &zero).r;
        let dist_rest = (sys.markers[ix.core].point - pole0).norm();
        // the rest air gap is the model's geometry
        let lp = LoadParams {
            armature_gap: dist_rest,
            ..lp
        };
        let k0 = sys.markers[ix.k_marker].eval(&q0, &zero).r;
        let r_k = (k0 - pivot).norm();
        let loads = Loads {
            p: lp,
            dist_rest,
            lorentz,
            arm_modal,
            pivot,
            arm_theta0,
            thermal,
            bimetal_length,
        };
        let settings: Settings = model.settings.clone();
        let topo = sys.initial_topology();
        let drive = Drive {
            t_offset: 0.0,
            t0: 0.0,
            i0: 0.0,
            di: 0.0,
            kappa: 0.0,
            slip: false,
        };
        let integ = {
            let mut p = Driven {
                sys: &mut sys,
                ix: &ix,
                loads: &loads,
                drive,
            };
            Integrator::new(&mut p, settings)?
        };
        let mut m = Self {
            sys,
            integ,
            ix,
            loads: std::sync::Arc::new(loads),
            st: MechState {
                mode: Mode::Static,
                t_offset: 0.0,
                q_held: q0,
                topo_held: topo,
                integrator: None,
                quiet_since: -1.0,
                released: false,
                at_open_stop: false,
                latch_disengaged: false,
                release_time: -1.0,
                armature_moved: false,
                creep_kappa: 0.0,
                stats_base: [0; 3],
                kin: Kinematics::default(),
            },
            k0,
            fk0: 0.0,
            r_k,
            armature_threshold: f64::INFINITY,
            bimetal_length,
            latch_stiffness: 0.0,
            backup: None,
            follow_edge: false,
        };
        m.latch_stiffness = m.sys.contacts[m.ix.latch_face].stiffness;
        m.settle(0.0, &drive)?;
        m.k0 = m.marker_position(m.ix.k_marker);
        m.fk0 = contact_force(&m.sys, m.ix.contact_k, &m.st.q_held, &zero);
        if m.fk0 <= 0.0 {
            return Err(MechanismError::Model(
                "the closed mechanism does not press the contacts together (F_K = 0)".into(),
            ));
        }
        m.update_kinematics();
        Ok(m)
    }

    fn marker_position(&self, mk: usize) -> Vec2 {
        let zero = vec![0.0; self.st.q_held.len()];
        self.sys.markers[mk].eval(&self.st.q_held, &zero).r
    }

    /// Static equilibrium of the held configuration under `drive` at breaker time `t`, with the rigid
    /// stops as an active set: a resting stop that would pull is released, a free stop that would be
    /// penetrated becomes resting, and the equilibrium is solved again.
    ///
    /// # Errors
    /// [`MechanismError::NotHeld`] when a resting stop would have to pull and, released, the
    /// mechanism finds no equilibrium off it (none at all, or only one inside the stop, so that the
    /// active set switches the stop back and forth); the error of the engine otherwise.
    fn settle(&mut self, t: f64, drive: &Drive) -> Result<(), MechanismError> {
        let mut topo = self.st.topo_held.clone();
        let mut q = self.st.q_held.clone();
        let mut p = Driven {
            sys: &mut self.sys,
            ix: &self.ix,
            loads: &self.loads,
            drive: Drive {
                t_offset: t,
                ..*drive
            },
        };
        let n = q.len();
        let zero = vec![0.0; n];
        let mut g = vec![0.0; p.n_events()];
        // the first pull of each stop released here (constraint, N), and the deepest penetration
        // of a stop after its release (constraint, m): the reason when no consistent set is found
        let mut pulls: Vec<(usize, f64)> = Vec::new();
        let mut back_in: Option<(usize, f64)> = None;
        for _ in 0..8 {
            let rep = match crate::mbd::static_equilibrium(
                &mut p,
                0.0,
                &mut q,
                &topo,
                STATIC_TOL,
                STATIC_ITER,
            ) {
                Ok(rep) => rep,
                Err(e) => {
                    return Err(match pulls.first() {
                        Some(&(c, pull)) => MechanismError::NotHeld(format!(
                            "the rigid stop `{}` would have to pull with {pull:.3} N to hold the \
                             mechanism, and released from it no static equilibrium was found \
                             off it ({e})",
                            p.sys.constraints[c].name
                        )),
                        None => e.into(),
                    });
                }
            };
            p.events(0.0, &q, &zero, &rep.lambda, &topo, &mut g);
            let mut changed = false;
            for (k, src) in p.sys.event_sources().iter().enumerate() {
                if let EventSource::Stop(s) = *src {
                    let row = p.sys.stops[s].constraint;
                    // resting: g is the normal force; free: g is the gap
                    if g[k] < -1e-12 {
                        if topo.active[row] {
                            if pulls.iter().all(|&(c, _)| c != row) {
                                pulls.push((row, -g[k]));
                            }
                        } else if pulls.iter().any(|&(c, _)| c == row)
                            && back_in.is_none_or(|(_, d)| -g[k] > d)
                        {
                            back_in = Some((row, -g[k]));
                        }
                        topo.active[row] = !topo.active[row];
                        changed = true;
                    }
                }
            }
            if !changed {
                self.st.q_held = q;
                self.st.topo_held = topo;
                return Ok(());
            }
        }
        Err(match back_in {
            Some((c, depth)) => {
                let pull = pulls
                    .iter()
                    .find(|&&(r, _)| r == c)
                    .map_or(0.0, |&(_, f)| f);
                MechanismError::NotHeld(format!(
                    "the rigid stop `{}` would have to pull with {pull:.3} N to hold the mechanism, \
                     and released from it the equilibrium found lies {:.3} um inside the stop: \
                     the springs and loads push the mechanism off this stop, and no equilibrium \
                     off it was found",
                    p.sys.constraints[c].name,
                    depth * 1e6
                ))
            }
            None => MechanismError::Model(
                "the rigid stops of the static equilibrium do not settle into a consistent set"
                    .into(),
            ),
        })
    }

    /// Sets the preload of the armature return spring so that its torque at rest balances an armature
    /// pull of `pull` (N) at the pole, and the thermal dial gap (m) between bimetal tip and trip bar.
    ///
    /// # Errors
    /// [`MechanismError::Model`] when the armature has no pivot or return spring, or the closed state
    /// cannot be settled again.
    pub fn calibrate(&mut self, pull: f64, dial_gap: f64) -> Result<(), MechanismError> {
        let armature = need(self.sys.body_index("armature"), "a body `armature`")?;
        let zero = vec![0.0; self.st.q_held.len()];
        let q = self.st.q_held.clone();
        // the armature's pivot: the revolute joint between it and the ground
        let pivot = self
            .sys
            .constraints
            .iter()
            .filter(|c| c.kind == ConstraintKind::Revolute)
            .find_map(|c| {
                let (a, b) = (&self.sys.markers[c.mi], &self.sys.markers[c.mj]);
                match (a.body, b.body) {
                    (None, Some(k)) if k == armature => Some(a.point),
                    (Some(k), None) if k == armature => Some(b.point),
                    _ => None,
                }
            });
        let pivot = need(pivot, "a revolute joint between ground and `armature`")?;
        let pole = self.sys.markers[self.ix.pole].eval(&q, &zero).r;
        let n = (self.sys.markers[self.ix.core].point - pole).normalize();
        // torque of a unit pull about the pivot
        let lever = cross(pole - pivot, n);
        let idx = need(
            self.sys.force_index("armature_spring"),
            "a force `armature_spring`",
        )?;
        let markers = &self.sys.markers;
        let ForceElement::RotationalSpring {
            mi,
            mj,
            k,
            free_angle,
            preload,
            ..
        } = &mut self.sys.forces[idx]
        else {
            return Err(MechanismError::Model(
                "`armature_spring` must be a rotational spring".into(),
            ));
        };
        let (si, sj) = (markers[*mi].eval(&q, &zero), markers[*mj].eval(&q, &zero));
        let sigma = if markers[*mj].body == Some(armature) {
            1.0
        } else {
            -1.0
        };
        // the spring acts on body j with torque -T, T = k (phi - phi0) + preload
        let phi = sj.phi - si.phi - *free_angle;
        *preload = sigma * lever * pull - *k * phi;
        self.armature_threshold = pull;
        // the thermal dial: the contact's clearance (negative point radius)
        self.sys.contacts[self.ix.bimetal_bar].point_radius = -dial_gap;
        let drive = Drive {
            t_offset: 0.0,
            t0: 0.0,
            i0: 0.0,
            di: 0.0,
            kappa: 0.0,
            slip: false,
        };
        self.settle(0.0, &drive)?;
        self.fk0 = contact_force(&self.sys, self.ix.contact_k, &self.st.q_held, &zero);
        self.update_kinematics();
        Ok(())
    }

    /// The complete variable state, for snapshots and serialization.
    #[must_use]
    pub fn snapshot(&self) -> MechState {
        let mut s = self.st.clone();
        s.integrator = Some(self.integ.state().clone());
        s
    }

    /// Takes over the integrator's workspaces of `other` ([`Integrator::adopt_workspace`]).
    pub fn adopt_workspace(&mut self, other: &mut Mechanism) {
        self.integ.adopt_workspace(&mut other.integ);
    }

    /// Restores a state taken by [`Mechanism::snapshot`] of a mechanism built the same way.
    ///
    /// # Errors
    /// [`MechanismError::Model`] when its dimensions do not fit.
    pub fn restore(&mut self, s: MechState) -> Result<(), MechanismError> {
        let n = self.sys.n_q();
        if s.q_held.len() != n || s.topo_held.active.len() != self.sys.constraints.len() {
            return Err(MechanismError::Model(
                "the saved mechanism state does not fit this mechanism".into(),
            ));
        }
        let mut s = s;
        let integ = s.integrator.take().ok_or_else(|| {
            MechanismError::Model("the saved mechanism state has no integrator state".into())
        })?;
        self.integ
            .set_state(integ)
            .map_err(MechanismError::Engine)?;
        let off = s.latch_disengaged;
        self.st = s;
        self.disengage_latch(off);
        Ok(())
    }

    /// Remembers the present state for [`Mechanism::rollback`]: everything except the reused Newton
    /// factorization (a copy of it would cost more than a small step), reusing the buffers.
    pub fn checkpoint(&mut self) {
        let b = self.backup.get_or_insert_with(|| Backup {
            st: self.st.clone(),
            integ: self.integ.state().clone(),
        });
        b.st.clone_from(&self.st);
        let crate::mbd::State {
            t,
            q,
            v,
            a,
            a_aux,
            lambda,
            h,
            h_last,
            v_prev,
            a_prev,
            lambda_prev,
            topology,
            event_sign,
            stats,
            newton,
        } = self.integ.state();
        let d = &mut b.integ;
        d.t = *t;
        d.q.clone_from(q);
        d.v.clone_from(v);
        d.a.clone_from(a);
        d.a_aux.clone_from(a_aux);
        d.lambda.clone_from(lambda);
        d.h = *h;
        d.h_last = *h_last;
        d.v_prev.clone_from(v_prev);
        d.a_prev.clone_from(a_prev);
        d.lambda_prev.clone_from(lambda_prev);
        d.topology.clone_from(topology);
        d.event_sign.clone_from(event_sign);
        d.stats.clone_from(stats);
        d.newton.valid = false;
        d.newton.h = newton.h;
    }

    /// Back to the last [`Mechanism::checkpoint`] (the Newton matrix is then rebuilt at the next step).
    pub fn rollback(&mut self) {
        if let Some(b) = &self.backup {
            self.st.clone_from(&b.st);
            // same dimensions by construction: cannot fail
            let _ = self.integ.set_state(b.integ.clone());
            self.disengage_latch(self.st.latch_disengaged);
        }
    }

    /// Free length of the bimetal, m (from the model geometry).
    #[must_use]
    pub fn bimetal_length(&self) -> f64 {
        self.bimetal_length
    }

    /// Contact force of the closed mechanism without current, N.
    #[must_use]
    pub fn closed_contact_force(&self) -> f64 {
        self.fk0
    }

    /// Distance of K from the arm pivot, m.
    #[must_use]
    pub fn contact_radius(&self) -> f64 {
        self.r_k
    }

    /// Air gap of the armature at rest, m.
    #[must_use]
    pub fn armature_rest_gap(&self) -> f64 {
        self.loads.p.armature_gap
    }

    /// Loop-force torque about the pivot per unit i^2 at contact angle `theta` (rad), N m/A^2.
    #[must_use]
    pub fn lorentz_torque(&self, theta: f64) -> f64 {
        self.loads.lorentz.at(theta).torque
    }

    /// Curvature of the bimetal for a free tip deflection `f` (m), 1/m.
    #[must_use]
    pub fn kappa(&self, f: f64) -> f64 {
        self.loads.kappa(f)
    }

    /// Retained mode frequencies per flexible body, Hz.
    #[must_use]
    pub fn mode_report(&self) -> Vec<(String, Vec<f64>)> {
        self.sys
            .flex
            .iter()
            .map(|p| (p.reduced.name.clone(), p.reduced.frequencies_hz()))
            .collect()
    }

    /// The retained modes of the flexible bodies against the integrator's steps, for the log at
    /// initialization (DESIGN 5.2: a mode the step cannot resolve is a deliberate choice, logged). A
    /// mode counts as resolved by a step h when h gives at least 10 steps per period; the restart step
    /// after every event (`h_init` of the model file) is the smallest step the error control is
    /// certain to take, so a mode above 1 / (10 h_init) is never resolved in time: it keeps its static
    /// deflection, and the generalized-alpha scheme damps its vibration numerically.
    #[must_use]
    pub fn mode_resolution(&self) -> String {
        let set = &self.integ.settings;
        let f_res = 0.1 / set.h_init;
        let bodies: Vec<String> = self
            .mode_report()
            .into_iter()
            .map(|(name, hz)| {
                let list: Vec<String> = hz
                    .iter()
                    .map(|&f| {
                        let mark = if f > f_res { "*" } else { "" };
                        format!("{:.1}{mark}", f * 1e-3)
                    })
                    .collect();
                format!("{name} {}", list.join(" "))
            })
            .collect();
        let unresolved: usize = self
            .mode_report()
            .iter()
            .map(|(_, hz)| hz.iter().filter(|&&f| f > f_res).count())
            .sum();
        let total: usize = self.mode_report().iter().map(|(_, hz)| hz.len()).sum();
        let verdict = if unresolved == 0 {
            format!(
                "all {total} modes lie below {:.0} kHz, which the integrator's restart step of {} us \
                 resolves (10 steps per period)",
                f_res * 1e-3,
                set.h_init * 1e6
            )
        } else {
            format!(
                "{unresolved} of the {total} modes (*) lie above {:.0} kHz, which even the \
                 integrator's restart step of {} us does not resolve (10 steps per period): they keep \
                 their static deflection, and their vibration is damped numerically \
                 (generalized-alpha, rho_inf = {}) instead of resolved in time",
                f_res * 1e-3,
                set.h_init * 1e6,
                set.rho_inf
            )
        };
        format!(
            "retained modes of the flexible bodies, kHz: {}. {verdict}",
            bodies.join("; ")
        )
    }

    /// Frame angle of every body now, rad, by name (a diagnostic).
    #[must_use]
    pub fn body_angles(&self) -> Vec<(String, f64)> {
        let q = match self.st.mode {
            Mode::Dynamic => &self.integ.state().q,
            _ => &self.st.q_held,
        };
        self.sys
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| (b.name.clone(), q[self.sys.body_dof(k) + 2]))
            .collect()
    }

    /// Mechanical energy of the moving mechanism (kinetic, springs, gravity, strain; contacts and the
    /// breaker's loads excluded), J: a diagnostic of the integration.
    #[must_use]
    pub fn mechanical_energy(&self) -> f64 {
        match self.st.mode {
            Mode::Dynamic => {
                let s = self.integ.state();
                self.sys.mechanical_energy(&s.q, &s.v)
            }
            _ => self
                .sys
                .mechanical_energy(&self.st.q_held, &vec![0.0; self.st.q_held.len()]),
        }
    }

    /// Integrator statistics including earlier integrators: steps, rejected steps, Newton iterations.
    #[must_use]
    pub fn stats(&self) -> [u64; 3] {
        let s = &self.integ.state().stats;
        let b = self.st.stats_base;
        if self.st.mode == Mode::Dynamic {
            [
                b[0] + s.steps,
                b[1] + s.rejected_steps,
                b[2] + s.newton_iterations,
            ]
        } else {
            b
        }
    }

    /// Takes the latch face out of (or back into) the model: at the limit point of the thermal creep
    /// path the latch lets the cradle go (see [`LimitReason::EdgeReached`] for why the model's face
    /// cannot integrate that release itself).
    fn disengage_latch(&mut self, off: bool) {
        self.st.latch_disengaged = off;
        self.sys.contacts[self.ix.latch_face].stiffness =
            if off { 0.0 } else { self.latch_stiffness };
    }

    /// Whether the bimetal pushes (or is about to push) on the trip bar at free deflection `f` (m).
    #[must_use]
    pub fn bimetal_touches(&self, f: f64) -> bool {
        // the tip is clamped to the case: its free position moves by f, the bar sits at the dial gap
        f >= -self.sys.contacts[self.ix.bimetal_bar].point_radius
    }

    /// Switches from Static to Dynamic at breaker time `t` (the held configuration is the initial state).
    fn wake(&mut self, t: f64, drive: &Drive) -> Result<(), MechanismError> {
        let n = self.st.q_held.len();
        self.sys.q0.clone_from(&self.st.q_held);
        self.sys.v0 = vec![0.0; n];
        // start from the held topology, not the model's initial one: its active stops and the
        // contacts whose point lies behind their face (none while latched, the only state that
        // wakes; carried so that a woken run never puts a face in front of a point behind it)
        self.sys.blocked0.clone_from(&self.st.topo_held.blocked);
        for (c, a) in self
            .sys
            .constraints
            .iter_mut()
            .zip(&self.st.topo_held.active)
        {
            c.active = *a;
        }
        let settings = self.integ.settings.clone();
        let mut p = Driven {
            sys: &mut self.sys,
            ix: &self.ix,
            loads: &self.loads,
            drive: Drive {
                t_offset: t,
                ..*drive
            },
        };
        self.integ = Integrator::new(&mut p, settings)?;
        self.st.mode = Mode::Dynamic;
        self.st.armature_moved = false;
        self.st.t_offset = t;
        self.st.quiet_since = -1.0;
        Ok(())
    }

    /// Leaves Dynamic for `mode`, holding the present configuration.
    fn hold(&mut self, mode: Mode) {
        let s = self.integ.state();
        let st = &s.stats;
        self.st.stats_base[0] += st.steps;
        self.st.stats_base[1] += st.rejected_steps;
        self.st.stats_base[2] += st.newton_iterations;
        self.st.q_held.clone_from(&s.q);
        self.st.topo_held = s.topology.clone();
        self.st.mode = mode;
    }

    /// Advances from `t0` to `t1` (breaker time, s) with i(t) = i0 + di (t - t0) and the bimetal free
    /// deflection going linearly from `f0` to `f1` (m); `wake_at` is the first time in the interval at
    /// which the current-driven loads exceed the Static thresholds (the breaker locates it); the thermal
    /// release is found by the mechanism itself, as the limit point of its latched creep path
    /// (`Mechanism::creep`) followed while the bimetal pushes the trip bar. Events go
    /// to `events`; `pieces` receives (time, gap) at the end of every piece of the advance so that the
    /// arc can follow the gap.
    ///
    /// # Errors
    /// [`MechanismError::Engine`] when the integrator fails (the mechanism state is then unchanged
    /// from the last completed piece).
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        t0: f64,
        t1: f64,
        i0: f64,
        di: f64,
        f0: f64,
        f1: f64,
        wake_at: Option<f64>,
        max_piece: f64,
        events: &mut Vec<MechEvent>,
        pieces: &mut Vec<(f64, f64)>,
    ) -> Result<(), MechanismError> {
        let len = self.loads.bimetal_length;
        let kappa_at = move |t: f64| {
            let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
            2.0 * (f0 + (f1 - f0) * w) / (len * len)
        };
        let drive_at = |t: f64| Drive {
            t_offset: 0.0,
            t0,
            i0,
            di,
            kappa: kappa_at(t),
            slip: false,
        };
        let mut t = t0;
        if self.st.mode == Mode::Static {
            let mut start = wake_at;
            let end = start.map_or(t1, |s| s.min(t1));
            let k_end = kappa_at(end);
            let to_f = 0.5 * len * len;
            // the creep path is followed while the bimetal touches the trip bar in the interval or the
            // held equilibrium is one of the path's (the bimetal cooling off it)
            let engaged = self.bimetal_touches(f0.max(f1))
                || self.bimetal_touches(self.st.creep_kappa * to_f);
            let mut moved = false;
            let mut limit = None;
            if engaged && (k_end - self.st.creep_kappa).abs() * to_f > CREEP_SKIP {
                // quasi-static creep of bimetal, trip bar and latch: continuation of the latched
                // equilibrium to the end of the interval (or to the wake time), or to its limit point
                moved = true;
                let d = Drive {
                    slip: true,
                    ..drive_at(end)
                };
                let creep = self.creep(end, &d, None);
                if let Creep::Stalled { kappa } = creep {
                    return Err(MechanismError::Model(format!(
                        "the latched creep path makes no progress: {CREEP_MAX_INCREMENTS} static \
                         solves from the bimetal curvature {kappa:.6e} 1/m towards {:.6e} 1/m",
                        d.kappa
                    )));
                }
                if let Creep::Limit { kappa, .. } = creep {
                    // the time at which the linear deflection of the interval reaches the limit point
                    let (ka, kb) = (kappa_at(t0), kappa_at(t1));
                    let tr = if kb > ka {
                        t0 + (t1 - t0) * ((kappa - ka) / (kb - ka)).clamp(0.0, 1.0)
                    } else {
                        t0
                    };
                    let tr = tr.min(end);
                    limit = Some(tr);
                    start = limit;
                    // the thermal release: the latch lets go of the cradle
                    self.disengage_latch(true);
                    self.st.released = true;
                    self.st.release_time = tr;
                    events.push(MechEvent::LatchReleased(tr));
                }
            }
            match start {
                None => {
                    pieces.push((t1, 0.0));
                    if moved {
                        self.update_kinematics();
                    }
                    return Ok(());
                }
                Some(ts) => {
                    pieces.push((ts, 0.0));
                    if limit.is_none() {
                        // the equilibrium under the loads at the wake time (the electrodynamic force
                        // has grown since the last solve), so that the dynamics start at rest
                        let saved = (self.st.q_held.clone(), self.st.topo_held.clone());
                        if self.settle(ts, &drive_at(ts)).is_err() {
                            // at a load threshold (the armature pull at its preload) the static solve
                            // can fail; then at least the bimetal's thermal bending, which the held
                            // state lacks while the tip is free: the equilibrium without the current's
                            // loads (otherwise the dynamics start with the curvature on a straight
                            // strip, which then rings at its first mode for the whole opening)
                            (self.st.q_held, self.st.topo_held) = saved.clone();
                            let quiet = Drive {
                                i0: 0.0,
                                di: 0.0,
                                ..drive_at(ts)
                            };
                            if self.settle(ts, &quiet).is_err() {
                                (self.st.q_held, self.st.topo_held) = saved;
                            }
                        }
                    }
                    // at the creep path's limit point the dynamics start from its last equilibrium
                    self.wake(ts, &drive_at(ts))?;
                    t = ts;
                }
            }
        }
        if self.st.mode == Mode::Rest {
            pieces.push((t1, self.st.kin.gap));
            return Ok(());
        }
        // Dynamic: pieces of at most `max_piece`
        while t < t1 {
            let target = if t1 - t > max_piece * 1.5 {
                t + max_piece
            } else {
                t1
            };
            let drive = Drive {
                t_offset: self.st.t_offset,
                ..drive_at(t)
            };
            let stop = {
                let mut p = Driven {
                    sys: &mut self.sys,
                    ix: &self.ix,
                    loads: &self.loads,
                    drive,
                };
                self.integ.advance_to(&mut p, target - self.st.t_offset)?
            };
            let (tn, ev) = match stop {
                Stop::Reached { .. } => (target, None),
                Stop::Event { t: te, index } => (te + self.st.t_offset, Some(index)),
            };
            t = tn.min(t1);
            if let Some(index) = ev {
                self.on_event(index, t, events);
            }
            self.update_kinematics();
            pieces.push((t, self.st.kin.gap));
            if matches!(stop, Stop::Reached { .. }) {
                self.check_rest(t, i0 + di * (t - t0), events);
                if self.st.mode != Mode::Dynamic {
                    if t < t1 {
                        pieces.push((t1, self.st.kin.gap));
                    }
                    break;
                }
            }
        }
        Ok(())
    }

    /// Free-deflection tolerance of the creep path's limit point expressed as curvature, 1/m.
    #[must_use]
    pub fn creep_tolerance(&self) -> f64 {
        self.loads.kappa(CREEP_TOL)
    }

    /// The held configuration as a point of the creep path at curvature `kappa` (1/m).
    fn creep_point(&self, kappa: f64) -> CreepPoint {
        let q = &self.st.q_held;
        let zero = vec![0.0; q.len()];
        let (sys, ix) = (&self.sys, &self.ix);
        let face = &sys.contacts[ix.latch_face];
        let st = face.state(&sys.markers, q, &zero);
        let l = self.loads.bimetal_length;
        CreepPoint {
            kappa,
            free_deflection: 0.5 * kappa * l * l,
            push: contact_force(sys, ix.bimetal_bar, q, &zero),
            bar_latch: self
                .sys
                .contacts
                .iter()
                .position(|c| c.name == "bar_latch")
                .map_or(0.0, |c| contact_force(sys, c, q, &zero)),
            latch_force: face.force_at(&sys.markers, q, &zero, 1.0),
            latch_s: ix.latch_dir * st.s,
            latch_penetration: (-st.gap.value).max(0.0),
        }
    }

    /// One increment of the creep path: the equilibrium at curvature `kappa` (1/m) from the held one
    /// (with the latch-face friction at impending slip when `drive.slip`). Kept when it exists, still carries T on the
    /// latch face with cradle, shaft and arm on the stops they were on, and is a neighbour of the held
    /// one; otherwise the held state is restored and the reason returned. The [`Trial`] says how far
    /// the equilibrium found (kept or not) is from the held one, for the next increment.
    fn creep_step(
        &mut self,
        t: f64,
        drive: &Drive,
        kappa: f64,
        trial: &mut Option<Trial>,
    ) -> Result<(), LimitReason> {
        *trial = None;
        let before = self.creep_point(self.st.creep_kappa);
        let saved = (self.st.q_held.clone(), self.st.topo_held.clone());
        let d = Drive { kappa, ..*drive };
        let r = match self.settle(t, &d) {
            Err(e) => Err(LimitReason::NoEquilibrium(e.to_string())),
            Ok(()) => {
                let after = self.creep_point(kappa);
                let stops_kept = self.sys.stops.iter().all(|sd| {
                    let c = sd.constraint;
                    self.ix.creep_stops.contains(&c)
                        || self.st.topo_held.active[c] == saved.1.active[c]
                });
                let zero = vec![0.0; self.st.q_held.len()];
                let closed = self.sys.contacts[self.ix.contact_k]
                    .state(&self.sys.markers, &self.st.q_held, &zero)
                    .gap
                    .value
                    < 0.0;
                let face = &self.sys.contacts[self.ix.latch_face];
                let dir = self.ix.latch_dir;
                let edge_start = face.face.map_or(f64::INFINITY, |(a, b)| {
                    if dir > 0.0 {
                        b - face.edge
                    } else {
                        -a - face.edge
                    }
                });
                *trial = Some(Trial {
                    s_before: before.latch_s,
                    s_after: after.latch_s,
                    edge_start,
                    push: (after.push - before.push).abs(),
                });
                if after.latch_force <= 0.0 || !stops_kept || !closed {
                    Err(LimitReason::Unlatched)
                } else if after.latch_s >= edge_start && !self.follow_edge {
                    Err(LimitReason::EdgeReached)
                } else if (after.latch_s - before.latch_s).abs() > CREEP_MAX_SLIDE
                    || (after.push - before.push).abs() > CREEP_MAX_PUSH
                {
                    Err(LimitReason::Jump)
                } else {
                    Ok(())
                }
            }
        };
        match r {
            Ok(()) => self.st.creep_kappa = kappa,
            Err(_) => (self.st.q_held, self.st.topo_held) = saved,
        }
        r
    }

    /// Follows the latched static path of the thermal creep (bimetal, trip bar and latch move
    /// quasi-statically: their inertia is negligible on the thermal time scale) by continuation in the
    /// bimetal curvature, from the held equilibrium at [`MechState::creep_kappa`] to `drive.kappa`:
    /// each increment starts from the last equilibrium. It is halved when the equilibrium does not
    /// exist or is not latched; past the continuity bounds ([`CREEP_MAX_SLIDE`], [`CREEP_MAX_PUSH`])
    /// it is cut to the increment that would have reached [`CREEP_SAFETY`] of them at the rates found
    /// (at most half of it). After a success the next increment is aimed at that fraction of the
    /// bounds at the rates of this one, and doubled at most, after two successes. When T has been
    /// found past the start of the face's edge, the crossing is bracketed and the next try is the
    /// secant's (T's position is smooth in the curvature). The contact laws are the
    /// model's (the compliant bimetal-bar and bar-latch onsets, the latch face with its edge ramp),
    /// with the latch-face Coulomb friction at impending slip towards the face end: a rate-independent
    /// friction is what holds a latch creeping at micrometres per second. When an increment of less
    /// than [`Mechanism::creep_tolerance`] fails, the path has reached its limit point: the held state
    /// is the last equilibrium before it. Every accepted equilibrium is appended to `trace` if given.
    ///
    /// On a falling curvature the path is followed back with the same friction direction (no
    /// stick-slip hysteresis: the latch returns as it came).
    fn creep(&mut self, t: f64, drive: &Drive, trace: Option<&mut Vec<CreepPoint>>) -> Creep {
        self.creep_from(t, drive, trace, None).0
    }

    /// [`Mechanism::creep`] with the first increment `h0` (1/m; `None`: the whole way to
    /// `drive.kappa` at once), returning with the outcome the increment it would take next.
    fn creep_from(
        &mut self,
        t: f64,
        drive: &Drive,
        mut trace: Option<&mut Vec<CreepPoint>>,
        h0: Option<f64>,
    ) -> (Creep, f64) {
        let target = drive.kappa;
        let tol = self.creep_tolerance();
        let mut h = h0.map_or(target - self.st.creep_kappa, |h| {
            h.abs() * (target - self.st.creep_kappa).signum()
        });
        let mut streak = 0;
        let mut increments = 0;
        let mut trial = None;
        // a curvature at which T was found past the start of the face's edge, with T's position
        // there and the edge's start (m): the far end of the bracket of the limit point
        let mut beyond: Option<(f64, f64, f64)> = None;
        // T's position in the held equilibrium, m (known once an increment has been tried)
        let mut s_held = None;
        while self.st.creep_kappa != target {
            let k0 = self.st.creep_kappa;
            increments += 1;
            if increments > CREEP_MAX_INCREMENTS {
                return (Creep::Stalled { kappa: k0 }, h);
            }
            let k = match beyond {
                // the limit point at the edge: T's position is smooth in the curvature, so the next
                // try is the secant's crossing, half a tolerance short of it and at least half a
                // tolerance from either end of the bracket; it ends within a tolerance of the held
                // equilibrium, as a halving would (20 solves from an increment of 5e-3 1/m, 2 or 3
                // this way). After two successes in a row the bracket's far end has not moved (a
                // secant on a curved path can approach from one side only): the midpoint then, so
                // that the bracket at least halves every other try
                Some((kb, sb, edge)) => {
                    let d = kb - k0;
                    if d.abs() <= tol {
                        let reason = LimitReason::EdgeReached;
                        return (Creep::Limit { kappa: kb, reason }, h);
                    }
                    let s0: f64 = s_held.unwrap_or(edge);
                    let frac = if streak >= 2 {
                        0.5
                    } else {
                        ((edge - s0) / (sb - s0)).clamp(0.0, 1.0)
                    };
                    let half = 0.5 * tol;
                    k0 + d.signum() * (frac * d.abs() - half).clamp(half, d.abs() - half)
                }
                _ if (target - k0).abs() <= h.abs() => target,
                _ => k0 + h,
            };
            let r = self.creep_step(t, drive, k, &mut trial);
            if let Some(tr) = trial {
                s_held = Some(if r.is_ok() { tr.s_after } else { tr.s_before });
            }
            match r {
                Ok(()) => {
                    if let Some(tr) = trace.as_deref_mut() {
                        tr.push(self.creep_point(k));
                    }
                    streak += 1;
                    // the next increment: doubled after two successes, but at most the one that
                    // reaches CREEP_SAFETY of the continuity bounds at this one's rates of slide
                    // and push (doubled regardless, every third solve of the breaker's path jumped
                    // past them and was rejected); an increment cut short at the target does not
                    // shrink the next one
                    let grow = if streak >= 2 { 2.0 } else { 1.0 };
                    let used = trial.map_or(0.0, Trial::used);
                    let base = if beyond.is_none() && k == target && (k - k0).abs() < h.abs() {
                        h
                    } else {
                        k - k0
                    };
                    h = base * grow;
                    if used > 0.0 && h.abs() > (k - k0).abs() * CREEP_SAFETY / used {
                        h = (k - k0) * CREEP_SAFETY / used;
                    }
                }
                Err(reason) => {
                    if (k - k0).abs() <= tol {
                        return (Creep::Limit { kappa: k, reason }, h);
                    }
                    streak = 0;
                    h = match (&reason, trial) {
                        // past the continuity bounds: the increment that would have reached
                        // CREEP_SAFETY of them at this trial's rates, at most half of it
                        (LimitReason::Jump, Some(tr)) if tr.used() > 0.0 => {
                            (k - k0) * (CREEP_SAFETY / tr.used()).min(0.5)
                        }
                        _ => 0.5 * (k - k0),
                    };
                    beyond = match (&reason, trial) {
                        (LimitReason::EdgeReached, Some(tr))
                            if tr.s_after >= tr.edge_start && tr.edge_start > tr.s_before =>
                        {
                            Some((k, tr.s_after, tr.edge_start))
                        }
                        _ => None,
                    };
                }
            }
        }
        (Creep::Held, h)
    }

    /// The latched creep path from the held state, without current, in increments of `step` (m) of
    /// the bimetal's free deflection up to `f_max` (m) or to its limit point: every equilibrium of the
    /// continuation and how it ended. The mechanism is left at the last equilibrium (measure on a
    /// clone).
    ///
    /// `friction`: with the latch-face Coulomb friction at impending slip (as the breaker runs it), or
    /// without (the engine's regularized friction at zero speed: the static solve before this path).
    /// `follow_edge`: go on past the start of the face's rounded edge into the contact law's edge ramp
    /// (diagnosis of the static solver there) instead of ending the path at [`LimitReason::EdgeReached`].
    pub fn creep_path(
        &mut self,
        step: f64,
        f_max: f64,
        friction: bool,
        follow_edge: bool,
    ) -> (Vec<CreepPoint>, Creep) {
        self.follow_edge = follow_edge;
        let mut trace = vec![self.creep_point(self.st.creep_kappa)];
        let drive = |kappa| Drive {
            t_offset: 0.0,
            t0: 0.0,
            i0: 0.0,
            di: 0.0,
            kappa,
            slip: friction,
        };
        let mut f = 0.5 * self.st.creep_kappa * self.bimetal_length * self.bimetal_length;
        // each stretch of `step` starts with the increment the last one ended with: a first try
        // of the whole stretch past the limit point found no equilibrium in 60 Newton iterations
        // twice, and took more than half of the path's time
        let mut h = None;
        while f < f_max {
            f = (f + step).min(f_max);
            let k = self.loads.kappa(f);
            let (r, next) = self.creep_from(0.0, &drive(k), Some(&mut trace), h);
            h = Some(next);
            if r != Creep::Held {
                self.follow_edge = false;
                self.update_kinematics();
                return (trace, r);
            }
        }
        self.follow_edge = false;
        self.update_kinematics();
        (trace, Creep::Held)
    }

    /// The thermal release point of the mechanism, measured by the creep path without current from the
    /// held state (on a copy): the bimetal's free deflection beyond the dial gap at the limit point
    /// (m) and its push on the trip bar there (N). The thermal calibration places the dial with them.
    ///
    /// # Errors
    /// [`MechanismError::Model`] when the path has no limit point within 10 mm of deflection.
    pub fn release_point(&self) -> Result<(f64, f64), MechanismError> {
        let mut probe = self.clone();
        let gap = -self.sys.contacts[self.ix.bimetal_bar].point_radius;
        // in one increment to the first touch (the free bimetal bends linearly), then along the path
        let touch = Drive {
            t_offset: 0.0,
            t0: 0.0,
            i0: 0.0,
            di: 0.0,
            kappa: self.loads.kappa(gap.max(0.0)),
            slip: true,
        };
        match probe.creep(0.0, &touch, None) {
            Creep::Held => {}
            Creep::Stalled { .. } => {
                return Err(MechanismError::Model(format!(
                    "the bimetal's approach to the trip bar ({:.3} mm of free deflection) makes no \
                     progress in {CREEP_MAX_INCREMENTS} static solves",
                    gap * 1e3
                )));
            }
            Creep::Limit { .. } => {
                return Err(MechanismError::Model(
                    "the bimetal cannot reach the trip bar in static equilibrium".into(),
                ));
            }
        }
        let (trace, end) = probe.creep_path(5e-4, gap + 1e-2, true, false);
        match (end, trace.last()) {
            (Creep::Limit { .. }, Some(p)) => Ok((p.free_deflection - gap, p.push)),
            (Creep::Stalled { kappa }, _) => Err(MechanismError::Model(format!(
                "the latched creep path makes no progress: {CREEP_MAX_INCREMENTS} static solves \
                 at the bimetal curvature {kappa:.6e} 1/m"
            ))),
            _ => Err(MechanismError::Model(
                "the latched creep path has no limit point within 10 mm of bimetal deflection"
                    .into(),
            )),
        }
    }

    fn on_event(&mut self, index: usize, t: f64, events: &mut Vec<MechEvent>) {
        let Some(src) = self.sys.event_sources().get(index).copied() else {
            return;
        };
        let s = self.integ.state();
        match src {
            EventSource::ContactGap(c) | EventSource::FaceEnd(c) | EventSource::FaceStart(c)
                if c == self.ix.latch_face && !self.st.released && {
                    // off the face by the side its function has crossed to, as the integrator
                    // counts it (gap +1: apart; a face end -1: beyond it): an event handled at the
                    // start of a step (a face end at the corner of the latch's flank, whose gap
                    // crosses at the same instant) sees the state a round-off short of the
                    // crossing, where the face still reads a force
                    let crossed = s.event_sign.get(index).is_some_and(|&side| match src {
                        EventSource::ContactGap(_) => side > 0,
                        _ => side < 0,
                    });
                    crossed
                        || s.topology.is_blocked(c)
                        || contact_force(&self.sys, c, &s.q, &s.v) == 0.0
                } =>
            {
                self.st.released = true;
                self.st.release_time = t;
                events.push(MechEvent::LatchReleased(t));
            }
            EventSource::ContactGap(c) if c == self.ix.contact_k => {
                // the side the gap has crossed to, as the integrator counts it (+1: open): at the
                // located instant the gap itself sits at the round-off level and can read a hair
                // on the closed side of a separation (a 20 kA blow-open was logged as a touch)
                let gap = self.sys.contacts[c]
                    .state(&self.sys.markers, &s.q, &s.v)
                    .gap
                    .value;
                let apart = match s.event_sign.get(index) {
                    Some(&side) if side != 0 => side > 0,
                    _ => gap > 0.0,
                };
                events.push(if apart {
                    MechEvent::Separated(t)
                } else {
                    MechEvent::Touched(t)
                });
            }
            EventSource::Stop(k)
                if Some(self.sys.stops[k].constraint) == self.ix.open_stop
                    && !self.st.at_open_stop =>
            {
                // the speed before the impact: the kinematics are still those of the last piece
                self.st.at_open_stop = true;
                events.push(MechEvent::OpenStop(t, self.st.kin.velocity));
            }
            EventSource::Stop(k)
                if Some(self.sys.stops[k].constraint) == self.ix.armature_rest
                    && !s.topology.active[self.sys.stops[k].constraint]
                    && !self.st.armature_moved =>
            {
                self.st.armature_moved = true;
                events.push(MechEvent::ArmatureMoving(t));
            }
            // the first gap event of the pad is the arrival: the arm comes from the free side
            EventSource::ContactGap(c) if Some(c) == self.ix.open_pad && !self.st.at_open_stop => {
                // the speed before the impact: the kinematics are still those of the last piece
                self.st.at_open_stop = true;
                events.push(MechEvent::OpenStop(t, self.st.kin.velocity));
            }
            _ => {}
        }
    }

    /// Holds the mechanism once it has been at rest for [`REST_TIME`]: Rest after a trip, Static when
    /// it is latched and closed again and the current-driven loads are small.
    fn check_rest(&mut self, t: f64, i: f64, events: &mut Vec<MechEvent>) {
        if self.st.released
            && self.st.at_open_stop
            && t - self.st.release_time > HOLD_AFTER
            && self.on_open_stop()
            && self.st.kin.velocity < HOLD_SPEED
        {
            self.hold(Mode::Rest);
            self.update_kinematics();
            events.push(MechEvent::AtRest(t));
            return;
        }
        let s = self.integ.state();
        // kinetic energy 1/2 v.(M v) with M v block by block: forming, zeroing and multiplying the
        // dense 54 x 54 mass matrix here, once per doStep, was 3 % of a trip's instructions
        let mut mv = vec![0.0; s.v.len()];
        self.sys.mass_times(&s.q, &s.v, &mut mv);
        let ke: f64 = 0.5 * s.v.iter().zip(&mv).map(|(v, p)| v * p).sum::<f64>();
        if ke > REST_ENERGY {
            self.st.quiet_since = -1.0;
            return;
        }
        if self.st.quiet_since < 0.0 {
            self.st.quiet_since = t;
            return;
        }
        if t - self.st.quiet_since < REST_TIME {
            return;
        }
        if self.st.released {
            self.hold(Mode::Rest);
            self.update_kinematics();
            events.push(MechEvent::AtRest(t));
        } else if self.st.kin.latched && self.st.kin.closed && self.quiet_loads(i) {
            self.hold(Mode::Static);
            self.update_kinematics();
        }
    }

    /// Whether the arm lies on its open stop now (the compliant stop carries force, or the rigid stop
    /// is active).
    fn on_open_stop(&self) -> bool {
        let s = self.integ.state();
        if let Some(c) = self.ix.open_pad {
            return contact_force(&self.sys, c, &s.q, &s.v) > 0.0;
        }
        self.ix.open_stop.is_some_and(|k| s.topology.active[k])
    }

    /// Whether the current-driven loads are below the Static thresholds at current `i` (A).
    fn quiet_loads(&self, i: f64) -> bool {
        let em = self.loads.p.magnet.force(i, self.loads.p.armature_gap);
        em < 0.5 * self.armature_pull_threshold()
            && self.electrodynamic_force(i, self.fk0) < BLOW_OPEN_WAKE * self.fk0
    }

    fn armature_pull_threshold(&self) -> f64 {
        self.armature_threshold
    }

    /// Electrodynamic force referred to K (Holm + loop torque / r_K) at current `i` (A), contact force
    /// `fk` (N) and the present contact angle, N.
    #[must_use]
    pub fn electrodynamic_force(&self, i: f64, fk: f64) -> f64 {
        self.holm_force(i, fk) + self.lorentz_force(i)
    }

    /// Holm force at current `i` (A) and contact force `fk` (N), N: Eq. (15) while the contacts touch,
    /// fading through the molten bridge, 0 once they are apart by more than the bridge length.
    #[must_use]
    pub fn holm_force(&self, i: f64, fk: f64) -> f64 {
        let separation = if self.st.kin.closed {
            0.0
        } else {
            self.st.kin.gap
        };
        self.loads.p.contact.repulsion(i, fk, separation)
    }

    /// Loop force referred to K: the loop torque about the pivot over r_K at current `i` (A), N.
    #[must_use]
    pub fn lorentz_force(&self, i: f64) -> f64 {
        self.loads.lorentz.at(self.st.kin.angle).torque * i * i / self.r_k
    }

    /// Contact force F_K at current `i` (A), N: in Static the closed mechanism's force reduced by the
    /// electrodynamic force (static balance of the arm about its pivot, solved for the Holm force's
    /// dependence on F_K by fixed-point iteration); otherwise the compliant contact force.
    #[must_use]
    pub fn contact_force_at(&self, i: f64) -> f64 {
        let held = self.st.kin.contact_force;
        if self.st.mode != Mode::Static || !self.st.kin.closed {
            return held;
        }
        let mut fk = held;
        for _ in 0..4 {
            fk = (held - self.electrodynamic_force(i, fk.max(1e-3))).max(0.0);
        }
        fk
    }

    /// Recomputes the kinematic outputs from the present configuration.
    fn update_kinematics(&mut self) {
        let (q, v, a, latch_blocked) = match self.st.mode {
            Mode::Dynamic => {
                let s = self.integ.state();
                let blocked = s.topology.is_blocked(self.ix.latch_face);
                (s.q.clone(), s.v.clone(), s.a.clone(), blocked)
            }
            _ => {
                let n = self.st.q_held.len();
                let blocked = self.st.topo_held.is_blocked(self.ix.latch_face);
                (self.st.q_held.clone(), vec![0.0; n], vec![0.0; n], blocked)
            }
        };
        let sys = &self.sys;
        let ix = &self.ix;
        let mk = &sys.markers[ix.k_marker];
        let ms = mk.eval(&q, &v);
        // acceleration of K: directional derivative of its velocity along (v, a)
        let eps = 1e-7;
        let qe: Vec<f64> = q.iter().zip(&v).map(|(x, y)| x + eps * y).collect();
        let ve: Vec<f64> = v.iter().zip(&a).map(|(x, y)| x + eps * y).collect();
        let acc = (mk.eval(&qe, &ve).rdot - ms.rdot) / eps;
        let ck = &sys.contacts[ix.contact_k];
        let gap = ck.state(&sys.markers, &q, &v).gap.value;
        let tip = mk.flex.as_ref().map_or(0.0, |f| {
            let d = ix.arm_dof;
            let qm = &q[d + 3..d + 3 + ix.arm_modes];
            f.translation[1].iter().zip(qm).map(|(p, x)| p * x).sum()
        });
        let pole = sys.markers[ix.pole].eval(&q, &v).r;
        let dist = (sys.markers[ix.core].point - pole).norm();
        self.st.kin = Kinematics {
            angle: q[ix.arm_dof + 2] - self.loads.arm_theta0,
            gap: gap.max(0.0),
            displacement: (ms.r - self.k0).norm(),
            velocity: ms.rdot.norm(),
            acceleration: acc.norm(),
            contact_force: contact_force(sys, ix.contact_k, &q, &v),
            tip_deflection: tip,
            armature_gap: self.loads.p.armature_gap + dist - self.loads.dist_rest,
            bimetal_push: contact_force(sys, ix.bimetal_bar, &q, &v),
            latched: !latch_blocked && contact_force(sys, ix.latch_face, &q, &v) > 0.0,
            closed: gap <= 0.0,
        };
    }
}

fn polyline_length(spec: &FlexBodySpec) -> f64 {
    spec.nodes
        .windows(2)
        .map(|w| (v2(&w[1]) - v2(&w[0])).norm())
        .sum()
}

/// The bimetal's generalized load per unit thermal curvature (rigid when not flexible: then zero).
fn thermal_load(
    sys: &System,
    bimetal: usize,
    spec: &FlexBodySpec,
) -> Result<ProjectedLoad, MechanismError> {
    let Some(part) = sys.flex_part(bimetal) else {
        return Err(MechanismError::Model(
            "the bimetal must stay flexible: its thermal bending is its function".into(),
        ));
    };
    let beam = spec
        .beam_model()
        .map_err(|e| MechanismError::Model(format!("bimetal: {e}")))?;
    let f = beam.thermal_curvature_load(1.0);
    part.reduced
        .project_nodal_load(&f)
        .map_err(|e| MechanismError::Model(format!("bimetal: {e}")))
}

/// Modal forces of the loop load on the flexible arm per unit i^2 over the contact angle.
fn modal_lorentz(
    sys: &System,
    model: &ModelFile,
    ix: &Parts,
    lloop: &LorentzLoop,
    arm_theta0: f64,
) -> Result<ModalLorentz, MechanismError> {
    let part = need(sys.flex_part(ix.arm), "a flexible arm")?;
    let entry = need(
        model.flex_bodies.iter().find(|b| b.spec.name == "arm"),
        "the arm's flexible-body entry",
    )?;
    let beam = entry
        .spec
        .beam_model()
        .map_err(|e| MechanismError::Model(format!("arm: {e}")))?;
    let frame0 = v2(&entry.position);
    let rot0 = rot(arm_theta0).transpose();
    let pivot = lloop.geometry().pivot;
    let nodes = &part.reduced.nodes;
    let mut pts = vec![Default::default(); lloop.load_points()];
    let step = LORENTZ_THETA_MAX / (LORENTZ_POINTS - 1) as f64;
    let mut rows = Vec::with_capacity(LORENTZ_POINTS);
    for g in 0..LORENTZ_POINTS {
        let theta = g as f64 * step;
        lloop
            .distributed_load(theta, &mut pts)
            .map_err(MechanismError::Lorentz)?;
        // lump each quadrature point's load onto the nearest FE node of the arm (body frame)
        let mut f = vec![0.0; beam.dof_count()];
        for p in &pts {
            let body_pos = rot0 * (p.body_position + pivot - frame0);
            let load = rot0 * p.q_body * p.weight;
            let (node, _) = nodes
                .iter()
                .enumerate()
                .map(|(k, n)| (k, (n.position - body_pos).norm()))
                .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
            let dofs = nodes[node].dofs;
            f[dofs[0]] += load.x;
            f[dofs[1]] += load.y;
        }
        let pl = part
            .reduced
            .project_nodal_load(&f)
            .map_err(|e| MechanismError::Model(format!("arm: {e}")))?;
        rows.push(pl.modal);
    }
    Ok(ModalLorentz { step, rows })
}
