//! The study's adaptive multi-start as the mounts job runs it — the main search and every
//! re-solve that must not report worse than the problem it loosens (relaxed limits, conflict
//! sets) — and the warm starts such a re-solve begins from.

use crate::optimise::derivative_free::NelderMead;
use crate::optimise::evaluate::{Evaluation, Evaluator};
use crate::optimise::multistart::{adaptive_multistart, Budget, MultiStart, StartKind};
use crate::optimise::problem::Algorithm;
use crate::optimise::sqp::Slp;

use super::super::JobError;

/// The study's adaptive multi-start from `starts` (unit cube) with its main solver (the SLP
/// unless Nelder–Mead is asked for) and its `[method]` budget: the main job's search
/// (`confirm`: a batch that finds no better basin must follow the quorum), and every
/// re-solve's that must not report worse than the problem it loosens (warm-started, no
/// confirmation batch).
pub fn search(
    ev: &Evaluator,
    starts: Vec<(StartKind, Vec<f64>)>,
    confirm: bool,
) -> Result<MultiStart<Evaluation>, JobError> {
    let method = &ev.space.problem.method;
    // `starts = 1` asks for one local run: then nothing is added to the given starts.
    let budget = Budget {
        max_starts: if method.starts <= 1 {
            starts.len()
        } else {
            method.max_starts
        },
        batch: method.starts,
        seed: method.seed,
        confirm,
    };
    Ok(match method.algorithm {
        Algorithm::NelderMead => adaptive_multistart(
            ev,
            &NelderMead {
                tolerance: method.tolerance,
                max_iterations: method.max_iterations,
            },
            starts,
            budget,
        )?,
        _ => adaptive_multistart(
            ev,
            &Slp {
                tolerance: method.tolerance,
                max_iterations: method.max_iterations,
            },
            starts,
            budget,
        )?,
    })
}

/// The starts of a re-solve near the optimum `best`: `best` itself, then the end point of
/// each of the main multi-start's runs, in the runs' order. The ends are kept even where
/// several lie in one basin: each came from an independent start, so the re-solve's basin
/// count means what the main search's does.
pub fn warm_starts(
    ev: &Evaluator,
    best: &Evaluation,
    multistart: Option<&MultiStart<Evaluation>>,
) -> Vec<(StartKind, Vec<f64>)> {
    use crate::optimise::smooth::SmoothProblem;
    let mut out = vec![(StartKind::Warm("the optimum".into()), ev.position(best))];
    out.extend(
        multistart
            .into_iter()
            .flat_map(|m| &m.runs)
            .filter_map(|r| {
                let o = r.outcome.as_ref().ok()?;
                Some((
                    StartKind::Warm(format!("end of the {}", r.kind)),
                    ev.position(&o.best),
                ))
            }),
    );
    out
}
