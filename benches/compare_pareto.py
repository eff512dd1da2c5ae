#!/usr/bin/env python3
"""The README's shake-against-noise front (studies/hillman_minx_1968_shake.toml, [pareto]) by
pymoo's NSGA-II, beside the Rust ε-constraint front of the same run.

The problem is ported to numpy from the Rust sources, term by term: the seven-DOF model
(engine bounce/pitch, body bounce/pitch plus its 19 Hz free-free bending mode, two axles),
Z(ω) = K − ω²M + iωC(ω) + Σ k*_j b_j b_jᵀ with the dampers on end bushes as Maxwell elements
k* = iωc·k_b/(k_b + iωc), three load cases on one solve per frequency (P3 at the front tyre;
the engine's second order, amplitude ∝ (f/50)²; the road under both tyres, the rear
wheelbase/speed later), force outputs as Σ k*_j b_jᵀx (minus k*·u on a moved tyre). The six
variables act as src/optimise/design.rs applies them (log-scaled stiffness scales, added
damper rates, bush rate, η5 through the decoupled body-float estimate); the constraints are
the study's, their limits the as-built design's values.

Peaks: every measure is the largest of |H| at the band's two edges and at every interior
local maximum of the dense log grid of 800 points per decade (the Rust scan grid, solved in
full here), each refined by golden-section search to a relative bracket of 1e-10 — the
Rust's own refinement, run vectorised over all brackets of all designs at once. Every
evaluation is batched: one numpy.linalg.solve over (designs × frequencies) 7×7 systems with
three right-hand sides.

Checked first: the as-built design and the Rust optimum (optimum.csv), objective and every
constraint, and every point of the Rust front (pareto.csv), against the Rust's values.

Timed (time.perf_counter, one run each, this process): pymoo.algorithms.moo.nsga2.NSGA2 with
its default operators, pop_size 100, seeded, for each evaluation budget given, the problem's
evaluation (numpy) included; G ≤ 0 as value/limit − 1. Hypervolume by
pymoo.indicators.hv.HV at the reference point the Rust run reported, of (a) NSGA-II's result
(res.F: the non-dominated feasible designs of its last population) and (b) the non-dominated
feasible designs of everything it evaluated; and of the Rust front (pareto.csv) by the same
indicator.

    python3 benches/compare_pareto.py --rust DIR --stdout FILE [--budgets 2300,20000]

DIR is the `optimise mounts` output folder (optimum.csv, pareto.csv, report.md), FILE its
stdout (the front's hypervolume and reference point). The last line is ``RESULT {json}``.
"""

import argparse
import csv
import json
import math
import os
import re
import sys
import time
import tomllib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
POINTS_PER_DECADE = 800  # analysis/peaks.rs SCAN_POINTS_PER_DECADE
TOLERANCE = 1e-10  # analysis/peaks.rs: golden-section bracket, relative
METRES_PER_MILE = 1609.344
TWO_PI = 2.0 * math.pi


def total(v):
    return float(sum(v)) if isinstance(v, list) else float(v)


def free_free_beta(k):
    """β_k L of the k-th free-free bending mode by bisection (model/flexible.rs)."""

    def f(b):
        return math.cosh(b) * math.cos(b) - 1.0

    centre = (2 * k + 1) * math.pi / 2.0
    a, b = centre - 0.5, centre + 0.5
    fa = f(a)
    for _ in range(200):
        mid = 0.5 * (a + b)
        if (f(mid) > 0.0) == (fa > 0.0):
            a = mid
        else:
            b = mid
    return 0.5 * (a + b)


class Rate:
    """A connector's viscous rate schedule (model/network.rs RateSchedule)."""

    def __init__(self, spec):
        self.below_hz = None
        self.rate_below = 0.0
        self.series = None
        if isinstance(spec, dict):
            self.rate = total(spec["rate"])
            if "below_hz" in spec:
                self.below_hz = float(spec["below_hz"])
                self.rate_below = total(spec["rate_below"])
            if "series_stiffness" in spec:
                self.series = float(spec["series_stiffness"])
        else:
            self.rate = total(spec if spec is not None else 0.0)

    def copy(self):
        r = Rate(0.0)
        r.__dict__.update(self.__dict__)
        return r


class Study:
    """The shake study as matrices (model/assembly.rs, model/probe.rs), the as-built network."""

    def __init__(self, path):
        with open(path, "rb") as fh:
            s = tomllib.load(fh)
        self.raw = s
        self.first, self.body, n = {}, {}, 0
        masses = []
        for b in s["bodies"]:
            self.first[b["name"]] = n
            self.body[b["name"]] = b
            if b["kind"] == "point":
                masses.append(float(b["mass"]))
                n += 1
            elif b["kind"] == "rigid":
                masses += [float(b["mass"]), float(b["inertia"])]
                n += 2
            elif b["kind"] == "modal":
                masses += [float(b["mass"]), float(b["inertia"])] + [1.0] * len(b["modes"])
                n += 2 + len(b["modes"])
            else:
                raise SystemExit(f"body kind {b['kind']} not ported")
        self.n = n
        self.M = np.diag(masses)
        self.K0 = np.zeros((n, n))  # the bodies' own (bending) stiffness
        self.shapes = {}
        for b in s["bodies"]:
            if b["kind"] != "modal":
                continue
            shapes = []
            for i, m in enumerate(b["modes"]):
                j = self.first[b["name"]] + 2 + i
                self.K0[j, j] = (TWO_PI * float(m["frequency_hz"])) ** 2
                assert m["shape"] == "free_free", "only free_free shapes are ported"
                length = float(m["length"])
                shape = {
                    "beta": free_free_beta(int(m.get("order", 1))),
                    "start": -length / 2.0,
                    "length": length,
                    "scale": 1.0 / math.sqrt(float(b["mass"])),
                }
                if "effective_mass" in m:
                    v = self.shape_value(shape, float(m["at_x"]))
                    shape["scale"] *= 1.0 / (abs(v) * math.sqrt(float(m["effective_mass"])))
                shapes.append(shape)
            self.shapes[b["name"]] = shapes
        self.connectors = s["connectors"]
        self.conn = {c["name"]: i for i, c in enumerate(self.connectors)}
        self.incidence = np.array(
            [
                self.point(c["from"], c.get("from_x", 0.0)) - self.point(c["to"], c.get("to_x", 0.0))
                for c in self.connectors
            ]
        )
        self.outer = np.einsum("ci,cj->cij", self.incidence, self.incidence)
        self.outer_c = self.outer.reshape(len(self.connectors), n * n).astype(complex)
        self.k = np.array([total(c["stiffness"]) for c in self.connectors])
        self.loss = np.array([float(c.get("loss_factor", 0.0)) for c in self.connectors])
        self.outputs = {o["name"]: o for o in s["outputs"]}
        self.cases = {c["name"]: c for c in s.get("cases", [])}
        self.load_cases = {lc["name"]: lc for lc in s.get("load_cases", [])}
        self.decoupled = {d["name"]: d for d in s.get("decoupled", [])}

    @staticmethod
    def shape_value(sh, x):
        xi = (x - sh["start"]) / sh["length"]
        if not 0.0 <= xi <= 1.0:
            return None
        b = sh["beta"]
        sigma = (math.cosh(b) - math.cos(b)) / (math.sinh(b) - math.sin(b))
        bx = b * xi
        return sh["scale"] * (math.cosh(bx) + math.cos(bx) - sigma * (math.sinh(bx) + math.sin(bx)))

    def point(self, body, x=0.0):
        v = np.zeros(self.n)
        if body == "ground":
            return v
        j = self.first[body]
        kind = self.body[body]["kind"]
        v[j] = 1.0
        if kind in ("rigid", "modal"):
            v[j + 1] = float(x)
        if kind == "modal":
            for i, sh in enumerate(self.shapes[body]):
                val = self.shape_value(sh, float(x))
                v[j + 2 + i] = val if val is not None else 0.0
        return v

    def case_rates(self, name):
        rates = [Rate(c.get("damping")) for c in self.connectors]
        for conn, spec in self.cases[name].get("damping", {}).items():
            rates[self.conn[conn]] = Rate(spec)
        return rates

    def body_mass(self, name):
        return float(self.body[name]["mass"])


class Problem:
    """Objective, constraints and the front's two measures of designs, vectorised (rows of x)."""

    def __init__(self, study):
        self.s = s = study
        raw = s.raw
        self.vars = raw["variables"]
        self.bounds = [(float(v["lower"]), float(v["upper"]), v.get("scale") == "log") for v in self.vars]
        obj = raw["objective"]
        self.rates0 = s.case_rates(obj["case"])
        ex = raw["excitation"]
        # Load cases: name -> (generalised force of unit amplitude, reference_hz, exponent,
        # amplitude, road inputs [(connector, delay)]); `excitation` is the default.
        self.loads = {"excitation": (s.point(ex["body"], ex.get("x", 0.0)), 1.0, 0.0, abs(float(ex["force"])), [])}
        for name, lc in s.load_cases.items():
            if lc.get("kind") == "road":
                units = raw["study"]["units"]
                metres = 0.0254 if units == "imperial" else 1.0
                kmh = float(lc["speed_mph"]) / (1000.0 / METRES_PER_MILE) if "speed_mph" in lc else float(lc["speed_kmh"])
                speed = kmh / 3.6 / metres
                tyres = [(s.conn[t], 0.0 if i == 0 else float(lc["wheelbase"]) / speed) for i, t in enumerate(lc["tyres"])]
                for j, _ in tyres:
                    assert s.connectors[j]["to"] == "ground", "road input ported for `to = ground` tyres"
                self.loads[name] = (np.zeros(s.n), 1.0, 0.0, 1.0, tyres)
            else:
                self.loads[name] = (
                    s.point(lc["body"], lc.get("x", 0.0)),
                    float(lc.get("reference_hz", 1.0)),
                    float(lc.get("exponent", 0.0)),
                    abs(float(lc["force"])),
                    [],
                )
        self.load_names = list(self.loads)
        # Measures: (name, output spec, load case, band, scale); objective first.
        self.measures = [("objective", self.probe(obj["output"]), "excitation", tuple(obj["band_hz"]), 1.0)]
        self.limit_kind = []  # per constraint: ("response", measure index) or ("isolation", ...)
        self.constraint_names = []
        for c in raw["constraints"]:
            if c["kind"] in ("engine_travel", "connector_deflection", "tyre_load"):
                lcn = c.get("load_case", "excitation")
                for cn in c["connectors"]:
                    j = s.conn[cn]
                    factor = s.k[j] if c["kind"] == "tyre_load" else 1.0
                    probe = ("motion", s.incidence[j], 0, None)
                    self.measures.append((f"{c['name']}.{cn}", probe, lcn, tuple(c["band_hz"]), self.loads[lcn][3] * factor))
                    self.constraint_names.append(f"{c['name']}.{cn}" if len(c["connectors"]) > 1 else c["name"])
                    self.limit_kind.append(("response", len(self.measures) - 1, float(c["limit_relative_to_as_built"])))
            elif c["kind"] == "output":
                lcn = c.get("load_case", "excitation")
                band = tuple(c["band_hz"]) if "band_hz" in c else self.order_band(lcn)
                self.measures.append((c["name"], self.probe(c["output"]), lcn, band, self.loads[lcn][3]))
                self.constraint_names.append(c["name"])
                self.limit_kind.append(("response", len(self.measures) - 1, float(c["limit_relative_to_as_built"])))
            elif c["kind"] == "isolation":
                self.constraint_names.append(c["name"])
                self.limit_kind.append(("isolation", c["estimate"], float(c.get("ratio", 0.7)) * float(c["idle_hz"])))
            else:
                raise SystemExit(f"constraint kind {c['kind']} not ported")
        p = raw["pareto"]
        self.front_names = (p["first"]["name"], p["second"]["name"])
        for m in (p["first"], p["second"]):
            lcn = m.get("load_case", "excitation")
            band = tuple(m["band_hz"]) if "band_hz" in m else self.order_band(lcn)
            self.measures.append((m["name"], self.probe(m["output"]), lcn, band, 1.0))
        # One frequency vector: every measure's dense scan grid, concatenated.
        # Measures over the same band share its grid (one solve serves them all).
        bands = sorted({m[3] for m in self.measures})
        grids = [scan_grid(lo, hi) for lo, hi in bands]
        offsets = np.cumsum([0] + [len(g) for g in grids])
        self.grids = [grids[bands.index(m[3])] for m in self.measures]
        self.slices = [
            slice(offsets[bands.index(m[3])], offsets[bands.index(m[3])] + len(self.grids[i]))
            for i, m in enumerate(self.measures)
        ]
        self.freqs = np.concatenate(grids)
        motions = [i for i, m in enumerate(self.measures) if m[1][0] == "motion"]
        self.motion_rows = np.array([self.measures[i][1][1] for i in motions])
        self.motion_index = {i: k for k, i in enumerate(motions)}
        self.limits = None
        self.as_built_x = self.as_built()
        e = self.evaluate(np.array([self.as_built_x]))
        self.as_built_values = e
        self.limits = [e["values"][0, i] * ratio if kind == "response" else None for i, (kind, _, ratio) in enumerate(self.limit_kind)]

    def order_band(self, lcn):
        lc = self.s.load_cases[lcn]
        order = float(lc["order"])
        return (order * float(lc["rpm"][0]) / 60.0, order * float(lc["rpm"][1]) / 60.0)

    def probe(self, name):
        """("motion", c, order, None) or ("force", None, 0, [connector indices])."""
        o = self.s.outputs[name]
        q = o.get("quantity", "acceleration")
        if q == "force":
            return ("force", None, 0, [self.s.conn[c] for c in o["connectors"]])
        if o.get("dof") == "pitch":
            v = np.zeros(self.s.n)
            v[self.s.first[o["body"]] + 1] = 1.0
        else:
            v = self.s.point(o["body"], o.get("x", 0.0))
            if "relative_to" in o:
                v = v - self.s.point(o["relative_to"], o.get("relative_x", 0.0))
        return ("motion", v, {"displacement": 0, "velocity": 1, "acceleration": 2}[q], None)

    # ---- variables (optimise/design.rs, optimise/problem.rs) ----

    def to_physical(self, u):
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        x = np.empty_like(u)
        for i, (lo, hi, log) in enumerate(self.bounds):
            x[..., i] = lo * (hi / lo) ** u[..., i] if log else lo + u[..., i] * (hi - lo)
        return x

    def to_unit(self, x):
        x = np.asarray(x, dtype=float)
        u = np.empty_like(x)
        for i, (lo, hi, log) in enumerate(self.bounds):
            u[..., i] = np.log(x[..., i] / lo) / math.log(hi / lo) if log else (x[..., i] - lo) / (hi - lo)
        return u

    def decoupled(self, est, k, rates):
        d = self.s.decoupled[est]
        mass = sum(self.s.body_mass(b) for b in d["bodies"])
        ks = sum(k[self.s.conn[c]] for c in d["connectors"])
        omega = math.sqrt(ks / mass)
        v = sum(rates[self.s.conn[c]].rate for c in d["connectors"])
        return omega / TWO_PI, omega * v / (2.0 * ks)

    def as_built(self):
        x = []
        for v in self.vars:
            if "as_built" in v:
                x.append(float(v["as_built"]))
            elif v["target"] == "stiffness_scale":
                x.append(1.0)
            elif v["target"] == "added_damping":
                x.append(0.0)
            elif v["target"] == "damping_factor":
                x.append(self.decoupled(v["estimate"], self.s.k, self.rates0)[1])
            else:
                raise SystemExit(f"as-built of {v['target']} not ported")
        return np.array(x)

    def apply(self, x):
        """Spring rates and rate schedules at physical x (design.rs DesignSpace::apply)."""
        s = self.s
        k = s.k.copy()
        rates = [r.copy() for r in self.rates0]
        for v, val in zip(self.vars, x):
            if v["target"] == "stiffness_scale":
                for c in v["connectors"]:
                    k[s.conn[c]] *= val
        for v, val in zip(self.vars, x):
            if v["target"] == "series_stiffness":
                for c in v["connectors"]:
                    rates[s.conn[c]].series = val
            elif v["target"] == "added_damping":
                for c in v["connectors"]:
                    r = rates[s.conn[c]]
                    r.rate += val
                    if r.below_hz is not None:
                        r.rate_below += val
        for v, val in zip(self.vars, x):
            if v["target"] == "damping_factor":
                d = s.decoupled[v["estimate"]]
                mass = sum(s.body_mass(b) for b in d["bodies"])
                ks = sum(k[s.conn[c]] for c in d["connectors"])
                omega = math.sqrt(ks / mass)
                need = 2.0 * ks * val / omega
                need -= sum(rates[s.conn[c]].rate for c in d["connectors"] if c not in v["connectors"])
                need = max(need, 0.0)
                varied = [s.conn[c] for c in v["connectors"]]
                have = sum(rates[j].rate for j in varied)
                for j in varied:
                    if have > 0.0:
                        rates[j].rate *= need / have
                        if rates[j].below_hz is not None:
                            rates[j].rate_below *= need / have
                    else:
                        rates[j].rate = need / len(varied)
        return k, rates

    # ---- responses ----

    def designs(self, X):
        """Per-design arrays: spring rates (D, c), rates above/below the switch, switch
        frequency, bush rate (inf where none)."""
        D, nc = len(X), len(self.s.connectors)
        k = np.empty((D, nc))
        hi = np.empty((D, nc))
        lo = np.empty((D, nc))
        sw = np.full(nc, np.inf)
        kb = np.full((D, nc), np.inf)
        rates_all = []
        for d, x in enumerate(X):
            kd, rates = self.apply(x)
            k[d] = kd
            for j, r in enumerate(rates):
                hi[d, j] = r.rate
                lo[d, j] = r.rate_below if r.below_hz is not None else r.rate
                if r.below_hz is not None:
                    sw[j] = r.below_hz
                if r.series is not None:
                    kb[d, j] = r.series
            rates_all.append((kd, rates))
        return {"k": k, "hi": hi, "lo": lo, "switch": sw, "kb": kb, "rates": rates_all}

    def connector_stiffness(self, dz, di, f):
        """k*_j(f) of every connector for (design index, frequency) pairs: (N, c) complex."""
        w = TWO_PI * f
        rate = np.where(f[:, None] < dz["switch"][None, :], dz["lo"][di], dz["hi"][di])
        damper = 1j * w[:, None] * rate
        kb = dz["kb"][di]
        series = np.isfinite(kb) & (damper.imag != 0.0)
        kbs = np.where(series, kb, 1.0)
        damper = np.where(series, damper * kbs / (damper + kbs), damper)
        k = dz["k"][di]
        return k * (1.0 + 1j * self.s.loss[None, :]) + damper

    def responses(self, dz, di, f):
        """Every measure's H at (design di[i], frequency f[i]): (N, measures) complex."""
        s = self.s
        w = TWO_PI * f
        ks = self.connector_stiffness(dz, di, f)  # (N, c)
        # Z = K_body + Σ_j k*_j b_j b_jᵀ − ω²M (spring, viscous, hysteretic, Maxwell parts
        # all in k*, the dynamic stiffness summed as the Rust's Z(ω) sums them).
        n = s.n
        Z = (ks @ s.outer_c).reshape(len(f), n, n)
        Z += s.K0[None] - (w**2)[:, None, None] * s.M[None]
        rhs = np.zeros((len(f), s.n, len(self.load_names)), dtype=complex)
        for l, name in enumerate(self.load_names):
            vec, ref, expo, _, road = self.loads[name]
            amp = np.ones_like(f) if expo == 0.0 else (f / ref) ** expo
            rhs[:, :, l] = amp[:, None] * vec[None, :]
            for j, delay in road:
                rhs[:, :, l] += (ks[:, j] * np.exp(-1j * w * delay))[:, None] * s.incidence[j][None, :]
        x = np.linalg.solve(Z, rhs)  # (N, n, loads)
        xt = x.transpose(0, 2, 1)  # (N, loads, n)
        motion = xt @ self.motion_rows.T  # (N, loads, motion measures)
        deflection = xt @ s.incidence.T  # (N, loads, connectors)
        out = np.empty((len(f), len(self.measures)), dtype=complex)
        delays = {}
        for m, (_, (kind, c, order, conns), lcn, _, _) in enumerate(self.measures):
            l = self.load_names.index(lcn)
            if kind == "motion":
                out[:, m] = motion[:, l, self.motion_index[m]] * (1j * w) ** order
            else:
                y = np.zeros(len(f), dtype=complex)
                road = dict(self.loads[lcn][4])
                for j in conns:
                    y += ks[:, j] * deflection[:, l, j]
                    if j in road:  # deflection bᵀx − u on a moved tyre (sign +1: `to` is ground)
                        if j not in delays:
                            delays[j] = np.exp(-1j * w * road[j])
                        y -= ks[:, j] * delays[j]
                out[:, m] = y
        return out

    def peaks(self, dz, D, chunk=8):
        """Each measure's band maximum of |H| (unscaled) per design: (D, measures)."""
        nm = len(self.measures)
        best = np.zeros((D, nm))
        brackets = []  # (design, measure, a, b)
        nf = len(self.freqs)
        for start in range(0, D, chunk):
            ds = np.arange(start, min(D, start + chunk))
            di = np.repeat(ds, nf)
            f = np.tile(self.freqs, len(ds))
            h = np.abs(self.responses(dz, di, f)).reshape(len(ds), nf, nm)
            for m, sl in enumerate(self.slices):
                mag = h[:, sl, m]
                g = self.grids[m]
                best[ds, m] = np.maximum(mag[:, 0], mag[:, -1])
                inner = (mag[:, 1:-1] > mag[:, :-2]) & (mag[:, 1:-1] >= mag[:, 2:])
                dd, ii = np.nonzero(inner)
                ii = ii + 1
                for d_, i_ in zip(ds[dd], ii):
                    brackets.append((d_, m, g[i_ - 1], g[i_ + 1]))
        if brackets:
            arr = np.array(brackets, dtype=float)
            dsel = arr[:, 0].astype(int)
            msel = arr[:, 1].astype(int)
            val = self.golden(dz, dsel, msel, arr[:, 2].copy(), arr[:, 3].copy())
            np.maximum.at(best, (dsel, msel), val)
        return best

    def golden(self, dz, di, mi, a, b):
        """analysis/peaks.rs `refine`, on every bracket at once: |H| at the final midpoint."""

        def mag(sel, f):
            return np.abs(self.responses(dz, di[sel], f)[np.arange(len(sel)), mi[sel]])

        inv_phi = (math.sqrt(5.0) - 1.0) / 2.0
        c = b - inv_phi * (b - a)
        d = a + inv_phi * (b - a)
        every = np.arange(len(di))
        fc, fd = mag(every, c), mag(every, d)
        while True:
            sel = np.nonzero((b - a) > TOLERANCE * (a + b) * 0.5)[0]
            if len(sel) == 0:
                break
            left = fc[sel] >= fd[sel]  # keep [a, d], else [c, b]
            a0, b0, c0, d0 = a[sel], b[sel], c[sel], d[sel]
            na = np.where(left, a0, c0)
            nb = np.where(left, d0, b0)
            nc = np.where(left, nb - inv_phi * (nb - na), d0)
            nd = np.where(left, c0, na + inv_phi * (nb - na))
            fn = mag(sel, np.where(left, nc, nd))
            nfc = np.where(left, fn, fd[sel])
            nfd = np.where(left, fc[sel], fn)
            a[sel], b[sel], c[sel], d[sel] = na, nb, nc, nd
            fc[sel], fd[sel] = nfc, nfd
        return mag(every, 0.5 * (a + b))

    def evaluate(self, X):
        """values[d, i]: constraint i's value (in its units); objective, front measures."""
        X = np.atleast_2d(X)
        dz = self.designs(X)
        pk = self.peaks(dz, len(X))
        scaled = pk * np.array([m[4] for m in self.measures])[None, :]
        values = np.empty((len(X), len(self.limit_kind)))
        for i, (kind, ref, _) in enumerate(self.limit_kind):
            if kind == "response":
                values[:, i] = scaled[:, ref]
            else:
                values[:, i] = [self.decoupled(ref, kd, rates)[0] for kd, rates in dz["rates"]]
        out = {"objective": scaled[:, 0], "values": values, "first": scaled[:, -2], "second": scaled[:, -1]}
        if self.limits is not None:
            g = np.empty_like(values)
            for i, (kind, _, lim) in enumerate(self.limit_kind):
                g[:, i] = values[:, i] / (self.limits[i] if kind == "response" else lim) - 1.0
            out["g"] = g
        return out


def scan_grid(lo, hi):
    n = max(math.ceil(math.log10(hi / lo) * POINTS_PER_DECADE), 16) + 1
    return lo * (hi / lo) ** (np.arange(n) / (n - 1))


# ---------- the Rust run ----------


def read_rust(folder, stdout_path):
    opt = {}
    with open(os.path.join(folder, "optimum.csv"), newline="") as fh:
        for row in csv.DictReader(fh):
            opt[row["name"]] = float(row["value"])
    with open(os.path.join(folder, "pareto.csv"), newline="") as fh:
        rows = list(csv.reader(fh))
    header, front = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    # The front's hypervolume and reference point are in the unit the report reads the second
    # measure in: × the load case's amplitude when pareto.csv has that column added after the
    # knee ('noise [lbf under engine_secondary]'); the per-unit column 1 is kept for scripts.
    stem = header[1].split(" [")[0] + " ["
    read = [j for j, h in enumerate(header) if j > 1 and h.startswith(stem) and " under " in h]
    if read:
        front[:, 1] = front[:, read[-1]]
        header[1] = header[read[-1]]
    with open(stdout_path) as fh:
        text = fh.read()
    # "hypervolume 2.6833 (in/s²)/lbf × lbf (reference shake 6.6573, noise 8.6028)"; older
    # binaries printed "hypervolume 0.021639 (reference 6.6573, 0.069377)".
    m = re.search(
        r"hypervolume ([0-9.eE+-]+)[^\n]*?\(reference (?:\S+ )?([0-9.eE+-]+), (?:\S+ )?([0-9.eE+-]+)\)",
        text,
    )
    hv, ref = float(m.group(1)), (float(m.group(2)), float(m.group(3)))
    with open(os.path.join(folder, "report.md")) as fh:
        report = fh.read()
    ms = re.search(r"Multi-start:.*?(\d+) evaluations in all", report)
    fr = re.search(r"ε values, (\d+) solver evaluations", report)
    return {
        "optimum": opt,
        "header": header,
        "front": front,
        "hv": hv,
        "reference": ref,
        "multistart_evaluations": int(ms.group(1)) if ms else None,
        "front_evaluations": int(fr.group(1)) if fr else None,
    }


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a)


def verify(p, rust):
    """Max relative differences of the numpy port against the Rust run."""
    opt = rust["optimum"]
    names = [v["name"] for v in p.vars]
    x_opt = np.array([opt[n] for n in names])
    e = p.evaluate(np.array([p.as_built_x, x_opt]))
    worst = {}
    print("port check (numpy vs Rust, relative difference):")
    # As built: the limits are the as-built values (limit_relative_to_as_built = 1 here), so
    # value − margin at the optimum is the Rust's as-built value.
    for i, name in enumerate(p.constraint_names):
        r_opt = opt[name]
        r_lim = r_opt + opt[f"{name}.margin"]
        kind, _, ratio = p.limit_kind[i]
        d_opt = rel(e["values"][1, i], r_opt)
        line = f"  {name:34s} optimum {e['values'][1, i]:.10g} vs {r_opt:.10g} ({d_opt:.1e})"
        worst[f"{name} at optimum"] = d_opt
        if kind == "response":
            d_lim = rel(e["values"][0, i] * ratio, r_lim)
            worst[f"{name} limit (as built)"] = d_lim
            line += f"; limit {e['values'][0, i] * ratio:.10g} vs {r_lim:.10g} ({d_lim:.1e})"
        print(line)
    d_obj = rel(e["objective"][1], opt["objective"])
    worst["objective at optimum"] = d_obj
    print(f"  {'objective':34s} optimum {e['objective'][1]:.10g} vs {opt['objective']:.10g} ({d_obj:.1e})")
    # The front: every pareto.csv row, both measures.
    front = rust["front"]
    xs = front[:, 2 : 2 + len(names)]
    ef = p.evaluate(xs)
    d1 = max(rel(a, b) for a, b in zip(ef["first"], front[:, 0]))
    ratio2 = front[:, 1] / ef["second"]
    # The front's second axis may be per unit force (lbf/lbf) or × the load case's force (lbf).
    force = p.measures[-1][2]
    amp = p.loads[force][3]
    unit2 = 1.0 if abs(np.median(ratio2) - 1.0) < abs(np.median(ratio2) - amp) else amp
    d2 = max(rel(a * unit2, b) for a, b in zip(ef["second"], front[:, 1]))
    worst["front first measure"] = d1
    worst["front second measure"] = d2
    print(f"  front ({len(front)} points): {p.front_names[0]} max {d1:.1e}, {p.front_names[1]} max {d2:.1e} "
          f"(axis {rust['header'][1]}: × {unit2:g})")
    key = max(worst, key=worst.get)
    print(f"  largest: {worst[key]:.2e} ({key})")
    return worst, unit2


# ---------- pymoo ----------


def run_nsga2(p, budget, seed, unit2):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.optimize import minimize

    class Front(PymooProblem):
        def __init__(self):
            super().__init__(n_var=len(p.vars), n_obj=2, n_ieq_constr=len(p.constraint_names), xl=0.0, xu=1.0)
            self.evaluations = 0

        def _evaluate(self, U, out, *args, **kwargs):
            e = p.evaluate(p.to_physical(U))
            self.evaluations += len(U)
            out["F"] = np.column_stack([e["first"], e["second"] * unit2])
            out["G"] = e["g"]

    class Archive(Callback):
        def __init__(self):
            super().__init__()
            self.F, self.G = [], []

        def notify(self, algorithm):
            off = algorithm.off if algorithm.off is not None else algorithm.pop
            self.F.append(off.get("F"))
            self.G.append(off.get("G"))

    problem = Front()
    archive = Archive()
    t = time.perf_counter()
    res = minimize(problem, NSGA2(pop_size=100), ("n_eval", budget), seed=seed, callback=archive, verbose=False)
    seconds = time.perf_counter() - t
    F_all = np.vstack(archive.F)
    G_all = np.vstack(archive.G)
    feasible = np.all(G_all <= 0.0, axis=1)
    return {
        "seconds": seconds,
        "evaluations": problem.evaluations,
        "res_F": res.F if res.F is not None else np.zeros((0, 2)),
        "res_feasible": res.CV is not None and bool(np.all(res.CV <= 0.0)),
        "archive_F": non_dominated(F_all[feasible]),
        "archive_feasible": int(feasible.sum()),
        "archive_size": len(F_all),
    }


def non_dominated(F):
    """The non-dominated rows of a two-column F (both minimised), by increasing f1; of equal
    points one is kept (they add nothing to a hypervolume)."""
    F = np.asarray(F, dtype=float).reshape(-1, 2)
    order = np.lexsort((F[:, 1], F[:, 0]))
    keep, best = [], math.inf
    for i in order:
        if F[i, 1] < best:
            keep.append(i)
            best = F[i, 1]
    return F[keep]


def hv(F, ref):
    from pymoo.indicators.hv import HV

    F = np.asarray(F, dtype=float)
    if len(F) == 0:
        return 0.0
    return float(HV(ref_point=np.array(ref))(F))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--study", default=os.path.join(ROOT, "studies", "hillman_minx_1968_shake.toml"))
    ap.add_argument("--rust", required=True, help="`optimise mounts` output folder")
    ap.add_argument("--stdout", required=True, help="its stdout (front hypervolume line)")
    ap.add_argument("--budgets", default="", help="comma-separated evaluation budgets (default: the Rust count, 20000)")
    ap.add_argument("--seed", type=int, default=1968)
    ap.add_argument("--rust-seconds", type=str, default="", help="label=seconds,… Rust walls for the table")
    ap.add_argument("--json", help="write the result here too")
    a = ap.parse_args()

    import pymoo

    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, pymoo {pymoo.__version__}")
    rust = read_rust(a.rust, a.stdout)
    p = Problem(Study(a.study))
    t = time.perf_counter()
    p.evaluate(np.tile(p.as_built_x, (100, 1)))
    per_eval = (time.perf_counter() - t) / 100
    print(f"numpy evaluation: {per_eval * 1e3:.2f} ms per design in batches of 100 "
          f"({len(p.freqs)} scan frequencies, {p.s.n} DOFs, 3 load cases)")
    worst, unit2 = verify(p, rust)

    rust_evals = (rust["multistart_evaluations"] or 0) + (rust["front_evaluations"] or 0)
    budgets = [int(b) for b in a.budgets.split(",") if b] or [int(math.ceil(rust_evals / 100.0) * 100), 20000]
    ref = rust["reference"]
    rust_hv_pymoo = hv(rust["front"][:, :2], ref)
    print(f"Rust front: {len(rust['front'])} points; hypervolume {rust['hv']:.6g} (its own), "
          f"{rust_hv_pymoo:.6g} (pymoo HV) at reference {ref}; evaluations: multi-start "
          f"{rust['multistart_evaluations']} + front {rust['front_evaluations']} = {rust_evals}")
    runs = []
    for budget in budgets:
        r = run_nsga2(p, budget, a.seed, unit2)
        r["budget"] = budget
        r["hv_res"] = hv(r["res_F"], ref)
        r["hv_archive"] = hv(r["archive_F"], ref)
        runs.append(r)
        print(f"NSGA-II budget {budget}: {r['seconds']:.1f} s, {r['evaluations']} evaluations, "
              f"{len(r['res_F'])} designs in res.F (feasible {r['res_feasible']}), HV {r['hv_res']:.6g}; "
              f"archive {r['archive_feasible']} feasible of {r['archive_size']}, "
              f"{len(r['archive_F'])} non-dominated, HV {r['hv_archive']:.6g}")
    result = {
        "numpy": np.__version__,
        "seed": a.seed,
        "reference": ref,
        "second_axis_scale": unit2,
        "port_max_rel_diff": max(worst.values()),
        "port_worst": max(worst, key=worst.get),
        "numpy_ms_per_evaluation": per_eval * 1e3,
        "rust_hv": rust["hv"],
        "rust_hv_pymoo": rust_hv_pymoo,
        "rust_points": len(rust["front"]),
        "rust_evaluations": rust_evals,
        "rust_multistart_evaluations": rust["multistart_evaluations"],
        "rust_front_evaluations": rust["front_evaluations"],
        "nsga2": [
            {k: r[k] for k in ("budget", "evaluations", "seconds", "hv_res", "hv_archive", "res_feasible", "archive_feasible")}
            | {"res_points": len(r["res_F"]), "archive_points": len(r["archive_F"])}
            for r in runs
        ],
    }
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(result, fh, indent=1)
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    sys.exit(main())
