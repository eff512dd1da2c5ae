//! Validation of the 'shake' parts of a study (thesis A.2.6, A.4, Tables 5.1 and 5.2): the
//! rigid counterpart and the summary sections `[[frequency_shift]]`, `[[absorber]]`,
//! `[[dynamic_stiffness_fit]]`, `[[mode_table]]` and `[mobility_reduction]`. Built on
//! [`super::validator`]; flexible bodies are [`super::validate_bodies`]'.

use std::collections::HashSet;
use std::path::Path;

use toml::Spanned;

use super::schema;
use super::shake_sections::{
    Absorber, FrequencyShift, MobilityReduction, ModeRow, ReductionRow, ShakeSections, StiffnessFit,
};
use super::validator::{span, Result, Validator};
use super::Study;
use crate::analysis::shake::ReductionBand;
use crate::model::{DampingCase, Model, Network, Probe};

impl Validator<'_> {
    /// `[study] rigid_counterpart`: another study file, relative to this one, loaded whole.
    pub(super) fn rigid_counterpart(&self) -> Result<Option<Box<Study>>> {
        let Some(rc) = &self.file.study.rigid_counterpart else {
            return Ok(None);
        };
        let key = "study.rigid_counterpart";
        let dir = self.loc.path.parent().unwrap_or(Path::new("."));
        let path = dir.join(rc.get_ref());
        if path == self.loc.path {
            return self.err(span(rc), key, "a study cannot be its own rigid counterpart");
        }
        let other = match Study::load(&path) {
            Ok(s) => s,
            Err(e) => {
                return self.err(
                    span(rc),
                    key,
                    format!("the rigid counterpart does not load: {e}"),
                )
            }
        };
        if other.rigid_counterpart.is_some() {
            return self.err(
                span(rc),
                key,
                format!(
                    "`{}` names a rigid counterpart of its own; name one without",
                    path.display()
                ),
            );
        }
        Ok(Some(Box::new(other)))
    }

    /// The shake summary sections.
    pub(super) fn shake_sections(
        &self,
        net: &Network,
        cases: &[DampingCase],
        outputs: &[Probe],
    ) -> Result<ShakeSections> {
        let model = Model::assemble(net);
        let mut seen = HashSet::new();
        let mut out = ShakeSections::default();
        for (i, f) in self.file.frequency_shift.iter().enumerate() {
            let name = self.identifier(&f.name, &format!("frequency_shift[{i}].name"))?;
            self.unique(&mut seen, &f.name, &format!("frequency_shift[{i}].name"))?;
            let key = format!("frequency_shift.{name}");
            let rigid_hz = self.positive(&f.rigid_hz, &format!("{key}.rigid_hz"), "frequency")?;
            let measured_hz =
                self.positive(&f.measured_hz, &format!("{key}.measured_hz"), "frequency")?;
            if measured_hz <= rigid_hz {
                return self.err(span(&f.measured_hz), &format!("{key}.measured_hz"), format!("a foundation of finite mass raises the frequency: expected measured_hz > rigid_hz = {rigid_hz}"));
            }
            out.frequency_shifts.push(FrequencyShift {
                name,
                mass: self.positive(&f.mass, &format!("{key}.mass"), "mass")?,
                rigid_hz,
                measured_hz,
                source: f.source.clone(),
            });
        }
        for (i, a) in self.file.absorber.iter().enumerate() {
            let name = self.identifier(&a.name, &format!("absorber[{i}].name"))?;
            self.unique(&mut seen, &a.name, &format!("absorber[{i}].name"))?;
            let key = format!("absorber.{name}");
            out.absorbers.push(Absorber {
                name,
                absorber_mass: self.positive(
                    &a.absorber_mass,
                    &format!("{key}.absorber_mass"),
                    "mass",
                )?,
                main_mass: self.positive(&a.main_mass, &format!("{key}.main_mass"), "mass")?,
                main_hz: self.positive(&a.main_hz, &format!("{key}.main_hz"), "frequency")?,
                source: a.source.clone(),
            });
        }
        for (i, s) in self.file.dynamic_stiffness_fit.iter().enumerate() {
            let name = self.identifier(&s.name, &format!("dynamic_stiffness_fit[{i}].name"))?;
            self.unique(
                &mut seen,
                &s.name,
                &format!("dynamic_stiffness_fit[{i}].name"),
            )?;
            let key = format!("dynamic_stiffness_fit.{name}");
            if s.connectors.get_ref().is_empty() {
                return self.err(
                    span(&s.connectors),
                    &format!("{key}.connectors"),
                    "list at least one connector",
                );
            }
            let connectors = s
                .connectors
                .get_ref()
                .iter()
                .map(|c| {
                    self.connector_ref(net, c, &format!("{key}.connectors"))
                        .map(|_| c.get_ref().clone())
                })
                .collect::<Result<Vec<_>>>()?;
            self.dof_ref(&model, &s.dof, &format!("{key}.dof"))?;
            let tkey = format!("{key}.target_hz");
            let target_hz = self.positive(&s.target_hz, &tkey, "frequency")?;
            // A target no ratio reaches is the input's fault: said here, at its key, rather
            // than as a job that could not reach its goal (exit 3) with nothing written.
            crate::analysis::shake::fit_dynamic_ratio(net, &connectors, s.dof.get_ref(), target_hz)
                .or_else(|e| self.err(span(&s.target_hz), &tkey, e.to_string()))?;
            out.stiffness_fits.push(StiffnessFit {
                name,
                connectors,
                dof: s.dof.get_ref().clone(),
                target_hz,
                source: s.source.clone(),
            });
        }
        for (i, r) in self.file.mode_table.iter().enumerate() {
            let key = format!("mode_table[{i}].dofs");
            for d in r.dofs.get_ref() {
                self.dof_ref(&model, d, &key)?;
            }
            out.mode_table.push(ModeRow {
                mode: r.mode.clone(),
                dofs: r
                    .dofs
                    .get_ref()
                    .iter()
                    .map(|d| d.get_ref().clone())
                    .collect(),
                experimental: r.experimental.clone(),
                decoupled: r.decoupled.clone(),
                coupled: r.coupled.clone(),
                damped_coupled: r.damped_coupled.clone(),
            });
        }
        if let Some(m) = &self.file.mobility_reduction {
            out.mobility_reduction = Some(self.mobility_reduction(m, &model, cases, outputs)?);
        }
        Ok(out)
    }

    fn dof_ref(&self, model: &Model, d: &Spanned<String>, key: &str) -> Result<()> {
        if model.dof_index(d.get_ref()).is_none() {
            let names: Vec<String> = model.dofs.iter().map(|d| format!("`{}`", d.name)).collect();
            return self.err(
                span(d),
                key,
                format!(
                    "unknown DOF `{}`; the model's DOFs are {}",
                    d.get_ref(),
                    names.join(", ")
                ),
            );
        }
        Ok(())
    }

    fn mobility_reduction(
        &self,
        m: &schema::MobilityReductionSpec,
        model: &Model,
        cases: &[DampingCase],
        outputs: &[Probe],
    ) -> Result<MobilityReduction> {
        let key = "mobility_reduction";
        self.loc
            .output(outputs, &m.output, &format!("{key}.output"))?;
        for (k, c) in [("from_case", &m.from_case), ("to_case", &m.to_case)] {
            self.loc.case(cases, c, &format!("{key}.{k}"))?;
        }
        let mut rows = Vec::new();
        for (i, r) in m.rows.iter().enumerate() {
            let rkey = format!("{key}.rows[{i}]");
            let band = match (&r.band_hz, &r.dof) {
                (Some(b), None) => {
                    if let Some(rb) = &r.relative_band {
                        return self.err(
                            span(rb),
                            &format!("{rkey}.relative_band"),
                            "relative_band goes with `dof`, not `band_hz`",
                        );
                    }
                    let v = b.get_ref();
                    if !v.lo.is_finite() || !v.hi.is_finite() || v.lo <= 0.0 || v.hi <= v.lo {
                        return self.err(
                            span(b),
                            &format!("{rkey}.band_hz"),
                            format!(
                                "expected [lo, hi] with 0 < lo < hi, found [{}, {}]",
                                v.lo, v.hi
                            ),
                        );
                    }
                    ReductionBand::Fixed(v.lo, v.hi)
                }
                (None, Some(d)) => {
                    self.dof_ref(model, d, &format!("{rkey}.dof"))?;
                    let relative = match &r.relative_band {
                        Some(rb) => {
                            let v = self.positive(
                                rb,
                                &format!("{rkey}.relative_band"),
                                "relative band",
                            )?;
                            if v >= 1.0 {
                                return self.err(
                                    span(rb),
                                    &format!("{rkey}.relative_band"),
                                    format!("expected a fraction below 1, found {v}"),
                                );
                            }
                            v
                        }
                        None => 0.1,
                    };
                    ReductionBand::AroundMode {
                        dof: d.get_ref().clone(),
                        relative,
                    }
                }
                _ => {
                    return self.err(
                        span(&r.mode),
                        &rkey,
                        format!(
                            "row `{}`: give `band_hz = [lo, hi]` or `dof`, exactly one",
                            r.mode.get_ref()
                        ),
                    )
                }
            };
            rows.push(ReductionRow {
                mode: r.mode.get_ref().clone(),
                band,
                theoretical: r.theoretical.clone(),
                experimental: r.experimental.clone(),
            });
        }
        Ok(MobilityReduction {
            output: m.output.get_ref().clone(),
            from_case: m.from_case.get_ref().clone(),
            to_case: m.to_case.get_ref().clone(),
            rows,
        })
    }
}
