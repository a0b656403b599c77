//! FMU state get/set/free and serialization. A handed-out state is a `Box<Simulation>`; the instance
//! records its address so that a pointer it did not issue is refused rather than dereferenced.

use crate::cosim::{Phase, Simulation};
use crate::fmi2::boundary::{FmiError, slice, slice_mut, with_instance, write};
use crate::fmi2::instance::{Instance, Snapshot};
use crate::fmi2::states::{State, mask};
use crate::fmi2::types::*;

/// The snapshot behind `s`, if this instance issued it and has not freed it.
fn ours(inst: &Instance, s: fmi2FMUstate) -> Result<*mut Snapshot, FmiError> {
    if s.is_null() || !inst.snapshots.contains(&(s as usize)) {
        return Err(FmiError::error(
            "FMUstate was not created by this instance (or was already freed)",
        ));
    }
    Ok(s.cast::<Snapshot>())
}

/// Reads the snapshot behind `s`.
fn read(inst: &Instance, s: fmi2FMUstate) -> Result<&Snapshot, FmiError> {
    let p = ours(inst, s)?;
    // SAFETY: `p` is a live Box this instance produced (checked by `ours`); it is freed only through
    // fmi2FreeFMUstate/fmi2FreeInstance on this instance, which cannot run during this call.
    Ok(unsafe { &*p })
}

/// Hands `sim` out as an FMU state, reusing `*slot` if it already holds one of ours.
fn store(inst: &mut Instance, slot: *mut fmi2FMUstate, sim: Simulation) -> Result<(), FmiError> {
    if slot.is_null() {
        return Err(FmiError::error("FMUstate pointer is NULL"));
    }
    // SAFETY: non-NULL out-parameter of type fmi2FMUstate*, valid during the call.
    let existing = unsafe { *slot };
    if !existing.is_null()
        && let Ok(p) = ours(inst, existing)
    {
        // SAFETY: as in `read`, and no other reference to the snapshot exists during this call.
        unsafe { **p = sim };
        return Ok(());
    }
    let raw = Box::into_raw(Box::new(Box::new(sim)));
    inst.snapshots.push(raw as usize);
    write(slot, raw.cast(), "FMUstate")
}

/// The FMI state an instance is in after restoring `sim`.
fn state_of(sim: &Simulation) -> State {
    match (sim.phase(), sim.terminated()) {
        (Phase::Instantiated, _) => State::Instantiated,
        (Phase::Initialization, _) => State::InitializationMode,
        (Phase::Stepping, false) => State::StepComplete,
        (Phase::Stepping, true) => State::StepFailed,
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2GetFMUstate", mask::GET_FMU_STATE, |inst| {
        let sim = inst.sim.clone();
        store(inst, s, sim)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2SetFMUstate", mask::SET_FMU_STATE, |inst| {
        let mut sim = read(inst, s)?.as_ref().clone();
        sim.adopt_workspace(&mut inst.sim);
        inst.state = state_of(&sim);
        inst.sim = sim;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", mask::FREE_INSTANCE, |inst| {
        if s.is_null() {
            return Ok(fmi2Status::fmi2OK);
        }
        // SAFETY: non-NULL fmi2FMUstate* valid during the call.
        let p = unsafe { *s };
        if p.is_null() {
            return Ok(fmi2Status::fmi2OK);
        }
        ours(inst, p)?;
        inst.snapshots.retain(|&a| a != p as usize);
        // SAFETY: p is ours (checked) and now removed from the list, so it is freed exactly once.
        drop(unsafe { Box::from_raw(p.cast::<Snapshot>()) });
        write(s, std::ptr::null_mut(), "FMUstate")?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance(
        c,
        "fmi2SerializedFMUstateSize",
        mask::GET_FMU_STATE,
        |inst| {
            let n = read(inst, s)?.serialize().len();
            write(size, n, "size")?;
            Ok(fmi2Status::fmi2OK)
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    s: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", mask::GET_FMU_STATE, |inst| {
        let data = read(inst, s)?.serialize();
        if size < data.len() {
            return Err(FmiError::error(format!(
                "buffer of {size} bytes is smaller than the serialized state ({} bytes)",
                data.len()
            )));
        }
        let out = slice_mut(bytes.cast::<u8>(), data.len(), "serializedState")?;
        out.copy_from_slice(&data);
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", mask::SET_FMU_STATE, |inst| {
        let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
        let sim = inst.sim.deserialize(data)?;
        store(inst, s, sim)?;
        Ok(fmi2Status::fmi2OK)
    })
}
