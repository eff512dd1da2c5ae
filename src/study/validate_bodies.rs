//! Flexible bodies of a study (thesis §5.2, §8.1): beams (elements, nodes, free-free
//! bending) and modal bodies (measured or computed mode shapes), with the keys that belong
//! to each kind only. Built on [`super::validator`]; [`super::validate_network`] calls it.

use toml::Spanned;

use super::schema::{self, Parallel, ShapeSpec};
use super::validator::{span, Result, Validator};
use crate::model::flexible::free_free_beta;
use crate::model::{
    Beam, BeamElement, BendingMode, BodyKind, FlexibleBody, MassForm, ModalBody, ModeShape,
};

impl Validator<'_> {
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

    pub(super) fn no_beam_keys(&self, b: &schema::BodySpec, key: &str) -> Result<()> {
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
    pub(super) fn per_element(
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

    pub(super) fn parallel_positive(
        &self,
        v: &Spanned<Parallel>,
        key: &str,
        what: &str,
    ) -> Result<()> {
        for &p in &v.get_ref().parts {
            if !p.is_finite() || p <= 0.0 {
                return self.err(
                    span(v),
                    key,
                    format!("expected positive finite {what}, found {p}"),
                );
            }
            if let Some(m) = super::magnitude::out_of_range(p, true) {
                return self.err(span(v), key, format!("{what}: {m}"));
            }
        }
        Ok(())
    }

    pub(super) fn node_table(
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
    /// A beam's node stations: at least 2, finite, strictly ascending.
    fn stations(&self, b: &schema::BodySpec, key: &str) -> Result<Vec<f64>> {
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
        Ok(stations)
    }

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
        let stations = self.stations(b, key)?;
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

    pub(super) fn shape(&self, m: &schema::ModeSpec, mass: f64, key: &str) -> Result<ModeShape> {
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
}
