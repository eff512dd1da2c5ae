//! What the time-domain run adds to the linear network: nonlinear connector laws, speed-
//! dependent tyre damping and the transient inputs (§4.1.2.1 drop test, force histories,
//! road profiles, §8.1). The frequency-domain jobs never see these; `optimise simulate`
//! integrates them (`analysis::transient`).
//!
//! Sign convention: a connector's deflection d = (motion of `from`) − (motion of `to`), so
//! ḋ > 0 is extension (rebound for a suspension from body to axle) and its force is tension
//! positive: a damper resists extension with +F, compression (bump) with −F.
//!
//! Neighbours: uses `units`; used by `analysis::transient`, `commands::simulate`,
//! `study::simulation`.

use crate::units::UnitSystem;

/// A piecewise-linear damper characteristic: force magnitude against relative-velocity
/// magnitude, separately for bump (compression, ḋ < 0) and rebound (extension, ḋ > 0), as
/// a carding machine records it (§4.1.2.3 (i), figs 4.12–4.14). Beyond the last point the
/// last segment's slope is extended.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperCurve {
    /// Velocity magnitudes, ascending from 0.
    velocity: Vec<f64>,
    /// Bump (compression) force magnitudes at those velocities.
    bump: Vec<f64>,
    /// Rebound (extension) force magnitudes at those velocities.
    rebound: Vec<f64>,
}

impl DamperCurve {
    /// A curve from its points; says what is wrong with them if they make no damper.
    pub fn new(velocity: Vec<f64>, bump: Vec<f64>, rebound: Vec<f64>) -> Result<Self, String> {
        if velocity.len() < 2 || bump.len() != velocity.len() || rebound.len() != velocity.len() {
            return Err(format!(
                "a damper curve needs at least 2 points and as many forces as velocities ({} velocities, {} bump, {} rebound)",
                velocity.len(),
                bump.len(),
                rebound.len()
            ));
        }
        if velocity[0] != 0.0 || bump[0] != 0.0 || rebound[0] != 0.0 {
            return Err("a damper curve starts at velocity 0 with force 0".into());
        }
        for (i, w) in velocity.windows(2).enumerate() {
            if w[1] <= w[0] || w[1].is_nan() {
                return Err(format!(
                    "velocities must ascend strictly: point {} has {} after {}",
                    i + 2,
                    w[1],
                    w[0]
                ));
            }
        }
        if bump
            .iter()
            .chain(&rebound)
            .any(|f| !f.is_finite() || *f < 0.0)
        {
            return Err("damper forces are magnitudes: finite and ≥ 0".into());
        }
        Ok(DamperCurve {
            velocity,
            bump,
            rebound,
        })
    }

    /// The steepest segment, bump or rebound: (ΔF/Δv, v at its start, v at its end). Its
    /// rate over the lightest mass it moves sets the explicit integrator's step.
    pub fn steepest_rate(&self) -> (f64, f64, f64) {
        let mut best = (0.0, 0.0, 0.0);
        for i in 1..self.velocity.len() {
            let dv = self.velocity[i] - self.velocity[i - 1];
            for f in [&self.bump, &self.rebound] {
                let rate = (f[i] - f[i - 1]).abs() / dv;
                if rate > best.0 {
                    best = (rate, self.velocity[i - 1], self.velocity[i]);
                }
            }
        }
        best
    }

    /// Connector force (tension positive) at relative velocity ḋ.
    pub fn force(&self, d_dot: f64) -> f64 {
        let v = d_dot.abs();
        let table = if d_dot >= 0.0 {
            &self.rebound
        } else {
            &self.bump
        };
        let n = self.velocity.len();
        let seg = self.velocity[1..n - 1].partition_point(|&x| x <= v);
        let (v0, v1) = (self.velocity[seg], self.velocity[seg + 1]);
        let (f0, f1) = (table[seg], table[seg + 1]);
        let f = f0 + (f1 - f0) * (v - v0) / (v1 - v0);
        f.copysign(d_dot)
    }
}

/// Coulomb friction ±F smoothed as F·tanh(ḋ/v_s) (§3.2.2, figs 4.17–4.18: ±50 lbf per front
/// wheel, ±25 per rear). The smoothing velocity v_s is where friction reaches 76 % of F; a
/// true discontinuity would need stick–slip event handling and makes no difference to the
/// response once the relative velocity is well above v_s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// F, the breakaway ('stiction') force.
    pub force: f64,
    /// v_s, the smoothing velocity.
    pub velocity: f64,
}

/// Default smoothing velocity v_s in the study's length per second: 0.1 in/s (2.54 mm/s),
/// 1 % of the 10 in/s piston velocity below which §3.8.2 calls the dampers' velocity low.
pub fn default_friction_velocity(units: UnitSystem) -> f64 {
    match units {
        UnitSystem::Imperial => 0.1,
        UnitSystem::Si => 0.00254,
    }
}

impl Friction {
    /// Connector force (tension positive) at relative velocity ḋ.
    pub fn force(&self, d_dot: f64) -> f64 {
        self.force * (d_dot / self.velocity).tanh()
    }
}

/// A viscous rate that depends on forward speed (fig. 4.16: tyre damping 5 lbf·s/in per tyre
/// at rest, approaching 1 at 25 mph), linear between the table's points and constant
/// beyond them.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedTable {
    /// Forward speeds, ascending, in the study's length per second.
    pub speed: Vec<f64>,
    /// Rate per element (per tyre) at those speeds.
    pub rate: Vec<f64>,
}

impl SpeedTable {
    /// Rate at `speed`.
    pub fn at(&self, speed: f64) -> f64 {
        let n = self.speed.len();
        if speed <= self.speed[0] {
            return self.rate[0];
        }
        if speed >= self.speed[n - 1] {
            return self.rate[n - 1];
        }
        let i = self.speed.partition_point(|&s| s <= speed) - 1;
        let t = (speed - self.speed[i]) / (self.speed[i + 1] - self.speed[i]);
        self.rate[i] + t * (self.rate[i + 1] - self.rate[i])
    }
}

/// Time-domain laws of one connector, replacing or adding to its linear viscous rate.
#[derive(Clone, Debug, PartialEq)]
pub struct ConnectorLaw {
    /// Index into the network's connectors.
    pub connector: usize,
    /// Replaces the case's viscous rate when present.
    pub curve: Option<DamperCurve>,
    /// Added in parallel.
    pub friction: Option<Friction>,
    /// The connector can push but never pull (a tyre leaving the road): its total force,
    /// static preload included, is held ≤ 0 in compression terms.
    pub lift_off: bool,
    /// Replaces the case's viscous rate by `elements` × table(speed).
    pub speed_damping: Option<(SpeedTable, f64)>,
}

/// The modified step of the drop test (§4.1.2.1, fig. 4.22a): the force at the excitation
/// point rises from 0 to `level` over `rise_time` as a half cosine from `start`, then stays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedStep {
    /// When the tyre meets the load cell, s.
    pub start: f64,
    /// Time from first contact to the final level, s.
    pub rise_time: f64,
    /// Final level A (510 lbf in fig. 3.4).
    pub level: f64,
}

impl ModifiedStep {
    /// Force at time t.
    pub fn at(&self, t: f64) -> f64 {
        if t <= self.start {
            0.0
        } else if t >= self.start + self.rise_time {
            self.level
        } else {
            let s = (t - self.start) / self.rise_time;
            0.5 * self.level * (1.0 - (std::f64::consts::PI * s).cos())
        }
    }

    /// dF/dt at time t.
    pub fn rate(&self, t: f64) -> f64 {
        if t <= self.start || t >= self.start + self.rise_time {
            0.0
        } else {
            let s = (t - self.start) / self.rise_time;
            0.5 * self.level * std::f64::consts::PI / self.rise_time
                * (std::f64::consts::PI * s).sin()
        }
    }
}

/// A sampled history, linear between samples and held at its end values outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct History {
    /// Abscissae (time, or distance along the road), strictly ascending.
    pub x: Vec<f64>,
    /// Values.
    pub y: Vec<f64>,
}

impl History {
    /// Value and slope at `x`.
    pub fn at(&self, x: f64) -> (f64, f64) {
        let n = self.x.len();
        if n == 1 || x <= self.x[0] {
            return (self.y[0], 0.0);
        }
        if x >= self.x[n - 1] {
            return (self.y[n - 1], 0.0);
        }
        let i = self.x.partition_point(|&s| s <= x) - 1;
        let slope = (self.y[i + 1] - self.y[i]) / (self.x[i + 1] - self.x[i]);
        (self.y[i] + slope * (x - self.x[i]), slope)
    }
}

/// The road surface under the wheels.
#[derive(Clone, Debug, PartialEq)]
pub enum RoadSurface {
    /// An ISO 8608 random road of class A–H (index 0–7), generated from `seed`.
    Iso8608 {
        /// Class index: 0 = A … 7 = H.
        class: usize,
        /// Seed of the in-house generator (same seed, same road).
        seed: u64,
    },
    /// Height against distance from a file, in the study's length unit.
    Profile(History),
}

/// Road displacement at the ground ends of some connectors: the front wheel meets the
/// profile at distance V·t, a wheel `lag` behind it at V·t − lag (§8.1: "first at the front
/// tyre/road interface, and then at the rear … with a time delay", wheelbase / speed).
#[derive(Clone, Debug, PartialEq)]
pub struct RoadInput {
    /// (connector index, distance behind the front wheel).
    pub wheels: Vec<(usize, f64)>,
    /// Forward speed V, study length per second.
    pub speed: f64,
    /// The surface.
    pub surface: RoadSurface,
}

/// What drives the model.
#[derive(Clone, Debug, PartialEq)]
pub enum TransientInput {
    /// The drop test's modified step force at the study's excitation point.
    Drop(ModifiedStep),
    /// A recorded force history at the excitation point.
    Force(History),
    /// Road displacement under the wheels.
    Road(RoadInput),
}

/// A validated `[simulation]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Damping case whose linear rates the connectors without a law keep.
    pub case: usize,
    /// Record length, s.
    pub duration: f64,
    /// Output samples per second (320 in §4.1.2.2).
    pub sample_rate_hz: f64,
    /// The input.
    pub input: TransientInput,
    /// Nonlinear connector laws.
    pub laws: Vec<ConnectorLaw>,
    /// Relative tolerance of the integrator.
    pub relative_tolerance: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damper_curve_is_odd_with_separate_branches() {
        let c = DamperCurve::new(
            vec![0.0, 10.0, 20.0],
            vec![0.0, 50.0, 80.0],
            vec![0.0, 100.0, 250.0],
        )
        .unwrap();
        assert_eq!(c.force(5.0), 50.0);
        assert_eq!(c.force(-5.0), -25.0);
        assert_eq!(c.force(30.0), 400.0);
        assert_eq!(c.force(-30.0), -110.0);
        assert!(DamperCurve::new(vec![0.0, 0.0], vec![0.0, 1.0], vec![0.0, 1.0]).is_err());
    }

    #[test]
    fn speed_table_interpolates_fig_4_16() {
        let t = SpeedTable {
            speed: vec![0.0, 440.0],
            rate: vec![5.0, 1.0],
        };
        assert_eq!(t.at(0.0), 5.0);
        assert_eq!(t.at(220.0), 3.0);
        assert_eq!(t.at(1000.0), 1.0);
    }

    #[test]
    fn modified_step_rises_smoothly_to_its_level() {
        let s = ModifiedStep {
            start: 0.1,
            rise_time: 0.04,
            level: 510.0,
        };
        assert_eq!(s.at(0.05), 0.0);
        assert!((s.at(0.12) - 255.0).abs() < 1e-9);
        assert_eq!(s.at(1.0), 510.0);
    }
}
