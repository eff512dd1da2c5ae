//! From the file as written ([`schema`]) to a [`Study`]: every name resolved, every number
//! range-checked, errors located. This file runs the parts in order; the checks live in
//! [`super::validator`], the network in [`super::validate_network`] and
//! [`super::validate_bodies`], the estimates in [`super::validate_estimates`], the shake
//! sections in [`super::validate_shake`], `[simulation]` in [`super::simulation`].
//!
//! Neighbours: uses `model`, `study::error`, `study::grid`, `study::optimisation`,
//! `study::schema`, `study::simulation`, `study::unsimulatable`, `study::validator`.

use std::path::Path;

use toml::Spanned;

use super::error::Locator;
use super::grid::{check_band, check_points, FrequencyGrid, MAX_FREQUENCY_HZ, MAX_GRID_POINTS};
use super::schema::{self, StudyFile};
use super::validator::{span, Result, Validator};
use super::{Seed, Study};
use crate::model::{DampingCase, Network};

pub(super) fn parse(path: &Path, src: &str) -> Result<Study> {
    let loc = Locator { path, src };
    if let Some(at) = super::powertrain::powertrain_table(src) {
        return Err(loc.invalid(
            at,
            "powertrain",
            "this is a powertrain study (it has a [powertrain] table), which the pitch-plane \
             jobs (modes, summary, frf, mounts, simulate) do not read; expected a pitch-plane \
             study, or run `optimise powertrain` on this file (its modes, frequencies and \
             kinetic-energy shares, are ked.csv there)",
        ));
    }
    let file: StudyFile = toml::from_str(src).map_err(|e| loc.syntax(&e))?;
    super::duplicates::refuse_duplicates(&loc)?;
    Validator { loc: &loc, file }.run()
}

impl Validator<'_> {
    fn run(self) -> Result<Study> {
        let units = self.file.study.units;
        let bodies = self.bodies()?;
        let mut network = Network {
            bodies,
            connectors: Vec::new(),
        };
        network.connectors = self.connectors(&network)?;
        let cases = self.cases(&network)?;
        let load = self.load(&network)?;
        let load_cases = self.load_cases(&network, &load)?;
        let outputs = self.outputs(&network)?;
        self.road_relative_outputs(&network, &load_cases, &outputs)?;
        let grid = self.grid()?;
        self.load_amplitudes(&load_cases, &grid.frequencies())?;
        let summary_case = self.summary_case(&cases)?;
        let decoupled = self.decoupled(&network)?;
        let bounce_pitch = self.bounce_pitch(&network)?;
        let shake = self.shake_sections(&network, &cases, &outputs)?;
        let seeds = self
            .file
            .seeds
            .iter()
            .enumerate()
            .map(|(i, s)| {
                self.seed_value(&s.value, &format!("seeds[{i}].value"))?;
                Ok(Seed {
                    quantity: s.quantity.get_ref().clone(),
                    value: *s.value.get_ref(),
                    source: s.source.clone(),
                    note: s.note.clone(),
                    location: self.loc.line_column(span(&s.quantity).start),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let ctx = super::optimisation::Context {
            loc: self.loc,
            units,
            network: &network,
            outputs: &outputs,
            load_cases: &load_cases,
            cases: &cases,
            decoupled: &decoupled,
            summary_case,
        };
        let derived = ctx.derived(&self.file.derived)?;
        let den_hartog = self
            .file
            .den_hartog
            .as_ref()
            .map(|d| ctx.den_hartog(d))
            .transpose()?;
        let optimisation = ctx.validate(&super::optimisation::RawOptimisation {
            variables: &self.file.variables,
            objective: self.file.objective.as_ref(),
            constraints: &self.file.constraints,
            method: self.file.method.as_ref(),
            carpets: &self.file.carpet,
            pareto: self.file.pareto.as_ref(),
            robust: self.file.robust.as_ref(),
        })?;
        let output_spans: Vec<_> = self.file.outputs.iter().map(|o| span(&o.name)).collect();
        let (simulation, unsimulatable) = match &self.file.simulation {
            Some(spec) => {
                let ctx = super::simulation::Context {
                    loc: self.loc,
                    units,
                    network: &network,
                    cases: &cases,
                };
                let refused =
                    super::unsimulatable::unsimulatable(&super::unsimulatable::Simulated {
                        loc: self.loc,
                        network: &network,
                        cases: &cases,
                        outputs: &outputs,
                        output_spans: &output_spans,
                        case: spec.case.as_ref(),
                    });
                (Some(ctx.run(spec)?), refused)
            }
            None => (None, Default::default()),
        };
        self.restrained(&network)?;
        let mut study = Study {
            path: self.loc.path.to_path_buf(),
            name: self.file.study.name.clone(),
            description: self.file.study.description.clone(),
            notes: self.file.study.notes.clone(),
            units,
            network,
            cases,
            load,
            load_cases,
            outputs,
            grid,
            summary_case,
            decoupled,
            bounce_pitch,
            seeds,
            optimisation,
            derived,
            den_hartog,
            shake,
            rigid_counterpart: self.rigid_counterpart()?,
            as_built_label: self.as_built_label()?,
            simulation,
            unsimulatable,
        };
        super::optimisation::resolve_limits(self.loc, &self.file.constraints, &mut study)?;
        let bands = super::optimisation::band_peaks::BandKeys {
            objective: self.file.objective.as_ref(),
            pareto: (self.file.pareto.as_ref()).map(|p| (p.first.get_ref(), p.second.get_ref())),
        };
        super::optimisation::band_peaks::check(self.loc, &bands, &study)?;
        Ok(study)
    }

    fn grid(&self) -> Result<FrequencyGrid> {
        let Some(f) = &self.file.frequency else {
            return Ok(FrequencyGrid::Thesis);
        };
        let ranged = f.start_hz.is_some() || f.stop_hz.is_some() || f.points.is_some();
        if let Some(g) = &f.grid {
            if g.get_ref() != "thesis" {
                return self.err(
                    span(g),
                    "frequency.grid",
                    format!("unknown grid `{}`: expected \"thesis\"", g.get_ref()),
                );
            }
            if ranged || f.values_hz.is_some() {
                return self.err(
                    span(g),
                    "frequency",
                    "give `grid`, or start_hz/stop_hz/points, or values_hz: only one",
                );
            }
            return Ok(FrequencyGrid::Thesis);
        }
        if let Some(v) = &f.values_hz {
            if ranged {
                return self.err(
                    span(v),
                    "frequency",
                    "give values_hz or start_hz/stop_hz/points, not both",
                );
            }
            return self.listed_grid(v);
        }
        self.ranged_grid(f)
    }

    /// `values_hz = [...]`.
    fn listed_grid(&self, v: &Spanned<Vec<f64>>) -> Result<FrequencyGrid> {
        let vals = v.get_ref();
        if vals.is_empty() {
            return self.err(span(v), "frequency.values_hz", "empty list of frequencies");
        }
        for w in vals.windows(2) {
            if w[1] <= w[0] {
                return self.err(
                    span(v),
                    "frequency.values_hz",
                    format!(
                        "frequencies must ascend strictly, found {} then {}",
                        w[0], w[1]
                    ),
                );
            }
        }
        if vals.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return self.err(
                span(v),
                "frequency.values_hz",
                "frequencies must be finite and ≥ 0",
            );
        }
        if vals.len() > MAX_GRID_POINTS || vals[vals.len() - 1] > MAX_FREQUENCY_HZ {
            return self.err(
                span(v),
                "frequency.values_hz",
                format!(
                    "out of range: expected at most {MAX_GRID_POINTS} frequencies up to \
                     {MAX_FREQUENCY_HZ} Hz (the documented limits), found {} up to {} Hz",
                    vals.len(),
                    vals[vals.len() - 1]
                ),
            );
        }
        Ok(FrequencyGrid::Values(vals.clone()))
    }

    /// `start_hz`, `stop_hz`, `points` and `spacing`.
    fn ranged_grid(&self, f: &schema::FrequencySpec) -> Result<FrequencyGrid> {
        let (Some(start), Some(stop), Some(points)) = (&f.start_hz, &f.stop_hz, &f.points) else {
            let present = [
                f.start_hz.as_ref().map(span),
                f.stop_hz.as_ref().map(span),
                f.points.as_ref().map(span),
            ];
            return self.err(
                present
                    .into_iter()
                    .flatten()
                    .next()
                    .unwrap_or_else(|| self.loc.table_header("frequency")),
                "frequency",
                "expected `grid = \"thesis\"`, `values_hz = [...]`, or all of start_hz, stop_hz, points",
            );
        };
        let (lo, hi) = (*start.get_ref(), *stop.get_ref());
        if hi > MAX_FREQUENCY_HZ {
            check_band(lo, hi).or_else(|m| self.err(span(stop), "frequency.stop_hz", m))?;
        }
        check_band(lo, hi).or_else(|m| self.err(span(start), "frequency.start_hz", m))?;
        let n = usize::try_from(*points.get_ref()).unwrap_or(0);
        check_points(n).or_else(|m| self.err(span(points), "frequency.points", m))?;
        let spacing = f
            .spacing
            .as_ref()
            .map(|s| s.get_ref().as_str())
            .unwrap_or("linear");
        match spacing {
            "linear" => Ok(FrequencyGrid::Linear {
                start_hz: *start.get_ref(),
                stop_hz: *stop.get_ref(),
                points: n,
            }),
            "log" => {
                if *start.get_ref() <= 0.0 {
                    return self.err(
                        span(start),
                        "frequency.start_hz",
                        "a log grid needs start_hz > 0",
                    );
                }
                Ok(FrequencyGrid::Log {
                    start_hz: *start.get_ref(),
                    stop_hz: *stop.get_ref(),
                    points: n,
                })
            }
            other => self.err(
                f.spacing.as_ref().map(span).unwrap_or(0..0),
                "frequency.spacing",
                format!("unknown spacing `{other}`: expected \"linear\" or \"log\""),
            ),
        }
    }

    fn summary_case(&self, cases: &[DampingCase]) -> Result<usize> {
        let Some(name) = self
            .file
            .summary
            .as_ref()
            .and_then(|s| s.damping_case.as_ref())
        else {
            return Ok(0);
        };
        self.loc.case(cases, name, "summary.damping_case")
    }
}
