//! The geometric stage of the groove optimisation on the reference pump (issue 11).
use gearpump::config::{Plate, PortSide};
use gearpump::geometry::chambers::groove_rectangle;
use gearpump::geometry::layout;
use gearpump::optimize::{
    exhaustive_search, Design, MeshWindow, ObjectiveWeights, ParameterSpace, WindowOptions,
};
use gearpump::PumpDefinition;

#[test]
fn reference_grooves_objectives_and_overlaps_agree_with_the_table_builder() {
    let pump = PumpDefinition::reference();
    let space = ParameterSpace::table7(0.5);
    let options = WindowOptions {
        step: 0.5f64.to_radians(),
        half_window: 14f64.to_radians(),
        ..WindowOptions::default()
    };
    let t = std::time::Instant::now();
    let w = MeshWindow::for_pump(&pump, &space, &options).unwrap();
    let setup = t.elapsed();

    // A_g from the clipped sections is the overlap the table builder computes with a
    // `geo` intersection (chambers.rs groove_overlaps; it snaps to a grid, 2e-9 relative
    // measured, hence 1e-7 m_n^2 = 1e-6 mm2), at every 4th grid angle of the front
    // plate and for each reference groove of that plate.
    let lay = layout(&pump).unwrap();
    let a = lay.pair.center_distance;
    let m = lay.pair.normal_module;
    let mut compared = 0;
    for (gi, g) in pump.grooves.iter().enumerate() {
        if g.plate != Plate::Front {
            continue;
        }
        let rect = groove_rectangle(a, m, g.rectangle_modules().unwrap(), g.port);
        for j in (0..w.chambers[0].plates[0].len()).step_by(4) {
            let phi = w.chambers[0].phi_min + (j as f64 - w.half_samples as f64) * w.step;
            let geo = lay.snapshot(phi, false).drive[0].grooves[gi][0];
            let ours = w.chambers[0].plates[0][j].overlap(rect);
            assert!(
                (ours - geo).abs() <= 1e-7 * m * m,
                "groove {gi} at {:.2} deg: clipped {ours:e} m2, geo {geo:e} m2",
                phi.to_degrees()
            );
            compared += usize::from(geo > 0.0);
        }
    }
    assert!(
        compared >= 4,
        "only {compared} angles with an overlap were compared"
    );

    // The reference design is a point of the space. Its 1.15 m_n grooves (front outlet,
    // rear inlet) were placed to close (open) where the helical chamber volume is minimum:
    // TF1 ~ 0. Its 0.6 m_n grooves (front inlet, rear outlet) open (close) where the end
    // section's own area is minimum, about Delta / 2 = 5.35 deg after (before) it: their
    // phi_GRV must be that section minimum, read from the sampled areas.
    let reference = Design::from_pump(&pump).unwrap();
    println!(
        "phi_DC_MIN: G {:.3} deg, N {:.3} deg",
        w.chambers[0].phi_min.to_degrees(),
        w.chambers[1].phi_min.to_degrees()
    );
    for (plate, d) in [
        (Plate::Front, reference.front),
        (Plate::Rear, reference.rear),
    ] {
        let o = w.plate(plate, &d);
        for gear in 0..2 {
            let chamber = &w.chambers[gear];
            let samples = &chamber.plates[plate as usize];
            let jmin = (0..samples.len())
                .min_by(|&a, &b| samples[a].area.total_cmp(&samples[b].area))
                .unwrap();
            let section_min = chamber.phi_min + (jmin as f64 - w.half_samples as f64) * w.step;
            for (port, g) in [
                (PortSide::Outlet, o.delivery[gear]),
                (PortSide::Inlet, o.suction[gear]),
            ] {
                let distance = d.rectangle(port)[2];
                println!(
                    "reference {plate:?} {port:?} groove (d = {distance} m_n), chamber {}: phi_GRV \
                     {:.3} deg, TF1 {:.3} deg, TF2 {:.3} mm2 (chamber {:.3} mm2), end-section \
                     minimum {:.2} deg",
                    ["G", "N"][gear],
                    g.phi_grv.to_degrees(),
                    g.tf1.to_degrees(),
                    g.tf2 * 1e6,
                    g.area_scale * 1e6,
                    section_min.to_degrees()
                );
                if distance == 1.15 {
                    assert!(g.tf1 < 0.5f64.to_radians(), "{plate:?} {port:?}: {g:?}");
                } else {
                    assert!(
                        (g.phi_grv - section_min).abs() < 1f64.to_radians(),
                        "{plate:?} {port:?}: {g:?}, section minimum {section_min}"
                    );
                }
            }
        }
    }

    let t = std::time::Instant::now();
    let r = exhaustive_search(&w, &space, &ObjectiveWeights::default(), 0.0, &|_| {}).unwrap();
    let search = t.elapsed();
    println!(
        "setup {:.2} s; search {} grooves, {} 8-parameter designs in {:.3} s: {:?}",
        setup.as_secs_f64(),
        r.groove_evaluations,
        r.designs,
        search.as_secs_f64(),
        r.design
    );
    let o = w
        .plate(Plate::Front, &reference.front)
        .total(&ObjectiveWeights::default(), w.angle_scale)
        + w.plate(Plate::Rear, &reference.rear)
            .total(&ObjectiveWeights::default(), w.angle_scale);
    println!("objective: reference {o:.4}, optimum {:.4}", r.total);
    // The reference is not a grid point (distances 1.15, 0.6) and is infeasible by 0.006
    // deg (front outlet closes at +0.003, rear inlet opens at -0.003): no ordering holds.
    r.design.apply(&pump).validate().unwrap();

    // The search against brute force: every pair of plate designs of the grid, each plate's
    // objectives from the window, feasible where on each gear's chamber the last delivery
    // groove closes no later than the first suction groove opens; the least total is the
    // search's.
    let weights = ObjectiveWeights::default();
    let n = space.plate_designs();
    let plate = |p: Plate| -> Vec<(f64, [f64; 2], [f64; 2])> {
        (0..n)
            .map(|i| {
                let o = w.plate(p, &space.plate_design(i));
                let at =
                    |g: &[gearpump::optimize::GrooveObjectives; 2]| [g[0].phi_grv, g[1].phi_grv];
                (
                    o.total(&weights, w.angle_scale),
                    at(&o.delivery),
                    at(&o.suction),
                )
            })
            .collect()
    };
    let (front, rear) = (plate(Plate::Front), plate(Plate::Rear));
    let mut best = (f64::INFINITY, 0, 0);
    for (i, f) in front.iter().enumerate() {
        for (k, b) in rear.iter().enumerate() {
            let feasible = (0..2).all(|g| f.1[g].max(b.1[g]) <= f.2[g].min(b.2[g]));
            if feasible && f.0 + b.0 < best.0 {
                best = (f.0 + b.0, i, k);
            }
        }
    }
    println!("brute force over {} pairs: {best:?}", n * n);
    assert!(
        (best.0 - r.total).abs() <= 1e-12 * best.0.abs(),
        "search {} against brute force {}",
        r.total,
        best.0
    );
    assert_eq!(
        (r.design.front, r.design.rear),
        (space.plate_design(best.1), space.plate_design(best.2))
    );
}
