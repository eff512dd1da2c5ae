//! The layout problem's constraints, each a set of points g ≤ 0 with its quantity and limit
//! (issue 13 item 5): the band of the mode each direction dominates, every mode below a
//! ceiling (Engles' 0.7 × idle), neighbouring modes apart by a frequency step or ratio, every
//! mode clear of wheel hop, the static sag, and the largest static load and deflection of any
//! mount under the static load cases (the weight; the weight and the drive torque).
//!
//! Normalised values: an upper limit L of a value v is g = v/L − 1, a lower limit
//! g = 1 − v/L (the band's lower edge keeps its f_low/f − 1, the same to first order at the
//! edge). Gradients come from [`super::sensitivity`]: frequencies dλ = φᵀ∂Kφ, static
//! deflections dq = −K⁻¹∂K q, a mount's deflection d = T q and force F = k d with
//! dd = ∂T q + T dq, dF = ∂k d + k dd, and d|v| = v·dv/|v|. `tests/powertrain_limits.rs`
//! checks each against central differences.
//!
//! Neighbours: the problem and design of [`super::powertrain`].

use nalgebra::Vector3;

use super::sensitivity::Sensitivities;
use super::transmitted::TransmittedForceLimit;
use super::{LayoutDesign, LayoutProblem};

/// What a constraint's value measures (for its unit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A frequency, Hz.
    Frequency,
    /// A ratio of frequencies (1).
    Ratio,
    /// A length (the study's unit).
    Length,
    /// A force (the study's unit).
    Force,
}

/// A constraint as a table names it.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitInfo {
    /// Name for tables.
    pub name: String,
    /// What its value measures.
    pub quantity: Quantity,
    /// The limit, in the quantity's unit.
    pub limit: f64,
    /// True for an upper limit (value ≤ limit), false for a lower one.
    pub upper: bool,
}

/// The optional constraints beyond bands, ceiling and sag.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LayoutLimits {
    /// Neighbouring modes at least this far apart, Hz.
    pub separation_hz: Option<f64>,
    /// Neighbouring modes at least this ratio apart (> 1).
    pub separation_ratio: Option<f64>,
    /// (wheel-hop frequency, clearance), Hz: every mode at least the clearance from it.
    pub wheel_hop: Option<(f64, f64)>,
    /// Largest static force magnitude at any mount.
    pub mount_load: Option<f64>,
    /// Largest static deflection magnitude of any mount.
    pub mount_deflection: Option<f64>,
    /// The static load cases the mount limits apply to: (name, [force; moment] at the c.g.).
    pub static_loads: Vec<(String, [f64; 6])>,
    /// Peak force transmitted through mounts over an rpm range.
    pub transmitted_force: Option<TransmittedForceLimit>,
}

/// One point of a constraint: its value in the constraint's quantity, its normalised g and
/// (when asked for) ∇g in the unit cube.
pub(crate) struct Point {
    pub(crate) value: f64,
    pub(crate) g: f64,
    pub(crate) grad: Vec<f64>,
}

fn upper(value: f64, limit: f64, dvalue: Option<Vec<f64>>) -> Point {
    Point {
        value,
        g: value / limit - 1.0,
        grad: dvalue.map_or(Vec::new(), |d| d.iter().map(|x| x / limit).collect()),
    }
}

fn lower(value: f64, limit: f64, dvalue: Option<Vec<f64>>) -> Point {
    Point {
        value,
        g: 1.0 - value / limit,
        grad: dvalue.map_or(Vec::new(), |d| d.iter().map(|x| -x / limit).collect()),
    }
}

/// Magnitude of v and, given dv per variable, its gradient v·dv/|v|.
fn magnitude(v: &Vector3<f64>, dv: Option<Vec<Vector3<f64>>>) -> (f64, Option<Vec<f64>>) {
    let m = v.norm();
    let g = dv.map(|dv| {
        dv.iter()
            .map(|d| if m > 0.0 { v.dot(d) / m } else { 0.0 })
            .collect()
    });
    (m, g)
}

impl LayoutProblem {
    /// Every constraint's name, quantity and limit, in the problem's order.
    pub fn limit_info(&self) -> Vec<LimitInfo> {
        let info = |name: String, quantity, limit, upper| LimitInfo {
            name,
            quantity,
            limit,
            upper,
        };
        let mut out = Vec::new();
        for b in &self.bands {
            let d = b.direction.name();
            out.push(info(
                format!("{d} mode ≥ {} Hz", b.low_hz),
                Quantity::Frequency,
                b.low_hz,
                false,
            ));
            out.push(info(
                format!("{d} mode ≤ {} Hz", b.high_hz),
                Quantity::Frequency,
                b.high_hz,
                true,
            ));
        }
        if let Some(c) = self.ceiling_hz {
            out.push(info(
                format!("every mode ≤ {c:.4} Hz (Engles)"),
                Quantity::Frequency,
                c,
                true,
            ));
        }
        if let Some((_, s)) = self.sag {
            out.push(info(format!("static sag ≤ {s}"), Quantity::Length, s, true));
        }
        let l = &self.limits;
        if let Some(h) = l.separation_hz {
            out.push(info(
                format!("neighbouring modes ≥ {h} Hz apart"),
                Quantity::Frequency,
                h,
                false,
            ));
        }
        if let Some(r) = l.separation_ratio {
            out.push(info(
                format!("neighbouring modes' ratio ≥ {r}"),
                Quantity::Ratio,
                r,
                false,
            ));
        }
        if let Some((hop, c)) = l.wheel_hop {
            out.push(info(
                format!("every mode ≥ {c} Hz from wheel hop ({hop} Hz)"),
                Quantity::Frequency,
                c,
                false,
            ));
        }
        if let Some(f) = l.mount_load {
            out.push(info(
                format!("static load of every mount ≤ {f}"),
                Quantity::Force,
                f,
                true,
            ));
        }
        if let Some(x) = l.mount_deflection {
            out.push(info(
                format!("static deflection of every mount ≤ {x}"),
                Quantity::Length,
                x,
                true,
            ));
        }
        if let Some(t) = &l.transmitted_force {
            let (lo, hi) = (t.rpm[0], t.rpm[t.rpm.len() - 1]);
            out.push(info(
                format!("peak transmitted force {lo}–{hi} rev/min ≤ {:.6}", t.limit),
                Quantity::Force,
                t.limit,
                true,
            ));
        }
        out
    }

    /// Every constraint's value at `d` in its quantity: the value of its worst point (largest
    /// g), in the order of [`LayoutProblem::limit_info`].
    pub fn limit_values(&self, d: &LayoutDesign) -> Vec<f64> {
        self.limit_points(d, None)
            .iter()
            .map(|c| {
                c.iter()
                    .max_by(|a, b| a.g.total_cmp(&b.g))
                    .map_or(f64::NAN, |p| p.value)
            })
            .collect()
    }

    /// Every constraint's points at `d`, with gradients when `sens` is given.
    pub(crate) fn limit_points(
        &self,
        d: &LayoutDesign,
        sens: Option<&Sensitivities>,
    ) -> Vec<Vec<Point>> {
        let f = d.frequencies_hz();
        let df = |k: usize| sens.map(|s| s.frequency[k].clone());
        let mut out = Vec::new();
        for b in &self.bands {
            let k = d.mode_of(b.direction);
            out.push(vec![Point {
                value: f[k],
                g: b.low_hz / f[k] - 1.0,
                grad: df(k).map_or(Vec::new(), |g| {
                    g.iter().map(|x| -b.low_hz / (f[k] * f[k]) * x).collect()
                }),
            }]);
            out.push(vec![upper(f[k], b.high_hz, df(k))]);
        }
        if let Some(c) = self.ceiling_hz {
            out.push((0..f.len()).map(|k| upper(f[k], c, df(k))).collect());
        }
        if let Some((_, limit)) = self.sag {
            let sign = d.deflection[2].signum();
            let g = sens.map(|s| s.sag.iter().map(|x| sign * x).collect());
            out.push(vec![upper(d.deflection[2].abs(), limit, g)]);
        }
        self.separation_points(d, &f, sens, &mut out);
        self.mount_points(d, sens, &mut out);
        if let Some(t) = &self.limits.transmitted_force {
            let grads = sens
                .and_then(|s| t.gradients(self, &d.system, s.mount_derivatives(), &d.force_peaks));
            out.push(
                d.force_peaks
                    .iter()
                    .enumerate()
                    .map(|(k, p)| upper(p.force, t.limit, grads.as_ref().map(|g| g[k].clone())))
                    .collect(),
            );
        }
        out
    }

    fn separation_points(
        &self,
        _d: &LayoutDesign,
        f: &[f64],
        sens: Option<&Sensitivities>,
        out: &mut Vec<Vec<Point>>,
    ) {
        let l = &self.limits;
        let pair = |k: usize, a: f64, b: f64| {
            sens.map(|s| {
                (0..s.frequency[k].len())
                    .map(|j| a * s.frequency[k + 1][j] + b * s.frequency[k][j])
                    .collect::<Vec<f64>>()
            })
        };
        if let Some(h) = l.separation_hz {
            out.push(
                (0..f.len() - 1)
                    .map(|k| lower(f[k + 1] - f[k], h, pair(k, 1.0, -1.0)))
                    .collect(),
            );
        }
        if let Some(r) = l.separation_ratio {
            out.push(
                (0..f.len() - 1)
                    .map(|k| {
                        let ratio = f[k + 1] / f[k];
                        lower(ratio, r, pair(k, 1.0 / f[k], -ratio / f[k]))
                    })
                    .collect(),
            );
        }
        if let Some((hop, c)) = l.wheel_hop {
            out.push(
                (0..f.len())
                    .map(|k| {
                        let s = (f[k] - hop).signum();
                        let g = sens.map(|x| x.frequency[k].iter().map(|v| s * v).collect());
                        lower((f[k] - hop).abs(), c, g)
                    })
                    .collect(),
            );
        }
    }

    fn mount_points(
        &self,
        d: &LayoutDesign,
        sens: Option<&Sensitivities>,
        out: &mut Vec<Vec<Point>>,
    ) {
        let l = &self.limits;
        if l.mount_load.is_none() && l.mount_deflection.is_none() {
            return;
        }
        let (mut loads, mut deflections) = (Vec::new(), Vec::new());
        for (c, q) in d.statics.iter().enumerate() {
            for (m, mount) in d.system.mounts.iter().enumerate() {
                let t = d.system.mount_deflection_map(mount);
                let dm = &t * q;
                let dm = Vector3::new(dm[0], dm[1], dm[2]);
                let k = mount.stiffness();
                let force = k * dm;
                let dd = sens.map(|s| s.mount_deflection(c, m, &t, q));
                let dforce = sens.zip(dd.as_ref()).map(|(s, dd)| {
                    dd.iter()
                        .enumerate()
                        .map(|(j, ddj)| s.mount_stiffness(j, m) * dm + k * ddj)
                        .collect::<Vec<_>>()
                });
                if let Some(limit) = l.mount_load {
                    let (v, g) = magnitude(&force, dforce);
                    loads.push(upper(v, limit, g));
                }
                if let Some(limit) = l.mount_deflection {
                    let (v, g) = magnitude(&dm, dd);
                    deflections.push(upper(v, limit, g));
                }
            }
        }
        if l.mount_load.is_some() {
            out.push(loads);
        }
        if l.mount_deflection.is_some() {
            out.push(deflections);
        }
    }
}
