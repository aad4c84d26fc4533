//! The control-volume network (thesis III.1): one volume per tooth
//! space of each gear, the port boundaries, and the orifice and leakage connections.

pub mod eos;
mod eos_cache;
pub mod eos_thermal;
pub mod leakage;
pub mod network;
pub mod orifice;
pub mod outlet_tlm;
pub mod release;

pub use eos_cache::release_shared_tables;
pub use network::*;
