//! Validation of the flexible-body and 'shake' parts of a study (thesis §5.2, §8.1, A.2.6,
//! A.4): beam and modal bodies, and the summary sections `[[frequency_shift]]`,
//! `[[absorber]]`, `[[dynamic_stiffness_fit]]`, `[[mode_table]]` and `[mobility_reduction]`.

use std::collections::HashSet;
use std::path::Path;

use toml::Spanned;

use super::schema::{self, Parallel, ShapeSpec};
use super::shake_sections::{
    Absorber, FrequencyShift, MobilityReduction, ModeRow, ReductionRow, ShakeSections, StiffnessFit,
};
use super::validate::{span, Result, Validator};
use super::Study;
use crate::analysis::shake::ReductionBand;
use crate::model::flexible::free_free_beta;
use crate::model::{
    Beam, BeamElement, BendingMode, BodyKind, DampingCase, FlexibleBody, MassForm, ModalBody,
    ModeShape, Model, Network, Probe,
};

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

    /// Refuse beam and modal keys on a rigid or point body.
    pub(super) fn no_flexible_keys(&self, b: &schema::BodySpec, key: &str) -> Result<()> {
        self.no_beam_keys(b, key)?;
        if let Some(m) = b.modes.first() {
            return self.err(
                span(&m.frequency_hz),
                &format!("{key}.modes"),
                "only a kind = \"modal\" body has bending modes",
            );
        }
        Ok(())
    }

    fn no_beam_keys(&self, b: &schema::BodySpec, key: &str) -> Result<()> {
        let beam_keys = [
            ("stations", b.stations.as_ref().map(span)),
            ("mass_per_length", b.mass_per_length.as_ref().map(span)),
            ("bending_stiffness", b.bending_stiffness.as_ref().map(span)),
            ("node_masses", b.node_masses.as_ref().map(span)),
            ("node_inertias", b.node_inertias.as_ref().map(span)),
            ("mass_matrix", b.mass_matrix.as_ref().map(span)),
        ];
        for (k, s) in beam_keys {
            if let Some(s) = s {
                return self.err(
                    s,
                    &format!("{key}.{k}"),
                    "only a kind = \"beam\" body has this key",
                );
            }
        }
        Ok(())
    }

    /// One element value per element from one value, one per element, or one per station
    /// (then each element takes the mean of its ends).
    fn per_element(
        &self,
        v: &Spanned<Parallel>,
        nodes: usize,
        key: &str,
        what: &str,
    ) -> Result<Vec<f64>> {
        self.parallel_positive(v, key, what)?;
        let p = &v.get_ref().parts;
        match p.len() {
            1 => Ok(vec![p[0]; nodes - 1]),
            n if n == nodes - 1 => Ok(p.clone()),
            n if n == nodes => Ok(p.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()),
            n => self.err(
                span(v),
                key,
                format!(
                    "expected 1 value (uniform), {} (one per element) or {nodes} (one per station), found {n}",
                    nodes - 1
                ),
            ),
        }
    }

    fn parallel_positive(&self, v: &Spanned<Parallel>, key: &str, what: &str) -> Result<()> {
        for &p in &v.get_ref().parts {
            if !p.is_finite() || p <= 0.0 {
                return self.err(
                    span(v),
                    key,
                    format!("expected positive finite {what}, found {p}"),
                );
            }
        }
        Ok(())
    }

    fn node_table(
        &self,
        v: Option<&Spanned<Vec<f64>>>,
        nodes: usize,
        key: &str,
    ) -> Result<Vec<f64>> {
        let Some(v) = v else {
            return Ok(vec![0.0; nodes]);
        };
        if v.get_ref().len() != nodes {
            return self.err(
                span(v),
                key,
                format!(
                    "expected one value per station ({nodes}), found {}",
                    v.get_ref().len()
                ),
            );
        }
        for &x in v.get_ref() {
            self.non_negative(x, span(v), key, "value")?;
        }
        Ok(v.get_ref().clone())
    }

    /// A `kind = "beam"` body.
    pub(super) fn beam_body(&self, b: &schema::BodySpec, key: &str) -> Result<BodyKind> {
        for (k, s) in [
            ("mass", b.mass.as_ref().map(span)),
            ("weight", b.weight.as_ref().map(span)),
            ("inertia", b.inertia.as_ref().map(span)),
        ] {
            if let Some(s) = s {
                return self.err(
                    s,
                    &format!("{key}.{k}"),
                    "a beam's mass and inertia follow from mass_per_length, node_masses and node_inertias",
                );
            }
        }
        if let Some(m) = b.modes.first() {
            return self.err(
                span(&m.frequency_hz),
                &format!("{key}.modes"),
                "a beam's modes follow from its elements; use kind = \"modal\" to give modes",
            );
        }
        let Some(st) = &b.stations else {
            return self.err(
                span(&b.name),
                key,
                "missing field `stations` (node stations, ascending)",
            );
        };
        let stations = st.get_ref().clone();
        if stations.len() < 2 {
            return self.err(
                span(st),
                &format!("{key}.stations"),
                "a beam needs at least 2 stations",
            );
        }
        if stations.iter().any(|x| !x.is_finite()) || stations.windows(2).any(|w| w[1] <= w[0]) {
            return self.err(
                span(st),
                &format!("{key}.stations"),
                "stations must be finite and strictly ascending",
            );
        }
        let n = stations.len();
        let (Some(mu), Some(ei)) = (&b.mass_per_length, &b.bending_stiffness) else {
            return self.err(
                span(&b.name),
                key,
                "a beam needs `mass_per_length` and `bending_stiffness`",
            );
        };
        let units = self.file.study.units;
        let mu = self.per_element(
            mu,
            n,
            &format!("{key}.mass_per_length"),
            &format!("mass per length in {}/{}", units.mass(), units.length()),
        )?;
        let ei = self.per_element(
            ei,
            n,
            &format!("{key}.bending_stiffness"),
            &format!(
                "bending stiffness EI in {}·{}²",
                units.force(),
                units.length()
            ),
        )?;
        let mass_form = match b
            .mass_matrix
            .as_ref()
            .map(|m| (m.get_ref().as_str(), span(m)))
        {
            None | Some(("consistent", _)) => MassForm::Consistent,
            Some(("lumped", _)) => MassForm::Lumped,
            Some((other, s)) => {
                return self.err(
                    s,
                    &format!("{key}.mass_matrix"),
                    format!("unknown mass matrix `{other}`: expected \"consistent\" or \"lumped\""),
                )
            }
        };
        let beam = Beam {
            stations,
            elements: mu
                .iter()
                .zip(&ei)
                .map(|(&mass_per_length, &bending_stiffness)| BeamElement {
                    mass_per_length,
                    bending_stiffness,
                })
                .collect(),
            node_masses: self.node_table(
                b.node_masses.as_ref(),
                n,
                &format!("{key}.node_masses"),
            )?,
            node_inertias: self.node_table(
                b.node_inertias.as_ref(),
                n,
                &format!("{key}.node_inertias"),
            )?,
            mass_form,
        };
        Ok(BodyKind::Flexible(FlexibleBody::Beam(beam)))
    }

    /// A `kind = "modal"` body of mass `mass`.
    pub(super) fn modal_body(
        &self,
        b: &schema::BodySpec,
        key: &str,
        mass: f64,
    ) -> Result<BodyKind> {
        self.no_beam_keys(b, key)?;
        let Some(j) = &b.inertia else {
            return self.err(
                span(&b.name),
                key,
                "missing field `inertia`: a modal body needs its pitch inertia",
            );
        };
        let inertia = self.positive(j, &format!("{key}.inertia"), "pitch inertia")?;
        let mut modes = Vec::new();
        for (i, m) in b.modes.iter().enumerate() {
            let mkey = format!("{key}.modes[{i}]");
            let f = self.positive(
                &m.frequency_hz,
                &format!("{mkey}.frequency_hz"),
                "frequency in Hz",
            )?;
            if let Some(prev) = modes.last().map(|p: &BendingMode| p.frequency_hz) {
                if f < prev {
                    return self.err(
                        span(&m.frequency_hz),
                        &format!("{mkey}.frequency_hz"),
                        format!("modes must ascend in frequency ({f} after {prev})"),
                    );
                }
            }
            let shape = self.shape(m, mass, &mkey)?;
            let mode = match (&m.effective_mass, &m.at_x) {
                (Some(me), Some(ax)) => {
                    let me_v =
                        self.positive(me, &format!("{mkey}.effective_mass"), "effective mass")?;
                    let ax_v = self.finite(ax, &format!("{mkey}.at_x"))?;
                    match BendingMode::from_effective_mass(f, &shape, me_v, ax_v) {
                        Some(bm) => bm,
                        None => {
                            let (lo, hi) = shape.extent();
                            return self.err(span(ax), &format!("{mkey}.at_x"), format!("the shape is zero or undefined at station {ax_v} (it spans {lo} to {hi}): an effective mass needs φ(at_x) ≠ 0"));
                        }
                    }
                }
                (None, None) => BendingMode {
                    frequency_hz: f,
                    shape,
                },
                (Some(s), None) => {
                    return self.err(
                        span(s),
                        &format!("{mkey}.at_x"),
                        "an effective mass needs the station `at_x` it refers to",
                    )
                }
                (None, Some(s)) => {
                    return self.err(
                        span(s),
                        &format!("{mkey}.effective_mass"),
                        "`at_x` needs an `effective_mass`",
                    )
                }
            };
            modes.push(mode);
        }
        Ok(BodyKind::Flexible(FlexibleBody::Modal(ModalBody {
            mass,
            inertia,
            centre: 0.0,
            modes,
        })))
    }

    fn shape(&self, m: &schema::ModeSpec, mass: f64, key: &str) -> Result<ModeShape> {
        let at = span(&m.shape);
        match m.shape.get_ref() {
            ShapeSpec::Named(name) if name == "free_free" => {
                let Some(len) = &m.length else {
                    return self.err(
                        at,
                        &format!("{key}.length"),
                        "shape = \"free_free\" needs the beam `length` (centred on the c.g.)",
                    );
                };
                let length = self.positive(len, &format!("{key}.length"), "length")?;
                let order = match &m.order {
                    Some(o) if (1..=20).contains(o.get_ref()) => *o.get_ref() as usize,
                    Some(o) => {
                        return self.err(
                            span(o),
                            &format!("{key}.order"),
                            format!(
                                "expected a bending mode order 1 to 20, found {}",
                                o.get_ref()
                            ),
                        )
                    }
                    None => 1,
                };
                Ok(ModeShape::FreeFree {
                    beta: free_free_beta(order),
                    start: -length / 2.0,
                    length,
                    scale: 1.0 / mass.sqrt(),
                })
            }
            ShapeSpec::Named(other) => self.err(
                at,
                &format!("{key}.shape"),
                format!("unknown shape `{other}`: expected \"free_free\" or a table [[x, φ], …]"),
            ),
            ShapeSpec::Table(rows) => {
                for (k, s) in [
                    ("length", m.length.as_ref().map(span)),
                    ("order", m.order.as_ref().map(span)),
                ] {
                    if let Some(s) = s {
                        return self.err(
                            s,
                            &format!("{key}.{k}"),
                            "only shape = \"free_free\" takes this key",
                        );
                    }
                }
                let stations: Vec<f64> = rows.iter().map(|r| r.0).collect();
                let values: Vec<f64> = rows.iter().map(|r| r.1).collect();
                if rows.len() < 2
                    || stations.windows(2).any(|w| w[1] <= w[0])
                    || rows.iter().any(|r| !r.0.is_finite() || !r.1.is_finite())
                {
                    return self.err(at, &format!("{key}.shape"), "a shape table needs at least 2 finite rows [x, φ] with x strictly ascending");
                }
                Ok(ModeShape::Table { stations, values })
            }
        }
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
            out.stiffness_fits.push(StiffnessFit {
                name,
                connectors,
                dof: s.dof.get_ref().clone(),
                target_hz: self.positive(&s.target_hz, &format!("{key}.target_hz"), "frequency")?,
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
                    if v.len() != 2
                        || !v[0].is_finite()
                        || !v[1].is_finite()
                        || v[0] <= 0.0
                        || v[1] <= v[0]
                    {
                        return self.err(
                            span(b),
                            &format!("{rkey}.band_hz"),
                            format!("expected [lo, hi] with 0 < lo < hi, found {v:?}"),
                        );
                    }
                    ReductionBand::Fixed(v[0], v[1])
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
                        0..0,
                        &rkey,
                        format!(
                            "row `{}`: give `band_hz = [lo, hi]` or `dof`, exactly one",
                            r.mode
                        ),
                    )
                }
            };
            rows.push(ReductionRow {
                mode: r.mode.clone(),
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
