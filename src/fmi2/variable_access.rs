//! Get and set by value reference: each reference checked against the model's table
//! (causality and variability decide who may set what when), the worst status of the parts
//! of a call returned, and a set that is refused in part not applied at all.
#![deny(unsafe_code)]

use super::{FmiError, FmuModel, Function, Instance, State, Status};
use crate::variables::{Causality, VarType, Variability};

/// The FMI name of a base type, as the messages print it.
fn type_name(ty: VarType) -> &'static str {
    ty.xml_name()
}

impl Instance {
    /// Look a value reference up; `Err` is the (logged) refusal.
    pub(super) fn variable(
        &self,
        function: Function,
        ty: VarType,
        vr: u32,
    ) -> Result<(Causality, Variability, String), Status> {
        match self.model.info().find(ty, vr) {
            Some(v) => Ok((v.causality, v.variability, v.name.clone())),
            None => Err(self.refuse(
                function,
                format!("unknown value reference {vr} of type {}", type_name(ty)),
            )),
        }
    }

    /// FMI 2.0 section 4.2.4: who may be set in which state.
    fn may_set(&self, function: Function, ty: VarType, vr: u32) -> Result<(), Status> {
        let (causality, variability, name) = self.variable(function, ty, vr)?;
        let ok = match self.state {
            State::Instantiated | State::InitializationMode => {
                matches!(causality, Causality::Input | Causality::Parameter)
                    && variability != Variability::Constant
            }
            State::StepComplete => {
                causality == Causality::Input
                    || (causality == Causality::Parameter && variability == Variability::Tunable)
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.refuse(
                function,
                format!(
                    "`{name}` (causality {}, variability {}) cannot be set in state {}",
                    causality.xml_name(),
                    variability.xml_name(),
                    self.state.name_for(function)
                ),
            ))
        }
    }

    /// Run `get` for each value reference, accumulating the worst status; values are
    /// written only where the get succeeded.
    pub(crate) fn get_each<T>(
        &mut self,
        function: Function,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        get: impl Fn(&mut dyn FmuModel, u32) -> Result<T, FmiError>,
    ) -> Status {
        self.get_each_ready(function, ty, vrs, out, |_, _| None, get)
    }

    /// [`Instance::get_each`], with `ready` the model's answer for values that are there to
    /// be read ([`FmuModel::ready_real`]): the leading values it answers are read through it
    /// (the same checks: the state, each value reference in the table), the rest by `get`.
    #[inline]
    pub(crate) fn get_each_ready<T>(
        &mut self,
        function: Function,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        ready: impl Fn(&dyn FmuModel, u32) -> Option<T>,
        get: impl Fn(&mut dyn FmuModel, u32) -> Result<T, FmiError>,
    ) -> Status {
        if let Err(s) = self.allowed(function) {
            return s;
        }
        let model = self.model.as_ref();
        let info = model.info();
        let mut read = 0;
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            if info.find(ty, *vr).is_none() {
                break;
            }
            match ready(model, *vr) {
                Some(v) => *slot = v,
                None => break,
            }
            read += 1;
        }
        if read == vrs.len().min(out.len()) {
            return Status::Ok;
        }
        self.get_rest(function, ty, &vrs[read..], &mut out[read..], get)
    }

    /// The values `get_each_ready`'s `ready` did not answer, one by one through `get`.
    #[inline(never)]
    fn get_rest<T>(
        &mut self,
        function: Function,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        get: impl Fn(&mut dyn FmuModel, u32) -> Result<T, FmiError>,
    ) -> Status {
        let mut status = Status::Ok;
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            // Only whether it exists: `variable` copies the name, and a master reads its
            // outputs at every step.
            if self.model.info().find(ty, *vr).is_none() {
                if let Err(s) = self.variable(function, ty, *vr) {
                    status = status.worst(s);
                }
                continue;
            }
            match get(self.model.as_mut(), *vr) {
                Ok(v) => *slot = v,
                Err(e) => status = status.worst(self.refuse(function, e)),
            }
        }
        status
    }

    pub(crate) fn set_each<T: Copy>(
        &mut self,
        function: Function,
        ty: VarType,
        vrs: &[u32],
        values: &[T],
        set: impl Fn(&mut dyn FmuModel, u32, T) -> Result<(), FmiError>,
    ) -> Status {
        if let Err(s) = self.allowed(function) {
            return s;
        }
        // Atomic (README "Behaviour at the FMI interface"): every value reference is checked
        // before any value is applied, and when the model refuses a value the settings are
        // put back as they were before the call. Every refusal of the call is logged.
        let mut status = Status::Ok;
        for vr in vrs {
            if let Err(s) = self.may_set(function, ty, *vr) {
                status = status.worst(s);
            }
        }
        if status != Status::Ok {
            return status;
        }
        let saved = self.model.save_settings();
        for (vr, value) in vrs.iter().zip(values) {
            if let Err(e) = set(self.model.as_mut(), *vr, *value) {
                status = status.worst(self.refuse(function, e));
            }
        }
        if status != Status::Ok {
            self.model.restore_settings(saved);
            self.log(
                status,
                &format!("{function}: no value of this call was set"),
            );
        }
        status
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_each_ready(
            Function::fmi2GetReal,
            VarType::Real,
            vrs,
            out,
            |m, vr| m.ready_real(vr),
            |m, vr| m.get_real(vr),
        )
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_each(
            Function::fmi2GetInteger,
            VarType::Integer,
            vrs,
            out,
            |m, vr| m.get_integer(vr),
        )
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        self.get_each(
            Function::fmi2GetBoolean,
            VarType::Boolean,
            vrs,
            out,
            |m, vr| m.get_boolean(vr),
        )
    }
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Status {
        self.get_each(
            Function::fmi2GetString,
            VarType::String,
            vrs,
            out,
            |m, vr| m.get_string(vr),
        )
    }
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_each(
            Function::fmi2SetReal,
            VarType::Real,
            vrs,
            values,
            |m, vr, v| m.set_real(vr, v),
        )
    }
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_each(
            Function::fmi2SetInteger,
            VarType::Integer,
            vrs,
            values,
            |m, vr, v| m.set_integer(vr, v),
        )
    }
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.set_each(
            Function::fmi2SetBoolean,
            VarType::Boolean,
            vrs,
            values,
            |m, vr, v| m.set_boolean(vr, v),
        )
    }
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        self.set_each(
            Function::fmi2SetString,
            VarType::String,
            vrs,
            values,
            |m, vr, v| m.set_string(vr, v),
        )
    }
}
