//! One FMI instance around a model: the lifecycle (the state machine's checks, the
//! experiment, initialisation, steps, reset), logging and refusals. The value access and
//! the FMU states are in [`super::variable_access`] and [`super::fmu_state`].
#![deny(unsafe_code)]

use super::{FmiError, FmuModel, Function, State, Status, StepOutcome};
use crate::variables::{ModelInfo, LOG_CATEGORIES};
use std::any::Any;
use std::collections::BTreeSet;

/// The importer's logger, bound to its environment and the instance name by [`super::ffi`].
pub type Logger = Box<dyn Fn(Status, &str, &str) + Send>;

/// An FMU state handed out by fmi2GetFMUstate.
pub struct FmuState {
    pub(super) model: Box<dyn Any>,
    pub(super) state: State,
}

/// One FMI instance.
pub struct Instance {
    pub name: String,
    pub(super) model: Box<dyn FmuModel>,
    pub(super) state: State,
    pub(crate) logger: Logger,
    /// Categories switched on besides the status categories (which are always on).
    pub(super) debug_categories: BTreeSet<&'static str>,
    pub(super) last_successful_time: f64,
    /// `stopTime` of fmi2SetupExperiment when defined: no step may end past it.
    pub(super) stop_time: Option<f64>,
    /// Keeps the strings returned by fmi2GetString alive until the next call.
    pub(crate) string_buffer: Vec<std::ffi::CString>,
    /// The bytes of the last state sized by fmi2SerializedFMUstateSize (by state address),
    /// so that fmi2SerializeFMUstate does not serialize twice.
    pub(crate) serialize_cache: Option<(usize, Vec<u8>)>,
    /// Addresses of the FMU states handed out and not yet freed: the FFI checks a state
    /// pointer against them before reading it, and frees those left with the instance.
    pub(crate) live_states: BTreeSet<usize>,
}

impl Instance {
    pub fn new(name: String, model: Box<dyn FmuModel>, logger: Logger, logging_on: bool) -> Self {
        let mut debug_categories = BTreeSet::new();
        if logging_on {
            debug_categories.insert("logEvents");
        }
        Self {
            name,
            model,
            state: State::Instantiated,
            logger,
            debug_categories,
            last_successful_time: 0.0,
            stop_time: None,
            string_buffer: Vec::new(),
            serialize_cache: None,
            live_states: BTreeSet::new(),
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn info(&self) -> &ModelInfo {
        self.model.info()
    }

    /// Send a message: status messages always, others under logEvents when switched on.
    pub fn log(&self, status: Status, message: &str) {
        let category = status.category();
        if status != Status::Ok
            || self.debug_categories.contains(category)
            || self.debug_categories.contains("logAll")
        {
            (self.logger)(status, category, message);
        }
    }

    /// Send the model's events (under logEvents); the common case, none, costs one call.
    #[inline]
    pub(super) fn flush_events(&mut self) {
        if self.model.has_events() {
            self.send_events();
        }
    }

    #[cold]
    #[inline(never)]
    fn send_events(&mut self) {
        for e in self.model.take_events() {
            self.log(Status::Ok, &e);
        }
    }

    /// Log and return `status` (Error unless said otherwise) for a refused call.
    pub fn refuse(&self, function: impl AsRef<str>, message: impl std::fmt::Display) -> Status {
        let function = function.as_ref();
        self.log(Status::Error, &format!("{function}: {message}"));
        Status::Error
    }

    /// The state-machine check of every function (its mask of [`Function::mask`]).
    #[inline]
    pub fn allowed(&self, function: Function) -> Result<(), Status> {
        if self.state as u32 & function.mask() != 0 {
            return Ok(());
        }
        Err(self.not_allowed(function))
    }

    /// The refusal of a call in a state its mask does not have (logged).
    #[cold]
    #[inline(never)]
    fn not_allowed(&self, function: Function) -> Status {
        if self.state == State::Fatal {
            self.log(
                Status::Fatal,
                &format!("{function}: the instance is in a fatal state"),
            );
            return Status::Fatal;
        }
        self.refuse(
            function,
            format!("not allowed in state {}", self.state.name_for(function)),
        )
    }

    /// Called by the FFI boundary after a caught panic.
    pub fn set_fatal(&mut self, function: Function, what: &str) {
        self.state = State::Fatal;
        self.log(
            Status::Fatal,
            &format!("{function}: internal error (panic): {what}"),
        );
    }

    pub(super) fn fail(&mut self, function: Function, message: FmiError) -> Status {
        self.state = State::Error;
        self.refuse(function, message)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.set_debug_logging_as(Function::fmi2SetDebugLogging, on, categories)
    }

    /// fmi2SetDebugLogging or fmi3SetDebugLogging (`f`).
    pub fn set_debug_logging_as(&mut self, f: Function, on: bool, categories: &[String]) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        let known: Vec<&'static str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
        let mut status = Status::Ok;
        let chosen: Vec<&'static str> = if categories.is_empty() {
            known.clone()
        } else {
            let mut v = Vec::new();
            for c in categories {
                match known.iter().find(|k| **k == c.as_str()) {
                    Some(k) => v.push(*k),
                    None => {
                        status = status.worst(self.refuse(
                            f,
                            format!("unknown log category `{c}` (known: {})", known.join(", ")),
                        ))
                    }
                }
            }
            v
        };
        for c in chosen {
            if on {
                self.debug_categories.insert(c);
            } else {
                self.debug_categories.remove(c);
            }
        }
        status
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        self.setup_experiment_as(Function::fmi2SetupExperiment, tolerance, start, stop)
    }

    /// The experiment: fmi2SetupExperiment, or the arguments of fmi3EnterInitializationMode.
    pub fn setup_experiment_as(
        &mut self,
        f: Function,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        if !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= start)) {
            return self.refuse(f, format!("startTime = {start}, stopTime = {stop:?}: need finite times, stopTime >= startTime"));
        }
        if let Some(t) = tolerance {
            if !(t.is_finite() && t > 0.0) {
                return self.refuse(f, format!("tolerance = {t} must be finite and > 0"));
            }
        }
        match self.model.setup_experiment(tolerance, start, stop) {
            Ok(warning) => {
                self.last_successful_time = start;
                self.stop_time = stop;
                match warning {
                    Some(w) => {
                        self.log(Status::Warning, &format!("{f}: {w}"));
                        Status::Warning
                    }
                    None => Status::Ok,
                }
            }
            Err(e) => self.refuse(f, e),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.enter_initialization_mode_as(Function::fmi2EnterInitializationMode)
    }

    pub fn enter_initialization_mode_as(&mut self, f: Function) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        self.state = State::InitializationMode;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        self.exit_initialization_mode_as(Function::fmi2ExitInitializationMode)
    }

    pub fn exit_initialization_mode_as(&mut self, f: Function) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        let result = self.model.exit_initialization();
        self.flush_events();
        match result {
            Ok(()) => {
                self.state = State::StepComplete;
                self.last_successful_time = self.model.time();
                Status::Ok
            }
            Err(e) => self.fail(f, e),
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.terminate_as(Function::fmi2Terminate)
    }

    pub fn terminate_as(&mut self, f: Function) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        self.state = State::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.reset_as(Function::fmi2Reset)
    }

    pub fn reset_as(&mut self, f: Function) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        match self.model.reset() {
            Ok(()) => {
                self.state = State::Instantiated;
                self.last_successful_time = 0.0;
                self.stop_time = None;
                Status::Ok
            }
            Err(e) => self.fail(f, e),
        }
    }

    #[inline]
    pub fn do_step(&mut self, current: f64, h: f64) -> Status {
        self.do_step_as(Function::fmi2DoStep, current, h)
    }

    #[inline(always)]
    pub fn do_step_as(&mut self, f: Function, current: f64, h: f64) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        // The checks of the arguments, all at once (a master steps at every communication
        // point); `refuse_step` finds which one failed and says so.
        let t = self.model.time();
        if !Self::step_size_ok(h)
            || !Self::at_time(current, t, h)
            || self
                .stop_time
                .is_some_and(|stop| Self::past_stop(current, h, stop))
        {
            return self.refuse_step(f, current, h, t);
        }
        let outcome = self.model.do_step(h);
        self.flush_events();
        match outcome {
            Ok(StepOutcome::Completed) => {
                self.last_successful_time = self.model.time();
                Status::Ok
            }
            Ok(StepOutcome::Discarded {
                last_successful_time,
                message,
            }) => self.discarded(f, t, h, last_successful_time, &message),
            Err(e) => self.fail(f, e),
        }
    }

    /// Whether `h` is finite and > 0. Written as float comparisons (`h - h` is 0 for a
    /// finite `h`, NaN otherwise; every comparison with NaN is false): the compiler turns
    /// `is_finite() && h > 0.0` into some thirty integer instructions on the bits.
    #[inline]
    #[allow(clippy::eq_op)]
    fn step_size_ok(h: f64) -> bool {
        h > 0.0 && h - h == 0.0
    }

    /// Whether the master's `current` is finite and the FMU's time `t`: the two are sums of
    /// the same step sizes in different orders.
    #[inline]
    fn at_time(current: f64, t: f64, h: f64) -> bool {
        // `t.abs().max(h).max(1e-3)` for a finite `h` (a NaN `t` gives `h`), as plain
        // comparisons: `f64::max` compiles to a NaN-aware sequence of masks.
        let larger = |a: f64, b: f64| if a > b { a } else { b };
        let tolerance = 1e-9 * larger(larger(t.abs(), h), 1e-3);
        current.abs() < f64::INFINITY && (current - t).abs() <= tolerance
    }

    /// FMI 2.0 (fmi2SetupExperiment), FMI 3.0 (fmi3EnterInitializationMode): with
    /// stopTimeDefined, the FMU is not stepped past stopTime (within the rounding of the
    /// master's sum of steps).
    #[inline]
    fn past_stop(current: f64, h: f64, stop: f64) -> bool {
        current + h > stop + 1e-9 * stop.abs().max(h).max(1e-3)
    }

    /// The refusal of a step whose arguments [`Instance::do_step_as`] did not accept: the
    /// first check that fails, in the order step size, communication point, stop time.
    #[cold]
    #[inline(never)]
    fn refuse_step(&self, f: Function, current: f64, h: f64, t: f64) -> Status {
        if !Self::step_size_ok(h) {
            return self.refuse(
                f,
                format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if !Self::at_time(current, t, h) {
            return self.refuse(
                f,
                format!("currentCommunicationPoint = {current} differs from the FMU's time {t}"),
            );
        }
        let stop = self.stop_time.unwrap_or(f64::INFINITY);
        self.refuse(
            f,
            format!(
                "the step from {current} by {h} ends at {}, past stopTime = {stop} of {}",
                current + h,
                if f.is_fmi3() {
                    "fmi3EnterInitializationMode"
                } else {
                    "fmi2SetupExperiment"
                }
            ),
        )
    }

    /// A step the model discarded at `last_successful_time`: the state, the time, the log.
    #[cold]
    #[inline(never)]
    fn discarded(
        &mut self,
        f: Function,
        t: f64,
        h: f64,
        last_successful_time: f64,
        message: &str,
    ) -> Status {
        self.state = State::StepFailed;
        self.last_successful_time = last_successful_time;
        self.log(
            Status::Discard,
            &format!(
                "{f}: step from {t} by {h} discarded at t = {last_successful_time}: {message}"
            ),
        );
        Status::Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// The model's communication time \[s\] (FMI 3.0's variable `time`).
    pub fn time(&self) -> f64 {
        self.model.time()
    }
}
