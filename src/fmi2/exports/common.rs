//! Inquiry, instantiation, logging, initialization, termination and reset.

use crate::breaker::{RELEASE_CHECK_FIRST_CYCLE, RELEASE_CHECK_MULTIPLE, RELEASE_CHECK_SPAN};
use crate::cosim::Simulation;
use crate::fmi2::boundary::{FmiError, guard, slice, string, with_instance};
use crate::fmi2::description::{LOG_CATEGORIES, guid};
use crate::fmi2::instance::{Category, Instance, log_without_instance};
use crate::fmi2::states::{State, mask};
use crate::fmi2::types::*;
use crate::fmi2::uri::resource_dir;
use std::ffi::CString;
use std::os::raw::c_char;

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", mask::SET_DEBUG_LOGGING, |inst| {
        let on = logging_on != fmi2False;
        let names = slice(categories, n, "categories")?;
        // check all names before changing anything
        let mut picked = Vec::with_capacity(n);
        for &p in names {
            let name = string(p).ok_or_else(|| FmiError::error("a category name is NULL"))?;
            let k = LOG_CATEGORIES
                .iter()
                .position(|(c, _)| *c == name)
                .ok_or_else(|| {
                    let known: Vec<_> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    FmiError::error(format!(
                        "unknown log category '{name}' (known: {})",
                        known.join(", ")
                    ))
                })?;
            picked.push(k);
        }
        inst.logging_on = on || inst.logging_on;
        if picked.is_empty() {
            inst.logging_on = on;
            inst.categories = [on; LOG_CATEGORIES.len()];
        } else {
            for k in picked {
                inst.categories[k] = on;
            }
        }
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    guard(std::ptr::null_mut(), || {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL pointer to the importer's callback struct, copied at once.
        let callbacks = unsafe { *functions };
        let name = string(instance_name);
        let cname = CString::new(name.clone().unwrap_or_default()).unwrap_or_default();
        let fail = |msg: String| {
            log_without_instance(
                &callbacks,
                &cname,
                fmi2Status::fmi2Error,
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        if name.is_none() {
            return fail("instanceName is NULL".into());
        }
        if fmu_type != fmi2CoSimulation {
            return fail(format!(
                "fmuType {fmu_type} requested; FlexTrip implements Co-Simulation (1) only"
            ));
        }
        let expected = guid();
        match string(fmu_guid) {
            Some(g) if g == expected => {}
            Some(g) => return fail(format!("GUID '{g}' does not match this FMU's '{expected}'")),
            None => return fail("fmuGUID is NULL".into()),
        }
        let resources = match string(resource_location) {
            None => None,
            Some(uri) if uri.is_empty() => None,
            Some(uri) => match resource_dir(&uri) {
                Ok(p) => Some(p),
                Err(m) => return fail(m),
            },
        };
        let (model, note) = match crate::cosim::load_model(resources.as_deref()) {
            Ok(m) => m,
            Err(e) => return fail(e.to_string()),
        };
        let sim = match Simulation::new(model) {
            Ok(s) => s,
            Err(e) => return fail(e.to_string()),
        };
        let inst = Instance {
            name: cname.clone(),
            callbacks,
            logging_on: logging_on != fmi2False,
            categories: [true; LOG_CATEGORIES.len()],
            state: State::Instantiated,
            sim,
            resources,
            snapshots: Vec::new(),
            last_step_status: fmi2Status::fmi2OK,
        };
        if let Some(why) = note {
            inst.log(
                fmi2Status::fmi2Warning,
                Category::Warning,
                &format!("fmi2Instantiate: {why}"),
            );
        }
        Box::into_raw(Box::new(inst)).cast()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    guard((), || {
        // SAFETY: a non-NULL fmi2Component came from Box::into_raw in fmi2Instantiate and is freed only
        // here, once (the importer must not use it afterwards).
        let inst = unsafe { Box::from_raw(c.cast::<Instance>()) };
        for &addr in &inst.snapshots {
            // SAFETY: each address was produced by Box::into_raw of a Snapshot in fmu_state.rs and
            // removed from the list when freed, so each is freed exactly once.
            drop(unsafe { Box::from_raw(addr as *mut crate::fmi2::instance::Snapshot) });
        }
        drop(inst);
    });
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", mask::SETUP_EXPERIMENT, |inst| {
        let stop = (stop_time_defined != fmi2False).then_some(stop_time);
        inst.sim.setup_experiment(start_time, stop)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| {
            inst.sim.enter_initialization();
            inst.state = State::InitializationMode;
            Ok(fmi2Status::fmi2OK)
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| {
            inst.sim.exit_initialization()?;
            inst.state = State::StepComplete;
            let report = inst.sim.breaker().mechanism().mode_resolution();
            inst.log(fmi2Status::fmi2OK, Category::Model, &report);
            let check = inst.sim.release_check()?;
            let b = inst.sim.breaker();
            let ii = b.params().ii();
            let what = format!(
                "{RELEASE_CHECK_MULTIPLE} Ii = {:.0} A rms (50 Hz, from a current zero)",
                RELEASE_CHECK_MULTIPLE * ii
            );
            match check {
                Ok(Some(t)) => {
                    let when = if t <= RELEASE_CHECK_FIRST_CYCLE {
                        String::new()
                    } else {
                        format!(
                            ": inside the {:.0} ms that IEC 60947-2 allows, but not within the \
                             first {:.0} ms cycle (the armature, pulled by the magnet against its \
                             return-spring preload of {:.3} N, needs more than one current loop to \
                             drive the trip bar and the latch through)",
                            RELEASE_CHECK_SPAN * 1e3,
                            RELEASE_CHECK_FIRST_CYCLE * 1e3,
                            b.calibration().armature_preload
                        )
                    };
                    let msg = format!(
                        "instantaneous release checked on a copy of the breaker: at {what} the latch \
                         releases {:.3} ms after the current zero{when}",
                        t * 1e3
                    );
                    inst.log(fmi2Status::fmi2OK, Category::Model, &msg);
                    Ok(fmi2Status::fmi2OK)
                }
                Ok(None) => {
                    let m = &b.params().magnet;
                    let msg = format!(
                        "fmi2ExitInitializationMode: the instantaneous release does not operate: a \
                         copy of the breaker carrying {what} for {:.0} ms (IEC 60947-2: the release \
                         operates within 0.2 s at 1.2 Ii) did not release the latch. The calibration \
                         sets the armature's return-spring preload from Ii at the rest gap ({:.3} N, \
                         calibration.armature_preload); the armature, pulled by the magnet \
                         (magnet.mu_r = {}, magnet.saturation = {} T) against it, does not drive the \
                         trip bar and the latch through. The instance is initialized and usable",
                        RELEASE_CHECK_SPAN * 1e3,
                        b.calibration().armature_preload,
                        m.mu_r,
                        m.saturation
                    );
                    inst.log(fmi2Status::fmi2Warning, Category::Warning, &msg);
                    Ok(fmi2Status::fmi2Warning)
                }
                Err(e) => {
                    let msg = format!(
                        "fmi2ExitInitializationMode: the operation check of the instantaneous release \
                         (a copy of the breaker carrying {what}) failed: {e}. The instance is \
                         initialized and usable"
                    );
                    inst.log(fmi2Status::fmi2Warning, Category::Warning, &msg);
                    Ok(fmi2Status::fmi2Warning)
                }
            }
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", mask::TERMINATE, |inst| {
        inst.state = State::Terminated;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", mask::RESET, |inst| {
        inst.sim.reset()?;
        inst.state = State::Instantiated;
        inst.last_step_status = fmi2Status::fmi2OK;
        Ok(fmi2Status::fmi2OK)
    })
}
