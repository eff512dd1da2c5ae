//! The run's values under the names seeds and derived quantities use (`optimum.<variable>`,
//! `as_built.objective`, `den_hartog.tuning_hz` …): the one place those names are written.

use std::collections::BTreeMap;

use super::run::MountsRun;

/// Every named value of the run, the summary's quantities included.
pub fn named_values(r: &MountsRun) -> BTreeMap<String, f64> {
    let mut values = r.summary.clone();
    let mut put = |k: String, v: f64| {
        values.insert(k, v);
    };
    let (best, as_built, vars) = (r.best(), &r.as_built, &r.problem.variables);
    put("optimum.objective".into(), best.objective.value);
    put("optimum.objective_hz".into(), best.objective.at_hz);
    put("as_built.objective".into(), as_built.objective.value);
    for (i, v) in vars.iter().enumerate() {
        put(format!("optimum.{}", v.name), best.x[i]);
        put(format!("as_built.{}", v.name), as_built.x[i]);
    }
    for (c, (b, a)) in r
        .problem
        .constraints
        .iter()
        .zip(best.constraints.iter().zip(&as_built.constraints))
    {
        put(format!("optimum.{}", c.name), b.value);
        put(format!("as_built.{}", c.name), a.value);
    }
    for d in &r.estimates {
        put(
            format!("optimum.{}.damping_factor", d.name),
            d.damping_factor,
        );
        put(format!("optimum.{}.frequency_hz", d.name), d.frequency_hz);
    }
    for s in r.solvers() {
        let (name, o) = (s.algorithm.name(), &s.outcome);
        put(format!("{name}.objective"), o.best.objective.value);
        for (i, v) in vars.iter().enumerate() {
            put(format!("{name}.{}", v.name), o.best.x[i]);
        }
    }
    // The front's measures as the report reads them (× a named load case's amplitude).
    if let Some(p) = &r
        .pareto
        .as_ref()
        .map(|p| super::views::read_front(r.study, p))
    {
        let (n1, n2) = (&p.spec.first.name, &p.spec.second.name);
        if let Some(k) = p.knee.map(|k| &p.front[k]) {
            put(format!("pareto.knee.{n1}"), k.first);
            put(format!("pareto.knee.{n2}"), k.second);
            for (i, v) in vars.iter().enumerate() {
                put(format!("pareto.knee.{}", v.name), k.x[i]);
            }
        }
        if let Some((hv, _)) = p.hypervolume {
            put("pareto.hypervolume".into(), hv);
        }
        if let (Some(first), Some(last)) = (p.front.first(), p.front.last()) {
            for (i, v) in vars.iter().enumerate() {
                put(format!("pareto.{n1}_optimum.{}", v.name), first.x[i]);
                put(format!("pareto.{n2}_optimum.{}", v.name), last.x[i]);
            }
        }
        if let Some(g) = &p.grid {
            for (i, v) in vars.iter().enumerate() {
                put(format!("grid_{n1}.{}", v.name), g.first[i]);
                put(format!("grid_{n2}.{}", v.name), g.second[i]);
            }
        }
    }
    if let Some(dh) = &r.den_hartog {
        let f = &dh.formulas;
        let mut put = |k: &str, v: f64| put(format!("den_hartog.{k}"), v);
        put("mass_ratio", f.mass_ratio);
        put("main_hz", f.main_hz);
        put("tuning_hz", f.tuning_hz);
        put("optimum_stiffness", f.optimum_stiffness);
        put("damping_factor", f.damping_factor);
        put("optimum_rate", f.optimum_rate);
        put("fixed_point_magnification", f.fixed_point_magnification);
        put("installed_rate", f.installed_rate);
        put("installed_factor_main_basis", f.installed_factor_main_basis);
        put("installed_factor_own_basis", f.installed_factor_own_basis);
        if let Some(o) = dh.objective_at_formulas {
            put("objective", o);
        }
    }
    values
}
