//! The `[layout]` section: the mount-layout optimisation as an
//! [`crate::optimise::powertrain::LayoutProblem`], every name resolved and bound checked.

use std::collections::HashSet;

use nalgebra::{Matrix3, Vector3};
use toml::Spanned;

use super::schema::{AxisSpec, CoordinateSpec, FrameSpec, LayoutSpec, LayoutVariableSpec};
use super::Placement;
use crate::analysis::powertrain::{torque_roll_axis, Excitation};
use crate::model::spatial::SpatialSystem;
use crate::optimise::powertrain::{Knob, LayoutLimits, LayoutProblem, LayoutVariable, ModeBand};
use crate::study::{Locator, StudyError};
use crate::units::UnitSystem;

type Result<T> = std::result::Result<T, StudyError>;

/// Most layout variables and starts.
const MAX_VARIABLES: usize = 64;
const MAX_STARTS: i64 = 1024;

/// The layout problem and its number of starts.
#[derive(Clone, Debug)]
pub struct Layout {
    /// The problem.
    pub problem: LayoutProblem,
    /// SLP starts (the as-built layout is the first).
    pub starts: usize,
}

/// What the section needs from the rest of the study.
pub(super) struct Context<'a> {
    pub loc: &'a Locator<'a>,
    pub system: &'a SpatialSystem,
    pub crankshaft: Vector3<f64>,
    pub placement: &'a Placement,
    pub idle_firing_hz: f64,
    pub weight: Vector3<f64>,
    /// The drive-torque reaction as a moment vector, when the study has `[drive]`.
    pub drive_torque: Option<Vector3<f64>>,
    /// The `[excitation]` scan (empty without one) and its excitations.
    pub rpm: &'a [f64],
    pub excitations: &'a [Excitation],
    pub units: UnitSystem,
}

impl Context<'_> {
    fn err<T>(&self, at: std::ops::Range<usize>, key: &str, msg: impl Into<String>) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    pub(super) fn layout(&self, spec: &Spanned<LayoutSpec>) -> Result<Layout> {
        let l = spec.get_ref();
        let targets: Vec<_> = l
            .maximise_ked
            .get_ref()
            .iter()
            .map(|d| d.direction())
            .collect();
        if targets.is_empty() {
            return self.err(
                l.maximise_ked.span(),
                "layout.maximise_ked",
                "expected at least one direction",
            );
        }
        let n = *l.starts.get_ref();
        if !(1..=MAX_STARTS).contains(&n) {
            return self.err(
                l.starts.span(),
                "layout.starts",
                format!("expected 1 to {MAX_STARTS} starts, found {n}"),
            );
        }
        if l.variables.is_empty() || l.variables.len() > MAX_VARIABLES {
            return self.err(
                spec.span(),
                "layout.variables",
                format!(
                    "expected 1 to {MAX_VARIABLES} [[layout.variables]], found {}",
                    l.variables.len()
                ),
            );
        }
        let mut seen = HashSet::new();
        let variables = l
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| self.variable(i, v, &mut seen))
            .collect::<Result<Vec<_>>>()?;
        // Two variables on one mount's rate or coordinate are one direction of the search.
        for (j, v) in variables.iter().enumerate() {
            let shared = variables[..j].iter().find(|u| {
                u.knob == v.knob && u.mounts.iter().any(|m| v.mounts.iter().any(|n| n.0 == m.0))
            });
            if let Some(u) = shared {
                return self.err(
                    l.variables[j].mounts.span(),
                    &format!("layout.variables[{j}].mounts"),
                    format!(
                        "`{}` sets the same quantity of a mount as variable `{}`: expected one \
                         variable per quantity",
                        v.name, u.name
                    ),
                );
            }
        }
        let frame = match l.frame {
            FrameSpec::Cg => Matrix3::identity(),
            FrameSpec::Tra => torque_roll_axis(self.system, &self.crankshaft)
                .map(|t| t.frame)
                .unwrap_or_else(Matrix3::identity),
        };
        let sag = match &l.max_sag {
            Some(s) => Some((
                self.weight,
                self.loc.positive(s, "layout.max_sag", "length")?,
            )),
            None => None,
        };
        let bands = self
            .placement
            .bands
            .iter()
            .map(|b| ModeBand {
                direction: b.mode,
                low_hz: b.low_hz,
                high_hz: b.high_hz,
            })
            .collect();
        let ceiling_hz = l
            .idle_rule
            .then_some(self.placement.idle_factor * self.idle_firing_hz);
        Ok(Layout {
            problem: LayoutProblem {
                base: self.system.clone(),
                variables,
                frame,
                targets,
                bands,
                ceiling_hz,
                sag,
                limits: self.limits(l)?,
            },
            starts: n as usize,
        })
    }

    /// Separation, wheel-hop clearance and mount limits, each checked where it is written.
    fn limits(&self, l: &LayoutSpec) -> Result<LayoutLimits> {
        let positive = |v: &Option<Spanned<f64>>, key: &str, what: &str| {
            v.as_ref()
                .map(|v| self.loc.positive(v, &format!("layout.{key}"), what))
                .transpose()
        };
        let separation_ratio = positive(&l.min_mode_ratio, "min_mode_ratio", "ratio")?;
        if let (Some(r), Some(v)) = (separation_ratio, &l.min_mode_ratio) {
            if r <= 1.0 {
                return self.err(
                    v.span(),
                    "layout.min_mode_ratio",
                    format!("expected a ratio above 1 (f_k+1 / f_k), found {r}"),
                );
            }
        }
        let wheel_hop = match &l.wheel_hop_clearance_hz {
            Some(v) => {
                let c = self
                    .loc
                    .positive(v, "layout.wheel_hop_clearance_hz", "frequency in Hz")?;
                match &self.placement.wheel_hop {
                    Some((hop, _)) => Some((*hop, c)),
                    None => {
                        return self.err(
                            v.span(),
                            "layout.wheel_hop_clearance_hz",
                            "a clearance from wheel hop needs `wheel_hop_hz` in [placement]",
                        )
                    }
                }
            }
            None => None,
        };
        let w = self.weight;
        let mut static_loads = vec![("weight".to_string(), [w.x, w.y, w.z, 0.0, 0.0, 0.0])];
        if let Some(t) = self.drive_torque {
            static_loads.push((
                "weight_and_drive_torque".to_string(),
                [w.x, w.y, w.z, t.x, t.y, t.z],
            ));
        }
        Ok(LayoutLimits {
            separation_hz: positive(
                &l.min_mode_separation_hz,
                "min_mode_separation_hz",
                "frequency in Hz",
            )?,
            separation_ratio,
            wheel_hop,
            mount_load: positive(&l.max_mount_load, "max_mount_load", "force")?,
            mount_deflection: positive(&l.max_mount_deflection, "max_mount_deflection", "length")?,
            static_loads,
            transmitted_force: l
                .transmitted_force
                .as_ref()
                .map(|t| self.transmitted_force(t))
                .transpose()?,
        })
    }

    pub(super) fn mount_index(&self, name: &Spanned<String>, key: &str) -> Result<usize> {
        match self
            .system
            .mounts
            .iter()
            .position(|m| &m.name == name.get_ref())
        {
            Some(i) => Ok(i),
            None => {
                let names: Vec<String> = self
                    .system
                    .mounts
                    .iter()
                    .map(|m| format!("`{}`", m.name))
                    .collect();
                self.err(
                    name.span(),
                    key,
                    format!(
                        "unknown mount `{}`; the mounts are {}",
                        name.get_ref(),
                        names.join(", ")
                    ),
                )
            }
        }
    }

    fn variable(
        &self,
        i: usize,
        v: &LayoutVariableSpec,
        seen: &mut HashSet<String>,
    ) -> Result<LayoutVariable> {
        let key = |k: &str| format!("layout.variables[{i}].{k}");
        if let Err(m) = crate::study::names::check_name(v.name.get_ref()) {
            return self.err(v.name.span(), &key("name"), m);
        }
        if !seen.insert(v.name.get_ref().clone()) {
            return self.err(
                v.name.span(),
                &key("name"),
                format!("`{}` is defined twice", v.name.get_ref()),
            );
        }
        let knob = match (&v.rate, &v.position) {
            (Some(a), None) => Knob::Rate(match a.get_ref() {
                AxisSpec::U => 0,
                AxisSpec::V => 1,
                AxisSpec::W => 2,
            }),
            (None, Some(c)) => Knob::Position(match c.get_ref() {
                CoordinateSpec::X => 0,
                CoordinateSpec::Y => 1,
                CoordinateSpec::Z => 2,
            }),
            _ => {
                return self.err(
                    v.name.span(),
                    &key("rate"),
                    "give `rate` (u, v or w) or `position` (x, y or z): one of them",
                )
            }
        };
        if v.mounts.get_ref().is_empty() {
            return self.err(
                v.mounts.span(),
                &key("mounts"),
                "expected at least one mount",
            );
        }
        let mut mounts = Vec::new();
        for m in v.mounts.get_ref() {
            let idx = self.mount_index(m, &key("mounts"))?;
            let sign = if v.mirrored.iter().any(|r| r.get_ref() == m.get_ref()) {
                -1.0
            } else {
                1.0
            };
            mounts.push((idx, sign));
        }
        for r in &v.mirrored {
            if !v
                .mounts
                .get_ref()
                .iter()
                .any(|m| m.get_ref() == r.get_ref())
            {
                return self.err(
                    r.span(),
                    &key("mirrored"),
                    format!("`{}` is not among this variable's mounts", r.get_ref()),
                );
            }
            if matches!(knob, Knob::Rate(_)) {
                return self.err(
                    r.span(),
                    &key("mirrored"),
                    "a rate has no mirror: `mirrored` is for positions",
                );
            }
        }
        let b = v.bounds.get_ref();
        let ok = b.len() == 2
            && b.iter().all(|x| x.is_finite())
            && b[0] < b[1]
            && (matches!(knob, Knob::Position(_)) || b[0] > 0.0);
        if !ok {
            return self.err(
                v.bounds.span(),
                &key("bounds"),
                format!(
                    "expected [low, high] with low < high (and low > 0 for a rate), found {b:?}"
                ),
            );
        }
        let rate = matches!(knob, Knob::Rate(_));
        if let Some(m) = b
            .iter()
            .find_map(|&x| crate::study::magnitude::out_of_range(x, rate))
        {
            return self.err(v.bounds.span(), &key("bounds"), m);
        }
        let var = LayoutVariable {
            name: v.name.get_ref().clone(),
            knob,
            mounts,
            low: b[0],
            high: b[1],
        };
        self.as_built_fits(&var, v, &key)?;
        Ok(var)
    }

    /// The linked mounts agree as built (mirrored where listed) and the value lies in bounds.
    fn as_built_fits(
        &self,
        var: &LayoutVariable,
        v: &LayoutVariableSpec,
        key: &dyn Fn(&str) -> String,
    ) -> Result<()> {
        let b = v.bounds.get_ref();
        let knob = var.knob;
        let now = var.read(self.system);
        for &(m, sign) in &var.mounts {
            let other = match knob {
                Knob::Rate(a) => self.system.mounts[m].rates[a],
                Knob::Position(c) => sign * self.system.mounts[m].position[c],
            };
            if (other - now).abs() > 1e-9 * (1.0 + now.abs()) {
                return self.err(v.mounts.span(), &key("mounts"), format!("the linked mounts differ as built ({now} and {other}): a link needs them equal (mirrored where listed)"));
            }
        }
        if now < b[0] || now > b[1] {
            return self.err(
                v.bounds.span(),
                &key("bounds"),
                format!("the as-built value {now} lies outside [{}, {}]", b[0], b[1]),
            );
        }
        Ok(())
    }
}
