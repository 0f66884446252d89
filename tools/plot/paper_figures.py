"""The figures shared by plot_run.py (glider-sim CSV) and plot_log.py (LCM flight log).

Laid out like the paper's Figures 6-8: orientation, displacement in x/y/z, and the path (3-D, x-z
and x-y). Each figure draws a list of Tracks, so that a flight log can show the estimate over the
truth, and the depth sensor and GPS fixes where they exist. A track holds a dict of numpy arrays in
SI units (t [s], x y z [m], phi theta psi [rad]); an axis draws the tracks that have its key.
Depth z is positive down (NED); the plots draw it downwards as the paper does.
"""
from collections import namedtuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110
LINE = {"lw": 1.0}
GRID_ALPHA = 0.4

# label: legend text ("" for a lone track); data: dict of arrays with "t"; style: matplotlib kwargs.
Track = namedtuple("Track", "label data style", defaults=({},))

# A vertical line at time t [s] on every time axis, labelled on the top one.
Event = namedtuple("Event", "t label color")


def save(fig, out):
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def _draw(ax, tracks, xkey, ykey, transform=None):
    """Draws every track that has both keys; returns how many it drew."""
    n = 0
    for tr in tracks:
        if xkey not in tr.data or ykey not in tr.data or len(tr.data[ykey]) == 0:
            continue
        y = tr.data[ykey] if transform is None else transform(tr.data[ykey])
        ax.plot(tr.data[xkey], y, label=tr.label or None, **{**LINE, **tr.style})
        n += 1
    return n


MAX_EVENT_LABELS = 40  # beyond this (a flapping condition) the lines alone are drawn


def mark_events(axes, events):
    """Supervisor events as vertical lines on each axis, the names on the first."""
    for i, ax in enumerate(axes):
        for ev in events:
            ax.axvline(ev.t, color=ev.color, lw=0.8, ls="--", alpha=0.8)
            if i == 0 and len(events) <= MAX_EVENT_LABELS:
                ax.annotate(ev.label, (ev.t, 1.0), xycoords=("data", "axes fraction"),
                            rotation=90, va="top", ha="right", fontsize=7, color=ev.color)


def _legend(ax):
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=8, loc="best")


def time_panels(tracks, rows, out, title, events=(), invert=(), figsize=(8, 7)):
    """One panel per (key, ylabel, transform) row against t; invert names keys drawn downwards."""
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=figsize, squeeze=False)
    axes = axes[:, 0]
    for ax, (key, label, transform) in zip(axes, rows):
        _draw(ax, tracks, "t", key, transform)
        ax.set_ylabel(label)
        ax.grid(True, alpha=GRID_ALPHA)
        if key in invert:
            ax.invert_yaxis()
        _legend(ax)
    mark_events(axes, events)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    save(fig, out)


def unwrapped_deg(a):
    # Yaw unwrapped so that a turn through +-180 deg reads as one curve.
    return np.degrees(np.unwrap(a))


def plot_orientation(tracks, out, events=()):
    """phi, theta, psi [deg] against t (paper Fig. 6, right)."""
    time_panels(tracks, [("phi", r"roll $\phi$ [deg]", np.degrees),
                         ("theta", r"pitch $\theta$ [deg]", np.degrees),
                         ("psi", r"yaw $\psi$ [deg]", unwrapped_deg)],
                out, "Orientation (cf. paper Fig. 6)", events)


def plot_position(tracks, out, events=()):
    """x, y, z [m] against t (paper Fig. 7)."""
    time_panels(tracks, [("x", "x north [m]", None), ("y", "y east [m]", None),
                         ("z", "z depth [m]", None)],
                out, "Displacement in x, y and z (cf. paper Fig. 7)", events, invert=("z",))


def plot_path(tracks, out):
    """3-D path, x-z and x-y projections (paper Fig. 8)."""
    fig = plt.figure(figsize=(14, 4.8))
    ax3 = fig.add_subplot(1, 3, 1, projection="3d")
    for tr in tracks:
        if all(k in tr.data for k in "xyz"):
            ax3.plot(tr.data["x"], tr.data["y"], tr.data["z"], label=tr.label or None,
                     **{**LINE, **tr.style})
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.invert_zaxis()
    ax3.set_title("3-D path")
    axz = fig.add_subplot(1, 3, 2)
    _draw(axz, tracks, "x", "z")
    axz.invert_yaxis()
    axz.set_xlabel("x [m]")
    axz.set_ylabel("z depth [m]")
    axz.set_title("x-z")
    axz.grid(True, alpha=GRID_ALPHA)
    axy = fig.add_subplot(1, 3, 3)
    _draw(axy, tracks, "y", "x")
    axy.set_xlabel("y east [m]")
    axy.set_ylabel("x north [m]")
    axy.set_title("x-y (north up)")
    axy.grid(True, alpha=GRID_ALPHA)
    _legend(axy)
    fig.suptitle("Position (cf. paper Fig. 8)")
    fig.tight_layout(w_pad=4.0)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_actuators(tracks, out, events=()):
    """Rudder [deg], moving mass r_p1 [m], ballast m_b [kg] against t."""
    time_panels(tracks, [("delta_r", r"rudder $\delta_r$ [deg]", np.degrees),
                         ("rp1", r"$r_{p1}$ [m]", None), ("m_b", r"$m_b$ [kg]", None)],
                out, "Actuator positions", events, figsize=(8, 6))
