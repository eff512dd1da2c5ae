//! Unit systems of a study.
//!
//! The equations of motion are the same in any consistent system, so the tool never converts
//! inside the numerics: a study is computed in the units it is written in and every output is
//! labelled in those units. The thesis works in lbf, in, s with mass in lbf·s²/in (Table 3.1);
//! `si` is N, m, kg, s.
//!
//! Layer: the ground; it imports nothing from the crate.

use serde::Deserialize;

/// A consistent system of units for a study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// lbf, in, s; mass in lbf·s²/in, as the thesis prints it.
    Imperial,
    /// N, m, kg, s.
    Si,
}

impl UnitSystem {
    /// Unit of length (displacement, attachment stations).
    pub fn length(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "in",
            UnitSystem::Si => "m",
        }
    }

    /// Unit of force.
    pub fn force(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "lbf",
            UnitSystem::Si => "N",
        }
    }

    /// Unit of mass.
    pub fn mass(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "lbf·s²/in",
            UnitSystem::Si => "kg",
        }
    }

    /// Unit of pitch inertia.
    pub fn inertia(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "lbf·in·s²",
            UnitSystem::Si => "kg·m²",
        }
    }

    /// Unit of a spring rate.
    pub fn stiffness(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "lbf/in",
            UnitSystem::Si => "N/m",
        }
    }

    /// Unit of a viscous damping rate.
    pub fn damping(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "lbf·s/in",
            UnitSystem::Si => "N·s/m",
        }
    }

    /// Standard gravity in this system's length unit per s², to turn a weight into a mass
    /// (the thesis gives the A.5 damper as "3.7 lb").
    pub fn standard_gravity(self) -> f64 {
        match self {
            UnitSystem::Imperial => 9.80665 / 0.0254,
            UnitSystem::Si => 9.80665,
        }
    }

    /// Unit of a translational response of the given derivative order per unit force:
    /// order 0 receptance, 1 mobility, 2 accelerance ('transfer mobility' in the thesis).
    pub fn translational_response_per_force(self, order: u8) -> String {
        let l = self.length();
        let f = self.force();
        match order {
            0 => format!("{l}/{f}"),
            1 => format!("({l}/s)/{f}"),
            _ => format!("({l}/s²)/{f}"),
        }
    }

    /// Unit of a rotational response of the given derivative order per unit force.
    pub fn rotational_response_per_force(self, order: u8) -> String {
        let f = self.force();
        match order {
            0 => format!("rad/{f}"),
            1 => format!("(rad/s)/{f}"),
            _ => format!("(rad/s²)/{f}"),
        }
    }

    /// Factors that turn this system's length, force and mass into SI (m, N, kg).
    pub fn to_si(self) -> SiFactors {
        match self {
            UnitSystem::Imperial => {
                let length = 0.0254;
                let force = 4.448_221_615_260_5;
                SiFactors {
                    length,
                    force,
                    mass: force / length,
                }
            }
            UnitSystem::Si => SiFactors {
                length: 1.0,
                force: 1.0,
                mass: 1.0,
            },
        }
    }
}

/// Multipliers from a unit system to SI; derived quantities follow from these three.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SiFactors {
    /// Metres per length unit.
    pub length: f64,
    /// Newtons per force unit.
    pub force: f64,
    /// Kilograms per mass unit (lbf·s²/in is 175.127 kg).
    pub mass: f64,
}

impl SiFactors {
    /// N/m per stiffness unit.
    pub fn stiffness(&self) -> f64 {
        self.force / self.length
    }
    /// N·s/m per damping unit.
    pub fn damping(&self) -> f64 {
        self.force / self.length
    }
    /// kg·m² per inertia unit.
    pub fn inertia(&self) -> f64 {
        self.mass * self.length * self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn imperial_mass_unit_is_175_kg() {
        let f = UnitSystem::Imperial.to_si();
        assert!((f.mass - 175.126_835_3).abs() < 1e-6);
    }

    #[test]
    fn standard_gravity_in_inches() {
        assert!((UnitSystem::Imperial.standard_gravity() - 386.0886).abs() < 1e-4);
    }
}
