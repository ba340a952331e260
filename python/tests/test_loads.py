"""The loads statistics from Python (docs/guide/loads.md): NumPy in and out, and the fits against
scipy.stats itself where it is installed (the conventions MHKiT relies on)."""

import os

import numpy as np
import pytest

import wavebuoy

DATA = os.path.join(os.environ.get("WAVEBUOY_SOURCE_DIR",
                                   os.path.join(os.path.dirname(__file__), "..", "..")),
                    "tests", "data", "loads")


def qoi():
    d = np.loadtxt(os.path.join(DATA, "example_qoi.csv"), delimiter=",", skiprows=1)
    return d[:, 0], d[:, 1]


def test_rainflow_astm_e1049_example():
    r = wavebuoy.rainflow([-2, 1, -3, 5, -1, 3, -4, 4, -2], residue="half")
    totals = {}
    for rng, n in zip(r["range"], r["count"]):
        totals[rng] = totals.get(rng, 0.0) + n
    assert totals == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}
    assert isinstance(r["range"], np.ndarray)


def test_sine_gives_one_cycle_of_twice_the_amplitude_per_period():
    x = 2.5 * np.sin(2 * np.pi * np.arange(0, 20 * 40 + 1) / 40)
    x[-1] = 0.0
    r = wavebuoy.rainflow(x)
    assert r["count"].sum() == 20
    np.testing.assert_allclose(r["range"], 5.0, rtol=1e-12)
    del_ = wavebuoy.damage_equivalent_load(x, 3, bins=100, data_length=800.0)
    # all ranges equal: numpy's histogram puts them in the bin of midpoint 2a + 0.005
    assert del_ == pytest.approx((5.0 + 0.005) * (20 / 800.0) ** (1 / 3), rel=1e-9)
    assert wavebuoy.miner_damage(r, 3.0, 1e6) == pytest.approx(20 * 125.0 / 1e6)


def test_short_term_extreme_arrays_and_methods():
    t, x = qoi()
    for method in ("peaks_weibull", "peaks_weibull_tail_fit", "peaks_over_threshold",
                   "block_maxima_gev", "block_maxima_gumbel"):
        e = wavebuoy.short_term_extreme(t, x, method, 1800.0)
        assert e.method == method
        q = np.array([0.1, 0.5, 0.9])
        np.testing.assert_allclose(e.cdf(e.ppf(q)), q, rtol=1e-9)
        assert isinstance(e.cdf(1.5), float)
        assert e.ppf(0.01) < e.most_probable_maximum() < e.ppf(0.99)
    lt = wavebuoy.long_term_extreme([e, e], [1.0, 3.0])
    np.testing.assert_allclose(lt.weights, [0.25, 0.75])
    assert lt.cdf(e.ppf(0.3)) == pytest.approx(0.3)
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.short_term_extreme(t, x, "weibull", 1800.0)


def test_environmental_contour_and_samples():
    import gzip
    with gzip.open(os.path.join(DATA, "ndbc46022_hm0_te_hourly.csv.gz"), "rt") as f:
        d = np.genfromtxt(f, delimiter=",", skip_header=1, usecols=(1, 2))
    d = d[d[:, 0] < 20]
    c = wavebuoy.environmental_contour(d[:, 0], d[:, 1])
    assert c["hm0_m"].shape == (1000,) and c["te_s"].shape == (1000,)
    assert c["parameters"]["bins"] == 644
    h, te = wavebuoy.sample_contour(c, 10)
    assert h.shape == (10,) and (h > 0).all() and (te > 0).all()
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.environmental_contour([1.0, 2.0], [5.0, 6.0])


# ---- against scipy.stats (the fits MHKiT calls), where scipy is installed ----

def test_fits_match_scipy():
    stats = pytest.importorskip("scipy.stats")
    t, x = qoi()
    # GEV and Gumbel of the 600 s block maxima
    nb = int(t[-1] / 600.0)
    bm = np.array([x[(t >= i * 600.0) & (t < (i + 1) * 600.0)].max() for i in range(nb)])
    gev = wavebuoy.short_term_extreme(t, x, "block_maxima_gev", 600.0).parameters
    c, loc, scale = stats.genextreme.fit(bm)
    np.testing.assert_allclose([gev["c"], gev["loc"], gev["scale"]], [c, loc, scale], rtol=1e-6)
    gum = wavebuoy.short_term_extreme(t, x, "block_maxima_gumbel", 600.0).parameters
    np.testing.assert_allclose([gum["loc"], gum["scale"]], stats.gumbel_r.fit(bm), rtol=1e-9)
    # Weibull of the global peaks, and the short-term cdf F^n
    _, peaks = wavebuoy.global_peaks(t, x)
    w = wavebuoy.short_term_extreme(t, x, "peaks_weibull", 1800.0)
    a, cw, lw, sw = stats.exponweib.fit(peaks, f0=1, floc=0)
    np.testing.assert_allclose([w.parameters["c"], w.parameters["scale"]], [cw, sw], rtol=1e-6)
    n = len(peaks) * 1800.0 / (t[-1] - t[0])
    xs = np.array([1.0, 1.5, 2.0])
    np.testing.assert_allclose(w.cdf(xs), stats.exponweib(a=1, c=cw, loc=0, scale=sw).cdf(xs) ** n,
                               rtol=1e-6)
    # generalized Pareto of the peaks over mean + 1.4 std
    pot = wavebuoy.short_term_extreme(t, x, "peaks_over_threshold", 1800.0).parameters
    thr = peaks.mean() + 1.4 * peaks.std()
    assert pot["threshold"] == pytest.approx(thr, rel=1e-12)
    cp, _, sp = stats.genpareto.fit(np.sort(peaks)[np.sort(peaks) > thr] - thr, floc=0.0)
    np.testing.assert_allclose([pot["c"], pot["scale"]], [cp, sp], rtol=1e-6)


def test_pca_contour_matches_a_numpy_scipy_reimplementation():
    stats = pytest.importorskip("scipy.stats")
    optimize = pytest.importorskip("scipy.optimize")
    import gzip
    with gzip.open(os.path.join(DATA, "ndbc46022_hm0_te_hourly.csv.gz"), "rt") as f:
        d = np.genfromtxt(f, delimiter=",", skip_header=1, usecols=(1, 2))
    d = d[d[:, 0] < 20]
    x1, x2 = d[:, 0], d[:, 1]
    # MHKiT's steps with numpy's SVD for sklearn's PCA
    _, _, vt = np.linalg.svd(np.column_stack((x1 - x1.mean(), x2 - x2.mean())), full_matrices=False)
    pa = abs(vt)
    pa[1, 1] = -pa[1, 1]
    comp = np.column_stack((x1, x2)) @ pa
    shift = abs(comp[:, 1].min()) + 0.1
    order = comp[:, 0].argsort(kind="stable")
    s1, s2 = comp[order, 0], comp[order, 1] + shift
    mu, _, sc = stats.invgauss.fit(s1, floc=0)
    nm = len(s1) // 250
    b1 = np.split(s1[:nm * 250], nm) + [s1[nm * 250:]]
    b2 = np.split(s2[:nm * 250], nm) + [s2[nm * 250:]]
    m1 = np.array([b.mean() for b in b1])
    m2 = np.array([b.mean() for b in b2])
    sd = np.array([b.std() for b in b2])
    lr = stats.linregress(m1, m2)
    sig = optimize.minimize(lambda p: np.mean((np.polyval(p, m1) - sd) ** 2), x0=0.1 * np.ones(3),
                            method="SLSQP",
                            constraints=({"type": "ineq", "fun": lambda p: p[2]},
                                         {"type": "ineq",
                                          "fun": lambda p: p[2] - p[1] ** 2 / (4 * p[0])})).x
    p = 1 / (100 / (3600 / (3600 * 24 * 365)))
    r = stats.norm.ppf(1 - p)
    th = np.linspace(0, 2 * np.pi, 1000)
    c1 = stats.invgauss.ppf(stats.norm.cdf(r * np.cos(th)), mu=mu, loc=0, scale=sc)
    c2 = stats.norm.ppf(stats.norm.cdf(r * np.sin(th)), loc=lr.slope * c1 + lr.intercept,
                        scale=np.polyval(sig, c1))
    den = pa[0, 1] ** 2 + pa[0, 0] ** 2
    h = np.maximum(0, (pa[0, 0] * c1 + pa[0, 1] * (c2 - shift)) / den)
    te = (pa[0, 1] * c1 - pa[0, 0] * (c2 - shift)) / den
    c = wavebuoy.environmental_contour(x1, x2)
    # scipy's SLSQP stops at ftol 1e-6 (its sigma polynomial differs from the exact constrained
    # optimum in the 5th digit): the contours agree to 1e-3, the Te to 1e-5
    np.testing.assert_allclose(c["hm0_m"], h, rtol=1e-3, atol=1e-5)
    np.testing.assert_allclose(c["te_s"], te, rtol=1e-5)
    np.testing.assert_allclose(c["parameters"]["invgauss_scale"], sc, rtol=1e-10)
    np.testing.assert_allclose(c["parameters"]["shift"], shift, rtol=1e-12)


def test_iform_contour_matches_a_numpy_scipy_reimplementation():
    stats = pytest.importorskip("scipy.stats")
    import gzip
    with gzip.open(os.path.join(DATA, "ndbc46022_hm0_te_hourly.csv.gz"), "rt") as f:
        d = np.genfromtxt(f, delimiter=",", skip_header=1, usecols=(1, 2))
    d = d[d[:, 0] < 20]
    o = d[:, 0].argsort(kind="stable")
    s1, s2 = d[o, 0], d[o, 1]
    # MHKiT's _copula_parameters (min_bin_count 40, first bin to 1 m, then 0.25 m)
    top = 1.0
    ind = [int((s1 <= top).sum())]
    while ind[0] == 0 or ind[0] < 40:
        top += 0.25
        ind = [int((s1 <= top).sum())]
    i = 0
    while True:
        i += 1
        ind.append(int((s1 <= top + 0.25 * i).sum()))
        if ind[i] - ind[i - 1] < 40:
            break
    _, cw, _, sw = stats.exponweib.fit(s1, floc=0, fa=1)
    num = len(ind)
    cond = [stats.norm.fit(np.log(s2[:ind[0]])), stats.norm.fit(np.log(s2[:ind[1]]))]
    hss = [s1[:ind[0] - 1].mean(), s1[:ind[1] - 1].mean()]
    for k in range(2, num):
        cond.append(stats.norm.fit(np.log(s2[ind[k - 2]:ind[k]])))
        hss.append(s1[ind[k - 2]:ind[k]].mean())
    cond.append(stats.norm.fit(np.log(s2[ind[num - 2]:])))
    hss.append(s1[ind[num - 2]:].mean())
    cond, hss = np.array(cond), np.array(hss)
    mc = np.linalg.lstsq(np.column_stack([hss ** k for k in range(4)]), cond[:, 0], rcond=None)[0]
    sc = np.linalg.lstsq(np.column_stack([hss ** k for k in range(3)]), cond[:, 1], rcond=None)[0]
    p = 1 / (100 / (3600 / (3600 * 24 * 365)))
    r = stats.norm.ppf(1 - p)
    th = np.linspace(0, 2 * np.pi, 1000)
    h = stats.exponweib.ppf(stats.norm.cdf(r * np.cos(th)), 1, cw, loc=0, scale=sw)
    lam = mc[0] + mc[1] * h + mc[2] * h ** 2 + mc[3] * h ** 3
    sig = sc[0] + sc[1] * h + sc[2] * h ** 2
    te = stats.lognorm.ppf(stats.norm.cdf(r * np.sin(th)), s=sig, loc=0, scale=np.exp(lam))
    c = wavebuoy.environmental_contour(d[:, 0], d[:, 1], method="iform")
    assert c["parameters"]["weibull_c"] == pytest.approx(cw, rel=1e-12)
    np.testing.assert_allclose(c["hm0_m"], h, rtol=1e-10)
    np.testing.assert_allclose(c["te_s"], te, rtol=1e-10)
