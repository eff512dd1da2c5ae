//! Den Hartog's damped vibration absorber (thesis A.4): the optimum tuning and damping of an
//! absorber mass on a spring and damper fixed to a main mass on its own spring.
//!
//! Neighbours: the study layer names the four elements ([`DenHartog`]); `commands::mounts`
//! sets these formulas beside the numerical minimax optimum of `optimise`.

use std::f64::consts::PI;

use crate::model::{DampingCase, Network};

/// Den Hartog's damped absorber (A.4): a main mass on its spring with an absorber mass on
/// another spring and damper.
#[derive(Clone, Debug, PartialEq)]
pub struct DenHartog {
    /// Main mass (m7, the body's front end).
    pub main: usize,
    /// Absorber mass (m1, the engine).
    pub absorber: usize,
    /// The main mass's spring to ground.
    pub main_spring: usize,
    /// The absorber's spring and damper (the engine mounts).
    pub absorber_spring: usize,
}

/// Den Hartog's optimum absorber for a network, and the installed damping on both bases.
#[derive(Clone, Debug, PartialEq)]
pub struct AbsorberOptimum {
    /// μ = m_absorber / m_main.
    pub mass_ratio: f64,
    /// The main mass's own frequency on its spring, Hz (ω7 in A.4).
    pub main_hz: f64,
    /// Optimum absorber tuning f_main/(1 + μ), Hz (A.4(1)).
    pub tuning_hz: f64,
    /// Absorber spring rate that gives the optimum tuning.
    pub optimum_stiffness: f64,
    /// Optimum damping factor √(3μ / 8(1 + μ)³), on c_c = 2·m_absorber·ω_main (A.4(5)).
    pub damping_factor: f64,
    /// The optimum's damping rate.
    pub optimum_rate: f64,
    /// Magnification at the fixed points, √(1 + 2/μ) (A.4(3)).
    pub fixed_point_magnification: f64,
    /// The design case's installed rate on the absorber's damper.
    pub installed_rate: f64,
    /// The installed rate as a damping factor on 2·m_absorber·ω_main.
    pub installed_factor_main_basis: f64,
    /// The installed rate as a damping factor on 2·m_absorber·ω_absorber (eq. 3.4(6)).
    pub installed_factor_own_basis: f64,
}

impl DenHartog {
    /// Den Hartog's optimum for `network`, with the installed rates of `case`.
    pub fn optimum(&self, network: &Network, case: &DampingCase) -> AbsorberOptimum {
        let m_main = network.bodies[self.main].mass();
        let m_abs = network.bodies[self.absorber].mass();
        let k_main = network.connectors[self.main_spring].stiffness;
        let mu = m_abs / m_main;
        let w_main = (k_main / m_main).sqrt();
        let main_hz = w_main / (2.0 * PI);
        let tuning_hz = main_hz / (1.0 + mu);
        let damping_factor = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
        let installed_rate = case.rates[self.absorber_spring].rate;
        let k_abs = network.connectors[self.absorber_spring].stiffness;
        let w_abs = (k_abs / m_abs).sqrt();
        AbsorberOptimum {
            mass_ratio: mu,
            main_hz,
            tuning_hz,
            optimum_stiffness: m_abs * (2.0 * PI * tuning_hz).powi(2),
            damping_factor,
            // Den Hartog's critical damping is c_c = 2 m Ω_n with Ω_n the main system's
            // frequency.
            optimum_rate: 2.0 * m_abs * w_main * damping_factor,
            fixed_point_magnification: (1.0 + 2.0 / mu).sqrt(),
            installed_rate,
            installed_factor_main_basis: installed_rate / (2.0 * m_abs * w_main),
            installed_factor_own_basis: installed_rate / (2.0 * m_abs * w_abs),
        }
    }
}

/// Tuning frequency √(k/m)/2π of an absorber of mass `mass` on a spring of rate `stiffness`, Hz.
pub fn tuning_hz(stiffness: f64, mass: f64) -> f64 {
    (stiffness / mass).sqrt() / (2.0 * PI)
}

/// A damping rate as a damping factor on c_c = 2·m·ω (ω in rad/s).
pub fn damping_factor_on(rate: f64, mass: f64, omega: f64) -> f64 {
    rate / (2.0 * mass * omega)
}

/// A damping rate as a damping factor on the absorber's own critical rate 2·√(k·m).
pub fn own_damping_factor(rate: f64, stiffness: f64, mass: f64) -> f64 {
    rate / (2.0 * (stiffness * mass).sqrt())
}
