//! Flexible bodies: the body's longitudinal bending (the 'shake' mode, thesis §5.2, §8.1) in
//! two interchangeable forms.
//!
//! - [`Beam`]: a free-free Euler–Bernoulli beam of Hermite-cubic finite elements along x,
//!   with mass per length μ and bending stiffness EI per element, plus the concentrated
//!   masses and rotary inertias at the nodes that §8.1 proposes ("a finite number of
//!   concentrated masses, each with an associated moment of inertia and second moment of
//!   area"). DOFs per node: vertical displacement w and rotation w' (positive front up, so a
//!   rigid motion is w = z + x·θ, as on a rigid body).
//! - [`ModalBody`]: rigid bounce z and pitch θ about the c.g. plus N bending modes, each a
//!   mass-normalised shape φ_k(x) with its frequency; a point at station x moves
//!   z + (x − x_g)·θ + Σ φ_k(x) q_k. A mode given by its effective mass m_eff at a station
//!   x_a has φ_k(x_a) = 1/√m_eff: held at its rigid DOFs, the station then responds like a
//!   single mass m_eff on a spring m_eff ω_k² (A.4's m7 on its 19 Hz structure).
//!
//! The modal form assumes its bending shapes are mass-orthogonal to the rigid motions (true
//! of a free-free beam's modes; [`ModalBody::from_beam`] builds one that is).
//!
//! Neighbours: uses `linalg`; used by `model::network`, `study::validate_bodies`.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::linalg::generalised_symmetric_eigen;

/// How a beam's element masses are distributed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassForm {
    /// The consistent (Hermite) mass matrix: exact rigid-body mass and inertia.
    Consistent,
    /// Half the element's mass at each node, with the half-element's rotary inertia about the
    /// node (μl³/24) so M stays positive definite; converges as the elements shrink.
    Lumped,
}

/// One beam element between consecutive nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamElement {
    /// Mass per unit length μ (mass/length).
    pub mass_per_length: f64,
    /// Bending stiffness EI (force·length²).
    pub bending_stiffness: f64,
}

/// A free-free beam of finite elements.
#[derive(Clone, Debug, PartialEq)]
pub struct Beam {
    /// Node stations x, strictly ascending (body frame, positive forward).
    pub stations: Vec<f64>,
    /// Elements, `stations.len() − 1` of them.
    pub elements: Vec<BeamElement>,
    /// Concentrated mass at each node (zeros where none).
    pub node_masses: Vec<f64>,
    /// Concentrated rotary inertia at each node (zeros where none).
    pub node_inertias: Vec<f64>,
    /// Element mass form.
    pub mass_form: MassForm,
}

/// Hermite cubic shape functions of an element of length `l` at local ξ ∈ [0, 1]:
/// w = N1 w_i + N2 θ_i + N3 w_j + N4 θ_j.
fn hermite(xi: f64, l: f64) -> [f64; 4] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ]
}

/// Derivatives dN/dx of [`hermite`].
fn hermite_slope(xi: f64, l: f64) -> [f64; 4] {
    let x2 = xi * xi;
    [
        (-6.0 * xi + 6.0 * x2) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ]
}

/// The element containing station x (the first one for a shared node) and local ξ.
fn locate(stations: &[f64], x: f64) -> Option<(usize, f64)> {
    let n = stations.len();
    if n < 2 || x < stations[0] || x > stations[n - 1] {
        return None;
    }
    let e = stations.windows(2).position(|w| x <= w[1]).unwrap_or(n - 2);
    let l = stations[e + 1] - stations[e];
    Some((e, (x - stations[e]) / l))
}

impl Beam {
    /// A uniform beam of `elements` equal elements over [x0, x0 + length].
    pub fn uniform(
        x0: f64,
        length: f64,
        elements: usize,
        mass_per_length: f64,
        bending_stiffness: f64,
        mass_form: MassForm,
    ) -> Beam {
        let stations = (0..=elements)
            .map(|i| x0 + length * i as f64 / elements as f64)
            .collect();
        Beam {
            stations,
            elements: vec![
                BeamElement {
                    mass_per_length,
                    bending_stiffness
                };
                elements
            ],
            node_masses: vec![0.0; elements + 1],
            node_inertias: vec![0.0; elements + 1],
            mass_form,
        }
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.stations.len()
    }

    /// Number of DOFs (2 per node: w, w').
    pub fn dof_count(&self) -> usize {
        2 * self.nodes()
    }

    /// True when x lies on the beam.
    pub fn contains(&self, x: f64) -> bool {
        locate(&self.stations, x).is_some()
    }

    /// Mass and stiffness matrices in node order (w_0, w'_0, w_1, w'_1, …).
    pub fn matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dof_count();
        let mut m = DMatrix::zeros(n, n);
        let mut k = DMatrix::zeros(n, n);
        for (e, el) in self.elements.iter().enumerate() {
            let l = self.stations[e + 1] - self.stations[e];
            let ei = el.bending_stiffness / l.powi(3);
            let ke = [
                [12.0, 6.0 * l, -12.0, 6.0 * l],
                [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
                [-12.0, -6.0 * l, 12.0, -6.0 * l],
                [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
            ];
            let mu = el.mass_per_length * l;
            let me = match self.mass_form {
                MassForm::Consistent => {
                    let c = mu / 420.0;
                    [
                        [156.0 * c, 22.0 * l * c, 54.0 * c, -13.0 * l * c],
                        [
                            22.0 * l * c,
                            4.0 * l * l * c,
                            13.0 * l * c,
                            -3.0 * l * l * c,
                        ],
                        [54.0 * c, 13.0 * l * c, 156.0 * c, -22.0 * l * c],
                        [
                            -13.0 * l * c,
                            -3.0 * l * l * c,
                            -22.0 * l * c,
                            4.0 * l * l * c,
                        ],
                    ]
                }
                MassForm::Lumped => {
                    let r = mu * l * l / 24.0;
                    [
                        [mu / 2.0, 0.0, 0.0, 0.0],
                        [0.0, r, 0.0, 0.0],
                        [0.0, 0.0, mu / 2.0, 0.0],
                        [0.0, 0.0, 0.0, r],
                    ]
                }
            };
            let at = 2 * e;
            for i in 0..4 {
                for j in 0..4 {
                    k[(at + i, at + j)] += ei * ke[i][j];
                    m[(at + i, at + j)] += me[i][j];
                }
            }
        }
        for i in 0..self.nodes() {
            m[(2 * i, 2 * i)] += self.node_masses[i];
            m[(2 * i + 1, 2 * i + 1)] += self.node_inertias[i];
        }
        (m, k)
    }

    /// Row vector v with the vertical displacement at station x = vᵀ (beam DOFs);
    /// `None` when x is off the beam.
    pub fn displacement_row(&self, x: f64) -> Option<Vec<(usize, f64)>> {
        let (e, xi) = locate(&self.stations, x)?;
        let l = self.stations[e + 1] - self.stations[e];
        let n = hermite(xi, l);
        Some((0..4).map(|i| (2 * e + i, n[i])).collect())
    }

    /// Row vector of the section rotation w'(x); `None` when x is off the beam.
    pub fn rotation_row(&self, x: f64) -> Option<Vec<(usize, f64)>> {
        let (e, xi) = locate(&self.stations, x)?;
        let l = self.stations[e + 1] - self.stations[e];
        let n = hermite_slope(xi, l);
        Some((0..4).map(|i| (2 * e + i, n[i])).collect())
    }

    /// Rigid-body properties: total mass, c.g. station, pitch inertia about the c.g.
    pub fn rigid_properties(&self) -> (f64, f64, f64) {
        let (m, _) = self.matrices();
        let n = self.nodes();
        let bounce = DVector::from_fn(2 * n, |r, _| if r % 2 == 0 { 1.0 } else { 0.0 });
        let moment = DVector::from_fn(2 * n, |r, _| {
            if r % 2 == 0 {
                self.stations[r / 2]
            } else {
                1.0
            }
        });
        let mass = (bounce.transpose() * &m * &bounce)[(0, 0)];
        let first = (bounce.transpose() * &m * &moment)[(0, 0)];
        let centre = first / mass;
        let pitch = &moment - &bounce * centre;
        let inertia = (pitch.transpose() * &m * &pitch)[(0, 0)];
        (mass, centre, inertia)
    }
}

/// A bending mode shape φ(x), mass-normalised.
#[derive(Clone, Debug, PartialEq)]
pub enum ModeShape {
    /// Values at stations, interpolated linearly between them (a shape known only where
    /// things attach).
    Table {
        /// Stations, strictly ascending.
        stations: Vec<f64>,
        /// φ at each station.
        values: Vec<f64>,
    },
    /// Nodal values and slopes interpolated by Hermite cubics (a beam's eigenvector).
    Hermite {
        /// Stations, strictly ascending.
        stations: Vec<f64>,
        /// φ at each station.
        values: Vec<f64>,
        /// φ' at each station.
        slopes: Vec<f64>,
    },
    /// `scale` · W_k(ξ) of a uniform free-free beam, ξ = (x − start)/length ∈ [0, 1], with
    /// W = cosh βξ + cos βξ − σ (sinh βξ + sin βξ), cosh β cos β = 1, σ = (cosh β − cos β) /
    /// (sinh β − sin β); ∫₀¹ W² dξ = 1, so scale = 1/√(beam mass) is mass-normalised.
    FreeFree {
        /// β_k L (4.7300 for the first bending mode).
        beta: f64,
        /// Station of the rear end.
        start: f64,
        /// Beam length L.
        length: f64,
        /// Multiplier on W.
        scale: f64,
    },
}

/// β_k L of the k-th (1-based) free-free bending mode: the k-th positive root of
/// cosh β cos β = 1 after β = 0, by bisection near (2k + 1)π/2.
pub fn free_free_beta(k: usize) -> f64 {
    let f = |b: f64| b.cosh() * b.cos() - 1.0;
    let centre = (2 * k + 1) as f64 * PI / 2.0;
    let (mut a, mut b) = (centre - 0.5, centre + 0.5);
    let fa = f(a);
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if (f(mid) > 0.0) == (fa > 0.0) {
            a = mid;
        } else {
            b = mid;
        }
    }
    0.5 * (a + b)
}

impl ModeShape {
    /// φ at x; `None` off the shape's extent.
    pub fn value(&self, x: f64) -> Option<f64> {
        match self {
            ModeShape::Table { stations, values } => {
                let (e, xi) = locate(stations, x)?;
                Some(values[e] + xi * (values[e + 1] - values[e]))
            }
            ModeShape::Hermite {
                stations,
                values,
                slopes,
            } => {
                let (e, xi) = locate(stations, x)?;
                let l = stations[e + 1] - stations[e];
                let n = hermite(xi, l);
                Some(
                    n[0] * values[e]
                        + n[1] * slopes[e]
                        + n[2] * values[e + 1]
                        + n[3] * slopes[e + 1],
                )
            }
            ModeShape::FreeFree {
                beta,
                start,
                length,
                scale,
            } => {
                let xi = (x - start) / length;
                if !(0.0..=1.0).contains(&xi) {
                    return None;
                }
                let b = *beta;
                let sigma = (b.cosh() - b.cos()) / (b.sinh() - b.sin());
                let bx = b * xi;
                Some(scale * (bx.cosh() + bx.cos() - sigma * (bx.sinh() + bx.sin())))
            }
        }
    }

    /// The stations over which the shape is defined.
    pub fn extent(&self) -> (f64, f64) {
        match self {
            ModeShape::Table { stations, .. } | ModeShape::Hermite { stations, .. } => {
                (stations[0], stations[stations.len() - 1])
            }
            ModeShape::FreeFree { start, length, .. } => (*start, start + length),
        }
    }

    /// The same shape times `factor`.
    pub fn scaled(&self, factor: f64) -> ModeShape {
        match self {
            ModeShape::Table { stations, values } => ModeShape::Table {
                stations: stations.clone(),
                values: values.iter().map(|v| v * factor).collect(),
            },
            ModeShape::Hermite {
                stations,
                values,
                slopes,
            } => ModeShape::Hermite {
                stations: stations.clone(),
                values: values.iter().map(|v| v * factor).collect(),
                slopes: slopes.iter().map(|v| v * factor).collect(),
            },
            ModeShape::FreeFree {
                beta,
                start,
                length,
                scale,
            } => ModeShape::FreeFree {
                beta: *beta,
                start: *start,
                length: *length,
                scale: scale * factor,
            },
        }
    }
}

/// One bending mode of a [`ModalBody`].
#[derive(Clone, Debug, PartialEq)]
pub struct BendingMode {
    /// Free-free natural frequency, Hz (the 'shake' frequency, 19 Hz in A.4).
    pub frequency_hz: f64,
    /// Mass-normalised shape (modal mass 1).
    pub shape: ModeShape,
}

impl BendingMode {
    /// A mode given by its effective mass at a station (m7 = 1.575 at c in A.2.6): the shape
    /// is scaled so φ(x_a) = 1/√m_eff. `None` when the shape is zero or undefined at x_a.
    pub fn from_effective_mass(
        frequency_hz: f64,
        shape: &ModeShape,
        effective_mass: f64,
        at_x: f64,
    ) -> Option<BendingMode> {
        let v = shape.value(at_x)?;
        if v == 0.0 || !v.is_finite() {
            return None;
        }
        Some(BendingMode {
            frequency_hz,
            shape: shape.scaled(1.0 / (v.abs() * effective_mass.sqrt())),
        })
    }

    /// Effective mass 1/φ(x)² at station x (infinite at a node of the mode).
    pub fn effective_mass_at(&self, x: f64) -> Option<f64> {
        self.shape.value(x).map(|v| 1.0 / (v * v))
    }
}

/// Rigid bounce/pitch plus bending modes.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalBody {
    /// Total mass (m2).
    pub mass: f64,
    /// Pitch inertia about the c.g. (j2).
    pub inertia: f64,
    /// Station of the c.g. in the body frame (0 when stations are measured from it).
    pub centre: f64,
    /// Bending modes, ascending in frequency.
    pub modes: Vec<BendingMode>,
}

impl ModalBody {
    /// The compact form of a beam: its rigid properties and its lowest `count` bending modes
    /// (mass-normalised eigenvectors interpolated by the beam's own Hermite functions).
    /// `None` if the beam's mass matrix is not positive definite.
    pub fn from_beam(beam: &Beam, count: usize) -> Option<ModalBody> {
        let (mass, centre, inertia) = beam.rigid_properties();
        let (m, k) = beam.matrices();
        let eig = generalised_symmetric_eigen(&k, &m)?;
        // The two lowest roots are the free-free rigid motions (ω = 0).
        let modes = (2..(2 + count).min(eig.values.len()))
            .map(|c| {
                let v = eig.vectors.column(c);
                let sign = if v[0] < 0.0 { -1.0 } else { 1.0 };
                BendingMode {
                    frequency_hz: eig.values[c].max(0.0).sqrt() / (2.0 * PI),
                    shape: ModeShape::Hermite {
                        stations: beam.stations.clone(),
                        values: (0..beam.nodes()).map(|i| sign * v[2 * i]).collect(),
                        slopes: (0..beam.nodes()).map(|i| sign * v[2 * i + 1]).collect(),
                    },
                }
            })
            .collect();
        Some(ModalBody {
            mass,
            inertia,
            centre,
            modes,
        })
    }

    /// Number of DOFs: z, θ and one per bending mode.
    pub fn dof_count(&self) -> usize {
        2 + self.modes.len()
    }

    /// True when every mode's shape is defined at x.
    pub fn contains(&self, x: f64) -> bool {
        self.modes.iter().all(|m| m.shape.value(x).is_some())
    }

    /// Mass matrix diag(m, J, 1, …, 1) and stiffness diag(0, 0, ω_1², …).
    pub fn matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dof_count();
        let mut m = DMatrix::identity(n, n);
        m[(0, 0)] = self.mass;
        m[(1, 1)] = self.inertia;
        let mut k = DMatrix::zeros(n, n);
        for (i, mode) in self.modes.iter().enumerate() {
            k[(2 + i, 2 + i)] = (2.0 * PI * mode.frequency_hz).powi(2);
        }
        (m, k)
    }

    /// Row of the vertical displacement at x: (1, x − x_g, φ_1(x), …); a mode undefined at
    /// x contributes 0 (validation keeps attachments inside every shape).
    pub fn displacement_row(&self, x: f64) -> Vec<f64> {
        let mut v = vec![1.0, x - self.centre];
        v.extend(self.modes.iter().map(|m| m.shape.value(x).unwrap_or(0.0)));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_free_roots_are_the_textbook_ones() {
        assert!((free_free_beta(1) - 4.730_040_7).abs() < 1e-6);
        assert!((free_free_beta(2) - 7.853_204_6).abs() < 1e-6);
    }

    #[test]
    fn free_free_shape_is_unit_mean_square() {
        let s = ModeShape::FreeFree {
            beta: free_free_beta(1),
            start: 0.0,
            length: 1.0,
            scale: 1.0,
        };
        let n = 20_000;
        let mean: f64 = (0..n)
            .map(|i| s.value((i as f64 + 0.5) / n as f64).unwrap().powi(2))
            .sum::<f64>()
            / n as f64;
        assert!((mean - 1.0).abs() < 1e-6, "∫W² = {mean}");
        assert!((s.value(0.0).unwrap() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn consistent_mass_keeps_rigid_inertia() {
        let b = Beam::uniform(-2.0, 4.0, 3, 1.5, 100.0, MassForm::Consistent);
        let (m, c, j) = b.rigid_properties();
        assert!((m - 6.0).abs() < 1e-12 && c.abs() < 1e-12);
        assert!((j - 6.0 * 16.0 / 12.0).abs() < 1e-12);
    }

    #[test]
    fn hermite_interpolates_a_rigid_motion_exactly() {
        let b = Beam::uniform(0.0, 3.0, 3, 1.0, 1.0, MassForm::Consistent);
        let (z, th) = (0.7, -0.2);
        let x = 1.37;
        let row = b.displacement_row(x).unwrap();
        let w: f64 = row
            .iter()
            .map(|&(d, n)| {
                n * if d % 2 == 0 {
                    z + th * b.stations[d / 2]
                } else {
                    th
                }
            })
            .sum();
        assert!((w - (z + th * x)).abs() < 1e-12);
        assert!(b.displacement_row(3.1).is_none());
    }
}
