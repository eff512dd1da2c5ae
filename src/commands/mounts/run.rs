//! The run of `optimise mounts`: every computation, no formatting. Returns a [`MountsRun`]
//! of typed values that [`super::render`] turns into files without calling back into
//! `optimise`.

use std::collections::BTreeMap;

use crate::analysis::decoupled::{decoupled, DecoupledResult};
use crate::analysis::den_hartog::AbsorberOptimum;
use crate::optimise::derivative_free::NelderMead;
use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::kkt::{kkt, Kkt};
use crate::optimise::multistart::{best_index, latin_hypercube, multistart, MultiStart, StartKind};
use crate::optimise::problem::{
    Algorithm, Carpet, Measure, ParameterPath, Pareto, Problem, Target,
};
use crate::optimise::sensitivity::gradients;
use crate::optimise::sqp::Slp;
use crate::optimise::sweep::{self, TradeOff};
use crate::optimise::{run, Outcome, Progress};
use crate::study::Study;

use super::super::JobError;

/// One solver's run.
#[derive(Clone, Debug)]
pub struct SolverRun {
    /// Which solver.
    pub algorithm: Algorithm,
    /// What it found and why it stopped.
    pub outcome: Outcome,
}

/// The carpet over two variables, the others at the optimum.
#[derive(Clone, Debug)]
pub struct CarpetRun {
    /// Which variables and how fine.
    pub spec: Carpet,
    /// Every design of the carpet, row-major (x fastest).
    pub evaluations: Vec<Evaluation>,
    /// The optimum in the carpet's unit coordinates.
    pub optimum_unit: (f64, f64),
    /// The as-built design in the carpet's unit coordinates (clamped onto the carpet).
    pub as_built_unit: (f64, f64),
}

/// The best listed-value combination for one Pareto measure.
#[derive(Clone, Debug)]
pub struct GridOptima {
    /// Variables of the combination least in comfort.
    pub comfort: Vec<f64>,
    /// Variables of the combination least in safety.
    pub safety: Vec<f64>,
}

/// The comfort/safety trade-off.
#[derive(Clone, Debug)]
pub struct ParetoRun {
    /// The measures and sampling.
    pub spec: Pareto,
    /// Non-dominated feasible designs, by comfort.
    pub front: Vec<TradeOff>,
    /// Every design evaluated (the as-built and optimum designs last).
    pub all: Vec<TradeOff>,
    /// The knee of the front.
    pub knee: Option<TradeOff>,
    /// The grid procedure's optima, where every variable lists values.
    pub grid: Option<GridOptima>,
}

/// Den Hartog's formulas (A.4) beside the numerical optimum.
#[derive(Clone, Debug)]
pub struct DenHartogRun {
    /// The formulas' optimum for the study's network and design case.
    pub formulas: AbsorberOptimum,
    /// The objective at the formulas' design, where the variables can express it.
    pub objective_at_formulas: Option<f64>,
    /// Absorber mass.
    pub absorber_mass: f64,
    /// The absorber spring's rate as built.
    pub built_stiffness: f64,
    /// The absorber spring's rate at the numerical optimum.
    pub optimum_stiffness: f64,
    /// The absorber damper's rate at the numerical optimum.
    pub optimum_rate: f64,
}

/// Everything `optimise mounts` computed.
#[derive(Clone, Debug)]
pub struct MountsRun<'a> {
    /// The study.
    pub study: &'a Study,
    /// Its optimisation problem.
    pub problem: &'a Problem,
    /// The as-built design.
    pub as_built: Evaluation,
    /// The main solver (its best start when multi-started).
    pub main: SolverRun,
    /// Every start of the main solver, where it was multi-started.
    pub multistart: Option<MultiStart<Evaluation>>,
    /// The cross-checks, in the study's order.
    pub checks: Vec<SolverRun>,
    /// The cross-check whose design beat the main solver's, if one did (its index in
    /// `checks`): its design is then the reported optimum.
    pub beaten_by: Option<usize>,
    /// Multipliers and KKT residual at the reported optimum (`None` when clarabel gave no
    /// solution of the multiplier LP).
    pub kkt: Option<Kkt>,
    /// ∂objective/∂x per variable at the optimum (per physical unit).
    pub objective_gradient: Vec<f64>,
    /// The decoupled estimates at the optimum.
    pub estimates: Vec<DecoupledResult>,
    /// The carpet, if asked for.
    pub carpet: Option<CarpetRun>,
    /// The Pareto front, if asked for.
    pub pareto: Option<ParetoRun>,
    /// Den Hartog's absorber, if the study names it.
    pub den_hartog: Option<DenHartogRun>,
    /// The summary's quantities (modes, decoupled estimates as built), for seeds.
    pub summary: BTreeMap<String, f64>,
    /// Each binding response limit relaxed 10 % and re-solved (studies posed against the
    /// as-built car only: [`super::relax::wanted`]).
    pub relaxed: Vec<super::relax::Relaxed>,
}

impl MountsRun<'_> {
    /// The reported optimum: the best feasible design any solver of the run found.
    pub fn best(&self) -> &Evaluation {
        &self.best_run().outcome.best
    }

    /// The solver run whose design is the reported optimum.
    pub fn best_run(&self) -> &SolverRun {
        self.beaten_by.map_or(&self.main, |i| &self.checks[i])
    }

    /// Every solver run, the main one first.
    pub fn solvers(&self) -> impl Iterator<Item = &SolverRun> {
        std::iter::once(&self.main).chain(&self.checks)
    }
}

/// What to tell the observer between the run's stages.
pub trait Stage: Progress {
    /// A stage of the run begins.
    fn stage(&mut self, what: &str);
}

/// Run the job's computations on `problem`.
pub fn run_mounts<'a>(
    study: &'a Study,
    problem: &'a Problem,
    progress: &mut dyn Stage,
) -> Result<MountsRun<'a>, JobError> {
    let ev = Evaluator::new(crate::optimise::DesignSpace::new(study.baseline(), problem));
    let as_built = ev.evaluate(&ev.space.as_built())?;
    let (main, multistart) = main_solver(&ev, progress)?;
    let mut checks = Vec::new();
    for &algorithm in &problem.method.cross_checks {
        progress.stage(&format!("cross-check: {}", algorithm.name()));
        let outcome = run(&ev, algorithm, progress)?;
        checks.push(SolverRun { algorithm, outcome });
    }
    let all: Vec<Option<&Outcome>> = std::iter::once(&main)
        .chain(&checks)
        .map(|s| Some(&s.outcome))
        .collect();
    // The main solver keeps ties: a check must be strictly better to take over.
    let beaten_by = match best_index(&ev, &all) {
        Some(i) if i > 0 => Some(i - 1),
        _ => None,
    };
    let best = &beaten_by.map_or(&main, |i| &checks[i]).outcome.best;
    let kkt = kkt(&ev, best)?;
    let relaxed = if super::relax::wanted(problem) {
        progress.stage("verdict: binding limits relaxed 10 %");
        super::relax::relaxations(&ev, best, kkt.as_ref())?
    } else {
        Vec::new()
    };
    let carpet = match &problem.carpet {
        Some(c) => {
            progress.stage("carpet");
            Some(carpet(&ev, c, best, &as_built)?)
        }
        None => None,
    };
    let pareto = match &problem.pareto {
        Some(p) => {
            progress.stage("pareto front");
            Some(pareto(&ev, p, &as_built, best)?)
        }
        None => None,
    };
    let objective_gradient = objective_gradient(&ev, best)?;
    let (net, case) = ev.space.apply(&best.x);
    let estimates = study
        .decoupled
        .iter()
        .map(|e| decoupled(&net, &case, e))
        .collect();
    let den_hartog = match &study.den_hartog {
        Some(dh) => Some(den_hartog(&ev, dh, &as_built, best)?),
        None => None,
    };
    Ok(MountsRun {
        study,
        problem,
        as_built,
        multistart,
        beaten_by,
        kkt,
        checks,
        objective_gradient,
        estimates,
        carpet,
        pareto,
        den_hartog,
        summary: super::super::quantities(study)?.values,
        relaxed,
        main,
    })
}

/// The main solver: multi-started where it is a local one (SLP, Nelder–Mead) and `starts` > 1.
fn main_solver(
    ev: &Evaluator,
    progress: &mut dyn Stage,
) -> Result<(SolverRun, Option<MultiStart<Evaluation>>), JobError> {
    let method = &ev.space.problem.method;
    let algorithm = method.algorithm;
    let local = matches!(algorithm, Algorithm::Sqp | Algorithm::NelderMead);
    if !local || method.starts <= 1 {
        let outcome = run(ev, algorithm, progress)?;
        return Ok((SolverRun { algorithm, outcome }, None));
    }
    progress.stage(&format!(
        "{} from {} starts",
        algorithm.name(),
        method.starts
    ));
    let clamp = |u: Vec<f64>| u.into_iter().map(|v| v.clamp(0.0, 1.0)).collect::<Vec<_>>();
    let mut starts = vec![(StartKind::Study, clamp(ev.space.to_unit(&ev.space.start())))];
    starts.push((
        StartKind::AsBuilt,
        clamp(ev.space.to_unit(&ev.space.as_built())),
    ));
    let filling = latin_hypercube(ev.space.dimension(), method.starts - 2, method.seed);
    starts.extend(
        filling
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(i), u)),
    );
    let ms = match algorithm {
        Algorithm::NelderMead => multistart(
            ev,
            &NelderMead {
                tolerance: method.tolerance,
                max_iterations: method.max_iterations,
            },
            starts,
        )?,
        _ => multistart(
            ev,
            &Slp {
                tolerance: method.tolerance,
                max_iterations: method.max_iterations,
            },
            starts,
        )?,
    };
    let outcome = ms.best_outcome.clone();
    Ok((SolverRun { algorithm, outcome }, Some(ms)))
}

/// ∂objective/∂x at `best`, per physical unit: the unit-cube gradient over dx/du.
fn objective_gradient(ev: &Evaluator, best: &Evaluation) -> Result<Vec<f64>, JobError> {
    let grads = gradients(ev, best)?;
    let dxdu = ev.space.dx_du(&best.x);
    Ok(grads.objective.first().map_or(vec![0.0; dxdu.len()], |g| {
        g.iter().zip(&dxdu).map(|(g, d)| g / d).collect()
    }))
}

fn carpet(
    ev: &Evaluator,
    c: &Carpet,
    best: &Evaluation,
    as_built: &Evaluation,
) -> Result<CarpetRun, JobError> {
    let evaluations = sweep::carpet(ev, &best.x, c.x, c.y, c.resolution)?;
    let ub = ev.space.to_unit(&best.x);
    let ua = ev.space.to_unit(&as_built.x);
    Ok(CarpetRun {
        spec: c.clone(),
        evaluations,
        optimum_unit: (ub[c.x], ub[c.y]),
        as_built_unit: (ua[c.x].clamp(0.0, 1.0), ua[c.y].clamp(0.0, 1.0)),
    })
}

fn pareto(
    ev: &Evaluator,
    p: &Pareto,
    as_built: &Evaluation,
    best: &Evaluation,
) -> Result<ParetoRun, JobError> {
    let (front, all) = sweep::pareto_front(ev, p, &[as_built.x.clone(), best.x.clone()])?;
    let knee = sweep::knee(&front).cloned();
    let variables = &ev.space.problem.variables;
    let grid = if variables.iter().all(|v| v.values.is_some()) {
        let lists: Vec<Vec<f64>> = variables
            .iter()
            .map(|v| v.values.clone().unwrap_or_default())
            .collect();
        let combos = sweep::combinations(&lists);
        let least = |m: &Measure| -> Result<Vec<f64>, JobError> {
            let mut best = (0, f64::NAN);
            for (i, x) in combos.iter().enumerate() {
                let v = ev.measure(x, m)?.value;
                // The first least value, as a stable argmin.
                if i == 0 || v.total_cmp(&best.1).is_lt() {
                    best = (i, v);
                }
            }
            Ok(combos[best.0].clone())
        };
        Some(GridOptima {
            comfort: least(&p.comfort)?,
            safety: least(&p.safety)?,
        })
    } else {
        None
    };
    Ok(ParetoRun {
        spec: p.clone(),
        front,
        all,
        knee,
        grid,
    })
}

/// Den Hartog's formulas for the study's network and design case, and the objective at the
/// formulas' design where the variables set the absorber's stiffness and damping.
fn den_hartog(
    ev: &Evaluator,
    dh: &crate::analysis::den_hartog::DenHartog,
    as_built: &Evaluation,
    best: &Evaluation,
) -> Result<DenHartogRun, JobError> {
    let net = ev.space.baseline.network;
    let formulas = dh.optimum(net, ev.space.base_case());
    let problem = ev.space.problem;
    let stiffness =
        problem.variable_driving(&Target::Path(ParameterPath::Stiffness(dh.absorber_spring)));
    let damping = problem.variable_driving(&Target::Damping(vec![dh.absorber_spring]));
    let objective_at_formulas = match (stiffness, damping) {
        (Some(k), Some(c)) => {
            let mut x = as_built.x.clone();
            x[k] = formulas.optimum_stiffness;
            x[c] = formulas.optimum_rate;
            Some(ev.evaluate(&x)?.objective.value)
        }
        _ => None,
    };
    let (net_opt, case_opt) = ev.space.apply(&best.x);
    Ok(DenHartogRun {
        formulas,
        objective_at_formulas,
        absorber_mass: net.bodies[dh.absorber].mass(),
        built_stiffness: net.connectors[dh.absorber_spring].stiffness,
        optimum_stiffness: net_opt.connectors[dh.absorber_spring].stiffness,
        optimum_rate: case_opt.rates[dh.absorber_spring].rate,
    })
}
