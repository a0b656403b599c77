//! The portable serialized FMU state (DESIGN 4.2): a versioned, length-checked little-endian format.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "FLXTRIP\0"
//! 8       4     format version (u32) = 3
//! 12      32    SHA-256 of modelDescription.xml (a state of another interface is refused)
//! 44      8     payload length n (u64)
//! 52      n     payload: little-endian fields, see `write_payload`
//! 52+n    8     FNV-1a 64 checksum of the payload (u64)
//! ```
//! Reading is parsing untrusted input: every length is checked before it is used, every value is
//! validated like a user-set value, and the model is rebuilt from the parameters rather than trusted.
//! The mechanism's state (held configuration, integrator state with its reused factorization) is a
//! length-prefixed JSON document inside the payload (exact for f64: shortest round-trip formatting),
//! checked against the rebuilt mechanism's dimensions.

use super::{CosimError, Phase, Simulation};
use crate::breaker::mechanism::MechState;
use crate::breaker::variables::{Access, VARIABLES};
use crate::breaker::{Params, TripCause};
use crate::physics::arc::ArcPhase;
use crate::physics::thermal::NODES;
use sha2::{Digest, Sha256};

const MAGIC: &[u8; 8] = b"FLXTRIP\0";
/// Version of the payload layout; bump on every change.
pub const FORMAT_VERSION: u32 = 3;
const HEADER: usize = 8 + 4 + 32 + 8;

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn interface_hash() -> [u8; 32] {
    Sha256::digest(crate::fmi2::description::model_description_xml().as_bytes()).into()
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], CosimError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                CosimError::BadState(format!(
                    "serialized state truncated: needs {n} more bytes at offset {}, has {}",
                    self.at,
                    self.bytes.len() - self.at
                ))
            })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64, CosimError> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(b))
    }
    fn f64(&mut self) -> Result<f64, CosimError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn finite(&mut self, what: &str) -> Result<f64, CosimError> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(CosimError::BadState(format!(
                "serialized state: {what} = {x} is not finite"
            )))
        }
    }
    fn u8(&mut self) -> Result<u8, CosimError> {
        Ok(self.take(1)?[0])
    }
    fn flag(&mut self, what: &str) -> Result<bool, CosimError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(CosimError::BadState(format!(
                "serialized state: {what} = {x} is not a boolean"
            ))),
        }
    }
}

fn put_f64(out: &mut Vec<u8>, x: f64) {
    out.extend_from_slice(&x.to_bits().to_le_bytes());
}

impl Simulation {
    /// Serializes the complete state into the portable format.
    #[must_use]
    pub fn serialize(&self) -> Vec<u8> {
        let mut payload = Vec::with_capacity(1024);
        for x in self.parameter_values() {
            put_f64(&mut payload, x);
        }
        put_f64(&mut payload, self.time);
        put_f64(&mut payload, self.stop_time.unwrap_or(f64::NAN));
        put_f64(&mut payload, self.last_successful_time);
        payload.push(u8::from(self.terminated));
        payload.push(match self.phase {
            Phase::Instantiated => 0,
            Phase::Initialization => 1,
            Phase::Stepping => 2,
        });
        let s = &self.breaker.state;
        for &t in &s.temperatures {
            put_f64(&mut payload, t);
        }
        put_f64(&mut payload, s.i2t);
        payload.push(u8::from(s.tripped));
        put_f64(&mut payload, s.trip_time);
        payload.push(s.trip_cause as u8);
        put_f64(&mut payload, s.current);
        put_f64(&mut payload, s.current_derivative);
        payload.extend_from_slice(&s.steps.to_le_bytes());
        payload.extend_from_slice(&s.rejected.to_le_bytes());
        payload.push(s.wake_cause as u8);
        let a = &s.arc;
        payload.push(match a.phase {
            ArcPhase::Closed => 0,
            ArcPhase::Arcing => 1,
            ArcPhase::Open => 2,
        });
        put_f64(&mut payload, a.magnitude);
        put_f64(&mut payload, a.since_ignition);
        put_f64(&mut payload, a.in_plates.unwrap_or(f64::NAN));
        put_f64(&mut payload, a.energy);
        put_f64(&mut payload, a.duration);
        payload.extend_from_slice(&a.restrikes.to_le_bytes());
        payload.push(u8::from(s.restrike_logged));
        // a plain data structure of numbers: serializing it cannot fail
        let mech = serde_json::to_vec(&self.breaker.mechanism_state()).unwrap_or_default();
        payload.extend_from_slice(&(mech.len() as u64).to_le_bytes());
        payload.extend_from_slice(&mech);

        let mut out = Vec::with_capacity(HEADER + payload.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&interface_hash());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
        out
    }

    /// Parses a serialized state into a new simulation of this simulation's mechanism model.
    ///
    /// # Errors
    /// [`CosimError::BadState`] for anything malformed: wrong magic, version or interface, wrong length,
    /// checksum mismatch, out-of-range values; [`CosimError::Build`] when the parameters do not build.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Self, CosimError> {
        let bad = |m: String| CosimError::BadState(m);
        if bytes.len() < HEADER + 8 {
            return Err(bad(format!(
                "serialized state has {} bytes, fewer than the {} of an empty state",
                bytes.len(),
                HEADER + 8
            )));
        }
        let mut r = Reader { bytes, at: 0 };
        if r.take(8)? != MAGIC {
            return Err(bad(
                "serialized state: not a FlexTrip state (magic bytes differ)".into(),
            ));
        }
        let mut v = [0u8; 4];
        v.copy_from_slice(r.take(4)?);
        let version = u32::from_le_bytes(v);
        if version != FORMAT_VERSION {
            return Err(bad(format!(
                "serialized state has format version {version}; this FMU reads version {FORMAT_VERSION}"
            )));
        }
        if r.take(32)? != interface_hash() {
            return Err(bad(
                "serialized state comes from a different model description".into(),
            ));
        }
        let n = usize::try_from(r.u64()?)
            .map_err(|_| bad("payload length does not fit in memory".into()))?;
        if HEADER.checked_add(n).and_then(|x| x.checked_add(8)) != Some(bytes.len()) {
            return Err(bad(format!(
                "serialized state: payload length {n} does not match the {} bytes given",
                bytes.len()
            )));
        }
        let payload = &bytes[HEADER..HEADER + n];
        let mut c = [0u8; 8];
        c.copy_from_slice(&bytes[HEADER + n..]);
        if u64::from_le_bytes(c) != fnv1a(payload) {
            return Err(bad(
                "serialized state: checksum mismatch (corrupted bytes)".into()
            ));
        }
        let mut r = Reader {
            bytes: payload,
            at: 0,
        };
        // this instance back at instantiation with default parameters, then the state's: the build
        // is a copy of this instance's last one when the parameters are the same (a new build from
        // scratch otherwise); everything the build does not give is read below
        let mut sim = self.clone();
        sim.phase = Phase::Instantiated;
        sim.params = Params::default();
        sim.dirty = true;
        for var in VARIABLES {
            if let Access::Param { .. } = var.access {
                let x = r.f64()?;
                sim.set_value(var.vr, var.ty, x)
                    .map_err(|e| bad(format!("serialized state: {e}")))?;
            }
        }
        sim.rebuild_if_dirty()?;
        sim.time = r.finite("time")?;
        let stop = r.f64()?;
        sim.stop_time = if stop.is_nan() { None } else { Some(stop) };
        sim.last_successful_time = r.finite("last successful time")?;
        sim.terminated = r.flag("terminated")?;
        sim.phase = match r.u8()? {
            0 => Phase::Instantiated,
            1 => Phase::Initialization,
            2 => Phase::Stepping,
            x => return Err(bad(format!("serialized state: phase {x} unknown"))),
        };
        let mut temperatures = [0.0; NODES];
        for t in &mut temperatures {
            *t = r.finite("temperature")?;
            if *t <= 0.0 {
                return Err(bad(format!(
                    "serialized state: temperature {t} K is not positive"
                )));
            }
        }
        let s = &mut sim.breaker.state;
        s.temperatures = temperatures;
        s.i2t = r.finite("i2t")?;
        s.tripped = r.flag("tripped")?;
        s.trip_time = r.finite("trip time")?;
        let cause = r.u8()?;
        s.trip_cause = TripCause::from_code(i32::from(cause))
            .ok_or_else(|| bad(format!("serialized state: trip cause {cause} unknown")))?;
        s.current = r.finite("current")?;
        s.current_derivative = r.finite("current derivative")?;
        s.steps = r.u64()?;
        s.rejected = r.u64()?;
        let cause = r.u8()?;
        s.wake_cause = TripCause::from_code(i32::from(cause))
            .ok_or_else(|| bad(format!("serialized state: wake cause {cause} unknown")))?;
        let a = &mut s.arc;
        a.phase = match r.u8()? {
            0 => ArcPhase::Closed,
            1 => ArcPhase::Arcing,
            2 => ArcPhase::Open,
            x => return Err(bad(format!("serialized state: arc phase {x} unknown"))),
        };
        a.magnitude = r.finite("arc voltage")?;
        a.since_ignition = r.finite("time since ignition")?;
        let tp = r.f64()?;
        a.in_plates = if tp.is_nan() {
            None
        } else if tp.is_finite() && tp >= 0.0 {
            Some(tp)
        } else {
            return Err(bad(format!("serialized state: plate time {tp} invalid")));
        };
        a.energy = r.finite("arc energy")?;
        a.duration = r.finite("arc duration")?;
        let mut rs = [0u8; 4];
        rs.copy_from_slice(r.take(4)?);
        a.restrikes = u32::from_le_bytes(rs);
        s.restrike_logged = r.flag("re-strike logged")?;
        let m = usize::try_from(r.u64()?)
            .map_err(|_| bad("mechanism state length does not fit in memory".into()))?;
        let text = r.take(m)?;
        let ms: MechState = serde_json::from_slice(text)
            .map_err(|e| bad(format!("serialized state: mechanism state: {e}")))?;
        sim.breaker
            .restore_mechanism(ms)
            .map_err(|e| bad(format!("serialized state: {e}")))?;
        if r.at != payload.len() {
            return Err(bad(format!(
                "serialized state: {} trailing payload bytes",
                payload.len() - r.at
            )));
        }
        Ok(sim)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stepped() -> Simulation {
        let mut s = Simulation::new(crate::cosim::load_model(None).unwrap().0).unwrap();
        s.setup_experiment(0.0, Some(100.0)).unwrap();
        s.set_real(1002, 0.9).unwrap();
        s.exit_initialization().unwrap();
        s.set_real(1, 400.0).unwrap();
        s.do_step(0.0, 10.0).unwrap();
        s
    }

    /// `n` doSteps of 10 us of a 20 kA (peak) 50 Hz sine from `s`'s time, with its slope.
    fn sine_steps(s: &mut Simulation, n: usize) {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        for _ in 0..n {
            let t = s.time;
            s.set_real(1, 2e4 * (w * t).sin()).unwrap();
            s.set_input_derivative(1, 1, 2e4 * w * (w * t).cos())
                .unwrap();
            s.do_step(t, 1e-5).unwrap();
        }
    }

    fn initialized(thermal_setting: Option<f64>) -> Simulation {
        let mut s = Simulation::new(crate::cosim::load_model(None).unwrap().0).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        if let Some(x) = thermal_setting {
            s.set_real(1002, x).unwrap();
        }
        s.exit_initialization().unwrap();
        s
    }

    #[test]
    fn a_state_deserialized_into_another_instance_continues_bit_identically() {
        use crate::breaker::mechanism::Mode;
        // saved 3 ms into a 20 kA fault: released, the arm blown open and moving
        let mut a = initialized(None);
        sine_steps(&mut a, 300);
        assert_eq!(a.breaker().mechanism().st.mode, Mode::Dynamic);
        let bytes = a.serialize();
        // into an instance of the same parameters whose own mechanism tripped and came to rest
        // (the deserialized one is a copy of its build: nothing of its run may leak through), and
        // into one of other parameters (a build from scratch)
        let mut other = initialized(None);
        sine_steps(&mut other, 1000); // to the current zero at 10 ms
        let mut k = 0;
        while other.breaker().mechanism().st.mode != Mode::Rest && k < 5000 {
            let t = other.time;
            other.set_real(1, 0.0).unwrap();
            other.set_input_derivative(1, 1, 0.0).unwrap();
            other.do_step(t, 1e-5).unwrap();
            k += 1;
        }
        assert_eq!(
            other.breaker().mechanism().st.mode,
            Mode::Rest,
            "at {} s",
            other.time
        );
        let mut b = other.deserialize(&bytes).unwrap();
        let mut c = initialized(Some(0.8)).deserialize(&bytes).unwrap();
        assert_eq!(b.serialize(), bytes);
        assert_eq!(c.serialize(), bytes);
        for s in [&mut a, &mut b, &mut c] {
            sine_steps(s, 200);
        }
        assert_eq!(b.serialize(), a.serialize());
        assert_eq!(c.serialize(), a.serialize());
    }

    #[test]
    fn round_trip_continues_bit_identically() {
        let mut a = stepped();
        let mut b = a.deserialize(&a.serialize()).unwrap();
        assert_eq!(b.serialize(), a.serialize());
        for k in 1..10 {
            let t = 10.0 * f64::from(k);
            a.do_step(t, 10.0).unwrap();
            b.do_step(t, 10.0).unwrap();
        }
        assert_eq!(a.serialize(), b.serialize());
        assert_eq!(a.breaker().state, b.breaker().state);
    }

    #[test]
    fn truncations_and_flipped_bytes_are_rejected() {
        let sim = stepped();
        let bytes = sim.serialize();
        // every byte of the header and the fixed-layout fields, then a stride through the mechanism's
        // document (tens of kB), and the checksum
        let fixed = HEADER + 1200;
        let picks: Vec<usize> = (0..fixed.min(bytes.len()))
            .chain((fixed..bytes.len()).step_by(61))
            .chain(bytes.len().saturating_sub(8)..bytes.len())
            .collect();
        for &n in &picks {
            assert!(sim.deserialize(&bytes[..n]).is_err(), "truncated to {n}");
        }
        for &k in &picks {
            let mut b = bytes.clone();
            b[k] ^= 0x5a;
            assert!(sim.deserialize(&b).is_err(), "flipped byte {k}");
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(sim.deserialize(&longer).is_err());
    }
}
