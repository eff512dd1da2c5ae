//! Frequency response: solve (K − ω²M + iωC(ω) + iH) x = F per frequency and turn x into each
//! output's response per unit force, (iω)^p · cᵀx / P (p = 2: the thesis's 'transfer mobility',
//! acceleration / force at the tyre, §3.7.7).
//!
//! Neighbours: uses `linalg`, `linalg::lanes`, `model`; used by `analysis::peaks`,
//! `analysis::shake`, `commands`, `commands::compare`, `commands::frf`, `commands::identify`,
//! `optimise`, `optimise::evaluate`, `optimise::sensitivity`, `optimise::sqp`, `optimise::sweep`,
//! `study::frf_paths_test`.

use nalgebra::{Complex, DVector};
use rayon::prelude::*;

use crate::linalg::lanes::{with_fma, Cx, Lanes};
use crate::linalg::solve_in_place;

mod general;
mod general_lanes;
mod lockstep;
mod shapes;
use crate::model::{CaseDamping, DampingCase, Model, Network, Probe, RateSchedule};
use shapes::ForceTerm;
pub use shapes::{GroundMotion, GroundTerms, LoadShape};

/// Everything needed to evaluate one case's frequency response, assembled once.
#[derive(Clone, Debug)]
pub struct FrfEngine {
    n: usize,
    mass: Vec<f64>,
    stiffness: Vec<f64>,
    hysteretic: Vec<f64>,
    damping: CaseDamping,
    /// `damping.at(f)` for each band between the switching frequencies, row-major.
    damping_rows: Vec<Vec<f64>>,
    /// Generalised force of a unit load (the response is per unit force): the first of
    /// `loads`, which the lockstep sweeps use.
    load: Vec<f64>,
    /// Every load case's right-hand side, solved together on one factorisation of Z.
    loads: Vec<LoadShape>,
    /// Per load case, what a road's moved ground ends add (empty for a force or moment).
    ground: Vec<GroundTerms>,
    /// Output row vectors and derivative orders.
    probes: Vec<(Vec<f64>, u8)>,
    /// Per output, the connectors whose forces it sums (empty for a motion output).
    forces: Vec<Vec<ForceTerm>>,
    /// Dampers on end bushes: b bᵀ row-major and the rate, added to Z per frequency.
    series: Vec<(Vec<f64>, RateSchedule)>,
    /// True when the SIMD lockstep sweeps apply: one load of constant amplitude, no road
    /// input, no series damper and no force output (their terms are complex functions of ω
    /// per point).
    lockstep: bool,
}

/// Buffers for one evaluation, reused across frequencies.
#[derive(Clone, Debug)]
pub struct Workspace {
    a: Vec<Complex<f64>>,
    x: Vec<Complex<f64>>,
    /// n × loads displacements, row-major, for the several-load path.
    many: Vec<Complex<f64>>,
}

/// The dynamic stiffness matrix is singular at this frequency (an undamped resonance hit
/// exactly, or 0 Hz on an unrestrained model).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the dynamic stiffness is singular at {frequency_hz} Hz")]
pub struct SingularAt {
    /// Where.
    pub frequency_hz: f64,
}

fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * n).map(|k| m[(k / n, k % n)]).collect()
}

/// Loads the general path solves together on one factorisation (stack arrays, no
/// allocation); more go one at a time.
const MAX_LOADS: usize = 8;

/// ω = 2π f, rad/s.
#[inline(always)]
fn omega(f_hz: f64) -> f64 {
    2.0 * std::f64::consts::PI * f_hz
}

/// Z_ij = (K_ij − ω² M_ij) + i (ω C_ij + H_ij), each part one fused multiply-add.
#[inline(always)]
fn dynamic_stiffness<L: Lanes>(w: L, w2: L, k: f64, m: f64, c: L, h: f64) -> Cx<L> {
    Cx {
        re: w2.neg_mul_add(L::splat(m), L::splat(k)),
        im: w.mul_add(c, L::splat(h)),
    }
}

/// One output from the displacements x: (iω)^order · Σ c_i x_i (zero c_i skipped).
#[inline(always)]
fn project<L: Lanes>(c: &[f64], order: u8, w: L, x: impl Fn(usize) -> Cx<L>) -> Cx<L> {
    let mut y = Cx {
        re: L::splat(0.0),
        im: L::splat(0.0),
    };
    for (i, &ci) in c.iter().enumerate() {
        if ci != 0.0 {
            let (ci, xi) = (L::splat(ci), x(i));
            y = Cx {
                re: ci.mul_add(xi.re, y.re),
                im: ci.mul_add(xi.im, y.im),
            };
        }
    }
    // iω (a + ib) = −ωb + iωa, once per order.
    for _ in 0..order {
        y = Cx {
            re: w.mul(y.im).neg(),
            im: w.mul(y.re),
        };
    }
    y
}

impl FrfEngine {
    /// Prepare the response of `probes` to a unit force at the load point, under `case`.
    pub fn new(
        model: &Model,
        network: &Network,
        case: &DampingCase,
        load_vector: &DVector<f64>,
        probes: &[Probe],
    ) -> FrfEngine {
        let loads = [LoadShape::constant(load_vector.clone())];
        FrfEngine::with_loads(model, network, case, &loads, probes)
    }

    /// Number of DOFs.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Number of outputs: every probe under every load case.
    pub fn output_count(&self) -> usize {
        self.probes.len() * self.loads.len()
    }

    /// Number of load cases.
    pub fn load_count(&self) -> usize {
        self.loads.len()
    }

    /// Frequencies where the case's damping rates switch.
    pub fn switching_frequencies(&self) -> &[f64] {
        self.damping.switching_frequencies()
    }

    /// A workspace sized for this engine.
    pub fn workspace(&self) -> Workspace {
        Workspace {
            a: vec![Complex::new(0.0, 0.0); self.n * self.n],
            x: vec![Complex::new(0.0, 0.0); self.n],
            many: vec![Complex::new(0.0, 0.0); self.n * self.loads.len()],
        }
    }

    /// Index into `damping_rows` of the band `CaseDamping::at(f_hz)` selects.
    #[inline(always)]
    fn band(&self, f_hz: f64) -> usize {
        self.damping
            .switching_frequencies()
            .iter()
            .take_while(|&&e| e <= f_hz)
            .count()
    }

    /// Displacements per unit force at `f_hz`, left in `ws` and returned.
    pub fn displacements<'w>(
        &self,
        f_hz: f64,
        ws: &'w mut Workspace,
    ) -> Result<&'w [Complex<f64>], SingularAt> {
        if !self.solve_point(f_hz, ws) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        Ok(&ws.x)
    }

    /// Assemble and solve one point into `ws.x`; false at a zero pivot. Every one-point path
    /// calls this. It uses the general-n elimination over slices: a single point is
    /// latency-bound, so unrolled copies (one per size) would buy little and cost build time.
    /// It performs the lockstep kernel's operations in the same order (tested).
    fn solve_point(&self, f_hz: f64, ws: &mut Workspace) -> bool {
        with_fma(|| self.solve_dynamic(f_hz, ws))
    }

    /// Assemble into `ws` and solve, any n.
    #[inline(always)]
    fn solve_dynamic(&self, f_hz: f64, ws: &mut Workspace) -> bool {
        let n = self.n;
        let w = omega(f_hz);
        let w2 = w * w;
        let c = &self.damping_rows[self.band(f_hz)];
        for i in 0..n {
            for j in 0..n {
                let k = i * n + j;
                ws.a[k] = dynamic_stiffness(
                    w,
                    w2,
                    self.stiffness[k],
                    self.mass[k],
                    c[k],
                    self.hysteretic[k],
                )
                .into();
            }
            ws.x[i] = Complex::new(self.load[i], 0.0);
        }
        solve_in_place(n, &mut ws.a, &mut ws.x)
    }

    /// Every output's complex response per unit force at `f_hz`, written into `out`.
    pub fn outputs_into(
        &self,
        f_hz: f64,
        ws: &mut Workspace,
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        if !self.lockstep {
            return self.outputs_general(f_hz, ws, out);
        }
        if !self.solve_point(f_hz, ws) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        let project_all = |x: &[Complex<f64>], out: &mut [Complex<f64>]| {
            for (o, (c, order)) in out.iter_mut().zip(&self.probes) {
                *o = project(c, *order, omega(f_hz), |i| x[i].into()).into();
            }
        };
        with_fma(|| project_all(&ws.x, out));
        Ok(())
    }

    /// One output's response per unit force at `f_hz`.
    pub fn output(
        &self,
        f_hz: f64,
        index: usize,
        ws: &mut Workspace,
    ) -> Result<Complex<f64>, SingularAt> {
        if !self.lockstep {
            return self.output_general(f_hz, index, ws);
        }
        if !self.solve_point(f_hz, ws) {
            return Err(SingularAt { frequency_hz: f_hz });
        }
        let (c, order) = &self.probes[index];
        Ok(with_fma(|| project(c, *order, omega(f_hz), |i| ws.x[i].into())).into())
    }

    /// All outputs at all `frequencies`: `result[point][output]`. See [`Self::sweep_into`].
    ///
    /// The displacement of a damped mass on a spring, per unit force: 1/k at 0 Hz.
    ///
    /// ```
    /// use shake::analysis::frf::FrfEngine;
    /// use shake::model::{
    ///     Attachment, Body, BodyKind, Connector, DampingCase, Model, Network, Probe, ProbeTarget,
    ///     Quantity, RateSchedule,
    /// };
    ///
    /// let mass = Attachment::Body { body: 0, x: 0.0 };
    /// let network = Network {
    ///     bodies: vec![Body { name: "m".into(), kind: BodyKind::Point { mass: 1.0 } }],
    ///     connectors: vec![Connector {
    ///         name: "mount".into(),
    ///         a: mass,
    ///         b: Attachment::Ground,
    ///         stiffness: 400.0,
    ///         damping: RateSchedule::constant(2.0),
    ///         loss_factor: 0.0,
    ///     }],
    /// };
    /// let model = Model::assemble(&network);
    /// let load = model.unit_load_vector(&network, mass);
    /// let case = DampingCase::from_network("own", &network);
    /// let outputs = [Probe {
    ///     name: "x".into(),
    ///     target: ProbeTarget::Point(mass),
    ///     quantity: Quantity::Displacement,
    /// }];
    /// let engine = FrfEngine::new(&model, &network, &case, &load, &outputs);
    /// let h = engine.sweep(&[0.0, 1.0, 10.0]).expect("not singular");
    /// assert!((h[0][0].norm() - 1.0 / 400.0).abs() < 1e-15);
    /// assert!(h[2][0].norm() < h[0][0].norm()); // above resonance (3.2 Hz) it falls
    /// ```
    pub fn sweep(&self, frequencies: &[f64]) -> Result<Vec<Vec<Complex<f64>>>, SingularAt> {
        let no = self.output_count();
        let mut flat = vec![Complex::new(0.0, 0.0); frequencies.len() * no];
        self.sweep_into(frequencies, &mut flat)?;
        if no == 0 {
            return Ok(vec![Vec::new(); frequencies.len()]);
        }
        Ok(flat.chunks_exact(no).map(<[_]>::to_vec).collect())
    }

    /// All outputs at all `frequencies` into `out`, point-major: output `o` at point `i` is
    /// `out[i * output_count() + o]`. On error (the first singular point in order) `out`
    /// holds no meaning.
    ///
    /// Points are independent, so the sweep splits across rayon's threads in chunks. Inside
    /// a chunk, systems of up to 6 DOFs (`lockstep::LOCKSTEP_MAX_DOF`) are solved 16 points at a time
    /// with AVX-512 (two 8-lane groups interleaved) or 8 with AVX2, one point per SIMD lane,
    /// which hides the latency of the serial elimination; larger ones point by point. Every
    /// lane performs exactly the operations of [`FrfEngine::outputs_into`], so each point's
    /// numbers are bit-for-bit those of the
    /// one-point path, whatever the grouping, thread count or SIMD width.
    ///
    /// # Panics
    /// When `out.len() != frequencies.len() * output_count()`.
    pub fn sweep_into(
        &self,
        frequencies: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        const CHUNK: usize = 256;
        let no = self.output_count();
        assert_eq!(
            out.len(),
            frequencies.len() * no,
            "sweep_into: output length"
        );
        let results: Vec<Result<(), SingularAt>> = if no == 0 {
            frequencies
                .par_chunks(CHUNK)
                .map(|fs| self.sweep_chunk(fs, &mut []))
                .collect()
        } else {
            frequencies
                .par_chunks(CHUNK)
                .zip(out.par_chunks_mut(CHUNK * no))
                .map(|(fs, out)| self.sweep_chunk(fs, out))
                .collect()
        };
        results.into_iter().collect()
    }

    /// The outputs `indices` alone at all `frequencies` into `out`, point-major: output
    /// `indices[k]` at point `i` is `out[i * indices.len() + k]`. The values are those of
    /// [`Self::sweep_into`], bit for bit; on the general path only the loads and outputs
    /// asked for are solved and projected, 16 points at a time in SIMD lanes
    /// (`general_lanes`; the lockstep engines' sweeps solve every output anyway).
    ///
    /// # Panics
    /// When `out.len() != frequencies.len() * indices.len()` or an index is out of range.
    pub fn sweep_outputs_into(
        &self,
        frequencies: &[f64],
        indices: &[usize],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        const CHUNK: usize = 256;
        let (no, m) = (self.output_count(), indices.len());
        assert_eq!(
            out.len(),
            frequencies.len() * m,
            "sweep_outputs_into: length"
        );
        assert!(indices.iter().all(|&i| i < no), "sweep_outputs_into: index");
        if m == 0 {
            // Nothing to read, but a singular point is still an error.
            let mut all = vec![Complex::new(0.0, 0.0); frequencies.len() * no];
            return self.sweep_into(frequencies, &mut all);
        }
        let chunk = |fs: &[f64], out: &mut [Complex<f64>]| -> Result<(), SingularAt> {
            if self.lockstep {
                let mut all = vec![Complex::new(0.0, 0.0); fs.len() * no];
                self.sweep_chunk(fs, &mut all)?;
                for (o, h) in out.chunks_exact_mut(m).zip(all.chunks_exact(no)) {
                    for (v, &i) in o.iter_mut().zip(indices) {
                        *v = h[i];
                    }
                }
                return Ok(());
            }
            if let Some(solved) = self.general_sweep_chunk(fs, indices, out) {
                return solved;
            }
            let mut ws = self.workspace();
            for (&f, o) in fs.iter().zip(out.chunks_exact_mut(m)) {
                self.outputs_general_of(f, indices, &mut ws, o)?;
            }
            Ok(())
        };
        let results: Vec<Result<(), SingularAt>> = frequencies
            .par_chunks(CHUNK)
            .zip(out.par_chunks_mut(CHUNK * m))
            .map(|(fs, out)| chunk(fs, out))
            .collect();
        results.into_iter().collect()
    }

    /// Point by point through [`FrfEngine::outputs_into`].
    pub(crate) fn sweep_points(
        &self,
        fs: &[f64],
        out: &mut [Complex<f64>],
    ) -> Result<(), SingularAt> {
        let mut ws = self.workspace();
        let no = self.output_count();
        for (i, &f) in fs.iter().enumerate() {
            self.outputs_into(f, &mut ws, &mut out[i * no..(i + 1) * no])?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Attachment, Body, BodyKind, Connector, RateSchedule};

    /// Two masses on a spring, nothing to ground: Z = K is singular at 0 Hz.
    #[test]
    fn sweep_reports_the_first_singular_point() {
        let body = |name: &str| Body {
            name: name.into(),
            kind: BodyKind::Point { mass: 1.0 },
        };
        let net = Network {
            bodies: vec![body("a"), body("b")],
            connectors: vec![Connector {
                name: "k".into(),
                a: Attachment::Body { body: 0, x: 0.0 },
                b: Attachment::Body { body: 1, x: 0.0 },
                stiffness: 100.0,
                damping: RateSchedule::constant(0.0),
                loss_factor: 0.0,
            }],
        };
        let model = Model::assemble(&net);
        let load = model.unit_load_vector(&net, Attachment::Body { body: 0, x: 0.0 });
        let e = FrfEngine::new(
            &model,
            &net,
            &DampingCase::from_network("own", &net),
            &load,
            &[],
        );
        let mut freqs: Vec<f64> = (1..=40).map(f64::from).collect();
        freqs[13] = 0.0;
        freqs[30] = 0.0;
        assert_eq!(e.sweep(&freqs), Err(SingularAt { frequency_hz: 0.0 }));
        assert!(e.sweep(&freqs[14..30]).is_ok());
    }
}
