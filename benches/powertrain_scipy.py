#!/usr/bin/env python3
"""The issue-13 speed problem in numpy/scipy, for a side-by-side with benches/powertrain.rs.

Reads benches/powertrain_four_mounts.toml (12 mount rates and 9 position coordinates, KED and
frequency constraints, 16 starts), builds the same 6-DOF model (positive-product inertia
tensor, mount stiffness R diag(k) R^T, point map [I, -[r]x]), solves each design with
scipy.linalg.eigh(K, M), reads the KED in the torque-roll-axis frame, and runs SLSQP (finite-
difference gradients, scipy's default) from the same starts as the Rust run: the as-built point,
then Halton points in prime bases. SLSQP's own stopping test (ftol 1e-9 on the objective
change, 100 iterations) against the Rust SLP's (1e-5 trust radius / predicted reduction below
1e-8 of the scaled merit, 100 iterations): both stop when a step changes the objective by
about 1e-9 of a KED near 1. Prints the best of --runs whole runs, serially and on 2 worker
processes (the starts shared out, as rayon shares them on the Rust side).
benches/compare_powertrain.sh runs this right after the Rust bench and prints the ratios.

    pip install numpy scipy && python3 benches/powertrain_scipy.py
"""
import math
import os
import time
import tomllib

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import minimize

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DIRS = ["x", "y", "z", "roll", "pitch", "yaw"]
G = {"imperial": 9.80665 / 0.0254, "si": 9.80665}


def euler(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def load(path):
    with open(path, "rb") as f:
        s = tomllib.load(f)
    pt = s["powertrain"]
    i = pt["inertia"]
    tensor = np.array([[i["xx"], -i.get("xy", 0), -i.get("xz", 0)], [-i.get("xy", 0), i["yy"], -i.get("yz", 0)], [-i.get("xz", 0), -i.get("yz", 0), i["zz"]]], float)
    mass = np.zeros((6, 6))
    mass[:3, :3] = np.eye(3) * pt["mass"]
    mass[3:, 3:] = tensor
    mounts = []
    for m in s["mounts"]:
        if "euler_deg" in m:
            r = euler(*[math.radians(a) for a in m["euler_deg"]])
        elif "axes" in m:
            r = np.array(m["axes"], float).T
        else:
            r = np.eye(3)
        mounts.append({"name": m["name"], "p": np.array(m["position"], float), "k": np.array(m["rates"], float), "R": r})
    crank = np.array(pt["crankshaft_axis"], float)
    d = np.linalg.solve(tensor, crank / np.linalg.norm(crank))
    d /= np.linalg.norm(d)
    up = np.array([0, 0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0, 0])
    e3 = up - d * d.dot(up)
    e3 /= np.linalg.norm(e3)
    frame = np.column_stack([d, np.cross(e3, d), e3])
    lay = s["layout"]
    names = [m["name"] for m in mounts]
    variables = []
    for v in lay["variables"]:
        links = [(names.index(n), -1.0 if n in v.get("mirrored", []) else 1.0) for n in v["mounts"]]
        kind, axis = ("rate", "uvw".index(v["rate"])) if "rate" in v else ("position", "xyz".index(v["position"]))
        variables.append({"kind": kind, "axis": axis, "links": links, "lo": v["bounds"][0], "hi": v["bounds"][1]})
    idle = pt["firing_order"] * pt["idle_rpm"] / 60.0
    factor = s.get("placement", {}).get("idle_factor", 0.7)
    return {
        "cg": np.array(pt["centre_of_gravity"], float), "M": mass, "mounts": mounts, "frame": frame,
        "vars": variables, "targets": [DIRS.index(t) for t in lay["maximise_ked"]],
        "bands": [(DIRS.index(b["mode"]), b["band_hz"][0], b["band_hz"][1]) for b in s.get("bands", [])],
        "ceiling": factor * idle if lay.get("idle_rule") else None,
        "sag": lay.get("max_sag"), "weight": pt["mass"] * G[s["study"]["units"]], "starts": lay["starts"],
    }


def value(v, u):
    return v["lo"] * (v["hi"] / v["lo"]) ** u if v["kind"] == "rate" else v["lo"] + (v["hi"] - v["lo"]) * u


def unit(v, x):
    u = math.log(x / v["lo"]) / math.log(v["hi"] / v["lo"]) if v["kind"] == "rate" else (x - v["lo"]) / (v["hi"] - v["lo"])
    return min(max(u, 0.0), 1.0)


def as_built(pb):
    out = []
    for v in pb["vars"]:
        m, sign = v["links"][0]
        mt = pb["mounts"][m]
        out.append(unit(v, mt["k"][v["axis"]] if v["kind"] == "rate" else sign * mt["p"][v["axis"]]))
    return np.array(out)


def evaluate(pb, u):
    mounts = [{"p": m["p"].copy(), "k": m["k"].copy(), "R": m["R"]} for m in pb["mounts"]]
    for v, x in zip(pb["vars"], u):
        val = value(v, x)
        for m, sign in v["links"]:
            if v["kind"] == "rate":
                mounts[m]["k"][v["axis"]] = val
            else:
                mounts[m]["p"][v["axis"]] = sign * val
    k6 = np.zeros((6, 6))
    for m in mounts:
        t = np.hstack([np.eye(3), -skew(m["p"] - pb["cg"])])
        kg = m["R"] @ np.diag(m["k"]) @ m["R"].T
        k6 += t.T @ kg @ t
    lam, phi = eigh(k6, pb["M"])
    g = np.zeros((6, 6))
    g[:3, :3] = g[3:, 3:] = pb["frame"]
    psi = g.T @ phi
    ked = (psi * ((g.T @ pb["M"] @ g) @ psi)).T
    f = np.sqrt(np.maximum(lam, 0)) / (2 * math.pi)
    sag = abs(np.linalg.solve(k6, np.array([0, 0, -pb["weight"], 0, 0, 0]))[2])
    return f, ked, sag


def objective(pb, u):
    f, ked, _ = evaluate(pb, u)
    return max(-ked[np.argmax(ked[:, t]), t] for t in pb["targets"])


def constraints(pb, u):
    """g <= 0 feasible, as in the Rust problem (one entry per point)."""
    f, ked, sag = evaluate(pb, u)
    g = []
    for d, lo, hi in pb["bands"]:
        k = np.argmax(ked[:, d])
        g += [lo / f[k] - 1, f[k] / hi - 1]
    if pb["ceiling"]:
        g += list(f / pb["ceiling"] - 1)
    if pb["sag"]:
        g.append(sag / pb["sag"] - 1)
    return np.array(g)


PRIMES = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131]


def radical_inverse(k, b):
    x, f = 0.0, 1.0 / b
    while k > 0:
        x += f * (k % b)
        k //= b
        f /= b
    return x


def solve_start(args):
    """SLSQP from one start: (key, objective, x)."""
    path, u0 = args
    pb = load(path)
    n = len(pb["vars"])
    r = minimize(lambda u: objective(pb, u), u0, method="SLSQP", bounds=[(0, 1)] * n,
                 constraints=[{"type": "ineq", "fun": lambda u: -constraints(pb, u)}],
                 options={"maxiter": 100, "ftol": 1e-9})
    viol = max(0.0, constraints(pb, r.x).max())
    return (viol > 1e-9, viol if viol > 1e-9 else r.fun), r.fun, list(r.x), viol


def main():
    """Best of --runs (3) whole 16-start runs, serially and with 2 worker processes."""
    import argparse
    from multiprocessing import Pool
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--processes", type=int, nargs="*", default=[1, 2])
    a = ap.parse_args()
    path = os.path.join(ROOT, "benches/powertrain_four_mounts.toml")
    pb = load(path)
    n = len(pb["vars"])
    starts = [as_built(pb)] + [np.array([radical_inverse(k, PRIMES[i]) for i in range(n)]) for k in range(1, pb["starts"])]
    for procs in a.processes:
        wall, cpu = math.inf, math.inf
        for _ in range(a.runs):
            t0, c0 = time.perf_counter(), time.process_time()
            if procs == 1:
                results = [solve_start((path, u0)) for u0 in starts]
                c = time.process_time() - c0
            else:
                with Pool(procs) as pool:
                    results = pool.map(solve_start, [(path, u0) for u0 in starts])
                # The workers' CPU time is not this process's: report the wall time only.
                c = math.nan
            wall = min(wall, time.perf_counter() - t0)
            cpu = min(cpu, c) if not math.isnan(c) else cpu
            best = min(results, key=lambda r: r[0])
        print(f"scipy {procs} process(es): best of {a.runs} {wall:.4f} s wall"
              + (f", {cpu:.3f} s CPU" if procs == 1 else "")
              + f"; least roll KED {-best[1]:.6f}, violation {best[3]:.2e}")


if __name__ == "__main__":
    main()
