//! Validation of measures (the objective's, the Pareto axes'), their ISO 8608 roads, and
//! parameter paths (`bodies.<name>.mass`, `connectors.<name>.stiffness` …).

use super::schema::{MeasureSpec, RoadSpec};
use super::{span, Context, Result};
use crate::optimise::problem::{Measure, MeasureKind, ParameterPath, RoadInput};

use toml::Spanned;

impl Context<'_> {
    pub(super) fn measure(&self, m: &MeasureSpec, key: &str) -> Result<Measure> {
        // Where a missing key is reported: the measure's first key, which for an inline
        // table (`pareto.first`, `carpet.of`) is on its line, not at the file's 1:1.
        let here = [
            m.output.as_ref().map(span),
            m.measure.as_ref().map(span),
            m.band_hz.as_ref().map(span),
            m.normalise.as_ref().map(span),
            m.weighting.as_ref().map(span),
            m.road.as_ref().map(|r| span(&r.class)),
            m.case.as_ref().map(span),
            m.load_case.as_ref().map(span),
            m.name.as_ref().map(span),
        ]
        .into_iter()
        .flatten()
        .min_by_key(|r| r.start)
        .unwrap_or_else(|| self.loc.table_header(key));
        if key != "objective" {
            if let Some(c) = &m.case {
                return self.err(
                    span(c),
                    &format!("{key}.case"),
                    "the case is set once, in [objective]",
                );
            }
        }
        if let (Some(n), false) = (&m.name, key.starts_with("pareto.")) {
            return self.err(
                span(n),
                &format!("{key}.name"),
                "only a [pareto] measure takes a `name`",
            );
        }
        // The objective defaults to the thesis's: peak body_z over 10–20 Hz.
        let objective = key == "objective";
        let output = match &m.output {
            Some(o) => self.output(o, &format!("{key}.output"))?,
            None if objective => match self.outputs.iter().position(|o| o.name == "body_z") {
                Some(i) => i,
                None => {
                    return self.err(
                        here.clone(),
                        &format!("{key}.output"),
                        "no output given and the study has no `body_z` output to default to",
                    )
                }
            },
            None => return self.err(here, key, "missing field `output`"),
        };
        let kind = m
            .measure
            .as_ref()
            .map_or(MeasureKind::Peak, |s| MeasureKind::from(*s.get_ref()));
        let weighting = match &m.weighting {
            None => crate::analysis::comfort::weighting::Weighting::Wk,
            Some(w) => crate::analysis::comfort::weighting::Weighting::parse(w.get_ref())
                .map_or_else(
                    || {
                        self.err(
                            span(w),
                            &format!("{key}.weighting"),
                            format!(
                                "unknown weighting `{}`: expected \"wk\" or \"wd\"",
                                w.get_ref()
                            ),
                        )
                    },
                    Ok,
                )?,
        };
        let road = match (&m.road, kind) {
            (Some(r), MeasureKind::WeightedRms) => Some(self.road(r, &format!("{key}.road"))?),
            (None, MeasureKind::WeightedRms) => {
                return self.err(here, key, "measure = \"weighted_rms\" needs a `road = { class, speed_kmh, tyres, wheelbase }`")
            }
            (Some(r), _) => return self.err(span(&r.class), &format!("{key}.road"), "a road is only used by measure = \"weighted_rms\""),
            (None, _) => None,
        };
        if kind == MeasureKind::WeightedRms
            && self.outputs[output].quantity != crate::model::Quantity::Acceleration
        {
            return self.err(
                here.clone(),
                &format!("{key}.output"),
                format!(
                    "`{}` is not an acceleration: ISO 2631-1 weights accelerations",
                    self.outputs[output].name
                ),
            );
        }
        let load_case = self.load_case(m.load_case.as_ref(), &format!("{key}.load_case"))?;
        // An engine order's load case brings its band (idle to maximum speed).
        let order_band = self.load_cases[load_case].band_hz;
        let band_hz = match &m.band_hz {
            Some(b) => self.band(b, &format!("{key}.band_hz"))?,
            None if order_band.is_some() => order_band.unwrap_or_default(),
            // ISO 2631-1 §6.4.2 (health, comfort): 0.5–80 Hz for W_k and W_d, not the
            // thesis's 10–20 Hz shake band (issue 12, class 2).
            None if kind == MeasureKind::WeightedRms => (0.5, 80.0),
            None if objective => (10.0, 20.0),
            None => return self.err(here, key, "missing field `band_hz`"),
        };
        let normalise_static = match m.normalise.as_ref().map(|s| s.get_ref().as_str()) {
            None | Some("none") => false,
            // At 0 Hz a velocity or an acceleration is zero: nothing to divide by.
            Some("static")
                if matches!(
                    self.outputs[output].quantity,
                    crate::model::Quantity::Velocity | crate::model::Quantity::Acceleration
                ) =>
            {
                return self.err(
                    m.normalise.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.normalise"),
                    format!(
                        "normalise = \"static\" divides by the response at 0 Hz, which is zero \
                         for a velocity or acceleration output such as `{}`: expected a \
                         displacement or force output, or normalise = \"none\"",
                        self.outputs[output].name
                    ),
                );
            }
            Some("static") => true,
            Some(other) => {
                return self.err(
                    m.normalise.as_ref().map(span).unwrap_or(0..0),
                    &format!("{key}.normalise"),
                    format!("unknown normalisation `{other}`: expected \"static\" or \"none\""),
                )
            }
        };
        Ok(Measure {
            output,
            kind,
            band_hz,
            normalise_static,
            weighting,
            road,
            load_case,
        })
    }

    fn road(&self, r: &RoadSpec, key: &str) -> Result<RoadInput> {
        let letter = r.class.get_ref().trim().to_ascii_uppercase();
        let Some(class) = crate::analysis::road::CLASSES
            .iter()
            .position(|c| letter == c.to_string())
        else {
            return self.err(
                span(&r.class),
                &format!("{key}.class"),
                format!(
                    "unknown ISO 8608 class `{}`: expected A to H",
                    r.class.get_ref()
                ),
            );
        };
        let metre = 1.0 / self.units.to_si().length;
        // A speed of 1e-300 km/h passes "positive and finite" but S(f) ∝ 1/v overflows.
        for v in [&r.speed_kmh, &r.speed_mph].into_iter().flatten() {
            let x = *v.get_ref();
            if let Some(message) =
                crate::study::magnitude::out_of_range(x, true).filter(|_| x > 0.0)
            {
                return self.err(span(v), key, message);
            }
        }
        let speed = match (&r.speed_kmh, &r.speed_mph) {
            (Some(v), None) if *v.get_ref() > 0.0 && v.get_ref().is_finite() => {
                v.get_ref() / 3.6 * metre
            }
            (None, Some(v)) if *v.get_ref() > 0.0 && v.get_ref().is_finite() => {
                v.get_ref() * 0.44704 * metre
            }
            (Some(v), None) | (None, Some(v)) => {
                return self.err(span(v), key, "expected a positive finite speed")
            }
            _ => {
                return self.err(
                    span(&r.class),
                    key,
                    "give `speed_kmh` or `speed_mph` (one of them)",
                )
            }
        };
        let names = r.tyres.get_ref();
        if names.is_empty() || names.len() > 2 {
            return self.err(
                span(&r.tyres),
                &format!("{key}.tyres"),
                "list the front tyre, and the rear tyre if any",
            );
        }
        let mut tyres = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let c = self.connector(n, &format!("{key}.tyres"))?;
            let conn = &self.network.connectors[c];
            let to_ground = matches!(conn.b, crate::model::Attachment::Ground)
                && !matches!(conn.a, crate::model::Attachment::Ground);
            if !to_ground {
                return self.err(
                    span(n),
                    &format!("{key}.tyres"),
                    format!(
                        "`{}` must run from a body (`from`) to ground (`to`)",
                        conn.name
                    ),
                );
            }
            let delay = if i == 0 {
                0.0
            } else {
                match &r.wheelbase {
                    Some(w) if *w.get_ref() > 0.0 && w.get_ref().is_finite() => w.get_ref() / speed,
                    Some(w) => {
                        return self.err(
                            span(w),
                            &format!("{key}.wheelbase"),
                            "expected a positive finite wheelbase",
                        )
                    }
                    None => {
                        return self.err(
                            span(&r.tyres),
                            key,
                            "a rear tyre needs `wheelbase` (its delay is wheelbase/speed)",
                        )
                    }
                }
            };
            tyres.push((c, delay));
        }
        Ok(RoadInput {
            class,
            gd_n0: crate::analysis::road::class_gd_n0(class) * metre.powi(3),
            n0: crate::analysis::road::N0 / metre,
            speed,
            tyres,
        })
    }

    pub(super) fn path(&self, p: &Spanned<String>, key: &str) -> Result<ParameterPath> {
        let parts: Vec<&str> = p.get_ref().split('.').collect();
        let bad = |m: String| self.err(span(p), key, m);
        match parts.as_slice() {
            ["bodies", b, field] => {
                let Some(i) = self.network.body_index(b) else {
                    return bad(format!("unknown body `{b}` in path `{}`", p.get_ref()));
                };
                let kind = &self.network.bodies[i].kind;
                if matches!(kind, crate::model::BodyKind::Flexible(_)) {
                    return bad(format!("`{b}` is a flexible body: vary its mass and stiffness tables in the study instead"));
                }
                if *field == "inertia" && !matches!(kind, crate::model::BodyKind::Rigid { .. }) {
                    return bad(format!("`{b}` is a point mass: it has no pitch inertia"));
                }
                match *field {
                    "mass" => Ok(ParameterPath::BodyMass(i)),
                    "inertia" => Ok(ParameterPath::BodyInertia(i)),
                    f => bad(format!("unknown body parameter `{f}`: expected mass or inertia")),
                }
            }
            ["connectors", c, field] => {
                let Some(i) = self.network.connector_index(c) else {
                    return bad(format!("unknown connector `{c}` in path `{}`", p.get_ref()));
                };
                match *field {
                    "stiffness" => Ok(ParameterPath::Stiffness(i)),
                    "loss_factor" => Ok(ParameterPath::LossFactor(i)),
                    "from_x" => Ok(ParameterPath::FromStation(i)),
                    "to_x" => Ok(ParameterPath::ToStation(i)),
                    f => bad(format!(
                        "unknown connector parameter `{f}`: expected stiffness, loss_factor, from_x or to_x"
                    )),
                }
            }
            _ => bad(format!(
                "expected `bodies.<name>.mass|inertia` or `connectors.<name>.stiffness|loss_factor|from_x|to_x`, found `{}`",
                p.get_ref()
            )),
        }
    }
}
