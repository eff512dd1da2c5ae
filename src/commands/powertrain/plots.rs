//! The figures of a powertrain run: the KED heat map, the three views of the TRA, elastic axes
//! and mounts, the frequency-placement chart, and transmitted force over rpm.

use nalgebra::Vector3;

use crate::analysis::powertrain::excitation::magnitude;
use crate::model::spatial::Direction;
use crate::report::contour::nice_levels;
use crate::report::sketch::{heat_colour, Anchor, Sketch};
use crate::report::svg::{render_line_plot, LinePlot, Scale, Series};
use crate::report::Artifacts;
use crate::study::powertrain::PowertrainStudy;

use super::run::PowertrainRun;
use super::JobError;

/// Every SVG of the run.
pub(super) fn figures(
    study: &PowertrainStudy,
    run: &PowertrainRun,
    out: &mut Artifacts,
) -> Result<(), JobError> {
    out.file("ked.svg", ked_heat_map(run));
    out.file("views.svg", three_views(study, run));
    out.file("placement.svg", placement_chart(study, run));
    for r in &run.responses {
        let series: Vec<Series> = study
            .system
            .mounts
            .iter()
            .enumerate()
            .map(|(i, m)| Series {
                label: m.name.clone(),
                points: r
                    .points
                    .iter()
                    .map(|p| (p.rpm, magnitude(&p.mount_forces[i])))
                    .collect(),
            })
            .collect();
        let title = format!("{}: force transmitted by each mount", r.excitation);
        let y_label = format!("|F| ({})", study.units.force());
        let svg = render_line_plot(&LinePlot {
            title: &title,
            x_label: "engine speed (rev/min)",
            y_label: &y_label,
            x_scale: Scale::Linear,
            y_scale: Scale::Log,
            series: &series,
            markers: &[],
        })?;
        out.file(format!("response_{}.svg", r.excitation), svg);
    }
    Ok(())
}

fn ked_heat_map(run: &PowertrainRun) -> String {
    let (cell_w, cell_h, left, top) = (52.0, 28.0, 110.0, 60.0);
    let n = run.modes.len() as f64;
    let panel = 6.0 * cell_w + 40.0;
    let mut s = Sketch::new(left + 2.0 * panel + 20.0, top + n * cell_h + 40.0);
    s.text(
        (10.0, 24.0),
        "Kinetic-energy distribution, % of each mode (dark = 100)",
        15.0,
        Anchor::Start,
    );
    for (p, title) in ["c.g. frame", "torque-roll-axis frame"].iter().enumerate() {
        let x0 = left + p as f64 * panel;
        s.text((x0 + 3.0 * cell_w, top - 24.0), title, 13.0, Anchor::Middle);
        for (j, d) in Direction::ALL.iter().enumerate() {
            s.text(
                (x0 + (j as f64 + 0.5) * cell_w, top - 6.0),
                d.name(),
                12.0,
                Anchor::Middle,
            );
        }
        for (k, m) in run.modes.iter().enumerate() {
            let y = top + k as f64 * cell_h;
            if p == 0 {
                s.text(
                    (10.0, y + 19.0),
                    &format!("{} ({:.2} Hz)", k + 1, m.frequency_hz),
                    12.0,
                    Anchor::Start,
                );
            }
            let ked = if p == 0 { m.ked } else { run.ked_tra[k] };
            for (j, share) in ked.iter().enumerate() {
                let x = x0 + j as f64 * cell_w;
                s.rect(x, y, cell_w, cell_h, &heat_colour(*share), Some("#999999"));
                let ink = if *share > 0.55 { "#ffffff" } else { "#000000" };
                let label = format!("{:.0}", 100.0 * share);
                s.text_in(
                    (x + cell_w / 2.0, y + 19.0),
                    &label,
                    12.0,
                    Anchor::Middle,
                    ink,
                );
            }
        }
    }
    s.finish()
}

/// A projection: which global components go right and up.
struct View {
    title: &'static str,
    right: usize,
    up: usize,
    right_label: &'static str,
    up_label: &'static str,
}

const VIEWS: [View; 3] = [
    View {
        title: "side (from the left)",
        right: 0,
        up: 2,
        right_label: "x forward",
        up_label: "z up",
    },
    View {
        title: "front (from ahead)",
        right: 1,
        up: 2,
        right_label: "y left",
        up_label: "z up",
    },
    View {
        title: "top (from above)",
        right: 0,
        up: 1,
        right_label: "x forward",
        up_label: "y left",
    },
];

const COLOURS: [&str; 3] = ["#2ca02c", "#9467bd", "#8c564b"];

fn three_views(study: &PowertrainStudy, run: &PowertrainRun) -> String {
    let (w, h, margin) = (360.0, 360.0, 40.0);
    let mut s = Sketch::new(3.0 * w, h + 70.0);
    s.text(
        (10.0, 22.0),
        "TRA (red), elastic axes (dashed), crankshaft (grey), mounts (circles), c.g. (black)",
        13.0,
        Anchor::Start,
    );
    let cg = study.system.bodies[0].centre_of_gravity;
    let mut pts: Vec<Vector3<f64>> = study.system.mounts.iter().map(|m| m.position).collect();
    pts.push(cg);
    let extent = pts.iter().map(|p| (p - cg).amax()).fold(1e-9, f64::max) * 1.3;
    for (v, view) in VIEWS.iter().enumerate() {
        let x0 = v as f64 * w;
        let scale = (w - 2.0 * margin) / (2.0 * extent);
        let to_px = |p: &Vector3<f64>| {
            (
                x0 + w / 2.0 + (p[view.right] - cg[view.right]) * scale,
                40.0 + h / 2.0 - (p[view.up] - cg[view.up]) * scale,
            )
        };
        s.rect(
            x0 + margin / 2.0,
            40.0 + margin / 2.0,
            w - margin,
            h - margin,
            "#ffffff",
            Some("#cccccc"),
        );
        s.text(
            (x0 + w / 2.0, 40.0 + h + 10.0),
            view.title,
            13.0,
            Anchor::Middle,
        );
        s.text(
            (x0 + w - margin, 40.0 + h - margin / 2.0 - 4.0),
            &format!("{} →", view.right_label),
            10.0,
            Anchor::End,
        );
        s.text(
            (x0 + margin, 40.0 + margin / 2.0 + 12.0),
            &format!("↑ {}", view.up_label),
            10.0,
            Anchor::Start,
        );
        let line = |s: &mut Sketch,
                    p: &Vector3<f64>,
                    d: &Vector3<f64>,
                    colour: &str,
                    width: f64,
                    dash: bool| {
            let a = to_px(&(p - d * extent));
            let b = to_px(&(p + d * extent));
            s.line(a, b, colour, width, dash);
        };
        line(&mut s, &cg, &study.crankshaft_axis, "#aaaaaa", 1.5, false);
        for (k, a) in run.elastic.axes.iter().enumerate() {
            line(&mut s, &a.point, &a.direction, COLOURS[k], 1.5, true);
        }
        line(
            &mut s,
            &run.tra.point,
            &run.tra.direction,
            "#d62728",
            2.5,
            false,
        );
        for m in &study.system.mounts {
            let p = to_px(&m.position);
            s.circle(p, 6.0, "#1f77b4");
            s.text((p.0 + 8.0, p.1 - 8.0), &m.name, 10.0, Anchor::Start);
        }
        s.circle(to_px(&cg), 4.0, "#000000");
    }
    for (k, c) in COLOURS.iter().enumerate() {
        s.line(
            (10.0 + 140.0 * k as f64, h + 62.0),
            (40.0 + 140.0 * k as f64, h + 62.0),
            c,
            1.5,
            true,
        );
        s.text(
            (45.0 + 140.0 * k as f64, h + 66.0),
            &format!("elastic axis {}", k + 1),
            11.0,
            Anchor::Start,
        );
    }
    s.finish()
}

fn placement_chart(study: &PowertrainStudy, run: &PowertrainRun) -> String {
    let idle = study.idle_firing_hz();
    let p = &study.placement;
    let top_hz = run
        .modes
        .iter()
        .map(|m| m.frequency_hz)
        .chain(p.bands.iter().map(|b| b.high_hz))
        .chain(std::iter::once(idle))
        .fold(1.0, f64::max)
        * 1.1;
    let (left, right, top, row) = (150.0, 40.0, 50.0, 34.0);
    let width = 860.0;
    let n = run.placement.len() as f64;
    let mut s = Sketch::new(width, top + n * row + 60.0);
    let x = |f: f64| left + f / top_hz * (width - left - right);
    s.text(
        (10.0, 24.0),
        "Mode frequencies against their bands (grey), Engles' 0.7 × idle and Pickford's 0.4 × idle",
        13.0,
        Anchor::Start,
    );
    for (k, r) in run.placement.iter().enumerate() {
        let y = top + k as f64 * row;
        s.text(
            (10.0, y + row / 2.0 + 4.0),
            &format!(
                "{} {} ({:.2} Hz)",
                r.mode,
                r.dominant.name(),
                r.frequency_hz
            ),
            12.0,
            Anchor::Start,
        );
        if let Some(b) = &r.band {
            s.rect(
                x(b.low_hz),
                y + 6.0,
                x(b.high_hz) - x(b.low_hz),
                row - 12.0,
                "#dddddd",
                None,
            );
        }
        let ok = r.in_band() && r.meets_ked();
        s.circle(
            (x(r.frequency_hz), y + row / 2.0),
            6.0,
            if ok { "#2ca02c" } else { "#d62728" },
        );
    }
    let bottom = top + n * row;
    let mut rule = |f: f64, label: &str, colour: &str| {
        s.line((x(f), top - 6.0), (x(f), bottom), colour, 1.5, true);
        s.text((x(f), bottom + 14.0), label, 10.0, Anchor::Middle);
    };
    rule(
        p.idle_factor * idle,
        &format!("{} × idle", p.idle_factor),
        "#d62728",
    );
    rule(
        p.pickford_factor * idle,
        &format!("{} × idle", p.pickford_factor),
        "#ff7f0e",
    );
    rule(idle, "idle firing", "#000000");
    if let Some((f, _)) = &p.wheel_hop {
        rule(*f, "wheel hop", "#1f77b4");
    }
    frequency_axis(&mut s, &x, (left, width - right), bottom, top_hz);
    s.finish()
}

/// Ticks of the placement chart's frequency axis: about this many round steps, whatever the
/// span (a fixed 10 Hz step drew a million ticks for a mode at 10 MHz).
const FREQUENCY_TICKS: usize = 8;

/// The frequency axis under the placement chart: 0, then round steps (1, 2 or 5 × 10ⁿ Hz,
/// [`nice_levels`]) up to `top_hz`.
fn frequency_axis(
    s: &mut Sketch,
    x: &dyn Fn(f64) -> f64,
    span: (f64, f64),
    bottom: f64,
    top_hz: f64,
) {
    s.line(
        (span.0, bottom + 24.0),
        (span.1, bottom + 24.0),
        "#000000",
        1.0,
        false,
    );
    let levels = nice_levels(0.0, top_hz, FREQUENCY_TICKS);
    let step = levels.first().copied().unwrap_or(top_hz);
    let decimals = (-step.log10().floor()).clamp(0.0, 15.0) as usize;
    for f in std::iter::once(0.0).chain(levels) {
        s.line(
            (x(f), bottom + 24.0),
            (x(f), bottom + 28.0),
            "#000000",
            1.0,
            false,
        );
        s.text(
            (x(f), bottom + 40.0),
            &format!("{f:.decimals$}"),
            10.0,
            Anchor::Middle,
        );
    }
    s.text((span.1, bottom + 54.0), "frequency (Hz)", 11.0, Anchor::End);
}
