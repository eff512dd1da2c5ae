//! From a powertrain file as written ([`super::schema`]) to a [`PowertrainStudy`]: every number
//! range-checked, every name resolved, the inertia and the mount set checked as physics, errors
//! located at the value that caused them.

use std::collections::HashSet;
use std::path::Path;

use nalgebra::Vector3;
use toml::Spanned;

use super::schema::{ExcitationSpec, InertiaSpec, MountSpec, PowertrainFile, PowertrainSpec};
use super::{DriveTorque, PowertrainStudy};
use crate::analysis::powertrain::{check_restrained, Excitation};
use crate::model::spatial::{Inertia, Mount, MountEnd, Orientation, RigidBody, SpatialSystem};
use crate::study::magnitude::out_of_range;
use crate::study::{Locator, StudyError};

pub(super) type Result<T> = std::result::Result<T, StudyError>;

/// Most mounts, points and rpm values a study may hold (sizes have limits).
const MAX_MOUNTS: usize = 64;
const MAX_RPM_POINTS: i64 = 10_000;

pub(super) fn parse(path: &Path, src: &str) -> Result<PowertrainStudy> {
    let loc = Locator { path, src };
    let file: PowertrainFile = toml::from_str(src).map_err(|e| loc.syntax(&e))?;
    crate::study::duplicates::refuse_duplicates(&loc)?;
    Check { loc: &loc }.run(&file)
}

pub(super) struct Check<'a> {
    pub(super) loc: &'a Locator<'a>,
}

impl Check<'_> {
    pub(super) fn err<T>(
        &self,
        at: std::ops::Range<usize>,
        key: &str,
        msg: impl Into<String>,
    ) -> Result<T> {
        Err(self.loc.invalid(at, key, msg))
    }

    pub(super) fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Result<f64> {
        self.loc.positive(v, key, what)
    }

    pub(super) fn numbers(
        &self,
        v: &Spanned<Vec<f64>>,
        key: &str,
        len: usize,
        what: &str,
    ) -> Result<Vec<f64>> {
        let xs = v.get_ref();
        if xs.len() != len || xs.iter().any(|x| !x.is_finite()) {
            return self.err(
                v.span(),
                key,
                format!("expected {len} finite numbers ({what}), found {xs:?}"),
            );
        }
        if let Some(msg) = xs.iter().find_map(|&x| out_of_range(x, false)) {
            return self.err(v.span(), key, msg);
        }
        Ok(xs.clone())
    }

    pub(super) fn point(&self, v: &Spanned<Vec<f64>>, key: &str) -> Result<Vector3<f64>> {
        Ok(Vector3::from_vec(self.numbers(v, key, 3, "x, y, z")?))
    }

    pub(super) fn identifier(
        &self,
        name: &Spanned<String>,
        key: &str,
        seen: &mut HashSet<String>,
    ) -> Result<String> {
        let s = name.get_ref();
        if let Err(m) = crate::study::names::check_name(s) {
            return self.err(name.span(), key, m);
        }
        if !seen.insert(s.clone()) {
            return self.err(name.span(), key, format!("`{s}` is defined twice"));
        }
        Ok(s.clone())
    }

    fn run(&self, file: &PowertrainFile) -> Result<PowertrainStudy> {
        if let Some(r) = &file.study.rigid_counterpart {
            return self.err(
                r.span(),
                "study.rigid_counterpart",
                "a powertrain study has no rigid counterpart",
            );
        }
        let units = file.study.units;
        let spec = file.powertrain.get_ref();
        let body = self.body(spec)?;
        let crankshaft_axis = self.unit(&spec.crankshaft_axis, "powertrain.crankshaft_axis")?;
        let idle_rpm = self.positive(
            &spec.idle_rpm,
            "powertrain.idle_rpm",
            "idle speed in rev/min",
        )?;
        let firing_order = self.positive(
            &spec.firing_order,
            "powertrain.firing_order",
            "number of firing impulses per revolution",
        )?;
        let mounts = self.mounts(&file.mounts, &file.powertrain)?;
        let system = SpatialSystem {
            bodies: vec![body],
            mounts,
        };
        self.restrained(&system, file)?;
        let drive = match &file.drive {
            Some(d) => Some(DriveTorque {
                engine_torque: self.positive(
                    &d.engine_torque,
                    "drive.engine_torque",
                    &format!("torque in {}·{}", units.force(), units.length()),
                )?,
                first_gear: self.positive(&d.first_gear, "drive.first_gear", "gear ratio")?,
                final_drive: self.positive(&d.final_drive, "drive.final_drive", "gear ratio")?,
            }),
            None => None,
        };
        let (rpm, excitations) = match &file.excitation {
            Some(e) => self.excitation(e, &crankshaft_axis, firing_order)?,
            None => (Vec::new(), Vec::new()),
        };
        let points = self.points(file)?;
        let placement = self.placement(file)?;
        let idle_firing_hz = firing_order * idle_rpm / 60.0;
        let layout = match &file.layout {
            Some(l) => Some(
                super::layout::Context {
                    loc: self.loc,
                    system: &system,
                    crankshaft: crankshaft_axis,
                    placement: &placement,
                    idle_firing_hz,
                    weight: Vector3::new(
                        0.0,
                        0.0,
                        -system.bodies[0].mass * units.standard_gravity(),
                    ),
                    drive_torque: drive.as_ref().map(|d| crankshaft_axis * d.reaction()),
                    rpm: &rpm,
                    excitations: &excitations,
                    units,
                }
                .layout(l)?,
            ),
            None => None,
        };
        let robust = match &file.robust {
            Some(r) => Some(super::robust::robust(
                self.loc,
                r,
                &system,
                layout.is_some(),
            )?),
            None => None,
        };
        Ok(PowertrainStudy {
            robust,
            path: self.loc.path.to_path_buf(),
            name: file.study.name.clone(),
            description: file.study.description.clone(),
            notes: file.study.notes.clone(),
            units,
            system,
            crankshaft_axis,
            idle_rpm,
            firing_order,
            drive,
            excitations,
            rpm,
            points,
            placement,
            layout,
        })
    }

    fn unit(&self, v: &Spanned<Vec<f64>>, key: &str) -> Result<Vector3<f64>> {
        let p = self.point(v, key)?;
        match p.try_normalize(0.0) {
            Some(u) => Ok(u),
            None => self.err(v.span(), key, "expected a direction, found the zero vector"),
        }
    }

    fn body(&self, spec: &PowertrainSpec) -> Result<RigidBody> {
        let name = self.identifier(&spec.name, "powertrain.name", &mut HashSet::new())?;
        let mass = self.positive(&spec.mass, "powertrain.mass", "mass")?;
        let centre_of_gravity =
            self.point(&spec.centre_of_gravity, "powertrain.centre_of_gravity")?;
        let inertia = self.inertia(&spec.inertia)?;
        Ok(RigidBody {
            name,
            mass,
            inertia,
            centre_of_gravity,
        })
    }

    /// The tensor must be positive definite and its principal moments must satisfy the
    /// triangle inequality I₁ + I₂ ≥ I₃ that every real mass distribution does.
    fn inertia(&self, spec: &Spanned<InertiaSpec>) -> Result<Inertia> {
        let s = spec.get_ref();
        let key = "powertrain.inertia";
        let (xx, yy, zz) = (*s.xx.get_ref(), *s.yy.get_ref(), *s.zz.get_ref());
        let all = [xx, yy, zz, s.xy, s.xz, s.yz];
        if all.iter().any(|v| !v.is_finite()) {
            return self.err(
                spec.span(),
                key,
                format!("expected finite moments and products, found {all:?}"),
            );
        }
        for (x, moment) in all.iter().zip([true, true, true, false, false, false]) {
            if let Some(m) = crate::study::magnitude::out_of_range(*x, moment) {
                return self.err(spec.span(), key, m);
            }
        }
        let i = Inertia {
            xx,
            yy,
            zz,
            xy: s.xy,
            xz: s.xz,
            yz: s.yz,
        };
        let p = i.principal_moments();
        if i.tensor().cholesky().is_none() || p[0] <= 0.0 {
            return self.err(
                spec.span(),
                key,
                format!(
                    "the inertia tensor is not positive definite (principal moments {:.6}, {:.6}, {:.6}); check the products' sign convention: the tensor holds −I_xy, −I_xz, −I_yz with I_xy = ∫ x y dm",
                    p[0], p[1], p[2]
                ),
            );
        }
        if p[0] + p[1] < p[2] * (1.0 - 1e-12) {
            return self.err(
                spec.span(),
                key,
                format!("principal moments {:.6}, {:.6}, {:.6} break the triangle inequality I₁ + I₂ ≥ I₃: no mass distribution has them", p[0], p[1], p[2]),
            );
        }
        Ok(i)
    }

    fn mounts(
        &self,
        specs: &[Spanned<MountSpec>],
        at: &Spanned<PowertrainSpec>,
    ) -> Result<Vec<Mount>> {
        if specs.is_empty() {
            return self.err(
                at.span(),
                "mounts",
                "expected at least one [[mounts]] table",
            );
        }
        if specs.len() > MAX_MOUNTS {
            return self.err(
                specs[MAX_MOUNTS].span(),
                "mounts",
                format!("at most {MAX_MOUNTS} mounts"),
            );
        }
        let mut seen = HashSet::new();
        specs
            .iter()
            .enumerate()
            .map(|(i, m)| self.mount(i, m.get_ref(), &mut seen))
            .collect()
    }

    fn mount(&self, i: usize, m: &MountSpec, seen: &mut HashSet<String>) -> Result<Mount> {
        let key = |k: &str| format!("mounts[{i}].{k}");
        let name = self.identifier(&m.name, &key("name"), seen)?;
        let position = self.point(&m.position, &key("position"))?;
        let rates =
            self.three_non_negative(Some(&m.rates), &key("rates"), "rates k_u, k_v, k_w")?;
        if rates.iter().all(|&k| k == 0.0) {
            return self.err(
                m.rates.span(),
                &key("rates"),
                "expected at least one positive rate",
            );
        }
        let damping = self.three_non_negative(
            m.damping.as_ref(),
            &key("damping"),
            "viscous rates along u, v, w",
        )?;
        let loss_factor = match &m.loss_factor {
            Some(v) if v.get_ref().len() == 1 => {
                let x = self.three_non_negative(
                    Some(&Spanned::new(v.span(), vec![v.get_ref()[0]; 3])),
                    &key("loss_factor"),
                    "loss factors",
                )?;
                x
            }
            other => self.three_non_negative(
                other.as_ref(),
                &key("loss_factor"),
                "loss factors (one, or one per axis)",
            )?,
        };
        let orientation = self.orientation(m, &key)?;
        if let Some(to) = &m.to {
            if to.get_ref() != "ground" {
                return self.err(to.span(), &key("to"), format!("unknown body `{}`: a powertrain study has one body, so a mount goes to `ground`", to.get_ref()));
            }
        }
        Ok(Mount {
            name,
            body: 0,
            to: MountEnd::Ground,
            position,
            orientation,
            rates,
            damping,
            loss_factor,
        })
    }

    fn three_non_negative(
        &self,
        v: Option<&Spanned<Vec<f64>>>,
        key: &str,
        what: &str,
    ) -> Result<[f64; 3]> {
        let Some(v) = v else { return Ok([0.0; 3]) };
        let xs = self.numbers(v, key, 3, what)?;
        if xs.iter().any(|&x| x < 0.0) {
            return self.err(v.span(), key, format!("expected {what} ≥ 0, found {xs:?}"));
        }
        Ok([xs[0], xs[1], xs[2]])
    }

    fn orientation(&self, m: &MountSpec, key: &dyn Fn(&str) -> String) -> Result<Orientation> {
        match (&m.euler_deg, &m.axes) {
            (Some(e), Some(_)) => self.err(
                e.span(),
                &key("euler_deg"),
                "give euler_deg or axes, not both",
            ),
            (Some(e), None) => {
                let a = self.numbers(e, &key("euler_deg"), 3, "roll, pitch, yaw in degrees")?;
                Ok(Orientation::from_euler(
                    a[0].to_radians(),
                    a[1].to_radians(),
                    a[2].to_radians(),
                ))
            }
            (None, Some(a)) => {
                let rows = a.get_ref();
                let ok = rows.len() == 3
                    && rows
                        .iter()
                        .all(|r| r.len() == 3 && r.iter().all(|x| x.is_finite()));
                if !ok {
                    return self.err(a.span(), &key("axes"), format!("expected three axes u, v, w of three finite numbers each, found {rows:?}"));
                }
                let axes = [0, 1, 2].map(|k| Vector3::new(rows[k][0], rows[k][1], rows[k][2]));
                Orientation::from_axes(axes).or_else(|e| {
                    self.err(
                        a.span(),
                        &key("axes"),
                        format!("not a rotation: {e} (axes 0, 1, 2 are u, v, w)"),
                    )
                })
            }
            (None, None) => Ok(Orientation::identity()),
        }
    }

    /// Every rigid-body motion must meet a spring; name the free one and any mounts that
    /// share a position.
    fn restrained(&self, system: &SpatialSystem, file: &PowertrainFile) -> Result<()> {
        let model = system.assemble();
        self.spread(&model, file)?;
        let Err(free) = check_restrained(system, &model) else {
            return Ok(());
        };
        let mut coincident = Vec::new();
        for (a, ma) in system.mounts.iter().enumerate() {
            for mb in &system.mounts[a + 1..] {
                if (ma.position - mb.position).norm() <= 1e-9 * (1.0 + ma.position.norm()) {
                    coincident.push(format!("`{}` and `{}`", ma.name, mb.name));
                }
            }
        }
        let why = if coincident.is_empty() {
            String::new()
        } else {
            format!(
                "; mounts {} are at the same position",
                coincident.join(", ")
            )
        };
        let last = file
            .mounts
            .last()
            .map(|m| m.span())
            .unwrap_or(file.powertrain.span());
        self.err(
            last,
            "mounts",
            format!("the mounts leave a rigid-body mode unrestrained: {free}{why}"),
        )
    }

    /// The pitch-plane models' DOF-spread limit ([`crate::study::restraint`]) on the six
    /// DOFs: a DOF whose own frequency √(k_ii/m_ii) is below 1e-4 of the fastest one's (an
    /// inertia of 1e-12 beside a mass of 1) reads as free, or as a mode at megahertz.
    fn spread(
        &self,
        model: &crate::model::spatial::SpatialModel,
        file: &PowertrainFile,
    ) -> Result<()> {
        let ratio = crate::study::restraint::SPREAD_RATIO;
        let n = model.mass.nrows();
        let own = |j: usize| (model.stiffness[(j, j)].max(0.0) / model.mass[(j, j)]).sqrt();
        let fastest = (0..n).map(own).fold(0.0, f64::max);
        let Some(slow) = (0..n).find(|&j| own(j) > 0.0 && own(j) < ratio * fastest) else {
            return Ok(());
        };
        let fast = (0..n).find(|&j| own(j) == fastest).unwrap_or(slow);
        // A rotation at either end: the inertia is out of proportion to the mass (or to the
        // mounts' spacing); two translations: the mass to the mounts' rates.
        let spec = file.powertrain.get_ref();
        let (key, at) = if slow % 6 >= 3 || fast % 6 >= 3 {
            ("powertrain.inertia", spec.inertia.span())
        } else {
            ("powertrain.mass", spec.mass.span())
        };
        const DOFS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
        let tau = std::f64::consts::TAU;
        self.err(
            at,
            key,
            format!(
                "the {} DOF's own frequency √(k/m) is {:.3e} Hz against {:.3e} Hz for the {} \
                 DOF: a spread past {ratio:e} is beyond what the eigen-solve resolves; \
                 expected a mass and inertia in proportion to each other and to the mounts",
                DOFS[slow % 6],
                own(slow) / tau,
                fastest / tau,
                DOFS[fast % 6]
            ),
        )
    }

    fn excitation(
        &self,
        e: &ExcitationSpec,
        crank: &Vector3<f64>,
        firing_order: f64,
    ) -> Result<(Vec<f64>, Vec<Excitation>)> {
        let r = e.rpm.get_ref();
        let speed = |v: &Spanned<f64>, key: &str| -> Result<f64> {
            let x = *v.get_ref();
            if x == 0.0 {
                return self.err(v.span(), key, "an engine speed of 0 rev/min has no firing frequency: expected a positive speed");
            }
            self.positive(v, key, "engine speed in rev/min")
        };
        let from = speed(&r.from, "excitation.rpm.from")?;
        let to = speed(&r.to, "excitation.rpm.to")?;
        if to <= from {
            return self.err(
                r.to.span(),
                "excitation.rpm.to",
                format!("expected a speed above `from` = {from}, found {to}"),
            );
        }
        let n = *r.points.get_ref();
        if !(2..=MAX_RPM_POINTS).contains(&n) {
            return self.err(
                r.points.span(),
                "excitation.rpm.points",
                format!("expected 2 to {MAX_RPM_POINTS} points, found {n}"),
            );
        }
        let rpm = (0..n)
            .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
            .collect();
        let mut out = Vec::new();
        if let Some(f) = &e.firing {
            out.push(Excitation::Torque {
                name: "firing_torque".into(),
                order: firing_order,
                axis: *crank,
                amplitude: self.positive(
                    &f.amplitude,
                    "excitation.firing.amplitude",
                    "torque amplitude",
                )?,
            });
        }
        if let Some(s) = &e.secondary {
            let m = self.positive(
                &s.reciprocating_mass,
                "excitation.secondary.reciprocating_mass",
                "mass",
            )?;
            let r = self.positive(
                &s.crank_radius,
                "excitation.secondary.crank_radius",
                "length",
            )?;
            let l = self.positive(&s.rod_length, "excitation.secondary.rod_length", "length")?;
            if r >= l {
                return self.err(
                    s.crank_radius.span(),
                    "excitation.secondary.crank_radius",
                    format!(
                        "a crank radius of {r} is not shorter than the rod length {l}: the \
                         crank cannot turn (the secondary force n·m·r²·Ω²/l assumes r ≪ l)"
                    ),
                );
            }
            let cylinders = *s.cylinders.get_ref();
            if cylinders != 2 && cylinders != 4 {
                return self.err(s.cylinders.span(), "excitation.secondary.cylinders", format!("expected 2 or 4 (in-line, 180° crank: secondary force n·m·r²·Ω²/l), found {cylinders}"));
            }
            let d = s.direction.get_ref().direction();
            if d.is_rotation() {
                return self.err(
                    s.direction.span(),
                    "excitation.secondary.direction",
                    format!("expected a force direction x, y or z, found `{}`", d.name()),
                );
            }
            let mut along = Vector3::zeros();
            along[d.index()] = 1.0;
            out.push(Excitation::Force {
                name: "secondary_force".into(),
                order: 2.0,
                direction: along,
                point: self.point(&s.point, "excitation.secondary.point")?,
                coefficient: cylinders as f64 * m * r * r / l,
            });
        }
        Ok((rpm, out))
    }
}
