//! Relief-groove optimisation (thesis V): the geometric stage (V.1, Table 7, Eq. 92-93) and
//! a simulation-verified refinement (beyond the thesis, which could not afford it).
//!
//! * [`parametrisation`]: the thesis's rectangular delivery and suction grooves in module
//!   units (W, h, d1, d2), on the front and the rear wear plate independently (8
//!   parameters), mapped onto the pump file's `[[grooves]]`.
//! * [`objectives`]: TF1 (Eq. 92) and TF2 (Eq. 93) of a plate design, from the chamber's
//!   end-face sections around the angle of minimum chamber volume phi_DC_MIN, decomposed
//!   once per pump; each design only clips those sections with its rectangles.
//! * [`search`]: the exhaustive search of the thesis (minimum of the weighted TF1 + TF2 over
//!   the grid), without an outlet -> groove -> chamber -> groove -> inlet path.
//!
//! * [`constraints`]: no outlet -> inlet path through chambers and backlash pockets at any
//!   table angle; grooves inside the plate and clear of the shaft bores.
//! * [`simulation`]: one design simulated (`PumpModel` to periodic steady state at each
//!   operating point) and the simulation stage's objective.
//! * [`refine`](mod@refine): the simulation stage, argmin's particle swarm from the geometric optimum.

use crate::error::GeometryError;

/// What can go wrong in the optimisation: an option out of range (named as the option,
/// not as a pump-file key), the pump's geometry, or a grid with no admissible design.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    #[error("optimisation option `{field}` = {value} is out of range: {allowed}")]
    Option {
        field: String,
        value: String,
        allowed: String,
    },
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error("{0}")]
    NoDesign(String),
}

pub mod constraints;
pub mod objectives;
pub mod parametrisation;
pub mod refine;
pub mod search;
pub mod simulation;

pub use constraints::{short_circuit, PlateLimits, ShortCircuit};
pub use objectives::{
    ChamberWindow, GrooveObjectives, MeshWindow, ObjectiveWeights, PlateObjectives, WindowOptions,
};
pub use parametrisation::{Design, ParameterRange, ParameterSpace, PlateDesign};
pub use refine::{refine, Evaluated, Refinement, SwarmSettings, PENALTY};
pub use search::{exhaustive_search, groove_evaluations, SearchResult};
pub use simulation::{
    parse_points, Evaluator, OperatingPoint, Outcome, PointMetrics, SimulationSettings,
    SimulationWeights,
};
