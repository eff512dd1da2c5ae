//! Validation of the optimisation's views of the design space: `[[carpet]]` (a measure over
//! two variables, the others held or re-optimised) and `[pareto]` (the exact front of two named measures), each error at the
//! offending value's line:column. Limits are in `docs/limits.md`.
//!
//! Neighbours: called from `super::validate`; measures through `super::measure`.

use toml::Spanned;

use super::schema::{CarpetSpec, MeasureSpec, RawOptimisation};
use super::{span, Context, Result};
use crate::optimise::problem::{Carpet, CarpetMode, NamedMeasure, Pareto, Variable};

/// Default points per carpet axis (issue 11: 41 × 41).
pub const DEFAULT_RESOLUTION: usize = 41;
/// Fewest and most points per carpet axis (201² ≈ 40 000 designs per carpet).
pub const RESOLUTION_LIMITS: (i64, i64) = (3, 201);
/// Most carpets a study may ask for.
pub const MAX_CARPETS: usize = 8;
/// Default and limits of a front's points (ε values, both anchors included).
pub const DEFAULT_FRONT_POINTS: usize = 25;
/// Fewest and most front points.
pub const FRONT_POINT_LIMITS: (i64, i64) = (3, 200);

impl Context<'_> {
    fn carpet(&self, c: &CarpetSpec, i: usize, variables: &[Variable]) -> Result<Carpet> {
        let key = format!("carpet[{i}]");
        let x = self.variable_ref(variables, &c.x, &format!("{key}.x"))?;
        let y = self.variable_ref(variables, &c.y, &format!("{key}.y"))?;
        if x == y {
            return self.err(
                span(&c.y),
                &format!("{key}.y"),
                format!(
                    "expected a variable other than x, found `{}` on both axes",
                    c.y.get_ref()
                ),
            );
        }
        let (lo, hi) = RESOLUTION_LIMITS;
        let resolution = match &c.resolution {
            Some(r) if (lo..=hi).contains(r.get_ref()) => *r.get_ref() as usize,
            Some(r) => {
                return self.err(
                    span(r),
                    &format!("{key}.resolution"),
                    format!(
                        "expected {lo} to {hi} points per axis, found {}",
                        r.get_ref()
                    ),
                )
            }
            None => DEFAULT_RESOLUTION,
        };
        let shows =
            c.of.as_ref()
                .map(|m| self.measure(m, &format!("{key}.of")))
                .transpose()?;
        let mode = self.carpet_mode(c, &key, variables.len())?;
        Ok(Carpet {
            x,
            y,
            resolution,
            shows,
            mode,
        })
    }

    /// `mode`: a known name, and `"reoptimise"` only with a variable besides x and y.
    fn carpet_mode(&self, c: &CarpetSpec, key: &str, variables: usize) -> Result<CarpetMode> {
        let Some(m) = &c.mode else {
            return Ok(CarpetMode::Slice);
        };
        let key = format!("{key}.mode");
        let mode = match m.get_ref().as_str() {
            "slice" => CarpetMode::Slice,
            "reoptimise" => CarpetMode::Reoptimise,
            other => {
                return self.err(
                    span(m),
                    &key,
                    format!("expected \"slice\" or \"reoptimise\", found \"{other}\""),
                )
            }
        };
        if mode == CarpetMode::Reoptimise && variables <= 2 {
            return self.err(
                span(m),
                &key,
                format!(
                    "expected a variable besides x and y to re-optimise at each point, found only \
                     the carpet's two of {variables} [[variables]] (use mode = \"slice\")"
                ),
            );
        }
        Ok(mode)
    }

    pub(super) fn carpets(
        &self,
        raw: &RawOptimisation,
        variables: &[Variable],
    ) -> Result<Vec<Carpet>> {
        if let Some(extra) = raw.carpets.get(MAX_CARPETS) {
            return self.err(
                span(&extra.x),
                "carpet",
                format!("expected at most {MAX_CARPETS} [[carpet]] entries"),
            );
        }
        let mut out: Vec<Carpet> = Vec::new();
        for (i, c) in raw.carpets.iter().enumerate() {
            let carpet = self.carpet(c, i, variables)?;
            if let Some(j) = out.iter().position(|o| {
                let same = (&o.shows, o.mode) == (&carpet.shows, carpet.mode);
                same && ((o.x, o.y) == (carpet.x, carpet.y) || (o.y, o.x) == (carpet.x, carpet.y))
            }) {
                return self.err(
                    span(&c.x),
                    &format!("carpet[{i}]"),
                    format!("the same carpet as carpet[{j}]: expected each carpet once"),
                );
            }
            out.push(carpet);
        }
        Ok(out)
    }

    fn named_measure(
        &self,
        m: &Spanned<MeasureSpec>,
        key: &str,
        taken: &[&str],
    ) -> Result<NamedMeasure> {
        let Some(name) = &m.get_ref().name else {
            return self.err(
                span(m),
                key,
                "missing field `name` (the measure's axis and column name, e.g. \"shake\")",
            );
        };
        let n = self.name(name, &format!("{key}.name"))?;
        let n = n.as_str();
        if taken.contains(&n) {
            return self.err(
                span(name),
                &format!("{key}.name"),
                format!("`{n}` is already a variable's or the other measure's name (pareto.csv's columns must differ)"),
            );
        }
        Ok(NamedMeasure {
            name: n.to_string(),
            measure: self.measure(m.get_ref(), key)?,
        })
    }

    pub(super) fn pareto(
        &self,
        raw: &RawOptimisation,
        variables: &[Variable],
    ) -> Result<Option<Pareto>> {
        let Some(p) = raw.pareto else { return Ok(None) };
        let (lo, hi) = FRONT_POINT_LIMITS;
        let points = match &p.points {
            Some(n) if (lo..=hi).contains(n.get_ref()) => *n.get_ref() as usize,
            Some(n) => {
                return self.err(
                    span(n),
                    "pareto.points",
                    format!("expected {lo} to {hi} front points, found {}", n.get_ref()),
                )
            }
            None => DEFAULT_FRONT_POINTS,
        };
        let mut taken: Vec<&str> = variables.iter().map(|v| v.name.as_str()).collect();
        taken.push("knee");
        let first = self.named_measure(&p.first, "pareto.first", &taken)?;
        taken.push(&first.name);
        let second = self.named_measure(&p.second, "pareto.second", &taken)?;
        Ok(Some(Pareto {
            first,
            second,
            points,
        }))
    }
}
