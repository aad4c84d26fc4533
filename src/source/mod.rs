//! The pump as a fluid-borne noise source (ISO 10767-1) and the fast fidelity levels of the
//! FMU built on it.
//!
//! * [`table`]: the source table (`source.json`: per node of a speed x pressure grid the
//!   mean flows and torque, efficiencies, source flow ripple Q_s(k z n), source impedance
//!   Z_s and its fit) and its interpolation. Depends on `config` only.
//! * [`norton`]: the Norton-source evaluator of the FMU's `source` and `mean` levels (below
//!   the FMI layer, on the table alone).
//! * [`identify`]: the identification from the full model (`PumpModel`): blocked-condition
//!   records and two-phase outlet-pressure modulation.
//!
//! The documentation (what each fidelity level is for, its cost and measured error, the
//! schema) is `docs/source.md`.

pub mod harmonics;
pub mod identify;
pub mod norton;
pub mod table;

pub use identify::{identify_grid, identify_point, IdentifyError, IdentifySettings};
pub use norton::{NortonOutputs, NortonSource, NortonState, OutletStep};
pub use table::{pump_hash, SourceAt, SourceError, SourceTable};
