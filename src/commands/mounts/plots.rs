//! The Den Hartog table of `optimise mounts`, from the run's values (the carpets and the
//! front: [`super::views`]).

use std::f64::consts::PI;

use crate::analysis::den_hartog::{damping_factor_on, own_damping_factor, tuning_hz};
use crate::report::table::{sig, Table};

use super::run::{DenHartogRun, MountsRun};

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
