"""Figures of wavebuoy results with matplotlib (Agg backend, no display needed).

* :func:`timeseries` draws a run (:func:`wavebuoy.simulate` or :func:`wavebuoy.bench`): wave
  elevation and buoy height, shaft RPM, cable tension, electrical power and the drivetrain mode.
* :func:`sweep` draws a :class:`wavebuoy.SweepResult`: a summary value against the varied key
  (1-D), one curve per value of the second key or a heat map (2-D).
* :func:`matrix` draws a :class:`wavebuoy.PowerMatrix` (power and capture-width-ratio heat maps),
  :func:`pareto` the front of :func:`wavebuoy.pareto`.

The file type follows the extension (.png, .svg or .pdf); a PNG is ``width`` x ``height`` pixels,
an SVG/PDF the same size at ``dpi``. Files are written atomically (temporary file, then rename).
The figures are drawn on a private ``matplotlib.figure.Figure`` with the Agg canvas, so the
global pyplot state and backend of the caller are left alone.
"""

import os

import numpy as np

import wavebuoy

# Labels and units of the summary columns (the scalar keys of `simulate --json`).
SUMMARY_LABELS = {
    "mean_electrical_power_w": ("mean electrical power", "W"),
    "electrical_energy_j": ("electrical energy", "J"),
    "mean_generator_input_w": ("mean generator input power", "W"),
    "absorbed_energy_j": ("energy absorbed by the drivetrain", "J"),
    "mean_absorbed_power_w": ("mean absorbed power", "W"),
    "peak_tension_n": ("peak cable tension", "N"),
    "mean_tension_n": ("mean cable tension", "N"),
    "mean_rpm": ("mean shaft speed", "RPM"),
    "peak_rpm": ("peak shaft speed", "RPM"),
    "coupled_fraction": ("time coupled", "-"),
    "stuck_fraction": ("time stuck", "-"),
    "loaded_fraction": ("time loaded", "-"),
    "sliding_fraction": ("time sliding", "-"),
    "energy_balance_residual": ("energy-balance residual", "-"),
    "absorbed_to_budal": ("absorbed power / Budal bound", "-"),
    "z_equilibrium_m": ("static equilibrium", "m"),
    "budal_bound_w": ("Budal bound", "W"),
    "capture_width_bound_w": ("capture-width bound", "W"),
    "peak_reynolds": ("peak Reynolds number", "-"),
    "steps": ("integrator steps", "-"),
    "rhs_evaluations": ("right-hand-side evaluations", "-"),
}

_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def summary_label(name):
    """Axis label of a summary column with its unit: 'mean electrical power [W]'."""
    label, unit = SUMMARY_LABELS.get(name, (name, ""))
    return "{} [{}]".format(label, unit) if unit else label


def key_label(key):
    """Axis label of a configuration key with its unit from the schema: 'pto.inertia [kg m^2]'."""
    unit = wavebuoy.unit_of(key)
    return "{} [{}]".format(key, unit) if unit else key


def case_text(config):
    """One line naming the case of a nested config dict (wave, buoy, PTO, threshold, scheme)."""
    return ("A = {:g} m, F = {:g} Hz, R = {:g} m, I = {:g} kg m^2, GR = {:g}, L = {:g} RPM "
            "({})").format(
        config["wave"]["amplitude"], config["wave"]["frequency"], config["buoy"]["radius"],
        config["pto"]["inertia"], config["pto"]["gear_ratio"], config["control"]["threshold_rpm"],
        config["sim"]["scheme"])


def bench_case_text(config):
    """One line naming a bench case: platform, inertia, transmission, rectifier, relay."""
    pto = config["pto"]
    return ("a = {:g} cm, f = {:g} Hz, I = {:g} kg m^2, G = {:.4g} rad/m, rectifier {}, relay {} "
            "(L = {:g} RPM)").format(
        100.0 * config["bench"]["amplitude"], config["bench"]["frequency"], pto["inertia"],
        pto["chain_ratio"] * pto["gear_ratio"] / pto["sprocket_radius"],
        config["bench"]["rectifier"], config["control"]["policy"],
        config["control"]["threshold_rpm"])


def _figure(width, height, dpi):
    """A matplotlib Figure of width x height pixels on its own Agg canvas (no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, file, dpi):
    """Write the figure atomically (temporary file, then rename); the extension picks the
    format. Returns the path."""
    path = os.fspath(file)
    ext = os.path.splitext(path)[1].lower()
    if ext not in _FORMATS:
        raise ValueError("the plot file must end in .png, .svg or .pdf: {}".format(path))
    tmp = "{}.tmp.{}{}".format(path, os.getpid(), ext)
    try:
        fig.savefig(tmp, format=_FORMATS[ext], dpi=dpi)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def timeseries(result, file, *, title=None, width=1200, height=1000, dpi=100):
    """Draw a run's time series to ``file`` (.png/.svg/.pdf); returns the path.

    Five panels sharing the time axis: wave elevation and buoy height (platform position for a
    bench run), shaft speed, cable tension, electrical power, and the drivetrain mode. ``title``
    defaults to the command and the case. Needs a result with a time series.
    """
    s = result.timeseries
    if s is None:
        raise ValueError("this run recorded no time series (timeseries=False)")
    if title is None:
        text = bench_case_text if result.kind == "bench" else case_text
        title = "wavebuoy {}: {}".format(result.kind, text(result.config))
    fig = _figure(width, height, dpi)
    axes = fig.subplots(5, 1, sharex=True,
                        gridspec_kw={"height_ratios": [1.2, 1, 1, 1, 0.6]})
    fig.suptitle(title)
    t = s["t"]
    if result.kind == "bench":
        axes[0].plot(t, 100.0 * s["z"], lw=1.2, label="platform position")
        axes[0].set_ylabel("position [cm]")
    else:
        axes[0].plot(t, s["eta"], lw=1.2, label="wave elevation $\\eta$")
        axes[0].plot(t, s["z"], lw=1.2, label="buoy centre z")
        axes[0].set_ylabel("height [m]")
    axes[1].plot(t, s["rpm"], lw=1.2, color="C2", label="shaft speed")
    axes[1].set_ylabel("shaft speed [RPM]")
    axes[2].plot(t, s["tension"], lw=1.2, color="C3", label="cable tension T")
    axes[2].set_ylabel("tension [N]")
    axes[3].plot(t, s["power"], lw=1.2, color="C4", label="electrical power $P_e$")
    axes[3].set_ylabel("power [W]")
    names = list(wavebuoy._MODE_NAMES)
    code = np.array([names.index(m) for m in s["mode"]]) if len(t) else np.array([])
    axes[4].step(t, code, where="post", lw=1.2, color="C5", label="mode")
    axes[4].set_yticks(range(len(names)))
    axes[4].set_yticklabels(names)
    axes[4].set_ylim(-0.5, len(names) - 0.5)
    axes[4].set_ylabel("mode")
    axes[4].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.4)
    for ax in axes[:4]:
        ax.legend(loc="upper right", fontsize="small")
    fig.align_ylabels(axes)
    fig.tight_layout()
    return _save(fig, file, dpi)


def sweep(result, file, y="mean_electrical_power_w", *, style="auto", title=None, width=1200,
          height=800, dpi=100):
    """Draw a sweep to ``file`` (.png/.svg/.pdf); returns the path.

    ``y``: a summary column or a list of them (one panel each). 1-D sweep: y against the varied
    key. 2-D sweep: ``style="curves"`` draws one curve per value of the second key,
    ``"heatmap"`` a colour map over both keys (one key per axis); ``"auto"`` draws curves up to
    10 values of the second key, else the heat map. Axis labels carry the schema's units.
    """
    ys = [y] if isinstance(y, str) else list(y)
    for name in ys:
        if name not in result.columns or name in result.keys:
            raise ValueError("unknown summary column {!r} (one of: {})".format(
                name, ", ".join(n for n in result.names if n not in result.keys)))
    if len(result.keys) not in (1, 2):
        raise ValueError("a sweep plot draws 1-D and 2-D sweeps (this one varies {} keys)".format(
            len(result.keys)))
    if style not in ("auto", "curves", "heatmap"):
        raise ValueError("style must be 'auto', 'curves' or 'heatmap'")
    base = result.report["manifest"].get("base_config")
    if title is None:
        what = ", ".join(SUMMARY_LABELS.get(n, (n, ""))[0] for n in ys)
        title = "wavebuoy sweep: {} vs {} ({} cases)".format(what, " and ".join(result.keys),
                                                             len(result))
        if base:
            title += "\nbase case " + case_text(base)
    fig = _figure(width, height, dpi)
    axes = fig.subplots(len(ys), 1, squeeze=False)[:, 0]
    fig.suptitle(title)
    x = result.columns[result.keys[0]]
    if len(result.keys) == 2:
        second = result.columns[result.keys[1]]
        values = np.unique(second)
        if style == "auto":
            style = "curves" if len(values) <= 10 else "heatmap"
    for ax, name in zip(axes, ys):
        v = result.columns[name]
        if len(result.keys) == 1:
            ax.plot(x, v, marker="o", ms=3, lw=1.5)
            ax.set_ylabel(summary_label(name))
        elif style == "curves":
            unit = wavebuoy.unit_of(result.keys[1]) or ""
            unit = "" if unit == "-" else unit
            for value in values:
                sel = second == value
                ax.plot(x[sel], v[sel], marker="o", ms=3, lw=1.5,
                        label="{} = {:g} {}".format(result.keys[1], value, unit).rstrip())
            ax.set_ylabel(summary_label(name))
            ax.legend(fontsize="small", title=None, loc="best")
        else:
            xs = np.unique(x)
            grid = np.full((len(values), len(xs)), np.nan)
            grid[np.searchsorted(values, second), np.searchsorted(xs, x)] = v
            mesh = ax.pcolormesh(xs, values, grid, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=summary_label(name))
            ax.set_ylabel(key_label(result.keys[1]))
        ax.set_xlabel(key_label(result.keys[0]))
        ax.grid(True, alpha=0.4)
    fig.tight_layout()
    return _save(fig, file, dpi)


def matrix(result, file, *, title=None, width=1200, height=1000, dpi=100):
    """Draw a :class:`wavebuoy.PowerMatrix` to ``file``: two heat maps over Te x Hm0, the mean
    electrical power and the capture width ratio P / (J D), each bin labelled with its value."""
    if title is None:
        title = "wavebuoy power matrix: {} seed(s) per sea state, D = {:g} m".format(
            result.seeds, result.width)
    fig = _figure(width, height, dpi)
    axes = fig.subplots(2, 1)
    fig.suptitle(title)
    panels = [(result.power, "mean electrical power [W]", "{:.0f}"),
              (result.capture / result.width, "capture width ratio P / (J D) [-]", "{:.3f}")]
    for ax, (values, label, fmt) in zip(axes, panels):
        mesh = ax.pcolormesh(result.te, result.hs, values, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=label)
        lo, hi = np.nanmin(values), np.nanmax(values)
        for i, hs in enumerate(result.hs):
            for j, te in enumerate(result.te):
                bright = hi > lo and (values[i, j] - lo) / (hi - lo) > 0.6
                ax.text(te, hs, fmt.format(values[i, j]), ha="center", va="center",
                        fontsize="x-small", color="black" if bright else "white")
        ax.set_xlabel("energy period $T_e$ [s]")
        ax.set_ylabel("significant wave height $H_{m0}$ [m]")
        ax.set_title(label)
    fig.tight_layout()
    return _save(fig, file, dpi)


def pareto(result, file, *, title=None, width=1000, height=800, dpi=100):
    """Draw the front of :func:`wavebuoy.pareto` (its dict) to ``file``: the first objective
    against the second, one marker per non-dominated design."""
    first, second = (o["output"] for o in result["objectives"])
    front = sorted(result["front"], key=lambda d: d[second])
    if title is None:
        title = "wavebuoy pareto: {} {} vs {} {} ({} runs, NSGA-II)".format(
            *("max" if o["maximize"] else "min" for o in result["objectives"][:1]), first,
            *("max" if o["maximize"] else "min" for o in result["objectives"][1:]), second,
            result["evaluations"])
    fig = _figure(width, height, dpi)
    ax = fig.subplots()
    ax.plot([d[second] for d in front], [d[first] for d in front], marker="o", lw=1.5,
            label="non-dominated designs")
    ax.set_xlabel(summary_label(second))
    ax.set_ylabel(summary_label(first))
    ax.set_title(title)
    ax.grid(True, alpha=0.4)
    ax.legend(loc="lower right")
    fig.tight_layout()
    return _save(fig, file, dpi)
