//! fmi2Get*/fmi2Set* and the directional derivatives.

use crate::breaker::variables::{Value, ValueType};
use crate::fmi2::boundary::{FmiError, FmiResult, slice, slice_mut, with_instance};
use crate::fmi2::instance::Instance;
use crate::fmi2::states::mask;
use crate::fmi2::types::*;

/// Reads `n` values of type `ty` into `out`, converting with `conv`; `out` is written only when all
/// reads succeed.
fn get_values<T: Copy>(
    inst: &mut Instance,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut T,
    ty: ValueType,
    conv: fn(Value) -> T,
) -> FmiResult {
    let vrs = slice(vr, n, "vr")?;
    let mut tmp = Vec::with_capacity(n);
    for &r in vrs {
        tmp.push(conv(inst.sim.get(r, ty)?));
    }
    slice_mut(out, n, "value")?.copy_from_slice(&tmp);
    Ok(fmi2Status::fmi2OK)
}

fn real(v: Value) -> f64 {
    match v {
        Value::Real(x) => x,
        _ => f64::NAN,
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetReal", mask::GET, |inst| {
        get_values(inst, vr, n, value, ValueType::Real, real)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2GetInteger", mask::GET, |inst| {
        get_values(inst, vr, n, value, ValueType::Integer, |v| match v {
            Value::Integer(x) => x,
            _ => 0,
        })
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2GetBoolean", mask::GET, |inst| {
        get_values(inst, vr, n, value, ValueType::Boolean, |v| match v {
            Value::Boolean(true) => fmi2True,
            _ => fmi2False,
        })
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2GetString", mask::GET, |_| {
        match slice(vr, n, "vr")?.first() {
            None => Ok(fmi2Status::fmi2OK),
            Some(&r) => Err(FmiError::error(format!(
                "unknown value reference {r}: FlexTrip has no String variables"
            ))),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetReal", mask::SET, |inst| {
        let vrs = slice(vr, n, "vr")?;
        let xs = slice(value, n, "value")?;
        if n == 1 {
            inst.sim.set_real(vrs[0], xs[0])?;
        } else {
            // all or nothing: a bad value in the middle leaves every variable as it was
            let mut trial = inst.sim.clone();
            for (&r, &x) in vrs.iter().zip(xs) {
                trial.set_real(r, x)?;
            }
            inst.sim = trial;
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// Sets Integer or Boolean variables (parameters), all or nothing.
fn set_typed(
    inst: &mut Instance,
    vrs: &[fmi2ValueReference],
    xs: &[f64],
    ty: ValueType,
) -> FmiResult {
    let mut trial = inst.sim.clone();
    for (&r, &x) in vrs.iter().zip(xs) {
        trial.set_value(r, ty, x)?;
    }
    inst.sim = trial;
    Ok(fmi2Status::fmi2OK)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2SetInteger", mask::SET, |inst| {
        let vrs = slice(vr, n, "vr")?;
        let xs: Vec<f64> = slice(value, n, "value")?
            .iter()
            .map(|&x| f64::from(x))
            .collect();
        set_typed(inst, vrs, &xs, ValueType::Integer)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2SetBoolean", mask::SET, |inst| {
        let vrs = slice(vr, n, "vr")?;
        let xs: Vec<f64> = slice(value, n, "value")?
            .iter()
            .map(|&x| if x == fmi2False { 0.0 } else { 1.0 })
            .collect();
        set_typed(inst, vrs, &xs, ValueType::Boolean)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetString", mask::SET, |_| {
        match slice(vr, n, "vr")?.first() {
            None => Ok(fmi2Status::fmi2OK),
            Some(&r) => Err(FmiError::error(format!(
                "unknown value reference {r}: FlexTrip has no String variables"
            ))),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    v_unknown: *const fmi2ValueReference,
    n_unknown: usize,
    v_known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance(
        c,
        "fmi2GetDirectionalDerivative",
        mask::DIRECTIONAL_DERIVATIVE,
        |inst| {
            let unknowns = slice(v_unknown, n_unknown, "vUnknown_ref")?;
            let knowns = slice(v_known, n_known, "vKnown_ref")?;
            let seeds = slice(dv_known, n_known, "dvKnown")?;
            let mut tmp = Vec::with_capacity(n_unknown);
            for &u in unknowns {
                let mut acc = 0.0;
                for (&k, &s) in knowns.iter().zip(seeds) {
                    acc += inst.sim.directional_derivative(u, k)? * s;
                }
                tmp.push(acc);
            }
            slice_mut(dv_unknown, n_unknown, "dvUnknown")?.copy_from_slice(&tmp);
            Ok(fmi2Status::fmi2OK)
        },
    )
}
