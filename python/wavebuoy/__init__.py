"""wavebuoy: a wave-power buoy with a mechanical power take-off, from Python.

The package is a thin layer over wavebuoy's C++ library (the compiled module ``wavebuoy._core``):
every run goes through the same code as the ``wavebuoy`` command-line program, so the numbers are
identical to ``wavebuoy simulate --json`` for the same configuration.

Quick start::

    import wavebuoy
    r = wavebuoy.simulate()                       # the paper's Table 1, 60 s
    r.summary["mean_electrical_power_w"]          # 582.11...
    r.timeseries["rpm"]                           # NumPy array on the output grid
    r = wavebuoy.simulate("case.toml", pto__gear_ratio=2.2, control__threshold_rpm=190)
    s = wavebuoy.sweep(["pto.inertia=0.05:0.5:0.05"])
    s.to_pandas()

Configurations (the ``config`` argument of every function):

* ``None``: the defaults (the paper's Table 1);
* a path (``str`` or ``os.PathLike``) to a TOML file, as ``wavebuoy simulate --config``;
* TOML text: a ``str`` that contains a newline, ``=`` or ``[`` is read as TOML, not as a path;
* a nested ``dict`` ``{"pto": {"inertia": 0.2}}`` (dotted top-level keys ``{"pto.inertia": 0.2}``
  are accepted too).

Overrides, applied after ``config`` in the order given (as ``--set``): keyword arguments with the
section and key joined by a double underscore (``pto__inertia=0.2``), and/or a dict with dotted
keys as the ``overrides`` argument (``overrides={"pto.inertia": 0.2}``); the dict is applied
first, then the keywords.

Errors: a bad configuration raises :class:`ConfigError`, a subclass of ``ValueError``, whose
message is the command-line program's (with file:line:column for files) and whose ``key``
attribute names the key; a failed integration raises :class:`NumericalError` (a
``RuntimeError``, attribute ``time``); a file that cannot be read or written raises ``OSError``.

The GIL is released while the model runs, so runs in a ``ThreadPoolExecutor`` use all cores.
"""

import os

import numpy as np

from . import _core
from ._core import ConfigError, Measurement, NumericalError

__version__ = _core.__version__

__all__ = [
    "report",
    "automatic_threshold",
    "damage_equivalent_load",
    "environmental_contour",
    "global_peaks",
    "long_term_extreme",
    "miner_damage",
    "rainflow",
    "sample_contour",
    "short_term_extreme",
    "ConfigError",
    "Measurement",
    "NumericalError",
    "PowerMatrix",
    "Result",
    "SweepResult",
    "bench",
    "calibrate",
    "configure",
    "hull",
    "matrix",
    "optimize",
    "pareto",
    "plot",
    "schema",
    "study_controls",
    "simulate",
    "site_loads",
    "survival",
    "sweep",
    "unit_of",
    "validate",
    "__version__",
]

# Time-series columns in the order of the CLI's CSV (power is the CSV's p_e).
TIMESERIES_COLUMNS = ("t", "eta", "z", "zdot", "omega", "rpm", "tension", "power", "mode", "load")
_MODE_NAMES = np.array(_core.mode_names())


def _is_toml_text(text):
    """Whether a config string is TOML text rather than a file path."""
    return "\n" in text or "=" in text or "[" in text


def _source(config):
    """The configuration layer of a call as _core.layered_builder takes it: None or (form, value,
    origin)."""
    if config is None:
        return None
    if isinstance(config, dict):
        return ("dict", config, "config dict")
    if isinstance(config, os.PathLike):
        return ("file", os.fspath(config), "")
    if isinstance(config, str):
        if _is_toml_text(config):
            return ("toml", config, "<toml string>")
        return ("file", config, "")
    raise TypeError(
        "config must be None, a TOML path, a TOML string or a dict, not " + type(config).__name__
    )


def _builder(config, overrides, kwargs, base_overrides=()):
    """The layered ConfigBuilder of a call (the library's layering): base, config, overrides dict,
    then keywords, each located in messages as the caller wrote it."""
    settings = []
    if overrides is not None:
        if not isinstance(overrides, dict):
            # Raised in its turn, after the errors of the configuration.
            settings.append(TypeError("overrides must be a dict {'section.key': value}"))
        else:
            for key, value in overrides.items():
                settings.append((key, value, "overrides[{!r}]={!r}".format(key, value)))
    for name, value in kwargs.items():
        settings.append((name.replace("__", ".", 1), value, "{}={!r}".format(name, value)))
    base = [(assignment, "--set " + assignment) for assignment in base_overrides]
    return _core.layered_builder(base, _source(config), settings)


def _build(config, overrides, kwargs, base_overrides=()):
    """The validated _core.Config of a call."""
    return _builder(config, overrides, kwargs, base_overrides).build()


def _timeseries(raw):
    """The time-series dict of _core in CSV column order (without mode_code)."""
    if raw is None:
        return None
    return {name: raw[name] for name in TIMESERIES_COLUMNS}


class Result:
    """One run: ``summary`` (dict) and ``timeseries`` (dict of NumPy arrays, or None).

    ``summary`` is exactly the object ``wavebuoy simulate --json`` prints (``bench --json`` for
    :func:`bench`), including ``config``, the complete effective configuration. ``timeseries``
    holds the arrays t, eta, z, zdot, omega, rpm, tension, power (electrical, W), mode (names:
    stuck, free, coupled, sliding) and load (load fraction c) on the uniform grid of
    ``sim.output_dt`` (default ``sim.dt``); they are also attributes (``result.rpm``).
    """

    def __init__(self, summary, timeseries, kind="simulate"):
        self.summary = summary
        self.timeseries = timeseries
        self.kind = kind

    @property
    def config(self):
        """The effective configuration as a nested dict (``summary['config']``)."""
        return self.summary["config"]

    def __getattr__(self, name):
        series = self.__dict__.get("timeseries")
        if series is not None and name in series:
            return series[name]
        raise AttributeError(name)

    def to_pandas(self):
        """The time series as a pandas DataFrame (one column per array; needs pandas)."""
        import pandas as pd

        if self.timeseries is None:
            raise ValueError("this run recorded no time series (timeseries=False)")
        return pd.DataFrame(self.timeseries)

    def __repr__(self):
        return "<wavebuoy.Result {}: mean electrical power {:.6g} W, {} samples>".format(
            self.kind,
            self.summary["mean_electrical_power_w"],
            0 if self.timeseries is None else len(self.timeseries["t"]),
        )


class SweepResult:
    """A sweep: ``columns`` (dict of NumPy arrays: the varied keys, then the summary columns).

    Rows are in grid order (the last varied key fastest), exactly the rows of the CSV of
    ``wavebuoy sweep``. ``keys`` are the varied keys, ``names`` all column names, ``report`` the
    run's record (cases, computed, wall_s, already_complete, manifest, out).
    """

    def __init__(self, raw):
        self.keys = list(raw["keys"])
        self.names = list(raw["names"])
        self.columns = dict(raw["columns"])
        self.report = {
            k: raw[k]
            for k in ("cases", "computed", "wall_s", "already_complete", "manifest", "out")
        }

    def __len__(self):
        return len(self.columns[self.names[0]]) if self.names else 0

    def __getitem__(self, name):
        return self.columns[name]

    def to_pandas(self):
        """The rows as a pandas DataFrame, columns in CSV order (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({name: self.columns[name] for name in self.names})

    def __repr__(self):
        return "<wavebuoy.SweepResult {} rows over {}>".format(len(self), ", ".join(self.keys))


def configure(config=None, overrides=None, **kwargs):
    """The effective, validated configuration as a nested dict (``wavebuoy config``).

    Takes ``config`` and overrides as :func:`simulate`; raises :class:`ConfigError` as the CLI.
    """
    return _build(config, overrides, kwargs).to_dict()


def simulate(config=None, overrides=None, *, timeseries=True, controller=None, **kwargs):
    """Run one case, as ``wavebuoy simulate``; returns a :class:`Result`.

    ``config``: None (Table 1), a TOML path, TOML text or a nested dict; ``overrides``: a dict
    with dotted keys; keyword arguments ``section__key=value`` override single keys (see the
    package docstring). ``timeseries=False`` skips recording the time series.

    ``controller``: a user-defined controller of the linear PTO (docs/model.md §17.3), a callable
    ``controller(m) -> force`` called every ``control.dt`` (0: ``sim.dt``) with a
    :class:`Measurement` (``m.t``, ``m.z``, ``m.z_eq``, ``m.zdot``, ``m.eta``,
    ``m.excitation_force``, ``m.radiation_force``, ``m.pto_force``, ``m.tick``); the PTO force it
    returns [N] is held until the next call (the force on the buoy is minus it). Needs
    ``pto.type = "linear"`` with ``pto.damping = pto.stiffness = 0``. An exception it raises ends
    the run and is raised here.

    The GIL is released during the run. Raises :class:`ConfigError` (a ValueError) for bad
    input, :class:`NumericalError` if the integration fails, OSError for unreadable files.

    >>> wavebuoy.simulate(pto__inertia=0.2, sim__scheme="rk4").summary["mean_rpm"]
    """
    cfg = _build(config, overrides, kwargs)
    summary, series = _core.simulate(cfg, timeseries, controller)
    return Result(summary, _timeseries(series), "simulate")


def hull(config=None, overrides=None, *, draft=None, panels=2000, stl=None, gdf=None, nemoh=None,
         stl_ascii=False, **kwargs):
    """The configured hull at its draft, as ``wavebuoy hull --json`` (a dict: volume, waterplane,
    centre of buoyancy, equilibrium, C33, natural periods; with ``hydro.bem_file`` its A_inf and
    the body check), docs/model.md §18.6.

    ``draft``: the keel's depth [m] (default: the equilibrium of the mass with T0, or
    ``buoy.draft``). ``stl``, ``gdf``, ``nemoh``: paths to write the wetted surface to, with about
    ``panels`` panels (binary STL unless ``stl_ascii``); the dict's ``mesh`` then gives the mesh's
    panel count, volume and waterplane. Configuration arguments as :func:`simulate`.

    >>> wavebuoy.hull()["equilibrium"]["draft_m"]      # the paper's buoy: 0.4347 m = 0.87 R
    """
    cfg = _build(config, overrides, kwargs)
    return _core.hull(cfg, draft, panels, stl, gdf, nemoh, stl_ascii)


def bench(config=None, overrides=None, *, timeseries=True, tension_input=None, **kwargs):
    """Run the prototype bench (docs/model.md §7), as ``wavebuoy bench``; returns a :class:`Result`.

    The platform is set by ``bench__amplitude``, ``bench__frequency``, ``bench__rectifier`` and
    ``control__policy`` (the CLI's shortcuts); ``tension_input`` is a CSV path with columns t,
    tension that drives the shaft instead (``--tension-input``). ``summary`` equals
    ``wavebuoy bench --json``. GIL released during the run; errors as :func:`simulate`.
    """
    builder = _builder(config, overrides, kwargs)
    summary, series = _core.bench(
        builder, timeseries, None if tension_input is None else os.fspath(tension_input)
    )
    return Result(summary, _timeseries(series), "bench")


def _axis_spec(key, values):
    """A --vary spec from a dict item: 'key=lo:hi:step' text or a sequence of values."""
    if isinstance(values, str):
        return "{}={}".format(key, values)
    return "{}={}".format(key, ",".join(repr(float(v)) for v in values))


def sweep(vary, config=None, overrides=None, *, threads=0, out=None, resume=False, **kwargs):
    """Evaluate a full N-D grid, as ``wavebuoy sweep``; returns a :class:`SweepResult`.

    ``vary``: a list of ``"key=LO:HI:STEP"`` or ``"key=v1,v2,..."`` specs (one per axis), or a
    dict ``{"pto.inertia": [0.1, 0.2], "pto.gear_ratio": "1:3:0.5"}``. ``threads``: worker
    threads (0 = all cores). ``out``: also keep the CSV (+ ``.json`` manifest) there, resumable
    with ``resume=True`` after an interruption; by default the sweep runs in a temporary folder.
    Ctrl-C stops between cases (KeyboardInterrupt). Rows are identical for any thread count.
    """
    if isinstance(vary, str):
        vary = [vary]
    elif isinstance(vary, dict):
        vary = [_axis_spec(k, v) for k, v in vary.items()]
    cfg = _build(config, overrides, kwargs)
    raw = _core.sweep(cfg, list(vary), _whole("threads", threads, 0, _U32),
                      None if out is None else os.fspath(out),
                      bool(resume))
    return SweepResult(raw)


def study_controls(out_dir, config=None, overrides=None, *, bem=None, threads=0, quick=False,
                   **kwargs):
    """WEC-Sim's Controls suite on the OES Task 10 sphere, as ``wavebuoy study controls``.

    Runs the passive sweep, the reactive grid, latching, declutching, and in a JONSWAP sea
    (Hs 2.5 m, Tp 8 s) passive, reactive and MPC, each case a sweep whose CSV is kept in
    ``out_dir`` (resumable: a rerun continues or does nothing), with ``table.md`` and
    ``study.json``. ``bem``: the sphere's BEM database (default: the built-in WAMIT
    ``sphere.out``, written into ``out_dir``). ``config``, ``overrides`` and keywords change the
    sphere's case as ``--config`` / ``--set`` do. ``quick``: fewer points, shorter runs (a check,
    not the suite). Returns the study as a dict (``cases``, ``conjugate_gains_*``, ``threads``,
    ...) with its Markdown ``table``. The figures are the command's (gnuplot) or
    :mod:`wavebuoy.plot`'s business.
    """
    out_dir = os.fspath(out_dir)
    builtin = bem is None
    path = os.path.join(out_dir, "sphere.out") if builtin else os.fspath(bem)
    cfg = _build(config, overrides, kwargs, _core.controls_base_settings(path))
    return _core.study_controls(cfg, out_dir, builtin, _whole("threads", threads, 0, _U32),
                                bool(quick))


def calibrate(config=None, overrides=None, *, experiments=None,
              fit="transmission,generator.power_constant", use=None, **kwargs):
    """Fit prototype parameters to bench measurements, as ``wavebuoy calibrate --json``.

    The configuration starts from the prototype set-up (as the CLI), then ``config`` and the
    overrides. ``experiments``: CSV path (default: the paper's measurements); ``fit``: the
    parameters (``KEY`` or ``KEY=LO:HI``, comma-separated; ``transmission`` is G = n GR / r);
    ``use``: names of the experiments to fit (list or comma-separated str). Returns the dict of
    ``calibrate --json``. GIL released during the fit.
    """
    if isinstance(use, str):
        use = use.split(",")
    cfg = _build(config, overrides, kwargs, _core.prototype_overrides())
    return _core.calibrate(
        cfg, None if experiments is None else os.fspath(experiments), fit,
        None if use is None else list(use),
    )


def validate(config=None, overrides=None, *, experiments=None, **kwargs):
    """Calibrate on the first experiment and predict the others, as ``wavebuoy validate --json``.

    The configuration starts from the prototype set-up, as :func:`calibrate`; ``experiments``: CSV
    path (default: the paper's measurements, calibrated on the 10 cm / I = 0.10 one). Returns the
    dict: calibrated_on, calibration, experiments (predicted, measured, errors in %), ratios.
    """
    cfg = _build(config, overrides, kwargs, _core.prototype_overrides())
    return _core.validate(cfg, None if experiments is None else os.fspath(experiments))


def _whole(name, value, low, high):
    """``value`` as an int in [low, high] for an option of the C++ core; a ConfigError naming the
    option otherwise (an int like 10**400 was a pybind11 cast error)."""
    try:
        number = int(value)
        whole = number == value
    except (TypeError, ValueError, OverflowError):
        whole = False
    if not whole or not low <= number <= high:
        error = ConfigError("{}={!r}: expected a whole number in [{}, {}]".format(
            name, value, low, high))
        error.key, error.location, error.message = name, "{}={!r}".format(name, value), str(error)
        raise error
    return number


_U32 = 2**32 - 1
_I32 = 2**31 - 1
_U64 = 2**64 - 1


def _list(value):
    """A str as a one-item list, any other iterable as a list."""
    if value is None:
        return []
    return [value] if isinstance(value, str) else list(value)


def optimize(params, config=None, overrides=None, *, objective="mean_power", constraints=(),
             method="nlopt", global_method="direct-l", local_method="auto", max_evaluations=500,
             global_share=0.8, seed=1, threads=0, history=None, ndbc=None, period=None,
             aep_seeds=None, aep_duration=None, survival_points=None, survival_seeds=None,
             survival_duration=None, return_period=None, fatigue_duration=None, fatigue_m=None,
             **kwargs):
    """Find the best design, as ``wavebuoy optimize --json``; returns that dict.

    ``params``: design variables ``"KEY=LO:HI"`` or ``"KEY=LO:HI:STEP"`` (the grid method needs
    STEP), a str or a list. ``objective``: ``"mean_power"`` or ``"max:KEY"`` / ``"min:KEY"``;
    ``constraints``: e.g. ``["peak_tension<=3000"]``. ``method``: ``"grid"`` or ``"nlopt"``
    (``global_method`` direct-l/crs2/none, then ``local_method`` auto/bobyqa/neldermead/cobyla/
    none, within ``max_evaluations`` runs). ``history``: also write every evaluated design to this
    CSV. The result has best (key -> value), objective, feasible, summary, evaluations, stages.
    GIL released during the search.

    ``objective="aep"``: the annual energy at a measured site, as ``wavebuoy optimize --objective
    aep --ndbc FILE --json``: ``ndbc`` is the site's NDBC stdmet file, ``period`` ``"apd"``
    (default) or ``"dpd"`` gives Te, ``aep_seeds`` (default 1) and ``aep_duration`` (default
    1200 s) are the seeds and seconds per sea state. The search starts from the same parameters
    optimized for the configured regular wave; the dict adds ``site``, ``regular_wave_optimum``
    (best, mean_electrical_power_w, annual_energy_kwh), ``gain_over_regular_wave_optimum_pct``
    and ``convergence`` (the best annual energy after 80 % of the evaluations and the gain of the
    last 20 %: evaluations, at_evaluation, best_at_kwh, last_20pct_gain_kwh, last_20pct_gain_pct).
    Constraints may also name annual_energy_kwh, aep_mean_power_w, aep_capture_width_ratio and
    the design loads tension_50yr_n, torque_50yr_nm, del_tension_n, del_torque_nm (each a study
    per design: ``survival_points`` (8), ``survival_seeds`` (2), ``survival_duration`` (1800 s),
    ``return_period`` (50 years); ``fatigue_duration`` (600 s), ``fatigue_m`` (4)).

    ``objective`` naming one of those site outputs (e.g. ``"tension_50yr_n"``, minimised when
    bare, or ``"max:annual_energy_kwh"``), with ``ndbc``: as ``wavebuoy optimize --objective
    OUTPUT --ndbc FILE --json``, the search over the site problem itself (no regular-wave start);
    the dict adds ``site``.
    """
    cfg = _build(config, overrides, kwargs)
    options = _core.OptimizeOptions()
    options.method = method
    options.global_method = global_method
    options.local_method = local_method
    options.max_evaluations = _whole("max_evaluations", max_evaluations, 0, _U64)
    options.global_share = float(global_share)
    options.seed = _whole("seed", seed, 0, _U64)
    options.threads = _whole("threads", threads, 0, _U32)
    history = None if history is None else os.fspath(history)
    site = {"ndbc": ndbc, "period": period, "aep_seeds": aep_seeds, "aep_duration": aep_duration,
            "survival_points": survival_points, "survival_seeds": survival_seeds,
            "survival_duration": survival_duration, "return_period": return_period,
            "fatigue_duration": fatigue_duration, "fatigue_m": fatigue_m}
    if objective == "aep":
        return _core.optimize_site(cfg, _list(params), _list(constraints), options,
                                   _site_study(site), history)
    if _names_site_output(objective):
        return _core.optimize_site_output(cfg, _list(params), objective, _list(constraints),
                                          options, _site_study(site), history)
    given = [name for name, value in site.items() if value is not None]
    if given:
        raise ValueError("only objective='aep' or a site output takes {}".format(", ".join(given)))
    return _core.optimize(cfg, _list(params), objective, _list(constraints), options, history)


# The outputs of a site problem (site.hpp's site_problem_outputs).
_SITE_OUTPUTS = ("annual_energy_kwh", "aep_mean_power_w", "aep_capture_width_ratio",
                 "tension_50yr_n", "torque_50yr_nm", "del_tension_n", "del_torque_nm")


def _names_site_output(spec):
    name = str(spec).strip()
    if name[:4] in ("max:", "min:"):
        name = name[4:]
    return name in _SITE_OUTPUTS


def _site_study(site):
    """The _core.SiteStudyOptions of optimize's / pareto's site keywords (None: the default)."""
    o = _core.SiteStudyOptions()
    if site.get("ndbc") is not None:
        o.ndbc = os.fspath(site["ndbc"])
    if site.get("period") is not None:
        o.period = site["period"]
    for name in ("aep_seeds", "survival_points", "survival_seeds"):
        if site.get(name) is not None:
            setattr(o, name, _whole(name, site[name], -_I32, _I32))
    for name in ("aep_duration", "survival_duration", "return_period", "fatigue_duration",
                 "fatigue_m"):
        if site.get(name) is not None:
            setattr(o, name, float(site[name]))
    return o


def pareto(params, config=None, overrides=None, *, objectives=None, constraints=(), population=48,
           generations=40, seed=1, threads=0, out=None, ndbc=None, period=None, aep_seeds=None,
           aep_duration=None, survival_points=None, survival_seeds=None, survival_duration=None,
           return_period=None, fatigue_duration=None, fatigue_m=None, **kwargs):
    """Pareto front of two outputs (NSGA-II), as ``wavebuoy pareto --json``; returns that dict.

    ``params`` as :func:`optimize`; ``objectives``: two specs, default
    ``["max:mean_power", "min:peak_tension"]``; ``constraints`` keep infeasible designs off the
    front; ``out``: also write the front to this CSV. The front is the same for any ``threads``.

    With ``ndbc`` (the site's NDBC stdmet file), the objectives and constraints may name the site
    outputs of :func:`optimize` (e.g. ``["annual_energy_kwh", "tension_50yr_n"]``; a bare design
    load is minimised), with the same site keywords; the dict adds ``site``.
    """
    site = {"ndbc": ndbc, "period": period, "aep_seeds": aep_seeds, "aep_duration": aep_duration,
            "survival_points": survival_points, "survival_seeds": survival_seeds,
            "survival_duration": survival_duration, "return_period": return_period,
            "fatigue_duration": fatigue_duration, "fatigue_m": fatigue_m}
    at_site = any(v is not None for v in site.values()) or any(
        _names_site_output(o) for o in _list(objectives))
    cfg = _build(config, overrides, kwargs)
    options = _core.ParetoOptions()
    options.population = _whole("population", population, 0, _U64)
    options.generations = _whole("generations", generations, 0, _U64)
    options.seed = _whole("seed", seed, 0, _U64)
    options.threads = _whole("threads", threads, 0, _U32)
    return _core.pareto(cfg, _list(params), _list(objectives), _list(constraints), options,
                        None if out is None else os.fspath(out),
                        _site_study(site) if at_site else None)


# The defaults of a matrix run, as the CLI's `wavebuoy matrix` (apps/wavebuoy/cmd_matrix.cpp).
_MATRIX_BASE = ("sim.scheme=rk4", "sim.duration=1200.0")


class PowerMatrix:
    """A power matrix: mean electrical power per Hm0 x Te sea state over random-phase seeds.

    ``hs``, ``te``: the bin centres (NumPy); ``power``, ``spread`` (standard deviation over the
    seeds), ``flux`` (energy flux J, W/m) and ``capture`` (capture width P / J, m): arrays of
    shape (len(hs), len(te)); ``json``: the library's ``power_matrix_json``; ``csv``: the long CSV
    of ``wavebuoy matrix``; ``report``: runs, computed, wall_s, threads.
    """

    def __init__(self, raw):
        self.hs = np.asarray(raw["hs"])
        self.te = np.asarray(raw["te"])
        self.seeds = raw["seeds"]
        self.width = raw["width"]
        self.power = raw["power"]
        self.spread = raw["spread"]
        self.flux = raw["flux"]
        self.capture = raw["capture"]
        self.json = raw["json"]
        self.csv = raw["csv"]
        self.report = {k: raw[k] for k in ("runs", "computed", "wall_s", "threads")}

    def to_pandas(self):
        """The mean power as a DataFrame: index Hm0 [m], columns Te [s] (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.power, index=pd.Index(self.hs, name="hs_m"),
                            columns=pd.Index(self.te, name="te_s"))

    def __repr__(self):
        return "<wavebuoy.PowerMatrix {} x {} sea states, {} seed(s)>".format(
            len(self.hs), len(self.te), self.seeds)


def matrix(config=None, overrides=None, *, hs="0.25:3.75:0.5", te="3.5:12.5:1", seeds=3,
           duration=None, threads=0, runs_out=None, resume=False, **kwargs):
    """Power matrix over significant wave height x energy period; returns a :class:`PowerMatrix`.

    ``hs``, ``te``: bin centres as ``"LO:HI:STEP"`` or ``"v1,v2,..."`` text, or a sequence;
    ``seeds``: random-phase realisations per bin; ``duration``: seconds per run (default: the
    configuration's ``sim.duration``). As ``wavebuoy matrix``, the configuration starts from the
    paper's RK4 over 20 minutes (``sim.scheme = "rk4"``, ``sim.duration = 1200``) before
    ``config`` and the overrides. The runs go through the library's sweep (all cores;
    ``runs_out`` keeps the per-run CSV, resumable with ``resume=True``). GIL released.
    """
    builder = _builder(config, overrides, kwargs, _MATRIX_BASE)
    cfg = builder.build()
    # A wave.type the matrix would replace (a given regular wave, a spectrum, a record) is refused.
    _core.check_matrix_sea(cfg, builder.location_of("wave.type"))
    if duration is None:
        duration = cfg.to_dict()["sim"]["duration"]

    def spec(values):
        """A bin list as --hs/--te text."""
        return values if isinstance(values, str) else ",".join(repr(float(v)) for v in values)

    raw = _core.matrix(cfg, spec(hs), spec(te), _whole("seeds", seeds, -_I32, _I32),
                       float(duration), _whole("threads", threads, 0, _U32),
                       None if runs_out is None else os.fspath(runs_out), bool(resume))
    return PowerMatrix(raw)


_SURVIVAL_BASE = ("sim.scheme=rk4", "sim.duration=10800.0")
_SITE_LOADS_BASE = ("sim.scheme=rk4", "sim.duration=1200.0")
_RESPONSES = ("tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s")


def _arrays(d, keys):
    """The lists of `d` named by `keys` as NumPy arrays (in place)."""
    for k in keys:
        if k in d and isinstance(d[k], list):
            d[k] = np.asarray(d[k], dtype=float)
    return d


def survival(config=None, overrides=None, *, ndbc=None, contour=None, period="apd",
             method="contour", return_period=50.0, sea_state_duration=3600.0, points=20,
             seeds=10, duration=None, extreme_method="peaks_weibull_tail_fit", quantile=0.0,
             block=600.0, threads=0, runs_out=None, resume=False, **kwargs):
    """Long-term extremes of the chain drive at a site, as ``wavebuoy survival``
    (docs/guide/survival.md); returns its JSON as a dict.

    The site: ``ndbc`` (an NDBC stdmet file) or ``contour=(hm0, te)`` (arrays). ``method``:
    ``"contour"`` or ``"full-sea-state"``. ``duration``: seconds per run (default: the
    configuration's ``sim.duration``; the configuration starts from RK4 over 3 hours). The dict
    has ``design`` (per response: value, point, hm0_m, te_s), ``points`` (per sea state) and, as
    NumPy arrays, ``contour_hm0_m``, ``contour_te_s`` and per response ``points_<response>`` (the
    sea states' design values) with ``points_hm0_m``, ``points_te_s``. GIL released.
    """
    cfg = _builder(config, overrides, kwargs, _SURVIVAL_BASE).build()
    if duration is None:
        duration = cfg.to_dict()["sim"]["duration"]
    hm0 = te = None
    if contour is not None:
        hm0, te = (np.asarray(a, dtype=float).tolist() for a in contour)
    raw = _core.survival(cfg, None if ndbc is None else os.fspath(ndbc), hm0, te, str(period),
                         str(method), float(return_period), float(sea_state_duration),
                         _whole("points", points, -_I32, _I32),
                         _whole("seeds", seeds, -_I32, _I32), float(duration),
                         str(extreme_method), float(quantile), float(block),
                         _whole("threads", threads, 0, _U32),
                         None if runs_out is None else os.fspath(runs_out), bool(resume))
    raw["contour_hm0_m"] = np.asarray(raw["contour"]["hm0_m"], dtype=float)
    raw["contour_te_s"] = np.asarray(raw["contour"]["te_s"], dtype=float)
    raw["points_hm0_m"] = np.asarray([p["hm0_m"] for p in raw["points"]], dtype=float)
    raw["points_te_s"] = np.asarray([p["te_s"] for p in raw["points"]], dtype=float)
    for r in _RESPONSES:
        raw["points_" + r] = np.asarray([p["responses"][r]["value"] for p in raw["points"]],
                                        dtype=float)
    return raw


def site_loads(config=None, overrides=None, *, ndbc, period="apd", m=4.0, life_years=20.0,
               bins=100, sn_k=0.0, sn_reference=None, sn_k_torque=0.0, sn_reference_torque=None,
               seeds=1, duration=None, threads=0, runs_out=None, resume=False, **kwargs):
    """Site fatigue of the chain drive, as ``wavebuoy site-loads`` (docs/guide/survival.md):
    the lifetime 1 Hz DEL of the chain tension and shaft torque and their Miner damage; returns
    its JSON as a dict, the per-bin lists (hm0_m, te_s, frequency, del_tension_n, del_torque_nm)
    as NumPy arrays. ``sn_reference``: a point (S, N) of the S-N curve. GIL released.
    """
    cfg = _builder(config, overrides, kwargs, _SITE_LOADS_BASE).build()
    if duration is None:
        duration = cfg.to_dict()["sim"]["duration"]

    def point(p):
        return None if p is None else (float(p[0]), float(p[1]))

    raw = _core.site_loads(cfg, os.fspath(ndbc), str(period), float(m), float(life_years),
                           _whole("bins", bins, -_I32, _I32), float(sn_k), float(sn_k_torque),
                           point(sn_reference), point(sn_reference_torque),
                           _whole("seeds", seeds, -_I32, _I32), float(duration),
                           _whole("threads", threads, 0, _U32),
                           None if runs_out is None else os.fspath(runs_out), bool(resume))
    return _arrays(raw, ("hm0_m", "te_s", "frequency", "del_tension_n", "del_torque_nm"))


def schema():
    """Every configuration key as a dict: key, kind, unit, doc, choices, min, max."""
    return _core.schema()


def unit_of(key):
    """The unit of a configuration key ("kg m^2", "-" ...), or None for an unknown key."""
    for spec in _core.schema():
        if spec["key"] == key:
            return spec["unit"]
    return None


def report(out, *results, title=None):
    """Write one self-contained HTML report (interactive plots, tables, configuration; it opens
    offline) of a run or a study, as ``wavebuoy report``; returns its kind.

    ``results``: what :func:`simulate` (a :class:`Result`), :func:`sweep` (a
    :class:`SweepResult`), :func:`matrix` (a :class:`PowerMatrix`), :func:`optimize` or
    :func:`pareto` (their dicts) returned, or the paths of files a command wrote (as ``wavebuoy
    report`` takes them: a summary JSON and its time-series CSV, a sweep's CSV, a `study paper`
    folder, ...). ``title`` replaces the page's title. Example::

        wavebuoy.report("table1.html", wavebuoy.simulate())
    """
    items = []
    for r in results:
        if isinstance(r, Result):
            items.append(r.summary)
            if r.timeseries is not None:
                series = dict(r.timeseries)
                series["p_e"] = series.pop("power")
                names = [("p_e" if n == "power" else n) for n in TIMESERIES_COLUMNS]
                items.append(("time series", names, series))
        elif isinstance(r, SweepResult):
            manifest = r.report.get("manifest")
            if not manifest:
                raise ValueError("this sweep has no manifest to report")
            items.append(dict(manifest))
            items.append(("sweep", list(r.names), r.columns))
        elif isinstance(r, PowerMatrix):
            items.append(dict(r.json))
        elif isinstance(r, dict):
            items.append(r)
        elif isinstance(r, (str, os.PathLike)):
            items.append(os.fspath(r))
        else:
            raise TypeError("cannot report a {}".format(type(r).__name__))
    return _core.write_report(os.fspath(out), items, "" if title is None else str(title))


# ---- loads statistics (docs/guide/loads.md, docs/model.md §19): NumPy arrays in and out ----


def environmental_contour(hm0, te, method="pca", return_period=100.0, sea_state_duration=3600.0,
                          points=1000, bin_size=250):
    """The environmental contour of an (Hm0, Te) record, as ``wavebuoy contour``: MHKiT's PCA
    contour (``method="pca"``) or its Rosenblatt I-FORM one (``"iform"``). Returns a dict with
    ``hm0_m`` and ``te_s`` (arrays of ``points``, closed), ``method`` and ``parameters``."""
    return _core.environmental_contour(np.asarray(hm0, dtype=float), np.asarray(te, dtype=float),
                                       method, float(return_period), float(sea_state_duration),
                                       int(points), int(bin_size))


def sample_contour(contour, n):
    """``n`` sea states evenly along a contour (by arc length, axes scaled by their spans, the
    part clipped to Hm0 = 0 left out): arrays ``(hm0_m, te_s)``."""
    return _core.sample_contour(np.asarray(contour["hm0_m"], dtype=float),
                                np.asarray(contour["te_s"], dtype=float), int(n))


def global_peaks(t, x):
    """MHKiT's global peaks (maxima between zero up-crossings): arrays ``(t_peaks, peaks)``."""
    return _core.global_peaks(np.asarray(t, dtype=float), np.asarray(x, dtype=float))


def short_term_extreme(t, x, method, t_short_term, block=0.0, threshold=None):
    """The distribution of the largest value of ``x`` in ``t_short_term`` seconds (MHKiT's
    methods: peaks_weibull, peaks_weibull_tail_fit, peaks_over_threshold, block_maxima_gev,
    block_maxima_gumbel). Returns an ExtremeDistribution: ``cdf``, ``pdf``, ``ppf`` (scalars or
    arrays), ``most_probable_maximum()``, ``parameters`` (scipy's conventions)."""
    return _core.short_term_extreme(np.asarray(t, dtype=float), np.asarray(x, dtype=float),
                                    method, float(t_short_term), float(block),
                                    None if threshold is None else float(threshold))


def long_term_extreme(distributions, weights):
    """MHKiT's full-sea-state long-term extreme: the mixture of short-term distributions with
    the (normalised) weights; ``cdf`` and ``ppf``."""
    return _core.long_term_extreme(list(distributions), np.asarray(weights, dtype=float))


def automatic_threshold(peaks, sampling_rate, initial_threshold_range=(0.990, 0.995, 0.001),
                        max_refinement=5):
    """MHKiT's automatic_hs_threshold (Neary et al. 2020): ``(threshold, threshold_unit)``."""
    return _core.automatic_threshold(np.asarray(peaks, dtype=float), float(sampling_rate),
                                     tuple(float(v) for v in initial_threshold_range),
                                     int(max_refinement))


def rainflow(x, residue="repeat", load_classes=0):
    """Rainflow cycles of ``x`` (ASTM E1049 four-point; the residue ``"repeat"``-ed as fatpack and
    MHKiT, or counted as ``"half"`` cycles as ASTM): a dict of arrays ``range``, ``mean``,
    ``count``."""
    return _core.rainflow(np.asarray(x, dtype=float), residue, int(load_classes))


def damage_equivalent_load(x, m, bins=100, data_length=600.0, equivalent_frequency=1.0):
    """MHKiT's damage_equivalent_load: (sum N_i S_i^m / (f_eq T))^(1/m) of the binned rainflow
    ranges (256 load classes, the residue repeated)."""
    return _core.damage_equivalent_load(np.asarray(x, dtype=float), float(m), int(bins),
                                        float(data_length), float(equivalent_frequency))


def miner_damage(cycles, m, k):
    """Miner's sum of rainflow ``cycles`` (rainflow()'s dict) on N(S) = k S^-m."""
    return _core.miner_damage(np.asarray(cycles["range"], dtype=float),
                              np.asarray(cycles["count"], dtype=float), float(m), float(k))


from . import plot  # noqa: E402,F401  (wavebuoy.plot; it uses the names above)
