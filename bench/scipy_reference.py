#!/usr/bin/python3
"""SciPy reference timings measured beside ours, in the same window (issue "Speed to reach").

Usage (Debian's Python, which has python3-scipy and python3-numpy; the `python3` of a pyenv on
PATH may not have them):

    /usr/bin/python3 bench/scipy_reference.py                 # both parts, 20 s run
    /usr/bin/python3 bench/scipy_reference.py --atol-scale 100   # LSODA at ~1e-6 rad, ~10 s
    /usr/bin/python3 bench/scipy_reference.py --validate-only --duration 2   # the ctest entry
    /usr/bin/python3 bench/scipy_reference.py --part lyapunov

1. Simulation: the closed loop of `ermcsi-tune simulate --scenario paper-normal --controller
   type2` ported to NumPy (the paper's two-link arm in closed form, section IV-A; the reference
   model eq. (6) and C_E of the paper design, read from `ermcsi-design synthesize --json`; the
   square-wave references; sat(u); the gain filters of eqs. (7)-(9), (13), (18), (19), (22) as
   src/sim/controllers.cpp realises them, states rescaled to gain units) and integrated with
   scipy.integrate.solve_ivp(method='LSODA', rtol=1e-10, atol per state as SimulatorOptions'
   defaults), restarted at every reference edge as our simulator is. θ on the 1 ms grid is first
   checked against our own CSV (the run is only timed if it agrees), then the solve alone is
   timed (best of --repeats) and our binary is run right before and after it, so one command
   gives both sides of the ratio in the same load window. It prints the bench_simulator command
   that turns that LSODA time into the x_lsoda counter.
   The Jacobian is analytic by default (as our simulator's; --jacobian lsoda lets LSODA take
   finite differences, one RHS call per state). At our own atols LSODA thrashes in the segments
   where joint 1 steps up (a Jacobian and LU nearly every step, the count doubling every period:
   ~1e6 steps and ~5 min for 20 s, θ within ~1e-7 rad of ours); at atols 100x ours it takes
   ~1.2e5 steps and agrees to ~8e-7 rad, at 1000x ~8.5e4 steps and 3e-6 rad. --atol-scale picks.
2. Lyapunov: scipy.linalg.solve_continuous_lyapunov on the paper's 4x4 Ā and on dense Hurwitz
   matrices of order 14, 60 and 100 built with bench_lyapunov.cpp's recipe, and which BLAS/LAPACK
   SciPy runs on.

Exit status: 0 done; 1 a check failed (θ disagreement above --bound, a residual, our binary
failed); 2 bad arguments; 77 SciPy/NumPy are missing (ctest reads it as "skipped").
"""

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import timeit

try:
    import numpy as np
    import scipy
    import scipy.linalg
    from scipy.integrate import LSODA, solve_ivp
except ImportError as missing:  # CI images without python3-scipy skip, they do not fail
    print(f"scipy_reference.py: skipped: {missing} (run it with /usr/bin/python3, which has "
          "Debian's python3-scipy)", file=sys.stderr)
    sys.exit(77)

FAILED = 1  # exit status of a failed check (77, skipped, is above)
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# SimulatorOptions' defaults (include/ermcsi/sim/simulator.h) for the states of each group.
ATOL_ANGLE, ATOL_VELOCITY, ATOL_ERROR_STATE, ATOL_GAIN = 1e-14, 1e-12, 1e-15, 1e-2
OUTPUT_INTERVAL = 1e-3  # s, SimulatorOptions::output_interval

# ArmParameters' defaults: the paper's arm (section IV-A), SI units.
ARM = dict(l1=0.3, l2=0.2, r1=0.1, r2=0.1, m1=3.0, m2=2.0, J1=0.03, J2=0.02, payload=1.0,
           g=9.81)
# FilterParameters' defaults (section IV-E) and paper-normal's torque limits, N m.
FILTERS = dict(alpha=1e7, beta=1e9, eps=0.1, eps0=0.1, gamma=0.01, tau=1.4142135623730951)
LIMITS = (30.0, 11.0)
# ReferenceSignal::paper(): square waves, 0.5 rad about 0.5 rad, period 2 s, duty 0.5; joint 2
# lags by a quarter period.
REFERENCE = [dict(amplitude=0.5, offset=0.5, period=2.0, delay=0.0, duty=0.5),
             dict(amplitude=0.5, offset=0.5, period=2.0, delay=0.5, duty=0.5)]


class Fail(Exception):
    """A check that failed: exit 1 with this reason."""


# ---------------------------------------------------------------------------------------------
# The closed loop, ported from src/robot/planar_arm.cpp, src/sim/reference.cpp,
# src/verify/transfer_function.cpp (realize), src/verify/paper_filters.cpp,
# src/sim/controllers.cpp and src/sim/closed_loop.cpp.

def square(ref, t):
    """JointReference::value for kSquare: right-continuous, low before the delay."""
    tp = t - ref["delay"]
    if tp < 0.0:
        return ref["offset"] - ref["amplitude"]
    k = math.floor(tp / ref["period"])
    phase = tp - k * ref["period"]
    high = phase < ref["duty"] * ref["period"]
    return ref["offset"] + ref["amplitude"] if high else ref["offset"] - ref["amplitude"]


def reference_edges(t1):
    """ReferenceSignal::breakpoints(0, t1): every rise and fall strictly inside (0, t1)."""
    out = set()
    for j in REFERENCE:
        kmax = math.ceil((t1 - j["delay"]) / j["period"]) + 1
        for k in range(int(kmax) + 1):
            for edge in (j["delay"] + k * j["period"], j["delay"] + (k + j["duty"]) * j["period"]):
                if 0.0 < edge < t1:
                    out.add(edge)
    return sorted(out)


def realize(num, den):
    """Controllable-canonical (A, B, C, D) of num/den (descending powers), as realize() does."""
    n = len(den) - 1
    a0 = den[0]
    b = [0.0] * (n + 1 - len(num)) + [x / a0 for x in num]
    D = b[0]
    A, B, C = np.zeros((n, n)), np.zeros(n), np.zeros(n)
    for i in range(n - 1):
        A[i, i + 1] = 1.0
    for k in range(1, n + 1):
        ak = den[k] / a0
        A[n - 1, n - k] = -ak
        C[n - k] = b[k] - D * ak
    if n:
        B[n - 1] = 1.0
    return A, B, C, D


def gain_block(num, den):
    """make_block(): the realisation rescaled so that C has unit largest entry (gain units)."""
    A, B, C, D = realize(num, den)
    c = np.abs(C).max() if C.size else 0.0
    if c > 0.0:
        B, C = B * c, C / c
    return A, B, C, D


def paper_filters(kind, p):
    """paper_filter_pair(): G_F = β + α/(s + ε) (eq. (21)); type 2's G_P = β/(γ²s² + τγs + 1)
    (eq. (22)), type 1's G_P = G_F."""
    gf = ([p["beta"], p["beta"] * p["eps"] + p["alpha"]], [1.0, p["eps"]])
    gp = gf if kind == "type1" else ([p["beta"]], [p["gamma"] ** 2, p["tau"] * p["gamma"], 1.0])
    return gp, gf


class ClosedLoop:
    """y = [θ1, θ̇1, θ2, θ̇2 | θ̄1, dθ̄1, θ̄2, dθ̄2 | x_FE (4) | K_P filters | K_F filters]
    (StateLayout's order). u = K_P x_PE + K_F x_FE with K = G{y_E sᵀ} entry by entry
    (eqs. (18), (19)), y_E = C_E x_PE, x_PE = x̄ − x, ẋ_FE = −ε0 x_FE + x_PE (eq. (8))."""

    def __init__(self, design, kind="type2", filters=FILTERS, limits=LIMITS, arm=ARM):
        self.Abar = np.array(design["Abar"], dtype=float)
        self.Bbar = np.array(design["Bbar"], dtype=float)
        self.CE = np.array(design["C_E"], dtype=float)
        gp, gf = paper_filters(kind, filters)
        self.P = gain_block(*gp)
        self.F = gain_block(*gf)
        self.kP, self.kF = self.P[0].shape[0], self.F[0].shape[0]
        self.eps0 = filters["eps0"]
        self.limits = limits
        self.arm = arm
        self.arm_k = self._arm_constants()
        self.nP, self.nF = 8 * self.kP, 8 * self.kF  # m x mn = 2 x 4 filters per gain
        self.ny = 12 + self.nP + self.nF
        self.set_reference(np.zeros(2))
        self._build_fast_rhs()

    def set_reference(self, r):
        """The segment's r (constant between reference edges) and the B̄ r of eq. (6) it gives."""
        self.r = np.asarray(r, dtype=float)
        self.bias = np.zeros(self.ny)
        self.bias[4:8] = self.Bbar @ self.r

    def _build_fast_rhs(self):
        """rhs() as matrices (the same law as command(), in ~15 NumPy calls instead of ~40):
        ẏ = L y + N vec(y_E s̃ᵀ) + bias on every row but the arm's accelerations, with
        s̃ = [x_PE; x_FE], and K = reshape(Cz y) + D ∘ y_E s̃ᵀ, u = K s̃."""
        ny, nP = self.ny, self.nP
        L = np.zeros((ny, ny))
        L[0, 1] = L[2, 3] = 1.0
        L[4:8, 4:8] = self.Abar
        L[8:12, 4:8], L[8:12, 0:4], L[8:12, 8:12] = np.eye(4), -np.eye(4), -self.eps0 * np.eye(4)
        N = np.zeros((ny, 16))
        Cz = np.zeros((16, ny))
        D = np.zeros(8)
        for b, ((A, B, C, Db), off, k) in enumerate(((self.P, 12, self.kP),
                                                     (self.F, 12 + nP, self.kF))):
            L[off:off + 8 * k, off:off + 8 * k] = np.kron(np.eye(8), A)
            D[4 * b:4 * b + 4] = Db
            for i in range(2):
                for j in range(4):
                    rows = off + (i * 4 + j) * k + np.arange(k)
                    N[rows, i * 8 + 4 * b + j] = B
                    Cz[i * 8 + 4 * b + j, rows] = C
        self.L, self.N, self.Cz, self.D8 = L, N, Cz, D
        self.Sv = np.zeros((8, ny))  # s̃ = Sv y
        self.Sv[0:4, 4:8], self.Sv[0:4, 0:4], self.Sv[4:8, 8:12] = np.eye(4), -np.eye(4), np.eye(4)
        self.Ey = self.CE @ self.Sv[0:4]  # y_E = Ey y

    def atol(self):
        """ClosedLoopModel::absolute_tolerances at SimulatorOptions' defaults."""
        a = [ATOL_ANGLE, ATOL_VELOCITY] * 4 + [ATOL_ERROR_STATE] * 4
        return np.array(a + [ATOL_GAIN] * (self.nP + self.nF))

    def _arm_constants(self):
        """The configuration-independent terms of section IV-A's M(θ), C, g (payload at the tip)."""
        p = self.arm
        i2 = p["J2"] + p["m2"] * p["r2"] ** 2 + p["payload"] * p["l2"] ** 2
        w2 = p["m2"] * p["r2"] + p["payload"] * p["l2"]
        m11 = p["J1"] + p["m1"] * p["r1"] ** 2 + (p["m2"] + p["payload"]) * p["l1"] ** 2 + i2
        g1 = p["g"] * (p["m1"] * p["r1"] + (p["m2"] + p["payload"]) * p["l1"])
        return i2, p["l1"] * w2, m11, g1, p["g"] * w2

    def mass_matrix(self, q2):
        """M(θ) = [[M11, M12], [M12, M22]] and the Coriolis factor h(θ2) = l1 w2 sin θ2."""
        i2, lw, m11, _, _ = self.arm_k
        k = lw * math.cos(q2)
        return m11 + 2.0 * k, i2 + k, i2, lw * math.sin(q2)

    def acceleration(self, q1, q2, v1, v2, t1, t2):
        """PlanarArm::acceleration: θ̈ = M⁻¹ (τ − C θ̇ − g), closed form of section IV-A."""
        _, _, _, g1c, g2c = self.arm_k
        M11, M12, M22, h = self.mass_matrix(q2)
        g2 = g2c * math.cos(q1 + q2)
        g1 = g1c * math.cos(q1) + g2
        b1 = t1 + h * (2.0 * v1 * v2 + v2 * v2) - g1
        b2 = t2 - h * v1 * v1 - g2
        det = M11 * M22 - M12 * M12
        return (M22 * b1 - M12 * b2) / det, (M11 * b2 - M12 * b1) / det

    def command(self, y):
        """u_cmd and the controller's state derivative (GainController::evaluate)."""
        xpe = y[4:8] - y[0:4]
        e = self.CE @ xpe
        xfe = y[8:12]
        zP = y[12:12 + self.nP].reshape(2, 4, self.kP)
        zF = y[12 + self.nP:].reshape(2, 4, self.kF)
        u = np.zeros(2)
        dz = []
        for (A, B, C, D), z, s in ((self.P, zP, xpe), (self.F, zF, xfe)):
            S = np.outer(e, s)             # y_i s_j
            K = D * S + z @ C              # K_ij = D y_i s_j + C z_ij
            u += K @ s
            dz.append((z @ A.T + S[:, :, None] * B).ravel())  # ż_ij = A z_ij + B y_i s_j
        dxfe = -self.eps0 * xfe + xpe
        return u, np.concatenate([dxfe] + dz)

    def rhs_reference(self, t, y):
        """The right-hand side written out block by block (checks rhs())."""
        u, dc = self.command(y)
        t1 = min(max(u[0], -self.limits[0]), self.limits[0])  # sat(u), plant of eq. (5)
        t2 = min(max(u[1], -self.limits[1]), self.limits[1])
        a1, a2 = self.acceleration(y[0], y[2], y[1], y[3], t1, t2)
        dxb = self.Abar @ y[4:8] + self.Bbar @ self.r  # eq. (6)
        return np.concatenate(([y[1], a1, y[3], a2], dxb, dc))

    def rhs(self, t, y):
        sv = self.Sv @ y
        S = np.outer(self.Ey @ y, sv)            # y_E s̃ᵀ, 2 x 8
        u = ((self.Cz @ y).reshape(2, 8) + self.D8 * S) @ sv
        dy = self.L @ y + self.N @ S.ravel() + self.bias
        t1 = min(max(u[0], -self.limits[0]), self.limits[0])  # sat(u), plant of eq. (5)
        t2 = min(max(u[1], -self.limits[1]), self.limits[1])
        dy[1], dy[3] = self.acceleration(y[0], y[2], y[1], y[3], t1, t2)
        return dy


    def jac(self, t, y):
        """∂f/∂y as ClosedLoopRun::jacobian builds it: the arm rows by central differences of
        the forward dynamics at fixed torque plus M⁻¹ diag(sat') ∂u/∂y; the controller and
        reference-model rows analytic."""
        ny = self.ny
        J = np.zeros((ny, ny))
        Jxpe = np.zeros((4, ny))
        Jxpe[:, 0:4], Jxpe[:, 4:8] = -np.eye(4), np.eye(4)
        Jxfe = np.zeros((4, ny))
        Jxfe[:, 8:12] = np.eye(4)
        xpe = y[4:8] - y[0:4]
        e = self.CE @ xpe
        Je = self.CE @ Jxpe
        du = np.zeros((2, ny))
        u = np.zeros(2)
        off = 12
        for (A, B, C, D), s, Js, k in ((self.P, xpe, Jxpe, self.kP), (self.F, y[8:12], Jxfe,
                                                                      self.kF)):
            n = 8 * k
            z = y[off:off + n].reshape(2, 4, k)
            S = np.outer(e, s)
            K = D * S + z @ C
            u += K @ s
            # u_i = Σ_j K_ij s_j: D|s|² ∂y_i + Σ_j (K_ij + D y_i s_j) ∂s_j + Σ C_l s_j ∂z_ijl
            du += D * (s @ s) * Je + (K + D * S) @ Js
            du[:, off:off + n] += (np.eye(2)[:, :, None, None]
                                   * (s[:, None] * C[None, :])[None, None]).reshape(2, n)
            # ż_ijl = (A z_ij)_l + B_l y_i s_j
            rows = B[None, None, :, None] * (s[None, :, None, None] * Je[:, None, None, :]
                                             + e[:, None, None, None] * Js[None, :, None, :])
            J[off:off + n] = rows.reshape(n, ny)
            J[off:off + n, off:off + n] += np.kron(np.eye(8), A)
            off += n
        J[8:12] = Jxpe - self.eps0 * Jxfe
        J[4:8, 4:8] = self.Abar
        J[0, 1] = J[2, 3] = 1.0
        lim = self.limits
        ta = [min(max(u[i], -lim[i]), lim[i]) for i in range(2)]
        x = [y[0], y[2], y[1], y[3]]  # q1, q2, v1, v2
        for col, idx in enumerate((0, 2, 1, 3)):
            hstep = 1e-6 * max(1.0, abs(x[col]))
            xp, xm = list(x), list(x)
            xp[col] += hstep
            xm[col] -= hstep
            ap, am = self.acceleration(*xp, *ta), self.acceleration(*xm, *ta)
            J[1, idx] += (ap[0] - am[0]) / (2.0 * hstep)
            J[3, idx] += (ap[1] - am[1]) / (2.0 * hstep)
        M11, M12, M22, _ = self.mass_matrix(y[2])
        det = M11 * M22 - M12 * M12
        G = np.array([[M22, -M12], [-M12, M11]]) / det
        G *= [1.0 if abs(u[i]) < lim[i] else 0.0 for i in range(2)]  # columns: sat'(u_i)
        J[[1, 3]] += G @ du
        return J


class CountingLSODA(LSODA):
    """solve_ivp's LSODA, counting its internal steps (solve_ivp does not report them)."""
    steps = 0

    def _step_impl(self):
        CountingLSODA.steps += 1
        return super()._step_impl()


def simulate_lsoda(loop, duration, rtol, jacobian, atol_scale=1.0):
    """Segment by segment between reference edges (each a fresh LSODA start, as our simulator
    restarts CVODE there), θ on the 1 ms grid. Returns (θ grid (K x 2), stats)."""
    count = int(math.floor(duration / OUTPUT_INTERVAL + 1e-9)) + 1
    grid = np.arange(count) * OUTPUT_INTERVAL
    y = np.zeros(loop.ny)  # θ(0) = θ̄(0) = 0, the paper's horizontal start at rest
    theta = np.empty((count, 2))
    bounds = [0.0] + reference_edges(duration) + [duration]
    CountingLSODA.steps = 0
    stats = dict(nfev=0, njev=0, nlu=0, segments=0)
    atol = loop.atol() * atol_scale
    for a, b in zip(bounds[:-1], bounds[1:]):
        mid = 0.5 * (a + b)
        loop.set_reference([square(j, mid) for j in REFERENCE])
        k0 = int(math.ceil(a / OUTPUT_INTERVAL - 1e-9))
        k1 = int(math.floor(b / OUTPUT_INTERVAL + 1e-9))
        t_eval = np.clip(grid[k0:k1 + 1], a, b)
        if t_eval[-1] < b:
            t_eval = np.append(t_eval, b)  # the segment's end state seeds the next segment
        sol = solve_ivp(loop.rhs, (a, b), y, method=CountingLSODA, rtol=rtol, atol=atol,
                        t_eval=t_eval, jac=loop.jac if jacobian == "analytic" else None)
        if sol.status != 0:
            raise Fail(f"LSODA failed on [{a}, {b}] s: {sol.message}")
        n = k1 + 1 - k0
        theta[k0:k1 + 1] = sol.y[[0, 2], :n].T
        y = sol.y[:, -1]
        for key in ("nfev", "njev", "nlu"):
            stats[key] += getattr(sol, key)
        stats["segments"] += 1
    stats["steps"] = CountingLSODA.steps
    return theta, stats


# ---------------------------------------------------------------------------------------------
# Our binaries.

def run_tool(args, what):
    proc = subprocess.run(args, capture_output=True, text=True)
    if proc.returncode != 0:
        raise Fail(f"{what} failed (exit {proc.returncode}): {proc.stderr.strip()}")
    return proc.stdout


def design_json(tool):
    return json.loads(run_tool([tool, "synthesize", "--json"], "ermcsi-design synthesize"))


def simulate_args(tool, kind, duration):
    return [tool, "simulate", "--scenario", "paper-normal", "--controller", kind,
            "--duration", repr(duration), "--json"]


def our_theta(tool, kind, duration):
    """θ on the 1 ms grid from `simulate --csv` (columns found by their header names)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.csv")
        run_tool(simulate_args(tool, kind, duration) + ["--csv", path], "ermcsi-tune simulate")
        with open(path) as f:
            header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    cols = [header.index("t"), header.index("theta1"), header.index("theta2")]
    return data[:, cols[0]], data[:, cols[1:]]


def our_timing(tool, kind, duration, runs):
    """Our solve time (the JSON's solver.wall_seconds: the integration with the 1 ms recording,
    without start-up and output) and steps, `runs` processes."""
    out = []
    for _ in range(runs):
        solver = json.loads(run_tool(simulate_args(tool, kind, duration),
                                     "ermcsi-tune simulate"))["solver"]
        out.append((solver["wall_seconds"], solver["steps"]))
    return out


# ---------------------------------------------------------------------------------------------
# Part 1.

def check_fast_rhs(loop, samples=50):
    """rhs() (matrices) against rhs_reference() (block by block) at seeded random states of
    the sizes a run visits; they differ by the order of the sums, ~1e-14 relative."""
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(samples):
        y = np.concatenate((rng.standard_normal(8) * 10 ** rng.uniform(-5, 0),
                            rng.standard_normal(4) * 1e-5,
                            rng.standard_normal(loop.ny - 12) * 10 ** rng.uniform(0, 5)))
        loop.set_reference(rng.integers(0, 2, 2).astype(float))
        a, b = loop.rhs(0.0, y), loop.rhs_reference(0.0, y)
        scale = np.abs(loop.L).dot(np.abs(y)) + np.abs(b) + 1e-300  # the size of each row's terms
        worst = max(worst, float(np.max(np.abs(a - b) / scale)))
    if not worst < 1e-12:
        raise Fail(f"rhs() and rhs_reference() differ by {worst:.3g} (relative)")


def validate(loop, args):
    check_fast_rhs(loop)
    kind, duration, bound = args.controller, args.duration, args.bound
    t_ours, th_ours = our_theta(args.tune, kind, duration)
    t0 = time.perf_counter()
    th_lsoda, stats = simulate_lsoda(loop, duration, args.rtol, args.jacobian, args.atol_scale)
    seconds = time.perf_counter() - t0
    if th_ours.shape != th_lsoda.shape:
        raise Fail(f"grid sizes differ: ours {th_ours.shape[0]} samples, LSODA {th_lsoda.shape[0]}")
    diff = np.abs(th_ours - th_lsoda)
    k, j = np.unravel_index(np.argmax(diff), diff.shape)
    worst = float(diff[k, j])
    signal = float(np.abs(th_ours).max())
    print(f"validation ({duration:g} s, {kind}): max |θ_ours − θ_LSODA| = {worst:.3g} rad "
          f"(θ{j + 1} at t = {t_ours[k]:.3f} s; |θ| up to {signal:.3g} rad), bound {bound:g} rad; "
          f"LSODA {seconds:.3f} s, {stats['steps']} steps, {stats['nfev']} RHS evaluations, "
          f"{stats['njev']} Jacobians")
    if not worst <= bound:
        raise Fail(f"θ disagrees by {worst:.3g} rad > {bound:g} rad: the NumPy port and "
                   "the C++ closed loop model different things")
    return seconds, stats


def part_simulation(args):
    design = design_json(args.design_tool)
    loop = ClosedLoop(design, args.controller)
    first, stats = validate(loop, args)
    if args.validate_only:
        return
    before = our_timing(args.tune, args.controller, args.duration, args.our_runs)
    times = [first]
    for _ in range(args.repeats - 1):
        t0 = time.perf_counter()
        simulate_lsoda(loop, args.duration, args.rtol, args.jacobian, args.atol_scale)
        times.append(time.perf_counter() - t0)
    after = our_timing(args.tune, args.controller, args.duration, args.our_runs)
    best = min(times)
    ours = min(before + after)
    fd = " (with the finite-difference Jacobian columns)" if args.jacobian == "lsoda" else ""
    print(f"SciPy LSODA (rtol {args.rtol:g}, atols {args.atol_scale:g} x ours, {args.jacobian} "
          f"Jacobian; {args.duration:g} s paper-normal {args.controller}): best {best:.3f} s of "
          f"{len(times)} ({', '.join(f'{t:.3f}' for t in times)}); {stats['steps']} steps, "
          f"{stats['nfev']} RHS evaluations{fd}, {stats['njev']} Jacobians, {stats['nlu']} LU, "
          f"{stats['segments']} segments")
    print(f"ermcsi (CVODE, defaults): best {ours[0]:.3f} s, {ours[1]} steps; before "
          f"{', '.join(f'{s:.3f}' for s, _ in before)} s, after "
          f"{', '.join(f'{s:.3f}' for s, _ in after)} s")
    print(f"ratio: LSODA / ermcsi = {best / ours[0]:.1f}x (goal 50x)")
    print("bench_simulator's x_lsoda with this LSODA time:\n"
          f"  ERMCSI_LSODA_SECONDS={best:.3f} {args.bench} --benchmark_filter=run/type2_normal_schur")


# ---------------------------------------------------------------------------------------------
# Part 2.

def dense_hurwitz(n, seed):
    """bench_lyapunov.cpp's recipe: N(0, 1)/√n entries (spectral radius ≈ 1) shifted by −2 I.
    NumPy's generator, not std::mt19937's, so the entries differ from the C++ matrix; the time
    of a dense Bartels–Stewart solve depends on n, not on the entries."""
    rng = np.random.default_rng(seed)
    return rng.standard_normal((n, n)) / math.sqrt(n) - 2.0 * np.eye(n)


def time_lyapunov(A, Q, repeats):
    """Best time per solve of Aᵀ P + P A = −Q (SciPy solves a X + X aᴴ = q: a = Aᵀ, q = −Q)
    and the relative residual of the solution."""
    a, q = A.T.copy(), -Q
    P = scipy.linalg.solve_continuous_lyapunov(a, q)
    residual = np.linalg.norm(A.T @ P + P @ A + Q) / np.linalg.norm(Q)
    timer = timeit.Timer(lambda: scipy.linalg.solve_continuous_lyapunov(a, q))
    number, _ = timer.autorange()
    best = min(timer.repeat(repeat=repeats, number=number)) / number
    return best, residual, P


def loaded_linear_algebra():
    """The BLAS/LAPACK shared objects actually mapped into this process."""
    libs = set()
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            if "-packages/" in path:
                continue  # SciPy's and NumPy's own wrappers, not the library under them
            if re.search(r"(blas|lapack|openblas|mkl|atlas)", os.path.basename(path)):
                libs.add(os.path.realpath(path))
    return sorted(libs)


def alternatives(name):
    proc = subprocess.run(["update-alternatives", "--display", name], capture_output=True,
                          text=True)
    for line in proc.stdout.splitlines():
        if "currently points to" in line:
            return line.split("currently points to")[1].strip()
    return "not registered"


def ours_lyapunov(bench):
    """bench_lyapunov's solves in the same window (its own names and sizes), if it is built."""
    if not (os.path.isfile(bench) and os.access(bench, os.X_OK)):
        print(f"(bench_lyapunov not found at {bench}: build it for our side of the comparison)")
        return
    out = json.loads(run_tool([bench, "--benchmark_format=json"], "bench_lyapunov"))
    for b in out["benchmarks"]:
        seconds = b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        unit = f"{seconds * 1e6:.2f} us" if seconds < 1e-3 else f"{seconds * 1e3:.3f} ms"
        print(f"ermcsi {b['name']}: {unit} per call")


def part_lyapunov(args):
    design = design_json(args.design_tool)
    A, Q = np.array(design["Abar"]), np.array(design["Q"])
    best, residual, P = time_lyapunov(A, Q, args.lyap_repeats)
    p_diff = np.abs(P - np.array(design["P"])).max()
    print(f"solve_continuous_lyapunov 4x4 paper Ā: {best * 1e6:.2f} us per solve (relative "
          f"residual {residual:.2g}, max |P_scipy − P_ermcsi| {p_diff:.2g})")
    if not (residual < 1e-12 and p_diff < 1e-9 * np.abs(P).max()):
        raise Fail("the 4x4 SciPy solution does not solve Āᵀ P + P Ā = −Q or differs from ours")
    for n in (14, 60, 100):
        best, residual, _ = time_lyapunov(dense_hurwitz(n, 42), np.eye(n), args.lyap_repeats)
        unit = f"{best * 1e6:.1f} us" if best < 1e-3 else f"{best * 1e3:.3f} ms"
        print(f"solve_continuous_lyapunov {n}x{n} dense Hurwitz: {unit} per solve (relative "
              f"residual {residual:.2g})")
        if not residual < 1e-10:
            raise Fail(f"the {n}x{n} SciPy solution has relative residual {residual:.2g}")
    ours_lyapunov(args.bench_lyapunov)
    print("BLAS/LAPACK mapped into this process: " + ", ".join(loaded_linear_algebra()))
    for name in ("libblas.so.3-x86_64-linux-gnu", "liblapack.so.3-x86_64-linux-gnu"):
        print(f"update-alternatives {name}: {alternatives(name)}")
    threads = {k: v for k, v in os.environ.items() if k.endswith("_NUM_THREADS")}
    print(f"thread variables: {threads or 'none set'}; {os.cpu_count()} CPUs")


# ---------------------------------------------------------------------------------------------

def parse_args(argv):
    build = os.path.join(REPO, "build")
    p = argparse.ArgumentParser(
        prog="/usr/bin/python3 bench/scipy_reference.py",
        description="SciPy LSODA and solve_continuous_lyapunov timed beside ermcsi in the same "
                    "window. Run it with Debian's /usr/bin/python3 (python3-scipy).")
    p.add_argument("--part", choices=("all", "simulation", "lyapunov"), default="all")
    p.add_argument("--controller", choices=("type1", "type2"), default="type2")
    p.add_argument("--jacobian", choices=("analytic", "lsoda"), default="analytic",
                   help="analytic: ∂f/∂y as our simulator forms it (default); lsoda: LSODA's "
                        "own finite differences (one RHS call per state and Jacobian; slow)")
    p.add_argument("--duration", type=float, default=20.0,
                   help="simulated time in s, (0, 1e4], a whole number of ms (default 20)")
    p.add_argument("--rtol", type=float, default=1e-10, help="LSODA rtol, [1e-13, 1e-2]")
    p.add_argument("--atol-scale", type=float, default=1.0,
                   help="LSODA's atols = SimulatorOptions' defaults times this, [1e-3, 1e6] "
                        "(default 1)")
    p.add_argument("--bound", type=float, default=1e-5,
                   help="allowed max |θ_ours − θ_LSODA| in rad, (0, 1] (default 1e-5)")
    p.add_argument("--repeats", type=int, default=3, help="LSODA solves timed, [1, 100]")
    p.add_argument("--our-runs", type=int, default=3,
                   help="our runs before and after the LSODA solves, [1, 100]")
    p.add_argument("--lyap-repeats", type=int, default=7, help="timeit repeats, [1, 1000]")
    p.add_argument("--validate-only", action="store_true",
                   help="only the θ agreement check (no timing): the ctest entry")
    p.add_argument("--tune", default=os.path.join(build, "tools", "ermcsi-tune"))
    p.add_argument("--design-tool", default=os.path.join(build, "tools", "ermcsi-design"))
    p.add_argument("--bench", default=os.path.join(build, "bench", "bench_simulator"),
                   help="bench_simulator path, for the printed command")
    p.add_argument("--bench-lyapunov", default=os.path.join(build, "bench", "bench_lyapunov"),
                   help="bench_lyapunov path, run beside SciPy's solves if it exists")
    a = p.parse_args(argv)
    ms = a.duration / OUTPUT_INTERVAL
    checks = [("--duration", 0.0 < a.duration <= 1e4 and abs(ms - round(ms)) < 1e-6,
               "(0, 1e4] s, a whole number of ms"),
              ("--rtol", 1e-13 <= a.rtol <= 1e-2, "[1e-13, 1e-2]"),
              ("--bound", 0.0 < a.bound <= 1.0, "(0, 1] rad"),
              ("--atol-scale", 1e-3 <= a.atol_scale <= 1e6, "[1e-3, 1e6]"),
              ("--repeats", 1 <= a.repeats <= 100, "[1, 100]"),
              ("--our-runs", 1 <= a.our_runs <= 100, "[1, 100]"),
              ("--lyap-repeats", 1 <= a.lyap_repeats <= 1000, "[1, 1000]")]
    for flag, ok, allowed in checks:
        if not ok:
            p.exit(2, f"{p.prog}: {flag}: value {getattr(a, flag[2:].replace('-', '_'))} is "
                      f"outside the allowed range {allowed}\n")
    needed = [("--design-tool", a.design_tool)]
    if a.part != "lyapunov":
        needed.append(("--tune", a.tune))
    for flag, tool in needed:
        if not (os.path.isfile(tool) and os.access(tool, os.X_OK)):
            p.exit(2, f"{p.prog}: {flag}: '{tool}' is not an executable file (build it, or pass "
                      "its path)\n")
    return a


def main(argv):
    args = parse_args(argv)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at start; SciPy "
          f"{scipy.__version__}, NumPy {np.__version__}, Python {sys.version.split()[0]}")
    try:
        if args.part in ("all", "simulation"):
            part_simulation(args)
        if args.part in ("all", "lyapunov") and not args.validate_only:
            part_lyapunov(args)
    except Fail as failure:
        print(f"scipy_reference.py: {failure}", file=sys.stderr)
        return FAILED
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
