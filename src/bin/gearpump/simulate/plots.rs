//! `simulate --plot`: the delivery-flow ripple, the pressure of chamber G0, the torque
//! ripple and the bearing-load locus over the last revolution.

use crate::plot::{line_chart, Series};
use gearpump::config::units::{BAR, L_PER_MIN};
use gearpump::model::PumpModel;
use std::path::{Path, PathBuf};

pub(super) fn write_plots(dir: &Path, model: &PumpModel) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let tr = model.last_revolution_trace();
    let flow = dir.join("delivery_flow.png");
    line_chart(
        &flow,
        "Delivery flow over one revolution (thesis Fig. 37)",
        "shaft angle [deg]",
        "delivery flow [L/min]",
        &[Series {
            name: "outlet.Q".into(),
            points: tr
                .angle
                .iter()
                .zip(&tr.delivery_flow)
                .map(|(a, q)| (a.to_degrees(), L_PER_MIN.from_si(*q)))
                .collect(),
        }],
    )?;
    let pressure = dir.join("chamber_pressure.png");
    line_chart(
        &pressure,
        "Pressure of chamber G0 (tooth space 0 of the driving gear G) against shaft angle (thesis Fig. 40)",
        "shaft angle [deg]",
        "pressure [bar]",
        &[
            Series {
                name: "G0: tooth space 0 of the driving gear G".into(),
                points: tr
                    .angle
                    .iter()
                    .zip(&tr.chamber_pressure)
                    .map(|(a, p)| (a.to_degrees(), BAR.from_si(*p)))
                    .collect(),
            },
            // The angles at which G0 holds released gas (below the gas saturation pressure).
            Series {
                name: match model.last_revolution() {
                    Some(r) => format!(
                        "G0 with released gas (largest fraction of any chamber {:.4}, over {:.2} deg)",
                        r.max_released_gas_fraction,
                        r.released_gas_span.to_degrees()
                    ),
                    None => "G0 with released gas".into(),
                },
                points: tr
                    .angle
                    .iter()
                    .zip(&tr.chamber_pressure)
                    .filter(|(_, &p)| model.network().fluid.released_gas_fraction(p) > 0.0)
                    .map(|(a, p)| (a.to_degrees(), BAR.from_si(*p)))
                    .collect(),
            },
        ],
    )?;
    let torque = dir.join("torque.png");
    let along = |v: &[f64]| -> Vec<(f64, f64)> {
        tr.angle
            .iter()
            .zip(v)
            .map(|(a, t)| (a.to_degrees(), *t))
            .collect()
    };
    line_chart(
        &torque,
        "Shaft torque ripple over one revolution (Eq. 12-13)",
        "shaft angle [deg]",
        "torque [N m]",
        &[
            Series {
                name: "total (pressure + friction)".into(),
                points: along(&tr.torque),
            },
            Series {
                name: "pressure part".into(),
                points: along(&tr.pressure_torque),
            },
        ],
    )?;
    // The load each of a gear's two bearings carries, as a locus in the fixed frame (the
    // polar diagram of the bearing load over one revolution), with the mean load vector.
    let bearing = dir.join("bearing_load.png");
    let half = gearpump::mechanics::micromotion::BEARINGS_PER_GEAR;
    let mut series = Vec::new();
    for (name, forces) in [("G", &tr.drive_force), ("N", &tr.driven_force)] {
        let points: Vec<(f64, f64)> = forces.iter().map(|f| (f[0] / half, f[1] / half)).collect();
        let n = points.len().max(1) as f64;
        let mean = points
            .iter()
            .fold((0.0, 0.0), |m, p| (m.0 + p.0 / n, m.1 + p.1 / n));
        series.push(Series {
            name: format!("bearing load of {name} over the revolution"),
            points,
        });
        series.push(Series {
            name: format!("mean load of {name}"),
            points: vec![(0.0, 0.0), mean],
        });
    }
    line_chart(
        &bearing,
        "Load on each journal bearing over one revolution (fixed frame)",
        "F_x [N]",
        "F_y [N]",
        &series,
    )?;
    Ok(vec![flow, pressure, torque, bearing])
}
