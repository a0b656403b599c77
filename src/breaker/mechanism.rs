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
//!   equilibrium does not change and nothing is computed. Once the bimetal pushes, the equilibrium is
//!   re-solved at every communication point (quasi-static creep of bimetal, trip bar and latch: their
//!   inertia is negligible against the thermal time scale of seconds); when no latched equilibrium is
//!   left, the latch is released and the mechanism switches to dynamics from the last equilibrium.
//! - **Dynamic**: the generalized-alpha integration of the multibody engine, with events for contact
//!   separation, latch release and the open stop.
//! - **Rest**: after a trip, once the mechanism has come to rest, its configuration is held.
//!
//! A dynamic phase of a latched mechanism that has come to rest with all loads below their thresholds
//! (a blow-open that re-closed, an armature pull that fell back) returns to Static.

use crate::flex::{FlexBodySpec, ProjectedLoad, Section};
use crate::math::{Vec2, cross, rot};
use crate::mbd::model_file::{BuildOptions, ModelFile};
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
}

impl std::fmt::Display for MechanismError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Model(m) => write!(f, "mechanism model: {m}"),
            Self::Engine(e) => write!(f, "mechanism: {e}"),
            Self::Lorentz(e) => write!(f, "conductor path: {e}"),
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
    pole: usize,
    core: usize,
    bimetal_dof: usize,
    bimetal_modes: usize,
    bimetal_bar: usize,
    /// The open stop of the arm as a rigid stop (its constraint row) ...
    open_stop: Option<usize>,
    /// ... or as a compliant contact (its contact index).
    open_pad: Option<usize>,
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
    /// The latch face has been taken out by the thermal release.
    pub latch_disengaged: bool,
    /// Breaker time of the latch release, s (-1 before).
    pub release_time: f64,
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
    loads: Loads,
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
}

/// A checkpoint of the mechanism's state (the integrator's without a valid factorization).
#[derive(Clone)]
struct Backup {
    st: MechState,
    integ: crate::mbd::State,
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
        let ix = Parts {
            arm,
            arm_dof: sys.body_dof(arm),
            arm_modes: modes(arm),
            k_marker: marker("arm/K")?,
            contact_k: contact("contact_K")?,
            latch_face: contact("latch_face")?,
            pole: marker("armature/pole")?,
            core: marker("ground/core")?,
            bimetal_dof: sys.body_dof(bimetal),
            bimetal_modes: modes(bimetal),
            bimetal_bar: contact("bimetal_bar")?,
            open_stop: sys.constraint_index("open_stop"),
            open_pad: sys.contact_index("open_stop"),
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
            loads,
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
        for _ in 0..8 {
            let rep = crate::mbd::static_equilibrium(
                &mut p,
                0.0,
                &mut q,
                &topo,
                STATIC_TOL,
                STATIC_ITER,
            )?;
            p.events(0.0, &q, &zero, &rep.lambda, &topo, &mut g);
            let mut changed = false;
            for (k, src) in p.sys.event_sources().iter().enumerate() {
                if let EventSource::Stop(s) = *src {
                    let row = p.sys.stops[s].constraint;
                    // resting: g is the normal force; free: g is the gap
                    if g[k] < -1e-12 {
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
        Err(MechanismError::Model(
            "the rigid stops of the static equilibrium do not settle into a consistent set".into(),
        ))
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

    /// Takes the latch face out of (or back into) the model: the thermal release lets the cradle go
    /// at the located instant instead of integrating the seconds-long creep of trip bar and latch.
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
        // start from the held topology, not the model's initial one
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
    /// which the current-driven loads exceed the Static thresholds (the breaker locates it). Events go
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
        thermal_release_at: Option<f64>,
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
        };
        let mut t = t0;
        if self.st.mode == Mode::Static {
            let mut start = wake_at;
            let touching = self.bimetal_touches(f0.max(f1));
            if touching {
                // quasi-static creep of bimetal, trip bar and latch: the equilibrium at the end of the
                // interval (or at the release) for the outputs; where the solver does not converge
                // (the trip bar lifting off its rest, the latch starting to slide) the last one is kept
                let end = [start, thermal_release_at]
                    .into_iter()
                    .flatten()
                    .fold(t1, f64::min);
                self.latched_equilibrium(end, &drive_at(end));
            }
            if let Some(tr) = thermal_release_at
                && start.is_none_or(|s| tr <= s)
            {
                // the thermal release: the latch lets go of the cradle
                self.disengage_latch(true);
                self.st.released = true;
                self.st.release_time = tr;
                events.push(MechEvent::LatchReleased(tr));
                start = Some(tr);
            }
            match start {
                None => {
                    pieces.push((t1, 0.0));
                    if touching {
                        self.update_kinematics();
                    }
                    return Ok(());
                }
                Some(ts) => {
                    pieces.push((ts, 0.0));
                    // the equilibrium under the loads at the wake time (the electrodynamic force has
                    // grown since the last solve), so that the dynamics start at rest
                    let saved = (self.st.q_held.clone(), self.st.topo_held.clone());
                    if self.settle(ts, &drive_at(ts)).is_err() {
                        // at a load threshold (the armature pull at its preload) the static solve can
                        // fail; then at least the bimetal's thermal bending, which the held state
                        // lacks while the tip is free: the equilibrium without the current's loads
                        // (otherwise the dynamics start with the curvature on a straight strip, which
                        // then rings at its first mode for the whole opening)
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

    /// Tries the static equilibrium at `t`; keeps it and returns true when the latch still holds.
    #[allow(clippy::must_use_candidate)]
    fn latched_equilibrium(&mut self, t: f64, drive: &Drive) -> bool {
        let saved = self.st.q_held.clone();
        let r = self.settle(t, drive);
        let ok = r.is_ok() && {
            let zero = vec![0.0; saved.len()];
            contact_force(&self.sys, self.ix.latch_face, &self.st.q_held, &zero) > 0.0
        };
        if !ok {
            self.st.q_held = saved;
        }
        ok
    }

    fn on_event(&mut self, index: usize, t: f64, events: &mut Vec<MechEvent>) {
        let Some(src) = self.sys.event_sources().get(index).copied() else {
            return;
        };
        let s = self.integ.state();
        match src {
            EventSource::ContactGap(c) | EventSource::FaceEnd(c) | EventSource::FaceStart(c)
                if c == self.ix.latch_face
                    && !self.st.released
                    && contact_force(&self.sys, c, &s.q, &s.v) == 0.0 =>
            {
                self.st.released = true;
                self.st.release_time = t;
                events.push(MechEvent::LatchReleased(t));
            }
            EventSource::ContactGap(c) if c == self.ix.contact_k => {
                let gap = self.sys.contacts[c]
                    .state(&self.sys.markers, &s.q, &s.v)
                    .gap
                    .value;
                events.push(if gap > 0.0 {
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
        let n = s.v.len();
        let mut m = vec![0.0; n * n];
        self.sys.mass(&s.q, &mut m);
        let ke: f64 = 0.5
            * (0..n)
                .map(|r| s.v[r] * (0..n).map(|c| m[r * n + c] * s.v[c]).sum::<f64>())
                .sum::<f64>();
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
        let (q, v, a) = match self.st.mode {
            Mode::Dynamic => {
                let s = self.integ.state();
                (s.q.clone(), s.v.clone(), s.a.clone())
            }
            _ => {
                let n = self.st.q_held.len();
                (self.st.q_held.clone(), vec![0.0; n], vec![0.0; n])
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
            latched: contact_force(sys, ix.latch_face, &q, &v) > 0.0,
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
