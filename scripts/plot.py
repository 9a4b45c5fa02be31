#!/usr/bin/env python3
"""Plots of buckle results files (HDF5, layout results_schema/results.v1.json; schema v1 and v2).

    scripts/plot.py trajectory FILE [--sample I]   Fig. 4a/4b of the paper: |deflection| vs F_x, v vs w
    scripts/plot.py fmax-vs FILE PARAM             F_max versus one varied parameter (grid: one
                                                   line per value of the others; random: band)
    scripts/plot.py fmax-map FILE P1 P2            heat map of F_max over a 2-D grid
    scripts/plot.py fmax-hist FILE                 histogram and empirical CDF of F_max
    scripts/plot.py sensitivity FILE               Spearman rank correlations of /summary
    scripts/plot.py sobol FILE                     Sobol indices of a sobol study (/summary/sobol):
                                                   first-order and total per parameter, one figure
                                                   per output
    scripts/plot.py robust-vs FILE PARAM           nested design: mean and quantile band of F_max per outer point
    scripts/plot.py history FILE                   optimisation objective versus evaluation
    scripts/plot.py morris FILE                    Morris screening: mu* (95 % interval) vs sigma
    scripts/plot.py all FILE                       every plot that fits the file

Common options: --out DIR (default: the results file's directory), --format png|pdf|svg,
--quantity auto|ramp|eigen|both (which F_max: auto = F_max_N unless the study evaluated the
eigenvalue boundary only, then F_max_eigen_N). Figures are named <results stem>_<plot>.<format>.

PARAM, P1, P2: a varied study key or any key tied to it (`tie = [...]` in the study); labels
name every tied key. F / F_cr axes appear only where every sample has the same F_cr; otherwise
each sample's own F_cr is drawn (fmax-vs) or its ratio written (fmax-map). Titles say whether
the varied parameters change the truth model, the controller design or both (applies_to, from
/samples/parameter_applies_to or the stored study text). Legends sit below their axes.

Reads only what results_schema/README.md documents. A file that does not match the schema, or
a parameter the file did not vary, is reported in one line with exit code 2.

Interpreter: needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py
python3-matplotlib, installed by scripts/setup.sh). If the interpreter running this script
lacks them (e.g. a pyenv `python3` first on PATH), the script re-executes itself once under
$BUCKLE_PYTHON if set, else /usr/bin/python3.

Output is deterministic: Agg backend, matplotlib's built-in defaults plus the explicit STYLE
below (no matplotlibrc), fixed figure sizes and dpi, no timestamps or software metadata.
To plot a file that a running study is still writing, set HDF5_USE_FILE_LOCKING=FALSE.
"""

import os
import sys

NEEDED_MODULES = ("numpy", "h5py", "matplotlib")
REEXEC_GUARD = "BUCKLE_PLOT_REEXEC"


def _ensure_interpreter():
    """Re-exec under an interpreter with numpy/h5py/matplotlib if this one lacks them."""
    missing = None
    for name in NEEDED_MODULES:
        try:
            __import__(name)
        except ImportError:
            missing = name
            break
    if missing is None:
        os.environ.pop(REEXEC_GUARD, None)   # not inherited by anything this process starts
        return
    if os.environ.get(REEXEC_GUARD) != "1":
        for candidate in (os.environ.get("BUCKLE_PYTHON"), "/usr/bin/python3"):
            if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
                os.environ[REEXEC_GUARD] = "1"
                os.execv(candidate, [candidate, os.path.abspath(__file__), *sys.argv[1:]])
    sys.stderr.write(
        f"plot.py: error: Python module '{missing}' not found under {sys.executable or 'python'} "
        "(nor under $BUCKLE_PYTHON or /usr/bin/python3); run scripts/setup.sh "
        "(Debian packages python3-numpy python3-h5py python3-matplotlib)\n")
    sys.exit(2)


if __name__ == "__main__":
    _ensure_interpreter()

import argparse  # noqa: E402
import contextlib  # noqa: E402
import math  # noqa: E402
import textwrap  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import h5py  # noqa: E402
from cycler import cycler  # noqa: E402  (a matplotlib dependency)
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.transforms import offset_copy  # noqa: E402
from matplotlib.ticker import (FixedLocator, FuncFormatter, LogLocator, MaxNLocator,  # noqa: E402
                               NullLocator)

SCHEMA_NAME = "buckle-results"
# Versions read. For what this script reads, v2 differs from v1 only in one /samples/ramp_outcome
# value: the normal end of a ramp (the admissible deflection reached) is failed_deflection in v1,
# deflection_limit_reached in v2 (RAMP_OUTCOME_ALIASES reads both as the latter); v2 adds
# /samples/parameter_applies_to (read where present) and /study_overrides.
SCHEMA_VERSIONS = (1, 2)
DPI = 150
# figure sizes in inches (at DPI): fixed per plot kind
SIZE_WIDE = (11.0, 4.6)     # trajectory, fmax-hist: two panels side by side
SIZE_SINGLE = (7.0, 5.2)    # fmax-vs, fmax-map, sensitivity (legend below the axes)
SIZE_TALL = (7.0, 6.0)      # history: two panels stacked
FORMATS = ("png", "pdf", "svg")
METADATA = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
    "svg": {"Creator": None, "Date": None},
}
COLORS = {"passive": "#1f77b4", "controlled": "#d62728", "ramp": "#d62728", "eigen": "#ff7f0e",
          "F_cr": "#555555", "F_adm": "#1f77b4", "F_max": "#d62728", "F_max_eigen": "#9467bd",
          "error": "#d62728", "no_value": "#7f7f7f", "admissible": "#2ca02c"}
STYLE = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "figure.facecolor": "white",
    "savefig.facecolor": "white",
    "savefig.bbox": None,
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9.0,
    "figure.titlesize": 10.5,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "lines.linewidth": 1.4,
    "lines.markersize": 5.0,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "axes.prop_cycle": cycler(color=["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                     "#8c564b", "#e377c2", "#7f7f7f"]),
    "axes.formatter.useoffset": False,
    "image.cmap": "viridis",
    "pdf.fonttype": 42,
    "svg.fonttype": "path",
    "svg.hashsalt": "buckle",
    "path.simplify": True,
    "agg.path.chunksize": 0,
}


# /samples/ramp_outcome: names of both schema versions -> the one this script uses
RAMP_OUTCOME_ALIASES = {"failed_deflection": "deflection_limit_reached"}
HELD = "held"                           # the ramp end was reached: F_max is the end load
DEFLECTION_LIMIT = "deflection_limit_reached"   # the normal end: admissible deflection reached
NONFINITE = "failed_nonfinite"
APPLIES_TO = ("truth", "design", "both")


class PlotError(Exception):
    """A problem with the input: reported in one line, exit code 2."""


@contextlib.contextmanager
def style():
    """matplotlib's built-in defaults (not the user's matplotlibrc) plus STYLE."""
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        matplotlib.rcParams.update(STYLE)
        yield


def _text(value):
    if isinstance(value, (bytes, np.bytes_)):
        return bytes(value).rstrip(b"\0").decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return _text(value[()])
    return str(value)


def _fmt_N(value):
    return f"{value:.0f} N" if math.isfinite(value) else "n/a"


# ----------------------------------------------------------------------------------- reading


class Results:
    """Read access to one results file, restricted to what results.v1.json documents."""

    def __init__(self, path):
        self.path = str(path)
        self.version = SCHEMA_VERSIONS[-1]  # until the file's own is read
        try:
            self.f = h5py.File(self.path, "r")
        except FileNotFoundError:
            raise PlotError(f"{self.path}: no such file") from None
        except OSError as e:
            text = " ".join(str(e).split())
            hint = " (being written? set HDF5_USE_FILE_LOCKING=FALSE)" if "lock" in text.lower() else ""
            raise PlotError(f"{self.path}: cannot open as HDF5: {text}{hint}") from None
        name = self.root_attr("schema_name")
        if name != SCHEMA_NAME:
            raise PlotError(f"{self.path}: root attribute schema_name is '{name}', not '{SCHEMA_NAME}'")
        if "schema_version" not in self.f.attrs:
            raise PlotError(f"{self.path}: missing root attribute schema_version")
        version = self.f.attrs["schema_version"]
        try:
            version = int(version)
        except (TypeError, ValueError):
            version = _text(version)
        if version not in SCHEMA_VERSIONS:
            raise PlotError(f"{self.path}: schema_version {version} is not supported (this script "
                            f"reads {SCHEMA_NAME} {', '.join(f'v{v}' for v in SCHEMA_VERSIONS)})")
        self.version = version
        self.study_name = self.root_attr("study_name")
        self.study_kind = self.root_attr("study_kind")
        self.evaluate = self.root_attr("evaluate")
        self.stem = os.path.splitext(os.path.basename(self.path))[0]
        self._cache = {}

    def close(self):
        self.f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def root_attr(self, name):
        if name not in self.f.attrs:
            raise PlotError(f"{self.path}: missing root attribute {name} (not a {SCHEMA_NAME} file?)")
        return _text(self.f.attrs[name])

    def has(self, path):
        return path in self.f

    def dataset(self, path):
        obj = self.f.get(path)
        if not isinstance(obj, h5py.Dataset):
            what = "a group, expected a dataset" if obj is not None else "missing"
            raise PlotError(f"{self.path}: dataset {path} is {what} "
                            f"(required by {SCHEMA_NAME} v{self.version})")
        return obj

    def read(self, path):
        if path not in self._cache:
            self._cache[path] = self.dataset(path)[()]
        return self._cache[path]

    def scalar(self, path):
        return float(self.read(path))

    def attr(self, path, name):
        obj = self.f.get(path)
        if obj is None:
            raise PlotError(f"{self.path}: {path} is missing (required by {SCHEMA_NAME} v{self.version})")
        if name not in obj.attrs:
            raise PlotError(f"{self.path}: attribute {name} of {path} is missing "
                            f"(required by {SCHEMA_NAME} v{self.version})")
        return obj.attrs[name]

    # --- /nominal
    @property
    def F_cr(self):
        return self.scalar("/nominal/F_cr_N")

    @property
    def admissible_deflection(self):
        return self.scalar("/nominal/admissible_deflection_m")

    # --- /samples
    def completed(self):
        return np.asarray(self.read("/samples/completed")) == 1

    def status(self):
        return np.asarray(self.read("/samples/status"))

    def rows(self):
        """Masks over /samples rows: completed, ok, error (completed rows only)."""
        done = self.completed()
        status = self.status()
        return done, done & (status == b"ok"), done & (status == b"error")

    def parameter_names(self):
        return [_text(n) for n in self.read("/samples/parameter_names")]

    def parameter_units(self):
        return [_text(u) for u in self.read("/samples/parameter_units")]

    def ties(self):
        """{column name: [keys tied to it]} from the stored study text's [[sweep.parameter]]
        and [[optimize.variable]] entries (`tie = [...]`: keys that take the column's value)."""
        if "ties" not in self._cache:
            out = {n: [] for n in self.parameter_names()}
            for entry in _sweep_entries(self):
                tied = entry.get("tie", [])
                if entry.get("path") in out and isinstance(tied, list):
                    out[entry["path"]] = [str(t) for t in tied]
            self._cache["ties"] = out
        return self._cache["ties"]

    def column(self, name):
        """Column of /samples/parameters for a varied key or any key tied to it; PlotError if
        the file did not vary it."""
        names = self.parameter_names()
        if name in names:
            return names.index(name)
        ties = self.ties()
        for j, n in enumerate(names):
            if name in ties[n]:
                return j
        varied = ", ".join(n + (f" (tied: {', '.join(ties[n])})" if ties[n] else "") for n in names)
        raise PlotError(f"{self.path}: parameter '{name}' was not varied in this file "
                        f"(varied parameters: {varied or 'none'})")

    def parameter(self, name):
        """(values over all rows, unit) of a varied parameter (or a key tied to one); PlotError
        if not varied."""
        names = self.parameter_names()
        j = self.column(name)
        units = self.parameter_units()
        values = np.asarray(self.read("/samples/parameters"), dtype=float)
        if values.ndim != 2 or values.shape[1] != len(names):
            raise PlotError(f"{self.path}: /samples/parameters has shape {values.shape}, "
                            f"expected [n_rows, {len(names)}]")
        return values[:, j], units[j] if j < len(units) else "?"

    def ramp_outcomes(self):
        """/samples/ramp_outcome as str, both schema versions' names read as one outcome
        (RAMP_OUTCOME_ALIASES)."""
        raw = [_text(v) for v in self.read("/samples/ramp_outcome")]
        return np.array([RAMP_OUTCOME_ALIASES.get(v, v) for v in raw], dtype=object)

    def sample_row(self, index):
        """Row number of the completed row with global sample index `index`, or None."""
        idx = np.asarray(self.read("/samples/index"))
        hits = np.flatnonzero((idx == index) & self.completed())
        return int(hits[0]) if hits.size else None

    # --- /traces
    def traces(self):
        """Used trace slots: list of dicts (slot, sample_index, kind, F, v, w), in slot order."""
        group = self.f.get("/traces")
        if not isinstance(group, h5py.Group):
            raise PlotError(f"{self.path}: group /traces is missing "
                            f"(required by {SCHEMA_NAME} v{self.version})")
        n_slots = int(self.attr("/traces", "n_slots"))
        out = []
        for k in range(n_slots):
            slot = f"/traces/{k:03d}"
            sample_index = int(self.attr(slot, "sample_index"))
            n = int(self.attr(slot, "length"))
            kind = _text(self.attr(slot, "kind"))
            if sample_index < 0 or n <= 0 or not kind:
                continue  # unused, or a header a kill left half written (results_schema/README.md)
            out.append({
                "slot": slot, "sample_index": sample_index, "kind": kind,
                "F": np.asarray(self.dataset(slot + "/F_x_N")[:n], dtype=float),
                "v": np.asarray(self.dataset(slot + "/v_c_m")[:n], dtype=float),
                "w": np.asarray(self.dataset(slot + "/w_c_m")[:n], dtype=float),
            })
        return out


QUANTITIES = {
    # key: (samples dataset, summary group, short label, long label)
    "ramp": ("F_max_N", "F_max_N", "F_max", "F_max (ramp)"),
    "eigen": ("F_max_eigen_N", "F_max_eigen_N", "F_max,eigen", "F_max,eigen (frozen-load boundary)"),
}
EVALUATED = {"ramp": ("ramp", "both"), "eigen": ("eigen", "both")}


def resolve_quantities(res, quantity, allow_both=True):
    """Which F_max quantities to plot: 'auto' = ramp unless the study evaluated eigen only."""
    if quantity in (None, "auto"):
        return ["eigen"] if res.evaluate == "eigen" else ["ramp"]
    if quantity == "both":
        if not allow_both:
            raise PlotError("--quantity both is not available for this plot; use ramp or eigen")
        wanted = ["ramp", "eigen"]
    else:
        wanted = [quantity]
    for q in wanted:
        if res.evaluate not in EVALUATED[q]:
            raise PlotError(f"{res.path}: /samples/{QUANTITIES[q][0]} was not evaluated "
                            f"(root attribute evaluate = {res.evaluate})")
    return wanted


def _mathlabel(short):
    return {"F_max": r"$F_\mathrm{max}$", "F_max,eigen": r"$F_\mathrm{max,eigen}$"}[short]


def _study_toml(res):
    """The stored study text (/study_text) as a dict, None if absent or not TOML."""
    import tomllib
    try:
        return tomllib.loads(_text(res.read("/study_text")))
    except (PlotError, KeyError, tomllib.TOMLDecodeError):
        return None


def _sweep_entries(res, tables=(("sweep", "parameter"), ("optimize", "variable"))):
    """The [[sweep.parameter]] and [[optimize.variable]] tables of the stored study text."""
    study = _study_toml(res) or {}
    out = []
    for section, key in tables:
        group = study.get(section, {})
        entries = group.get(key, []) if isinstance(group, dict) else []
        out += [e for e in entries if isinstance(e, dict)] if isinstance(entries, list) else []
    return out


def parameter_applies_to(res):
    """applies_to ('truth' | 'design' | 'both') of each /samples/parameters column: from
    /samples/parameter_applies_to where the file has it (v2; its '' for keys other than model.*
    reads as 'truth', the reader's default; _changes decides for those keys), else from the
    stored study text's [[sweep.parameter]] entries (default 'truth', as the study reader's)."""
    names = res.parameter_names()
    if res.has("/samples/parameter_applies_to"):
        values = [_text(v) for v in res.read("/samples/parameter_applies_to")]
        if len(values) != len(names):
            raise PlotError(f"{res.path}: /samples/parameter_applies_to has {len(values)} entries, "
                            f"expected {len(names)} (one per parameter)")
        source = "/samples/parameter_applies_to"
    else:
        given = {e.get("path"): e.get("applies_to", "truth") for e in _sweep_entries(res, (("sweep", "parameter"),))}
        values = [given.get(n, "truth") for n in names]
        source = "/study_text [[sweep.parameter]] applies_to"
    values = ["truth" if v == "" and not n.startswith("model.") else v for n, v in zip(names, values)]
    for n, v in zip(names, values):
        if v not in APPLIES_TO:
            raise PlotError(f"{res.path}: {source} of {n} is '{v}', not one of {', '.join(APPLIES_TO)}")
    return values


def _changes(name, applies_to):
    """What varying a study key changes: 'truth', 'design' or 'both'. applies_to decides for
    model.* keys (the only ones that have it); controller.* keys are the controller design;
    the other sections (imperfection, load, simulation) belong to the simulated test (truth)."""
    if name.startswith("model."):
        return applies_to
    return "design" if name.startswith("controller.") else "truth"


def _varied_text(res):
    """One line for a title: what the varied parameters change ('' without parameters)."""
    names = res.parameter_names()
    if not names:
        return ""
    kinds = [_changes(n, a) for n, a in zip(names, parameter_applies_to(res))]
    if all(k == "truth" for k in kinds):
        return "varied: truth only (the simulation; the controller is designed on the nominal model)"
    if all(k == "design" for k in kinds):
        return "varied: controller design only (the simulated beam is nominal)"
    if all(k == "both" for k in kinds):
        return "varied: truth and controller design (the controller is redesigned on each sample's model)"
    groups = {k: [_short_name(res, n) for n, kk in zip(names, kinds) if kk == k] for k in APPLIES_TO}
    return "varied: truth and controller design (" + "; ".join(
        f"{k}: {', '.join(v)}" for k, v in groups.items() if v) + ")"


def _optimization_varied_text(res):
    """The title line of an optimisation: its variables are design parameters; a robust
    objective is taken over samples of the [sweep] parameters, whose applies_to says what
    those change."""
    opt = (_study_toml(res) or {}).get("optimize", {})
    text = "varied: controller design (the design variables)"
    if opt.get("robust", "none") in ("mean", "quantile", "min"):
        entries = _sweep_entries(res, (("sweep", "parameter"),))
        kinds = sorted({_changes(str(e.get("path", "")), e.get("applies_to", "truth")) for e in entries})
        text += (f"; each objective over {opt.get('inner_samples', 32)} samples of the [sweep] "
                 f"parameters ({' and '.join(kinds) or 'none'})")
    else:
        text += " only; the simulated beam is nominal"
    return text


def _short_name(res, name):
    """A column's key, '(+n tied)' if other keys take its value."""
    tied = res.ties().get(name, [])
    return f"{name} (+{len(tied)} tied)" if tied else name


def _param_label(res, name, unit, width=64):
    """Axis label of a column: every key that takes its value ('a = b = c'), its unit; wrapped
    at ' = ' to lines of at most `width` characters."""
    keys = [name, *res.ties().get(name, [])]
    lines, line = [], ""
    for k in keys:
        piece = k if not line else " = " + k
        if line and len(line) + len(piece) > width:
            lines.append(line)
            piece = "= " + k
            line = ""
        line += piece
    lines.append(line)
    return "\n".join(lines) + f" [{'-' if unit in ('1', '') else unit}]"


def _is_logspaced(values):
    """True for positive values that are geometrically (not arithmetically) spaced or span
    more than two decades."""
    v = np.unique(values[np.isfinite(values)])
    if v.size < 2 or v[0] <= 0:
        return False
    if v.size >= 3:
        ratios = v[1:] / v[:-1]
        diffs = np.diff(v)
        geometric = np.allclose(ratios, ratios[0], rtol=1e-6)
        arithmetic = np.allclose(diffs, diffs[0], rtol=1e-6)
        if geometric and not arithmetic:
            return True
        if arithmetic:
            return False
    return v[-1] / v[0] > 100.0


def _tick_text(v, _pos=None):
    """A tick value as a short exact number: '0.5', '2000', '$2\\times10^{7}$', '$10^{-4}$'."""
    if v == 0 or not math.isfinite(v):
        return "0" if v == 0 else ""
    if 1e-3 <= abs(v) < 1e5:
        return f"{v:.6g}"
    e = int(math.floor(math.log10(abs(v)) + 1e-9))
    m = float(f"{v / 10.0 ** e:.6g}")
    return rf"$10^{{{e}}}$" if m == 1 else (rf"$-10^{{{e}}}$" if m == -1 else rf"${m:g}\times10^{{{e}}}$")


def _is_round(v, digits=3):
    """True if v is written exactly with at most `digits` significant digits."""
    return v == 0 or float(f"{v:.{digits}g}") == v


def _log_ticks_within(lo, hi, subs):
    """How many of subs x 10^k lie in [lo, hi] (lo > 0)."""
    ks = range(int(math.floor(math.log10(lo))) - 1, int(math.ceil(math.log10(hi))) + 1)
    return sum(1 for k in ks for m in subs if lo * (1 - 1e-9) <= m * 10.0 ** k <= hi * (1 + 1e-9))


def _parameter_ticks(axis, values, log, max_ticks=12):
    """Ticks of a parameter axis at readable numbers: at the grid values if they are few and
    round (e.g. 0.5, 2, 8), else at matplotlib's round steps (log: 1, 2, 5 per decade, or 10^k
    over wide ranges); labels from _tick_text (no offset text, no long decimals)."""
    u = np.unique([float(f"{v:.12g}") for v in values[np.isfinite(values)]])   # no float noise
    if log:
        u = u[u > 0]
    formatter = FuncFormatter(_tick_text)
    if 0 < u.size <= max_ticks and all(_is_round(v) for v in u):
        axis.set_major_locator(FixedLocator(u))
    elif log and u.size and u[-1] / u[0] >= 100.0 * (1 - 1e-9):
        axis.set_major_locator(LogLocator(base=10.0, subs=(1.0,)))
    elif log and u.size and _log_ticks_within(u[0], u[-1], (1, 2, 5)) >= 2:
        axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    elif log and u.size and _log_ticks_within(u[0], u[-1], range(1, 10)) >= 2:
        axis.set_major_locator(LogLocator(base=10.0, subs=tuple(float(k) for k in range(1, 10))))
    else:
        axis.set_major_locator(MaxNLocator(nbins="auto", steps=[1, 2, 2.5, 5, 10]))
    axis.set_major_formatter(formatter)
    axis.set_minor_locator(NullLocator())


def _extend_xlim(ax, xs):
    """Make sure the x range covers xs (markers drawn in axes coordinates do not autoscale)."""
    xs = np.asarray(xs, dtype=float)
    xs = xs[np.isfinite(xs)]
    if xs.size:
        ax.update_datalim(np.column_stack([xs, np.zeros(xs.size)]), updatex=True, updatey=False)
        ax.autoscale_view(scaley=False)


def _new_figure(size, nrows=1, ncols=1, **kw):
    fig = Figure(figsize=size, dpi=DPI, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def _title(fig, res, what, varied=None):
    """Study, kind and plot; a second line says what the varied parameters change (`varied`,
    default _varied_text)."""
    lines = [f"{res.study_name} ({res.study_kind}): {what}"]
    varied = _varied_text(res) if varied is None else varied
    if varied:
        lines.extend(textwrap.wrap(varied, 90))
    fig.suptitle("\n".join(lines))


def _bottom_markers(ax, x, label, color, marker, gid):
    """Mark rows without a value at the bottom of the axes (x in data, y in axes coords).
    Returns a legend note for rows without a plottable x (None if every row has one)."""
    x = np.asarray(x, dtype=float)
    xs = x[np.isfinite(x)]
    if ax.get_xscale() == "log":
        xs = xs[xs > 0]
    hidden = x.size - xs.size
    if xs.size:
        ax.scatter(xs, np.full(xs.size, 0.03), transform=ax.get_xaxis_transform(), marker=marker,
                   s=30, color=color, label=label + (f" ({xs.size} shown)" if hidden else ""),
                   gid=gid, zorder=5, clip_on=False)
        _extend_xlim(ax, xs)
    return f"{label}: {hidden} without a plottable x" if hidden else None


def _legends_below(fig, specs, ncol=3, side_by_side=False):
    """Each axes' legend under its x axis, outside the data area. specs: [(ax, notes)], notes
    being lines without an artist (counts such as rows not completed), shown as the legend's
    title. Every entry of a legend is an artist with data in its axes. Columns (up to ncol):
    as many as fit the figure's width, or the axes' width for panels side by side."""
    # the height of the x axis' tick labels and label, in points, sets the offset
    boxes = [(ax.get_window_extent(), ax.xaxis.get_tightbbox()) for ax, _ in specs]
    drops = [(a.y0 - x.y0) * 72.0 / fig.dpi if x is not None else 0.0 for a, x in boxes]
    for (ax, notes), drop in zip(specs, drops):
        handles, labels = ax.get_legend_handles_labels()
        notes = [n for n in notes if n]
        if not handles and not notes:
            continue
        anchor = offset_copy(ax.transAxes, fig=fig, y=-(max(drop, 0.0) + 4.0), units="points")
        width = ax.get_window_extent().width if side_by_side else 0.96 * fig.bbox.width
        for n in range(max(1, min(ncol, len(handles))), 0, -1):
            leg = ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                            bbox_transform=anchor, ncol=n, title="\n".join(notes) or None,
                            title_fontsize=STYLE["legend.fontsize"], alignment="left", borderaxespad=0.0)
            if leg.get_window_extent().width <= width:
                break


# ----------------------------------------------------------------------------------- plots


def plot_trajectory(res, sample=None):
    """The paper's Fig. 4: (a) |deflection| at midspan versus F_x, (b) v versus w."""
    traces = res.traces()
    if not traces:
        raise PlotError(f"{res.path}: no trace slot is used (sample_index = -1 in every /traces slot)")
    traced = sorted({t["sample_index"] for t in traces})
    if sample is None:
        sample = traces[0]["sample_index"]
    elif sample not in traced:
        raise PlotError(f"{res.path}: sample {sample} has no trace (traced samples: "
                        f"{', '.join(map(str, traced))})")
    mine = [t for t in traces if t["sample_index"] == sample]
    row = res.sample_row(sample)

    def row_value(name):
        return float(res.read(f"/samples/{name}")[row]) if row is not None else float("nan")

    F_cr = row_value("F_cr_N")
    if not math.isfinite(F_cr):
        F_cr = res.F_cr
    F_adm = row_value("F_adm_passive_N")
    F_max = row_value("F_max_N")
    F_eig = row_value("F_max_eigen_N")
    outcome = res.ramp_outcomes()[row] if row is not None else ""
    how = {DEFLECTION_LIMIT: "controlled, deflection limit reached",
           HELD: "controlled, held to the ramp end: a lower bound",
           NONFINITE: "controlled, state became non-finite"}.get(outcome, "controlled")
    adm_mm = res.admissible_deflection * 1e3

    with style():
        fig, axes = _new_figure(SIZE_WIDE, 1, 2, gridspec_kw={"width_ratios": [1.5, 1.0]})
        ax, bx = axes[0]
        F_end = 0.0
        for t in mine:
            color = COLORS.get(t["kind"], "#333333")
            d_mm = np.hypot(t["v"], t["w"]) * 1e3
            ax.plot(t["F"], d_mm, color=color, label=t["kind"], gid=t["kind"])
            bx.plot(t["v"] * 1e3, t["w"] * 1e3, color=color, label=t["kind"], gid=t["kind"])
            if t["F"].size:
                bx.plot(t["v"][-1] * 1e3, t["w"][-1] * 1e3, marker="o", color=color,
                        linestyle="none", gid=t["kind"] + "_end")
                F_end = max(F_end, float(np.nanmax(t["F"])))
        ax.axhline(adm_mm, color=COLORS["admissible"], linestyle="--", linewidth=1.0,
                   label=f"admissible deflection {adm_mm:.2f} mm", gid="admissible")
        ax.axvline(F_cr, color=COLORS["F_cr"], linestyle=":", linewidth=1.2,
                   label=rf"$F_\mathrm{{cr}}$ = {F_cr:.0f} N" + (
                       "" if res.study_kind == "single" else " (this sample's truth model)"), gid="F_cr")
        if math.isfinite(F_adm):
            ax.axvline(F_adm, color=COLORS["F_adm"], linestyle="-.", linewidth=1.0,
                       label=rf"$F_\mathrm{{adm}}$ = {F_adm:.0f} N = {F_adm / F_cr:.3f} $F_\mathrm{{cr}}$"
                             " (passive)", gid="F_adm")
        if math.isfinite(F_max):
            ax.axvline(F_max, color=COLORS["F_max"], linestyle="-.", linewidth=1.0,
                       label=rf"$F_\mathrm{{max}}$ = {F_max:.0f} N = {F_max / F_cr:.3f} $F_\mathrm{{cr}}$"
                             f" ({how})", gid="F_max")
        if math.isfinite(F_eig):
            ax.axvline(F_eig, color=COLORS["F_max_eigen"], linestyle=(0, (1, 2)), linewidth=1.0,
                       label=rf"$F_\mathrm{{max,eigen}}$ = {F_eig:.0f} N (frozen-load boundary)",
                       gid="F_max_eigen")
        right = max(F_end, F_cr, *(x for x in (F_adm, F_max, F_eig) if math.isfinite(x)))
        ax.set_xlim(0.0, right * 1.05)
        ax.set_ylim(0.0, adm_mm * 1.15)
        ax.set_xlabel(r"axial load $F_x$ [N]")
        ax.set_ylabel(r"midspan deflection $\sqrt{v_c^2 + w_c^2}$ [mm]")
        ax.set_title("(a) absolute midspan deflection versus axial load")

        circle = Circle((0.0, 0.0), adm_mm, fill=False, color=COLORS["admissible"], linestyle="--",
                        linewidth=1.0, label=f"admissible {adm_mm:.2f} mm", gid="admissible")
        bx.add_patch(circle)
        bx.set_xlim(-adm_mm * 1.15, adm_mm * 1.15)
        bx.set_ylim(-adm_mm * 1.15, adm_mm * 1.15)
        bx.set_aspect("equal", adjustable="box")
        bx.axhline(0.0, color="#999999", linewidth=0.6)
        bx.axvline(0.0, color="#999999", linewidth=0.6)
        bx.set_xlabel(r"midspan deflection in y, $v_c$ [mm]")
        bx.set_ylabel(r"midspan deflection in z, $w_c$ [mm]")
        bx.set_title("(b) midspan deflection in the y-z plane (dot: end of ramp)")
        what = "load-deflection traces (paper Fig. 4)"
        if res.study_kind != "single":
            what += f", sample {sample}"
        _title(fig, res, what)
        _legends_below(fig, [(ax, []), (bx, [])], side_by_side=True)
    return fig


def _bin_stats(x, y, discrete, counts=False):
    """Per-bin (x, median, 5 %, 95 %) of finite (x, y); bins = unique x values if discrete,
    else equal-count bins. counts: also return the samples per bin."""
    good = np.isfinite(x) & np.isfinite(y)
    x, y = x[good], y[good]
    if x.size == 0:
        return (np.empty((0, 4)), []) if counts else np.empty((0, 4))
    order = np.argsort(x, kind="stable")
    x, y = x[order], y[order]
    if discrete:
        groups = [np.flatnonzero(x == u) for u in np.unique(x)]
    else:
        nbins = int(np.clip(round(math.sqrt(x.size)), 1, 12))
        groups = [g for g in np.array_split(np.arange(x.size), nbins) if g.size]
    out = []
    for g in groups:
        out.append((np.median(x[g]), np.median(y[g]), np.percentile(y[g], 5), np.percentile(y[g], 95)))
    return (np.array(out), [g.size for g in groups]) if counts else np.array(out)


RANDOM_KINDS = ("monte_carlo", "latin_hypercube", "sobol_sequence", "sobol")


def _F_cr_of_samples(res, ok):
    """(F_cr per row, the common value or None, words): the samples' own /samples/F_cr_N. The
    common value if every ok row has the same one (relative 1e-9); None if it varies (words:
    its range); the nominal F_cr if no ok row has one."""
    F = np.asarray(res.read("/samples/F_cr_N"), dtype=float)
    fin = F[ok & np.isfinite(F)]
    if fin.size == 0:
        return F, res.F_cr, "nominal"
    if fin.max() - fin.min() <= 1e-9 * abs(fin.max()):
        return F, float(fin[0]), "every sample"
    return F, None, f"{fin.min():.0f} .. {fin.max():.0f} N"


def _outcome_counts(res, mask):
    """', deflection limit reached: n, held to the ramp end: m, ...' over the rows of mask."""
    outcomes = res.ramp_outcomes()[mask]
    words = ((DEFLECTION_LIMIT, "deflection limit reached"), (HELD, "held to the ramp end"),
             (NONFINITE, "state became non-finite"))
    parts = [f"{w}: {int((outcomes == o).sum())}" for o, w in words if (outcomes == o).any()]
    return f" ({', '.join(parts)})" if parts else ""


def _mark_outcomes(ax, res, x_all, y_all, have):
    """Ramp samples that did not end at the deflection limit, marked over the plot."""
    outcomes = res.ramp_outcomes()
    for outcome, marker, text, gid in (
            (HELD, "^", "held to the ramp end: F_max = end load, a lower bound", "held"),
            (NONFINITE, "D", "state became non-finite", "nonfinite")):
        m = have & (outcomes == outcome)
        if m.any():
            ax.scatter(x_all[m], y_all[m], marker=marker, s=42, facecolors="none", edgecolors="black",
                       linewidths=0.9, zorder=4, label=f"{text}: {int(m.sum())}", gid=gid)


def _grid_groups(res, done, j):
    """The rows of each combination of the other varied columns: [(label, mask)]; one group
    [('', all rows)] if no other column varies."""
    names, units = res.parameter_names(), res.parameter_units()
    P = np.asarray(res.read("/samples/parameters"), dtype=float)
    others = [k for k in range(len(names))
              if k != j and np.unique(P[done & np.isfinite(P[:, k]), k]).size > 1]
    if not others:
        return [("", np.ones(P.shape[0], dtype=bool))]
    combos = np.unique(P[done][:, others], axis=0)
    groups = []
    for c in combos:
        mask = np.all(P[:, others] == c, axis=1)
        label = ", ".join(f"{_short_name(res, names[k])} = {v:.4g} {'-' if units[k] in ('1', '') else units[k]}"
                          for k, v in zip(others, c))
        groups.append((label, mask))
    return groups


def _group_colors(n, default):
    if n == 1:
        return [default]
    return [matplotlib.colormaps["viridis"](t) for t in np.linspace(0.0, 0.85, n)]


def _polygon_area(collection):
    """Area (data units) of a fill_between PolyCollection."""
    area = 0.0
    for path in collection.get_paths():
        v = path.vertices
        area += 0.5 * abs(np.dot(v[:, 0], np.roll(v[:, 1], 1)) - np.dot(v[:, 1], np.roll(v[:, 0], 1)))
    return area


MAX_LABELLED_GROUPS = 10


def plot_fmax_vs(res, param, quantity="auto"):
    """F_max versus one varied parameter. Grid: one line per value (combination) of the other
    grid parameters. Monte Carlo / Latin hypercube: the samples, the median and the 5-95 %
    band per equal-count bin of the parameter. Errors at the bottom, F_cr of the samples."""
    j = res.column(param)
    name = res.parameter_names()[j]
    x_all, unit = res.parameter(name)
    quantities = resolve_quantities(res, quantity)
    done, ok, err = res.rows()
    F_cr_rows, F_cr, F_cr_words = _F_cr_of_samples(res, ok)
    random = res.study_kind in RANDOM_KINDS
    groups = [("", np.ones(x_all.size, dtype=bool))] if random else _grid_groups(res, done, j)
    labelled = len(groups) <= MAX_LABELLED_GROUPS
    colors = _group_colors(len(groups), None)
    log = _is_logspaced(x_all[done])
    notes = []
    with style():
        fig, axes = _new_figure(SIZE_SINGLE)
        ax = axes[0][0]
        if log:
            ax.set_xscale("log")
        for q in quantities:
            ds, _, short, long = QUANTITIES[q]
            y_all = np.asarray(res.read(f"/samples/{ds}"), dtype=float)
            have = ok & np.isfinite(y_all) & np.isfinite(x_all)
            outcomes = _outcome_counts(res, have) if q == "ramp" else ""
            if random:
                color = COLORS[q]
                ax.scatter(x_all[have], y_all[have], s=14, alpha=0.55, color=color, edgecolors="none",
                           label=f"{long}: {int(have.sum())} samples{outcomes}", gid=f"samples_{q}")
                stats, sizes = _bin_stats(x_all[have], y_all[have], False, counts=True)
                if stats.shape[0]:
                    band = ax.fill_between(stats[:, 0], stats[:, 2], stats[:, 3], color=color, alpha=0.2,
                                           linewidth=0, gid=f"band_{q}")
                    if _polygon_area(band) > 0:
                        band.set_label(f"5-95 % of the samples per bin ({_count_range(sizes)} per bin)")
                    else:   # one sample or equal values per bin: nothing to show
                        band.remove()
                    ax.plot(stats[:, 0], stats[:, 1], color=color, marker="o", markersize=3.5,
                            label="median per bin", gid=f"median_{q}")
            else:
                style_q = "-" if q == quantities[0] else "-."   # passive F_adm: dashed
                for k, (glabel, gmask) in enumerate(groups):
                    m = have & gmask
                    stats = _bin_stats(x_all[m], y_all[m], True)
                    color = colors[k] or COLORS[q]
                    if glabel and labelled:   # the y label names the quantity
                        label = glabel if len(quantities) == 1 else f"{short}, {glabel}"
                    elif k == 0:
                        label = f"{long}: {int(have.sum())} samples{outcomes}" + (
                            f", one line per combination of the other parameters ({len(groups)} lines)"
                            if glabel else "")
                    else:
                        label = None
                    ax.plot(stats[:, 0], stats[:, 1], color=color, linestyle=style_q, marker="o",
                            markersize=3.5, label=label, gid=f"line_{q}")
            if q == "ramp":
                _mark_outcomes(ax, res, x_all, y_all, have)
            no_value = ok & ~np.isfinite(y_all)
            if no_value.any():
                notes.append(_bottom_markers(ax, x_all[no_value], f"ok, no {short} value: {int(no_value.sum())}",
                                             COLORS["no_value"], "v", f"no_value_{q}"))
        # the passive beam's load at the admissible deflection, where the study simulated it
        adm = np.asarray(res.read("/samples/F_adm_passive_N"), dtype=float)
        adm_ok = ok & np.isfinite(adm) & np.isfinite(x_all)
        passive = bool(adm_ok.any())
        adm_label = rf"passive $F_\mathrm{{adm}}$ (load at {res.admissible_deflection * 1e3:.2f} mm deflection)"
        if passive and random:
            stats = _bin_stats(x_all[adm_ok], adm[adm_ok], False)
            ax.plot(stats[:, 0], stats[:, 1], color=COLORS["passive"], linestyle="--", marker="s",
                    markersize=3, alpha=0.8, label=adm_label + ", median per bin", gid="F_adm_passive")
        elif passive:
            for k, (glabel, gmask) in enumerate(groups):
                stats = _bin_stats(x_all[adm_ok & gmask], adm[adm_ok & gmask], True)
                ax.plot(stats[:, 0], stats[:, 1], color=colors[k] or COLORS["passive"], linestyle="--",
                        marker="s", markersize=3, alpha=0.8, gid="F_adm_passive",
                        label=(adm_label + (", dashed" if glabel else "")) if k == 0 else None)
        # F_cr: one line if every sample has the same, else each sample's own as a curve
        fcr_ok = ok & np.isfinite(F_cr_rows) & np.isfinite(x_all)
        if F_cr is not None:
            ax.axhline(F_cr, color=COLORS["F_cr"], linestyle=":", linewidth=1.2,
                       label=rf"$F_\mathrm{{cr}}$ = {F_cr:.0f} N ({F_cr_words})", gid="F_cr")
        else:
            fcr_label = rf"$F_\mathrm{{cr}}$ of each sample's truth model ({F_cr_words})"
            for k, (glabel, gmask) in enumerate([("", fcr_ok)] if random else groups):
                stats = _bin_stats(x_all[fcr_ok & gmask], F_cr_rows[fcr_ok & gmask], not random)
                ax.plot(stats[:, 0], stats[:, 1], color=(None if random else colors[k]) or COLORS["F_cr"],
                        linestyle=":", linewidth=1.2, gid="F_cr",
                        label=(fcr_label + (", median per bin" if random else "")
                               + (", dotted" if glabel else "")) if k == 0 else None)
        if err.any():
            notes.append(_bottom_markers(ax, x_all[err], f"evaluation error (status error): {int(err.sum())}",
                                         COLORS["error"], "x", "error"))
        pending = int((~done).sum())
        if pending:
            notes.append(f"not completed (ignored): {pending} rows")
        _parameter_ticks(ax.xaxis, x_all[done], log)
        ax.margins(y=0.12)
        ax.set_xlabel(_param_label(res, name, unit))
        names = " / ".join(_mathlabel(QUANTITIES[q][2]) for q in quantities)
        if passive:
            names += r", $F_\mathrm{adm}$"
        if F_cr is not None:
            ax.set_ylabel(f"{names} [N]")
            sec = ax.secondary_yaxis("right", functions=(lambda F: F / F_cr, lambda r: r * F_cr))
            sec.set_ylabel(rf"$F$ / $F_\mathrm{{cr}}$ [-] ($F_\mathrm{{cr}}$ = {F_cr:.0f} N, {F_cr_words})")
        else:
            ax.set_ylabel(rf"{names}, $F_\mathrm{{cr}}$ of each sample [N]")
        _title(fig, res, f"F_max versus {_short_name(res, name)}")
        _legends_below(fig, [(ax, notes)])
    return fig


def _count_range(sizes):
    lo, hi = int(min(sizes)), int(max(sizes))
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


def _cell_edges(u, log):
    if u.size == 1:
        return np.array([u[0] / 2, u[0] * 2]) if log else np.array([u[0] - 0.5, u[0] + 0.5])
    if log:
        lu = np.log10(u)
        mid = (lu[1:] + lu[:-1]) / 2
        return 10 ** np.concatenate([[lu[0] - (mid[0] - lu[0])], mid, [lu[-1] + (lu[-1] - mid[-1])]])
    mid = (u[1:] + u[:-1]) / 2
    return np.concatenate([[u[0] - (mid[0] - u[0])], mid, [u[-1] + (u[-1] - mid[-1])]])


def plot_fmax_map(res, p1, p2, quantity="auto"):
    """Heat map of F_max over two varied parameters (median over any others)."""
    j1, j2 = res.column(p1), res.column(p2)
    names = res.parameter_names()
    if j1 == j2:
        same = p1 if p1 == p2 else f"{p1} and {p2} are tied: one parameter"
        raise PlotError(f"fmax-map needs two different parameters (got {same})")
    p1, p2 = names[j1], names[j2]
    x_all, ux_unit = res.parameter(p1)
    y_all, uy_unit = res.parameter(p2)
    (q,) = resolve_quantities(res, quantity, allow_both=False)
    ds, _, short, long = QUANTITIES[q]
    done, ok, err = res.rows()
    z_all = np.asarray(res.read(f"/samples/{ds}"), dtype=float)
    have = ok & np.isfinite(z_all)
    F_cr_rows, F_cr, F_cr_words = _F_cr_of_samples(res, ok)
    held = have & (res.ramp_outcomes() == HELD) if q == "ramp" else np.zeros(z_all.size, dtype=bool)
    xlog, ylog = _is_logspaced(x_all[done]), _is_logspaced(y_all[done])
    n_other = len(names) - 2
    ux = np.unique(x_all[done & np.isfinite(x_all)])
    uy = np.unique(y_all[done & np.isfinite(y_all)])
    grid = res.study_kind == "grid" and ux.size * uy.size <= 10000
    notes = []
    with style():
        fig, axes = _new_figure(SIZE_SINGLE)
        ax = axes[0][0]
        ax.grid(False)
        if grid:
            Z = np.full((uy.size, ux.size), np.nan)
            ratio = np.full((uy.size, ux.size), np.nan)
            fails = np.zeros((uy.size, ux.size), dtype=int)
            held_cells = np.zeros((uy.size, ux.size), dtype=bool)
            ix = np.searchsorted(ux, x_all)
            iy = np.searchsorted(uy, y_all)
            for j in range(uy.size):
                for i in range(ux.size):
                    cell = (ix == i) & (iy == j) & done
                    vals = z_all[cell & have]
                    if vals.size:
                        Z[j, i] = np.median(vals)
                        ratio[j, i] = np.median(vals / F_cr_rows[cell & have])
                    fails[j, i] = int((cell & err).sum())
                    held_cells[j, i] = bool((cell & held).any())
            mesh = ax.pcolormesh(_cell_edges(ux, xlog), _cell_edges(uy, ylog),
                                 np.ma.masked_invalid(Z), shading="flat", gid="map")
            mesh.cmap.set_bad("#d9d9d9")
            if ux.size * uy.size <= 80:
                finite = Z[np.isfinite(Z)]
                mid = (finite.min() + finite.max()) / 2 if finite.size else 0.0
                for j in range(uy.size):
                    for i in range(ux.size):
                        if np.isfinite(Z[j, i]):
                            text = ("≥" if held_cells[j, i] else "") + f"{Z[j, i]:.0f}"
                            if F_cr is None:   # F_cr varies: each cell's own ratio below
                                text += f"\n{ratio[j, i]:.3f}"
                            ax.text(ux[i], uy[j], text, ha="center", va="center",
                                    fontsize=6.5, color="black" if Z[j, i] > mid else "white",
                                    gid="cell_value")
                if held_cells.any():
                    notes.append("≥: held to the ramp end (F_max = end load, a lower bound)")
                if F_cr is None:
                    ax.set_title(rf"cell: {_mathlabel(short)} [N] and {_mathlabel(short)} / $F_\mathrm{{cr}}$ "
                                 "(each sample's own $F_\\mathrm{cr}$)", fontsize=8)
            elif held_cells.any():
                hj, hi = np.nonzero(held_cells)
                ax.scatter(ux[hi], uy[hj], marker="^", s=42, facecolors="none", edgecolors="black",
                           linewidths=0.9, label="held to the ramp end: F_max = end load, a lower bound: "
                           f"{int(held.sum())}", gid="held")
            fj, fi = np.nonzero(fails)
            if fj.size:
                ax.scatter(ux[fi], uy[fj], marker="x", s=40, color=COLORS["error"],
                           label=f"evaluation error (status error): {int(err.sum())}", gid="error")
            if ok.any() and (ok & ~np.isfinite(z_all)).any():
                notes.append(f"ok, no {short} value: {int((ok & ~np.isfinite(z_all)).sum())} (grey cells)")
        else:
            mesh = ax.scatter(x_all[have], y_all[have], c=z_all[have], s=22, gid="map")
            bad = err & np.isfinite(x_all) & np.isfinite(y_all)
            if bad.any():
                ax.scatter(x_all[bad], y_all[bad], marker="x", s=30, color=COLORS["error"],
                           label=f"evaluation error (status error): {int(bad.sum())}", gid="error")
            if (err & ~bad).any():
                notes.append(f"evaluation error (status error): {int((err & ~bad).sum())} without a plottable x, y")
            if held.any():
                ax.scatter(x_all[held], y_all[held], marker="^", s=42, facecolors="none", edgecolors="black",
                           linewidths=0.9, label=f"held to the ramp end: F_max = end load, a lower bound: "
                           f"{int(held.sum())}", gid="held")
        pending = int((~done).sum())
        if pending:
            notes.append(f"not completed (ignored): {pending} rows")
        if xlog:
            ax.set_xscale("log")
        if ylog:
            ax.set_yscale("log")
        _parameter_ticks(ax.xaxis, x_all[done], xlog)
        _parameter_ticks(ax.yaxis, y_all[done], ylog)
        ax.set_xlabel(_param_label(res, p1, ux_unit))
        ax.set_ylabel(_param_label(res, p2, uy_unit, width=48))
        cbar = fig.colorbar(mesh, ax=ax)
        cbar.set_label(f"{_mathlabel(short)} [N]" + (f" (median over {n_other} other parameters)"
                                                     if n_other > 0 and grid else ""))
        if F_cr is not None:
            cbar.ax.secondary_yaxis("left", functions=(lambda F: F / F_cr, lambda r: r * F_cr)).set_ylabel(
                rf"{_mathlabel(short)} / $F_\mathrm{{cr}}$ [-] ($F_\mathrm{{cr}}$ = {F_cr:.0f} N, {F_cr_words})")
        _title(fig, res, f"{short} over {_short_name(res, p1)} x {_short_name(res, p2)}")
        _legends_below(fig, [(ax, notes)])
    return fig


def plot_fmax_hist(res, quantity="auto"):
    """Histogram and empirical CDF of F_max with the quantiles of /summary."""
    quantities = resolve_quantities(res, quantity)
    done, ok, err = res.rows()
    F_cr_rows, F_cr, F_cr_words = _F_cr_of_samples(res, ok)
    notes = []
    with style():
        fig, axes = _new_figure(SIZE_WIDE, 1, 2)
        hx, cx = axes[0]
        all_vals = []
        for q in quantities:
            ds, summ, short, long = QUANTITIES[q]
            y_all = np.asarray(res.read(f"/samples/{ds}"), dtype=float)
            vals = np.sort(y_all[ok & np.isfinite(y_all)])
            levels = np.asarray(res.read(f"/summary/{summ}/quantile_levels"), dtype=float)
            qv = np.asarray(res.read(f"/summary/{summ}/quantiles"), dtype=float)
            count = int(res.read(f"/summary/{summ}/count"))
            color = COLORS[q]
            all_vals.append(vals)
            if vals.size:
                bins = np.histogram_bin_edges(vals, bins="auto")
                if bins.size > 41:
                    bins = np.linspace(vals[0], vals[-1], 41)
                outcomes = _outcome_counts(res, ok & np.isfinite(y_all)) if q == "ramp" else ""
                hx.hist(vals, bins=bins, color=color, alpha=0.55 if len(quantities) > 1 else 0.7,
                        label=f"{long}: {vals.size} ok samples{outcomes}", gid=f"hist_{q}")
                ecdf_y = np.arange(1, vals.size + 1) / vals.size
                cx.step(np.concatenate([[vals[0]], vals]), np.concatenate([[0.0], ecdf_y]),
                        where="post", color=color, label=f"{long}: empirical CDF", gid=f"ecdf_{q}")
            fin = np.isfinite(qv) & np.isfinite(levels)
            for ax in (hx, cx):
                for lev, val in zip(levels[fin], qv[fin]):
                    ax.axvline(val, color=color, linestyle=":", linewidth=0.9, gid=f"quantile_{q}")
            cx.plot(qv[fin], levels[fin], linestyle="none", marker="D", markersize=4, color="black",
                    label=(f"{long}: " if len(quantities) > 1 else "") + f"/summary quantiles (n = {count})",
                    gid=f"summary_quantiles_{q}")
            for lev, val in zip(levels[fin], qv[fin]):
                right = lev > 0.5
                cx.annotate(f"{100 * lev:g} %: {val:.0f} N", (val, lev), xytext=(-6 if right else 6, 0),
                            textcoords="offset points", fontsize=7, va="center",
                            ha="right" if right else "left", gid="quantile_text")
            no_value = int((ok & ~np.isfinite(y_all)).sum())
            if no_value:
                notes.append(f"ok, no {short} value: {no_value}")
        notes.append(f"evaluation error (status error, not in histogram): {int(err.sum())}")
        pending = int((~done).sum())
        if pending:
            notes.append(f"not completed (ignored): {pending} rows")
        vals = np.concatenate(all_vals) if all_vals else np.empty(0)
        fcr = F_cr_rows[ok & np.isfinite(F_cr_rows)]
        lo, hi = (F_cr, F_cr) if F_cr is not None else (fcr.min(), fcr.max())
        if vals.size and vals.min() <= hi * 1.02 and vals.max() >= lo * 0.98:
            for ax in (hx, cx):
                if F_cr is not None:
                    ax.axvline(F_cr, color=COLORS["F_cr"], linestyle="--", linewidth=1.0,
                               label=rf"$F_\mathrm{{cr}}$ = {F_cr:.0f} N ({F_cr_words})", gid="F_cr")
                else:
                    ax.axvspan(lo, hi, color=COLORS["F_cr"], alpha=0.15, linewidth=0,
                               label=rf"$F_\mathrm{{cr}}$ of the samples' truth models: {F_cr_words}", gid="F_cr")
        elif F_cr is None:
            notes.append(f"F_cr of the samples' truth models: {F_cr_words} (outside the plotted range)")
        names = " / ".join(_mathlabel(QUANTITIES[q][2]) for q in quantities)
        for ax in (hx, cx):
            ax.set_xlabel(f"{names} [N]")
            if F_cr is not None:   # a ratio axis only where every sample has the same F_cr
                sec = ax.secondary_xaxis("top", functions=(lambda F: F / F_cr, lambda r: r * F_cr))
                sec.set_xlabel(rf"{names} / $F_\mathrm{{cr}}$ [-] ($F_\mathrm{{cr}}$ = {F_cr:.0f} N, {F_cr_words})")
        hx.set_ylabel("samples per bin [-]")
        cx.set_ylabel("empirical CDF [-]")
        cx.set_ylim(-0.02, 1.02)
        _title(fig, res, "distribution of F_max")
        _legends_below(fig, [(hx, notes), (cx, [])], side_by_side=True)
    return fig


def robust_vs_data(res, param, quantity="auto"):
    """Per outer point of a nested design (/summary/nested): the outer values, the mean, the
    lowest and highest stored quantile and the 5 % quantile (None if not stored) of F_max
    (F_max_eigen for an eigen study), for `param`, an outer key (or a key tied to one)."""
    if not res.has("/summary/nested"):
        raise PlotError(f"{res.path}: no /summary/nested (robust-vs needs a nested study, study_kind "
                        f"{res.study_kind})")
    q = resolve_quantities(res, quantity, allow_both=False)[0]
    ds, summ, short, long = QUANTITIES[q]
    outer = np.asarray(res.read("/summary/nested/outer_values"), dtype=float)
    n_outer = outer.shape[1]
    j = res.column(param)
    if j >= n_outer:
        raise PlotError(f"{res.path}: {param} is not an outer key of the nested design (outer keys: "
                        f"{', '.join(res.parameter_names()[:n_outer])})")
    levels = np.asarray(res.read(f"/summary/{summ}/quantile_levels"), dtype=float)
    qv = np.asarray(res.read(f"/summary/nested/{summ}/quantiles"), dtype=float)
    lo, hi = int(np.argmin(levels)), int(np.argmax(levels))
    k05 = [k for k, p in enumerate(levels) if abs(p - 0.05) < 1e-12]
    return {
        "quantity": q, "column": j, "outer": outer, "n_outer": n_outer,
        "mean": np.asarray(res.read(f"/summary/nested/{summ}/mean"), dtype=float),
        "count": np.asarray(res.read(f"/summary/nested/{summ}/count")),
        "low_level": float(levels[lo]), "high_level": float(levels[hi]),
        "low": qv[:, lo], "high": qv[:, hi], "q05": qv[:, k05[0]] if k05 else None,
    }


def plot_robust_vs(res, param, quantity="auto"):
    """A nested design's robust F_max per outer point: the mean and the band between the lowest
    and highest stored quantile (and the 5 % quantile line) against one outer key; with two
    outer keys one line per value of the other."""
    d = robust_vs_data(res, param, quantity)
    names, units = res.parameter_names(), res.parameter_units()
    j, outer = d["column"], d["outer"]
    others = [k for k in range(d["n_outer"]) if k != j]
    if len(others) > 1:
        raise PlotError(f"{res.path}: robust-vs draws one or two outer keys; the design has {d['n_outer']}")
    if others:
        other = others[0]
        groups = [(v, outer[:, other] == v) for v in np.unique(outer[:, other])]
    else:
        other, groups = None, [(None, np.ones(outer.shape[0], dtype=bool))]
    short = QUANTITIES[d["quantity"]][2]
    colors = _group_colors(len(groups), COLORS[d["quantity"]])
    with style():
        fig, axes = _new_figure(SIZE_SINGLE)
        ax = axes[0][0]
        for (value, sel), color in zip(groups, colors):
            order = np.argsort(outer[sel, j], kind="stable")
            x = outer[sel, j][order]
            tag = "" if other is None else f", {_short_name(res, names[other])} = {_tick_text(value)} {units[other]}"
            ax.fill_between(x, d["low"][sel][order], d["high"][sel][order], color=color, alpha=0.2, linewidth=0,
                            label=f"{d['low_level'] * 100:g}-{d['high_level'] * 100:g} % quantiles{tag}",
                            gid="band")
            ax.plot(x, d["mean"][sel][order], color=color, marker="o", label=f"mean{tag}", gid="mean")
            if d["q05"] is not None:
                ax.plot(x, d["q05"][sel][order], color=color, linestyle="--", label=f"5 % quantile{tag}",
                        gid="q05")
        ax.set_xlabel(_param_label(res, names[j], units[j]))
        ax.set_ylabel(f"{_mathlabel(short)} [N]")
        if _is_logspaced(np.unique(outer[:, j])):
            ax.set_xscale("log")
        counts = d["count"]
        notes = [f"inner samples per outer point: {_count_range(counts)}"]
        _title(fig, res, f"robust {short} over the outer grid")
        _legends_below(fig, [(ax, notes)])
    return fig


# The 95 % interval of a Spearman coefficient (engine/io/spearman_interval.h): Fisher z with the
# standard error of Fieller, Hartley & Pearson (1957), se = sqrt(1.06 / (n - 3)).
NORMAL_QUANTILE_975 = 1.959964
SPEARMAN_VARIANCE_FACTOR = 1.06


def spearman_interval(rho, n):
    """(low, high) arrays: tanh(atanh(rho) -/+ 1.959964 sqrt(1.06 / (n - 3))); NaN where n < 4
    or rho is NaN, [rho, rho] where |rho| >= 1. The engine stores the same in
    /summary/spearman_*_ci; this serves files without it (version 1)."""
    rho = np.asarray(rho, dtype=float)
    n = np.broadcast_to(np.asarray(n, dtype=float), rho.shape)
    low = np.full(rho.shape, np.nan)
    high = np.full(rho.shape, np.nan)
    ok = (n >= 4) & np.isfinite(rho)
    perfect = ok & (np.abs(rho) >= 1)
    inner = ok & ~perfect
    half = NORMAL_QUANTILE_975 * np.sqrt(SPEARMAN_VARIANCE_FACTOR / (n[inner] - 3))
    z = np.arctanh(rho[inner])
    low[inner], high[inner] = np.tanh(z - half), np.tanh(z + half)
    low[perfect] = high[perfect] = rho[perfect]
    return low, high


def spearman_noise_level(n):
    """|rho| below which the 95 % interval over n rows contains 0 (NaN if n < 4)."""
    if n < 4:
        return float("nan")
    return float(np.tanh(NORMAL_QUANTILE_975 * np.sqrt(SPEARMAN_VARIANCE_FACTOR / (n - 3))))


def sensitivity_data(res, q, n_parameters):
    """rho, n and (low, high) of quantity q's Spearman coefficients: the stored
    /summary/spearman_*_n and _ci where the file has them, else n = /summary/<quantity>/count
    (the rows every coefficient is over when the parameters are finite in every ok row, as
    buckle samples them) and the interval computed from rho and n."""
    path = "/summary/spearman_F_max" + ("_eigen" if q == "eigen" else "")
    rho = np.asarray(res.read(path), dtype=float)
    if rho.shape != (n_parameters,):
        raise PlotError(f"{res.path}: {path} has shape {rho.shape}, expected [{n_parameters}]")
    if res.has(path + "_n"):
        n = np.asarray(res.read(path + "_n"), dtype=np.int64)
        if n.shape != (n_parameters,):
            raise PlotError(f"{res.path}: {path}_n has shape {n.shape}, expected [{n_parameters}]")
    else:
        n = np.full(n_parameters, int(res.read(f"/summary/{QUANTITIES[q][1]}/count")), dtype=np.int64)
    if res.has(path + "_ci"):
        ci = np.asarray(res.read(path + "_ci"), dtype=float)
        if ci.shape != (n_parameters, 2):
            raise PlotError(f"{res.path}: {path}_ci has shape {ci.shape}, expected [{n_parameters}, 2]")
        low, high = ci[:, 0], ci[:, 1]
    else:
        low, high = spearman_interval(rho, n)
    return rho, n, low, high


def _n_text(ns):
    ns = sorted(set(int(v) for v in ns))
    return f"{ns[0]}" if len(ns) == 1 else f"{ns[0]}-{ns[-1]}"


def plot_sensitivity(res, quantity="auto"):
    """Ranked bars of the Spearman rank correlations of /summary, each with its 95 % interval
    (Fisher z) as an error bar, over a shaded band of the |rho| that cannot be told from 0 with
    this many rows."""
    quantities = resolve_quantities(res, quantity)
    names = res.parameter_names()
    if not names:
        raise PlotError(f"{res.path}: no varied parameters (/samples/parameter_names is empty)")
    data = {q: sensitivity_data(res, q, len(names)) for q in quantities}
    primary = data[quantities[0]][0]
    key = np.where(np.isfinite(primary), -np.abs(primary), np.inf)
    order = np.argsort(key, kind="stable")   # largest |rho| first, undefined last
    n = len(names)
    height = 0.8 / len(quantities)
    # One band per distinct n (the smallest n of a quantity: its widest band), drawn once.
    bands = {}
    for q in quantities:
        counts = data[q][1][np.isfinite(data[q][0])]
        if counts.size and counts.min() >= 4:
            bands.setdefault(int(counts.min()), []).append(q)
    with style():
        fig, axes = _new_figure(SIZE_SINGLE)
        ax = axes[0][0]
        ypos = np.arange(n)
        for k, (band_n, qs) in enumerate(sorted(bands.items(), reverse=True)):
            c = spearman_noise_level(band_n)
            which = "" if len(bands) == 1 else f" ({', '.join(QUANTITIES[q][2] for q in qs)}, n = {band_n})"
            ax.axvspan(-c, c, color="0.88" if k == 0 else "0.78", zorder=0, linewidth=0,
                       label=f"|rho| < {c:.2f}: not distinguishable from 0{which}", gid=f"noise_band_{band_n}")
        # One legend entry for the error bars (all black) when every quantity has the same n.
        interval_ns = {q: data[q][1][np.isfinite(data[q][2]) & np.isfinite(data[q][3])] for q in quantities}
        one_n = len({_n_text(v) for v in interval_ns.values() if v.size}) <= 1
        labelled = False
        for k, q in enumerate(quantities):
            rho, counts, low, high = (a[order] for a in data[q])
            offs = ypos + (k - (len(quantities) - 1) / 2) * height
            count = int(res.read(f"/summary/{QUANTITIES[q][1]}/count"))
            ax.barh(offs, np.nan_to_num(rho, nan=0.0), height=height * 0.9, color=COLORS[q],
                    label=f"{QUANTITIES[q][3]} (n = {count})", gid=f"bars_{q}", zorder=2)
            have = np.isfinite(low) & np.isfinite(high) & np.isfinite(rho)
            if have.any():
                label = f"95 % interval (Fisher z, n = {_n_text(counts[have])})"
                if not one_n:
                    label += f", {QUANTITIES[q][2]}"
                elif labelled:
                    label = "_nolegend_"
                labelled = True
                bars = ax.errorbar(rho[have], offs[have], xerr=[rho[have] - low[have], high[have] - rho[have]],
                                   fmt="none", ecolor="black", elinewidth=0.9, capsize=2.0, zorder=3, label=label)
                bars.lines[2][0].set_gid(f"interval_{q}")
            for y, v, lo, hi in zip(offs, rho, low, high):
                if not np.isfinite(v):
                    ax.text(0.02, y, "undefined", va="center", ha="left", fontsize=7, gid="bar_value")
                    continue
                end = (hi if v >= 0 else lo) if np.isfinite(lo) and np.isfinite(hi) else v
                ax.text(end + (0.02 if v >= 0 else -0.02), y, f"{v:+.2f}", va="center",
                        ha="left" if v >= 0 else "right", fontsize=7, gid="bar_value")
        ax.set_yticks(ypos)
        ax.set_yticklabels([_short_name(res, names[i]) for i in order])
        ax.invert_yaxis()
        ax.axvline(0.0, color="black", linewidth=0.8)
        ax.set_xlim(-1.15, 1.15)
        ax.set_xlabel("Spearman rank correlation with F_max [-]")
        ax.set_ylabel("varied parameter")
        _title(fig, res, "sensitivity of F_max (/summary, ranked by |rho|)")
        _legends_below(fig, [(ax, [])], ncol=1)
    return fig


MORRIS_QUANTITIES = (
    # /summary/morris/<group>, label
    ("F_max_N", r"$F_\mathrm{max}$ (ramp)"),
    ("F_max_eigen_N", r"$F_\mathrm{max,eigen}$ (frozen-load boundary)"),
    ("F_adm_passive_N", r"$F_\mathrm{adm}$ (passive ramp)"),
)


def morris_data(res):
    """{group: (mu_star, sigma, low, high, count)} of /summary/morris, for the outputs with at
    least one counted effect; PlotError if the file has no /summary/morris."""
    if not res.has("/summary/morris"):
        raise PlotError(f"{res.path}: group /summary/morris is missing (only morris studies have it; "
                        f"study_kind {res.study_kind})")
    n = len(res.parameter_names())
    out = {}
    for group, _ in MORRIS_QUANTITIES:
        g = f"/summary/morris/{group}"
        mu_star = np.asarray(res.read(g + "/mu_star"), dtype=float)
        sigma = np.asarray(res.read(g + "/sigma"), dtype=float)
        count = np.asarray(res.read(g + "/count"), dtype=np.int64)
        ci = np.asarray(res.read(g + "/mu_star_ci"), dtype=float)
        if mu_star.shape != (n,) or sigma.shape != (n,) or count.shape != (n,) or ci.shape != (n, 2):
            raise PlotError(f"{res.path}: {g} does not hold one entry per parameter ({n})")
        if (count > 0).any():
            out[group] = (mu_star, sigma, ci[:, 0], ci[:, 1], count)
    if not out:
        raise PlotError(f"{res.path}: /summary/morris has no counted elementary effects yet")
    return out


def plot_morris(res):
    """Morris screening (/summary/morris): per output with effects, sigma against mu* of every
    parameter, labelled, with mu*'s 95 % bootstrap interval as a horizontal error bar. Far right:
    influential; high: nonlinear or interacting (the line sigma = mu* for reference)."""
    data = morris_data(res)
    names = res.parameter_names()
    levels = int(res.read("/summary/morris/levels"))
    trajectories = int(res.read("/summary/morris/trajectories"))
    bootstrap = int(res.read("/summary/morris/bootstrap"))
    groups = [g for g, _ in MORRIS_QUANTITIES if g in data]
    labels = dict(MORRIS_QUANTITIES)
    with style():
        fig, axes = _new_figure((SIZE_SINGLE[0], SIZE_SINGLE[1] * (0.55 + 0.45 * len(groups))), len(groups), 1)
        for k, group in enumerate(groups):
            ax = axes[k][0]
            mu_star, sigma, low, high, count = data[group]
            have = np.isfinite(mu_star)
            y = np.nan_to_num(sigma, nan=0.0)
            ax.plot(mu_star[have], y[have], linestyle="none", marker="o", markersize=4, color=COLORS["eigen"]
                    if group == "F_max_eigen_N" else COLORS["ramp"], zorder=3,
                    label=f"parameter (effects per parameter: {_n_text(count[have])})", gid=f"points_{group}")
            ci = have & np.isfinite(low) & np.isfinite(high)
            if ci.any():
                bars = ax.errorbar(mu_star[ci], y[ci], xerr=[mu_star[ci] - low[ci], high[ci] - mu_star[ci]], fmt="none",
                                   ecolor="black", elinewidth=0.9, capsize=2.0, zorder=2,
                                   label=f"95 % interval of mu* (bootstrap, {bootstrap} resamples)")
                bars.lines[2][0].set_gid(f"interval_{group}")
            right = np.where(ci, high, mu_star)  # the interval's end where there is one
            x_top = max(float(right[have].max()), 1e-12)
            y_top = max(float(y[have].max()), 1e-3 * x_top, 1e-12)
            d = min(x_top, y_top) * 1.08
            ax.plot([0, d], [0, d], color="0.6", linestyle=":", linewidth=1.0, label="sigma = mu*", gid="diagonal")
            # labels in order of mu*, staggered upwards so that neighbours do not print over each other
            for k, j in enumerate(sorted(np.flatnonzero(have), key=lambda j: (mu_star[j], j))):
                ax.annotate(_short_name(res, names[j]), (mu_star[j], y[j]), xytext=(3, 3 + 7 * (k % 4)),
                            textcoords="offset points", fontsize=6.5, gid="label")
            ax.set_xlim(left=0, right=1.25 * x_top)
            ax.set_ylim(bottom=0, top=1.3 * y_top)
            ax.set_xlabel(f"mu* of {labels[group]} [N per unit level]")
            ax.set_ylabel("sigma [N per unit level]")
        _title(fig, res, f"Morris screening: {trajectories} trajectories, {levels} levels (/summary/morris)")
        _legends_below(fig, [(axes[k][0], []) for k in range(len(groups))], ncol=1)
    return fig


def _objective_label(res):
    """The optimisation objective in words and units, from the study text the file stores
    ([optimize] objective, robust, quantile, inner_samples; defaults as
    engine/study/optimize_definition.h): every objective is an F_max in N."""
    study = _study_toml(res)
    if study is None:
        return "objective [N]"
    opt = study.get("optimize", {})
    quantity = {"eigen": r"$F_\mathrm{max,eigen}$", "ramp": r"ramp $F_\mathrm{max}$"}.get(
        opt.get("objective", "eigen"), "objective")
    robust = opt.get("robust", "none")
    inner = opt.get("inner_samples", 32)
    if robust == "quantile":
        quantity = f"{100 * opt.get('quantile', 0.05):g} % quantile of {quantity} ({inner} samples)"
    elif robust in ("mean", "min"):
        quantity = f"{robust} of {quantity} ({inner} samples)"
    return f"objective: {quantity} [N]"


def plot_history(res, direction="auto"):
    """Optimisation objective and best-so-far versus evaluation (/optimization/history)."""
    if not res.has("/optimization"):
        raise PlotError(f"{res.path}: group /optimization is missing (only optimization studies have it)")
    h = "/optimization/history"
    n = int(res.attr(h, "length"))
    if n <= 0:
        raise PlotError(f"{res.path}: {h} has no evaluations yet (attribute length = 0)")
    obj = np.asarray(res.read(h + "/objective"), dtype=float)[:n]
    fmax = np.asarray(res.read(h + "/F_max_N"), dtype=float)[:n]
    status = np.asarray(res.read(h + "/status"))[:n]
    best_obj = res.scalar("/optimization/best/objective")
    best_F = res.scalar("/optimization/best/F_max_N")
    best_conf = res.scalar("/optimization/best/F_max_confirmed_N")
    ok = (status == b"ok") & np.isfinite(obj)
    err = status == b"error"
    if direction == "auto":
        # The schema does not say whether the objective is minimised or maximised: infer it from
        # /optimization/best/objective (minimise if undecidable, NLopt's convention).
        direction = "min"
        if ok.any() and math.isfinite(best_obj):
            lo, hi = obj[ok].min(), obj[ok].max()
            if abs(best_obj - hi) < abs(best_obj - lo):
                direction = "max"
    evals = np.arange(1, n + 1)
    best_so_far = np.full(n, np.nan)
    best_idx = np.full(n, -1)
    cur, cur_i = np.nan, -1
    for i in range(n):
        if ok[i] and (not np.isfinite(cur) or (obj[i] < cur if direction == "min" else obj[i] > cur)):
            cur, cur_i = obj[i], i
        best_so_far[i], best_idx[i] = cur, cur_i
    names = [_text(v) for v in res.read(h + "/variable_names")]
    F_cr = res.F_cr
    with style():
        fig, axes = _new_figure(SIZE_TALL, 2, 1, sharex=True)
        ax, fx = axes[0][0], axes[1][0]
        ax.plot(evals[ok], obj[ok], linestyle="none", marker="o", markersize=3.5, color="#1f77b4",
                label=f"objective per evaluation ({int(ok.sum())} ok)", gid="objective")
        ax.step(evals, best_so_far, where="post", color="#d62728",
                label=f"best so far ({direction}imum)", gid="best_so_far")
        if math.isfinite(best_obj):
            ax.axhline(best_obj, color="#555555", linestyle=":", linewidth=1.0,
                       label=f"/optimization/best objective = {best_obj:.6g}", gid="best")
        if err.any():
            _bottom_markers(ax, evals[err], f"evaluation error (status error): {int(err.sum())}",
                            COLORS["error"], "x", "error")
        ax.margins(y=0.12)
        ax.set_ylabel(_objective_label(res))
        fok = (status == b"ok") & np.isfinite(fmax)
        fx.plot(evals[fok], fmax[fok], linestyle="none", marker="o", markersize=3.5, color="#1f77b4",
                label=r"$F_\mathrm{max}$ per evaluation", gid="F_max")
        fb = np.where(best_idx >= 0, fmax[np.maximum(best_idx, 0)], np.nan)
        fx.step(evals, fb, where="post", color="#d62728", label=r"$F_\mathrm{max}$ of the best so far",
                gid="F_max_best_so_far")
        if math.isfinite(best_conf):
            fx.axhline(best_conf, color="#2ca02c", linestyle="--", linewidth=1.0,
                       label=f"best design, confirmation run: {best_conf:.0f} N"
                             + (f" (as found: {best_F:.0f} N)" if math.isfinite(best_F) else ""),
                       gid="F_max_confirmed")
        fx.axhline(F_cr, color=COLORS["F_cr"], linestyle=":", linewidth=1.0,
                   label=rf"$F_\mathrm{{cr}}$ (nominal) = {F_cr:.0f} N", gid="F_cr")
        if err.any():
            _bottom_markers(fx, evals[err], f"evaluation error (status error): {int(err.sum())}",
                            COLORS["error"], "x", "error")
        fx.margins(y=0.12)
        fx.set_xlabel("evaluation [-]")
        fx.set_ylabel(r"$F_\mathrm{max}$ [N]")
        fx.secondary_yaxis("right", functions=(lambda F: F / F_cr, lambda r: r * F_cr)).set_ylabel(
            rf"$F_\mathrm{{max}}$ / $F_\mathrm{{cr}}$ [-] (nominal $F_\mathrm{{cr}}$ = {F_cr:.0f} N)")
        fx.xaxis.set_major_locator(MaxNLocator(integer=True))
        _title(fig, res, f"optimisation history, {n} evaluations of {len(names)} design variables",
               _optimization_varied_text(res))
        _legends_below(fig, [(ax, []), (fx, [])])
    return fig


# ----------------------------------------------------------------------------------- output


SOBOL_LABELS = {"F_max_N": "F_max (ramp)", "F_max_eigen_N": "F_max,eigen (frozen-load boundary)",
                "F_adm_passive_N": "F_adm (passive ramp)"}


def sobol_outputs(res):
    """The outputs /summary/sobol holds indices of, in the file's order."""
    if not res.has("/summary/sobol"):
        raise PlotError(f"{res.path}: no /summary/sobol (study_kind {res.study_kind}; "
                        "Sobol indices come from [sweep] method = \"sobol\")")
    return [name for name in SOBOL_LABELS if res.has(f"/summary/sobol/{name}")]


def sobol_data(res, name, n_parameters):
    """first_order, total and their (n, 2) intervals of /summary/sobol/<name>, and the groups used
    and dropped."""
    g = f"/summary/sobol/{name}"
    out = {}
    for key, shape in (("first_order", (n_parameters,)), ("total", (n_parameters,)),
                       ("first_order_ci", (n_parameters, 2)), ("total_ci", (n_parameters, 2))):
        out[key] = np.asarray(res.read(f"{g}/{key}"), dtype=float)
        if out[key].shape != shape:
            raise PlotError(f"{res.path}: {g}/{key} has shape {out[key].shape}, expected {list(shape)}")
    out["used"] = int(res.read(f"{g}/groups_used"))
    out["dropped"] = int(res.read(f"{g}/groups_dropped"))
    return out


def plot_sobol(res, name):
    """Horizontal bars of the first-order (Saltelli) and total (Jansen) Sobol index of every
    parameter for output `name`, each with its 95 % bootstrap interval as an error bar, ranked by
    the total index."""
    names = res.parameter_names()
    d = sobol_data(res, name, len(names))
    key = np.where(np.isfinite(d["total"]), -d["total"], np.inf)
    order = np.argsort(key, kind="stable")   # largest total index first, undefined last
    ypos = np.arange(len(names))
    height = 0.4
    n_base = int(res.read("/summary/sobol/base_size"))
    with style():
        fig, axes = _new_figure(SIZE_SINGLE)
        ax = axes[0][0]
        for k, (what, label, color) in enumerate((("first_order", "first order S_j (Saltelli 2010)", COLORS["F_adm"]),
                                                  ("total", "total ST_j (Jansen 1999)", COLORS["F_max"]))):
            v, ci = d[what][order], d[what + "_ci"][order]
            offs = ypos + (k - 0.5) * height
            ax.barh(offs, np.nan_to_num(v, nan=0.0), height=height * 0.9, color=color, label=label,
                    gid=f"bars_{what}", zorder=2)
            have = np.isfinite(v) & np.isfinite(ci[:, 0]) & np.isfinite(ci[:, 1])
            if have.any():
                bars = ax.errorbar(v[have], offs[have], xerr=[v[have] - ci[have, 0], ci[have, 1] - v[have]],
                                   fmt="none", ecolor="black", elinewidth=0.9, capsize=2.0, zorder=3,
                                   label="95 % bootstrap interval" if k == 0 else "_nolegend_")
                bars.lines[2][0].set_gid(f"interval_{what}")
        ax.set_yticks(ypos)
        ax.set_yticklabels([_short_name(res, names[i]) for i in order])
        ax.invert_yaxis()
        ax.axvline(0.0, color="black", linewidth=0.8)
        ax.set_xlabel(f"Sobol index of {SOBOL_LABELS[name]} [-]")
        ax.set_ylabel("varied parameter")
        short = SOBOL_LABELS[name].split(" ")[0]
        _title(fig, res, f"Sobol indices of {short} (N = {n_base}; groups {d['used']} used, {d['dropped']} dropped)")
        _legends_below(fig, [(ax, [])], ncol=1)
    return fig


def save(fig, path, fmt):
    with style():
        fig.savefig(path, format=fmt, dpi=DPI, metadata=METADATA[fmt])
    return path


def _safe(name):
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name)


def output_path(res, out_dir, plot, fmt, *parts):
    directory = out_dir if out_dir is not None else (os.path.dirname(os.path.abspath(res.path)))
    os.makedirs(directory, exist_ok=True)
    name = "_".join([res.stem, plot, *(_safe(p) for p in parts if p)])
    return os.path.join(directory, f"{name}.{fmt}")


def _qsuffix(res, quantity):
    """Non-default quantity choices get a suffix so they do not overwrite the default plot."""
    if quantity in (None, "auto") or [quantity] == resolve_quantities(res, "auto"):
        return ""
    return quantity


def _trajectory_name(res, sample):
    """'' for a one-sample study, else sample<I>."""
    n_samples = res.f.attrs.get("n_samples")
    if n_samples is None:
        raise PlotError(f"{res.path}: missing root attribute n_samples")
    return "" if int(n_samples) == 1 else f"sample{sample}"


def make_plots(res, command, args):
    """Make the plots of one command; returns the list of (path, figure)."""
    fmt = args.format
    out = args.out
    done = []

    def emit(fig, plot, *parts):
        path = output_path(res, out, plot, fmt, *parts)
        save(fig, path, fmt)
        done.append((path, fig))

    if command == "trajectory":
        sample = args.sample
        if sample is None:
            traces = res.traces()
            sample = traces[0]["sample_index"] if traces else None
        fig = plot_trajectory(res, sample)
        emit(fig, "trajectory", _trajectory_name(res, sample))
    elif command == "fmax-vs":
        fig = plot_fmax_vs(res, args.param, args.quantity)   # a tied key names its column
        emit(fig, "fmax-vs", res.parameter_names()[res.column(args.param)], _qsuffix(res, args.quantity))
    elif command == "fmax-map":
        fig = plot_fmax_map(res, args.p1, args.p2, args.quantity)
        names = res.parameter_names()
        emit(fig, "fmax-map", names[res.column(args.p1)], names[res.column(args.p2)],
             _qsuffix(res, args.quantity))
    elif command == "fmax-hist":
        emit(plot_fmax_hist(res, args.quantity), "fmax-hist", _qsuffix(res, args.quantity))
    elif command == "sensitivity":
        emit(plot_sensitivity(res, args.quantity), "sensitivity", _qsuffix(res, args.quantity))
    elif command == "sobol":
        for name in sobol_outputs(res):
            emit(plot_sobol(res, name), "sobol", name)
    elif command == "history":
        emit(plot_history(res, args.direction), "history")
    elif command == "robust-vs":
        fig = plot_robust_vs(res, args.param, args.quantity)
        emit(fig, "robust-vs", res.parameter_names()[res.column(args.param)], _qsuffix(res, args.quantity))
    elif command == "morris":
        emit(plot_morris(res), "morris")
    elif command == "all":
        for cmd, extra in plan_all(res):
            sub = argparse.Namespace(**vars(args))
            for k, v in extra.items():
                setattr(sub, k, v)
            done.extend(make_plots(res, cmd, sub))
    else:  # pragma: no cover
        raise PlotError(f"unknown command {command}")
    return done


def plan_all(res):
    """The plots that fit the file: [(command, extra arguments)]."""
    plan = []
    names = res.parameter_names()
    kind = res.study_kind
    if res.has("/optimization"):
        h = res.f.get("/optimization/history")
        if h is not None and int(h.attrs.get("length", 0)) > 0:
            plan.append(("history", {"direction": "auto"}))
    done, ok, err = res.rows()
    if (kind == "grid" or kind in RANDOM_KINDS) and done.any():
        if kind != "grid":
            plan.append(("fmax-hist", {}))
            if names:
                plan.append(("sensitivity", {}))
        for name in names:
            plan.append(("fmax-vs", {"param": name}))
        if kind == "grid" and 2 <= len(names) <= 3:
            for i in range(len(names)):
                for j in range(i + 1, len(names)):
                    plan.append(("fmax-map", {"p1": names[i], "p2": names[j]}))
    if res.has("/summary/sobol") and done.any():
        plan.append(("sobol", {}))
    if kind == "nested" and res.has("/summary/nested") and done.any():
        n_outer = res.dataset("/summary/nested/outer_values").shape[1]
        if n_outer <= 2:  # (no fmax-hist: it would pool the outer points' designs)
            for name in names[:n_outer]:
                plan.append(("robust-vs", {"param": name}))
    if kind == "morris" and res.has("/summary/morris") and done.any():
        plan.append(("morris", {}))
    if res.has("/traces"):
        for s in sorted({t["sample_index"] for t in res.traces()}):
            plan.append(("trajectory", {"sample": s}))
    if not plan:
        raise PlotError(f"{res.path}: nothing to plot (study_kind {kind}, {int(done.sum())} completed "
                        "rows, no traces, no optimization history)")
    return plan


def build_parser():
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--out", metavar="DIR", default=None,
                        help="output directory (default: next to the results file)")
    common.add_argument("--format", choices=FORMATS, default="png", help="image format (default png)")
    quantity = argparse.ArgumentParser(add_help=False)
    quantity.add_argument("--quantity", choices=("auto", "ramp", "eigen", "both"), default="auto",
                          help="F_max_N (ramp), F_max_eigen_N (eigen) or both; auto: ramp unless "
                               "the study evaluated eigen only")
    p = argparse.ArgumentParser(prog="plot.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    s = sub.add_parser("trajectory", parents=[common], help="paper Fig. 4a/4b from the traces")
    s.add_argument("file")
    s.add_argument("--sample", type=int, default=None, help="global sample index (default: first traced)")
    s = sub.add_parser("fmax-vs", parents=[common, quantity], help="F_max versus one varied parameter")
    s.add_argument("file")
    s.add_argument("param", help="a varied study key or a key tied to one, e.g. model.support_B.k_r_z")
    s = sub.add_parser("fmax-map", parents=[common, quantity], help="heat map over two varied parameters")
    s.add_argument("file")
    s.add_argument("p1", help="x: a varied study key or a key tied to one")
    s.add_argument("p2", help="y: another varied parameter")
    s = sub.add_parser("fmax-hist", parents=[common, quantity], help="histogram and empirical CDF")
    s.add_argument("file")
    s = sub.add_parser("sensitivity", parents=[common, quantity], help="Spearman rank correlations")
    s.add_argument("file")
    s = sub.add_parser("sobol", parents=[common], help="Sobol indices of a sobol study")
    s.add_argument("file")
    s = sub.add_parser("history", parents=[common], help="optimisation history")
    s.add_argument("file")
    s.add_argument("--direction", choices=("auto", "min", "max"), default="auto",
                   help="whether the objective is minimised or maximised (auto: from /optimization/best)")
    s = sub.add_parser("robust-vs", parents=[common, quantity],
                       help="nested design: mean and quantile band of F_max per outer point")
    s.add_argument("file")
    s.add_argument("param", help="an outer key ([[sweep.outer]]) of the nested study")
    s = sub.add_parser("morris", parents=[common], help="Morris screening: mu* against sigma")
    s.add_argument("file")
    s = sub.add_parser("all", parents=[common], help="every plot that fits the file")
    s.add_argument("file")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    defaults = {"quantity": "auto", "sample": None, "direction": "auto"}
    for k, v in defaults.items():
        if not hasattr(args, k):
            setattr(args, k, v)
    try:
        with Results(args.file) as res:
            for path, _ in make_plots(res, args.command, args):
                print(path)
    except PlotError as e:
        sys.stderr.write(f"plot.py: error: {' '.join(str(e).split())}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
