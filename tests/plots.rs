//! Issue 12, class 13: plots an engineer can read. Curves keep sub-pixel precision; peak
//! labels on the shipped studies' FRF plots clear each other and the legend; FRF plots have a
//! phase panel and the §3.8.2 3 Hz damping-rate switch marked; axes name units; `frf
//! --dense` writes the plotted curve; long road runs are drawn as r.m.s. and a spectrum.

mod common;

use std::path::Path;

use common::optimise;
use shake::report::svg::{render_line_plot, LinePlot, PixelBox, Scale, Series};

/// `(class, box)` of every element carrying a `data-box` attribute.
fn boxes(svg: &str) -> Vec<(String, PixelBox)> {
    let mut out = Vec::new();
    for piece in svg.split("<g class=\"").skip(1) {
        let Some((class, rest)) = piece.split_once('"') else {
            continue;
        };
        let Some(attr) = rest
            .strip_prefix(" data-box=\"")
            .and_then(|r| r.split_once('"'))
        else {
            continue;
        };
        let v: Vec<f64> = attr.0.split(' ').map(|x| x.parse().unwrap()).collect();
        out.push((
            class.to_string(),
            PixelBox {
                x0: v[0],
                y0: v[1],
                x1: v[2],
                y1: v[3],
            },
        ));
    }
    out
}

/// The vertices of every `<path class="curve" d="…">`.
fn curve_paths(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<path class=\"curve\" d=\"")
        .skip(1)
        .map(|p| {
            let d = p.split('"').next().unwrap();
            d.split(['M', 'L'])
                .map(str::trim)
                .filter(|s| !s.is_empty() && *s != "h0")
                .map(|s| {
                    let s = s.trim_end_matches(" h0");
                    let (x, y) = s.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

fn distance_to_polyline(p: (f64, f64), line: &[(f64, f64)]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            ((p.0 - a.0 - t * dx).powi(2) + (p.1 - a.1 - t * dy).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn curves_keep_sub_pixel_precision() {
    // A sine over 0..10 on linear axes: each axis is padded by 5 % of its span (documented
    // in render_line_plot), so the expected pixel follows from the plotting area alone.
    let points: Vec<(f64, f64)> = (0..=400)
        .map(|i| {
            let x = i as f64 / 40.0;
            (x, (1.3 * x).sin())
        })
        .collect();
    let series = [Series {
        label: "sine".into(),
        points: points.clone(),
    }];
    let svg = render_line_plot(&LinePlot {
        title: "precision",
        x_label: "x, s",
        y_label: "y, m",
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: &series,
        markers: &[],
    })
    .unwrap();
    let area = boxes(&svg)
        .into_iter()
        .find(|(c, _)| c == "plot-area")
        .expect("the plotting area is recorded")
        .1;
    let (y_lo, y_hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (x0, x1) = (-0.5, 10.5);
    let pad = 0.05 * (y_hi - y_lo);
    let (y0, y1) = (y_lo - pad, y_hi + pad);
    let pixel = |(x, y): (f64, f64)| {
        (
            area.x0 + (area.x1 - area.x0) * (x - x0) / (x1 - x0),
            area.y1 - (area.y1 - area.y0) * (y - y0) / (y1 - y0),
        )
    };
    let paths = curve_paths(&svg);
    assert_eq!(paths.len(), 1);
    let drawn = &paths[0];
    assert!(
        drawn
            .iter()
            .any(|&(x, y)| x.fract() != 0.0 || y.fract() != 0.0),
        "coordinates are whole pixels"
    );
    let worst = points
        .iter()
        .map(|&p| distance_to_polyline(pixel(p), drawn))
        .fold(0.0, f64::max);
    assert!(
        worst < 0.05,
        "a data point is {worst} px off the drawn curve"
    );
}

const FRF_STUDIES: [&str; 4] = [
    "hillman_minx_1968",
    "hillman_minx_1968_shake",
    "quarter_car_a3",
    "shake_absorber_a4",
];

#[test]
fn shipped_frf_plots_have_clear_labels_a_phase_panel_and_units() {
    for stem in FRF_STUDIES {
        let dir = common::scratch_dir(&format!("plots_{stem}"));
        let study = format!("studies/{stem}.toml");
        let run = optimise(&["frf", &study, "--out", dir.to_str().unwrap()]);
        assert_eq!(run.code, 0, "{stem}: {}", run.stderr);
        let mut plots = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if !(name.starts_with("frf_") && name.ends_with(".svg")) {
                continue;
            }
            plots += 1;
            let svg = std::fs::read_to_string(&path).unwrap();
            check_layout(&format!("{stem}/{name}"), &svg);
            assert!(
                svg.contains("phase, degrees"),
                "{stem}/{name}: no phase panel"
            );
            assert!(svg.contains("class=\"phase-curve\""), "{stem}/{name}");
            assert!(
                !svg.contains("per unit force"),
                "{stem}/{name}: unit missing"
            );
            if stem.starts_with("hillman") {
                // Table 3.1's suspension rates switch below 3 Hz (§3.8.2).
                assert!(
                    svg.contains("damping rates switch, 3 Hz"),
                    "{stem}/{name}: no 3 Hz line"
                );
            }
        }
        assert!(plots > 0, "{stem}: no FRF plots");
    }
}

/// Labels inside the plotting area, clear of each other, the legend and line labels.
fn check_layout(what: &str, svg: &str) {
    let all = boxes(svg);
    let area = all.iter().find(|(c, _)| c == "plot-area").unwrap().1;
    let labels: Vec<PixelBox> = all
        .iter()
        .filter(|(c, _)| c == "marker-label")
        .map(|b| b.1)
        .collect();
    let others: Vec<&(String, PixelBox)> = all
        .iter()
        .filter(|(c, _)| c == "legend" || c == "line-label")
        .collect();
    assert!(all.iter().any(|(c, _)| c == "legend"), "{what}: no legend");
    for (i, a) in labels.iter().enumerate() {
        assert!(area.contains(a), "{what}: label {a:?} leaves the plot");
        for (c, o) in &others {
            assert!(!a.intersects(o), "{what}: label {a:?} under the {c} {o:?}");
        }
        for b in &labels[i + 1..] {
            assert!(!a.intersects(b), "{what}: labels {a:?} and {b:?} overprint");
        }
    }
}

#[test]
fn dense_frf_csv_carries_the_plotted_curve() {
    let rows = |dense: bool| {
        let dir = common::scratch_dir(&format!("plots_dense_{dense}"));
        let mut args = vec![
            "frf",
            "studies/quarter_car_a3.toml",
            "--out",
            dir.to_str().unwrap(),
        ];
        if dense {
            args.push("--dense");
        }
        let run = optimise(&args);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let text = std::fs::read_to_string(dir.join("frf.csv")).unwrap();
        let f: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
            .collect();
        f
    };
    let (grid, dense) = (rows(false), rows(true));
    assert!(
        dense.len() > 3 * grid.len(),
        "{} vs {}",
        dense.len(),
        grid.len()
    );
    for f in &grid {
        assert!(dense.contains(f), "grid frequency {f} missing from --dense");
    }
}

#[test]
fn long_road_run_is_drawn_as_rms_and_spectrum() {
    // 10 s at 320 Hz = 3201 samples, past the 2000-sample limit.
    let dir = common::scratch_dir("plots_road");
    let run = optimise(&[
        "simulate",
        "studies/quarter_car_road.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let force = std::fs::read_to_string(dir.join("simulation_force.svg")).unwrap();
    assert!(force.contains("running r.m.s. over 1 s"), "no r.m.s. plot");
    assert!(force.contains("whole record"));
    let spectrum = std::fs::read_to_string(dir.join("simulation_force_spectrum.svg")).unwrap();
    assert!(spectrum.contains("frequency, Hz") && spectrum.contains("amplitude of"));
    // The drop test's 1601 samples stay a time history.
    let drop = common::scratch_dir("plots_drop");
    let run = optimise(&[
        "simulate",
        "studies/hillman_minx_1968.toml",
        "--out",
        drop.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(!Path::new(&drop.join("simulation_force_spectrum.svg")).exists());
}
