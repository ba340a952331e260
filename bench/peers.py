#!/usr/bin/python3
"""Peers: the paper's joint design grid by wavebuoy, by NumPy and by SciPy, side by side.

The grid (docs/model.md §8, issue #3): flywheel inertia I = 0.05..0.5 step 0.01 kg m^2, gear ratio
GR = 0.5..5 step 0.1, load threshold L = 0..200 step 5 RPM, i.e. 46 x 46 x 41 = 86,756 runs of
60 s, everything else the paper's Table 1 (docs/model.md §1). Three implementations compute the mean
electrical power of each run:

1. wavebuoy itself: ``wavebuoy sweep --scheme rk4 --vary ... --threads N`` (the C++ fixed-step
   RK4, dt = 0.02 s), timed around the subprocess;
2. a vectorised NumPy RK4 (one lane per case, single-threaded NumPy): the same hybrid scheme as
   wavebuoy's rk4 path (mode and load held through the four stages of a step and re-decided
   after it, src/model/buoy_system.cpp ``after_fixed_step``), with the same floating-point expressions,
   the same wave rotation at the stage times and the same force cache effect, so that it should
   reproduce wavebuoy's CSV to rounding (it does, see the report);
3. a plain ``scipy.integrate.solve_ivp`` loop, one case at a time: Dormand-Prince RK45 with the
   switching instants (engage, release, stick, break-away, fall, shaft stop, load on/off,
   sliding on RPM = L) located as terminal events and the switching rules of
   ``BuoySystem::handle`` applied there. That is the *accurate* scheme of docs/model.md §5, not rk4:
   its powers are compared with ``wavebuoy simulate --scheme adaptive`` (same model, same
   tolerances), at those tolerances and at rtol 1e-10 / atol 1e-12 (convergence), and, for
   information, with the rk4 CSV (the difference there is rk4's discretisation error). It runs
   on a random sample of grid points and is extrapolated. Its fair peer is wavebuoy's adaptive
   scheme, timed too (``wavebuoy sweep --scheme adaptive`` on a 10 x 10 x 9 sub-grid).

It prints a table (method, cases, threads, wall time, time per case, extrapolated time for the
full grid, ratio vs wavebuoy) and the accuracy check (relative differences of the mean electrical
power). Run it with Debian's Python (numpy and scipy), from anywhere:

    /usr/bin/python3 bench/peers.py                     # full grid (4-5 min on 2 cores)
    /usr/bin/python3 bench/peers.py --quick             # 2 x 2 x 2 sub-grid, < 30 s
    /usr/bin/python3 bench/peers.py --threads 1 --json peers.json
    /usr/bin/python3 bench/peers.py --numpy-cases 5000  # NumPy on a random sample only

Options: --wavebuoy PATH (default build/apps/wavebuoy/wavebuoy under the repository root, the
parent of bench/), --threads N (wavebuoy worker threads, default all cores), --scipy-cases N
(default 20), --seed S, --chunk N (NumPy lanes per chunk), --json FILE.
"""

import argparse
import csv
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# wavebuoy's Froude-Krylov term takes its own e^x - 1 (hydro::expm1_large, ported below as
# expm1_large), so no libm expm1 enters the comparison any more. NumPy's AVX-512 (SVML) kernels are
# still switched off by default, so that no NumPy ufunc can differ from libm in the last bit;
# --numpy-svml keeps them. This has to be decided before NumPy is imported.
SVML_KEPT = "--numpy-svml" in sys.argv[1:] or "NPY_DISABLE_CPU_FEATURES" in os.environ
if not SVML_KEPT and platform.machine() in ("x86_64", "AMD64"):
    os.environ["NPY_DISABLE_CPU_FEATURES"] = "AVX512_SKX"

import numpy as np  # noqa: E402  (after the environment above)
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
DEFAULT_WAVEBUOY = REPO / "build" / "apps" / "wavebuoy" / "wavebuoy"

KEY_I = "pto.inertia"
KEY_GR = "pto.gear_ratio"
KEY_L = "control.threshold_rpm"

# The paper's joint grid (lo, hi, step) and the --quick sub-grid (values of the grid).
FULL_GRID = {KEY_I: (0.05, 0.5, 0.01), KEY_GR: (0.5, 5.0, 0.1), KEY_L: (0.0, 200.0, 5.0)}
QUICK_GRID = {KEY_I: [0.1, 0.25], KEY_GR: [1.0, 2.2], KEY_L: [0.0, 170.0]}
# wavebuoy's adaptive scheme (the peer of the SciPy row) on a 5x coarser grid: 10 x 10 x 9.
ADAPTIVE_GRID = {KEY_I: (0.05, 0.5, 0.05), KEY_GR: (0.5, 5.0, 0.5), KEY_L: (0.0, 200.0, 25.0)}
TIGHT = (1e-10, 1e-12)  # rtol, atol of the convergence check of SciPy against wavebuoy

# Table 1 (docs/model.md §1); `wavebuoy config` prints the same defaults.
AMP, FREQ, PHASE = 1.0, 0.2, 0.0
RADIUS, MASS = 0.5, 200.0
RHO, GRAV = 997.0, 9.81
CD = 0.45
T0 = 100.0
T_END, DT = 60.0, 0.02
C_GEN, BETA, T_START = 6.36, 0.5, 5.0
SPROCKET, CHAIN = 0.05, 1.0
K_P = 16.6
HYSTERESIS = 0.0

# Derived constants, spelled as in src/model/buoy_system.cpp / include/wavebuoy/*.hpp so that the
# rounding is the same.
PI = math.pi
THIRD = 1.0 / 3.0
OMEGA_W = 2.0 * PI * FREQ
K_WAVE = OMEGA_W * OMEGA_W / GRAV  # deep water
RHO_G = RHO * GRAV
WEIGHT = MASS * GRAV + T0
FK_SCALE = -2.0 * PI * RHO * GRAV
DRAG_SCALE = 0.5 * RHO * CD
INV_M = 1.0 / MASS
REST_TOL = 1e-9 * (MASS * GRAV + T0)
RPM_PER_RAD_S = 60.0 / (2.0 * PI)
SPHERE_V = 4.0 / 3.0 * PI * RADIUS * RADIUS * RADIUS
R2 = RADIUS * RADIUS
TWO_THIRD_R = 2.0 * THIRD * RADIUS
AREA_FULL = PI * RADIUS * RADIUS
C_LOADED = 1.0 * C_GEN + BETA  # c C_gen + beta with c = 1
C_UNLOADED = 0.0 * C_GEN + BETA
# psi_chi(x): Taylor series of chi = sum x^n / (n+3)! for |x| < PSI_SERIES, expm1_large beyond.
PSI_SERIES = 0.25
PSI_C = [1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0, 1.0 / 5040.0, 1.0 / 40320.0,
         1.0 / 362880.0, 1.0 / 3628800.0, 1.0 / 39916800.0, 1.0 / 479001600.0,
         1.0 / 6227020800.0, 1.0 / 87178291200.0]


# ---------------------------------------------------------------------------------------------
# Grid


def tidy(value):
    """Grid value rounded to 15 significant digits, as wavebuoy sweep does (src/study/sweep.cpp)."""
    return float(f"{value:.15g}")


def axis_values(spec):
    """Values of one axis: a list, or (lo, hi, step) expanded like `--vary KEY=LO:HI:STEP`."""
    if isinstance(spec, list):
        return [float(v) for v in spec]
    lo, hi, step = spec
    n = int(round((hi - lo) / step))
    return [tidy(lo + i * step) for i in range(n + 1)]


def vary_argument(key, spec):
    if isinstance(spec, list):
        return f"{key}=" + ",".join(repr(float(v)) for v in spec)
    lo, hi, step = spec
    return f"{key}={lo:g}:{hi:g}:{step:g}"


def grid_cases(grid):
    """All (I, GR, L) of the grid, in wavebuoy's order (last key fastest)."""
    ii, gg, ll = (axis_values(grid[k]) for k in (KEY_I, KEY_GR, KEY_L))
    mesh = np.meshgrid(ii, gg, ll, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def case_key(inertia, gear, threshold):
    return (round(float(inertia), 9), round(float(gear), 9), round(float(threshold), 9))


# ---------------------------------------------------------------------------------------------
# Hydrodynamics (docs/model.md §3; include/wavebuoy/model/hydro.hpp), scalar versions for SciPy


def equilibrium_height():
    """docs/model.md §5: hydro::equilibrium_height (bisection, then three Newton steps)."""
    target = (MASS * GRAV + T0) / (RHO * GRAV)
    lo, hi = -RADIUS, RADIUS
    for _ in range(200):
        if not hi - lo > 1e-15 * RADIUS:
            break
        s = 0.5 * (lo + hi)
        if submerged_volume(s) < target:
            lo = s
        else:
            hi = s
    s = 0.5 * (lo + hi)
    for _ in range(3):
        dv = PI * (RADIUS * RADIUS - s * s)
        if dv <= 0.0:
            break
        s -= (submerged_volume(s) - target) / dv
    return -s


def submerged_volume(s):
    if s <= -RADIUS:
        return 0.0
    if s >= RADIUS:
        return SPHERE_V
    return PI * (R2 * (TWO_THIRD_R + s) - THIRD * s * s * s)


def chi_series(x):
    """Estrin's scheme of hydro::psi_chi (scalar or array), the same order of operations."""
    c = PSI_C
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    return (((c[0] + c[1] * x) + x2 * (c[2] + c[3] * x))
            + x4 * ((c[4] + c[5] * x) + x2 * (c[6] + c[7] * x))
            + x8 * ((c[8] + c[9] * x) + x2 * (c[10] + c[11] * x)))


# hydro::expm1_large (src/model/sea_simd.hpp, sea_simd::expm1): e^x - 1 for |x| >= 1/4 by a
# Cody-Waite reduction x = n ln 2 + r and the Taylor series of e^r - 1 to r^13 in Estrin's scheme,
# the same IEEE operations in the same order (NumPy does each elementwise, without FMA); x a float
# or a float64 array.
EXPM1_SHIFTER = float.fromhex("0x1.8p52")
EXPM1_D = [1.0 / 2.0, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0, 1.0 / 5040.0,
           1.0 / 40320.0, 1.0 / 362880.0, 1.0 / 3628800.0, 1.0 / 39916800.0, 1.0 / 479001600.0,
           1.0 / 6227020800.0]


def expm1_large(x):
    scalar = np.ndim(x) == 0
    x = np.clip(np.asarray(x, dtype=np.float64), -64.0, 64.0)
    log2e, ln2_hi, ln2_lo = 1.4426950408889634074, 6.93147180369123816490e-01, \
        1.90821492927058770002e-10
    shifted = x * log2e + EXPM1_SHIFTER
    n = shifted - EXPM1_SHIFTER
    ni = shifted.view(np.int64) - np.float64(EXPM1_SHIFTER).view(np.int64)
    two_n = ((ni + 1023) << 52).view(np.float64)
    r = (x - n * ln2_hi) - n * ln2_lo
    d = EXPM1_D
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    q = (((d[0] + d[1] * r) + r2 * (d[2] + d[3] * r))
         + r4 * ((d[4] + d[5] * r) + r2 * (d[6] + d[7] * r))
         + r8 * ((d[8] + d[9] * r) + r2 * (d[10] + d[11] * r)))
    p = r + r2 * q
    out = two_n * p + (two_n - 1.0)
    return float(out) if scalar else out


def psi_chi(x):
    if abs(x) < PSI_SERIES:
        chi = chi_series(x)
        return 0.5 + x * chi, chi
    e = expm1_large(x) - x
    inv = 1.0 / x
    psi = e * inv * inv
    return psi, (psi - 0.5) * inv


def fk_antiderivative(zp, z, eta):
    u = zp - eta
    if u == 0.0:
        return 0.0
    w = zp - z
    x = K_WAVE * u
    psi, chi = psi_chi(x)
    return x * u * (w * psi - u * chi)


def net_force_scalar(t, z, v):
    """F = F_b + F_excite + F_drag - m g - T0 for the regular wave (the C++ fast path)."""
    eta = AMP * math.sin(OMEGA_W * t + PHASE)
    s = min(max(eta - z, -RADIUS), RADIUS)
    net = RHO_G * submerged_volume(s) - WEIGHT
    if eta > z - RADIUS:
        net += FK_SCALE * eta * (fk_antiderivative(min(eta, z + RADIUS), z, eta)
                                 - fk_antiderivative(z - RADIUS, z, eta))
    if s <= -RADIUS:
        area = 0.0
    elif s >= 0.0:
        area = AREA_FULL
    else:
        area = PI * (R2 - s * s)
    return net - DRAG_SCALE * area * abs(v) * v


# ---------------------------------------------------------------------------------------------
# NumPy: the rk4 path of wavebuoy, vectorised over cases


def np_submerged_volume(s):
    inner = PI * (R2 * (TWO_THIRD_R + s) - THIRD * s * s * s)
    return np.where(s <= -RADIUS, 0.0, np.where(s >= RADIUS, SPHERE_V, inner))


def np_fk_antiderivative(zp, z, eta):
    u = zp - eta
    w = zp - z
    x = K_WAVE * u
    chi = chi_series(x)
    psi = 0.5 + x * chi
    large = np.flatnonzero(np.abs(x) >= PSI_SERIES)
    if large.size:  # the exp branch, only where it is taken
        xl = x[large]
        inv = 1.0 / xl
        psi_l = (expm1_large(xl) - xl) * inv * inv
        psi[large] = psi_l
        chi[large] = (psi_l - 0.5) * inv
    return np.where(u == 0.0, 0.0, x * u * (w * psi - u * chi))


def np_net_force(eta, z, v):
    """The C++ fast path of BuoySystem::net_force, one lane per case (eta scalar or per lane)."""
    s = np.clip(eta - z, -RADIUS, RADIUS)
    net = RHO_G * np_submerged_volume(s) - WEIGHT
    zb = z - RADIUS
    diff = (np_fk_antiderivative(np.minimum(eta, z + RADIUS), z, eta)
            - np_fk_antiderivative(zb, z, eta))
    net = np.where(eta > zb, net + FK_SCALE * eta * diff, net)
    area = np.where(s <= -RADIUS, 0.0,
                    np.where(s >= 0.0, AREA_FULL, PI * (R2 - s * s)))
    return net - DRAG_SCALE * area * np.abs(v) * v


def rk4_wave_table(t_end=T_END):
    """Per step: t_prev, h, the wave at the three stage times and at the re-decision time.

    Replicates integrate_fixed_rk4 (the step grid, the last step landing on T_END) and
    BuoySystem::prepare_fixed_step (sine/cosine at t, then rotations by h/2, an exact sine every
    33rd step) and wave_at (the re-decision time t reuses the stage value of a stage time within
    1e-15 (1 + t) of it).
    """
    n = int(round(t_end / DT))
    table = []
    rotor_h = math.nan
    rotor_steps = 32
    rotor_t_end = math.nan
    s_end = c_end = 0.0
    rc = rs = 0.0
    for i in range(1, n + 1):
        t_prev = 0.0 + (i - 1) * DT
        t = t_end if i == n else 0.0 + i * DT
        h = t - t_prev if i == n else DT
        if h != rotor_h:
            rc = math.cos(OMEGA_W * (0.5 * h))
            rs = math.sin(OMEGA_W * (0.5 * h))
            rotor_h = h
        times = (t_prev, t_prev + 0.5 * h, t_prev + 1.0 * h)
        cont = (rotor_steps < 32 and h == rotor_h
                and abs(t_prev - rotor_t_end) <= 1e-15 * (1.0 + t_prev))
        rotor_steps = rotor_steps + 1 if cont else 0
        if cont:
            s0, c0 = s_end, c_end
        else:
            ph = OMEGA_W * t_prev + PHASE
            s0, c0 = math.sin(ph), math.cos(ph)
        s1 = s0 * rc + c0 * rs
        c1 = c0 * rc - s0 * rs
        s2 = s1 * rc + c1 * rs
        s_end, c_end = s2, c1 * rc - s1 * rs
        eta = [1.0 * AMP * s for s in (s0, s1, s2)]
        rotor_t_end = times[2]
        near = [k for k in range(3) if abs(t - times[k]) <= 1e-15 * (1.0 + abs(t))]
        if near:
            eta_after = eta[near[0]]
        else:
            eta_after = 1.0 * AMP * math.sin(OMEGA_W * t + PHASE)
        table.append((t_prev, h, eta[0], eta[1], eta[2], eta_after))
    return table


def numpy_rk4(inertia, gear, threshold, table, z_eq, t_end=T_END):
    """Mean electrical power [W] of each lane by wavebuoy's rk4 scheme (docs/model.md §5)."""
    n = inertia.size
    big_g = CHAIN * gear / SPROCKET
    inv_i = 1.0 / inertia
    ig = inertia * big_g
    denom = MASS + ig * big_g  # m + I G^2
    inv_denom = 1.0 / denom
    g_ts = big_g * T_START
    on_rpm = threshold
    off_rpm = threshold - HYSTERESIS
    z = np.full(n, z_eq)
    v = np.zeros(n)
    w = np.zeros(n)
    q = np.zeros(n)  # int c omega^2 dt
    stuck = np.ones(n, bool)  # F at rest is ~0 at t = 0: every lane starts stuck
    free = np.zeros(n, bool)
    coupled = np.zeros(n, bool)
    stopped = np.ones(n, bool)
    load = 0.0 >= on_rpm  # LoadRelay::next(false, 0)
    # Lanes whose force at (t, x) was already evaluated after the previous step: the one-entry
    # force cache of BuoySystem hands that value (wave at the re-decision time) to stage 1.
    cached = np.zeros(n, bool)
    eta_cache = 0.0

    def deriv(zz, vv, ww, eta, cgb, moving):
        f = np_net_force(eta, zz, vv)
        # free: m z'' = F; I w' = -tau while the shaft turns
        a_free = f * INV_M
        tau_f = cgb * ww + T_START
        turning = free & ~stopped
        # coupled: (m + I G^2) z'' = F - G tau(G z')
        wc = big_g * vv
        tau_c = cgb * wc + T_START
        a_c = (f - big_g * tau_c) * inv_denom
        dz = np.where(moving, vv, 0.0)
        dv = np.where(coupled, a_c, np.where(free, a_free, 0.0))
        dw = np.where(coupled, big_g * a_c, np.where(turning, -tau_f * inv_i, 0.0))
        dq = np.where(load, np.where(coupled, wc * wc, np.where(turning, ww * ww, 0.0)), 0.0)
        return dz, dv, dw, dq

    for t_prev, h, eta0, eta1, eta2, eta_a in table:
        cgb = np.where(load, C_LOADED, C_UNLOADED)
        moving = ~stuck
        e1 = np.where(cached, eta_cache, eta0)
        h2 = h / 2.0
        k1 = deriv(z, v, w, e1, cgb, moving)
        k2 = deriv(z + h2 * k1[0], v + h2 * k1[1], w + h2 * k1[2], eta1, cgb, moving)
        k3 = deriv(z + h2 * k2[0], v + h2 * k2[1], w + h2 * k2[2], eta1, cgb, moving)
        k4 = deriv(z + h * k3[0], v + h * k3[1], w + h * k3[2], eta2, cgb, moving)
        b1, b2 = h / 6.0, h / 3.0  # Odeint's runge_kutta4_classic
        z = z + b1 * k1[0] + b2 * k2[0] + b2 * k3[0] + b1 * k4[0]
        v = v + b1 * k1[1] + b2 * k2[1] + b2 * k3[1] + b1 * k4[1]
        w = w + b1 * k1[2] + b2 * k2[2] + b2 * k3[2] + b1 * k4[2]
        q = q + b1 * k1[3] + b2 * k2[3] + b2 * k3[3] + b1 * k4[3]

        # BuoySystem::after_fixed_step, all lanes at once from the old discrete state.
        stop_now = free & ~stopped & (w <= 0.0)
        w = np.where(stop_now, 0.0, w)
        stopped = stopped | stop_now
        merge = free & (v > 0.0) & (big_g * v >= w)
        vm = (MASS * v + ig * w) / denom
        wm = big_g * vm
        rest = coupled & (v <= 0.0)
        up = coupled & ~rest
        v_f = np.where(merge, vm, np.where(up, v, 0.0))
        f = np_net_force(eta_a, z, v_f)
        w_f = np.where(merge, wm, big_g * v_f)
        tau = cgb * w_f + T_START
        clutch = big_g * (ig * f + MASS * tau) * inv_denom  # T - T0
        engage = merge & (clutch > 0.0)
        release = up & (clutch <= 0.0)
        rest_fall = rest & (f <= 0.0)
        rest_break = rest & (f > g_ts)
        rest_stick = rest & ~rest_fall & ~rest_break
        break_away = stuck & (f > g_ts)
        fall = stuck & ~break_away & (f < -REST_TOL)

        v = np.where(merge, vm, np.where(rest, 0.0, v))
        w = np.where(merge, wm, np.where(rest, 0.0, np.where(up, big_g * v, w)))
        new_coupled = engage | (up & ~release) | rest_break | break_away
        new_stuck = rest_stick | (stuck & ~break_away & ~fall)
        new_free = (free & ~engage) | release | rest_fall | fall
        stopped = np.where(merge | release | rest_break | break_away, False,
                           np.where(rest_stick | rest_fall | fall, True, stopped))
        coupled, stuck, free = new_coupled, new_stuck, new_free
        cached = ~free | merge | release | rest_fall | fall
        eta_cache = eta_a
        rpm = w * RPM_PER_RAD_S
        load = np.where(load, ~(rpm < off_rpm), rpm >= on_rpm)

    return q * RPM_PER_RAD_S * RPM_PER_RAD_S / K_P / t_end


def run_numpy(cases, chunk):
    table = rk4_wave_table()
    z_eq = equilibrium_height()
    out = np.empty(len(cases))
    t0 = time.perf_counter()
    for a in range(0, len(cases), chunk):
        part = cases[a:a + chunk]
        out[a:a + chunk] = numpy_rk4(part[:, 0].copy(), part[:, 1].copy(), part[:, 2].copy(),
                                     table, z_eq)
    return time.perf_counter() - t0, out


# ---------------------------------------------------------------------------------------------
# SciPy: solve_ivp with the switching instants as events (docs/model.md §4-§5, BuoySystem::guards and
# ::handle)

STUCK, FREE, COUPLED, SLIDING = range(4)


class HybridCase:
    """One case of the hybrid buoy + drivetrain system; state x = [z, z', omega, int c w^2]."""

    def __init__(self, inertia, gear, threshold):
        self.inertia = inertia
        self.big_g = CHAIN * gear / SPROCKET
        self.denom = MASS + inertia * self.big_g * self.big_g
        self.on_rpm = threshold
        self.off_rpm = threshold - HYSTERESIS
        self.omega_l = threshold / RPM_PER_RAD_S
        self.mode = STUCK
        self.stopped = True
        self.load = 0.0 >= self.on_rpm
        self.events = 0

    def relay_active(self):
        return self.on_rpm > 0.0

    def relay_next(self, on, rpm):
        return not rpm < self.off_rpm if on else rpm >= self.on_rpm

    def tau(self, omega, c):
        return (c * C_GEN + BETA) * omega + T_START

    def clutch_force(self, f, tau):
        g = self.big_g
        return g * (self.inertia * g * f + MASS * tau) / self.denom

    def slide_fraction(self, t, x):
        f = net_force_scalar(t, x[0], x[1])
        return (f / self.big_g - BETA * self.omega_l - T_START) / (C_GEN * self.omega_l)

    def rhs(self, t, x):
        c = 1.0 if self.load else 0.0
        if self.mode == STUCK:
            return [0.0, 0.0, 0.0, 0.0]
        if self.mode == FREE:
            a = net_force_scalar(t, x[0], x[1]) * INV_M
            if self.stopped:
                return [x[1], a, 0.0, 0.0]
            w = x[2]
            return [x[1], a, -self.tau(w, c) / self.inertia, c * w * w]
        if self.mode == COUPLED:
            w = self.big_g * x[1]
            f = net_force_scalar(t, x[0], x[1])
            a = (f - self.big_g * self.tau(w, c)) / self.denom
            return [x[1], a, self.big_g * a, c * w * w]
        cs = self.slide_fraction(t, x)
        return [x[1], 0.0, 0.0, cs * self.omega_l * self.omega_l]

    def guards(self, t, x):
        rpm = x[2] * RPM_PER_RAD_S
        load_guard = rpm - self.off_rpm if self.load else self.on_rpm - rpm
        if self.mode == STUCK:
            f = net_force_scalar(t, x[0], 0.0)
            return [f + REST_TOL, self.big_g * T_START - f]
        if self.mode == FREE:
            g = [x[2] - self.big_g * x[1], 1.0 if self.stopped else x[2]]
            if self.relay_active() and not self.stopped:
                g.append(load_guard)
            return g
        if self.mode == COUPLED:
            f = net_force_scalar(t, x[0], x[1])
            c = 1.0 if self.load else 0.0
            g = [self.clutch_force(f, self.tau(self.big_g * x[1], c)), x[1]]
            if self.relay_active():
                g.append(load_guard)
            return g
        cs = self.slide_fraction(t, x)
        return [cs, 1.0 - cs]

    def event_functions(self, t, x):
        count = len(self.guards(t, x))
        funcs = []
        for i in range(count):
            def fn(tt, xx, i=i):
                # A guard fires when it turns negative (as in wavebuoy); solve_ivp would also
                # count 0 -> 0 (a shaft held exactly on RPM = L) as a crossing.
                g = self.guards(tt, xx)[i]
                return g if g != 0.0 else 1e-300
            fn.terminal = True
            fn.direction = -1
            funcs.append(fn)
        return funcs

    def settle_at_rest(self, t, x):
        x[1] = 0.0
        x[2] = 0.0
        f = net_force_scalar(t, x[0], 0.0)
        if f <= 0.0:
            self.mode, self.stopped = FREE, True
        elif f > self.big_g * T_START:
            self.mode, self.stopped = COUPLED, False
        else:
            self.mode, self.stopped = STUCK, True
        self.load = self.relay_next(self.load, 0.0)

    def handle(self, guard, t, x):
        """BuoySystem::handle: guard `guard` of the current mode has just turned negative."""
        self.events += 1
        g = self.big_g
        c = 1.0 if self.load else 0.0
        if self.mode == STUCK:
            self.mode = FREE if guard == 0 else COUPLED
            self.stopped = guard == 0
            x[1] = x[2] = 0.0
        elif self.mode == FREE:
            if guard == 0:
                if self.stopped:
                    self.settle_at_rest(t, x)
                    return
                v = (MASS * x[1] + self.inertia * g * x[2]) / self.denom
                x[1], x[2] = v, g * v
                f = net_force_scalar(t, x[0], v)
                if self.clutch_force(f, self.tau(x[2], c)) > 0.0:
                    self.mode = COUPLED
            elif guard == 1:
                x[2] = 0.0
                self.stopped = True
            else:
                self.load = not self.load
        elif self.mode == COUPLED:
            if guard == 0:
                self.mode, self.stopped = FREE, False
            elif guard == 1:
                self.settle_at_rest(t, x)
            else:
                if self.off_rpm >= self.on_rpm:  # no hysteresis: sliding on RPM = L?
                    f = net_force_scalar(t, x[0], x[1])
                    cs = ((f / g - BETA * self.omega_l - T_START)
                          / (C_GEN * self.omega_l))
                    if 0.0 < cs < 1.0:
                        x[2] = self.omega_l
                        x[1] = self.omega_l / g
                        self.mode = SLIDING
                        return
                self.load = not self.load
        else:
            self.mode = COUPLED
            self.load = guard == 1

    def settle(self, t, x):
        for _ in range(16):
            g = self.guards(t, x)
            fired = next((i for i, gi in enumerate(g) if gi < 0.0), None)
            if fired is None:
                return
            self.handle(fired, t, x)
        raise RuntimeError(f"switching logic does not settle at t = {t}")


def scipy_case(inertia, gear, threshold, rtol=1e-6, atol=1e-8, max_step=0.05 / FREQ):
    """Mean electrical power [W] of one case by solve_ivp (RK45) with events."""
    case = HybridCase(inertia, gear, threshold)
    x = [equilibrium_height(), 0.0, 0.0, 0.0]
    t = 0.0
    f0 = net_force_scalar(0.0, x[0], 0.0)
    if f0 < -REST_TOL:
        case.mode = FREE
    elif f0 > case.big_g * T_START:
        case.mode, case.stopped = COUPLED, False
    case.settle(t, x)
    while t < T_END:
        sol = solve_ivp(case.rhs, (t, T_END), x, method="RK45", rtol=rtol, atol=atol,
                        max_step=max_step, events=case.event_functions(t, x),
                        dense_output=True)
        if sol.status == 1:
            fired, t_event = None, math.inf
            for i, te in enumerate(sol.t_events):
                if len(te) and te[0] < t_event:
                    fired, t_event = i, te[0]
            x = list(sol.y_events[fired][0])
            t = t_event
            # Like wavebuoy's root finder, switch just past the root, where the guard is < 0
            # (brentq may stop a rounding error before it, and the switch would undo itself).
            step = 4.0 * sys.float_info.epsilon * max(1.0, t)
            while case.guards(t, x)[fired] >= 0.0 and step < 1e-6:
                t_try = t_event + step
                x_try = list(sol.sol(t_try))
                if case.guards(t_try, x_try)[fired] < 0.0:
                    t, x = t_try, x_try
                step *= 2.0
            case.handle(fired, t, x)
            case.settle(t, x)
            if case.events > 200000:
                raise RuntimeError("too many switching events")
        elif sol.status == 0:
            x = list(sol.y[:, -1])
            t = T_END
        else:
            raise RuntimeError(sol.message)
    return x[3] * RPM_PER_RAD_S * RPM_PER_RAD_S / K_P / T_END, case.events


# ---------------------------------------------------------------------------------------------
# wavebuoy


def run_wavebuoy_sweep(binary, grid, threads, workdir, scheme="rk4"):
    """Times `wavebuoy sweep` over the grid; returns (wall, {case: power}, threads, command)."""
    out = Path(workdir) / f"sweep-{scheme}.csv"
    cmd = [str(binary), "sweep", "--scheme", scheme, "--threads", str(threads), "--out",
           str(out)]
    for key in (KEY_I, KEY_GR, KEY_L):
        cmd += ["--vary", vary_argument(key, grid[key])]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"wavebuoy sweep failed ({proc.returncode}):\n{proc.stderr}{proc.stdout}")
    powers = {}
    with open(out, newline="") as fh:
        for row in csv.DictReader(fh):
            powers[case_key(row[KEY_I], row[KEY_GR], row[KEY_L])] = float(
                row["mean_electrical_power_w"])
    used = threads
    manifest = Path(str(out) + ".json")
    if manifest.exists():
        used = json.loads(manifest.read_text()).get("threads", threads)
    return wall, powers, used, cmd


def wavebuoy_adaptive(binary, inertia, gear, threshold, rtol=1e-6, atol=1e-8):
    """Mean electrical power of one case by `wavebuoy simulate --scheme adaptive`."""
    cmd = [str(binary), "simulate", "--scheme", "adaptive", "--json",
           "--rtol", repr(rtol), "--atol", repr(atol),
           "--set", f"{KEY_I}={inertia!r}", "--set", f"{KEY_GR}={gear!r}",
           "--set", f"{KEY_L}={threshold!r}"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(proc.stdout)["mean_electrical_power_w"]


def wavebuoy_version(binary):
    proc = subprocess.run([str(binary), "--version"], capture_output=True, text=True,
                          check=False)
    return (proc.stdout or proc.stderr).strip().splitlines()[0] if proc.returncode == 0 else "?"


# ---------------------------------------------------------------------------------------------
# Report


def rel_diff(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.maximum(np.abs(a), np.abs(b))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(scale > 0.0, np.abs(a - b) / scale, 0.0)


def summary_of(d, **extra):
    d = np.asarray(d, float)
    out = {"cases": int(d.size), "max": float(d.max()), "median": float(np.median(d)),
           "above_1e-6": int(np.sum(d > 1e-6))}
    out.update(extra)
    return out


def fmt_seconds(s):
    if s < 1e-3:
        return f"{s * 1e6:.1f} us"
    if s < 1.0:
        return f"{s * 1e3:.2f} ms"
    if s < 120.0:
        return f"{s:.2f} s"
    if s < 7200.0:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wavebuoy", type=Path, default=DEFAULT_WAVEBUOY,
                        help="wavebuoy binary (default: %(default)s)")
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                        help="wavebuoy sweep worker threads (default: all cores, %(default)s)")
    parser.add_argument("--quick", action="store_true",
                        help="2 x 2 x 2 sub-grid for every method (smoke run, < 30 s)")
    parser.add_argument("--numpy-cases", type=int, default=0,
                        help="NumPy on this many random grid points (0 = the whole grid)")
    parser.add_argument("--scipy-cases", type=int, default=None,
                        help="SciPy sample size (default 20; --quick: 3)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the random samples")
    parser.add_argument("--chunk", type=int, default=8192, help="NumPy lanes per chunk")
    parser.add_argument("--json", type=Path, help="write the figures to this JSON file")
    parser.add_argument("--numpy-svml", action="store_true",
                        help="keep NumPy's AVX-512 (SVML) kernels (not libm's)")
    args = parser.parse_args()

    binary = args.wavebuoy.resolve()
    if not binary.exists():
        sys.exit(f"no wavebuoy binary at {binary} (build it, or pass --wavebuoy PATH)")
    grid = QUICK_GRID if args.quick else FULL_GRID
    adaptive_grid = QUICK_GRID if args.quick else ADAPTIVE_GRID
    n_full = len(grid_cases(FULL_GRID))
    cases = grid_cases(grid)
    rng = np.random.default_rng(args.seed)
    n_scipy = args.scipy_cases if args.scipy_cases is not None else (3 if args.quick else 20)
    version = wavebuoy_version(binary)
    load_before = os.getloadavg()

    print(f"wavebuoy peers: {binary}")
    print(f"  {version}; Python {platform.python_version()}, NumPy {np.__version__} "
          f"(ufuncs: {'NumPy SIMD' if SVML_KEPT else 'libm'}), SciPy {scipy.__version__}; "
          f"{os.cpu_count()} cores; load average "
          + " ".join(f"{x:.2f}" for x in load_before))
    print(f"  grid: {' x '.join(str(len(axis_values(grid[k]))) for k in grid)} = {len(cases)} "
          f"cases{' (--quick)' if args.quick else ''}; full grid {n_full} cases; 60 s, "
          f"rk4 dt = {DT} s")

    # 1. wavebuoy (rk4 over the grid; adaptive over a coarser grid, the peer of SciPy)
    with tempfile.TemporaryDirectory(prefix="peers-") as work:
        wb_wall, wb_power, wb_threads, wb_cmd = run_wavebuoy_sweep(
            binary, grid, args.threads, work)
        ad_wall, ad_power, ad_threads, ad_cmd = run_wavebuoy_sweep(
            binary, adaptive_grid, args.threads, work, scheme="adaptive")
    if len(wb_power) != len(cases):
        sys.exit(f"wavebuoy wrote {len(wb_power)} rows, expected {len(cases)}")
    print(f"  wavebuoy sweep rk4: {wb_wall:.2f} s on {wb_threads} threads; adaptive: "
          f"{ad_wall:.2f} s for {len(ad_power)} cases")

    # 2. NumPy
    np_cases = cases
    if args.numpy_cases and args.numpy_cases < len(cases):
        np_cases = cases[np.sort(rng.choice(len(cases), args.numpy_cases, replace=False))]
    np_wall, np_power = run_numpy(np_cases, args.chunk)
    print(f"  NumPy rk4: {np_wall:.2f} s for {len(np_cases)} cases")

    # 3. SciPy, at wavebuoy's adaptive tolerances (timed), then tight (accuracy only)
    sc_cases = cases[np.sort(rng.choice(len(cases), min(n_scipy, len(cases)), replace=False))]
    sc_power, sc_events = [], []
    t0 = time.perf_counter()
    for inertia, gear, threshold in sc_cases:
        p, ev = scipy_case(float(inertia), float(gear), float(threshold))
        sc_power.append(p)
        sc_events.append(ev)
    sc_wall = time.perf_counter() - t0
    print(f"  SciPy solve_ivp: {sc_wall:.2f} s for {len(sc_cases)} cases "
          f"(mean {np.mean(sc_events):.0f} switching events per case)")
    sc_tight = [scipy_case(float(a), float(b), float(c), rtol=TIGHT[0], atol=TIGHT[1])[0]
                for a, b, c in sc_cases]
    wb_ad = [wavebuoy_adaptive(binary, float(a), float(b), float(c)) for a, b, c in sc_cases]
    wb_ad_tight = [wavebuoy_adaptive(binary, float(a), float(b), float(c), *TIGHT)
                   for a, b, c in sc_cases]
    load_after = os.getloadavg()

    # Table
    wb_per = wb_wall / len(cases)
    rows = [
        ("wavebuoy sweep, rk4", len(cases), wb_threads, wb_wall),
        ("NumPy vectorised rk4", len(np_cases), 1, np_wall),
        ("wavebuoy sweep, adaptive", len(ad_power), ad_threads, ad_wall),
        ("SciPy solve_ivp RK45 + events", len(sc_cases), 1, sc_wall),
    ]
    print()
    header = (f"{'method':<30} {'cases':>7} {'thr':>4} {'wall':>10} {'per case':>10} "
              f"{'full grid':>10} {'vs wavebuoy':>12}")
    print(header)
    print("-" * len(header))
    table = []
    for name, n, thr, wall in rows:
        per = wall / n
        extrap = per * n_full
        ratio = per / wb_per
        print(f"{name:<30} {n:>7} {thr:>4} {fmt_seconds(wall):>10} {fmt_seconds(per):>10} "
              f"{fmt_seconds(extrap):>10} {ratio:>11.1f}x")
        table.append({"method": name, "cases": n, "threads": thr, "wall_s": wall,
                      "per_case_s": per, "full_grid_s": extrap, "ratio_vs_wavebuoy": ratio})
    print(f"per case = wall / cases; 'vs wavebuoy' = per case / wavebuoy rk4's per case "
          f"({fmt_seconds(wb_per * wb_threads)} per case per thread on {wb_threads} threads); "
          f"NumPy and SciPy use one core")

    # Accuracy
    ref_np = np.array([wb_power[case_key(*c)] for c in np_cases])
    d_np = rel_diff(np_power, ref_np)
    exact = int(np.sum(np_power == ref_np))
    ref_sc = np.array([wb_power[case_key(*c)] for c in sc_cases])
    acc = {
        "numpy_vs_wavebuoy_rk4": summary_of(d_np, exact=exact),
        "scipy_vs_wavebuoy_adaptive": summary_of(rel_diff(sc_power, wb_ad)),
        "scipy_vs_wavebuoy_adaptive_tight": summary_of(rel_diff(sc_tight, wb_ad_tight)),
        "wavebuoy_adaptive_vs_tight": summary_of(rel_diff(wb_ad, wb_ad_tight)),
        "scipy_vs_wavebuoy_rk4": summary_of(rel_diff(sc_power, ref_sc)),
        "wavebuoy_rk4_vs_adaptive_tight": summary_of(rel_diff(ref_sc, wb_ad_tight)),
    }
    print()
    print("accuracy: mean electrical power, relative difference |a - b| / max(|a|, |b|)")
    a = acc["numpy_vs_wavebuoy_rk4"]
    print(f"  NumPy rk4 vs wavebuoy rk4 CSV, {len(np_cases)} cases: max {a['max']:.2e}, "
          f"median {a['median']:.2e}, bit-identical {exact}/{len(np_cases)}")
    if a["max"] > 0.0:
        worst = int(np.argmax(d_np))
        c = np_cases[worst]
        print(f"    worst: I = {c[0]:g}, GR = {c[1]:g}, L = {c[2]:g}: NumPy "
              f"{np_power[worst]!r} W, wavebuoy {ref_np[worst]!r} W")
    labels = [
        ("scipy_vs_wavebuoy_adaptive", "SciPy vs wavebuoy adaptive, rtol 1e-6 atol 1e-8"),
        ("scipy_vs_wavebuoy_adaptive_tight",
         f"SciPy vs wavebuoy adaptive, rtol {TIGHT[0]:g} atol {TIGHT[1]:g}"),
        ("wavebuoy_adaptive_vs_tight", "wavebuoy adaptive 1e-6 vs its tight run"),
        ("scipy_vs_wavebuoy_rk4", "SciPy (1e-6) vs wavebuoy rk4 CSV"),
        ("wavebuoy_rk4_vs_adaptive_tight", "wavebuoy rk4 vs adaptive tight (rk4 error)"),
    ]
    for key, label in labels:
        a = acc[key]
        print(f"  {label:<52} {len(sc_cases):>3} cases: max {a['max']:.2e}, "
              f"median {a['median']:.2e}")
    print()
    print(f"{'I':>5} {'GR':>4} {'L':>4} {'wavebuoy rk4':>14} {'NumPy rk4':>14} "
          f"{'wb adaptive':>12} {'SciPy':>12} {'wb tight':>12} {'SciPy tight':>12}")
    np_lookup = {case_key(*c): p for c, p in zip(np_cases, np_power)}
    sample = []
    for c, p_sc, p_ad, p_sct, p_adt in zip(sc_cases, sc_power, wb_ad, sc_tight, wb_ad_tight):
        k = case_key(*c)
        p_np = np_lookup.get(k, math.nan)
        print(f"{c[0]:>5g} {c[1]:>4g} {c[2]:>4g} {wb_power[k]:>14.8f} {p_np:>14.8f} "
              f"{p_ad:>12.6f} {p_sc:>12.6f} {p_adt:>12.6f} {p_sct:>12.6f}")
        sample.append({"inertia": c[0], "gear_ratio": c[1], "threshold_rpm": c[2],
                       "wavebuoy_rk4_w": wb_power[k], "numpy_rk4_w": p_np,
                       "wavebuoy_adaptive_w": p_ad, "scipy_w": p_sc,
                       "wavebuoy_adaptive_tight_w": p_adt, "scipy_tight_w": p_sct})
    print(f"\nload average before {load_before[0]:.2f}, after {load_after[0]:.2f} "
          f"(1 min; other processes share the {os.cpu_count()} cores)")

    if args.json:
        doc = {
            "wavebuoy": str(binary), "wavebuoy_version": version,
            "commands": {"rk4": wb_cmd, "adaptive": ad_cmd}, "quick": args.quick,
            "grid_cases": len(cases), "full_grid_cases": n_full, "cores": os.cpu_count(),
            "load_average_before": load_before, "load_average_after": load_after,
            "numpy": np.__version__, "numpy_ufuncs": "simd" if SVML_KEPT else "libm",
            "scipy": scipy.__version__, "python": platform.python_version(),
            "tight_tolerances": TIGHT, "table": table, "accuracy": acc, "sample": sample,
        }
        args.json.write_text(json.dumps(doc, indent=2, default=float) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
