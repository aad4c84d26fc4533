//! The stiff integrator: diffsol's variable-order BDF (nalgebra, dense LU) wrapped for a
//! model that is stepped between communication points and whose state must be saved and
//! restored exactly.
//!
//! Why BDF: the chambers' pressure time constants reach microseconds while a revolution lasts
//! tens of milliseconds. Measured before the project started on a stand-in of this network
//! (24 chambers, 1500 rev/min, 200 bar, rtol 1e-6, two cores): diffsol's BDF with an analytic
//! Jacobian took 37 ms per revolution (5766 steps, 3.2 RHS per step), against 71 / 89 ms for
//! TR-BDF2 / ESDIRK34, 113 ms for Radau5 (russell) and over 2 s for SciPy's BDF and LSODA:
//! the fewest RHS calls per step of the maintained implicit solvers.
//!
//! The model supplies the right-hand side and a Jacobian-vector product; diffsol assembles
//! the dense Jacobian from those products. The solver borrows its problem for its whole
//! life, so the two are kept together in a self-referential cell (`self_cell`, no unsafe code
//! here).
//!
//! Exact save and restore without side effects (the guarantees are listed in
//! `docs/fmu-states.md`): the solver's state that determines its continuation is split in
//! two. The BDF state (order, step size, the Nordsieck-type history `diff`, the last step's
//! record) is copied whole by [`StiffIntegrator::checkpoint`] (in memory) and
//! [`StiffIntegrator::portable`] (plain values, through the patched diffsol's
//! `BdfState::to_parts`); taking either changes nothing in the live solver. The rest - the
//! Newton matrix and its LU factors, the Jacobian's age, the Newton convergence rate, the
//! count of equal steps - is not copied but re-derived: [`StiffIntegrator::begin_interval`],
//! called at every communication point, rebuilds the live solver from its own BDF state,
//! exactly as a restore does. So the run that took no state, the one that took states and
//! the ones restored from them (in memory or from bytes, in this or a fresh integrator)
//! run from identical solvers after every communication point and agree bit for bit. The
//! price is one Jacobian evaluation per communication interval.

use diffsol::{
    Bdf, BdfState, BdfStateParts, BdfStepParts, Closure, ConstantClosure, NalgebraLU, NalgebraMat,
    OdeBuilder, OdeSolverEquations, OdeSolverMethod, OdeSolverProblem, OdeSolverState,
    OdeSolverStopReason, UnitCallable, Vector,
};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use thiserror::Error;

type M = NalgebraMat<f64>;
type V = diffsol::NalgebraVec<f64>;

/// Accepted steps after which diffsol re-evaluates the Jacobian of the right-hand side
/// (its default: 50). The pump's Jacobian changes with the shaft angle, not only with the
/// state: the conductance of an orifice that is opening grows with its area squared, so
/// within a few steps the modified Newton iteration runs on a stale matrix and fails, at
/// the chambers' delivery opening, the trapped-volume peak and its release. On the
/// reference pump at the default settings, 3 revolutions take 1425 Newton failures with the
/// default age and 737 with 5, for 23 % fewer right-hand sides and the same steps (7 %
/// fewer instructions per revolution; docs on performance).
const JACOBIAN_MAX_AGE_STEPS: usize = 5;

/// Right-hand side f(y, t) -> dy/dt.
pub type RhsFn = Box<dyn Fn(&[f64], f64, &mut [f64]) + Send>;
/// Jacobian-vector product (y, t, v) -> J(y, t) v.
pub type JvpFn = Box<dyn Fn(&[f64], f64, &[f64], &mut [f64]) + Send>;

type BuilderRhs = Box<dyn Fn(&[f64], &[f64], f64, &mut [f64]) + Send>;
type BuilderJvp = Box<dyn Fn(&[f64], &[f64], f64, &[f64], &mut [f64]) + Send>;
type BuilderInit = Box<dyn Fn(&[f64], f64, &mut [f64]) + Send>;
type Equations = OdeSolverEquations<
    M,
    Closure<M, BuilderRhs, BuilderJvp>,
    ConstantClosure<M, BuilderInit>,
    UnitCallable<M>,
    UnitCallable<M>,
    UnitCallable<M>,
    UnitCallable<M>,
>;
type Problem = OdeSolverProblem<Equations>;
type Solver<'a> = Bdf<'a, Equations, NalgebraLU<f64>>;

self_cell::self_cell!(
    struct ProblemAndSolver {
        owner: Problem,
        #[not_covariant]
        dependent: Solver,
    }
);

/// Errors of the integrator, with the time at which they happened.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolverError {
    #[error("solver set-up failed: {reason}")]
    Setup { reason: String },
    #[error("integration failed at t = {time:.9e} s: {reason}")]
    StepFailed { time: f64, reason: String },
    #[error("the solution became non-finite at t = {time:.9e} s")]
    NonFinite { time: f64 },
    #[error("cannot step to t = {target:.9e} s: the integrator is at t = {time:.9e} s")]
    BackwardStep { time: f64, target: f64 },
    #[error("a state of {found} values does not fit a system of {expected} states")]
    StateSize { expected: usize, found: usize },
}

/// Tolerances and limits.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverSettings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance of each state, in that state's unit.
    pub atol: Vec<f64>,
    /// First step size \[s\].
    pub initial_step: f64,
}

/// Counters of the work done, accumulated over the integrator's life (and across restores).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SolverStatistics {
    /// Accepted steps.
    pub steps: u64,
    /// Right-hand-side evaluations (including those for the Jacobian, if by differences).
    pub rhs_evaluations: u64,
    /// Jacobian-vector products (the dense Jacobian is assembled from n of them).
    pub jacobian_vector_products: u64,
    /// Jacobian (re-)evaluations by the solver.
    pub jacobian_evaluations: u64,
    /// Steps rejected by the error test.
    pub error_test_failures: u64,
    /// Newton convergence failures.
    pub nonlinear_failures: u64,
}

/// Counters shared with the closures.
#[derive(Debug, Default)]
pub struct CallCounters {
    pub rhs: AtomicU64,
    pub jvp: AtomicU64,
}

/// The record of the last BDF step of a [`PortableState`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    pub h_ref: f64,
    pub h: f64,
    pub order: usize,
    pub h_end: f64,
    pub from_init: bool,
}

/// A solver state that can be written to bytes and restored in another process: the whole
/// BDF state, so that the restored solver continues as the original does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PortableState {
    pub t: f64,
    pub h: f64,
    pub y: Vec<f64>,
    pub dy: Vec<f64>,
    /// BDF order in use (1..=5).
    pub order: usize,
    /// The history, one column per entry (8 columns of `y.len()` values).
    pub diff: Vec<Vec<f64>>,
    pub diff_initialised: bool,
    pub last_step: Option<StepRecord>,
    pub h_init: Option<f64>,
    /// A restart (new inputs) is pending: the next interval starts BDF at order one.
    pub restart_pending: bool,
}

impl PortableState {
    fn of(parts: BdfStateParts<f64>, restart_pending: bool) -> Self {
        Self {
            t: parts.t,
            h: parts.h,
            y: parts.y,
            dy: parts.dy,
            order: parts.order,
            diff: parts.diff,
            diff_initialised: parts.diff_initialised,
            last_step: parts.last_step.map(|r| StepRecord {
                h_ref: r.h_ref,
                h: r.h,
                order: r.order,
                h_end: r.h_end,
                from_init: r.from_init,
            }),
            h_init: parts.h_init,
            restart_pending,
        }
    }

    fn parts(&self) -> BdfStateParts<f64> {
        BdfStateParts {
            order: self.order,
            diff: self.diff.clone(),
            y: self.y.clone(),
            dy: self.dy.clone(),
            t: self.t,
            h: self.h,
            diff_initialised: self.diff_initialised,
            last_step: self.last_step.map(|r| BdfStepParts {
                h_ref: r.h_ref,
                h: r.h,
                order: r.order,
                h_end: r.h_end,
                from_init: r.from_init,
            }),
            h_init: self.h_init,
        }
    }

    /// Every number of the state is finite.
    pub fn is_finite(&self) -> bool {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let record = self
            .last_step
            .is_none_or(|r| r.h_ref.is_finite() && r.h.is_finite() && r.h_end.is_finite());
        finite(&self.y)
            && finite(&self.dy)
            && self.diff.iter().all(|c| finite(c))
            && self.t.is_finite()
            && self.h.is_finite()
            && self.h_init.is_none_or(f64::is_finite)
            && record
    }
}

/// An in-memory checkpoint: the whole BDF state.
#[derive(Clone)]
pub struct Checkpoint {
    state: BdfState<V>,
    restart_pending: bool,
}

/// diffsol BDF bound to its problem.
pub struct StiffIntegrator {
    cell: ProblemAndSolver,
    counters: Arc<CallCounters>,
    /// Statistics of the solver instances replaced by [`StiffIntegrator::rebuild`].
    banked: SolverStatistics,
    nstates: usize,
    /// The solution was replaced ([`StiffIntegrator::restart`]): the next interval starts
    /// BDF at order one from it.
    restart_pending: bool,
}

impl StiffIntegrator {
    /// Build the problem and a BDF solver at (t0, y0).
    pub fn new(
        rhs: RhsFn,
        jvp: JvpFn,
        y0: Vec<f64>,
        t0: f64,
        settings: &SolverSettings,
    ) -> Result<Self, SolverError> {
        let n = y0.len();
        if settings.atol.len() != n {
            return Err(SolverError::StateSize {
                expected: n,
                found: settings.atol.len(),
            });
        }
        let counters = Arc::new(CallCounters::default());
        let (c1, c2) = (counters.clone(), counters.clone());
        let rhs_b: BuilderRhs = Box::new(move |y, _p, t, out| {
            c1.rhs.fetch_add(1, Ordering::Relaxed);
            rhs(y, t, out)
        });
        let jvp_b: BuilderJvp = Box::new(move |y, _p, t, v, out| {
            c2.jvp.fetch_add(1, Ordering::Relaxed);
            jvp(y, t, v, out)
        });
        let init: BuilderInit = Box::new(move |_p, _t, out| out.copy_from_slice(&y0));
        let mut problem = OdeBuilder::<M>::new()
            .t0(t0)
            .h0(settings.initial_step)
            .rtol(settings.rtol)
            .atol(settings.atol.clone())
            .rhs_implicit(rhs_b, jvp_b)
            .init(init, n)
            .build()
            .map_err(|e| SolverError::Setup {
                reason: e.to_string(),
            })?;
        problem.ode_options.max_number_timesteps = usize::MAX;
        problem.ode_options.update_rhs_jacobian_after_steps = JACOBIAN_MAX_AGE_STEPS;
        let state = problem
            .bdf_state::<NalgebraLU<f64>>()
            .map_err(|e| SolverError::Setup {
                reason: e.to_string(),
            })?;
        let cell = ProblemAndSolver::try_new(problem, |p| p.bdf_solver::<NalgebraLU<f64>>(state))
            .map_err(|e| SolverError::Setup {
            reason: e.to_string(),
        })?;
        Ok(Self {
            cell,
            counters,
            banked: SolverStatistics::default(),
            nstates: n,
            restart_pending: false,
        })
    }

    /// Number of states.
    pub fn nstates(&self) -> usize {
        self.nstates
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.cell.with_dependent(|_, s| s.state().t)
    }

    /// Current solution.
    pub fn solution(&self) -> Vec<f64> {
        self.cell
            .with_dependent(|_, s| s.state().y.batch_as_slice(0).to_vec())
    }

    /// Copy the current solution into `out`.
    pub fn solution_into(&self, out: &mut [f64]) {
        self.cell
            .with_dependent(|_, s| out.copy_from_slice(s.state().y.batch_as_slice(0)))
    }

    /// The solution at `t` within the last step (dense output).
    pub fn interpolate_into(&self, t: f64, out: &mut [f64]) -> Result<(), SolverError> {
        self.cell.with_dependent(|_, s| {
            let mut v = V::zeros(out.len(), Default::default());
            s.interpolate_inplace(t, &mut v)
                .map_err(|e| SolverError::StepFailed {
                    time: t,
                    reason: e.to_string(),
                })?;
            out.copy_from_slice(v.batch_as_slice(0));
            Ok(())
        })
    }

    /// Take one internal step, not going past `stop_time`. Returns the time reached and
    /// whether it is `stop_time`.
    pub fn step_towards(&mut self, stop_time: f64) -> Result<(f64, bool), SolverError> {
        self.cell.with_dependent_mut(|_, s| {
            let t = s.state().t;
            if stop_time < t {
                return Err(SolverError::BackwardStep {
                    time: t,
                    target: stop_time,
                });
            }
            // diffsol errors on a stop time that is not ahead of the current time.
            if stop_time - t <= 1e-15 * t.abs().max(1.0) {
                return Ok((t, true));
            }
            s.set_stop_time(stop_time)
                .map_err(|e| SolverError::StepFailed {
                    time: t,
                    reason: e.to_string(),
                })?;
            let reason = s.step().map_err(|e| SolverError::StepFailed {
                time: s.state().t,
                reason: e.to_string(),
            })?;
            let state = s.state();
            if !state.y.batch_as_slice(0).iter().all(|v| v.is_finite()) {
                return Err(SolverError::NonFinite { time: state.t });
            }
            Ok((state.t, matches!(reason, OdeSolverStopReason::TstopReached)))
        })
    }

    /// Replace the solution after a discontinuity of the inputs: BDF restarts at order one
    /// from `y` with the derivative `dy` evaluated with the new inputs, when the next
    /// interval begins.
    pub fn restart(&mut self, y: &[f64], dy: &[f64]) -> Result<(), SolverError> {
        if y.len() != self.nstates || dy.len() != self.nstates {
            return Err(SolverError::StateSize {
                expected: self.nstates,
                found: y.len(),
            });
        }
        self.cell.with_dependent_mut(|_, s| {
            let st = s.state_mut();
            st.y.batch_as_mut_slice(0).copy_from_slice(y);
            st.dy.batch_as_mut_slice(0).copy_from_slice(dy);
        });
        self.restart_pending = true;
        Ok(())
    }

    /// Begin a communication interval: rebuild the live solver from its own BDF state (a
    /// pending restart first re-initialises the history to order one), so that its Newton
    /// matrix, Jacobian age and convergence estimate are those any restored copy of this
    /// state gets. Call it before the first step of every interval.
    pub fn begin_interval(&mut self) -> Result<(), SolverError> {
        let mut state = self.cell.with_dependent(|_, s| s.state_clone());
        if self.restart_pending {
            state.initialise_diff_to_first_order();
            self.restart_pending = false;
        }
        self.rebuild(state)
    }

    /// Statistics accumulated over this integrator's life.
    pub fn statistics(&self) -> SolverStatistics {
        let live = self.cell.with_dependent(|_, s| {
            let st = s.get_statistics();
            SolverStatistics {
                steps: st.number_of_steps as u64,
                rhs_evaluations: 0,
                jacobian_vector_products: 0,
                jacobian_evaluations: st.number_of_linear_solver_setups as u64,
                error_test_failures: st.number_of_error_test_failures as u64,
                nonlinear_failures: st.number_of_nonlinear_solver_fails as u64,
            }
        });
        SolverStatistics {
            steps: self.banked.steps + live.steps,
            rhs_evaluations: self.counters.rhs.load(Ordering::Relaxed),
            jacobian_vector_products: self.counters.jvp.load(Ordering::Relaxed),
            jacobian_evaluations: self.banked.jacobian_evaluations + live.jacobian_evaluations,
            error_test_failures: self.banked.error_test_failures + live.error_test_failures,
            nonlinear_failures: self.banked.nonlinear_failures + live.nonlinear_failures,
        }
    }

    /// Replace the solver by a fresh one (new Newton solver, Jacobian evaluated at `state`)
    /// at `state`, banking the old one's statistics. Every interval and every restore start
    /// here, so the live run and a restored one step from identical solvers.
    fn rebuild(&mut self, state: BdfState<V>) -> Result<(), SolverError> {
        self.banked = self.statistics();
        self.banked.rhs_evaluations = 0;
        self.banked.jacobian_vector_products = 0;
        let time = state.as_ref().t;
        self.cell.with_dependent_mut(|problem, solver| {
            *solver = problem.bdf_solver::<NalgebraLU<f64>>(state).map_err(|e| {
                SolverError::StepFailed {
                    time,
                    reason: e.to_string(),
                }
            })?;
            Ok(())
        })
    }

    /// An exact in-memory copy of the BDF state (the live solver is not touched).
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            state: self.cell.with_dependent(|_, s| s.state_clone()),
            restart_pending: self.restart_pending,
        }
    }

    /// Restore a checkpoint taken from this integrator (or one with the same system).
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), SolverError> {
        if checkpoint.state.as_ref().y.len() != self.nstates {
            return Err(SolverError::StateSize {
                expected: self.nstates,
                found: checkpoint.state.as_ref().y.len(),
            });
        }
        self.rebuild(checkpoint.state.clone())?;
        self.restart_pending = checkpoint.restart_pending;
        Ok(())
    }

    /// The BDF state as plain values (the live solver is not touched).
    pub fn portable(&self) -> PortableState {
        let parts = self.cell.with_dependent(|_, s| {
            s.state_clone()
                .to_parts()
                .expect("the problem has no sensitivities or integrated outputs")
        });
        PortableState::of(parts, self.restart_pending)
    }

    /// Restore a portable state: the solver continues as the one it was taken from.
    pub fn restore_portable(&mut self, state: &PortableState) -> Result<(), SolverError> {
        if state.y.len() != self.nstates || state.dy.len() != self.nstates {
            return Err(SolverError::StateSize {
                expected: self.nstates,
                found: state.y.len(),
            });
        }
        let mut bdf = self.cell.with_dependent(|_, s| s.state_clone());
        bdf.set_parts(&state.parts())
            .map_err(|e| SolverError::Setup {
                reason: format!("the saved BDF state does not fit this system: {e}"),
            })?;
        self.rebuild(bdf)?;
        self.restart_pending = state.restart_pending;
        Ok(())
    }
}
