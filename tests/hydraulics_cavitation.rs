//! Gas release instead of a pressure floor (`fluid.rs`): at the reference point and at
//! 3500 rev/min with a 0.8 bar inlet the starved chambers of the mesh hold released gas,
//! their pressure is a physical one (above the vapour pressure, at no clamp or table end),
//! the reported largest gas fraction is the one of the lowest pressure, and the mass
//! balance still closes.

use gearpump::fluid::Fluid;
use gearpump::geometry::build_tables;
use gearpump::hydraulics::eos::TABLE_MIN_GAS_PRESSURE;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;

#[test]
fn starved_chambers_release_gas_and_stay_above_the_vapour_pressure() {
    let pump = PumpDefinition::reference();
    let fluid = Fluid::from_config(&pump.fluid);
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    for (rpm, p_in_bar) in [(1500.0, 1.12), (3500.0, 0.8)] {
        let inputs = Inputs {
            p_inlet: p_in_bar * 1e5,
            p_outlet: 200e5,
            omega: rpm * TAU / 60.0,
        };
        let mut m =
            PumpModel::with_tables(&pump, tables.clone(), parameters.clone(), inputs).unwrap();
        m.run_to_periodic_steady_state(8, 1e-4).unwrap();
        let rev = m.last_revolution().unwrap().clone();
        let p_min = rev.min_chamber_pressure;
        eprintln!(
            "{rpm} rev/min, inlet {p_in_bar} bar: min chamber pressure {:.4} bar, released gas \
             {:.4} over {:.2} deg, eta_v {:.6}, mass balance {:e}",
            p_min / 1e5,
            rev.max_released_gas_fraction,
            rev.released_gas_span.to_degrees(),
            rev.volumetric_efficiency,
            rev.mass_balance_error
        );
        // Physical, and at no floor: far above the vapour pressure and the table's end (and
        // the former 100 Pa clamp), below the gas saturation pressure (gas is released).
        assert!(p_min > fluid.vapour_pressure + TABLE_MIN_GAS_PRESSURE);
        assert!(p_min > 1e3, "{p_min}");
        assert!(p_min < fluid.gas_saturation_pressure, "{p_min}");
        // The largest fraction is the lowest pressure's, by Henry's law evaluated here from
        // the pump file: below p_sat the dissolved mass is f_0 p_g / p_sat, so f_0 (1 - p_g /
        // p_sat) per kg of oil is free, an ideal gas at T; beside it the liquid (beta_0 + K
        // (p - p_ref)) and the entrained air (polytropic, n = 1.4), per unit volume at p_ref.
        let f = &pump.fluid;
        let (p_ref, p_v) = (101_325.0, f.vapour_pressure_bar * 1e5);
        let p_sat = f.dissolved_gas_reference_pressure_bar * 1e5;
        let p_g = p_min - p_v;
        assert!(p_g < 0.98 * p_sat, "{p_min}: in the rounded onset");
        let (beta0, kl, a) = (
            f.bulk_modulus_bar * 1e5,
            f.bulk_modulus_pressure_coefficient,
            f.air_volume_fraction,
        );
        let liquid = (1.0 - a) * (1.0 + kl * (p_min - p_ref) / beta0).powf(-1.0 / kl);
        let air = a * ((p_ref - p_v) / p_g).powf(1.0 / 1.4);
        let m_l = f.density_kg_m3 * (1.0 - a);
        let released = m_l
            * f.dissolved_gas_mass_fraction
            * (1.0 - p_g / p_sat)
            * 287.05
            * (f.temperature_c + 273.15)
            / p_g;
        let by_hand = released / (liquid + air + released);
        eprintln!(
            "  released gas fraction at {:.4} bar: model {}, Henry's law by hand {by_hand}",
            p_min / 1e5,
            rev.max_released_gas_fraction
        );
        assert!(
            (rev.max_released_gas_fraction / by_hand - 1.0).abs() < 1e-9,
            "{} vs {by_hand}",
            rev.max_released_gas_fraction
        );
        // Released for part of a revolution only: a few tooth pitches at most.
        let span = rev.released_gas_span;
        assert!(span > 0.0 && span < 0.5 * TAU, "{span}");
        assert!(
            rev.mass_balance_error.abs() < 1e-9,
            "{:e}",
            rev.mass_balance_error
        );
    }
}
