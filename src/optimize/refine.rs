//! The simulation stage: argmin's particle swarm over the 8 groove parameters, each
//! evaluation a [`Evaluator::evaluate`] (tables built, constraints checked, `PumpModel` run
//! to periodic steady state at every operating point).
//!
//! Why a particle swarm and not Nelder-Mead: the objective is a simulated figure with
//! plateaus and jumps (a groove edge crossing a table sample changes the trapped volume's
//! history discretely), and the best designs lie on the constraint's edge (a groove that
//! closes just before the other opens): a simplex collapses on such an edge and stalls,
//! while the swarm keeps sampling both sides. And the swarm evaluates a whole population per
//! iteration, which argmin's `rayon` feature spreads over the cores (`bulk_cost`), where
//! Nelder-Mead evaluates one point after the other. Its random draws come from a generator
//! seeded by `seed`, so the same seed gives the same design (the evaluations themselves
//! are deterministic and independent of the thread that runs them).
//!
//! Constraints by penalty, without simulation: a design beyond the plate or with a short
//! circuit longer than allowed costs [`PENALTY`] x (1 + its violation), above any
//! simulated design (those score about the sum of the weights), and grows with the
//! violation so that the swarm is pulled back towards admissible designs.
//!
//! Start: the swarm's first particle is the geometric optimum (moved to the constraint's
//! edge when it has a short circuit, see `admissible_start`), the second the pump's own
//! grooves (so the result is never worse than either on the objective), the others drawn
//! uniformly, alternately in a box of +-25 % of each range about the geometric optimum and
//! in the whole box (on the backlash pump no design near the geometric optimum is
//! admissible: the swarm must also look far from it). Parameters are
//! rounded to 0.001 m_n before evaluation (a machinable figure in the pump file).

use super::parametrisation::{Design, ParameterSpace, PlateDesign};
use super::simulation::{Evaluator, Outcome, PointMetrics};
use super::OptimizeError;
use argmin::core::{CostFunction, Executor, PopulationState};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::sync::Mutex;

/// Cost of an inadmissible design, times (1 + violation).
pub const PENALTY: f64 = 1e3;

/// Swarm settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwarmSettings {
    /// Evaluations in all (the swarm's size times the iterations plus one).
    pub budget: usize,
    pub particles: usize,
    pub seed: u64,
}

/// One evaluation's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    pub design: Design,
    pub cost: f64,
    pub outcome: Outcome,
}

/// The result of [`refine`].
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    pub best: Evaluated,
    /// Evaluations made, those simulated, those rejected by a constraint.
    pub evaluations: usize,
    pub simulated: usize,
    pub rejected: usize,
    pub failed: usize,
}

fn to_vec(d: &Design) -> Vec<f64> {
    [d.front, d.rear]
        .iter()
        .flat_map(|p| [p.width, p.height, p.delivery_distance, p.suction_distance])
        .collect()
}

fn round(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

fn from_vec(x: &[f64]) -> Design {
    let plate = |o: usize| PlateDesign {
        width: round(x[o]),
        height: round(x[o + 1]),
        delivery_distance: round(x[o + 2]),
        suction_distance: round(x[o + 3]),
    };
    Design {
        front: plate(0),
        rear: plate(4),
    }
}

/// The argmin problem: the cost of a parameter vector, with a log and a progress hook.
struct Problem<'a> {
    evaluator: &'a Evaluator,
    reference: &'a [PointMetrics],
    log: Mutex<Vec<Evaluated>>,
    progress: &'a (dyn Fn(usize, f64) + Sync),
}

impl Problem<'_> {
    fn judge(&self, design: Design) -> Evaluated {
        let outcome = self.evaluator.evaluate(&design);
        let cost = match &outcome {
            Outcome::OutsidePlate(v) => PENALTY * (1.0 + v),
            // violation in degrees of shaft angle beyond the allowed overlap
            Outcome::ShortCircuit(sc) => {
                let over = (sc.longest - self.evaluator.settings.max_overlap).max(0.0);
                PENALTY * (1.0 + over.to_degrees())
            }
            Outcome::Failed(_) => 10.0 * PENALTY,
            Outcome::Simulated { points, .. } => self.evaluator.objective(points, self.reference),
        };
        let e = Evaluated {
            design,
            cost,
            outcome,
        };
        let mut log = self.log.lock().unwrap_or_else(|p| p.into_inner());
        log.push(e.clone());
        let best = log.iter().map(|e| e.cost).fold(f64::INFINITY, f64::min);
        (self.progress)(log.len(), best);
        e
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.judge(from_vec(x)).cost)
    }
}

/// `start`, or when it opens a short circuit the design on the line from it to the same
/// grooves at the lowest height pulled as far from the line of centres as range and plate
/// allow that is the
/// nearest to it without one (bisection, 6 steps; tables only, nothing simulated). If even
/// the far end has a path, `start` itself.
fn admissible_start(evaluator: &Evaluator, space: &ParameterSpace, start: &Design) -> Design {
    if evaluator.admissible(start) {
        return *start;
    }
    let room = evaluator.limits.cusp_height / evaluator.limits.module;
    let far = |p: &PlateDesign| {
        let height = space.height.min.min(p.height);
        let reach = |d: f64, range: &super::ParameterRange| range.max.min(room - height).max(d);
        PlateDesign {
            height,
            delivery_distance: reach(p.delivery_distance, &space.delivery_distance),
            suction_distance: reach(p.suction_distance, &space.suction_distance),
            ..*p
        }
    };
    let end = Design {
        front: far(&start.front),
        rear: far(&start.rear),
    };
    let (a, b) = (to_vec(start), to_vec(&end));
    let at = |t: f64| {
        from_vec(
            &a.iter()
                .zip(&b)
                .map(|(x, y)| x + t * (y - x))
                .collect::<Vec<_>>(),
        )
    };
    if !evaluator.admissible(&at(1.0)) {
        return *start;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..6 {
        let mid = 0.5 * (lo + hi);
        if evaluator.admissible(&at(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    at(hi)
}

/// Refine from `start` (the geometric optimum) and `reference` (the pump's grooves) over
/// the box of `space` with the particle swarm. `reference_points` are the reference
/// design's simulated figures (the objective's scales). `progress(evaluations, best cost)`
/// is called after every evaluation.
pub fn refine(
    evaluator: &Evaluator,
    space: &ParameterSpace,
    start: &Design,
    reference: &Design,
    reference_points: &[PointMetrics],
    swarm: &SwarmSettings,
    progress: &(dyn Fn(usize, f64) + Sync),
) -> Result<Refinement, OptimizeError> {
    let particles = swarm.particles.max(2);
    if swarm.budget < particles {
        return Err(OptimizeError::Option {
            field: "budget (--budget)".into(),
            value: swarm.budget.to_string(),
            allowed: format!("at least the swarm's size, {particles} evaluations"),
        });
    }
    let iterations = (swarm.budget / particles - 1) as u64;
    let ranges = [
        space.width,
        space.height,
        space.delivery_distance,
        space.suction_distance,
    ];
    let lower: Vec<f64> = (0..8).map(|i| ranges[i % 4].min).collect();
    let upper: Vec<f64> = (0..8).map(|i| ranges[i % 4].max).collect();
    let problem = Problem {
        evaluator,
        reference: reference_points,
        log: Mutex::new(Vec::new()),
        progress,
    };
    // Initial swarm (module docs), its costs evaluated in parallel like the swarm's own.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(swarm.seed);
    // uniform in [-h, h)
    let mut draw = |h: f64| h * (2.0 * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 1.0);
    let clamp = |x: Vec<f64>| -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, v)| v.clamp(lower[i], upper[i]))
            .collect()
    };
    let start = &admissible_start(evaluator, space, &from_vec(&clamp(to_vec(start))));
    let mut positions = vec![clamp(to_vec(start)), clamp(to_vec(reference))];
    let s = to_vec(start);
    while positions.len() < particles {
        // alternately about the start and anywhere in the box
        let local = positions.len() % 2 == 0;
        let x = (0..8)
            .map(|i| {
                let width = upper[i] - lower[i];
                if local {
                    s[i] + draw(0.25 * width)
                } else {
                    0.5 * (lower[i] + upper[i]) + draw(0.5 * width)
                }
            })
            .collect();
        positions.push(clamp(x));
    }
    positions.truncate(particles);
    let velocities: Vec<Vec<f64>> = positions
        .iter()
        .map(|_| (0..8).map(|i| draw(0.1 * (upper[i] - lower[i]))).collect())
        .collect();
    use rayon::prelude::*;
    let costs: Vec<f64> = positions
        .par_iter()
        .map(|x| problem.judge(from_vec(x)).cost)
        .collect();
    let population: Vec<Particle<Vec<f64>, f64>> = positions
        .into_iter()
        .zip(velocities)
        .zip(costs)
        .map(|((x, v), c)| Particle::new(x, c, v))
        .collect();
    let solver = ParticleSwarm::new((lower.clone(), upper.clone()), particles)
        .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(swarm.seed ^ 0x9e37_79b9));
    let result = Executor::new(problem, solver)
        .configure(|state: PopulationState<Particle<Vec<f64>, f64>, f64>| {
            state.population(population).max_iters(iterations)
        })
        .run()
        .map_err(|e| OptimizeError::NoDesign(format!("the particle swarm stopped: {e}")))?;
    let problem = result
        .problem
        .problem
        .ok_or_else(|| OptimizeError::NoDesign("the swarm returned no problem".into()))?;
    let log = problem.log.into_inner().unwrap_or_else(|p| p.into_inner());
    let count = |f: fn(&Outcome) -> bool| log.iter().filter(|e| f(&e.outcome)).count();
    let simulated = count(|o| matches!(o, Outcome::Simulated { .. }));
    let failed = count(|o| matches!(o, Outcome::Failed(_)));
    // The best of every evaluation (the swarm's global best is that too); equal costs are
    // ordered by the parameters, since parallel evaluations enter the log in any order.
    let best = log
        .iter()
        .min_by(|a, b| {
            a.cost.total_cmp(&b.cost).then_with(|| {
                let (x, y) = (to_vec(&a.design), to_vec(&b.design));
                x.iter()
                    .zip(&y)
                    .map(|(p, q)| p.total_cmp(q))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
        })
        .cloned()
        .ok_or_else(|| OptimizeError::NoDesign("the swarm evaluated nothing".into()))?;
    if !matches!(best.outcome, Outcome::Simulated { .. }) {
        return Err(OptimizeError::NoDesign(format!(
            "no admissible groove design found in {} evaluations (none without a short circuit \
             inside the plate): raise --budget or --max-overlap-deg",
            log.len()
        )));
    }
    Ok(Refinement {
        best,
        evaluations: log.len(),
        simulated,
        rejected: log.len() - simulated - failed,
        failed,
    })
}
