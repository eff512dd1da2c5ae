//! `optimise mounts` runs its independent stages side by side (the cross-check beside the
//! multi-start and the front's anchors and cloud; the ε-chain beside the carpets and the
//! relaxed re-solves, which run in parallel with each other): the whole run must still be
//! the same, bit for bit, on one thread and on two.

mod common;

use std::path::Path;

use common::replaced_once;
use shake::commands::mounts_run::{run_mounts, Stage};
use shake::optimise::Progress;
use shake::study::Study;

struct Quiet;
impl Progress for Quiet {
    fn tick(&mut self, _: usize, _: f64) {}
}
impl Stage for Quiet {
    fn stage(&mut self, _: &str) {}
}

/// The shipped shake study cut small (3 starts and a budget of 3, 40 iterations, a 4-point front, 5 × 5
/// carpets) but with every stage the main job runs: multi-start, Nelder–Mead cross-check,
/// relative limits (so the verdict's relaxed re-solves), two carpets sharing their designs
/// and the front.
fn small_shake_study() -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hillman_minx_1968_shake.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = replaced_once(
        &text,
        "cross_checks = [\"nelder-mead\"]",
        "cross_checks = [\"nelder-mead\"]\nstarts = 3\nmax_starts = 3\nmax_iterations = 40",
    );
    let text = replaced_once(&text, "points = 25", "points = 4");
    let text = text.replace(
        "y = \"hydraulic_front\"\n",
        "y = \"hydraulic_front\"\nresolution = 5\n",
    );
    Study::from_str(&path, &text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_main_job_is_identical_on_one_and_two_threads() {
    let s = small_shake_study();
    let problem = s.optimisation.as_ref().unwrap();
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let r = run_mounts(&s, problem, &mut Quiet).unwrap_or_else(|e| panic!("{e}"));
            // Every stage that now runs beside another took part.
            assert_eq!(r.checks.len(), 1);
            assert_eq!(r.multistart.as_ref().map(|m| m.runs.len()), Some(3));
            assert!(!r.relaxed.is_empty(), "a binding limit relaxed");
            assert_eq!(r.carpets.len(), 2);
            assert_eq!(r.carpets[0].evaluations.len(), 25);
            let front = r.pareto.as_ref().expect("the front");
            assert!(front.front.len() > 1, "a front of several points");
            // Debug prints every f64 exactly (shortest round trip), so equal strings are
            // equal bits.
            format!(
                "{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}",
                r.main, r.checks, r.kkt, r.relaxed, r.carpets, r.pareto, r.objective_gradient
            )
        })
    };
    let (one, two) = (on(1), on(2));
    assert!(one == two, "the run differs between one and two threads");
}
