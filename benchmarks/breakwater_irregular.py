"""The breakwater under a JONSWAP sea: cases/breakwater_irregular.toml (Hm0 = 0.14 m,
Tp = 1.2 s, 400 s), then docs/validation/breakwater_irregular.md: the incident and reflected
spectra at the toe (Mansard & Funke, the gauge array "toe") beside the target, the incident
Hm0 and the reflection coefficient, the sea state at each gauge, the crown-wall pressures'
exceedance (p2%, p0.1% of the impact events) and each block's displacement over the storm,
with figures of the spectra, of the crown-wall events' exceedance and of the blocks' motion.

    python benchmarks/breakwater_irregular.py --threads 1          # the case as it stands
    python benchmarks/breakwater_irregular.py --set fluid.dx=0.02 --set run.t_end=60   # a coarse look
    python benchmarks/breakwater_irregular.py --report OUT.h5      # reports on an existing run

The page's generated part is rewritten; what an existing page holds from its "## Reading"
heading on (the hand-written reading of the run) is kept below it.
"""
import argparse
import datetime
import os
import platform
import tomllib
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from breakwater import run_case  # noqa: E402  (benchmarks/breakwater.py)
from machine import threads_used  # noqa: E402
from results_file import write_keeping_reading  # noqa: E402
from coupling.assemble import sea_of  # noqa: E402
from coupling.spectra import incident_reflected  # noqa: E402
from coupling.summary import displacement_from, event_peaks, summarize  # noqa: E402
from fluid.sea import spectrum  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "breakwater_irregular.toml"
OUT = ROOT / "docs" / "validation"
CROWN = ("p8", "p9", "p10")


def crown_and_blocks(h5, s, tp, path):
    """The figure of the crown-wall events' exceedance (each point's event peaks against the
    share of events exceeding them) and of each block's displacement from its settled pose."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    with h5py.File(h5) as f:
        for n in CROWN:
            t, p = f[f"probes/{n}/t"][:], f[f"probes/{n}/value"][:]
            late = t >= s["pressures"][n]["t0_s"]
            if late.sum() < 3:
                continue
            events = np.sort(event_peaks(p[late], float(np.median(np.diff(t))), tp))[::-1]
            share = np.arange(1, events.size + 1) / (events.size + 1)
            ax.semilogx(share, events / 1e3, ".-", ms=3, lw=0.7, label=f"{n} ({events.size} events)")
        for n, b in s["bodies"].items():
            g = f[f"bodies/{n}"]
            t = g["t"][:]
            k, d = displacement_from(t, g["x"][:], g["z"][:], b["t_waves_s"])
            bx.plot(t[k:], 1e3 * d, lw=0.6, label=n)
    ax.axvline(0.02, color="0.5", lw=0.8, ls="--")
    ax.invert_xaxis()
    ax.set_xlabel("share of events exceeding")
    ax.set_ylabel("event peak (kPa)")
    ax.set_title("crown-wall pressure events (dashed: 2 %)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    bx.set_xlabel("t (s)")
    bx.set_ylabel("displacement from the settled pose (mm)")
    bx.set_title("blocks from t_waves", fontsize=9)
    bx.legend(fontsize=6, ncol=2)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def report(h5, threads=0, t0=None):
    """Write docs/validation/breakwater_irregular.md and its figures from the output ``h5``;
    ``t0``: start every window there (default: when the sea is established at each probe)."""
    s = summarize(h5, t0)
    with h5py.File(h5) as f:
        scene = tomllib.loads(f.attrs["scene"])
        wm, run = scene["wavemaker"], s["run"]
        toe = s["arrays"]["toe"]
        names = toe["gauges"].split(",")
        x = [s["gauges"][n]["x_m"] for n in names]
        series = [(f[f"probes/{n}/t"][:], f[f"probes/{n}/value"][:]) for n in names]
        r = incident_reflected(series, x, wm["depth"], toe["t0_s"], g=scene["run"]["gravity"])
    sea = sea_of(wm, scene["run"]["t_end"], scene["run"]["gravity"])
    fig, ax = plt.subplots(figsize=(8, 4))
    f = np.linspace(0.2, 3.0, 600)
    ax.plot(f, spectrum(f, wm["Hm0"], wm["Tp"], wm["spectrum"], wm.get("gamma") or 1.0), "k", lw=1.5, label="target")
    smooth = max(1, r.f.size // 60)
    kernel = np.ones(smooth) / smooth
    ax.plot(r.f, np.convolve(r.S_incident, kernel, "same"), lw=1, label="incident (measured)")
    ax.plot(r.f, np.convolve(r.S_reflected, kernel, "same"), lw=1, label="reflected (measured)")
    ax.set_xlabel("f (Hz)")
    ax.set_ylabel("S (m²/Hz)")
    ax.set_title(f"toe array {toe['gauges']}, from t = {toe['t0_s']:.1f} s", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT / "breakwater_irregular_spectra.png", dpi=90)
    plt.close(fig)
    lines = ["# Breakwater under a JONSWAP sea", "",
             f"`benchmarks/breakwater_irregular.py`, {datetime.date.today()}, {platform.node()} ({os.cpu_count()} "
             f"cores). Case `cases/breakwater_irregular.toml` as run: dx = {scene['fluid']['dx']:g} m, "
             f"simulated to t = {run['t_s']:.1f} s in {run['steps']} steps, {run['wall_s'] / 60:.1f} min of wall "
             f"time ({threads_used([h5], threads)}), {run.get('fluid_particles', '?')} fluid particles. "
             f"Target: {wm['spectrum']} Hm0 = {wm['Hm0']:g} m, Tp = {wm['Tp']:g} s, {sea.f.size} components over "
             f"{sea.f_min:.3g}-{sea.f_max:.3g} Hz holding {sea.band_share:.1%} of the target's m0.", ""]
    if run["t_s"] < scene["run"]["t_end"] - 1e-6 or run["t_s"] < 100 * wm["Tp"]:
        lines += [f"This run covers {run['t_s'] / wm['Tp']:.0f} peak periods, not the storm of a few hundred waves "
                  "the case is for: its statistics are a first look.", ""]
    lines += ["## Incident and reflected waves at the toe", "", "![spectra](breakwater_irregular_spectra.png)", "",
              f"Incident Hm0 = {toe['Hm0_incident_m']:.4f} m ({toe['Hm0_incident_m'] / wm['Hm0'] - 1:+.1%} of the "
              f"target), reflected {toe['Hm0_reflected_m']:.4f} m: reflection coefficient Kr = {toe['Kr']:.3f}.", "",
              "| gauge | x (m) | from t (s) | Hm0 (m) | Tp (s) | Tm-1,0 (s) | H1/3 (m) | Hmax (m) | waves |",
              "|---|---|---|---|---|---|---|---|---|"]
    for n, g in s["gauges"].items():
        lines.append(f"| {n} | {g['x_m']:.2f} | {g['t0_s']:.1f} | {g['Hm0_m']:.4f} | {g['Tp_s']:.3f} | "
                     f"{g['Tm10_s']:.3f} | {g['H13_m']:.4f} | {g['Hmax_m']:.4f} | {g['waves']} |")
    lines += ["", "## Crown-wall pressures", "",
              "Events: the pressure's local maxima above zero at least Tp/2 apart; p2% and p0.1% are exceeded by "
              "2 % and 0.1 % of them. Under 1000 events p0.1% lies between the two largest (the quantile "
              "interpolates between ranked events), so it says no more than the largest does.", "",
              "![crown wall and blocks](breakwater_irregular_crown_blocks.png)", "",
              "| point | z (m) | events | p2% (kPa) | p0.1% (kPa) | largest (kPa) |", "|---|---|---|---|---|---|"]
    for n in CROWN:
        p = s["pressures"][n]
        lines.append(f"| {n} | {p['z_m']:.2f} | {p['events']} | {p['p2_Pa'] / 1e3:.2f} | {p['p01_Pa'] / 1e3:.2f} | "
                     f"{p['peak_Pa'] / 1e3:.2f} |")
    crown_and_blocks(h5, s, wm["Tp"], OUT / "breakwater_irregular_crown_blocks.png")
    lines += ["", "## Blocks over the storm", "",
              "Each block's motion from its pose when the first waves can reach it, t_waves = "
              "(x − x_paddle)/√(g d) (docs/output.md), beside what it had settled under gravity by then.", "",
              "| block | t_waves (s) | settled before (mm) | largest displacement (mm) | final displacement (mm) | "
              "largest rotation (deg) | largest fluid force (N/m) |", "|---|---|---|---|---|---|---|"]
    for n, b in s["bodies"].items():
        lines.append(f"| {n} | {b['t_waves_s']:.1f} | {1e3 * b['settling_m']:.2f} | "
                     f"{1e3 * b['wave_displacement_m']:.2f} | {1e3 * b['final_wave_displacement_m']:.2f} | "
                     f"{b['wave_rotation_deg']:.2f} | "
                     f"{b['fluid_force_N_per_m']:.1f} |")
    write_keeping_reading(OUT / "breakwater_irregular.md", "\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--report", help="report on an existing output instead of running")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("-o", "--output", default=str(ROOT / "breakwater_irregular.h5"))
    ap.add_argument("--from", dest="t0", type=float, help="with --report: start every window at T0 (s)")
    ap.add_argument("--threads", type=int, default=0, help="numba threads (default: all cores); "
                    "with --report, what the run used if its file does not record it")
    args = ap.parse_args()
    if args.report:
        return report(args.report, args.threads, args.t0)
    run_case(CASE, args.output, args.threads, args.set)
    report(args.output)


if __name__ == "__main__":
    main()
