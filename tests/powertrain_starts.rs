//! The mount-layout multi-start's starts (issue 20 item 5): the as-built point, then points
//! of the shared Latin hypercube of `optimise::multistart`, with no pair of coordinates
//! correlated — the unscrambled Halton sequence it replaces put 16 starts on a line from the
//! 7th variable on (bases ≥ 17 give k/b for k < 16) and repeated base 2 past 32 variables.

use shake::optimise::powertrain::starts_after;

/// Pearson correlation of two coordinates over the starts (0 when one has no spread).
fn correlation(points: &[Vec<f64>], i: usize, j: usize) -> f64 {
    let n = points.len() as f64;
    let mean = |k: usize| points.iter().map(|p| p[k]).sum::<f64>() / n;
    let (mi, mj) = (mean(i), mean(j));
    let (mut sij, mut sii, mut sjj) = (0.0, 0.0, 0.0);
    for p in points {
        let (a, b) = (p[i] - mi, p[j] - mj);
        sij += a * b;
        sii += a * a;
        sjj += b * b;
    }
    if sii > 0.0 && sjj > 0.0 {
        sij / (sii * sjj).sqrt()
    } else {
        0.0
    }
}

/// The largest |correlation| between two coordinates of `points`, with the pair.
fn worst_pair(points: &[Vec<f64>]) -> (f64, usize, usize) {
    let n = points[0].len();
    let mut worst = (0.0, 0, 0);
    for i in 0..n {
        for j in i + 1..n {
            let r = correlation(points, i, j).abs();
            if r > worst.0 {
                worst = (r, i, j);
            }
        }
    }
    worst
}

/// As-built points a study can give: the middle of the box, a corner (every variable on its
/// lower bound) and a mixed point.
fn as_built_points(n: usize) -> Vec<Vec<f64>> {
    vec![
        vec![0.5; n],
        vec![0.0; n],
        (0..n).map(|i| (i as f64 * 0.37).fract()).collect(),
    ]
}

#[test]
fn twenty_one_variables_sixteen_starts_no_pair_of_coordinates_correlates() {
    for as_built in as_built_points(21) {
        let starts = starts_after(as_built.clone(), 16);
        assert_eq!(starts.len(), 16);
        assert_eq!(starts[0], as_built, "the as-built layout is start 0");
        let (r, i, j) = worst_pair(&starts);
        assert!(r < 0.5, "variables {i} and {j} correlate: |r| = {r:.3}");
    }
}

#[test]
fn past_32_variables_no_coordinate_repeats_or_correlates() {
    let starts = starts_after(vec![0.5; 40], 16);
    let (r, i, j) = worst_pair(&starts);
    assert!(r < 0.5, "variables {i} and {j} correlate: |r| = {r:.3}");
}

#[test]
fn every_axis_of_the_space_filling_starts_is_a_latin_hypercube() {
    let starts = starts_after(vec![0.5; 21], 16);
    for k in 0..21 {
        let mut strata: Vec<usize> = starts[1..].iter().map(|p| (p[k] * 15.0) as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..15).collect::<Vec<_>>(), "variable {k}");
    }
    assert_eq!(starts, starts_after(vec![0.5; 21], 16), "deterministic");
}
