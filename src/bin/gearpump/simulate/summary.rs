//! The human summary of an operating point, printed by `simulate` and `fmu --run`.

use super::{PointReport, LOW_SPEED_RPM, LOW_SPEED_RTOL};

pub fn print_human(r: &PointReport) {
    println!(
        "operating point: {:.0} rev/min, inlet {:.2} bar, outlet {:.1} bar (absolute), fluid at {:.1} deg C",
        r.speed_rpm, r.p_in_bar, r.p_out_bar, r.temperature_c
    );
    if r.p_out_bar <= r.p_in_bar {
        println!(
            "  warning: the inlet pressure is not below the outlet pressure: the pressure \
             difference drives the gears, the machine is not pumping and its efficiencies \
             do not apply"
        );
    }
    println!(
        "  displacement (chambers)    {:10.4} cm3/rev  (the reference of eta_v; dual-flank contact)",
        r.displacement_cm3
    );
    println!(
        "  displacement (nominal)     {:10.4} cm3/rev  (single-flank formula: the volume between \
         the driving contacts only)",
        r.displacement_nominal_cm3
    );
    println!(
        "  mean delivery flow         {:10.4} L/min",
        r.mean_delivery_flow_l_min
    );
    println!(
        "  theoretical flow (D n)     {:10.4} L/min",
        r.theoretical_flow_l_min
    );
    match r.volumetric_efficiency {
        Some(eta) => println!("  volumetric efficiency      {eta:10.5}"),
        None => println!(
            "  volumetric efficiency      none: not delivering (p_out <= p_in, or the leakage exceeds the displacement)"
        ),
    }
    println!(
        "  flow non-uniformity        {:10.5}  ((max-min)/mean, last revolution)",
        r.flow_nonuniformity
    );
    println!(
        "  chamber pressure max/min   {:10.2} / {:.3} bar",
        r.max_chamber_pressure_bar, r.min_chamber_pressure_bar
    );
    println!(
        "  released gas               {:10.5}  (largest volume fraction of a chamber, for {:.2} deg of shaft angle)",
        r.max_released_gas_fraction, r.released_gas_span_deg
    );
    println!(
        "  mean shaft torque          {:10.3} N m  (Eq. 12-13)",
        r.mean_torque_n_m
    );
    let share = |t: f64| 100.0 * t / r.mean_torque_n_m;
    for (what, t) in [
        ("pressure          ", r.mean_pressure_torque_n_m),
        ("gap friction      ", r.mean_friction_torque_n_m),
        ("bearing friction  ", r.mean_bearing_friction_torque_n_m),
        ("teeth friction    ", r.mean_mesh_friction_torque_n_m),
    ] {
        println!("    {what}       {t:10.3} N m  ({:.2} %)", share(t));
    }
    println!("    (gap friction: tip, side and radial gaps, Eq. 29-41; bearing friction: four");
    println!("    journal bearings, Reynolds film; teeth friction: Benedict-Kelley EHL contact)");
    println!("    neglected: {}", r.torque_terms_neglected);
    match (r.hydromechanical_efficiency, r.total_efficiency) {
        (Some(hm), Some(total)) => {
            println!("  efficiency hydromech./total {hm:9.4} / {total:.4}")
        }
        _ => println!(
            "  efficiency                 none: not delivering (p_out <= p_in: driven by the pressure difference; or the leakage exceeds the displacement)"
        ),
    }
    println!(
        "  mean contact force         {:10.1} N  (along the line of action, Eq. 63)",
        r.mean_contact_force_n
    );
    for (name, load, angle, e, h, axial, offset) in [
        (
            "G",
            r.drive_bearing_load_n,
            r.drive_bearing_load_angle_deg,
            r.drive_eccentricity_ratio,
            r.drive_min_film_thickness_um,
            r.drive_axial_force_n,
            r.drive_centre_offset_um,
        ),
        (
            "N",
            r.driven_bearing_load_n,
            r.driven_bearing_load_angle_deg,
            r.driven_eccentricity_ratio,
            r.driven_min_film_thickness_um,
            r.driven_axial_force_n,
            r.driven_centre_offset_um,
        ),
    ] {
        let film = match (e, h) {
            (Some(e), Some(h)) => format!("eccentricity {e:.4}, h_min {h:.2} um"),
            _ => "no film carries this load".to_string(),
        };
        println!(
            "  gear {name}: bearing load {load:8.1} N at {angle:7.1} deg (each of 2), {film}, \
             axial {axial:.1} N, centre ({:.2}, {:.2}) um",
            offset[0], offset[1]
        );
    }
    println!(
        "  gear centres               {}",
        match r.micromotion_converged {
            Some(converged) => format!(
                "where the bearings carry the mean loads, after {} micromotion iterations{}",
                r.micromotion_iterations,
                if converged { "" } else { " (not converged)" }
            ),
            None => "fixed at the bore centres (no --micromotion)".to_string(),
        }
    );
    if let Some(e) = &r.bearing_error {
        println!("  warning: {e}");
    }
    println!(
        "  mass balance error         {:10.2e}  (per revolution, of the throughput)",
        r.mass_balance_error
    );
    println!(
        "  revolutions {} ({}), steps {} ({:.0}/rev), RHS {} ({:.2}/step), wall {:.2} s{}",
        r.revolutions,
        if r.converged {
            "periodic steady state"
        } else {
            "not yet periodic: run longer"
        },
        r.steps,
        r.steps_per_revolution,
        r.rhs_evaluations,
        r.rhs_per_step,
        r.wall_time_s,
        if r.speed_rpm < LOW_SPEED_RPM && r.rtol <= LOW_SPEED_RTOL {
            format!(
                ", rtol {:e} (at most {LOW_SPEED_RTOL:e} below {LOW_SPEED_RPM} rev/min)",
                r.rtol
            )
        } else {
            format!(", rtol {:e}", r.rtol)
        }
    );
}
