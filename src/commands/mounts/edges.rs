//! Band edges in the mounts report: every peak measure of the as-built design and of the
//! optimum whose maximum is a band edge with |H| still rising outward is named, with the
//! out-of-band maximum the rise ends in (`analysis::band_edge`). An objective read at an
//! edge also changes what its sensitivities mean, and the verdict says so.
//! Formatting only: the edges are in the run's evaluations already.

use crate::analysis::band_edge::{Beyond, EdgeLimit, SEARCH_FACTOR};
use crate::optimise::evaluate::MeasureValue;
use crate::report::table::{plain, sig};

use super::optimality::constraint_unit;
use super::run::MountsRun;

/// One clause on a measure read at a band edge: "read at the band's upper edge, 20 Hz,
/// where it still rises: the resonance beyond the band peaks at 6.23 (in/s²)/lbf at 20.33 Hz".
pub fn edge_clause(e: &EdgeLimit, unit: &str) -> String {
    let at = format!(
        "read at the band's {} edge, {} Hz, where it still rises",
        e.side.word(),
        plain(e.edge_hz)
    );
    match e.beyond {
        Beyond::Peak {
            frequency_hz,
            value,
        } => format!(
            "{at}: the resonance beyond the band peaks at {} {unit} at {} Hz",
            sig(value, 4),
            plain(frequency_hz)
        ),
        Beyond::StillRising {
            frequency_hz,
            value,
        } => format!(
            "{at}, and still rises at {} Hz ({}× the edge, the end of the search) to {} {unit}: \
             no resonance within reach",
            plain(frequency_hz),
            plain(SEARCH_FACTOR),
            sig(value, 4)
        ),
    }
}

/// How a peak measure's maximum is placed, for a table cell: "resonance in the band" or
/// "upper band edge (still rising)"; empty for an r.m.s. measure.
pub fn placement(m: &MeasureValue) -> String {
    match &m.edge {
        Some(e) => format!("{} band edge (still rising)", e.side.word()),
        None if m.at_hz.is_finite() => "resonance in the band".into(),
        None => String::new(),
    }
}

/// One sentence per measure of the as-built design and the optimum read at a band edge.
pub fn lines(r: &MountsRun, obj_unit: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (label, e) in [("as built", &r.as_built), ("at the optimum", r.best())] {
        if let Some(edge) = &e.objective.edge {
            out.push(format!(
                "The objective {label} is {}.",
                edge_clause(edge, obj_unit)
            ));
        }
        for (c, v) in r.problem.constraints.iter().zip(&e.constraints) {
            if let Some(edge) = v.response.as_ref().and_then(|m| m.edge.as_ref()) {
                out.push(format!(
                    "Constraint {} {label} is {}.",
                    c.name,
                    edge_clause(edge, &constraint_unit(r.study, &c.kind))
                ));
            }
        }
    }
    out
}

/// The verdict's sentence when the objective at the optimum is read at a band edge: its
/// value, and so its sensitivities and multipliers, include moving the resonance out of the
/// band, not only lowering it.
pub fn verdict_line(r: &MountsRun, obj_unit: &str) -> Option<String> {
    let edge = r.best().objective.edge.as_ref()?;
    Some(format!(
        "The objective is edge-limited: at the optimum it is {}. Its sensitivities and \
         multipliers therefore include moving that resonance out of the band, not only \
         lowering it; a band that holds the resonance measures the resonance itself \
         (docs/reference.md, choosing a band).",
        edge_clause(edge, obj_unit)
    ))
}

/// The stdout lines: [`lines`], indented, one per measure read at a band edge.
pub fn console(r: &MountsRun, obj_unit: &str) -> String {
    lines(r, obj_unit)
        .iter()
        .map(|l| format!("  band edge: {l}\n"))
        .collect()
}
