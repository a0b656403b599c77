"""The issue-5 plots, shared by scripts/demo.py (out/) and scripts/doc_plots.py (the FMU's documentation):
each is (file name, caption, matplotlib figure), axes labelled with units."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DEMO_SIZE = (8.0, 4.8)  # inches
DOC_SIZE = (6.0, 3.6)


def _ms(t):
    return np.asarray(t) * 1e3


def _mark_instants(ax, op, color):
    for t, what, ls in ((op.trip_time, "release", ":"), (op.separation, "separation", "--"),
                        (op.full_open, "full opening", "-.")):
        if not math.isnan(t):
            ax.axvline(t * 1e3, color=color, ls=ls, lw=0.8, alpha=0.7)


def angle(openings, size):
    fig, ax = plt.subplots(figsize=size)
    for op, color, style in zip(openings, ("C0", "C1"), ("--", "-")):
        ax.plot(_ms(op.t), np.degrees(op.y["contact.angle"]), color=color, ls=style, label=op.label)
        _mark_instants(ax, op, color)
    op = openings[0]
    ax.set(xlabel="time (ms)", ylabel="contact angle θ_K (deg)",
           title="Instantaneous trip at 1.2 Ii: opening of the moving contact")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    rel = op.trip_time
    cap = (f"Contact opening angle for an instantaneous trip at 1.2 Ii (50 Hz from a current zero, 10 us "
           f"steps), {', '.join(o.label for o in openings)}: latch release {rel * 1e3:.2f} ms, contact "
           f"separation {(op.separation - rel) * 1e3:.2f} ms and full opening "
           f"{(op.full_open - rel) * 1e3:.2f} ms after it ({op.label}), "
           f"{math.degrees(op.final_angle):.1f} deg, gap {op.final_gap * 1e3:.1f} mm. Vertical lines: release "
           f"(dotted), separation (dashed), full opening (dash-dot).")
    return "opening_angle.png", cap, fig


def short_circuit(sc, size):
    fig, ax = plt.subplots(figsize=size)
    t = _ms(sc.t)
    ax.plot(t, np.asarray(sc.prospective) / 1e3, "k--", lw=1, label="prospective current")
    ax.plot(t, np.asarray(sc.current) / 1e3, "C0", label="current")
    ax.set(xlabel="time (ms)", ylabel="current (kA)",
           title="Short circuit: 20 kA prospective, 400 V, pf 0.25")
    ax.grid(alpha=0.3)
    a2 = ax.twinx()
    a2.plot(t, sc.voltage, "C3", lw=1, label="pole voltage")
    a2.set_ylabel("pole voltage (V)", color="C3")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = a2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper right", fontsize="small")
    fig.tight_layout()
    cap = (f"Short circuit through the voltage-coupled master (10 us steps): peak {sc.peak / 1e3:.1f} kA "
           f"against {max(abs(x) for x in sc.prospective) / 1e3:.1f} kA prospective, arcing "
           f"{sc.arcing_time * 1e3:.2f} ms, break time {sc.break_time * 1e3:.2f} ms, peak arc voltage "
           f"{sc.u_arc_peak:.0f} V.")
    return "short_circuit.png", cap, fig


def forces(sc, size):
    fig, ax = plt.subplots(figsize=size)
    t = _ms(sc.t)
    for name, label in (("contact.force", "contact force F_K"), ("force.holm", "Holm F_Holm"),
                        ("force.lorentz", "Lorentz (loop) F_L"), ("force.electrodynamic", "electrodynamic F_ed")):
        if name in sc.extra:
            ax.plot(t, sc.extra[name], label=label)
    ax.set(xlabel="time (ms)", ylabel="force (N)", title="Forces on the moving contact during the short circuit")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    cap = ("Contact pressure force and the electrodynamic repulsion (Holm constriction + loop Lorentz force, "
           "Eqs. (14)-(16)) during the 20 kA prospective short circuit.")
    return "forces.png", cap, fig


def velocity(rigid, flexible, size):
    fig, ax = plt.subplots(figsize=size)
    for op, color, style in ((rigid, "C1", "-"), (flexible, "C0", "--")):  # dashed: both show where equal
        ax.plot(_ms(op.t), op.y["contact.velocity"], color=color, ls=style,
                label=f"{op.label}, max {op.max_speed:.2f} m/s")
    ax.set(xlabel="time (ms)", ylabel="contact speed v_K (m/s)",
           title="Flexible against rigid mechanism (1.2 Ii trip)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    cap = (f"Speed of the contact point K, flexible and rigid mechanism on the same trip: maximum "
           f"{flexible.max_speed:.2f} against {rigid.max_speed:.2f} m/s (paper Table 1: 2.59 against 2.97 m/s).")
    return "velocity_flexible_rigid.png", cap, fig


def _titles(figs):
    for _, _, fig in figs:
        for ax in fig.axes:
            ax.title.set_fontsize("medium")
        fig.tight_layout()
    return figs


def figures(rigid, flexible, sc, size=DEMO_SIZE):
    """The four issue-5 plots from scenario (b) rigid and flexible and scenario (c)."""
    return _titles([angle([flexible, rigid], size), short_circuit(sc, size), forces(sc, size),
                    velocity(rigid, flexible, size)])
