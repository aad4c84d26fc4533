//! The units of the variable tables, with their display units.
#![forbid(unsafe_code)]

use crate::config::units::{BAR, CM3, DEG, L_PER_MIN, PER_BAR, REV_PER_MIN, UM};

/// A unit definition: the SI base-unit exponents and its display units.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [(&'static str, i32); 8],
    /// (name, factor, offset): display = factor * value + offset (FMI 2.0 2.2.2).
    pub display: &'static [(&'static str, f64, f64)],
}

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    rad: i32,
    display: &'static [(&'static str, f64, f64)],
) -> UnitDefinition {
    UnitDefinition {
        name,
        base: [
            ("kg", kg),
            ("m", m),
            ("s", s),
            ("A", 0),
            ("K", 0),
            ("mol", 0),
            ("cd", 0),
            ("rad", rad),
        ],
        display,
    }
}

/// Every unit the tables use. The display units and their factors are those of
/// [`crate::config::units`] (the same definitions convert the parameters below and the
/// CLI's figures).
pub const UNITS: &[UnitDefinition] = &[
    unit("Pa", 1, -1, -2, 0, &[(BAR.name, BAR.factor, 0.0)]),
    unit(
        "m3/s",
        0,
        3,
        -1,
        0,
        &[(L_PER_MIN.name, L_PER_MIN.factor, 0.0)],
    ),
    unit("m3", 0, 3, 0, 0, &[(CM3.name, CM3.factor, 0.0)]),
    unit(
        "rad/s",
        0,
        0,
        -1,
        1,
        &[(REV_PER_MIN.name, REV_PER_MIN.factor, 0.0)],
    ),
    unit("rad", 0, 0, 0, 1, &[(DEG.name, DEG.factor, 0.0)]),
    unit("N.m", 1, 2, -2, 0, &[]),
    unit("kg/m3", 1, -3, 0, 0, &[]),
    unit("Pa.s", 1, -1, -1, 0, &[]),
    unit("m", 0, 1, 0, 0, &[(UM.name, UM.factor, 0.0)]),
    unit("1/Pa", -1, 1, 2, 0, &[(PER_BAR.name, PER_BAR.factor, 0.0)]),
    unit("1", 0, 0, 0, 0, &[]),
    unit("N", 1, 1, -2, 0, &[]),
    unit("Pa.s/m3", 1, -4, -1, 0, &[]),
    unit("m/s", 0, 1, -1, 0, &[]),
    unit("s", 0, 0, 1, 0, &[]),
    UnitDefinition {
        name: "K",
        base: [
            ("kg", 0),
            ("m", 0),
            ("s", 0),
            ("A", 0),
            ("K", 1),
            ("mol", 0),
            ("cd", 0),
            ("rad", 0),
        ],
        display: &[],
    },
];
