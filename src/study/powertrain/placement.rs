//! The `[placement]` section and the named `[[points]]` of a powertrain file, validated: the
//! idle and Pickford factors, wheel hop, each mode's frequency band (one per direction). Part of
//! [`super::validate`]'s checker, kept apart so each file holds one part of the file format.

use std::collections::HashSet;

use nalgebra::Vector3;
use toml::Spanned;

use super::schema::{BandSpec, PowertrainFile};
use super::validate::{Check, Result};
use super::{Band, Placement};
use crate::model::spatial::Direction;

/// Most named points a study may hold (sizes have limits).
const MAX_POINTS: usize = 64;

impl Check<'_> {
    pub(super) fn points(&self, file: &PowertrainFile) -> Result<Vec<(String, Vector3<f64>)>> {
        if file.points.len() > MAX_POINTS {
            return self.err(
                file.points[MAX_POINTS].name.span(),
                "points",
                format!("at most {MAX_POINTS} points"),
            );
        }
        let mut seen = HashSet::new();
        file.points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let name = self.identifier(&p.name, &format!("points[{i}].name"), &mut seen)?;
                Ok((
                    name,
                    self.point(&p.position, &format!("points[{i}].position"))?,
                ))
            })
            .collect()
    }

    fn factor(&self, v: Option<&Spanned<f64>>, key: &str, default: f64) -> Result<f64> {
        let Some(v) = v else { return Ok(default) };
        let x = self.positive(v, key, "factor")?;
        if x > 1.0 {
            return self.err(
                v.span(),
                key,
                format!("expected a factor in (0, 1], found {x}"),
            );
        }
        Ok(x)
    }

    pub(super) fn placement(&self, file: &PowertrainFile) -> Result<Placement> {
        let p = file.placement.as_ref();
        let idle_factor = self.factor(
            p.and_then(|p| p.idle_factor.as_ref()),
            "placement.idle_factor",
            0.7,
        )?;
        let pickford_factor = self.factor(
            p.and_then(|p| p.pickford_factor.as_ref()),
            "placement.pickford_factor",
            0.4,
        )?;
        let wheel_hop =
            match p.and_then(|p| p.wheel_hop_hz.as_ref().map(|w| (w, &p.wheel_hop_source))) {
                Some((w, source)) => Some((
                    self.positive(w, "placement.wheel_hop_hz", "frequency in Hz")?,
                    source.clone(),
                )),
                None => None,
            };
        let mut seen = HashSet::new();
        let bands = file
            .bands
            .iter()
            .enumerate()
            .map(|(i, b)| self.band(i, b, &mut seen))
            .collect::<Result<Vec<_>>>()?;
        Ok(Placement {
            idle_factor,
            pickford_factor,
            wheel_hop,
            bands,
        })
    }

    fn band(&self, i: usize, b: &BandSpec, seen: &mut HashSet<Direction>) -> Result<Band> {
        let mode = b.mode.get_ref().direction();
        if !seen.insert(mode) {
            return self.err(
                b.mode.span(),
                &format!("bands[{i}].mode"),
                format!("a band for `{}` is given twice", mode.name()),
            );
        }
        let key = format!("bands[{i}].band_hz");
        let v = self.numbers(&b.band_hz, &key, 2, "low and high edge in Hz")?;
        if !(v[0] >= 0.0 && v[1] > v[0]) {
            return self.err(
                b.band_hz.span(),
                &key,
                format!("expected 0 ≤ low < high, found {v:?}"),
            );
        }
        crate::study::grid::check_band(v[0], v[1])
            .or_else(|m| self.err(b.band_hz.span(), &key, m))?;
        let min_ked = match &b.min_ked {
            Some(k) => {
                let x = *k.get_ref();
                if !(0.0..=1.0).contains(&x) {
                    return self.err(
                        k.span(),
                        &format!("bands[{i}].min_ked"),
                        format!("expected a share from 0 to 1, found {x}"),
                    );
                }
                Some(x)
            }
            None => None,
        };
        Ok(Band {
            mode,
            low_hz: v[0],
            high_hz: v[1],
            min_ked,
        })
    }
}
