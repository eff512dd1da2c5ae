//! Objective and constraint values of a design: each response measure is a refined band
//! peak (or band RMS) of a transfer function, scaled to an amplitude where it is a
//! constraint (× force amplitude × factor); scalar constraints come from the decoupled
//! estimates. Values only here; gradients are in [`super::sensitivity`].
//!
//! Neighbours: designs from [`super::design`] (network and case at x), the problem's
//! measures from [`super::problem`], FRF engines and refined peaks from `analysis`; the
//! solvers, sweeps and sensitivities call [`Evaluator`].

use crate::analysis::band_edge::{edge_limit, EdgeLimit, Side};
use crate::analysis::decoupled::decoupled;
use crate::analysis::decoupled::DecoupledEstimate;
use crate::analysis::frf::{FrfEngine, LoadShape, SingularAt};
use crate::analysis::peaks::{refined_peaks_of, Peak};
use crate::model::{DampingCase, Model, Network, Probe};
use rayon::prelude::*;

use super::design::DesignSpace;
use super::problem::{ConstraintKind, Measure, MeasureKind, RoadInput};

/// Fraction of the band maximum above which a local maximum joins the active set of the
/// minimax subproblem (peaks move and swap as the design changes; the SLP must see the
/// runners-up too).
pub const ACTIVE_FRACTION: f64 = 0.5;

/// Quadrature points of a band RMS (Simpson's rule, odd count).
pub const RMS_POINTS: usize = 401;

/// A measure's value with where it is attained.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasureValue {
    /// The value (peak |H| or RMS, times the scale).
    pub value: f64,
    /// Frequency of the maximum, Hz (NaN for RMS).
    pub at_hz: f64,
    /// Frequencies whose |H| the value depends on, with their values: the active peaks for a
    /// peak measure (band edges included), the quadrature points for RMS.
    pub points: Vec<(f64, f64)>,
    /// For a peak measure whose maximum is a band edge with |H| still rising outward: that
    /// edge and the out-of-band maximum (in the measure's units); `None` for an interior
    /// resonance and for r.m.s. measures.
    pub edge: Option<EdgeLimit>,
}

/// A constraint's value against its limit.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintValue {
    /// The constrained quantity.
    pub value: f64,
    /// g ≤ 0 form, normalised by the limit: > 0 is a violation.
    pub normalised: f64,
    /// Distance to the limit in the quantity's units (positive = inside).
    pub margin: f64,
    /// For response constraints, the peak's frequency and the active points.
    pub response: Option<MeasureValue>,
}

/// Everything about one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Physical variable values.
    pub x: Vec<f64>,
    /// Objective value.
    pub objective: MeasureValue,
    /// Constraint values, in `Optimisation::constraints` order.
    pub constraints: Vec<ConstraintValue>,
}

impl Evaluation {
    /// Largest normalised violation (0 when feasible).
    pub fn violation(&self) -> f64 {
        self.constraints
            .iter()
            .map(|c| c.normalised.max(0.0))
            .fold(0.0, f64::max)
    }

    /// True when no constraint is violated (to 1e-9 of its limit).
    pub fn feasible(&self) -> bool {
        self.violation() <= 1e-9
    }
}

/// Everything assembled for one design.
pub struct Assembled {
    /// Network at the design.
    pub network: Network,
    /// Design case at the design.
    pub case: DampingCase,
    /// Model.
    pub model: Model,
    /// FRF engine over the probes: objective output first, then response constraints in
    /// order, under every load case in `loads` (one factorisation per frequency).
    pub engine: FrfEngine,
    /// The probes of `engine`.
    pub probes: Vec<Probe>,
    /// The load cases of `engine`, by index into the baseline's `load_cases`.
    pub loads: Vec<usize>,
    /// Per probe, its load case's slot in `loads`.
    pub probe_load: Vec<usize>,
}

impl Assembled {
    /// Index into `engine`'s outputs of probe `probe` under its own load case.
    pub fn output_index(&self, probe: usize) -> usize {
        self.probe_load[probe] * self.probes.len() + probe
    }

    /// The load shape probe `probe` responds to.
    pub fn load_shape(&self, baseline: &super::Baseline, probe: usize) -> LoadShape {
        let case = &baseline.load_cases[self.loads[self.probe_load[probe]]];
        LoadShape::of(&self.model, &self.network, case)
    }
}

/// Evaluates designs of a design space.
#[derive(Clone, Debug)]
pub struct Evaluator<'a> {
    /// The design space.
    pub space: DesignSpace<'a>,
}

/// Value of a measure of probe `index` on `engine`, times `scale`.
pub fn measure_value(
    engine: &FrfEngine,
    index: usize,
    m: &Measure,
    scale: f64,
) -> Result<MeasureValue, SingularAt> {
    let mut v = measure_values(engine, &[(index, m, scale)])?;
    Ok(v.remove(0))
}

/// Values of several measures on one engine, each `(probe index, measure, scale)`, in order.
/// Peak measures over the same band share one scan (one solve per frequency serves them all),
/// which gives exactly the values [`measure_value`] gives one by one.
pub fn measure_values(
    engine: &FrfEngine,
    wanted: &[(usize, &Measure, f64)],
) -> Result<Vec<MeasureValue>, SingularAt> {
    // The peak measures grouped by band, each group one scan; the groups' scans are
    // independent, so they run side by side (a warm-started chain of SLP steps, such as the
    // ε-front's, then uses a core the rest of the job leaves idle).
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut grouped = vec![false; wanted.len()];
    for (i, (_, m, _)) in wanted.iter().enumerate() {
        if m.kind != MeasureKind::Peak || grouped[i] {
            continue;
        }
        let group: Vec<usize> = (i..wanted.len())
            .filter(|&j| wanted[j].1.kind == MeasureKind::Peak && wanted[j].1.band_hz == m.band_hz)
            .collect();
        for &j in &group {
            grouped[j] = true;
        }
        groups.push(group);
    }
    let scans: Vec<Result<Vec<Vec<Peak>>, SingularAt>> = groups
        .par_iter()
        .map(|group| {
            let indices: Vec<usize> = group.iter().map(|&j| wanted[j].0).collect();
            let (lo, hi) = wanted[group[0]].1.band_hz;
            refined_peaks_of(engine, &indices, lo, hi)
        })
        .collect();
    let mut peaks: Vec<Option<Vec<Peak>>> = vec![None; wanted.len()];
    for (group, scan) in groups.iter().zip(scans) {
        for (&j, p) in group.iter().zip(scan?) {
            peaks[j] = Some(p);
        }
    }
    wanted
        .iter()
        .zip(peaks)
        .map(|(&(index, m, scale), p)| measure_from(engine, index, m, scale, p))
        .collect()
}

/// A measure's value, given the refined peaks of a peak measure.
fn measure_from(
    engine: &FrfEngine,
    index: usize,
    m: &Measure,
    scale: f64,
    peaks: Option<Vec<Peak>>,
) -> Result<MeasureValue, SingularAt> {
    let (lo, hi) = m.band_hz;
    let norm = if m.normalise_static {
        let mut ws = engine.workspace();
        engine.output(0.0, index, &mut ws)?.norm()
    } else {
        1.0
    };
    let s = scale / norm;
    let mut ws = engine.workspace();
    match m.kind {
        MeasureKind::Peak => {
            let mut points: Vec<(f64, f64)> = Vec::new();
            for f in [lo, hi] {
                points.push((f, engine.output(f, index, &mut ws)?.norm() * s));
            }
            let peaks = match peaks {
                Some(p) => p,
                None => refined_peaks_of(engine, &[index], lo, hi)?.remove(0),
            };
            for p in peaks {
                points.push((p.frequency_hz, p.magnitude * s));
            }
            let (at_hz, value) = points
                .iter()
                .copied()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((lo, 0.0));
            points.retain(|p| p.1 >= ACTIVE_FRACTION * value);
            points.sort_by(|a, b| b.1.total_cmp(&a.1));
            // Only a maximum on an edge is followed outward: interior ones cost nothing.
            let side = if at_hz == lo {
                Some(Side::Lower)
            } else if at_hz == hi {
                Some(Side::Upper)
            } else {
                None
            };
            let edge = match side {
                Some(side) => edge_limit(engine, index, at_hz, side)?.map(|e| e.scaled(s)),
                None => None,
            };
            Ok(MeasureValue {
                value,
                at_hz,
                points,
                edge,
            })
        }
        // A weighted r.m.s. always carries a road (validation) and is evaluated by
        // `road_measure`; here it would reduce to the plain band r.m.s.
        MeasureKind::Rms | MeasureKind::WeightedRms => {
            let n = RMS_POINTS;
            let h = (hi - lo) / (n - 1) as f64;
            let mut points = Vec::with_capacity(n);
            let mut integral = 0.0;
            for i in 0..n {
                let f = lo + h * i as f64;
                let a = engine.output(f, index, &mut ws)?.norm() * s;
                let w = if i == 0 || i == n - 1 {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                integral += w * a * a;
                points.push((f, a));
            }
            let value = (integral * h / 3.0 / (hi - lo)).sqrt();
            Ok(MeasureValue {
                value,
                at_hz: f64::NAN,
                points,
                edge: None,
            })
        }
    }
}

/// A scalar constraint's value (decoupled estimates of `network` under `case`); `None` for a
/// response constraint.
fn scalar_constraint(
    decoupled_estimates: &[DecoupledEstimate],
    network: &Network,
    case: &DampingCase,
    kind: &ConstraintKind,
) -> Option<ConstraintValue> {
    Some(match kind {
        ConstraintKind::DampingFactor { estimate, min, max } => {
            let eta = decoupled(network, case, &decoupled_estimates[*estimate]).damping_factor;
            let below = min.map_or(f64::NEG_INFINITY, |m| (m - eta) / m);
            let above = max.map_or(f64::NEG_INFINITY, |m| (eta - m) / m);
            let margin = min
                .map_or(f64::INFINITY, |m| eta - m)
                .min(max.map_or(f64::INFINITY, |m| m - eta));
            ConstraintValue {
                value: eta,
                normalised: below.max(above),
                margin,
                response: None,
            }
        }
        ConstraintKind::Isolation {
            estimate,
            idle_hz,
            ratio,
        } => {
            let f = decoupled(network, case, &decoupled_estimates[*estimate]).frequency_hz;
            let limit = ratio * idle_hz;
            ConstraintValue {
                value: f,
                normalised: f / limit - 1.0,
                margin: limit - f,
                response: None,
            }
        }
        ConstraintKind::Response { .. } => return None,
    })
}

impl<'a> Evaluator<'a> {
    /// An evaluator over `space`.
    pub fn new(space: DesignSpace<'a>) -> Self {
        Evaluator { space }
    }

    /// Assemble the model and FRF engine at physical values `x`.
    pub fn assemble(&self, x: &[f64]) -> Assembled {
        self.assemble_with(x, &[])
    }

    /// [`Self::assemble`] with the outputs of `extra` measures as further probes, after the
    /// objective's and the response constraints'.
    fn assemble_with(&self, x: &[f64], extra: &[Measure]) -> Assembled {
        let study = self.space.baseline;
        let problem = self.space.problem;
        let (network, case) = self.space.apply(x);
        let model = Model::assemble(&network);
        let om = &problem.objective.measure;
        let mut probes = vec![study.outputs[om.output].clone()];
        let mut load_of = vec![om.load_case];
        for c in &problem.constraints {
            if let ConstraintKind::Response {
                probe, load_case, ..
            } = &c.kind
            {
                probes.push(probe.clone());
                load_of.push(*load_case);
            }
        }
        probes.extend(extra.iter().map(|m| study.outputs[m.output].clone()));
        load_of.extend(extra.iter().map(|m| m.load_case));
        let mut loads: Vec<usize> = load_of.clone();
        loads.sort_unstable();
        loads.dedup();
        let probe_load = load_of
            .iter()
            .map(|l| loads.iter().position(|m| m == l).unwrap_or(0))
            .collect();
        let shapes: Vec<LoadShape> = loads
            .iter()
            .map(|&l| LoadShape::of(&model, &network, &study.load_cases[l]))
            .collect();
        let engine = FrfEngine::with_loads(&model, &network, &case, &shapes, &probes);
        Assembled {
            network,
            case,
            model,
            engine,
            probes,
            loads,
            probe_load,
        }
    }

    /// Objective and constraints at physical values `x`.
    pub fn evaluate(&self, x: &[f64]) -> Result<Evaluation, SingularAt> {
        Ok(self.evaluate_with(x, &[])?.0)
    }

    /// Objective and constraints at `x`, and the values of `extra` measures (Pareto
    /// objectives) under the design case, from one assembly and one set of scans.
    pub fn evaluate_with(
        &self,
        x: &[f64],
        extra: &[Measure],
    ) -> Result<(Evaluation, Vec<MeasureValue>), SingularAt> {
        let a = self.assemble_with(x, extra);
        let problem = self.space.problem;
        let load_cases = self.space.baseline.load_cases;
        let responses: Vec<(Measure, f64, f64)> = problem
            .constraints
            .iter()
            .filter_map(|c| match &c.kind {
                ConstraintKind::Response {
                    factor,
                    band_hz,
                    measure,
                    limit,
                    load_case,
                    ..
                } => Some((
                    Measure {
                        output: 0,
                        kind: *measure,
                        band_hz: *band_hz,
                        normalise_static: false,
                        weighting: crate::analysis::comfort::weighting::Weighting::Wk,
                        road: None,
                        load_case: *load_case,
                    },
                    load_cases[*load_case].force.abs() * factor,
                    *limit,
                )),
                _ => None,
            })
            .collect();
        // Probe k of the engine is measure k here: the objective, the response constraints,
        // then the extra measures.
        let mut all: Vec<(&Measure, f64)> = vec![(&problem.objective.measure, 1.0)];
        all.extend(responses.iter().map(|(m, scale, _)| (m, *scale)));
        all.extend(extra.iter().map(|m| (m, 1.0)));
        let plain: Vec<(usize, &Measure, f64)> = all
            .iter()
            .enumerate()
            .filter(|(_, (m, _))| m.road.is_none())
            .map(|(k, (m, scale))| (a.output_index(k), *m, *scale))
            .collect();
        let mut computed = measure_values(&a.engine, &plain)?.into_iter();
        let mut values = Vec::with_capacity(all.len());
        for (m, _) in &all {
            values.push(match &m.road {
                // The road-ride r.m.s. sums the tyres' load cases: its own engines.
                Some(road) => road_measure(
                    &a.network,
                    &a.case,
                    &a.model,
                    &self.space.baseline.outputs[m.output],
                    m,
                    road,
                )?,
                None => computed.next().expect("one value per road-free measure"),
            });
        }
        let extras = values.split_off(1 + responses.len());
        let mut responses_v = values
            .split_off(1)
            .into_iter()
            .zip(responses.iter().map(|r| r.2));
        let objective = values.remove(0);
        let mut constraints = Vec::with_capacity(problem.constraints.len());
        for c in &problem.constraints {
            let decoupled = self.space.baseline.decoupled;
            constraints.push(
                match scalar_constraint(decoupled, &a.network, &a.case, &c.kind) {
                    Some(v) => v,
                    None => {
                        let (v, limit) = responses_v
                            .next()
                            .expect("one value per response constraint");
                        ConstraintValue {
                            value: v.value,
                            normalised: v.value / limit - 1.0,
                            margin: limit - v.value,
                            response: Some(v),
                        }
                    }
                },
            );
        }
        Ok((
            Evaluation {
                x: x.to_vec(),
                objective,
                constraints,
            },
            extras,
        ))
    }

    /// Constraint `index`'s value at `x` when it is a scalar one (a decoupled estimate: no
    /// frequency response involved), else `None`.
    pub fn scalar_constraint_at(&self, x: &[f64], index: usize) -> Option<ConstraintValue> {
        let kind = &self.space.problem.constraints.get(index)?.kind;
        if let ConstraintKind::Response { .. } = kind {
            return None;
        }
        let (network, case) = self.space.apply(x);
        scalar_constraint(self.space.baseline.decoupled, &network, &case, kind)
    }

    /// Value of another measure (a Pareto objective) at `x`, under the design case.
    pub fn measure(&self, x: &[f64], m: &Measure) -> Result<MeasureValue, SingularAt> {
        let study = self.space.baseline;
        let (network, case) = self.space.apply(x);
        let model = Model::assemble(&network);
        if let Some(road) = &m.road {
            return road_measure(&network, &case, &model, &study.outputs[m.output], m, road);
        }
        let load = LoadShape::of(&model, &network, &study.load_cases[m.load_case]);
        let engine = FrfEngine::with_loads(
            &model,
            &network,
            &case,
            &[load],
            &study.outputs[m.output..=m.output],
        );
        measure_value(&engine, 0, m, 1.0)
    }
}

/// Resolve every relative limit of `problem` (`limit_relative_to_as_built`, `…_db`): its
/// constraint's value at the as-built design ([`DesignSpace::as_built`]: the variables'
/// `as_built` values, else the design case's own) times its ratio. One evaluation, done once
/// when the study is read, so every run, sweep and report sees the same limits.
pub fn resolve_relative_limits(
    baseline: super::Baseline,
    problem: &mut super::problem::Problem,
) -> Result<(), SingularAt> {
    use super::problem::LimitBasis;
    let relative = |k: &ConstraintKind| {
        matches!(
            k,
            ConstraintKind::Response {
                basis: LimitBasis::RelativeToAsBuilt { .. },
                ..
            }
        )
    };
    if !problem.constraints.iter().any(|c| relative(&c.kind)) {
        return Ok(());
    }
    let values: Vec<f64> = {
        let ev = Evaluator::new(DesignSpace::new(baseline, problem));
        let e = ev.evaluate(&ev.space.as_built())?;
        e.constraints.iter().map(|c| c.value).collect()
    };
    for (c, v) in problem.constraints.iter_mut().zip(values) {
        if let ConstraintKind::Response {
            limit,
            basis:
                LimitBasis::RelativeToAsBuilt {
                    ratio,
                    as_built_value,
                    ..
                },
            ..
        } = &mut c.kind
        {
            *as_built_value = v;
            *limit = *ratio * v;
        }
    }
    Ok(())
}

/// Frequency points of the road-ride integral, log-spaced over the band.
pub const ROAD_POINTS: usize = 600;

/// ISO 2631-1 weighted r.m.s. of `probe` on an ISO 8608 road: each tyre pushes the road
/// displacement into its axle through (k + iωc), the later tyres delayed by wheelbase/speed,
/// so H_road(f) = Σ_j H_j(f)·(k_j + iωc_j)·e^(−iωτ_j) with H_j the response per unit force at
/// tyre j's axle; S_road(f) = Gd(f/v)/v with Gd(n) = Gd(n0)(n/n0)⁻² (one-sided).
pub fn road_measure(
    network: &Network,
    case: &DampingCase,
    model: &Model,
    probe: &Probe,
    m: &Measure,
    road: &RoadInput,
) -> Result<MeasureValue, SingularAt> {
    use nalgebra::Complex;
    let (lo, hi) = m.band_hz;
    let lo = if lo > 0.0 { lo } else { hi * 1e-3 };
    let freqs: Vec<f64> = (0..ROAD_POINTS)
        .map(|i| lo * (hi / lo).powf(i as f64 / (ROAD_POINTS - 1) as f64))
        .collect();
    let mut total = vec![Complex::new(0.0, 0.0); freqs.len()];
    for &(tyre, delay) in &road.tyres {
        let conn = &network.connectors[tyre];
        let load = model.unit_load_vector(network, conn.a);
        let engine = FrfEngine::new(model, network, case, &load, std::slice::from_ref(probe));
        let mut ws = engine.workspace();
        for (t, &f) in total.iter_mut().zip(&freqs) {
            let w = 2.0 * std::f64::consts::PI * f;
            let input = Complex::new(conn.stiffness, w * case.rates[tyre].at(f))
                * Complex::from_polar(1.0, -w * delay);
            *t += engine.output(f, 0, &mut ws)? * input;
        }
    }
    let magnitude: Vec<f64> = total.iter().map(|h| h.norm()).collect();
    let psd: Vec<f64> = freqs
        .iter()
        .map(|&f| {
            let n = f / road.speed;
            road.gd_n0 * (n / road.n0).powi(-2) / road.speed
        })
        .collect();
    let value = crate::analysis::comfort::iso2631::weighted_rms_from_psd(
        &freqs,
        &magnitude,
        &psd,
        m.weighting,
    )
    .unwrap_or(f64::NAN);
    Ok(MeasureValue {
        value,
        at_hz: f64::NAN,
        points: vec![(f64::NAN, value)],
        edge: None,
    })
}
