//! The general point solve of [`FrfEngine`]: several load cases on one factorisation, dampers
//! on end bushes (complex stiffness per frequency) and force outputs — everything the SIMD
//! lockstep sweeps do not hold.
//!
//! Neighbours: part of `analysis::frf`; uses `linalg`, `model`.

use nalgebra::Complex;

use super::shapes::{ForceTerm, GroundTerms, LoadShape};
use super::{omega, row_major, FrfEngine, SingularAt, Workspace, MAX_LOADS};
use crate::model::{DampingCase, Model, Network, Probe, ProbeTarget, RateSchedule};

impl FrfEngine {
    /// Prepare the response of `probes` to each of `loads` (at least one), all solved on one
    /// factorisation of Z per frequency. Output `o` of load `l` is output index
    /// `l * probes.len() + o`.
    ///
    /// # Panics
    /// When `loads` is empty.
    pub fn with_loads(
        model: &Model,
        network: &Network,
        case: &DampingCase,
        loads: &[LoadShape],
        probes: &[Probe],
    ) -> FrfEngine {
        assert!(!loads.is_empty(), "FrfEngine::with_loads: no load");
        let damping = model.case_damping(case);
        let series: Vec<(Vec<f64>, RateSchedule)> = damping
            .series_dampers()
            .iter()
            .map(|d| {
                let b = &model.incidence[d.connector];
                (row_major(&(b * b.transpose())), d.rate)
            })
            .collect();
        let forces: Vec<Vec<ForceTerm>> = probes
            .iter()
            .map(|p| match p.target {
                ProbeTarget::Force(set) => set
                    .indices()
                    .map(|j| ForceTerm {
                        incidence: model.incidence[j].iter().copied().collect(),
                        connector: network.connectors[j].clone(),
                        rate: case.rates[j],
                    })
                    .collect(),
                _ => Vec::new(),
            })
            .collect();
        let ground: Vec<GroundTerms> = loads
            .iter()
            .map(|l| GroundTerms::new(model, network, &case.rates, l, probes))
            .collect();
        let lockstep = loads.len() == 1
            && loads[0].exponent == 0.0
            && ground.iter().all(GroundTerms::is_empty)
            && series.is_empty()
            && forces.iter().all(Vec::is_empty);
        // One matrix per band, taken through `CaseDamping::at` at the band's lower edge so
        // the band lookup in `band` picks exactly the matrix `at` would.
        let damping_rows = std::iter::once(f64::NEG_INFINITY)
            .chain(damping.switching_frequencies().iter().copied())
            .map(|f| row_major(damping.at(f)))
            .collect();
        FrfEngine {
            n: model.size(),
            mass: row_major(&model.mass),
            stiffness: row_major(&model.stiffness),
            hysteretic: row_major(&model.hysteretic),
            damping,
            damping_rows,
            load: loads[0].vector.iter().copied().collect(),
            loads: loads.to_vec(),
            ground,
            forces,
            series,
            lockstep,
            probes: probes
                .iter()
                .map(|p| {
                    let c = model.probe_vector(network, p.target);
                    (c.iter().copied().collect(), p.quantity.order())
                })
                .collect(),
        }
    }

    /// Z with the series dampers at `f_hz` into `ws.a`; ω.
    #[inline(always)]
    fn assemble_general(&self, f_hz: f64, ws: &mut Workspace) -> f64 {
        let w = omega(f_hz);
        let c = &self.damping_rows[self.band(f_hz)];
        for (k, a) in ws.a.iter_mut().enumerate() {
            *a = Complex::new(
                self.stiffness[k] - w * w * self.mass[k],
                w * c[k] + self.hysteretic[k],
            );
        }
        for (outer, rate) in &self.series {
            let ks = rate.complex_stiffness(f_hz);
            for (a, &b) in ws.a.iter_mut().zip(outer) {
                *a += ks * b;
            }
        }
        w
    }

    /// Load `l`'s right-hand side at its amplitude (a road's through its tyres' k*), written
    /// through `set(i, value)`.
    #[inline(always)]
    pub(super) fn load_rhs(
        &self,
        l: usize,
        f_hz: f64,
        mut set: impl FnMut(usize, Complex<f64>, bool),
    ) {
        let load = &self.loads[l];
        let s = load.amplitude(f_hz);
        for i in 0..self.n {
            set(i, Complex::new(load.vector[i] * s, 0.0), false);
        }
        self.ground[l].add_rhs(f_hz, |i, v| set(i, v, true));
    }

    /// Probe `o` under load `l` from that load's displacements `x`: (iω)^order · cᵀx for a
    /// motion, Σ k*·(bᵀx) for a force, plus what it reads of the moving ground.
    #[inline(always)]
    pub(super) fn project_general(
        &self,
        l: usize,
        o: usize,
        f_hz: f64,
        w: f64,
        x: impl Fn(usize) -> Complex<f64>,
    ) -> Complex<f64> {
        let (c, order) = &self.probes[o];
        let terms = &self.forces[o];
        let mut y = if terms.is_empty() {
            let y: Complex<f64> = c
                .iter()
                .enumerate()
                .filter(|(_, &ci)| ci != 0.0)
                .map(|(i, &ci)| x(i) * ci)
                .sum();
            y * Complex::new(0.0, w).powu(u32::from(*order))
        } else {
            terms
                .iter()
                .map(|t| {
                    let d: Complex<f64> =
                        t.incidence.iter().enumerate().map(|(i, &b)| x(i) * b).sum();
                    t.connector.complex_stiffness(&t.rate, f_hz) * d
                })
                .sum()
        };
        if !self.ground[l].is_empty() {
            y += self.ground[l].offset(o, f_hz);
        }
        y
    }

    /// Z with the series dampers, and every load's right-hand side at its amplitude (a road's
    /// through its tyres' k*), solved on one factorisation; then every (load, output) pair
    /// projected, plus what it reads of the moving ground. The general path: several loads,
    /// road inputs, series dampers, force outputs.
    pub(super) fn outputs_general(
        &self,
        f_hz: f64,
        ws: &mut Workspace,
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let (n, nl, np) = (self.n, self.loads.len(), self.probes.len());
        let w = self.assemble_general(f_hz, ws);
        for l in 0..nl {
            let many = &mut ws.many;
            self.load_rhs(l, f_hz, |i, v, add| {
                if add {
                    many[i * nl + l] += v;
                } else {
                    many[i * nl + l] = v;
                }
            });
        }
        if !crate::linalg::solve_many_in_place(n, &mut ws.a, &mut ws.many, nl) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        for l in 0..nl {
            for o in 0..np {
                out[l * np + o] = self.project_general(l, o, f_hz, w, |i| ws.many[i * nl + l]);
            }
        }
        Ok(())
    }

    /// Output `index` alone on the general path: the same Z, only its own load's right-hand
    /// side solved and only it projected. Each column of the several-load elimination sees
    /// the operations of a one-column one, so this is bit-for-bit the value
    /// [`Self::outputs_general`] gives (and about half its cost, which matters to the peak
    /// refinement, several dozen single-output solves per peak).
    pub(super) fn output_general(
        &self,
        f_hz: f64,
        index: usize,
        ws: &mut Workspace,
    ) -> Result<Complex<f64>, SingularAt> {
        let np = self.probes.len();
        let (l, o) = (index / np, index % np);
        let w = self.assemble_general(f_hz, ws);
        let x = &mut ws.x;
        self.load_rhs(l, f_hz, |i, v, add| {
            if add {
                x[i] += v;
            } else {
                x[i] = v;
            }
        });
        if !crate::linalg::solve_many_in_place(self.n, &mut ws.a, &mut ws.x, 1) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        Ok(self.project_general(l, o, f_hz, w, |i| ws.x[i]))
    }

    /// The outputs `indices` alone on the general path into `out` (one value per index):
    /// the same Z, only the loads they read solved (one column each) and only they
    /// projected. Bit-for-bit the values [`Self::outputs_general`] gives them, for the
    /// reason [`Self::output_general`] gives; the peak scans, which read a few outputs of one
    /// load, pay for those alone.
    pub(super) fn outputs_general_of(
        &self,
        f_hz: f64,
        indices: &[usize],
        ws: &mut Workspace,
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let (n, np) = (self.n, self.probes.len());
        let mut loads = [usize::MAX; MAX_LOADS];
        let mut count = 0;
        for &index in indices {
            let l = index / np;
            if !loads[..count].contains(&l) {
                if count == MAX_LOADS {
                    return self.outputs_general_each(f_hz, indices, ws, out);
                }
                loads[count] = l;
                count += 1;
            }
        }
        let w = self.assemble_general(f_hz, ws);
        for (column, &l) in loads[..count].iter().enumerate() {
            let many = &mut ws.many;
            self.load_rhs(l, f_hz, |i, v, add| {
                if add {
                    many[i * count + column] += v;
                } else {
                    many[i * count + column] = v;
                }
            });
        }
        if !crate::linalg::solve_many_in_place(n, &mut ws.a, &mut ws.many[..n * count], count) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        for (o, &index) in out.iter_mut().zip(indices) {
            let (l, p) = (index / np, index % np);
            let column = loads[..count].iter().position(|&m| m == l).unwrap_or(0);
            *o = self.project_general(l, p, f_hz, w, |i| ws.many[i * count + column]);
        }
        Ok(())
    }

    /// [`Self::outputs_general_of`] one output at a time (more loads than it holds at once).
    fn outputs_general_each(
        &self,
        f_hz: f64,
        indices: &[usize],
        ws: &mut Workspace,
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        for (o, &index) in out.iter_mut().zip(indices) {
            *o = self.output_general(f_hz, index, ws)?;
        }
        Ok(())
    }
}
