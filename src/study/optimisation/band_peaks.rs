//! A minimised peak measure's band must hold a peak to report (issue 19). At the as-built
//! design the objective and each [pareto] measure has its maximum either at a resonance inside
//! its band, or on a band edge where |H| still rises and the rise ends in a resonance within
//! `analysis::band_edge::SEARCH_FACTOR` of the edge (reported, not refused). What is refused:
//! a band whose maximum is an edge and whose |H| keeps rising from it to the end of that
//! search — no resonance in the band and none within reach of it, a slope rather than a peak.
//! Minimising it rewards only moving the slope, whatever the edge's place on it makes the
//! value. The error names the band's key with the edge and the rise. Not refused, only
//! reported: a constraint's band on a slope (a limit over a band is well defined wherever its
//! maximum lies) and a band that is a load case's speed range (its edge is the engine's speed
//! limit, a physical end).

use std::ops::Range;

use crate::analysis::band_edge::EdgeLimit;
use crate::optimise::design::DesignSpace;
use crate::optimise::evaluate::{Evaluator, MeasureValue};
use crate::report::table::{plain, sig};

use super::schema::MeasureSpec;
use super::{span, Locator, Result};

/// The spans of the measures' bands as written, for the error's place.
pub(in crate::study) struct BandKeys<'a> {
    /// `[objective]`.
    pub objective: Option<&'a MeasureSpec>,
    /// `[pareto]` first and second.
    pub pareto: Option<(&'a MeasureSpec, &'a MeasureSpec)>,
}

/// The key and span of a measure's band as the user chose it: its `band_hz`, else the
/// section (the default band). `None` for a band that is its load case's speed range
/// (`order_band`): an edge maximum there is the engine's speed limit, physical, reported.
fn band_key(
    section: &str,
    band: Option<&toml::Spanned<crate::study::band::BandHz>>,
    order_band: Option<(f64, f64)>,
) -> Option<(String, Range<usize>)> {
    match (band, order_band) {
        (Some(b), _) => Some((format!("{section}.band_hz"), span(b))),
        (None, Some(_)) => None,
        (None, None) => Some((section.to_string(), 0..0)),
    }
}

fn message(what: &str, m: &MeasureValue, e: &EdgeLimit) -> String {
    format!(
        "{what} has no peak to report: at the as-built design its band maximum is the band's {} \
         edge, {} Hz, and |H| rises from there to the end of the search at {} Hz ({} there \
         against {} at the edge), with no resonance in the band or within reach of it; choose \
         a band that holds the resonance you mean (docs/reference.md, choosing a band)",
        e.side.word(),
        plain(e.edge_hz),
        plain(e.beyond.frequency_hz()),
        sig(e.beyond.value(), 4),
        sig(m.value, 4),
    )
}

/// Refuse a study whose minimised peak measure has no peak to report at the as-built design (see the
/// module doc). A design the FRF cannot be solved at is left to the limits' own check.
pub(in crate::study) fn check(
    loc: &Locator,
    keys: &BandKeys,
    study: &crate::study::Study,
) -> Result<()> {
    let Some(problem) = study.optimisation.as_ref() else {
        return Ok(());
    };
    let ev = Evaluator::new(DesignSpace::new(study.baseline(), problem));
    let extra: Vec<_> = problem
        .pareto
        .iter()
        .flat_map(|p| [p.first.measure.clone(), p.second.measure.clone()])
        .collect();
    let Ok((e, extras)) = ev.evaluate_with(&ev.space.as_built(), &extra) else {
        return Ok(());
    };
    let order_band = |load_case: usize| study.load_cases.get(load_case).and_then(|l| l.band_hz);
    let refuse =
        |m: &MeasureValue, what: &str, key: Option<(String, Range<usize>)>| match (&m.edge, key) {
            (Some(edge), Some((key, at))) if edge.still_rising() => {
                Err(loc.invalid(at, &key, message(what, m, edge)))
            }
            _ => Ok(()),
        };
    refuse(
        &e.objective,
        "the objective",
        band_key(
            "objective",
            keys.objective.and_then(|m| m.band_hz.as_ref()),
            order_band(problem.objective.measure.load_case),
        ),
    )?;
    if let (Some(p), Some((first, second))) = (&problem.pareto, keys.pareto) {
        for ((m, named), (side, spec)) in extras
            .iter()
            .zip([&p.first, &p.second])
            .zip([("first", first), ("second", second)])
        {
            let key = band_key(
                &format!("pareto.{side}"),
                spec.band_hz.as_ref(),
                order_band(named.measure.load_case),
            );
            refuse(m, &format!("the [pareto] measure `{}`", named.name), key)?;
        }
    }
    Ok(())
}
