//! Get and set of FMI 3.0 variables through the generic layer: a call's value references are
//! resolved in the FMI 3 view of the catalogue ([`Catalogue3`]), arrays are expanded into
//! their elements, the number of values is checked against the sizes, and the elements go
//! through the layer's checked, status-accumulating and atomic get/set of the catalogue
//! variables ([`Instance::get_each`], [`Instance::set_each`]), so that FMI 2.0 and FMI 3.0
//! share every rule of who may get and set what when.
//!
//! A call whose value references cannot all be resolved, or whose `nValues` does not match
//! them, is refused as a whole (fmi3Error, logged, no effect): the layout of the values
//! depends on every variable's size.
#![forbid(unsafe_code)]

use super::catalogue::{Catalogue3, Type3};
use crate::fmi2::{FmiError, FmuModel, Function, Instance, Status};
use crate::variables::VarType;

/// Where each value of a call goes.
#[derive(Clone, Copy)]
enum Slot {
    Time,
    Element(u32),
}

/// The slots of `vrs` (one per value), or the logged refusal.
fn plan(
    inst: &Instance,
    catalogue: &Catalogue3,
    f: Function,
    ty: Type3,
    vrs: &[u32],
    n_values: usize,
) -> Result<(VarType, Vec<Slot>), Status> {
    inst.allowed(f)?;
    let mut slots = Vec::with_capacity(n_values);
    let mut catalogue_type = match ty {
        Type3::Float64 => VarType::Real,
        Type3::UInt64 => VarType::Integer,
        Type3::Boolean => VarType::Boolean,
        Type3::String => VarType::String,
    };
    for &vr in vrs {
        let Some(v) = catalogue.find(vr) else {
            return Err(inst.refuse(f, format!("unknown value reference {vr}")));
        };
        if v.ty != ty {
            return Err(inst.refuse(
                f,
                format!(
                    "value reference {vr} is `{}`, of type {}, not {}",
                    v.name,
                    v.ty.xml_name(),
                    ty.xml_name()
                ),
            ));
        }
        catalogue_type = v.catalogue_type;
        if v.is_time() {
            slots.push(Slot::Time);
        } else {
            slots.extend(v.elements.iter().map(|e| Slot::Element(*e)));
        }
    }
    if slots.len() != n_values {
        return Err(inst.refuse(
            f,
            format!(
                "nValues = {n_values}, but the {} value reference(s) have {} value(s) (arrays count their elements)",
                vrs.len(),
                slots.len()
            ),
        ));
    }
    Ok((catalogue_type, slots))
}

fn elements(slots: &[Slot]) -> Vec<u32> {
    slots
        .iter()
        .filter_map(|s| match s {
            Slot::Element(e) => Some(*e),
            Slot::Time => None,
        })
        .collect()
}

/// Get `vrs` into `out` (`nValues` = `out.len()`); `time` turns the instance's time into a
/// value (only Float64 has the variable `time`).
#[allow(clippy::too_many_arguments)]
fn get<T: Clone>(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    ty: Type3,
    vrs: &[u32],
    out: &mut [T],
    time: impl Fn(f64) -> T,
    read: impl Fn(&mut dyn FmuModel, u32) -> Result<T, FmiError>,
) -> Status {
    let (catalogue_type, slots) = match plan(inst, catalogue, f, ty, vrs, out.len()) {
        Ok(p) => p,
        Err(s) => return s,
    };
    let element_vrs = elements(&slots);
    let mut values: Vec<T> = slots
        .iter()
        .zip(out.iter())
        .filter(|(s, _)| matches!(s, Slot::Element(_)))
        .map(|(_, o)| o.clone())
        .collect();
    let status = inst.get_each(f, catalogue_type, &element_vrs, &mut values, read);
    let now = inst.time();
    let mut values = values.into_iter();
    for (slot, o) in slots.iter().zip(out.iter_mut()) {
        match slot {
            Slot::Time => *o = time(now),
            Slot::Element(_) => {
                if let Some(v) = values.next() {
                    *o = v;
                }
            }
        }
    }
    status
}

fn set<T: Copy>(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    ty: Type3,
    vrs: &[u32],
    values: &[T],
    write: impl Fn(&mut dyn FmuModel, u32, T) -> Result<(), FmiError>,
) -> Status {
    let (catalogue_type, slots) = match plan(inst, catalogue, f, ty, vrs, values.len()) {
        Ok(p) => p,
        Err(s) => return s,
    };
    if slots.iter().any(|s| matches!(s, Slot::Time)) {
        return inst.refuse(
            f,
            "`time` is the independent variable: it cannot be set (no value of this call was set)",
        );
    }
    inst.set_each(f, catalogue_type, &elements(&slots), values, write)
}

pub fn get_float64(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    out: &mut [f64],
) -> Status {
    get(
        inst,
        catalogue,
        f,
        Type3::Float64,
        vrs,
        out,
        |t| t,
        |m, vr| m.get_real(vr),
    )
}

pub fn set_float64(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    values: &[f64],
) -> Status {
    set(
        inst,
        catalogue,
        f,
        Type3::Float64,
        vrs,
        values,
        |m, vr, v| m.set_real(vr, v),
    )
}

fn name_of(m: &dyn FmuModel, vr: u32) -> String {
    m.info()
        .find(VarType::Integer, vr)
        .map_or_else(|| vr.to_string(), |v| v.name.clone())
}

/// The catalogue's counts are Integer (i32, never negative): read as UInt64.
pub fn get_uint64(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    out: &mut [u64],
) -> Status {
    get(
        inst,
        catalogue,
        f,
        Type3::UInt64,
        vrs,
        out,
        |_| 0,
        |m, vr| {
            let x = m.get_integer(vr)?;
            u64::try_from(x).map_err(|_| {
                FmiError::Invalid(format!(
                    "`{}` = {x} is negative: not a count",
                    name_of(m, vr)
                ))
            })
        },
    )
}

/// A UInt64 set is a count the model takes as an Integer: above 2^31 - 1 it is refused.
pub fn set_uint64(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    values: &[u64],
) -> Status {
    set(
        inst,
        catalogue,
        f,
        Type3::UInt64,
        vrs,
        values,
        |m, vr, v| {
            let x = i32::try_from(v).map_err(|_| {
                FmiError::Invalid(format!(
                    "`{}` = {v} is larger than {} (the largest count this FMU takes)",
                    name_of(m, vr),
                    i32::MAX
                ))
            })?;
            m.set_integer(vr, x)
        },
    )
}

pub fn get_boolean(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    out: &mut [bool],
) -> Status {
    get(
        inst,
        catalogue,
        f,
        Type3::Boolean,
        vrs,
        out,
        |_| false,
        |m, vr| m.get_boolean(vr),
    )
}

pub fn set_boolean(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    values: &[bool],
) -> Status {
    set(
        inst,
        catalogue,
        f,
        Type3::Boolean,
        vrs,
        values,
        |m, vr, v| m.set_boolean(vr, v),
    )
}

pub fn get_string(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    out: &mut [String],
) -> Status {
    get(
        inst,
        catalogue,
        f,
        Type3::String,
        vrs,
        out,
        |_| String::new(),
        |m, vr| m.get_string(vr),
    )
}

pub fn set_string(
    inst: &mut Instance,
    catalogue: &Catalogue3,
    f: Function,
    vrs: &[u32],
    values: &[&str],
) -> Status {
    set(
        inst,
        catalogue,
        f,
        Type3::String,
        vrs,
        values,
        |m, vr, v| m.set_string(vr, v),
    )
}

/// A get or set of a type this FMU has no variable of (Float32, Int8, ..., Binary): with
/// value references, refused, naming what each one is.
pub fn no_variable_of_type(
    inst: &Instance,
    catalogue: &Catalogue3,
    f: Function,
    type_name: &str,
    vrs: &[u32],
) -> Status {
    if let Err(s) = inst.allowed(f) {
        return s;
    }
    let Some(&vr) = vrs.first() else {
        return Status::Ok;
    };
    let what = match catalogue.find(vr) {
        Some(v) => format!("is `{}`, of type {}", v.name, v.ty.xml_name()),
        None => "is unknown".to_string(),
    };
    inst.refuse(
        f,
        format!("value reference {vr} {what}: this FMU has no {type_name} variables"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::mock::Mock;
    use crate::fmi2::{Logger, State};
    use std::sync::{Arc, Mutex};

    type Log = Arc<Mutex<Vec<String>>>;

    fn initialised() -> (Instance, Catalogue3, Log) {
        let log: Log = Arc::default();
        let sink = log.clone();
        let logger: Logger =
            Box::new(move |_, c, m| sink.lock().unwrap().push(format!("{c}: {m}")));
        let mut i = Instance::new("t".into(), Box::new(Mock::new()), logger, false);
        let catalogue = Catalogue3::of(i.info());
        let f = Function::fmi3EnterInitializationMode;
        assert_eq!(i.setup_experiment_as(f, None, 0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode_as(f), Status::Ok);
        assert_eq!(
            i.exit_initialization_mode_as(Function::fmi3ExitInitializationMode),
            Status::Ok
        );
        (i, catalogue, log)
    }

    #[test]
    fn time_and_scalars_are_read_and_a_wrong_number_of_values_is_refused_with_a_log_line() {
        let (mut i, c, log) = initialised();
        assert_eq!(i.do_step_as(Function::fmi3DoStep, 0.0, 0.5), Status::Ok);
        let f = Function::fmi3GetFloat64;
        let mut out = [f64::NAN; 3];
        assert_eq!(get_float64(&mut i, &c, f, &[0, 1, 2], &mut out), Status::Ok);
        // y = k x t = 2 * 1 * 0.5
        assert_eq!(out, [0.5, 1.0, 1.0]);
        let mut two = [f64::NAN; 2];
        assert_eq!(
            get_float64(&mut i, &c, f, &[0, 1, 2], &mut two),
            Status::Error
        );
        assert!(two.iter().all(|x| x.is_nan()));
        assert!(log.lock().unwrap().iter().any(|m| m.contains(
            "fmi3GetFloat64: nValues = 2, but the 3 value reference(s) have 3 value(s)"
        )));
        // Setting time is refused, setting the input works, the output cannot be set.
        let s = Function::fmi3SetFloat64;
        assert_eq!(set_float64(&mut i, &c, s, &[0], &[1.0]), Status::Error);
        assert_eq!(set_float64(&mut i, &c, s, &[1], &[3.0]), Status::Ok);
        assert_eq!(set_float64(&mut i, &c, s, &[2], &[3.0]), Status::Error);
        assert_eq!(i.state(), State::StepComplete);
        // A type this FMU does not have.
        assert_eq!(
            no_variable_of_type(&i, &c, Function::fmi3GetInt32, "Int32", &[1]),
            Status::Error
        );
        assert!(log.lock().unwrap().iter().any(|m| m.contains(
            "value reference 1 is `x`, of type Float64: this FMU has no Int32 variables"
        )));
        assert_eq!(
            no_variable_of_type(&i, &c, Function::fmi3GetInt32, "Int32", &[]),
            Status::Ok
        );
    }

    #[test]
    fn a_get_before_initialisation_is_refused_by_the_state_machine() {
        let mut i = Instance::new(
            "t".into(),
            Box::new(Mock::new()),
            Box::new(|_, _, _| {}),
            false,
        );
        let c = Catalogue3::of(i.info());
        let mut out = [0.0];
        assert_eq!(
            get_float64(&mut i, &c, Function::fmi3GetFloat64, &[2], &mut out),
            Status::Error
        );
    }
}
