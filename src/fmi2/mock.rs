//! A test model of the layer: x (input) is integrated into y (output) as dy/dt = k x,
//! k a fixed parameter; a step that would pass `fail_after` stops there (fmi2Discard), and
//! a step size of exactly 13 panics.
#![deny(unsafe_code)]

use super::{FmiError, FmuModel, StepOutcome};
use crate::variables::{Causality, Initial, ModelInfo, Start, VarType, Variability, Variable};
use std::any::Any;

pub struct Mock {
    info: ModelInfo,
    pub x: f64,
    pub y: f64,
    pub k: f64,
    pub t: f64,
    pub fail_after: f64,
    pub events: Vec<String>,
}

fn var(
    vr: u32,
    name: &str,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    start: Option<f64>,
) -> Variable {
    Variable {
        vr,
        name: name.into(),
        ty: VarType::Real,
        causality,
        variability,
        initial,
        start: start.map(Start::Real),
        unit: None,
        display_unit: None,
        description: String::new(),
    }
}

impl Mock {
    pub fn new() -> Self {
        let variables = vec![
            var(
                1,
                "x",
                Causality::Input,
                Variability::Continuous,
                None,
                Some(1.0),
            ),
            var(
                2,
                "y",
                Causality::Output,
                Variability::Continuous,
                Some(Initial::Calculated),
                None,
            ),
            var(
                3,
                "k",
                Causality::Parameter,
                Variability::Fixed,
                Some(Initial::Exact),
                Some(2.0),
            ),
        ];
        Self {
            info: ModelInfo::new(
                "Mock",
                "Mock",
                String::new(),
                "0",
                variables,
                (0.0, 1.0, 1e-6, 0.1),
                "{mock}".into(),
            ),
            x: 1.0,
            y: 0.0,
            k: 2.0,
            t: 0.0,
            fail_after: f64::INFINITY,
            events: Vec::new(),
        }
    }
}

#[derive(Clone)]
struct Snap(f64, f64, f64);

impl FmuModel for Mock {
    fn info(&self) -> &ModelInfo {
        &self.info
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, FmiError> {
        Ok([self.x, self.y, self.k][vr as usize - 1])
    }
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        if !value.is_finite() {
            return Err(FmiError::Invalid(format!(
                "`{}` = {value} must be finite",
                ["x", "y", "k"][vr as usize - 1]
            )));
        }
        match vr {
            1 => self.x = value,
            _ => self.k = value,
        }
        Ok(())
    }
    fn get_integer(&mut self, _: u32) -> Result<i32, FmiError> {
        unreachable!("no Integer variables")
    }
    fn set_integer(&mut self, _: u32, _: i32) -> Result<(), FmiError> {
        unreachable!("no Integer variables")
    }
    fn get_boolean(&mut self, _: u32) -> Result<bool, FmiError> {
        unreachable!("no Boolean variables")
    }
    fn set_boolean(&mut self, _: u32, _: bool) -> Result<(), FmiError> {
        unreachable!("no Boolean variables")
    }
    fn get_string(&mut self, _: u32) -> Result<String, FmiError> {
        unreachable!("no String variables")
    }
    fn set_string(&mut self, _: u32, _: &str) -> Result<(), FmiError> {
        unreachable!("no String variables")
    }
    fn setup_experiment(
        &mut self,
        _: Option<f64>,
        start: f64,
        _: Option<f64>,
    ) -> Result<Option<String>, FmiError> {
        self.t = start;
        Ok(None)
    }
    fn exit_initialization(&mut self) -> Result<(), FmiError> {
        self.events.push("mock initialised".into());
        Ok(())
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        if h == 13.0 {
            panic!("mock panics on a step of 13");
        }
        let end = (self.t + h).min(self.fail_after);
        self.y += self.k * self.x * (end - self.t);
        let reached = end == self.t + h;
        self.t = end;
        Ok(if reached {
            StepOutcome::Completed
        } else {
            StepOutcome::Discarded {
                last_successful_time: end,
                message: "mock limit".into(),
            }
        })
    }
    fn reset(&mut self) -> Result<(), FmiError> {
        *self = Mock::new();
        Ok(())
    }
    fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError> {
        Ok(Box::new(Snap(self.y, self.t, self.x)))
    }
    fn restore(&mut self, s: &dyn Any) -> Result<(), FmiError> {
        let s = s.downcast_ref::<Snap>().ok_or(FmiError::ForeignState)?;
        (self.y, self.t, self.x) = (s.0, s.1, s.2);
        Ok(())
    }
    fn serialize(&mut self, s: &dyn Any) -> Result<Vec<u8>, FmiError> {
        let s = s.downcast_ref::<Snap>().ok_or(FmiError::ForeignState)?;
        Ok([s.0, s.1, s.2]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect())
    }
    fn deserialize(&mut self, b: &[u8]) -> Result<Box<dyn Any>, FmiError> {
        if b.len() != 24 {
            return Err(FmiError::Invalid("bad length".into()));
        }
        let f = |i: usize| f64::from_le_bytes(b[8 * i..8 * i + 8].try_into().unwrap());
        Ok(Box::new(Snap(f(0), f(1), f(2))))
    }
    fn take_events(&mut self) -> Vec<String> {
        std::mem::take(&mut self.events)
    }
    fn has_events(&self) -> bool {
        !self.events.is_empty()
    }
    fn save_settings(&self) -> Box<dyn Any> {
        Box::new((self.x, self.k))
    }
    fn restore_settings(&mut self, saved: Box<dyn Any>) {
        if let Ok(s) = saved.downcast::<(f64, f64)>() {
            (self.x, self.k) = *s;
        }
    }
}
