//! The Co-Simulation functions: input derivatives, doStep, cancel and the status queries.

use crate::breaker::Event;
use crate::cosim::{CosimError, Phase, Simulation};
use crate::fmi2::boundary::{FmiError, slice, with_instance, write};
use crate::fmi2::instance::{Category, Instance};
use crate::fmi2::states::{State, mask};
use crate::fmi2::types::*;

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(
        c,
        "fmi2SetRealInputDerivatives",
        mask::SET_INPUT_DERIVATIVES,
        |inst| {
            let vrs = slice(vr, n, "vr")?;
            let orders = slice(order, n, "order")?;
            let xs = slice(value, n, "value")?;
            // all or nothing: every entry is checked before the first is set (a check, not a trial
            // on a clone of the whole simulation, which cost more than a 10 us doStep in the tail
            // of the 20 kA scenario)
            for k in 0..n {
                Simulation::check_input_derivative(vrs[k], orders[k], xs[k])?;
            }
            for k in 0..n {
                inst.sim.set_input_derivative(vrs[k], orders[k], xs[k])?;
            }
            Ok(fmi2Status::fmi2OK)
        },
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    n: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(
        c,
        "fmi2GetRealOutputDerivatives",
        mask::GET_OUTPUT_DERIVATIVES,
        |_| {
            if n == 0 {
                return Ok(fmi2Status::fmi2OK);
            }
            Err(FmiError::error(
                "output derivatives are not provided (maxOutputDerivativeOrder = 0)",
            ))
        },
    )
}

fn log_events(inst: &mut Instance) {
    for e in inst.sim.drain_events() {
        let msg = match e {
            Event::LatchReleased {
                time,
                cause,
                current,
            } => format!(
                "t = {time:.9} s: latch released ({} release) at i = {current:.3} A",
                cause.name()
            ),
            Event::MechanismMoving {
                time,
                cause,
                current,
            } => {
                let what = match cause {
                    crate::breaker::TripCause::Magnetic => {
                        "armature pull above its calibrated preload"
                    }
                    crate::breaker::TripCause::Thermal => {
                        "bimetal push past the latched equilibrium"
                    }
                    _ => "electrodynamic force above half the contact force",
                };
                format!("t = {time:.9} s: mechanism moving ({what}) at i = {current:.3} A")
            }
            Event::ContactSeparated {
                time,
                current,
                blow_open,
            } => format!(
                "t = {time:.9} s: contact separation at i = {current:.3} A{}",
                if blow_open {
                    " (blown open by the electrodynamic force)"
                } else {
                    ""
                }
            ),
            Event::ContactsTouched { time } => format!("t = {time:.9} s: contacts touch again"),
            Event::OpenStop { time, speed } => format!(
                "t = {time:.9} s: contact arm at the open stop (contact speed {speed:.3} m/s)"
            ),
            Event::AtRest { time } => format!("t = {time:.9} s: mechanism at rest, open"),
            Event::ArcIgnited { time, current } => {
                format!("t = {time:.9} s: arc ignition at i = {current:.3} A")
            }
            Event::OpenedWithoutArc { time } => {
                format!("t = {time:.9} s: contacts parted below the minimum arc current: no arc")
            }
            Event::ArcExtinguished { time, gap } => format!(
                "t = {time:.9} s: arc extinction at a current zero (gap {:.3} mm)",
                gap * 1e3
            ),
            Event::Restrike { time, current } => format!(
                "t = {time:.9} s: re-strike: current {current:.3} A through the open pole (logged once)"
            ),
        };
        inst.log(fmi2Status::fmi2OK, Category::Events, &msg);
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", mask::DO_STEP, |inst| {
        debug_assert_eq!(inst.sim.phase(), Phase::Stepping);
        let r = inst
            .sim
            .do_step(current_communication_point, communication_step_size);
        log_events(inst);
        match r {
            Ok(()) => {
                inst.last_step_status = fmi2Status::fmi2OK;
                Ok(fmi2Status::fmi2OK)
            }
            Err(e @ CosimError::Advance(_)) => {
                inst.last_step_status = fmi2Status::fmi2Discard;
                inst.state = State::StepFailed;
                Err(FmiError::from(e))
            }
            Err(e) => Err(e.into()),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // doStep always completes synchronously: there is never a step to cancel
    with_instance(c, "fmi2CancelStep", mask::CANCEL_STEP, |_| {
        Ok(fmi2Status::fmi2OK)
    })
}

fn unavailable(kind: fmi2StatusKind, what: &str) -> FmiError {
    FmiError::error(format!(
        "status kind {kind} is not available through {what}"
    ))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    with_instance(c, "fmi2GetStatus", mask::GET_STATUS, |inst| {
        if s != fmi2DoStepStatus {
            return Err(unavailable(s, "fmi2GetStatus"));
        }
        write(value, inst.last_step_status, "value")?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetRealStatus", mask::GET_STATUS, |inst| {
        if s != fmi2LastSuccessfulTime {
            return Err(unavailable(s, "fmi2GetRealStatus"));
        }
        write(value, inst.sim.last_successful_time(), "value")?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2GetIntegerStatus", mask::GET_STATUS, |_| {
        Err(unavailable(s, "fmi2GetIntegerStatus"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2GetBooleanStatus", mask::GET_STATUS, |inst| {
        if s != fmi2Terminated {
            return Err(unavailable(s, "fmi2GetBooleanStatus"));
        }
        let t = if inst.sim.terminated() {
            fmi2True
        } else {
            fmi2False
        };
        write(value, t, "value")?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2GetStringStatus", mask::GET_STATUS, |_| {
        Err(unavailable(s, "fmi2GetStringStatus"))
    })
}
