//! The carpet, the comfort/safety front and the Den Hartog table of `optimise mounts`, from
//! the run's values: carpet.csv/svg, pareto.csv/svg and their sections of report.md.

use std::f64::consts::PI;

use crate::analysis::den_hartog::{damping_factor_on, own_damping_factor, tuning_hz};
use crate::optimise::problem::MeasureKind;
use crate::report::carpet::{render_carpet, CarpetPlot};
use crate::report::markdown::Markdown;
use crate::report::svg::{render_line_plot, LinePlot, Marker, Scale, Series};
use crate::report::table::{num, sig, Table};
use crate::report::Artifacts;

use super::super::JobError;
use super::run::{CarpetRun, DenHartogRun, MountsRun, ParetoRun};
use crate::model::response_unit_under;

/// Add the carpet and front files and their report sections, where the run has them.
pub fn carpet_and_front(
    r: &MountsRun,
    out: &mut Artifacts,
    md: &mut Markdown,
) -> Result<(), JobError> {
    if let Some(c) = &r.carpet {
        let (csv, svg) = carpet_files(r, c)?;
        out.file("carpet.csv", csv);
        out.file("carpet.svg", svg);
        md.heading("Carpet").image("carpet", "carpet.svg");
    }
    if let Some(p) = &r.pareto {
        let (csv, svg) = pareto_files(r, p)?;
        out.file("pareto.csv", csv);
        out.file("pareto.svg", svg);
        md.heading("Comfort and safety")
            .image("pareto", "pareto.svg");
        if let Some(k) = &p.knee {
            md.para(&format!(
                "{} non-dominated designs. Knee (farthest from the line joining the extremes, both axes scaled to the front): comfort {}, safety {}, at {}.",
                p.front.len(),
                sig(k.comfort, 4),
                sig(k.safety, 4),
                r.problem.variables.iter().zip(&k.x).map(|(v, x)| format!("{} = {}", v.name, sig(*x, 4))).collect::<Vec<_>>().join(", ")
            ));
        }
    }
    Ok(())
}

fn carpet_files(r: &MountsRun, c: &CarpetRun) -> Result<(Vec<u8>, String), JobError> {
    let (sx, sy) = (c.spec.x, c.spec.y);
    let mut header: Vec<String> = vec!["x".into(), "y".into(), "objective".into()];
    header.extend(r.problem.constraints.iter().map(|k| k.name.clone()));
    header.push("feasible".into());
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    for e in &c.evaluations {
        let mut row = vec![num(e.x[sx]), num(e.x[sy]), num(e.objective.value)];
        row.extend(e.constraints.iter().map(|k| num(k.value)));
        row.push(if e.feasible() { "1" } else { "0" }.into());
        t.push(row);
    }
    let objective: Vec<f64> = c.evaluations.iter().map(|e| e.objective.value).collect();
    let feasible: Vec<bool> = c.evaluations.iter().map(|e| e.feasible()).collect();
    let (vx, vy) = (&r.problem.variables[sx], &r.problem.variables[sy]);
    let fx = |u: f64| vx.to_physical(u);
    let fy = |u: f64| vy.to_physical(u);
    let markers = vec![
        (c.optimum_unit.0, c.optimum_unit.1, "optimum".to_string()),
        (
            c.as_built_unit.0,
            c.as_built_unit.1,
            r.study.as_built_label.clone(),
        ),
    ];
    let title = format!(
        "objective over {} × {} (others at the optimum)",
        vx.name, vy.name
    );
    let x_label = format!("{} {}", vx.name, vx.unit);
    let y_label = format!("{} {}", vy.name, vy.unit);
    let svg = render_carpet(&CarpetPlot {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        resolution: c.spec.resolution,
        objective: &objective,
        feasible: &feasible,
        x_value: &fx,
        y_value: &fy,
        markers: &markers,
    })?;
    Ok((t.to_csv(), svg))
}

fn pareto_files(r: &MountsRun, p: &ParetoRun) -> Result<(Vec<u8>, String), JobError> {
    let study = r.study;
    let mut header: Vec<String> = vec!["comfort".into(), "safety".into()];
    header.extend(r.problem.variables.iter().map(|v| v.name.clone()));
    header.push("knee".into());
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&h);
    let knee = p.knee.as_ref();
    for f in &p.front {
        let mut row = vec![num(f.comfort), num(f.safety)];
        row.extend(f.x.iter().map(|v| num(*v)));
        row.push(if knee == Some(f) { "1" } else { "0" }.into());
        t.push(row);
    }
    let find = |x: &[f64]| p.all.iter().find(|a| a.x == x);
    let mut markers = Vec::new();
    if let Some(k) = knee {
        markers.push(Marker {
            x: k.comfort,
            y: k.safety,
            label: "knee".into(),
        });
    }
    for (x, label) in [
        (&r.as_built.x, study.as_built_label.as_str()),
        (&r.best().x, "optimum"),
    ] {
        if let Some(a) = find(x) {
            markers.push(Marker {
                x: a.comfort,
                y: a.safety,
                label: label.into(),
            });
        }
    }
    let series = vec![Series {
        label: "non-dominated front".into(),
        points: p.front.iter().map(|f| (f.comfort, f.safety)).collect(),
    }];
    let axis = |what: &str, m: &crate::optimise::problem::Measure| {
        let unit = response_unit_under(
            study.units,
            &study.outputs[m.output],
            &study.load_cases[m.load_case],
        );
        let kind = if m.kind == MeasureKind::Peak {
            "peak"
        } else {
            "RMS"
        };
        format!(
            "{what}: {kind} of {} ({unit})",
            study.outputs[m.output].name
        )
    };
    let x_label = axis("comfort", &p.spec.comfort);
    let y_label = axis("safety", &p.spec.safety);
    let title = format!("{}: comfort vs safety", study.name);
    let svg = render_line_plot(&LinePlot {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: &series,
        markers: &markers,
    })?;
    Ok((t.to_csv(), svg))
}

/// Den Hartog's design, the numerical optimum and the as-built design side by side.
pub fn den_hartog_table(dh: &DenHartogRun, r: &MountsRun) -> Table {
    let f = &dh.formulas;
    let m_abs = dh.absorber_mass;
    let w_main = 2.0 * PI * f.main_hz;
    let (k_opt, c_opt, k_built) = (dh.optimum_stiffness, dh.optimum_rate, dh.built_stiffness);
    let installed = f.installed_rate;
    let mut t = Table::new(&[
        "",
        "Den Hartog (A.4(1), (5))",
        "numerical minimax optimum",
        "as built (Table 3.1)",
    ]);
    t.push(vec![
        "absorber tuning (Hz)".into(),
        sig(f.tuning_hz, 4),
        sig(tuning_hz(k_opt, m_abs), 4),
        sig(tuning_hz(k_built, m_abs), 4),
    ]);
    t.push(vec![
        "mount stiffness (lbf/in)".into(),
        sig(f.optimum_stiffness, 4),
        sig(k_opt, 4),
        sig(k_built, 4),
    ]);
    t.push(vec![
        "mount damping rate (lbf·s/in)".into(),
        sig(f.optimum_rate, 4),
        sig(c_opt, 4),
        sig(installed, 4),
    ]);
    let main_basis = |c: f64| damping_factor_on(c, m_abs, w_main);
    t.push(vec![
        "damping factor on 2·m1·ω7".into(),
        sig(f.damping_factor, 3),
        sig(main_basis(c_opt), 3),
        sig(main_basis(installed), 3),
    ]);
    let own = |c: f64, k: f64| own_damping_factor(c, k, m_abs);
    t.push(vec![
        "damping factor on 2·m1·ω1 (eq. 3.4(6))".into(),
        sig(own(f.optimum_rate, f.optimum_stiffness), 3),
        sig(own(c_opt, k_opt), 3),
        sig(own(installed, k_built), 3),
    ]);
    t.push(vec![
        "peak of z7/z7,static (A.4(3))".into(),
        format!(
            "{} (fixed points √(1 + 2/μ) = {})",
            sig(dh.objective_at_formulas.unwrap_or(f64::NAN), 4),
            sig(f.fixed_point_magnification, 4)
        ),
        sig(r.best().objective.value, 4),
        sig(r.as_built.objective.value, 4),
    ]);
    t
}
