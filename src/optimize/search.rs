//! The exhaustive search of thesis V.1: every design of the 8-parameter grid, the minimum
//! of the weighted TF1 + TF2 among those without an outlet-inlet path.
//!
//! Evaluation is exact and separable: a groove's TF1 and TF2 depend on its own (W, h, d)
//! only, so each plate's delivery grooves are evaluated once per (W, h, d1) and its suction
//! grooves once per (W, h, d2), on both gears' chambers; a plate design's objective is the
//! sum of its two grooves', a full design's the sum of its two plates'.
//!
//! Constraint (no short circuit through a chamber): the chamber is one volume between the
//! plates, so for each gear's chamber every delivery groove (front and rear) must have
//! closed before any suction groove opens: max(phi_GRV delivery) <= min(phi_GRV suction)
//! plus `max_overlap`. This couples the plates, so the search walks all N_front x N_rear
//! pairs: the rear designs sorted by objective, the first feasible one is the best rear
//! for a given front design. Ties keep the first design in grid order (deterministic).

use super::objectives::{MeshWindow, ObjectiveWeights, PlateObjectives};
use super::parametrisation::{Design, ParameterSpace};
use super::OptimizeError;
use crate::config::{Plate, PortSide};
use rayon::prelude::*;

/// The outcome of [`exhaustive_search`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchResult {
    pub design: Design,
    /// Objectives of the optimum's [front, rear] plate.
    pub objectives: [PlateObjectives; 2],
    /// Its weighted dimensionless objective (sum of both plates).
    pub total: f64,
    /// Grooves evaluated (each on both gears' chambers).
    pub groove_evaluations: usize,
    /// 8-parameter designs searched, N_front x N_rear.
    pub designs: u128,
}

/// One plate's designs, flat index as [`ParameterSpace::plate_design`]: objective and, per
/// gear, the delivery closing and suction opening angles relative to phi_DC_MIN.
struct PlateTable {
    total: Vec<f64>,
    closing: Vec<[f64; 2]>,
    opening: Vec<[f64; 2]>,
}

fn plate_table(
    window: &MeshWindow,
    space: &ParameterSpace,
    plate: Plate,
    w: &ObjectiveWeights,
    progress: &(dyn Fn(usize) + Sync),
) -> PlateTable {
    let (nw, nh) = (space.width.count, space.height.count);
    let (n1, n2) = (space.delivery_distance.count, space.suction_distance.count);
    // (term, relative phi_GRV per gear) of one groove
    let groove = |port: PortSide, wi: usize, hi: usize, d: f64| {
        let rect = [space.width.value(wi), space.height.value(hi), d];
        let mut term = 0.0;
        let mut phi = [0.0; 2];
        for (g, p) in phi.iter_mut().enumerate() {
            let o = window.groove(g, plate, port, rect);
            term += w.tf1 * o.tf1 / window.angle_scale + w.tf2 * o.tf2 / o.area_scale;
            *p = o.phi_grv - window.chambers[g].phi_min;
        }
        progress(1);
        (term, phi)
    };
    let cells = |port: PortSide, range: &super::ParameterRange| -> Vec<(f64, [f64; 2])> {
        let n = range.count;
        (0..nw * nh * n)
            .into_par_iter()
            .map(|i| groove(port, i / (nh * n), (i / n) % nh, range.value(i % n)))
            .collect()
    };
    let delivery = cells(PortSide::Outlet, &space.delivery_distance);
    let suction = cells(PortSide::Inlet, &space.suction_distance);
    let n = space.plate_designs();
    let mut t = PlateTable {
        total: Vec::with_capacity(n),
        closing: Vec::with_capacity(n),
        opening: Vec::with_capacity(n),
    };
    for i in 0..n {
        let wh = i / (n1 * n2);
        let (d, s) = (
            &delivery[wh * n1 + (i / n2) % n1],
            &suction[wh * n2 + i % n2],
        );
        t.total.push(d.0 + s.0);
        t.closing.push(d.1);
        t.opening.push(s.1);
    }
    t
}

/// Groove evaluations [`exhaustive_search`] makes (for a progress bar's length).
pub fn groove_evaluations(space: &ParameterSpace) -> usize {
    let wh = space.width.count * space.height.count;
    2 * wh * (space.delivery_distance.count + space.suction_distance.count)
}

/// The minimum of the weighted TF1 + TF2 over the grid of `space` on both plates, among
/// the designs whose delivery grooves close no later than `max_overlap` \[rad\] after the
/// first suction groove opens, on each gear's chamber (0: no overlap). `progress` is called
/// with the number of grooves just evaluated.
pub fn exhaustive_search(
    window: &MeshWindow,
    space: &ParameterSpace,
    weights: &ObjectiveWeights,
    max_overlap: f64,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SearchResult, OptimizeError> {
    let front = plate_table(window, space, Plate::Front, weights, progress);
    let rear = plate_table(window, space, Plate::Rear, weights, progress);
    let n = space.plate_designs();
    let mut order: Vec<usize> = (0..n).filter(|&k| rear.total[k].is_finite()).collect();
    order.sort_by(|&a, &b| rear.total[a].total_cmp(&rear.total[b]).then(a.cmp(&b)));
    let best = (0..n)
        .into_par_iter()
        .filter(|&i| front.total[i].is_finite())
        .filter_map(|i| {
            let feasible = |k: usize| {
                (0..2).all(|g| {
                    let close = front.closing[i][g].max(rear.closing[k][g]);
                    let open = front.opening[i][g].min(rear.opening[k][g]);
                    close <= open + max_overlap
                })
            };
            order
                .iter()
                .find(|&&k| feasible(k))
                .map(|&k| (front.total[i] + rear.total[k], i, k))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
    let Some((total, i, k)) = best else {
        return Err(OptimizeError::NoDesign(format!(
            "no groove design of the grid closes every delivery groove before a suction groove \
             opens (allowed overlap {:.2} deg) within {:.2} deg of the minimum chamber volume: \
             widen the window or move the distance ranges",
            max_overlap.to_degrees(),
            (window.step * window.half_samples as f64).to_degrees()
        )));
    };
    let design = Design {
        front: space.plate_design(i),
        rear: space.plate_design(k),
    };
    Ok(SearchResult {
        objectives: [
            window.plate(Plate::Front, &design.front),
            window.plate(Plate::Rear, &design.rear),
        ],
        design,
        total,
        groove_evaluations: groove_evaluations(space),
        designs: (n as u128) * (n as u128),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::objectives::tests::sliding_square;
    use crate::optimize::{ParameterRange, PlateDesign};

    fn small_space() -> ParameterSpace {
        ParameterSpace {
            width: ParameterRange {
                min: 1.0,
                max: 3.0,
                count: 3,
            },
            height: ParameterRange {
                min: 0.5,
                max: 1.0,
                count: 3,
            },
            delivery_distance: ParameterRange {
                min: 0.0,
                max: 1.5,
                count: 4,
            },
            suction_distance: ParameterRange {
                min: 0.0,
                max: 1.5,
                count: 4,
            },
        }
    }

    #[test]
    fn the_search_finds_the_optimum_planted_in_a_small_grid() {
        // On the sliding chamber (see `sliding_square`), per groove with W = 3 the objective
        // TF1/2 + TF2/8 is 0.71875 at d = 1, h = 1 (closes exactly at phi_DC_MIN, covers
        // 0.5 and 1 of the chamber's height at the two points), 0.875 at d = 0.5, 1.125 at
        // d = 0, 1.156 at d = 1.5; a narrower or lower groove covers less. Planted optimum:
        // W = 3, h = 1, d1 = d2 = 1 on both plates, total 8 x 0.71875 (2 plates, 2 grooves,
        // 2 gears). It also closes the delivery groove (at 1 - d1 = 0) no later than the
        // suction groove opens (d2 - 1 = 0): feasible.
        let w = sliding_square();
        let space = small_space();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let r = exhaustive_search(&w, &space, &ObjectiveWeights::default(), 0.0, &|n| {
            calls.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        let planted = PlateDesign {
            width: 3.0,
            height: 1.0,
            delivery_distance: 1.0,
            suction_distance: 1.0,
        };
        assert_eq!(r.design.front, planted);
        assert_eq!(r.design.rear, planted);
        assert!((r.total - 8.0 * 0.71875).abs() < 1e-12, "{}", r.total);
        assert_eq!(r.groove_evaluations, 2 * 9 * 8);
        assert_eq!(calls.into_inner(), 2 * 9 * 8);
        assert_eq!(r.designs, 144 * 144);
    }

    #[test]
    fn the_constraint_rules_out_the_overlap_the_objective_prefers() {
        // TF2 alone prefers grooves reaching the line of centres (d = 0 covers the most);
        // then the delivery groove closes at phi = 1 and the suction one opens at -1: an
        // outlet-inlet path. Without the constraint (overlap of 3 allowed) the search takes
        // d = 0; with it, every pair must close at 1 - d1 <= open at d2 - 1, i.e.
        // d1 + d2 >= 2: the best of those for TF2 is d1 + d2 = 2 exactly.
        let w = sliding_square();
        let space = small_space();
        let tf2_only = ObjectiveWeights { tf1: 0.0, tf2: 1.0 };
        let free = exhaustive_search(&w, &space, &tf2_only, 3.0, &|_| {}).unwrap();
        assert_eq!(free.design.front.delivery_distance, 0.0);
        assert_eq!(free.design.front.suction_distance, 0.0);
        let held = exhaustive_search(&w, &space, &tf2_only, 0.0, &|_| {}).unwrap();
        for p in [held.design.front, held.design.rear] {
            assert_eq!(p.delivery_distance + p.suction_distance, 2.0, "{p:?}");
        }
        assert!(held.total > free.total);
    }
}
