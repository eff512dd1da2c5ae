//! `[[load_cases]]` with `kind = "road"`: the tyres' ground ends moved by one road profile,
//! the later tyres `wheelbase / speed` behind the first (§8.1), per unit road displacement;
//! and the outputs whose meaning a moving ground changes.
//!
//! Neighbours: uses `model`, `study::schema`, `study::validator`, `units`; used by
//! `study::validate_loads`, `study::validate`.

use super::schema::LoadCaseSpec;
use super::validator::{span, Result, Validator};
use crate::model::{
    body_end, ground_sign, Attachment, GroundInput, LoadCase, LoadPoint, Network, Probe,
    ProbeTarget, RoadInput,
};
use crate::units::UnitSystem;

/// Fastest road speed a study may give, km/h: above any road car's top speed, so a larger
/// figure is a slip (a speed in in/s typed as km/h, say).
pub const MAX_SPEED_KMH: f64 = 400.0;

/// Longest wheelbase, metres: beyond any road vehicle.
pub const MAX_WHEELBASE_M: f64 = 20.0;

/// Metres per mile.
const METRES_PER_MILE: f64 = 1609.344;

impl Validator<'_> {
    /// A road load case: `tyres = [first, second]`, `speed_mph` or `speed_kmh`, and
    /// `wheelbase` (both only with two tyres).
    pub(super) fn road_case(
        &self,
        net: &Network,
        spec: &LoadCaseSpec,
        name: String,
        key: &str,
    ) -> Result<LoadCase> {
        for (field, present) in [
            ("body", spec.body.as_ref().map(span)),
            ("x", spec.x.as_ref().map(span)),
            ("dof", spec.dof.as_ref().map(span)),
            ("force", spec.force.as_ref().map(span)),
            ("reference_hz", spec.reference_hz.as_ref().map(span)),
            ("exponent", spec.exponent.as_ref().map(span)),
            ("order", spec.order.as_ref().map(span)),
            ("rpm", spec.rpm.as_ref().map(span)),
        ] {
            if let Some(at) = present {
                return self.err(
                    at,
                    &format!("{key}.{field}"),
                    "a road load case is per unit road displacement at the tyres in \
                     `tyres`: remove this key",
                );
            }
        }
        let tyres = self.road_tyres(net, spec, key)?;
        let (speed, wheelbase) = if tyres.len() == 1 {
            for (field, present) in [
                ("speed_mph", spec.speed_mph.as_ref().map(span)),
                ("speed_kmh", spec.speed_kmh.as_ref().map(span)),
                ("wheelbase", spec.wheelbase.as_ref().map(span)),
            ] {
                if let Some(at) = present {
                    return self.err(
                        at,
                        &format!("{key}.{field}"),
                        "one tyre meets the road with no delay: speed and wheelbase need \
                         two `tyres`; remove this key",
                    );
                }
            }
            (0.0, 0.0)
        } else {
            let wheelbase = self.wheelbase(spec, key)?;
            self.wheelbase_fits_tyres(net, &tyres, wheelbase, spec, key)?;
            (self.road_speed(spec, key)?, wheelbase)
        };
        let inputs = tyres
            .iter()
            .enumerate()
            .map(|(i, &connector)| GroundInput {
                connector,
                delay_s: if i == 0 { 0.0 } else { wheelbase / speed },
            })
            .collect();
        Ok(LoadCase {
            name,
            description: spec.description.clone(),
            point: LoadPoint::Road(RoadInput {
                inputs,
                speed,
                wheelbase,
            }),
            force: 1.0,
            reference_hz: 1.0,
            exponent: 0.0,
            band_hz: None,
        })
    }

    /// The tyres a road moves: one or two grounded connectors, each once.
    fn road_tyres(&self, net: &Network, spec: &LoadCaseSpec, key: &str) -> Result<Vec<usize>> {
        let ckey = format!("{key}.tyres");
        let Some(list) = &spec.tyres else {
            return self.err(
                span(&spec.name),
                &ckey,
                "a road load case needs `tyres = [\"front_tyre\", \"rear_tyre\"]`, the \
                 grounded connectors whose ground ends the road moves (first-met first), \
                 found none",
            );
        };
        let names = list.get_ref();
        if names.is_empty() || names.len() > 2 {
            return self.err(
                span(list),
                &ckey,
                format!(
                    "expected one tyre (a single wheel) or two (front, then rear), found {}",
                    names.len()
                ),
            );
        }
        let mut out = Vec::with_capacity(names.len());
        for c in names {
            let j = self.connector_ref(net, c, &ckey)?;
            if out.contains(&j) {
                return self.err(span(c), &ckey, format!("`{}` is listed twice", c.get_ref()));
            }
            if ground_sign(net, j).is_none() {
                return self.err(
                    span(c),
                    &ckey,
                    format!(
                        "`{}` is not grounded: the road moves the ground end of a tyre, so \
                         expected a connector with `to = \"ground\"` (or `from`), found one \
                         between two bodies",
                        c.get_ref()
                    ),
                );
            }
            out.push(j);
        }
        Ok(out)
    }

    /// Forward speed in the study's length unit per second.
    fn road_speed(&self, spec: &LoadCaseSpec, key: &str) -> Result<f64> {
        let units = self.file.study.units;
        let metres = match units {
            UnitSystem::Imperial => 0.0254,
            UnitSystem::Si => 1.0,
        };
        let (v, field, per_kmh) = match (&spec.speed_mph, &spec.speed_kmh) {
            (Some(v), None) => (v, "speed_mph", 1000.0 / METRES_PER_MILE),
            (None, Some(v)) => (v, "speed_kmh", 1.0),
            (Some(_), Some(k)) => {
                return self.err(
                    span(k),
                    &format!("{key}.speed_kmh"),
                    "give the speed once: `speed_mph` or `speed_kmh`, found both",
                );
            }
            (None, None) => {
                return self.err(
                    span(&spec.name),
                    &format!("{key}.speed_mph"),
                    "a road load case over two tyres needs the forward speed that delays the \
                     rear one (§8.1): expected speed_mph = <mile/h> or speed_kmh = <km/h>, \
                     found none",
                );
            }
        };
        let fkey = format!("{key}.{field}");
        let value = self.positive(v, &fkey, "forward speed")?;
        let kmh = value / per_kmh;
        if kmh > MAX_SPEED_KMH {
            return self.err(
                span(v),
                &fkey,
                format!(
                    "expected a road speed up to {MAX_SPEED_KMH} km/h, found {value} ({kmh:.0} \
                     km/h)"
                ),
            );
        }
        Ok(kmh / 3.6 / metres)
    }

    /// Where both tyres stand on one rigid body, `wheelbase` is the distance between their
    /// stations (within 1 %, the rounding of a printed wheelbase): the rear tyre's delay is
    /// wheelbase / speed, and 3.7 m between tyres 2.5 m apart is a typing error.
    fn wheelbase_fits_tyres(
        &self,
        net: &Network,
        tyres: &[usize],
        wheelbase: f64,
        spec: &LoadCaseSpec,
        key: &str,
    ) -> Result<()> {
        let station = |c: usize| {
            let conn = &net.connectors[c];
            [conn.a, conn.b].into_iter().find_map(|end| match end {
                crate::model::Attachment::Body { body, x }
                    if matches!(net.bodies[body].kind, crate::model::BodyKind::Rigid { .. }) =>
                {
                    Some((body, x))
                }
                _ => None,
            })
        };
        let (Some((b0, x0)), Some((b1, x1))) = (station(tyres[0]), station(tyres[1])) else {
            return Ok(());
        };
        let apart = (x0 - x1).abs();
        if b0 != b1 || (apart - wheelbase).abs() <= 0.01 * apart {
            return Ok(());
        }
        let at = spec.wheelbase.as_ref().map_or(span(&spec.name), span);
        self.err(
            at,
            &format!("{key}.wheelbase"),
            format!(
                "the tyres `{}` and `{}` stand {apart} {} apart on `{}`: expected a wheelbase \
                 of that distance (within 1 %), found {wheelbase}",
                net.connectors[tyres[0]].name,
                net.connectors[tyres[1]].name,
                self.file.study.units.length(),
                net.bodies[b0].name
            ),
        )
    }

    /// Distance from the first tyre to the second, the study's length unit.
    fn wheelbase(&self, spec: &LoadCaseSpec, key: &str) -> Result<f64> {
        let wkey = format!("{key}.wheelbase");
        let units = self.file.study.units;
        let Some(w) = &spec.wheelbase else {
            return self.err(
                span(&spec.name),
                &wkey,
                format!(
                    "a road load case over two tyres needs the distance between them (§8.1: \
                     the rear input is wheelbase/speed later): expected wheelbase = <{}>, \
                     found none",
                    units.length()
                ),
            );
        };
        let value = self.positive(w, &wkey, "wheelbase")?;
        let metres = match units {
            UnitSystem::Imperial => value * 0.0254,
            UnitSystem::Si => value,
        };
        if metres > MAX_WHEELBASE_M {
            return self.err(
                span(w),
                &wkey,
                format!(
                    "expected a wheelbase up to {MAX_WHEELBASE_M} m, found {value} {}",
                    units.length()
                ),
            );
        }
        Ok(value)
    }

    /// Under a road case an output relative to ground means relative to the road under a
    /// tyre: refuse one whose point no moved tyre ends at (which road would it be?).
    pub(super) fn road_relative_outputs(
        &self,
        net: &Network,
        load_cases: &[LoadCase],
        outputs: &[Probe],
    ) -> Result<()> {
        for case in load_cases {
            let LoadPoint::Road(road) = &case.point else {
                continue;
            };
            for (i, probe) in outputs.iter().enumerate() {
                let at = match probe.target {
                    ProbeTarget::Relative(a, Attachment::Ground)
                    | ProbeTarget::Relative(Attachment::Ground, a) => a,
                    _ => continue,
                };
                let moved = road
                    .inputs
                    .iter()
                    .any(|g| body_end(net, g.connector) == Some(at));
                if moved {
                    continue;
                }
                let tyres: Vec<String> = road
                    .inputs
                    .iter()
                    .map(|g| format!("`{}`", net.connectors[g.connector].name))
                    .collect();
                let spec = &self.file.outputs[i];
                let at_span = spec
                    .relative_to
                    .as_ref()
                    .map(span)
                    .unwrap_or_else(|| span(&spec.name));
                return self.err(
                    at_span,
                    &format!("outputs.{}.relative_to", probe.name),
                    format!(
                        "under the road load case `{}` the ground moves under {}, not at this \
                         output's point: expected an output at a moved tyre's body end \
                         (its dynamic deflection), or relative to a body",
                        case.name,
                        tyres.join(" and ")
                    ),
                );
            }
        }
        Ok(())
    }
}
