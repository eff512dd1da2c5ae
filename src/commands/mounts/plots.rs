//! The Den Hartog section of `optimise mounts`, from the run's values (the carpets and the
//! front: [`super::views`]).

use std::f64::consts::PI;

use crate::analysis::den_hartog::{damping_factor_on, own_damping_factor, tuning_hz};
use crate::report::markdown::Markdown;
use crate::report::table::{labelled, plain, sig, Table};

use super::run::{DenHartogRun, MountsRun};

/// The report's Den Hartog section: the paragraph and [`den_hartog_table`]. Every number,
/// unit and name in it comes from the study (issue 20 item 2): the main mass's frequency
/// from the formulas, units from `[study] units`, body and connector names from the network,
/// the as-built column from `[study] as_built_label`.
pub fn den_hartog_section(dh: &DenHartogRun, r: &MountsRun, obj_unit: &str, md: &mut Markdown) {
    let study = r.study;
    let (main, absorber) = study
        .den_hartog
        .as_ref()
        .map_or(("main mass", "absorber"), |d| {
            (
                study.network.bodies[d.main].name.as_str(),
                study.network.bodies[d.absorber].name.as_str(),
            )
        });
    md.heading("Den Hartog's absorber formulas against the numerical optimum");
    md.para(&format!(
        "Den Hartog refers his damping factor to c_c = 2·m1·ω7 (m1 the absorber `{absorber}`, \
         ω7 the main mass `{main}`'s frequency on its spring, {} Hz); the absorber's own damping \
         factor refers to 2·m1·ω1 (ω1 the absorber on its own spring). The rates below put both \
         on one basis, {}.",
        plain(dh.formulas.main_hz),
        study.units.damping()
    ));
    md.table(&den_hartog_table(dh, r, obj_unit));
}

/// Den Hartog's design, the numerical optimum and the as-built design side by side.
pub fn den_hartog_table(dh: &DenHartogRun, r: &MountsRun, obj_unit: &str) -> Table {
    let study = r.study;
    let u = study.units;
    let f = &dh.formulas;
    let m_abs = dh.absorber_mass;
    let w_main = 2.0 * PI * f.main_hz;
    let (k_opt, c_opt, k_built) = (dh.optimum_stiffness, dh.optimum_rate, dh.built_stiffness);
    let installed = f.installed_rate;
    let spring = study.den_hartog.as_ref().map_or("absorber spring", |d| {
        study.network.connectors[d.absorber_spring].name.as_str()
    });
    let mut t = Table::new(&[
        "",
        "Den Hartog's formulas",
        "numerical minimax optimum",
        &study.as_built_label,
    ]);
    t.push(vec![
        "absorber tuning (Hz)".into(),
        sig(f.tuning_hz, 4),
        sig(tuning_hz(k_opt, m_abs), 4),
        sig(tuning_hz(k_built, m_abs), 4),
    ]);
    t.push(vec![
        format!("{spring} stiffness ({})", u.stiffness()),
        sig(f.optimum_stiffness, 4),
        sig(k_opt, 4),
        sig(k_built, 4),
    ]);
    t.push(vec![
        format!("{spring} damping rate ({})", u.damping()),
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
        "damping factor on 2·m1·ω1".into(),
        sig(own(f.optimum_rate, f.optimum_stiffness), 3),
        sig(own(c_opt, k_opt), 3),
        sig(own(installed, k_built), 3),
    ]);
    let objective = &study.outputs[r.problem.objective.measure.output].name;
    let normalised = r.problem.objective.measure.normalise_static;
    t.push(vec![
        if normalised {
            format!("objective: peak of {objective} over its static value")
        } else {
            labelled(&format!("objective: peak of {objective}"), obj_unit)
        },
        dh.objective_at_formulas
            .map_or_else(|| "not expressible by the variables".into(), |v| sig(v, 4)),
        sig(r.best().objective.value, 4),
        sig(r.as_built.objective.value, 4),
    ]);
    // The fixed points bound the peak of the displacement over its static value: beside the
    // objective only when the objective is that same ratio.
    if normalised {
        t.push(vec![
            "fixed points √(1 + 2/μ), over the static value".into(),
            sig(f.fixed_point_magnification, 4),
            String::new(),
            String::new(),
        ]);
    }
    t
}
