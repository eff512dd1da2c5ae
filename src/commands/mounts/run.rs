//! The run of `optimise mounts`: every computation, no formatting. Returns a [`MountsRun`]
//! of typed values that [`super::render`] turns into files without calling back into
//! `optimise`.

use std::collections::BTreeMap;

use crate::analysis::decoupled::{decoupled, DecoupledResult};
use crate::analysis::den_hartog::AbsorberOptimum;
use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::kkt::{kkt, Kkt};
use crate::optimise::multistart::{best_index, latin_hypercube, MultiStart, StartKind};
use crate::optimise::problem::{Algorithm, ParameterPath, Problem, Target};
use crate::optimise::sensitivity::gradients;
use crate::optimise::{run, NoProgress, Outcome, Progress};
use crate::study::Study;

use super::super::JobError;
pub use super::carpets::CarpetRun;
pub use super::front::FrontRun;

/// One solver's run.
#[derive(Clone, Debug)]
pub struct SolverRun {
    /// Which solver.
    pub algorithm: Algorithm,
    /// What it found and why it stopped.
    pub outcome: Outcome,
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
    /// The carpets, in the study's order.
    pub carpets: Vec<CarpetRun>,
    /// The exact front of `[pareto]`, if asked for.
    pub pareto: Option<FrontRun>,
    /// Den Hartog's absorber, if the study names it.
    pub den_hartog: Option<DenHartogRun>,
    /// The summary's quantities (modes, decoupled estimates as built), for seeds.
    pub summary: BTreeMap<String, f64>,
    /// The robust optimum and its Monte Carlo check, when the study has `[robust]`.
    pub robust: Option<super::robust::RobustRun>,
    /// Each binding response limit relaxed 10 % and re-solved (studies with a response
    /// limit: [`super::relax::wanted`]).
    pub relaxed: Vec<super::relax::Relaxed>,
    /// When no design meets every limit: the smallest set that cannot be met together.
    pub conflict: Option<super::conflict::Conflict>,
    /// Static sag under the bodies' weights of every connector whose rate a variable sets,
    /// as built and at the optimum (what the pitch-plane model can say of static sag).
    pub static_sag: Vec<super::sag::SagRow>,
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

/// What to tell the observer between the run's stages (`Send`: the main solver runs beside
/// the cross-checks on rayon's threads).
pub trait Stage: Progress + Send {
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
    for &algorithm in &problem.method.cross_checks {
        progress.stage(&format!("cross-check: {}", algorithm.name()));
    }
    if problem.pareto.is_some() {
        progress.stage("exact front: anchors and cloud");
    }
    let starts = start_points(&ev);
    let (checks, (main_run, prepared)) = before_optimum(&ev, &starts, &as_built, progress);
    // The errors in the order the stages ran in one at a time (the front's after the
    // carpets').
    let (main, multistart) = main_run?;
    let checks = checks?;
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
    if super::relax::wanted(problem) {
        progress.stage("verdict: binding limits relaxed 10 %");
    }
    if !problem.carpets.is_empty() {
        progress.stage("carpets");
    }
    if problem.pareto.is_some() {
        progress.stage("exact front (ε-constraint)");
    }
    if problem.robust.is_some() {
        progress.stage("robust design");
    }
    let warm = super::search::warm_starts(&ev, best, multistart.as_ref());
    let conflict = if best.feasible() {
        None
    } else {
        progress.stage("no feasible design: the smallest set of limits that conflict");
        let violated: Vec<usize> = (0..best.constraints.len())
            .filter(|&i| best.constraints[i].normalised > 1e-9)
            .collect();
        super::conflict::conflict(&ev, &violated, &warm)?
    };
    let after = after_optimum(&ev, &warm, &starts, &as_built, best, kkt.as_ref(), prepared);
    let (relaxed, carpets, pareto) = (after.relaxed?, after.carpets?, after.pareto?);
    let objective_gradient = objective_gradient(&ev, best)?;
    let static_sag = super::sag::sag_rows(&ev, study.units, &as_built.x, &best.x);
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
    let robust = after.robust.transpose()?;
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
        carpets,
        pareto,
        den_hartog,
        summary: super::super::quantities(study)?.values,
        robust,
        relaxed,
        conflict,
        static_sag,
        main,
    })
}

/// What the stages before the optimum give: the cross-checks, the main solver (with its
/// multi-start) and the front's part that does not need the optimum.
type BeforeOptimum = (
    Result<Vec<SolverRun>, JobError>,
    (
        Result<(SolverRun, Option<MultiStart<Evaluation>>), JobError>,
        Option<Result<super::front::Prepared, JobError>>,
    ),
);

/// Before the optimum is known: the cross-checks (each a sequential run, started first so
/// that none is left running alone at the end), the main solver and the front's part that
/// does not need the optimum, side by side. Each gives the numbers it gives alone, on any
/// thread count.
fn before_optimum(
    ev: &Evaluator,
    starts: &[(StartKind, Vec<f64>)],
    as_built: &Evaluation,
    progress: &mut dyn Stage,
) -> BeforeOptimum {
    rayon::join(
        || cross_checks(ev),
        || {
            rayon::join(
                || main_solver(ev, progress),
                || {
                    ev.space
                        .problem
                        .pareto
                        .as_ref()
                        .map(|p| super::front::prepare(ev, p, starts, as_built))
                },
            )
        },
    )
}

/// The stages that need the optimum, each result as it came (the caller reports the errors
/// in the order the stages ran in one at a time).
struct AfterOptimum {
    pareto: Result<Option<FrontRun>, JobError>,
    carpets: Result<Vec<CarpetRun>, JobError>,
    relaxed: Result<Vec<super::relax::Relaxed>, JobError>,
    robust: Option<Result<super::robust::RobustRun, JobError>>,
}

/// After the optimum `best`: the front's ε-sweep is a sequential chain (warm-started), so
/// it starts first and the carpets, the relaxed re-solves and the robust design fill the
/// other core beside it. Each gives the numbers it gives alone, on any thread count.
fn after_optimum(
    ev: &Evaluator,
    warm: &[(StartKind, Vec<f64>)],
    starts: &[(StartKind, Vec<f64>)],
    as_built: &Evaluation,
    best: &Evaluation,
    kkt: Option<&Kkt>,
    prepared: Option<Result<super::front::Prepared, JobError>>,
) -> AfterOptimum {
    let problem = ev.space.problem;
    let (pareto, ((carpets, relaxed), robust)) = rayon::join(
        || {
            problem
                .pareto
                .as_ref()
                .zip(prepared)
                .map(|(p, prepared)| super::front::front(ev, p, prepared?, best))
                .transpose()
        },
        || {
            rayon::join(
                || {
                    rayon::join(
                        || super::carpets::carpets(ev, &problem.carpets, best, as_built),
                        || {
                            if super::relax::wanted(problem) {
                                super::relax::relaxations(ev, best, kkt, warm)
                            } else {
                                Ok(Vec::new())
                            }
                        },
                    )
                },
                || {
                    problem.robust.as_ref().map(|settings| {
                        let mut from = vec![warm[0].clone()];
                        from.extend_from_slice(starts);
                        super::robust::run(ev, settings, best, from)
                    })
                },
            )
        },
    );
    AfterOptimum {
        pareto,
        carpets,
        relaxed,
        robust,
    }
}

/// The study's cross-checks, one after another, each from the study's start.
fn cross_checks(ev: &Evaluator) -> Result<Vec<SolverRun>, JobError> {
    let mut checks = Vec::new();
    for &algorithm in &ev.space.problem.method.cross_checks {
        let outcome = run(ev, algorithm, &mut NoProgress)?;
        checks.push(SolverRun { algorithm, outcome });
    }
    Ok(checks)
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
        "{} from {} starts, adding up to {} until the best basin is reached {} times",
        algorithm.name(),
        method.starts,
        method.max_starts,
        crate::optimise::multistart::BASIN_QUORUM
    ));
    let ms = super::search::search(ev, start_points(ev), true)?;
    let outcome = ms.best_outcome.clone();
    Ok((SolverRun { algorithm, outcome }, Some(ms)))
}

/// The multi-start's starts: the study's start, the as-built design and `starts − 2`
/// Latin-hypercube points, in the unit cube.
pub fn start_points(ev: &Evaluator) -> Vec<(StartKind, Vec<f64>)> {
    let method = &ev.space.problem.method;
    let clamp = |u: Vec<f64>| u.into_iter().map(|v| v.clamp(0.0, 1.0)).collect::<Vec<_>>();
    let mut starts = vec![(StartKind::Study, clamp(ev.space.to_unit(&ev.space.start())))];
    starts.push((
        StartKind::AsBuilt,
        clamp(ev.space.to_unit(&ev.space.as_built())),
    ));
    let filling = latin_hypercube(
        ev.space.dimension(),
        method.starts.saturating_sub(2),
        method.seed,
    );
    starts.extend(
        filling
            .into_iter()
            .enumerate()
            .map(|(i, u)| (StartKind::SpaceFilling(i), u)),
    );
    starts.truncate(method.starts.max(1));
    starts
}

/// ∂objective/∂x at `best`, per physical unit: the unit-cube gradient over dx/du.
fn objective_gradient(ev: &Evaluator, best: &Evaluation) -> Result<Vec<f64>, JobError> {
    let grads = gradients(ev, best)?;
    let dxdu = ev.space.dx_du(&best.x);
    Ok(grads.objective.first().map_or(vec![0.0; dxdu.len()], |g| {
        g.iter().zip(&dxdu).map(|(g, d)| g / d).collect()
    }))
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
