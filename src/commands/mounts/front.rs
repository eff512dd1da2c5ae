//! The exact front of `optimise mounts` (`[pareto]`): two named measures traded by the
//! augmented ε-constraint sweep of [`crate::optimise::front`], every point an optimum of the
//! full constrained problem. The anchors (each measure's own constrained optimum) are
//! multi-started from the main job's starts; the ε points are warm-started from their
//! neighbour, in two chains (one from each anchor) side by side. Every design the sweep
//! evaluated, and a space-filling sample, form the cloud the plot draws behind the front.
//!
//! Neighbours: the SLP and multi-start of `optimise`; called by [`super::run`]; drawn by
//! [`super::plots`].

use std::sync::Mutex;

use rayon::prelude::*;

use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::front::{epsilon_front, hypervolume, knee, BiObjective};
use crate::optimise::multistart::{latin_hypercube, multistart, StartKind};
use crate::optimise::problem::{Measure, Objective, Pareto, Problem};
use crate::optimise::smooth::{Linearisation, SmoothProblem};
use crate::optimise::sqp::Slp;
use crate::optimise::{sweep, DesignSpace, OptimiseError};

use super::super::JobError;

/// Relative difference of the anchors' measures below which the two measures do not conflict
/// (the SLP's own tolerance is 1e-4 in the unit cube).
pub const COINCIDE: f64 = 1e-4;

/// Designs of the space-filling sample drawn behind the front.
pub const CLOUD_SAMPLE: usize = 256;

/// One design on the plane of the two measures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanePoint {
    /// Physical variable values.
    pub x: Vec<f64>,
    /// The first measure.
    pub first: f64,
    /// The second measure.
    pub second: f64,
    /// Whether it meets the constraints.
    pub feasible: bool,
}

/// The best listed-value combination for each measure (the thesis's grid procedure).
#[derive(Clone, Debug)]
pub struct GridOptima {
    /// Variables of the combination least in the first measure.
    pub first: Vec<f64>,
    /// Variables of the combination least in the second measure.
    pub second: Vec<f64>,
}

/// The front and everything drawn around it.
#[derive(Clone, Debug)]
pub struct FrontRun {
    /// The measures and the number of ε values.
    pub spec: Pareto,
    /// Non-dominated feasible optima, by increasing first measure (one point when the
    /// measures do not conflict).
    pub front: Vec<PlanePoint>,
    /// False when each measure's optimum also minimises the other (within [`COINCIDE`]).
    pub conflicting: bool,
    /// The knee of the front (index into `front`), `None` when it degenerates.
    pub knee: Option<usize>,
    /// Hypervolume and its reference point (nadir + 10 % of the front's extent), when the
    /// front has extent.
    pub hypervolume: Option<(f64, (f64, f64))>,
    /// Every design the sweep evaluated, then the space-filling sample.
    pub cloud: Vec<PlanePoint>,
    /// The as-built and the reported optimum's designs on the plane.
    pub as_built: PlanePoint,
    /// The reported optimum on the plane.
    pub optimum: PlanePoint,
    /// Evaluations the anchors and the sweep spent.
    pub evaluations: usize,
    /// The grid procedure's optima, where every variable lists values.
    pub grid: Option<GridOptima>,
}

/// A design of the front problem: the full evaluation under the first measure (with the
/// constraints) and the second measure's.
#[derive(Clone, Debug)]
struct FrontDesign {
    main: Evaluation,
    second: Evaluation,
}

/// f1 with the constraints (`first`), f2 alone (`second`, whose objective is `measure`);
/// records every design evaluated.
struct FrontProblem<'a> {
    first: &'a Evaluator<'a>,
    second: &'a Evaluator<'a>,
    measure: &'a Measure,
    seen: Mutex<Vec<PlanePoint>>,
}

impl FrontProblem<'_> {
    fn design(&self, main: Evaluation) -> Result<FrontDesign, OptimiseError> {
        let second = self.second.evaluate(&main.x)?;
        Ok(FrontDesign { main, second })
    }
}

impl SmoothProblem for FrontProblem<'_> {
    type Design = FrontDesign;
    fn dimension(&self) -> usize {
        self.first.dimension()
    }
    /// One assembly and one set of scans for both measures: f2 as an extra measure of the
    /// first evaluator gives `second`'s objective exactly (a measure's value does not depend
    /// on what else the design is evaluated with), at the cost of one more output.
    fn evaluate_unit(&self, u: &[f64]) -> Result<FrontDesign, OptimiseError> {
        let x = self.first.space.to_physical(u);
        let (main, mut extra) = self
            .first
            .evaluate_with(&x, std::slice::from_ref(self.measure))?;
        let second = Evaluation {
            x: main.x.clone(),
            objective: extra.remove(0),
            constraints: Vec::new(),
        };
        let d = FrontDesign { main, second };
        if let Ok(mut seen) = self.seen.lock() {
            seen.push(plane(&d.main, d.second.objective.value));
        }
        Ok(d)
    }
    fn position(&self, d: &FrontDesign) -> Vec<f64> {
        self.first.position(&d.main)
    }
    fn objective(&self, d: &FrontDesign) -> f64 {
        d.main.objective.value
    }
    fn constraints(&self, d: &FrontDesign) -> Vec<f64> {
        self.first.constraints(&d.main)
    }
    fn linearise(&self, d: &FrontDesign) -> Result<Linearisation, OptimiseError> {
        self.first.linearise(&d.main)
    }
}

impl BiObjective for FrontProblem<'_> {
    fn second(&self, d: &FrontDesign) -> f64 {
        d.second.objective.value
    }
    fn linearise_second(&self, d: &FrontDesign) -> Result<Vec<(f64, Vec<f64>)>, OptimiseError> {
        Ok(self.second.linearise(&d.second)?.objective)
    }
}

fn plane(e: &Evaluation, second: f64) -> PlanePoint {
    PlanePoint {
        x: e.x.clone(),
        first: e.objective.value,
        second,
        feasible: e.feasible(),
    }
}

/// `problem` with `measure` as its objective (the design case kept), and its constraints only
/// when `constrained`.
fn posed_on(problem: &Problem, measure: &Measure, constrained: bool) -> Problem {
    Problem {
        objective: Objective {
            measure: measure.clone(),
            case: problem.objective.case,
        },
        constraints: if constrained {
            problem.constraints.clone()
        } else {
            Vec::new()
        },
        ..problem.clone()
    }
}

/// The constrained optimum of `ev`'s objective from `starts`.
fn anchor(
    ev: &Evaluator,
    slp: &Slp,
    starts: &[(StartKind, Vec<f64>)],
) -> Result<(Evaluation, usize), JobError> {
    let ms = multistart(ev, slp, starts.to_vec())?;
    let evaluations = ms.evaluations();
    Ok((ms.best_outcome.best, evaluations))
}

/// The front problem's three posings of the study's problem: the first measure with the
/// constraints, the second with them (its anchor) and the second alone (its values).
struct Posed {
    first: Problem,
    second_constrained: Problem,
    second: Problem,
}

impl Posed {
    fn new(problem: &Problem, spec: &Pareto) -> Self {
        Posed {
            first: posed_on(problem, &spec.first.measure, true),
            second_constrained: posed_on(problem, &spec.second.measure, true),
            second: posed_on(problem, &spec.second.measure, false),
        }
    }
}

/// The part of the front that does not depend on the run's optimum, computed beside the
/// main solver ([`prepare`]): the anchors it does not take from the optimum, the cloud's
/// space-filling sample, the as-built design on the plane and the grid procedure.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The first anchor and its evaluations, `None` when the first measure is the objective
    /// (then it is the run's optimum, known only after the main solver).
    first_anchor: Option<(Evaluation, usize)>,
    /// The second anchor (the second measure's constrained optimum) and its evaluations.
    second_anchor: (Evaluation, usize),
    /// The space-filling sample on the plane.
    sample: Vec<PlanePoint>,
    /// The as-built design on the plane.
    as_built: PlanePoint,
    /// The grid procedure's optima.
    grid: Option<GridOptima>,
}

/// The SLP of the front's anchors and ε points.
fn slp_of(problem: &Problem) -> Slp {
    Slp {
        tolerance: problem.method.tolerance,
        max_iterations: problem.method.max_iterations,
    }
}

/// `x` on the plane of `spec`'s measures (the first measure with the constraints).
fn on_plane(ev1: &Evaluator, spec: &Pareto, x: &[f64]) -> Result<PlanePoint, JobError> {
    let (e, m) = ev1.evaluate_with(x, std::slice::from_ref(&spec.second.measure))?;
    Ok(plane(&e, m[0].value))
}

/// Everything of the front of `spec` that does not need the run's optimum, each piece in
/// parallel with the others: the anchors multi-started from `starts`, the cloud's sample,
/// the as-built design on the plane, the grid procedure. The values are those each piece
/// gives alone (nothing here shares state), so the front is the same as computed in one go.
pub fn prepare(
    ev: &Evaluator,
    spec: &Pareto,
    starts: &[(StartKind, Vec<f64>)],
    as_built: &Evaluation,
) -> Result<Prepared, JobError> {
    let baseline = ev.space.baseline;
    let problem = ev.space.problem;
    let posed = Posed::new(problem, spec);
    let slp = slp_of(problem);
    let ev1 = Evaluator::new(DesignSpace::new(baseline, &posed.first));
    let ev2c = Evaluator::new(DesignSpace::new(baseline, &posed.second_constrained));
    let reuse_first = spec.first.measure == problem.objective.measure;
    let ((first_anchor, second_anchor), (sample, grid)) = rayon::join(
        || {
            rayon::join(
                || (!reuse_first).then(|| anchor(&ev1, &slp, starts)),
                || anchor(&ev2c, &slp, starts),
            )
        },
        || {
            rayon::join(
                || {
                    latin_hypercube(ev.space.dimension(), CLOUD_SAMPLE, problem.method.seed)
                        .par_iter()
                        .map(|u| on_plane(&ev1, spec, &ev.space.to_physical(u)))
                        .collect::<Result<Vec<_>, _>>()
                },
                || grid_optima(ev, spec),
            )
        },
    );
    Ok(Prepared {
        first_anchor: first_anchor.transpose()?,
        second_anchor: second_anchor?,
        sample: sample?,
        as_built: on_plane(&ev1, spec, &as_built.x)?,
        grid: grid?,
    })
}

/// The front of `spec` on `ev`'s design space from its [`prepare`]d part; `optimum` is the
/// run's reported optimum (the first anchor when the first measure is the objective). The
/// ε-sweep is a sequential warm-started chain.
pub fn front(
    ev: &Evaluator,
    spec: &Pareto,
    prepared: Prepared,
    optimum: &Evaluation,
) -> Result<FrontRun, JobError> {
    let baseline = ev.space.baseline;
    let problem = ev.space.problem;
    let posed = Posed::new(problem, spec);
    let slp = slp_of(problem);
    let ev1 = Evaluator::new(DesignSpace::new(baseline, &posed.first));
    let ev2 = Evaluator::new(DesignSpace::new(baseline, &posed.second));
    let fp = FrontProblem {
        first: &ev1,
        second: &ev2,
        measure: &spec.second.measure,
        seen: Mutex::new(Vec::new()),
    };
    let (a1, mut evaluations) = match prepared.first_anchor {
        Some(anchor) => anchor,
        None => (ev1.evaluate(&optimum.x)?, 0),
    };
    let (a2, n2) = prepared.second_anchor;
    evaluations += n2;
    let (d1, d2) = (fp.design(a1)?, fp.design(ev1.evaluate(&a2.x)?)?);
    let f = epsilon_front(&fp, &slp, &d1, &d2, spec.points)?;
    evaluations += f.evaluations;
    let mut front: Vec<PlanePoint> = f
        .points
        .iter()
        .map(|p| plane(&p.design.main, p.second))
        .collect();
    front.retain(|p| p.feasible);
    let (first_span, second_span) = match (front.first(), front.last()) {
        (Some(a), Some(b)) => (
            (b.first - a.first).abs() / (a.first.abs() + b.first.abs()).max(f64::MIN_POSITIVE),
            (a.second - b.second).abs() / (a.second.abs() + b.second.abs()).max(f64::MIN_POSITIVE),
        ),
        _ => (0.0, 0.0),
    };
    let conflicting =
        front.len() > 1 && f.conflicting && (first_span > COINCIDE || second_span > COINCIDE);
    if !conflicting {
        front.truncate(1);
    }
    let pairs: Vec<(f64, f64)> = front.iter().map(|p| (p.first, p.second)).collect();
    let knee = if conflicting { knee(&pairs) } else { None };
    let hypervolume = conflicting.then(|| {
        let (a, b) = (&pairs[0], &pairs[pairs.len() - 1]);
        let reference = (b.0 + 0.1 * (b.0 - a.0), a.1 + 0.1 * (a.1 - b.1));
        (hypervolume(&pairs, reference), reference)
    });
    let mut cloud = fp.seen.into_inner().unwrap_or_default();
    // The two halves of the ε-chain run side by side, so the designs arrive interleaved:
    // ordered by design, the cloud is the same on any thread count.
    cloud.sort_by(|p, q| {
        let key = p.x.iter().zip(&q.x).map(|(a, b)| a.total_cmp(b));
        key.chain([p.first.total_cmp(&q.first), p.second.total_cmp(&q.second)])
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    cloud.extend(prepared.sample);
    Ok(FrontRun {
        spec: spec.clone(),
        front,
        conflicting,
        knee,
        hypervolume,
        cloud,
        as_built: prepared.as_built,
        optimum: on_plane(&ev1, spec, &optimum.x)?,
        evaluations,
        grid: prepared.grid,
    })
}

/// The thesis's procedure: the best listed-value combination for each measure.
fn grid_optima(ev: &Evaluator, spec: &Pareto) -> Result<Option<GridOptima>, JobError> {
    let variables = &ev.space.problem.variables;
    let Some(lists) = variables
        .iter()
        .map(|v| v.values.clone())
        .collect::<Option<Vec<Vec<f64>>>>()
    else {
        return Ok(None);
    };
    let combos = sweep::combinations(&lists);
    let least = |m: &Measure| -> Result<Vec<f64>, JobError> {
        let values = combos
            .par_iter()
            .map(|x| ev.measure(x, m).map(|v| v.value))
            .collect::<Result<Vec<f64>, _>>()?;
        // The first least value, as a stable argmin.
        let mut best = 0;
        for (i, v) in values.iter().enumerate() {
            if v.total_cmp(&values[best]).is_lt() {
                best = i;
            }
        }
        Ok(combos[best].clone())
    };
    Ok(Some(GridOptima {
        first: least(&spec.first.measure)?,
        second: least(&spec.second.measure)?,
    }))
}
