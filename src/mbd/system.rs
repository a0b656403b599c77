//! The assembled mechanism: bodies, markers, constraint elements, force elements, contacts, stops and
//! switches, implementing [`MbsProblem`] (Eq. (6) with the variable-topology split of Eq. (7) and the
//! event functions of Eq. (8)). Holds data only; the integrator owns its state and workspaces.

use super::body::{Marker, RigidBody};
use super::contact::{Contact, StopData};
use super::force::{ForceCallback, ForceElement, scatter_hess};
use super::joint::{Constraint, ConstraintKind, Row};
use super::pair;
use super::problem::{ConstraintEval, Direction, EventResponse, MbsProblem, Topology};
use crate::math::Vec2;

/// What a user switch watches.
#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    /// The event function t - time (s).
    Time(f64),
    /// Generalized coordinate `q[dof]` - level (m or rad).
    Coordinate {
        /// Coordinate index.
        dof: usize,
        /// Level, m or rad.
        level: f64,
    },
    /// World position component (0 = x, 1 = y) of a marker minus level, m.
    MarkerPosition {
        /// Marker index.
        marker: usize,
        /// 0 for x, 1 for y.
        axis: usize,
        /// Level, m.
        level: f64,
    },
}

/// A user switch: when its condition crosses zero in the given direction, constraint elements are
/// switched on or off (an event without actions only stops the integrator at the located time).
#[derive(Clone, Debug, PartialEq)]
pub struct Switch {
    /// Name.
    pub name: String,
    /// Watched function.
    pub condition: Condition,
    /// Triggering sign change.
    pub direction: Direction,
    /// Constraint elements switched on.
    pub activate: Vec<usize>,
    /// Constraint elements switched off.
    pub deactivate: Vec<usize>,
}

/// Where an event function comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventSource {
    /// Gap of compliant contact c.
    ContactGap(usize),
    /// s - s_min of latch face c.
    FaceStart(usize),
    /// s_max - s of latch face c.
    FaceEnd(usize),
    /// Stop s: its gap while free, its normal force while resting.
    Stop(usize),
    /// User switch w.
    Switch(usize),
}

/// A planar rigid multibody system. Body k owns coordinates q[3k..3k+3] = (x, y, theta).
pub struct System {
    /// Bodies.
    pub bodies: Vec<RigidBody>,
    /// Markers (on bodies or ground).
    pub markers: Vec<Marker>,
    /// Constraint elements (joints, drivers, stop rows).
    pub constraints: Vec<Constraint>,
    /// Force elements.
    pub forces: Vec<ForceElement>,
    /// Compliant contacts.
    pub contacts: Vec<Contact>,
    /// Rigid stops.
    pub stops: Vec<StopData>,
    /// User switches.
    pub switches: Vec<Switch>,
    /// Gravity acceleration, m/s^2 (e.g. (0, -9.81)).
    pub gravity: Vec2,
    /// Initial positions (m, rad).
    pub q0: Vec<f64>,
    /// Initial velocities (m/s, rad/s).
    pub v0: Vec<f64>,
    callbacks: Vec<Box<dyn ForceCallback>>,
    row_start: Vec<usize>,
    events: Vec<EventSource>,
    length_scale: f64,
    scratch: Vec<f64>,
}

impl System {
    /// An empty system under gravity `gravity` (m/s^2).
    #[must_use]
    pub fn new(gravity: Vec2) -> Self {
        Self {
            bodies: Vec::new(),
            markers: Vec::new(),
            constraints: Vec::new(),
            forces: Vec::new(),
            contacts: Vec::new(),
            stops: Vec::new(),
            switches: Vec::new(),
            gravity,
            q0: Vec::new(),
            v0: Vec::new(),
            callbacks: Vec::new(),
            row_start: vec![0],
            events: Vec::new(),
            length_scale: 1e-3,
            scratch: Vec::new(),
        }
    }

    /// Add a body with initial coordinates (x, y, theta) (m, rad) and velocities; returns its index.
    pub fn add_body(&mut self, body: RigidBody, q0: [f64; 3], v0: [f64; 3]) -> usize {
        self.bodies.push(body);
        self.q0.extend_from_slice(&q0);
        self.v0.extend_from_slice(&v0);
        self.bodies.len() - 1
    }

    /// Add a marker on body `body` (`None`: ground) at body-frame point (m) and angle (rad).
    pub fn add_marker(
        &mut self,
        body: Option<usize>,
        point: Vec2,
        angle: f64,
        name: &str,
    ) -> usize {
        if body.is_some() {
            self.length_scale = self.length_scale.max(point.norm());
        }
        self.markers.push(Marker {
            body,
            point,
            angle,
            name: name.to_string(),
        });
        self.markers.len() - 1
    }

    /// Add a constraint element; returns its index.
    pub fn add_constraint(&mut self, c: Constraint) -> usize {
        let last = *self.row_start.last().unwrap_or(&0);
        self.row_start.push(last + c.rows());
        self.constraints.push(c);
        self.constraints.len() - 1
    }

    /// Add a force element.
    pub fn add_force(&mut self, f: ForceElement) {
        self.forces.push(f);
    }

    /// Add a compliant contact; returns its index.
    pub fn add_contact(&mut self, c: Contact) -> usize {
        let k = self.contacts.len();
        self.events.push(EventSource::ContactGap(k));
        if c.face.is_some() {
            self.events.push(EventSource::FaceStart(k));
            self.events.push(EventSource::FaceEnd(k));
        }
        self.contacts.push(c);
        k
    }

    /// Add a rigid stop: the point of marker `mj` may not cross the line of marker `mi` (gap along its
    /// normal minus `clearance`, m); impacts follow Newton's law with `restitution`.
    pub fn add_stop(
        &mut self,
        name: &str,
        mi: usize,
        mj: usize,
        clearance: f64,
        restitution: f64,
        rest_speed: f64,
    ) -> usize {
        let c = self.add_constraint(Constraint {
            name: name.to_string(),
            kind: ConstraintKind::Stop,
            mi,
            mj,
            offset: clearance,
            active: false,
        });
        self.stops.push(StopData {
            constraint: c,
            restitution,
            rest_speed,
        });
        self.events.push(EventSource::Stop(self.stops.len() - 1));
        self.stops.len() - 1
    }

    /// Add a user switch; returns its index.
    pub fn add_switch(&mut self, s: Switch) -> usize {
        self.switches.push(s);
        self.events
            .push(EventSource::Switch(self.switches.len() - 1));
        self.switches.len() - 1
    }

    /// Add a force callback (electromagnetic, electrodynamic, thermal loads ...).
    pub fn add_callback(&mut self, cb: Box<dyn ForceCallback>) {
        self.callbacks.push(cb);
    }

    /// First coordinate index of body `k` (its x; then y, theta).
    #[must_use]
    pub fn body_dof(&self, k: usize) -> usize {
        3 * k
    }

    /// Index of the body called `name`.
    #[must_use]
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the marker called `name` (`body/marker`).
    #[must_use]
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m.name == name)
    }

    /// Index of the constraint element called `name`.
    #[must_use]
    pub fn constraint_index(&self, name: &str) -> Option<usize> {
        self.constraints.iter().position(|c| c.name == name)
    }

    /// First row of constraint element `k`.
    #[must_use]
    pub fn constraint_row(&self, k: usize) -> usize {
        self.row_start[k]
    }

    /// Event sources in event-function order.
    #[must_use]
    pub fn event_sources(&self) -> &[EventSource] {
        &self.events
    }

    /// Characteristic length used to scale length rows of the constraint residual, m (largest marker
    /// offset from a body centre of mass, at least 1 mm).
    #[must_use]
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// Kinetic energy plus gravity and spring potential, J (contacts and loads excluded).
    #[must_use]
    pub fn mechanical_energy(&self, q: &[f64], v: &[f64]) -> f64 {
        let mut e = 0.0;
        for (k, b) in self.bodies.iter().enumerate() {
            let i = 3 * k;
            e += 0.5 * b.mass * (v[i] * v[i] + v[i + 1] * v[i + 1])
                + 0.5 * b.inertia * v[i + 2] * v[i + 2];
            e -= b.mass * (self.gravity.x * q[i] + self.gravity.y * q[i + 1]);
        }
        e + self
            .forces
            .iter()
            .map(|f| f.potential(&self.markers, q))
            .sum::<f64>()
    }

    fn event_value(
        &self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        topo: &Topology,
    ) -> f64 {
        match self.events[i] {
            EventSource::ContactGap(c) => self.contacts[c].state(&self.markers, q, v).gap.value,
            EventSource::FaceStart(c) => {
                let ct = &self.contacts[c];
                ct.state(&self.markers, q, v).s - ct.face.map_or(0.0, |f| f.0)
            }
            EventSource::FaceEnd(c) => {
                let ct = &self.contacts[c];
                ct.face.map_or(0.0, |f| f.1) - ct.state(&self.markers, q, v).s
            }
            EventSource::Stop(s) => {
                let k = self.stops[s].constraint;
                if topo.active[k] {
                    -lambda[self.row_start[k]]
                } else {
                    let mut rows = [Row::default(); 1];
                    self.constraints[k].eval(&self.markers, t, q, v, &mut rows);
                    rows[0].f.value
                }
            }
            EventSource::Switch(w) => match self.switches[w].condition {
                Condition::Time(ts) => t - ts,
                Condition::Coordinate { dof, level } => q[dof] - level,
                Condition::MarkerPosition {
                    marker,
                    axis,
                    level,
                } => self.markers[marker].eval(q, v).r[axis] - level,
            },
        }
    }
}

impl MbsProblem for System {
    fn n_q(&self) -> usize {
        3 * self.bodies.len()
    }

    fn n_c(&self) -> usize {
        *self.row_start.last().unwrap_or(&0)
    }

    fn n_events(&self) -> usize {
        self.events.len()
    }

    fn initial_topology(&self) -> Topology {
        Topology {
            active: self.constraints.iter().map(|c| c.active).collect(),
            impact_speed: vec![1.0; self.contacts.len()],
        }
    }

    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        (self.q0.clone(), self.v0.clone())
    }

    fn mass(&self, _q: &[f64], m: &mut [f64]) {
        let n = self.n_q();
        m.iter_mut().for_each(|x| *x = 0.0);
        for (k, b) in self.bodies.iter().enumerate() {
            let i = 3 * k;
            m[i * n + i] = b.mass;
            m[(i + 1) * n + i + 1] = b.mass;
            m[(i + 2) * n + i + 2] = b.inertia;
        }
    }

    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], topo: &Topology, f: &mut [f64]) {
        f.iter_mut().for_each(|x| *x = 0.0);
        for (k, b) in self.bodies.iter().enumerate() {
            f[3 * k] += b.mass * self.gravity.x;
            f[3 * k + 1] += b.mass * self.gravity.y;
        }
        for fe in &self.forces {
            fe.add(&self.markers, t, q, v, f, None);
        }
        for (c, ct) in self.contacts.iter().enumerate() {
            ct.add(&self.markers, q, v, topo.impact_speed[c], f, None);
        }
        for cb in &mut self.callbacks {
            cb.add_forces(t, q, v, f);
        }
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
        let n = self.n_q();
        k.iter_mut().for_each(|x| *x = 0.0);
        c.iter_mut().for_each(|x| *x = 0.0);
        // the forces computed alongside are discarded; the buffer is allocated on first use only
        let mut f = std::mem::take(&mut self.scratch);
        f.resize(n, 0.0);
        for fe in &self.forces {
            fe.add(&self.markers, t, q, v, &mut f, Some((n, &mut *k, &mut *c)));
        }
        for (ci, ct) in self.contacts.iter().enumerate() {
            ct.add(
                &self.markers,
                q,
                v,
                topo.impact_speed[ci],
                &mut f,
                Some((n, &mut *k, &mut *c)),
            );
        }
        for cb in &mut self.callbacks {
            cb.add_jacobians(t, q, v, k, c);
        }
        self.scratch = f;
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
        let n = self.n_q();
        out.jac.iter_mut().for_each(|x| *x = 0.0);
        if lambda.is_some() {
            out.hess_lambda.iter_mut().for_each(|x| *x = 0.0);
        }
        let mut rows = [Row::default(); 3];
        for (k, c) in self.constraints.iter().enumerate() {
            let r0 = self.row_start[k];
            let nr = c.rows();
            let on = topo.active[k];
            c.eval(&self.markers, t, q, v, &mut rows[..nr]);
            let dofs = pair::pair_dofs(&self.markers[c.mi], &self.markers[c.mj]);
            let vl = pair::gather(&dofs, v);
            for (kr, row) in rows[..nr].iter().enumerate() {
                let r = r0 + kr;
                out.phi[r] = row.f.value;
                out.phi_t[r] = row.phi_t;
                out.gamma[r] = -row.f.quad(&vl) - row.phi_tt;
                out.active[r] = on;
                out.scale[r] = if c.row_is_length(kr) {
                    self.length_scale
                } else {
                    1.0
                };
                for (d, g) in dofs.iter().zip(&row.f.grad) {
                    if let Some(j) = d {
                        out.jac[r * n + j] += g;
                    }
                }
                if let (Some(l), true) = (lambda, on) {
                    scatter_hess(&dofs, &row.f.hess, l[r], n, &mut out.hess_lambda);
                }
            }
        }
    }

    fn events(&self, t: f64, q: &[f64], v: &[f64], lambda: &[f64], topo: &Topology, g: &mut [f64]) {
        for (i, gi) in g.iter_mut().enumerate().take(self.events.len()) {
            *gi = self.event_value(i, t, q, v, lambda, topo);
        }
    }

    fn event_direction(&self, i: usize) -> Direction {
        match self.events[i] {
            EventSource::ContactGap(_) | EventSource::FaceStart(_) | EventSource::FaceEnd(_) => {
                Direction::Both
            }
            EventSource::Stop(_) => Direction::Falling,
            EventSource::Switch(w) => self.switches[w].direction,
        }
    }

    fn handle_event(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        _lambda: &[f64],
        topo: &mut Topology,
    ) -> EventResponse {
        match self.events[i] {
            EventSource::ContactGap(c) => {
                let ct = &self.contacts[c];
                let dofs = pair::pair_dofs(&self.markers[ct.mi], &self.markers[ct.mj]);
                let rate = ct
                    .state(&self.markers, q, v)
                    .gap
                    .rate(&pair::gather(&dofs, v));
                if rate < 0.0 {
                    topo.impact_speed[c] = -rate;
                }
                EventResponse::default()
            }
            EventSource::FaceStart(_) | EventSource::FaceEnd(_) => EventResponse::default(),
            EventSource::Stop(s) => {
                let sd = &self.stops[s];
                let k = sd.constraint;
                if topo.active[k] {
                    topo.active[k] = false;
                    return EventResponse {
                        topology_changed: true,
                        impact: None,
                    };
                }
                let mut rows = [Row::default(); 1];
                self.constraints[k].eval(&self.markers, t, q, v, &mut rows);
                let dofs = pair::pair_dofs(
                    &self.markers[self.constraints[k].mi],
                    &self.markers[self.constraints[k].mj],
                );
                let approach = rows[0].f.rate(&pair::gather(&dofs, v));
                let rebound = -sd.restitution * approach;
                if rebound < sd.rest_speed {
                    topo.active[k] = true;
                    EventResponse {
                        topology_changed: true,
                        impact: None,
                    }
                } else {
                    EventResponse {
                        topology_changed: false,
                        impact: Some((self.row_start[k], rebound)),
                    }
                }
            }
            EventSource::Switch(w) => {
                let sw = &self.switches[w];
                for &k in &sw.activate {
                    topo.active[k] = true;
                }
                for &k in &sw.deactivate {
                    topo.active[k] = false;
                }
                EventResponse {
                    topology_changed: !(sw.activate.is_empty() && sw.deactivate.is_empty()),
                    impact: None,
                }
            }
        }
    }
}
