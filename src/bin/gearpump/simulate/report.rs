//! The result of one operating point ([`PointReport`]): from a model run to its periodic
//! steady state or from a run of the packaged FMU, both from the outputs of the catalogue.
//! Its JSON object (`simulate --json`, `fmu --run --json`) and its row of map.csv are the
//! point's own facts and every reported output of the catalogue (`variables::Report`), in
//! the catalogue's order and under its keys: an output reported there is here without a
//! line of this file.

use gearpump::config::units::{BAR, REV_PER_MIN};
use gearpump::fmu::RunSummary;
use gearpump::mechanics::micromotion::{MicromotionMode, MicromotionReport};
use gearpump::model::{Inputs, ModelParameters, PumpModel, RevolutionStats, SteadyState};
use gearpump::solver::SolverStatistics;
use gearpump::variables::{
    reported, OutputName, OutputValues, PumpView, ReportConditions, Reported, Value,
    BEARING_CARRIED, BEARING_LOAD, DISPLACEMENT, ETA_V, REVOLUTIONS, SOLVER_RHS, SOLVER_STEPS,
};
use serde::ser::{Serialize, SerializeMap, Serializer};

/// The terms of the shaft torque that the model leaves out (Eq. 12; `mechanics::loads`).
pub const TORQUE_TERMS_NEGLECTED: &str = "churning losses (Eq. 12: no published drag model \
     fits gears flooded in a sealed housing; their viscous drag is the gap friction), mixed \
     friction of the bearings and teeth, gear inertia";

/// The result of one operating point, as printed by `simulate --json` and one row of `map`;
/// `fmu --run` fills it from the FMU's outputs ([`PointReport::from_fmu`]) and prints it
/// with the same printer.
#[derive(Debug, Clone)]
pub struct PointReport {
    pub speed_rpm: f64,
    /// Fluid temperature [deg C].
    pub temperature_c: f64,
    pub p_in_bar: f64,
    pub p_out_bar: f64,
    /// The reported outputs of the catalogue, in its order, in their reported units.
    pub outputs: Vec<Reported>,
    /// D n: the displacement carried by the chambers times the speed [L/min].
    pub theoretical_flow_l_min: f64,
    pub steps_per_revolution: f64,
    pub rhs_per_step: f64,
    /// "fixed_centres" or "converged".
    pub micromotion: &'static str,
    /// Why a bearing operating point is missing (the load exceeds what the film carries).
    pub bearing_error: Option<String>,
    pub converged: bool,
    pub wall_time_s: f64,
    /// Relative tolerance the integrator ran at: `--rtol`, or [`super::LOW_SPEED_RTOL`] below
    /// [`super::LOW_SPEED_RPM`]; for `fmu --run` the FMU's `solver.rtol` (not tightened).
    pub rtol: f64,
}

/// A value of the JSON object and the CSV row.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    Number(f64),
    Integer(i64),
    Boolean(bool),
    Text(String),
    Null,
}

impl Field {
    fn of(value: Option<Value>) -> Self {
        match value {
            Some(Value::Real(x)) => Field::Number(x),
            Some(Value::Integer(x)) => Field::Integer(x.into()),
            Some(Value::Boolean(x)) => Field::Boolean(x),
            None => Field::Null,
        }
    }

    /// The CSV cell: every digit of a number, empty for none.
    pub fn cell(&self) -> String {
        match self {
            Field::Number(x) if x.is_finite() => x.to_string(),
            Field::Number(_) | Field::Null => String::new(),
            Field::Integer(x) => x.to_string(),
            Field::Boolean(x) => x.to_string(),
            Field::Text(t) => t.clone(),
        }
    }
}

impl Serialize for Field {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Field::Number(x) if x.is_finite() => s.serialize_f64(*x),
            Field::Number(_) | Field::Null => s.serialize_none(),
            Field::Integer(x) => s.serialize_i64(*x),
            Field::Boolean(x) => s.serialize_bool(*x),
            Field::Text(t) => s.serialize_str(t),
        }
    }
}

/// One key of the JSON object; `csv`: also a column of map.csv (the texts and the constant
/// null are not).
pub struct Entry {
    pub key: String,
    pub value: Field,
    pub csv: bool,
}

/// A value derived from the one given (rev/min from rad/s, bar from Pa) as given: rounded to
/// 12 significant digits, so that `--speed 1000` reports 1000 and not 999.9999999999999.
fn as_given(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

fn micromotion_name(on: bool) -> &'static str {
    if on {
        "converged"
    } else {
        "fixed_centres"
    }
}

/// What the summary takes besides the outputs: the operating point, the settings and the
/// run's own facts.
pub(super) struct RunFacts {
    p_inlet: f64,
    p_outlet: f64,
    omega: f64,
    /// Fluid temperature [K].
    temperature: f64,
    rtol: f64,
    /// Centres placed by the micromotion loop (false: fixed at the bore centres).
    micromotion: bool,
    bearing_error: Option<String>,
    converged: bool,
    wall: f64,
}

impl PointReport {
    /// The summary of a model run to its periodic steady state (`simulate`, `map`): its
    /// outputs read from the model as the FMU reads them (`variables::pump_outputs`).
    pub(super) fn from_model(
        model: &PumpModel,
        parameters: &ModelParameters,
        inputs: Inputs,
        micromotion: Option<MicromotionReport>,
        steady: SteadyState,
        wall: f64,
    ) -> Result<Self, String> {
        let rev: RevolutionStats = model
            .last_revolution()
            .cloned()
            .ok_or("no revolution was completed")?;
        let outputs = OutputValues::of_model(&PumpView {
            model,
            statistics_base: SolverStatistics::default(),
            micromotion,
        });
        Ok(Self::from_outputs(
            &outputs,
            RunFacts {
                p_inlet: inputs.p_inlet,
                p_outlet: inputs.p_outlet,
                omega: inputs.omega,
                temperature: model.temperature(),
                rtol: parameters.rtol,
                micromotion: parameters.micromotion == MicromotionMode::Converged,
                bearing_error: rev.loads.bearing_error.clone(),
                converged: steady.converged,
                wall,
            },
        ))
    }

    /// The summary of a co-simulation run of the FMU, from its outputs at the end (read
    /// through FMI by [`gearpump::fmu::run_fmu`]). The run is called converged when the
    /// means of its last two revolutions differ by less than `steady_tolerance`.
    pub fn from_fmu(run: &RunSummary, steady_tolerance: f64, wall: f64) -> Result<Self, String> {
        let e = &run.end;
        let o = &e.outputs;
        if o.get(REVOLUTIONS) < 1 {
            return Err(
                "the FMU completed no revolution: run it longer (--duration-s) for the per-revolution summary"
                    .into(),
            );
        }
        let converged = match run.revolution_means.as_slice() {
            [.., a, b] => ((b - a) / b).abs() < steady_tolerance,
            _ => false,
        };
        let bearing_error = (0..2).find(|&g| !o.get(BEARING_CARRIED[g])).map(|g| {
            format!(
                "journal bearings of gear {}: no film carries the mean load of {:.1} N per bearing (eccentricity ratio beyond 0.995)",
                ["G", "N"][g],
                o.get(BEARING_LOAD[g])
            )
        });
        Ok(Self::from_outputs(
            o,
            RunFacts {
                p_inlet: e.p_inlet,
                p_outlet: e.p_outlet,
                omega: e.omega,
                temperature: e.temperature,
                rtol: e.rtol,
                micromotion: e.micromotion,
                bearing_error,
                converged,
                wall,
            },
        ))
    }

    /// The one body of both summaries: the reported outputs of the catalogue and the run's
    /// facts.
    fn from_outputs(o: &OutputValues, run: RunFacts) -> Self {
        let rpm = as_given(REV_PER_MIN.from_si(run.omega));
        let conditions = ReportConditions {
            // Delivering: pumping against the pressure difference and delivering more than
            // the leakage; otherwise the efficiencies are no figures of a pump.
            pumping: run.p_outlet > run.p_inlet && o.get(ETA_V) > 0.0,
            micromotion: run.micromotion,
        };
        let count = |name: OutputName<i32>| o.get(name).max(0) as f64;
        let (revs, steps) = (count(REVOLUTIONS), count(SOLVER_STEPS));
        PointReport {
            speed_rpm: rpm,
            temperature_c: run.temperature - gearpump::model::ZERO_CELSIUS,
            p_in_bar: as_given(BAR.from_si(run.p_inlet)),
            p_out_bar: as_given(BAR.from_si(run.p_outlet)),
            outputs: reported(o, conditions),
            theoretical_flow_l_min: o.get(DISPLACEMENT) * rpm * 1e3,
            steps_per_revolution: steps / revs,
            rhs_per_step: count(SOLVER_RHS) / steps.max(1.0),
            micromotion: micromotion_name(run.micromotion),
            bearing_error: run.bearing_error,
            converged: run.converged,
            wall_time_s: run.wall,
            rtol: run.rtol,
        }
    }

    /// The reported value of an output of the catalogue, in its reported unit (`None`: not
    /// a figure of the pump at this point).
    pub fn value<T>(&self, output: OutputName<T>) -> Option<Value> {
        self.outputs
            .iter()
            .find(|r| r.name == output.name)
            .unwrap_or_else(|| panic!("`{}` is not a reported output", output.name))
            .value
    }

    /// The reported value of a Real output.
    pub fn real(&self, output: OutputName<f64>) -> Option<f64> {
        match self.value(output) {
            Some(Value::Real(x)) => Some(x),
            _ => None,
        }
    }

    /// The keys of the JSON object in order, with their values: the operating point, the
    /// theoretical flow, the reported outputs of the catalogue, then the run's own.
    pub fn entries(&self) -> Vec<Entry> {
        let entry = |key: &str, value, csv| Entry {
            key: key.to_string(),
            value,
            csv,
        };
        let mut v = vec![
            entry("speed_rpm", Field::Number(self.speed_rpm), true),
            entry("temperature_c", Field::Number(self.temperature_c), true),
            entry("p_in_bar", Field::Number(self.p_in_bar), true),
            entry("p_out_bar", Field::Number(self.p_out_bar), true),
            entry(
                "theoretical_flow_l_min",
                Field::Number(self.theoretical_flow_l_min),
                true,
            ),
        ];
        v.extend(self.outputs.iter().map(|r| Entry {
            key: r.report.key.clone(),
            value: Field::of(r.value),
            csv: true,
        }));
        v.extend([
            entry(
                "steps_per_revolution",
                Field::Number(self.steps_per_revolution),
                true,
            ),
            entry("rhs_per_step", Field::Number(self.rhs_per_step), true),
            entry("converged", Field::Boolean(self.converged), true),
            entry("wall_time_s", Field::Number(self.wall_time_s), true),
            entry("rtol", Field::Number(self.rtol), true),
            // M_churn of Eq. 12: not modelled, always null (see `torque_terms_neglected`).
            entry("mean_churning_torque_n_m", Field::Null, false),
            entry("micromotion", Field::Text(self.micromotion.into()), false),
            entry(
                "bearing_error",
                self.bearing_error.clone().map_or(Field::Null, Field::Text),
                false,
            ),
            entry(
                "torque_terms_neglected",
                Field::Text(TORQUE_TERMS_NEGLECTED.into()),
                false,
            ),
        ]);
        v
    }
}

impl Serialize for PointReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let entries = self.entries();
        let mut map = s.serialize_map(Some(entries.len()))?;
        for e in &entries {
            map.serialize_entry(&e.key, &e.value)?;
        }
        map.end()
    }
}
