//! The thesis's 'shake' arithmetic and the checks on it: the effective foundation mass of
//! A.2.6, Den Hartog's absorber optimum of A.4, the mode that a DOF dominates, the
//! dynamic-to-static mount stiffness ratio that puts that mode at a target frequency, and
//! the % decrease of an output's peak between two damping cases (Table 5.2).
//!
//! Neighbours: uses `analysis::frf`, `analysis::peaks`, `model`; used by
//! `commands::shake_summary`, `study::shake_sections`, `study::validate_shake`.

use crate::analysis::frf::{FrfEngine, SingularAt};
use crate::analysis::modes::{undamped_modes, UndampedMode};
use crate::analysis::peaks::band_maximum;
use crate::model::{DampingCase, Model, Network, Probe};

/// Where a Table 5.2 row looks for its peak.
#[derive(Clone, Debug, PartialEq)]
pub enum ReductionBand {
    /// A fixed band, Hz.
    Fixed(f64, f64),
    /// ±`relative` around the undamped mode with the largest share of `dof`.
    AroundMode {
        /// DOF name.
        dof: String,
        /// Relative half-width.
        relative: f64,
    },
}

/// A.2.6: m7 = w_r² m1 / (w_m² − w_r²), the foundation mass that turns a mass m1's
/// frequency on a rigid foundation w_r into w_m by Den Hartog's factor √((m1 + m7)/m7)
/// (a mass on springs on a FREE foundation mass m7).
pub fn effective_foundation_mass(mass: f64, rigid_hz: f64, measured_hz: f64) -> f64 {
    rigid_hz.powi(2) * mass / (measured_hz.powi(2) - rigid_hz.powi(2))
}

/// Den Hartog's optimum absorber (A.4): mass ratio μ = m1/m7, frequency ratio
/// f = 1/(1 + μ) (eq. A.4(1): w1 = w7·m7/(m7 + m1)), and damping η² = 3μ/8(1 + μ)³
/// (eq. A.4(5)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbsorberOptimum {
    /// μ = m1/m7.
    pub mass_ratio: f64,
    /// f = w1/w7 = 1/(1 + μ).
    pub frequency_ratio: f64,
    /// w1 optimum, Hz.
    pub optimum_hz: f64,
    /// η optimum.
    pub optimum_damping: f64,
}

/// Evaluate [`AbsorberOptimum`] for absorber mass m1 on main mass m7 of frequency w7 (Hz).
pub fn den_hartog(absorber_mass: f64, main_mass: f64, main_hz: f64) -> AbsorberOptimum {
    let mu = absorber_mass / main_mass;
    let f = 1.0 / (1.0 + mu);
    AbsorberOptimum {
        mass_ratio: mu,
        frequency_ratio: f,
        optimum_hz: main_hz * f,
        optimum_damping: (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt(),
    }
}

/// The undamped mode with the largest kinetic-energy share of DOF `dof` (`None` when the
/// model has no such DOF or the eigen-solve fails).
pub fn mode_dominated_by(model: &Model, dof: &str) -> Option<UndampedMode> {
    let d = model.dof_index(dof)?;
    undamped_modes(model)?
        .into_iter()
        .max_by(|a, b| a.energy_shares[d].total_cmp(&b.energy_shares[d]))
}

/// Why a stiffness fit has no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The network has no such connector or DOF.
    #[error("the model has no {0}")]
    Missing(String),
    /// The target is not reached on the mode the search started from.
    #[error("the mode dominated by `{dof}` moves from {low_hz:.3} Hz (static rates) only to {high_hz:.3} Hz before the ratio leaves {min}–{max} or another mode takes the largest share of `{dof}`: {target_hz} Hz is out of reach")]
    OutOfReach {
        /// DOF.
        dof: String,
        /// Frequency at the lowest ratio.
        low_hz: f64,
        /// Frequency at the highest ratio.
        high_hz: f64,
        /// Target.
        target_hz: f64,
        /// Lowest ratio.
        min: f64,
        /// Highest ratio.
        max: f64,
    },
}

/// Ratios [`fit_dynamic_ratio`] may reach: rubber's dynamic-to-static ratio lies well inside.
pub const RATIO_RANGE: (f64, f64) = (0.25, 8.0);

/// Among the undamped modes whose strain energy sits mostly (≥ half) in `connectors` — the
/// modes of what those connectors carry, the engine on its mounts — the one with the largest
/// kinetic-energy share of `dof`. (The share of `dof` alone would pick the body's bounce
/// mode, which carries the engine along, once the engine mode veers past an axle mode.)
pub fn mode_on_connectors(
    model: &Model,
    network: &Network,
    connectors: &[usize],
    dof: &str,
) -> Option<UndampedMode> {
    let d = model.dof_index(dof)?;
    let strain_share = |m: &UndampedMode| {
        let energy = |c: usize| {
            let b = &model.incidence[c];
            let defl: f64 = b.iter().zip(&m.shape).map(|(bi, p)| bi * p).sum();
            network.connectors[c].stiffness * defl * defl
        };
        let total: f64 = (0..network.connectors.len()).map(energy).sum();
        connectors.iter().map(|&c| energy(c)).sum::<f64>() / total
    };
    undamped_modes(model)?
        .into_iter()
        .filter(|m| strain_share(m) >= 0.5)
        .max_by(|a, b| a.energy_shares[d].total_cmp(&b.energy_shares[d]))
}

/// Frequency of [`mode_on_connectors`] with `connectors`' stiffness times `ratio`.
pub fn dominated_frequency_at(
    network: &Network,
    connectors: &[usize],
    ratio: f64,
    dof: &str,
) -> Result<f64, FitError> {
    let mut net = network.clone();
    for &c in connectors {
        net.connectors[c].stiffness *= ratio;
    }
    mode_on_connectors(&Model::assemble(&net), &net, connectors, dof)
        .map(|m| m.frequency_hz)
        .ok_or_else(|| {
            FitError::Missing(format!(
                "mode held mostly by the connectors with a share of `{dof}`"
            ))
        })
}

/// The dynamic-to-static ratio r on `connectors` (by name) that puts the mode they carry
/// (see [`mode_on_connectors`]) at `target_hz`. The search starts from the static rates (r = 1) and steps r by 2%
/// towards the target, so it stays on the mode it started from (far from r = 1 another mode
/// may take the largest share of the DOF); a jump of more than 20% in frequency between steps
/// means the dominated mode changed and is reported. The bracket found is then bisected to a
/// relative width of 1e-12.
pub fn fit_dynamic_ratio(
    network: &Network,
    connectors: &[String],
    dof: &str,
    target_hz: f64,
) -> Result<f64, FitError> {
    let idx = connectors
        .iter()
        .map(|c| {
            network
                .connector_index(c)
                .ok_or_else(|| FitError::Missing(format!("connector `{c}`")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let f = |r: f64| dominated_frequency_at(network, &idx, r, dof);
    let start = f(1.0)?;
    let step: f64 = if start < target_hz { 1.02 } else { 1.0 / 1.02 };
    let (mut a, mut fa) = (1.0, start);
    let out_of_reach = |low_hz: f64, high_hz: f64| FitError::OutOfReach {
        dof: dof.to_string(),
        low_hz,
        high_hz,
        target_hz,
        min: RATIO_RANGE.0,
        max: RATIO_RANGE.1,
    };
    let mut b;
    loop {
        if (fa - target_hz).abs() == 0.0 {
            return Ok(a);
        }
        b = a * step;
        if !(RATIO_RANGE.0..=RATIO_RANGE.1).contains(&b) {
            return Err(out_of_reach(start, fa));
        }
        let fb = f(b)?;
        if (fb - fa).abs() > 0.2 * fa {
            return Err(out_of_reach(start, fa));
        }
        if (fb - target_hz).signum() != (fa - target_hz).signum() {
            break;
        }
        (a, fa) = (b, fb);
    }
    let sign_a = (fa - target_hz).signum();
    while (b - a).abs() > 1e-12 * b {
        let mid = 0.5 * (a + b);
        if (f(mid)? - target_hz).signum() == sign_a {
            a = mid;
        } else {
            b = mid;
        }
    }
    Ok(0.5 * (a + b))
}

/// Assign each undamped mode to the row (a set of DOF names) whose DOFs carry the largest
/// summed kinetic-energy share; DOF names the model lacks count zero. Returns, per row, the
/// frequencies of its modes (descending, as the thesis writes "11.7 & 7.75").
pub fn modes_by_row(model: &Model, modes: &[UndampedMode], rows: &[Vec<String>]) -> Vec<Vec<f64>> {
    let idx: Vec<Vec<usize>> = rows
        .iter()
        .map(|r| r.iter().filter_map(|d| model.dof_index(d)).collect())
        .collect();
    let mut out = vec![Vec::new(); rows.len()];
    for m in modes {
        let share = |r: &Vec<usize>| r.iter().map(|&d| m.energy_shares[d]).sum::<f64>();
        let best = idx
            .iter()
            .enumerate()
            .map(|(i, r)| (i, share(r)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, s)) = best {
            if s > 0.0 {
                out[i].push(m.frequency_hz);
            }
        }
    }
    for v in &mut out {
        v.sort_by(|a, b| b.total_cmp(a));
    }
    out
}

/// One Table 5.2 entry: the band maximum of an output in two cases.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reduction {
    /// Band searched, Hz.
    pub band: (f64, f64),
    /// Peak frequency and |H| in the lightly damped case.
    pub from: (f64, f64),
    /// Peak frequency and |H| in the damped case.
    pub to: (f64, f64),
    /// 100 (|H|from − |H|to)/|H|from.
    pub decrease_percent: f64,
}

/// The % decrease of `output`'s band maximum from case `from` to case `to`; `None` when the
/// band is defined by a DOF the model lacks.
pub fn mobility_reduction(
    model: &Model,
    network: &Network,
    load: &nalgebra::DVector<f64>,
    output: &Probe,
    cases: (&DampingCase, &DampingCase),
    band: &ReductionBand,
) -> Result<Option<Reduction>, SingularAt> {
    let (lo, hi) = match band {
        ReductionBand::Fixed(lo, hi) => (*lo, *hi),
        ReductionBand::AroundMode { dof, relative } => match mode_dominated_by(model, dof) {
            Some(m) => (
                m.frequency_hz * (1.0 - relative),
                m.frequency_hz * (1.0 + relative),
            ),
            None => return Ok(None),
        },
    };
    let probes = std::slice::from_ref(output);
    let peak = |case: &DampingCase| {
        band_maximum(
            &FrfEngine::new(model, network, case, load, probes),
            0,
            lo,
            hi,
        )
    };
    let (p, q) = (peak(cases.0)?, peak(cases.1)?);
    Ok(Some(Reduction {
        band: (lo, hi),
        from: (p.frequency_hz, p.magnitude),
        to: (q.frequency_hz, q.magnitude),
        decrease_percent: 100.0 * (p.magnitude - q.magnitude) / p.magnitude,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn den_hartog_free_mass_factor_inverts() {
        // m7 from the shift, then the shifted frequency back from Den Hartog's factor.
        let m7 = effective_foundation_mass(1.0, 10.0, 12.0);
        assert!((10.0 * ((1.0 + m7) / m7).sqrt() - 12.0).abs() < 1e-12);
        let o = den_hartog(1.0, 4.0, 20.0);
        assert!((o.optimum_hz - 16.0).abs() < 1e-12);
        assert!((o.optimum_damping.powi(2) - 0.75 / (8.0 * 1.25f64.powi(3))).abs() < 1e-15);
    }
}
