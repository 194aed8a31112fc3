#!/usr/bin/env python3
"""The grasp-analysis pipeline a researcher would otherwise write: numpy for
the geometry and the SVDs, scipy.optimize.linprog (HiGHS) for LP1, LP2 and
LP3, on the same grasps the kernel is benchmarked on.

    pipeline.py CASES.json OUT.csv [CRITERION_DIR]

CASES.json comes from `grasp-bench export` (geometry with the kernel's
frames, cone settings, and the kernel's ranks and d* for a cross-check).
Each stage is timed as the kernel's criterion benches time it: the same
inputs, the same work per call (the LPs build their matrices from G inside
the timed call, as the kernel's do), the median over batches of the mean
per-call time. Writes `stage,case,median_ns,d` and, when CRITERION_DIR is
given, prints the ratio peer / kernel per stage and case.

Run by scripts/bench-peer.sh, which installs numpy and scipy into a venv
under the target directory.
"""

import json
import math
import os
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.optimize import linprog

RANK_TOL = 1e-9  # Settings::rank_tol: sigma > 1e-9 * max(1, sigma_max)
CLOSED_TOL = 1e-9  # Settings::closed_tol
SELECT = {"PwoF": [0], "HF": [0, 1, 2], "SF": [0, 1, 2, 3]}
UNIT_TOL = 1e-6


# ---- geometry: frames, G~, J~, selection (28.4-28.18) --------------------


def frames(case):
    """R_i = [n t o] for every contact, validated as the kernel does."""
    out = []
    for c in case["contacts"]:
        n = np.asarray(c["normal"], dtype=float)
        t = np.asarray(c["tangent"], dtype=float)
        if not (np.all(np.isfinite(n)) and abs(np.linalg.norm(n) - 1.0) <= UNIT_TOL):
            raise ValueError("normal is not unit")
        if abs(n @ t) > UNIT_TOL:
            raise ValueError("tangent not orthogonal")
        out.append(np.column_stack([n, t, np.cross(n, t)]))
    return out


def grasp_and_jacobian(case, rs):
    """G (6 x l) and J (l x n_q) after selection, from geometry and frames."""
    p = np.asarray(case["object_origin"], dtype=float)
    contacts = case["contacts"]
    joints = [j for j in case["joints"] if not j["locked"]]
    sel = [SELECT[c["model"]] for c in contacts]
    l = sum(len(s) for s in sel)
    G = np.zeros((6, l))
    J = np.zeros((l, len(joints)))
    off = 0
    for i, (c, R, s) in enumerate(zip(contacts, rs, sel)):
        ci = np.asarray(c["point"], dtype=float)
        r = ci - p
        # G~_i^T = Rbar_i^T P_i^T (28.5-28.6): rows (n, t, o, rot n, rot t, rot o).
        gt = np.zeros((6, 6))
        gt[:3, :3] = R.T
        gt[:3, 3:] = np.cross(r, R.T)
        gt[3:, 3:] = R.T
        G[:, off : off + len(s)] = gt[s, :].T
        for q, j in enumerate(joints):
            if i not in j["contacts"]:
                continue
            z = np.asarray(j["axis"], dtype=float)
            if j["kind"] == "revolute":
                d = np.cross(z, ci - np.asarray(j["origin"], dtype=float))
                w = z
            else:
                d, w = z, np.zeros(3)
            col = np.concatenate([R.T @ d, R.T @ w])  # J~_i = Rbar_i^T Z_i (28.11)
            J[off : off + len(s), q] = col[s]
        off += len(s)
    return G, J


# ---- subspaces (28.24-28.27, Table 28.4) --------------------------------


def rank_of(sv):
    if sv.size == 0:
        return 0
    return int(np.sum(sv > RANK_TOL * max(1.0, sv[0])))


def subspaces(G, J):
    """Ranks and orthonormal bases of N(J), N(G^T), N(G), N(J^T),
    N(G) cap N(J^T), and the five classes: six SVDs, as the kernel does."""
    n_nu, l = G.shape
    n_q = J.shape[1]
    _, sg, vgt = np.linalg.svd(G, full_matrices=True)
    ugt, sgt, _ = np.linalg.svd(G.T, full_matrices=True)
    _, sj, vjt = np.linalg.svd(J, full_matrices=True) if n_q else (None, np.zeros(0), np.zeros((0, 0)))
    ujt, sjt, _ = np.linalg.svd(J.T, full_matrices=True) if n_q else (None, np.zeros(0), None)
    sgj = np.linalg.svd(G @ J, compute_uv=False) if n_q else np.zeros(0)
    stack = np.vstack([G, J.T])
    _, ss, vst = np.linalg.svd(stack, full_matrices=True)
    rg, rj, rgj, rs = rank_of(sg), rank_of(sj), rank_of(sgj), rank_of(ss)
    bases = {
        "G": vgt[rg:].T,
        "GT": ugt[:, rank_of(sgt) :] if n_nu else None,
        "J": vjt[rj:].T if n_q else np.zeros((0, 0)),
        "JT": (ujt[:, rank_of(sjt) :] if n_q else np.eye(l)),
        "G_JT": vst[rs:].T,
    }
    nullity = {"J": n_q - rj, "GT": n_nu - rg, "G": l - rg, "JT": l - rj, "G_JT": l - rs}
    classes = {
        "redundant": nullity["J"] > 0,
        "indeterminate": nullity["GT"] > 0,
        "graspable": nullity["G"] > 0,
        "defective": nullity["JT"] > 0,
        "hyperstatic": nullity["G_JT"] > 0,
    }
    return {"rank": {"G": rg, "J": rj, "GJ": rgj}, "nullity": nullity, "classes": classes, "bases": bases}


# ---- friction cones (28.43-28.46, SPEC.md section 5) ----------------------


def contact_faces(c, cone):
    """F_i: rows over the contact's l_i components (the kernel's write_faces)."""
    model, mu, tor = c["model"], c["mu"], c["torsion"]
    if model == "PwoF":
        return np.ones((1, 1))
    n_g = cone["generators"]
    r = mu / math.cos(math.pi / n_g) if cone["circumscribed"] else mu
    bt = cone["characteristic_length"] * tor
    half = math.pi / n_g
    k = np.arange(n_g)
    theta = 2.0 * half * (k + 1) + half
    h = np.column_stack([np.full(n_g, r * math.cos(half)), -np.cos(theta), -np.sin(theta)])
    h /= np.sqrt(h[:, :1] ** 2 + 1.0)
    if model == "HF":
        return h
    if r > 0.0 and bt > 0.0:
        top = np.column_stack([h, -h[:, 0] / bt])
        bottom = np.column_stack([h, h[:, 0] / bt])
        return np.vstack([top, bottom])
    f = np.zeros((n_g + 2, 4))
    f[:n_g, :3] = h
    for i, sign in enumerate([1.0, -1.0]):
        if bt > 0.0:
            f[n_g + i, 0] = 1.0
            f[n_g + i, 3] = -sign / bt
        else:
            f[n_g + i, 3] = sign
    return f


def face_matrix(case, l):
    """Composite F (block diagonal) and the normal selector e."""
    blocks = [contact_faces(c, case["cone"]) for c in case["contacts"]]
    F = np.zeros((sum(b.shape[0] for b in blocks), l))
    e = np.zeros(l)
    row = col = 0
    for b in blocks:
        F[row : row + b.shape[0], col : col + b.shape[1]] = b
        e[col] = 1.0
        row += b.shape[0]
        col += b.shape[1]
    return F, e


# ---- the LPs, exactly as printed ----------------------------------------


def normal_columns(case):
    cols, off = [], 0
    for c in case["contacts"]:
        cols.append(off)
        off += len(SELECT[c["model"]])
    return cols


def solve_max_d(a_eq, a_ub, b_ub, n_free):
    """max d over (x free (n_free), d >= 0); returns d* or None."""
    n = n_free + 1
    cost = np.zeros(n)
    cost[-1] = -1.0
    bounds = [(None, None)] * n_free + [(0.0, None)]
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=np.zeros(a_eq.shape[0]), bounds=bounds, method="highs")
    return -res.fun if res.status == 0 else None


def lp1(Gn):
    """LP1 (28.36-28.40): max d, G_n lambda = 0, lambda - 1 d >= 0, d >= 0, 1^T lambda <= n_c."""
    n_nu, nc = Gn.shape
    a_eq = np.hstack([Gn, np.zeros((n_nu, 1))])
    a_ub = np.vstack([np.hstack([-np.eye(nc), np.ones((nc, 1))]), np.append(np.ones(nc), 0.0)])
    b_ub = np.append(np.zeros(nc), nc)
    return solve_max_d(a_eq, a_ub, b_ub, nc)


def lp2(G, F, e, nc):
    """LP2: max d, G lambda = 0, F lambda - 1 d >= 0, d >= 0, e lambda <= n_c."""
    n_nu, l = G.shape
    a_eq = np.hstack([G, np.zeros((n_nu, 1))])
    a_ub = np.vstack([np.hstack([-F, np.ones((F.shape[0], 1))]), np.append(e, 0.0)])
    b_ub = np.append(np.zeros(F.shape[0]), nc)
    return solve_max_d(a_eq, a_ub, b_ub, l)


def lp3(G, J, cols, nc):
    """LP3: max d, G lambda = 0, J^T lambda = 0, E^T lambda - 1 d >= 0, d >= 0, e lambda <= n_c."""
    n_nu, l = G.shape
    eq = np.vstack([G, J.T])
    a_eq = np.hstack([eq, np.zeros((eq.shape[0], 1))])
    E = np.zeros((nc, l))
    E[np.arange(nc), cols] = 1.0
    a_ub = np.vstack([np.hstack([-E, np.ones((nc, 1))]), np.append(E.sum(axis=0), 0.0)])
    b_ub = np.append(np.zeros(nc), nc)
    return solve_max_d(a_eq, a_ub, b_ub, l)


# ---- the full analysis, with the kernel's control flow --------------------


def full_analysis(case):
    rs = frames(case)
    G, J = grasp_and_jacobian(case, rs)
    sub = subspaces(G, J)
    cols = normal_columns(case)
    nc = len(cols)
    Gn = G[:, cols]
    rank_gn = rank_of(np.linalg.svd(Gn, compute_uv=False))
    form_d = lp1(Gn) if rank_gn == G.shape[0] else None
    d2 = d3 = None
    if sub["rank"]["G"] == G.shape[0]:
        F, e = face_matrix(case, G.shape[1])
        d2 = lp2(G, F, e, nc)
        if d2 is not None and d2 > CLOSED_TOL:
            d3 = lp3(G, J, cols, nc)
    return {"sub": sub, "rank_gn": rank_gn, "form_d": form_d, "d_lp2": d2, "d_lp3": d3}


# ---- timing --------------------------------------------------------------


def median_ns(fn, budget_s=0.4, batches=15):
    """Median over `batches` of the mean per-call time of a batch sized so
    the whole measurement takes about `budget_s`."""
    t0 = time.perf_counter_ns()
    fn()
    one = max(time.perf_counter_ns() - t0, 1)
    per_batch = max(1, int(budget_s * 1e9 / batches / one))
    samples = []
    for _ in range(batches):
        t0 = time.perf_counter_ns()
        for _ in range(per_batch):
            fn()
        samples.append((time.perf_counter_ns() - t0) / per_batch)
    return statistics.median(samples)


def kernel_median(criterion, group, function, case):
    path = os.path.join(criterion, group, function, case, "new", "estimates.json")
    try:
        with open(path) as f:
            return json.load(f)["median"]["point_estimate"]
    except (OSError, KeyError, ValueError):
        return None


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= 1e-6 * (1.0 + abs(b))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    cases = json.load(open(sys.argv[1]))["cases"]
    out = sys.argv[2]
    criterion = sys.argv[3] if len(sys.argv) > 3 else None
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}")
    rows = []
    mismatches = 0
    for case in cases:
        name, k = case["name"], case["kernel"]
        rs = frames(case)
        G, J = grasp_and_jacobian(case, rs)
        cols = normal_columns(case)
        nc = len(cols)
        F, e = face_matrix(case, G.shape[1])
        a = full_analysis(case)
        # The same answers as the kernel, or the comparison is void.
        checks = {
            "rank G": (a["sub"]["rank"]["G"], k["rank"]["G"]),
            "rank J": (a["sub"]["rank"]["J"], k["rank"]["J"]),
            "rank GJ": (a["sub"]["rank"]["GJ"], k["rank"]["GJ"]),
            "rank Gn": (a["rank_gn"], k["rank"]["Gn"]),
            "dim N(G) cap N(J^T)": (a["sub"]["nullity"]["G_JT"], k["nullity_G_JT"]),
        }
        d1, d2, d3 = lp1(G[:, cols]), lp2(G, F, e, nc), lp3(G, J, cols, nc)
        for what, (mine, theirs) in checks.items():
            if mine != theirs:
                print(f"  MISMATCH {name}: {what} numpy {mine} kernel {theirs}")
                mismatches += 1
        for what, mine, theirs in [
            ("LP1 d*", d1, k["d_lp1"]),
            ("LP2 d*", d2, k["d_lp2"]),
            ("LP3 d*", d3, k["d_lp3"]),
            ("form closure d*", a["form_d"], k["form_d"]),
        ]:
            if not close(mine, theirs):
                print(f"  MISMATCH {name}: {what} scipy {mine} kernel {theirs}")
                mismatches += 1
        stages = [
            ("subspaces", "subspaces", lambda: subspaces(G, J), None),
            ("lp1", "lp1", lambda: lp1(G[:, cols]), d1),
            ("lp2", "lp2", lambda: lp2(G, F, e, nc), d2),
            ("lp3", "lp3", lambda: lp3(G, J, cols, nc), d3),
            ("full", "full", lambda: full_analysis(case), a["d_lp2"]),
        ]
        for stage, group, fn, d in stages:
            t = median_ns(fn)
            rows.append((stage, name, t, d))
            km = kernel_median(criterion, group, "kernel", name) if criterion else None
            ratio = f"{t / km:8.0f}x kernel ({km / 1e3:.2f} us)" if km else ""
            print(f"  {stage:10s} {name:24s} {t / 1e3:10.1f} us  {ratio}")
    with open(out, "w") as f:
        f.write("stage,case,median_ns,d\n")
        for stage, name, t, d in rows:
            f.write(f"{stage},{name},{t:.0f},{'' if d is None else repr(d)}\n")
    print(f"wrote {out}")
    if mismatches:
        sys.exit(f"{mismatches} results differ from the kernel's")


if __name__ == "__main__":
    main()
