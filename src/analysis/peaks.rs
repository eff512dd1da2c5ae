//! Resonance peaks, refined: never a grid sample. The local maxima of |H(f)| on a dense
//! log-spaced grid (800 points per decade) bracket the peaks, then golden-section search
//! narrows each bracket to a relative width of 1e-10 — every bracket of a scan at once, one
//! SIMD lane each, each search's points exactly those it would take alone (|H| is smooth
//! between the rate-switching frequencies, where it may jump; a peak that sits on a switch
//! is flagged).
//!
//! The dense grid is not solved everywhere. Every 8th point is solved first; the dense points
//! are then solved only where a maximum can hide: around each coarse local maximum, next to a
//! band edge the response falls away from, across a rate switch, wherever the complex
//! response bends sharply between coarse points (a lightly damped pole or a zero nearby), and
//! on shoulders, where a coarse step of |H| is much smaller than its neighbours' (the slope
//! passes near zero and may cross it twice between coarse samples: a hidden maximum and
//! minimum). Elsewhere |H| is taken to be monotone between coarse points. Every bracket is
//! still a pair of neighbouring dense-grid points, so each peak found is exactly the full
//! dense scan's; that none is missed rests on the tests above being conservative, which
//! `tests/adaptive_scan.rs` checks against the full scan on every shipped study and on random
//! designs of their design spaces (it fails without the shoulder test).
//!
//! Neighbours: uses `analysis::frf`; used by `analysis::shake`, `commands::frf`,
//! `optimise::evaluate`.

use nalgebra::Complex;

use super::frf::{FrfEngine, SingularAt, Workspace};

/// One refined maximum of an output's |H(f)|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Frequency of the maximum, Hz.
    pub frequency_hz: f64,
    /// |H| there (response per unit force).
    pub magnitude: f64,
    /// Phase there, degrees.
    pub phase_deg: f64,
    /// True when the maximum is the edge of a damping-rate switch rather than a resonance.
    pub at_rate_switch: bool,
}

/// Points of the bracketing scan per decade of frequency.
pub const SCAN_POINTS_PER_DECADE: usize = 800;

/// Every this many dense points one is solved first (100 per decade).
const COARSE_STRIDE: usize = 8;

/// Relative second difference of H over two coarse steps, |H₋ − 2H₀ + H₊| / max |H|, above
/// which the stretch is solved densely. A pole at distance d from the axis (in coarse steps)
/// gives about 2/d², so this flags every pole closer than about six coarse steps (damping
/// ratios below ~0.14) and every near zero of H.
const CURVATURE: f64 = 0.05;

/// A coarse step of |H| smaller than this fraction of a neighbouring step marks a shoulder,
/// solved densely.
const SHOULDER: f64 = 0.3;

/// Relative width to which golden-section search narrows a bracket.
const TOLERANCE: f64 = 1e-10;

/// The dense log-spaced scan grid from `lo` to `hi` (lo > 0): point `i` of `n`.
#[derive(Clone, Copy)]
struct ScanGrid {
    lo: f64,
    ratio: f64,
    n: usize,
}

impl ScanGrid {
    fn new(lo: f64, hi: f64) -> ScanGrid {
        let decades = (hi / lo).log10();
        let n = ((decades * SCAN_POINTS_PER_DECADE as f64).ceil() as usize).max(16) + 1;
        ScanGrid {
            lo,
            ratio: hi / lo,
            n,
        }
    }

    fn at(&self, i: usize) -> f64 {
        self.lo * self.ratio.powf(i as f64 / (self.n - 1) as f64)
    }
}

/// The outputs of the dense grid solved so far: `value[i·m + k]` is output `indices[k]` at
/// point i, valid where `solved[i]`.
struct Scan<'e> {
    engine: &'e FrfEngine,
    grid: ScanGrid,
    indices: &'e [usize],
    solved: Vec<bool>,
    value: Vec<Complex<f64>>,
    /// |value|, taken once per solved point (the tests below read each many times).
    magnitude: Vec<f64>,
}

impl Scan<'_> {
    /// Solve the dense points `points` not solved yet (one solve serves every output).
    fn solve(&mut self, points: impl IntoIterator<Item = usize>) -> Result<(), SingularAt> {
        let mut todo: Vec<usize> = points.into_iter().filter(|&i| !self.solved[i]).collect();
        todo.sort_unstable();
        todo.dedup();
        let freqs: Vec<f64> = todo.iter().map(|&i| self.grid.at(i)).collect();
        let m = self.indices.len();
        let mut wanted = vec![Complex::new(0.0, 0.0); freqs.len() * m];
        self.engine
            .sweep_outputs_into(&freqs, self.indices, &mut wanted)?;
        for (j, &i) in todo.iter().enumerate() {
            let h = &wanted[j * m..(j + 1) * m];
            self.value[i * m..(i + 1) * m].copy_from_slice(h);
            for (a, v) in self.magnitude[i * m..(i + 1) * m].iter_mut().zip(h) {
                *a = v.norm();
            }
            self.solved[i] = true;
        }
        Ok(())
    }

    fn h(&self, i: usize, k: usize) -> Complex<f64> {
        self.value[i * self.indices.len() + k]
    }

    fn mag(&self, i: usize, k: usize) -> f64 {
        self.magnitude[i * self.indices.len() + k]
    }

    /// Dense points `a..=b` (clamped to the grid).
    fn span(&self, a: usize, b: usize) -> std::ops::RangeInclusive<usize> {
        a..=b.min(self.grid.n - 1)
    }
}

/// Dense points where output k's maxima can lie, from the coarse points `coarse`.
fn suspect_points(scan: &Scan, coarse: &[usize], k: usize, switches: &[f64]) -> Vec<usize> {
    let mut out = Vec::new();
    let last = coarse.len() - 1;
    let mag: Vec<f64> = coarse.iter().map(|&i| scan.mag(i, k)).collect();
    if mag[0] >= mag[1] {
        out.extend(scan.span(coarse[0], coarse[1]));
    }
    if mag[last] >= mag[last - 1] {
        out.extend(scan.span(coarse[last - 1], coarse[last]));
    }
    // Coarse steps of |H|; a step much smaller than a neighbour's means the slope passes
    // near zero there and may cross it twice between coarse points (a shallow shoulder).
    let rise: Vec<f64> = mag.windows(2).map(|w| w[1] - w[0]).collect();
    for j in 1..rise.len().saturating_sub(1) {
        let beside = rise[j - 1].abs().max(rise[j + 1].abs());
        if rise[j].abs() < SHOULDER * beside {
            out.extend(scan.span(coarse[j - 1], coarse[j + 2]));
        }
    }
    for j in 1..last {
        let (a, c, b) = (coarse[j - 1], coarse[j], coarse[j + 1]);
        let local_max = mag[j] > mag[j - 1] && mag[j] >= mag[j + 1];
        // Second divided difference, scaled to a uniform coarse step.
        let (ha, hc, hb) = (scan.h(a, k), scan.h(c, k), scan.h(b, k));
        let (da, db) = ((c - a) as f64, (b - c) as f64);
        let step = COARSE_STRIDE as f64;
        let second = ((hb - hc) / db - (hc - ha) / da) * (2.0 * step * step / (da + db));
        let scale = mag[j - 1].max(mag[j]).max(mag[j + 1]);
        let bends = second.norm() > CURVATURE * scale;
        if local_max || bends {
            out.extend(scan.span(a, b));
        }
    }
    // Across a rate switch |H| may jump: solve two coarse steps either side densely.
    for &s in switches {
        let j = coarse.partition_point(|&c| scan.grid.at(c) <= s);
        out.extend(scan.span(coarse[j.saturating_sub(3)], coarse[(j + 2).min(last)]));
    }
    out
}

/// All interior local maxima of output `index`'s |H| in [lo, hi] Hz, in ascending frequency.
pub fn refined_peaks(
    engine: &FrfEngine,
    index: usize,
    lo: f64,
    hi: f64,
) -> Result<Vec<Peak>, SingularAt> {
    Ok(refined_peaks_of(engine, &[index], lo, hi)?
        .into_iter()
        .next()
        .unwrap_or_default())
}

/// [`refined_peaks`] of several outputs over one band, sharing the solves of the scan:
/// `result[k]` belongs to `indices[k]`.
pub fn refined_peaks_of(
    engine: &FrfEngine,
    indices: &[usize],
    lo: f64,
    hi: f64,
) -> Result<Vec<Vec<Peak>>, SingularAt> {
    let lo = if lo > 0.0 { lo } else { hi * 1e-4 };
    let grid = ScanGrid::new(lo, hi);
    let n = grid.n;
    let mut scan = Scan {
        engine,
        grid,
        indices,
        solved: vec![false; n],
        value: vec![Complex::new(0.0, 0.0); n * indices.len()],
        magnitude: vec![0.0; n * indices.len()],
    };
    let mut coarse: Vec<usize> = (0..n).step_by(COARSE_STRIDE).collect();
    if coarse.last() != Some(&(n - 1)) {
        coarse.push(n - 1);
    }
    scan.solve(coarse.iter().copied())?;
    let switches: Vec<f64> = engine
        .switching_frequencies()
        .iter()
        .copied()
        .filter(|&s| s > lo && s < hi)
        .collect();
    let mut suspects = Vec::new();
    for k in 0..indices.len() {
        suspects.extend(suspect_points(&scan, &coarse, k, &switches));
    }
    scan.solve(suspects)?;
    // Every solved stretch starts and ends on coarse points. Where |H| rises into an end and
    // the next coarse point outside is no higher, the maximum is at the end or just beyond
    // it: solve that coarse step too, until no stretch ends on a rise.
    loop {
        let mut more = Vec::new();
        let mut i = 0;
        while i < n {
            if !scan.solved[i] || i + 1 == n || !scan.solved[i + 1] {
                i += 1;
                continue;
            }
            let start = i;
            while i + 1 < n && scan.solved[i + 1] {
                i += 1;
            }
            let end = i;
            i += 1;
            let before = coarse.partition_point(|&c| c < start).checked_sub(1);
            let after = coarse.get(coarse.partition_point(|&c| c <= end)).copied();
            for k in 0..indices.len() {
                if let Some(j) = before {
                    let outside = coarse[j];
                    if scan.mag(start, k) >= scan.mag(start + 1, k)
                        && scan.mag(outside, k) < scan.mag(start, k)
                    {
                        more.extend(outside..start);
                    }
                }
                if let Some(outside) = after {
                    if scan.mag(end, k) > scan.mag(end - 1, k)
                        && scan.mag(outside, k) <= scan.mag(end, k)
                    {
                        more.extend(end + 1..=outside);
                    }
                }
            }
        }
        if more.is_empty() {
            break;
        }
        scan.solve(more)?;
    }
    let mut brackets = Vec::new();
    for (k, &index) in indices.iter().enumerate() {
        for i in 1..n - 1 {
            if scan.solved[i - 1] && scan.solved[i] && scan.solved[i + 1] {
                let m = scan.mag(i, k);
                if m > scan.mag(i - 1, k) && m >= scan.mag(i + 1, k) {
                    brackets.push((k, index, grid.at(i - 1), grid.at(i + 1)));
                }
            }
        }
    }
    let peaks = refine_all(engine, &brackets)?;
    let mut all = vec![Vec::new(); indices.len()];
    for (&(k, ..), peak) in brackets.iter().zip(peaks) {
        all[k].push(peak);
    }
    Ok(all)
}

/// The largest |H| of output `index` over [lo, hi] Hz, including the band's ends (a band
/// maximum, which is what a minimax objective needs, may sit on an edge).
pub fn band_maximum(
    engine: &FrfEngine,
    index: usize,
    lo: f64,
    hi: f64,
) -> Result<Peak, SingularAt> {
    let mut ws = engine.workspace();
    let mut best = edge_peak(engine, index, lo, &mut ws)?;
    let at_hi = edge_peak(engine, index, hi, &mut ws)?;
    if at_hi.magnitude > best.magnitude {
        best = at_hi;
    }
    for p in refined_peaks(engine, index, lo, hi)? {
        if p.magnitude > best.magnitude {
            best = p;
        }
    }
    Ok(best)
}

fn edge_peak(
    engine: &FrfEngine,
    index: usize,
    f: f64,
    ws: &mut Workspace,
) -> Result<Peak, SingularAt> {
    let h = engine.output(f, index, ws)?;
    Ok(Peak {
        frequency_hz: f,
        magnitude: h.norm(),
        phase_deg: h.arg().to_degrees(),
        at_rate_switch: false,
    })
}

/// Golden-section search of each bracket `(_, output index, a, b)` for the maximum of |H|
/// to a relative width of [`TOLERANCE`]. The searches run side by side: each round solves
/// the next point of every search still narrowing in one call of
/// [`FrfEngine::outputs_at`] (one SIMD lane each), so a search's sequence of points, and
/// its peak, are exactly those it would have alone.
fn refine_all(
    engine: &FrfEngine,
    brackets: &[(usize, usize, f64, f64)],
) -> Result<Vec<Peak>, SingularAt> {
    struct Search {
        index: usize,
        a: f64,
        b: f64,
        c: f64,
        d: f64,
        fc: f64,
        fd: f64,
        /// Which of c, d the pending point is (true: c).
        at_c: bool,
    }
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let mut searches: Vec<Search> = brackets
        .iter()
        .map(|&(_, index, a, b)| Search {
            index,
            a,
            b,
            c: b - inv_phi * (b - a),
            d: a + inv_phi * (b - a),
            fc: 0.0,
            fd: 0.0,
            at_c: true,
        })
        .collect();
    let mut points: Vec<(f64, usize)> = Vec::with_capacity(2 * searches.len());
    let mut values = vec![Complex::new(0.0, 0.0); 2 * searches.len()];
    for s in &searches {
        points.push((s.c, s.index));
        points.push((s.d, s.index));
    }
    engine.outputs_at(&points, &mut values)?;
    for (s, v) in searches.iter_mut().zip(values.chunks_exact(2)) {
        s.fc = v[0].norm();
        s.fd = v[1].norm();
    }
    let narrowing = |s: &Search| (s.b - s.a) > TOLERANCE * (s.a + s.b) * 0.5;
    let mut active: Vec<usize> = (0..searches.len())
        .filter(|&j| narrowing(&searches[j]))
        .collect();
    while !active.is_empty() {
        points.clear();
        for &j in &active {
            let s = &mut searches[j];
            if s.fc >= s.fd {
                s.b = s.d;
                s.d = s.c;
                s.fd = s.fc;
                s.c = s.b - inv_phi * (s.b - s.a);
                s.at_c = true;
                points.push((s.c, s.index));
            } else {
                s.a = s.c;
                s.c = s.d;
                s.fc = s.fd;
                s.d = s.a + inv_phi * (s.b - s.a);
                s.at_c = false;
                points.push((s.d, s.index));
            }
        }
        engine.outputs_at(&points, &mut values)?;
        for (&j, v) in active.iter().zip(&values) {
            let s = &mut searches[j];
            if s.at_c {
                s.fc = v.norm();
            } else {
                s.fd = v.norm();
            }
        }
        active.retain(|&j| narrowing(&searches[j]));
    }
    points.clear();
    points.extend(searches.iter().map(|s| (0.5 * (s.a + s.b), s.index)));
    engine.outputs_at(&points, &mut values)?;
    Ok(points
        .iter()
        .zip(&values)
        .map(|(&(f, _), h)| Peak {
            frequency_hz: f,
            magnitude: h.norm(),
            phase_deg: h.arg().to_degrees(),
            at_rate_switch: engine
                .switching_frequencies()
                .iter()
                .any(|&s| (f - s).abs() <= 1e-6 * s),
        })
        .collect())
}
