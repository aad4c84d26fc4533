//! The Surface Tool (thesis III.2.2): involute gears, meshing,
//! chambers and the surface tables sampled in driving-shaft angle.
//!
//! Rotation directions: the shaft angle phi turns the driving gear G (centre at the origin)
//! clockwise and the driven gear N (centre at (a, 0)) counter-clockwise, so that the tooth
//! spaces carry the fluid round the outside of both gears from the inlet (-y) to the outlet
//! (+y). In the mesh the teeth travel from the outlet side to the inlet side; a chamber
//! shrinks while it enters the mesh from the outlet side and grows while it leaves it on the
//! inlet side. G's angle is theta_G = -phi, N's theta_N = +phi (counter-clockwise positive).
//!
//! * [`gear`]: involute profiles as polygons, centre distance, backlash, interference;
//! * [`chambers`]: the decomposition of the fluid into chambers at one shaft angle;
//! * [`build`]: the tables over a revolution, helical averaging, smooth dV/dphi;
//! * [`kinematics`]: kinematic flow and the displacement and ripple figures;
//! * [`dxf_input`], [`dxf_export`]: tooth profiles and grooves from CAD drawings (DXF), and
//!   the pump in use drawn back out;
//! * [`table_cache`]: the tables kept on disk between processes;
//! * [`table_files`]: the names of the tables' CSV files and columns.

pub mod build;
pub mod chambers;
pub mod dxf_export;
pub mod dxf_input;
pub mod gear;
pub mod kinematics;
mod pair;
pub mod poly;
pub mod table_cache;
pub mod table_files;
pub mod tables;

pub use build::{build_tables, build_tables_with, layout, sample_count, BuildOptions};
pub use gear::{GearPair, GearProfile};
pub use table_cache::surface_tables;
pub use tables::*;
