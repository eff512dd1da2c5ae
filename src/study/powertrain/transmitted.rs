//! `[layout.transmitted_force]`: the peak force transmitted through named mounts over an rpm
//! range as a [`TransmittedForceLimit`], every name resolved, the range checked against the
//! `[excitation]` scan and a relative limit turned into a force from the as-built layout.

use std::collections::HashSet;

use toml::Spanned;

use super::layout::Context;
use super::schema::{ExcitationName, TransmittedForceSpec};
use crate::optimise::powertrain::TransmittedForceLimit;
use crate::study::StudyError;

type Result<T> = std::result::Result<T, StudyError>;

const KEY: &str = "layout.transmitted_force";

impl Context<'_> {
    /// The constraint, or a located error.
    pub(super) fn transmitted_force(
        &self,
        spec: &Spanned<TransmittedForceSpec>,
    ) -> Result<TransmittedForceLimit> {
        let t = spec.get_ref();
        let bad = |at: std::ops::Range<usize>, key: &str, msg: String| {
            Err(self.loc.invalid(at, &format!("{KEY}.{key}"), msg))
        };
        if self.rpm.is_empty() || self.excitations.is_empty() {
            return Err(self.loc.invalid(
                spec.span(),
                KEY,
                "a transmitted-force limit needs `[excitation]` with its rpm range and a `firing` or `secondary` excitation",
            ));
        }
        let mounts = self.force_mounts(t)?;
        let excitations = self.force_excitations(t)?;
        let (first, last) = (self.rpm[0], self.rpm[self.rpm.len() - 1]);
        let rpm = match &t.rpm {
            None => self.rpm.to_vec(),
            Some(r) => {
                let v = r.get_ref();
                let ok = v.len() == 2
                    && v.iter().all(|x| x.is_finite())
                    && v[0] > 0.0
                    && v[0] < v[1]
                    && v[0] >= first
                    && v[1] <= last;
                if !ok {
                    return bad(
                        r.span(),
                        "rpm",
                        format!("expected [from, to] rev/min with 0 < from < to inside the [excitation] range [{first}, {last}], found {v:?}"),
                    );
                }
                let mut grid = vec![v[0]];
                grid.extend(self.rpm.iter().copied().filter(|&n| n > v[0] && n < v[1]));
                grid.push(v[1]);
                grid
            }
        };
        let mut limit = TransmittedForceLimit {
            mounts,
            excitations,
            rpm,
            limit: 1.0,
        };
        let force = format!("force in {}", self.units.force());
        limit.limit = match (&t.limit, &t.relative_to_as_built) {
            (Some(l), None) => self.loc.positive(l, &format!("{KEY}.limit"), &force)?,
            (None, Some(r)) => {
                let ratio = self.loc.positive(
                    r,
                    &format!("{KEY}.relative_to_as_built"),
                    "multiple of the as-built peak",
                )?;
                let peaks = limit.peaks(self.system, &self.system.assemble());
                match peaks.and_then(|p| p.into_iter().map(|p| p.force).reduce(f64::max)) {
                    Some(f) if f > 0.0 && f.is_finite() => ratio * f,
                    found => {
                        return bad(
                            r.span(),
                            "relative_to_as_built",
                            format!("the as-built layout has no finite positive peak to scale (found {found:?}): give `limit` instead"),
                        )
                    }
                }
            }
            _ => {
                return Err(self.loc.invalid(
                    spec.span(),
                    KEY,
                    "give `limit` (a force) or `relative_to_as_built` (a multiple of the as-built peak): one of them",
                ))
            }
        };
        Ok(limit)
    }

    fn force_mounts(&self, t: &TransmittedForceSpec) -> Result<Vec<usize>> {
        let Some(list) = &t.mounts else {
            return Ok((0..self.system.mounts.len()).collect());
        };
        let key = format!("{KEY}.mounts");
        if list.get_ref().is_empty() {
            return Err(self.loc.invalid(
                list.span(),
                &key,
                "expected at least one mount (leave `mounts` out for every mount)",
            ));
        }
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for m in list.get_ref() {
            let i = self.mount_index(m, &key)?;
            if !seen.insert(i) {
                return Err(self.loc.invalid(
                    m.span(),
                    &key,
                    format!("`{}` is listed twice", m.get_ref()),
                ));
            }
            out.push(i);
        }
        Ok(out)
    }

    fn force_excitations(
        &self,
        t: &TransmittedForceSpec,
    ) -> Result<Vec<crate::analysis::powertrain::Excitation>> {
        let Some(list) = &t.excitations else {
            return Ok(self.excitations.to_vec());
        };
        let key = format!("{KEY}.excitations");
        if list.get_ref().is_empty() {
            return Err(self.loc.invalid(
                list.span(),
                &key,
                "expected \"firing\" and/or \"secondary\" (leave `excitations` out for both)",
            ));
        }
        let mut out = Vec::new();
        let mut seen = HashSet::new();
        for e in list.get_ref() {
            let (word, name) = match e.get_ref() {
                ExcitationName::Firing => ("firing", "firing_torque"),
                ExcitationName::Secondary => ("secondary", "secondary_force"),
            };
            if !seen.insert(word) {
                return Err(self
                    .loc
                    .invalid(e.span(), &key, format!("`{word}` is listed twice")));
            }
            match self.excitations.iter().find(|x| x.name() == name) {
                Some(x) => out.push(x.clone()),
                None => {
                    return Err(self.loc.invalid(
                        e.span(),
                        &key,
                        format!("`{word}` is not defined: [excitation] has no `{word}` table"),
                    ))
                }
            }
        }
        Ok(out)
    }
}
