"""The report's figures: the paper's Figs. 1-5, the trade plots, extremes and performance.

Each figure function draws one PNG and returns a caption (plain text) that says what is
simulated, what is theory and what is the paper's quoted value. A figure is always written:
without data its axes carry a "no data" note, so that every fig*.png exists.
"""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

import report_data as rd  # noqa: E402

MM = rd.MM_PER_M  # m -> mm and m/s -> mm/s, for axes only
FIG_SIZE = (6.4, 4.4)  # inches; about 640 x 440 px at the DPI below
DPI = 100

# The paper's quoted values (spec/000_82f6075e203fab0e.txt), shown as such, never as targets.
PAPER_WATER_U_MF = 0.68e-3  # m/s, "u_mf = 0.68 mm/s" for glass at eps0 = 0.417 (spec item 5)
PAPER_WATER_EPS0 = 0.417
PAPER_AIR_U_MB = 8.4e-3  # m/s, alumina minimum bubbling velocity
PAPER_AIR_EPS_MB = 0.543
PAPER_AIR_U_9 = 9.0e-3  # m/s, "an average voidage of eps = 0.536 is found" at 9.0 mm/s
PAPER_AIR_EPS_9 = 0.536
PAPER_RAIN_FIT = 37.7e-3  # m/s, intercept of the paper's linear fit (Fig. 5)
PAPER_RAIN_EQ8 = 34.6e-3  # m/s, the paper's Eq. (8) value at eps0 = 0.455
PAPER_FIG3_SIGMAS = 2.0  # Fig. 3's error bars are "twice the standard deviation"

MIN_FIT_POINTS = 4  # the rain-down fit is over >= 4 velocities (verification/suites/README.md; aggregates.cpp min_points)
STEADY_QUANTITIES = ("steady-voidage", "steady-voidage-u1", "final-voidage-u2")
NO_DATA_STYLE = dict(ha="center", va="center", fontsize=9, color="0.35", wrap=True,
                     bbox=dict(boxstyle="round", fc="0.95", ec="0.7"))


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def _no_data(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, **NO_DATA_STYLE)


def _mm(values):
    return np.asarray(values, dtype=float) * MM


def _interp(ts, column, t):
    return float(np.interp(t, ts["t"], ts[column]))


# --- Fig. 1 ------------------------------------------------------------------------------


def draw_realisations(ax, xs, records, color, scale=1.0):
    """Records with several realisations (a --seeds run): each realisation's value as a grey
    dot at the record's x, the mean's 95 % interval (the report's own, report_data.ensemble_of)
    as a thick bar. Returns a note for the caption, empty where none was drawn."""
    drawn = 0
    for x, r in zip(xs, records):
        ens = rd.ensemble_of(r)
        if not ens or ens.get("half_width") is None:
            continue
        vals = [v * scale for v in ens["values"] if isinstance(v, (int, float)) and math.isfinite(v)]
        ax.plot([x] * len(vals), vals, ".", color="0.55", ms=4, zorder=1,
                label="each realisation" if not drawn else None)
        ax.errorbar([x], [ens["mean"] * scale], yerr=[ens["half_width"] * scale], fmt="none",
                    ecolor=color, elinewidth=3, capsize=6, alpha=0.6, zorder=2,
                    label="mean, 95 % interval" if not drawn else None)
        drawn += 1
    if not drawn:
        return ""
    n = rd.ensemble_of(records[0])["n"] if rd.ensemble_of(records[0]) else "several"
    return (f"grey dots: each of the {n} realisations (seeds); thick bars: the 95 % Student's t "
            "interval of their mean, on which the verdict rests")


def steady_records(results, scene):
    """Steady-voidage records of one scene with a velocity, in results order."""
    out = []
    for r in results.get("cases", []):
        if rd.record_scene(r, results.get("runs", {})) != scene or r.get("measured") is None:
            continue
        if r.get("scenario") == "steady-expansion" or r.get("quantity") in STEADY_QUANTITIES:
            if r.get("quantity") in STEADY_QUANTITIES and rd.record_velocity(r) is not None:
                out.append(r)
    return out


def figure1(results, theory, path):
    """Water-glass steady voidage against inlet velocity, log-log, with the PBM's U_eq(eps)."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    records = steady_records(results, "water-glass")
    notes = []
    if theory and theory.get("sweep"):
        sw = theory["sweep"]
        ax.plot(_mm(sw["U_eq"]), sw["eps"], "-", color="C0",
                label=f"PBM U_eq(\u03b5), {theory.get('closure', '?')} closure")
        ax.plot([theory["u_mf"] * MM], [theory["eps0"]], "o", mfc="none", color="C0",
                label=f"PBM u_mf = {theory['u_mf'] * MM:.3g} mm/s at \u03b50 = {theory['eps0']:.3f}")
        notes.append(f"the line is the PBM equilibrium U_eq(eps) on the {theory.get('closure')} "
                     "closure (theory/water-glass.json)")
    else:
        notes.append("no theory/water-glass.json, so no PBM curve")
    ax.plot([PAPER_WATER_U_MF * MM], [PAPER_WATER_EPS0], "*", color="C3", ms=11,
            label="paper, quoted: u_mf = 0.68 mm/s at \u03b50 = 0.417")
    if records:
        x = [rd.record_velocity(r) * MM for r in records]
        y = [r["measured"] for r in records]
        err = [(r.get("details") or {}).get("eps_space_std") or 0.0 for r in records]
        ax.errorbar(x, y, yerr=err, fmt="s", color="k", capsize=3,
                    label="DEM-CFD steady mean (\u00b11 cell-to-cell std)")
        note = draw_realisations(ax, x, records, "C1")
        if note:
            notes.append(note)
        notes.insert(0, "points: time-mean bed voidage of the water-glass steady records "
                     f"({', '.join(r['name'] for r in records)}), error bars one standard "
                     "deviation of the cell voidage below the surface (details.eps_space_std)")
    else:
        _no_data(ax, "no data in this results folder\n(run fluidbed verify --suite quick "
                 "or --suite paper to produce it)")
        notes.insert(0, "no water-glass steady-voidage records in this results folder")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(0.2, 20)  # mm/s: the paper's 0.9-4 mm/s and the PBM from u_mf to ~u_t
    ax.set_ylim(0.38, 1.0)
    ticks = [0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    ax.set_yticks(ticks, [f"{t:.1f}" for t in ticks])
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.set_xlabel("inlet velocity U (mm/s)")
    ax.set_ylabel("voidage \u03b5")
    ax.set_title("Fig. 1: water-glass steady voidage")
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(True, which="both", alpha=0.3)
    _save(fig, path)
    return ("; ".join(notes) + ". The star is the paper's quoted u_mf = 0.68 mm/s at "
            "eps0 = 0.417, from an unnamed packed-bed formula (spec README item 5): a quoted "
            "value, not a target.")


# --- Figs. 2 and 4: transient bed height -------------------------------------------------


def surface_records(results, scene):
    """Surface-speed (Eq. 7) records of one scene: {case: [records]} in results order."""
    out = {}
    for r in results.get("cases", []):
        if (rd.record_scene(r, results.get("runs", {})) == scene
                and str(r.get("quantity", "")).startswith("surface-speed")
                and r.get("measured") is not None):
            out.setdefault(r["case"], []).append(r)
    return out


def _draw_height(ax, ts, color, label):
    ax.plot(ts["t"], _mm(ts["bed_height"]), "-", color=color, lw=1.4, label=label)
    if ts.get("top_particles_height"):
        ax.plot(ts["t"], _mm(ts["top_particles_height"]), "-", color=color, lw=0.8, alpha=0.3)


def _slope_line(ax, ts, t0, slope, duration, color):
    """Dashed line from (t0, H(t0)) with the given slope (m/s) over `duration` seconds."""
    h0 = _interp(ts, "bed_height", t0)
    t_end = min(t0 + duration, ts["t"][-1])
    ax.plot([t0, t_end], [h0 * MM, (h0 + slope * (t_end - t0)) * MM], "--", color=color, lw=1.2)
    return h0


def _draw_other_heights(ax, others, case, color):
    """The bed height of the case's other realisations (a --seeds run's other seed folders) as
    thin lines; returns how many were drawn."""
    n = 0
    for other in others:
        ts = rd.load_timeseries(other, case)
        if ts is not None:
            ax.plot(ts["t"], _mm(ts["bed_height"]), "-", color=color, lw=0.6, alpha=0.35)
            n += 1
    return n


def _transient_from_records(ax, directory, cases, others=()):
    """Heights of cases with surface-speed records and their Eq. (7) lines; caption parts."""
    notes, slope_lines = [], []
    drawn = 0
    for i, (case, records) in enumerate(cases.items()):
        ts = rd.load_timeseries(directory, case)
        color = f"C{i % 10}"
        if ts is None:
            notes.append(f"{case}: no timeseries.csv")
            continue
        drawn += 1
        _draw_height(ax, ts, color, case)
        if _draw_other_heights(ax, others, case, color):
            notes.append(f"{case}: thin lines, its other realisations")
        for r in records:
            details = r.get("details") or {}
            window = details.get("window") or [ts["t"][0], ts["t"][-1]]
            t0 = float(window[0])
            theory = r.get("theory")
            if theory is None:
                continue
            predicted = details.get("predicted_dH")
            if predicted and theory > 0:
                duration = float(predicted) / float(theory)  # time to complete the rise at Eq. (7)
            else:
                duration = 1.5 * (float(window[1]) - t0)  # window plus half, to show the trend
            _slope_line(ax, ts, t0, float(theory), duration, color)
            slope_lines.append(f"{case} {r['quantity']} (t0 = {t0:.3g} s): measured "
                               f"{r['measured'] * MM:.3g}, Eq. (7) {theory * MM:.3g} mm/s")
            notes.append(f"{case}/{r['quantity']}: measured {r['measured'] * MM:.4g} mm/s, "
                         f"Eq. (7) {theory * MM:.4g} mm/s (from t = {t0:.3g} s)")
    if not drawn:
        _no_data(ax, "no data in this results folder: no timeseries.csv for\n"
                 + ", ".join(cases) + "\n(run fluidbed verify to produce it)")
    if slope_lines:
        ax.text(0.02, 0.98, "\n".join(slope_lines), transform=ax.transAxes, va="top",
                fontsize=6.5, bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
    return notes


def figure2(results, directory, path, others=()):
    """Water-glass bed height after the step, with the Eq. (7) slopes; `others`: the folders of
    a --seeds run's other realisations, drawn as thin lines."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    cases = surface_records(results, "water-glass")
    notes = _transient_from_records(ax, directory, cases, others) if cases else []
    if not cases:
        _no_data(ax, "no data in this results folder\n(run fluidbed verify --suite quick "
                 "(glass-column) or --suite paper to produce it)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("bed height H (mm)")
    ax.set_title("Fig. 2: water-glass transient bed height")
    if cases:
        ax.legend(fontsize=7, loc="lower right")
    ax.grid(True, alpha=0.3)
    _save(fig, path)
    head = ("Solid lines: simulated bed height (half-solid-fraction level); faint lines: the "
            "grid-free top-particle height; dashed: the Eq. (7) slope dH/dt = u2 - u1 (the "
            "theory value of each surface-speed record) from the height at the step until the "
            "predicted rise is complete. The paper gives no number, only its Fig. 2 curves.")
    return head + (" " + "; ".join(notes) + "." if notes else
                   " No water-glass step-change records in this results folder.")


def figure4(results, directory, theory, path, others=()):
    """Alumina-air transient height: Eq. (7) records if any, else the regime runs from packed;
    `others` as in figure2."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    cases = surface_records(results, "alumina-air")
    notes = []
    if cases:
        notes = _transient_from_records(ax, directory, cases, others)
        head = ("Solid: simulated bed height; faint: top-particle height; dashed: Eq. (7) "
                "slope of each surface-speed record (its theory value).")
    else:
        head = ("No alumina surface-speed record: shown are the alumina regime runs from the "
                "packed bed, with dashed lines of slope u - u_mf(eps0), u_mf from "
                "theory/alumina-air.json (Eq. (7) with u1 = u_mf, spec item 8), not a scored "
                "record.")
        regime_cases = []
        for r in results.get("cases", []):
            if (r.get("scenario") == "regime"
                    and rd.record_scene(r, results.get("runs", {})) == "alumina-air"
                    and r["case"] not in [c for c, _ in regime_cases]):
                regime_cases.append((r["case"], rd.record_velocity(r)))
        u_mf = theory.get("u_mf") if theory else None
        drawn = 0
        for i, (case, velocity) in enumerate(regime_cases):
            ts = rd.load_timeseries(directory, case)
            if ts is None:
                notes.append(f"{case}: no timeseries.csv")
                continue
            drawn += 1
            color = f"C{i % 10}"
            _draw_height(ax, ts, color, case)
            if _draw_other_heights(ax, others, case, color):
                notes.append(f"{case}: thin lines, its other realisations")
            u = velocity if velocity is not None else ts["U_in"][0]
            if u_mf is not None:
                slope = u - u_mf
                h_max = max(ts["bed_height"])
                h0 = ts["bed_height"][0]
                # draw the line until it passes the highest simulated height
                duration = (h_max - h0) / slope if slope > 0 else ts["t"][-1] - ts["t"][0]
                _slope_line(ax, ts, ts["t"][0], slope, duration, color)
                notes.append(f"{case}: U = {u * MM:.3g} mm/s, slope u - u_mf = "
                             f"{slope * MM:.3g} mm/s (u_mf = {u_mf * MM:.3g} mm/s at "
                             f"eps0 = {theory.get('eps0', float('nan')):.3f})")
        if regime_cases and not drawn:
            _no_data(ax, "no data in this results folder: no timeseries.csv for\n"
                     + ", ".join(c for c, _ in regime_cases)
                     + "\n(run fluidbed verify to produce it)")
        if not regime_cases:
            _no_data(ax, "no data in this results folder\n(run fluidbed verify --suite quick "
                     "(alumina-2d-*) or --suite paper to produce it)")
        elif u_mf is None:
            notes.append("no theory/alumina-air.json, so no slope lines")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("bed height H (mm)")
    ax.set_title("Fig. 4: alumina-air transient bed height")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="lower right")
    ax.grid(True, alpha=0.3)
    _save(fig, path)
    return head + (" " + "; ".join(notes) + "." if notes else "") + (
        " The paper gives no number, only its Fig. 4 curves.")


# --- Fig. 3 ------------------------------------------------------------------------------


def bubbling_cases(results):
    """Cases whose regime-bubbling record measured 1 (bubbling)."""
    return {r["case"] for r in results.get("cases", [])
            if r.get("quantity") == "regime-bubbling" and r.get("measured") == 1}


def figure3(results, theory, path):
    """Alumina-air steady voidage against velocity, +-2 std bars, the PBM and u_mb."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    records = steady_records(results, "alumina-air")
    bubbling = bubbling_cases(results)
    notes = []
    if theory and theory.get("sweep"):
        sw = theory["sweep"]
        u = np.asarray(sw["U_eq"])
        keep = u <= 0.016  # the paper's range is 4.5-12 mm/s; the curve is cut at 16 mm/s
        ax.plot(u[keep] * MM, np.asarray(sw["eps"])[keep], "-", color="C0",
                label=f"PBM U_eq(\u03b5), {theory.get('closure', '?')}")
        if theory.get("u_mb") is not None:
            ax.axvline(theory["u_mb"] * MM, color="C0", ls="--", lw=1,
                       label=f"PBM u_mb = {theory['u_mb'] * MM:.3g} mm/s "
                             f"(\u03b5_mb = {theory['eps_mb']:.3f})")
            notes.append(f"PBM on {theory.get('closure')}: u_mb = {theory['u_mb'] * MM:.3g} mm/s, "
                         f"eps_mb = {theory['eps_mb']:.4f}")
        if theory.get("u_mb_rz") is not None:
            ax.plot([theory["u_mb_rz"] * MM], [theory["eps_mb_rz"]], "D", mfc="none", color="C2",
                    label="Foscolo-Gibilaro with Richardson-Zaki")
    else:
        notes.append("no theory/alumina-air.json, so no PBM curve")
    for r in results.get("cases", []):
        if r.get("quantity") != "u_mb-bracket":
            continue
        det = r.get("details") or {}
        lo, hi = det.get("homogeneous_max"), det.get("bubbling_min")
        if isinstance(lo, (int, float)) and isinstance(hi, (int, float)):
            verdict = "pass" if rd.recomputed_pass(r) else "fail"
            ax.axvspan(lo * MM, hi * MM, color="C1", alpha=0.12,
                       label=f"transition bracket ({r['name']}: {verdict})")
            notes.append(f"{r['name']}: the PBM's u_mb must lie between the fastest homogeneous "
                         f"run ({lo * MM:.3g} mm/s) and the slowest bubbling one "
                         f"({hi * MM:.3g} mm/s): {verdict}; a bubbling run's voidage is shown, "
                         "not scored against the uniform eps_eq")
    ax.axvline(PAPER_AIR_U_MB * MM, color="C3", ls=":", lw=1)
    ax.plot([PAPER_AIR_U_MB * MM], [PAPER_AIR_EPS_MB], "*", color="C3", ms=11,
            label="paper, quoted: u_mb = 8.4 mm/s, \u03b5_mb = 0.543")
    ax.plot([PAPER_AIR_U_9 * MM], [PAPER_AIR_EPS_9], "P", color="C3", ms=8,
            label="paper, quoted: \u03b5 = 0.536 at 9.0 mm/s")
    if records:
        for is_bubbling, marker, color, label in (
                (False, "s", "k", "DEM-CFD, homogeneous"),
                (True, "^", "C1", "DEM-CFD, bubbling (regime record = 1; voidage not scored)")):
            sel = [r for r in records if (r["case"] in bubbling) == is_bubbling]
            if not sel:
                continue
            x = [rd.record_velocity(r) * MM for r in sel]
            y = [r["measured"] for r in sel]
            err = [PAPER_FIG3_SIGMAS * ((r.get("details") or {}).get("eps_space_std") or 0.0)
                   for r in sel]
            ax.errorbar(x, y, yerr=err, fmt=marker, color=color, capsize=3, label=label)
            note = draw_realisations(ax, x, sel, color)
            if note and note not in notes:
                notes.append(note)
        notes.insert(0, "points: time-mean bed voidage of the alumina steady records "
                     f"({', '.join(r['name'] for r in records)}); error bars \u00b12 standard "
                     "deviations of the cell voidage below the surface (eps_space_std), as the "
                     "paper's Fig. 3")
    else:
        _no_data(ax, "no data in this results folder\n(run fluidbed verify --suite quick "
                 "(alumina-2d-*) or --suite paper to produce it)")
        notes.insert(0, "no alumina steady-voidage records in this results folder")
    ax.set_xlim(3, 14)
    ax.set_xlabel("inlet velocity U (mm/s)")
    ax.set_ylabel("voidage \u03b5")
    ax.set_title("Fig. 3: alumina-air steady voidage")
    ax.legend(fontsize=6.5, loc="upper left")
    ax.grid(True, alpha=0.3)
    _save(fig, path)
    return ("; ".join(notes) + ". Triangles mark runs whose regime record found bubbles. "
            "Paper (quoted): u_mb = 8.4 mm/s, eps_mb = 0.543 (dotted line and star), and "
            "eps = 0.536 measured at 9.0 mm/s (cross).")


# --- Fig. 5 ------------------------------------------------------------------------------


def figure5(results, theory, path):
    """Rain-down interface speed against excess velocity, the fits, u_D and the model."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    records = results.get("cases", [])
    notes = []
    any_data = False
    # One record per velocity (interface-speed-paper) scores speed / u_D on a band; the speeds
    # themselves are details.speed (the paper's measure) and details.speed_tracked [m/s].
    sel = [r for r in records if r.get("quantity") == "interface-speed-paper"
           and isinstance((r.get("details") or {}).get("excess"), (int, float))]
    for key, marker, color, label in (
            ("speed_tracked", "o", "k", "DEM-CFD, tracked lower edge"),
            ("speed", "s", "C1", "DEM-CFD, paper's method")):
        pts = [(r["details"]["excess"], r["details"][key]) for r in sel
               if isinstance(r["details"].get(key), (int, float))]
        if pts:
            any_data = True
            ax.plot([p[0] * MM for p in pts], [p[1] * MM for p in pts],
                    marker, mfc="none" if marker == "s" else color, color=color, label=label)
    fits = [r for r in records if str(r.get("case", "")).endswith("rain-down-fit")
            and str(r.get("quantity", "")).startswith("u_D-intercept")
            and isinstance((r.get("details") or {}).get("intercept"), (int, float))]
    u_d_theory = None
    for i, r in enumerate(fits):
        details = r.get("details") or {}
        slope = details.get("slope")
        excess = details.get("excess") or []
        u_d_theory = details.get("u_D_eq8", r.get("theory"))
        if slope is None or not excess:
            continue
        if details.get("points", len(excess)) < MIN_FIT_POINTS:
            notes.append(f"{r['quantity']}: no fit, only {details.get('points', len(excess))} "
                         f"velocities detached (the fit needs {MIN_FIT_POINTS})")
            continue
        any_data = True
        x = np.linspace(0.0, max(excess), 20)
        color = "k" if "tracked" in r["quantity"] else "C1"
        icpt = details["intercept"]
        ax.plot(x * MM, (icpt + slope * x) * MM, "-", color=color, lw=0.9,
                label=f"fit {r['quantity']}: intercept {icpt * MM:.3g} mm/s")
        notes.append(f"{r['quantity']}: intercept {icpt * MM:.4g} mm/s over "
                     f"{len(excess)} velocities (R^2 = {details.get('r2', float('nan')):.4f})")
    # A --seeds run: each realisation's intercept at U - u_mf = 0 and their mean's interval.
    note = draw_realisations(ax, [0.0] * len(fits), fits, "C2", MM)
    if note:
        notes.append("at 0: the intercepts' realisations; " + note)
    if u_d_theory is None and theory:
        u_d_theory = theory.get("u_D_eps0")
    if u_d_theory is not None:
        ax.plot([0], [u_d_theory * MM], "D", color="C0", ms=8,
                label=f"Eq. (8) u_D = {u_d_theory * MM:.3g} mm/s")
    ax.plot([0], [PAPER_RAIN_FIT * MM], "*", color="C3", ms=11,
            label="paper, quoted: fit intercept 37.7 mm/s")
    ax.plot([0], [PAPER_RAIN_EQ8 * MM], "x", color="C3", ms=9,
            label="paper, quoted: Eq. (8) 34.6 mm/s")
    if not any_data:
        _no_data(ax, "no data in this results folder\n(run fluidbed verify --suite quick "
                 "(rain-down-*) or --suite paper to produce it)")
    ax.set_xlabel("excess velocity U - u_mf (mm/s)")
    ax.set_ylabel("interface speed (mm/s)")
    ax.set_xlim(left=-0.2)
    ax.set_ylim(bottom=0)
    ax.set_title("Fig. 5: rain-down shock speed")
    ax.legend(fontsize=6.5, loc="upper right")
    ax.grid(True, alpha=0.3)
    _save(fig, path)
    head = ("Points: interface speed of each rain-down run against its excess velocity U - u_mf "
            "(u_mf at the measured plug-interior voidage, details.excess), by the tracked lower "
            "edge (filled) and the paper's plug thickness over detachment time (open); no theory "
            "curve: only the limit u_D at U -> u_mf is theory (Eq. 8); lines: the linear "
            "fits of the rain-down-fit records, whose intercept is the measured u_D; diamond: "
            "Eq. (8) at the plug voidage (theory)")
    tail = (". Paper (quoted): fit intercept 37.7 mm/s (R^2 = 0.9754) and Eq. (8) 34.6 mm/s.")
    return head + ("; " + "; ".join(notes) if notes else "") + tail


# --- Fluidization curves (issue 16) ------------------------------------------------------


def curve_records(results):
    """{case: {quantity: record}} of the fluidization-curve records, in results order."""
    out = {}
    for r in results.get("cases", []):
        if r.get("scenario") == "fluidization-curve" and isinstance(r.get("details"), dict):
            out.setdefault(str(r.get("case")), {})[str(r.get("quantity"))] = r
    return out


def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value)


def figure_curves(results, path):
    """Pressure drop against the inlet velocity, rising and falling levels, and the PBM."""
    cases = curve_records(results)
    n = max(1, len(cases))
    fig, axes = plt.subplots(1, n, figsize=(FIG_SIZE[0] * (1 if n == 1 else 0.62 * n), FIG_SIZE[1]),
                             squeeze=False)
    notes = []
    if not cases:
        _no_data(axes[0][0], "no data in this results folder\n(run fluidbed verify --suite quick "
                 "(curve-*) to produce it)")
    for ax, (case, recs) in zip(axes[0], cases.items()):
        slope = recs.get("packed-slope-up", {})
        details = slope.get("details") or {}
        levels = [L for L in details.get("levels", []) if _number(L.get("U")) and _number(L.get("dp"))]
        W = details.get("W")
        for up, marker, color, label in ((True, "o-", "k", "DEM-CFD rising"),
                                         (False, "s--", "C1", "DEM-CFD falling")):
            pts = [(L["U"], L["dp"]) for L in levels if bool(L.get("up")) == up]
            if pts:
                ax.plot(_mm([p[0] for p in pts]), [p[1] for p in pts], marker, color=color,
                        mfc="none" if not up else color, ms=5, lw=0.9, label=label)
        line = [p for p in details.get("pbm_line", []) if len(p) == 2 and all(map(_number, p))]
        if line:
            ax.plot(_mm([p[0] for p in line]), [p[1] for p in line], "-", color="C0", lw=1.2,
                    label="PBM: fixed bed at eps0, then W")
        if _number(W):
            ax.axhline(W, color="0.5", lw=0.7, ls=":", label=f"bed weight W = {W:.4g} Pa")
        for key, color, label in (("u_mf_pbm_up", "C0", "PBM u_mf(eps0)"),
                                  ("u_mf_up", "k", "read, rising"),
                                  ("u_mf_down", "C1", "read, falling")):
            if _number(details.get(key)) and details.get(key) > 0:
                ax.axvline(details[key] * MM, color=color, lw=0.7, ls="-." if "pbm" in key else "--",
                           label=f"{label}: {details[key] * MM:.3g} mm/s")
        if not levels:
            _no_data(ax, f"{case}: no levels in its records")
        ax.set_xlabel("inlet velocity U (mm/s)")
        ax.set_ylabel("pressure drop (Pa)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.set_title(f"{case} ({rd.record_scene(slope, results.get('runs', {})) or '?'})",
                     fontsize=9)
        ax.legend(fontsize=6, loc="lower right")
        ax.grid(True, alpha=0.3)
        scores = []
        for q in ("packed-slope-up", "plateau-up", "u-mf-up", "u-mf-down"):
            r = recs.get(q)
            if r and _number(r.get("error")):
                scores.append(f"{q} {100 * r['error']:.2g} %")
        notes.append(f"{case}: " + ", ".join(scores) if scores else f"{case}: no scores")
    _save(fig, path)
    return ("Points: the pressure drop of each held inlet level (mean over its last half), rising "
            "(filled) and falling (open); blue line: the closure's fixed bed at the packed "
            "voidage eps0 up to u_mf, then the bed weight W (theory); vertical lines: the PBM's "
            "u_mf(eps0) and u_mf read where each branch's packed line meets its plateau. Errors: "
            + ("; ".join(notes) if notes else "none") + ".")


# --- Trade, extremes, performance --------------------------------------------------------


TRADE_Y_LABELS = {"estimate": "estimated error vs all-finest run (%)",
                  "finest": "|error vs finest of its knob| (%)",
                  "mixed": "estimated error, else |error vs finest| (%)"}


def trade_figure(base, points, front, measure, path):
    """Error (rd.trade_error, filled; the base run once, black) and |error vs PBM| (open)
    against wall time, with the Pareto front. `points` and `front` come from rd.trade_points
    and rd.pareto_front; `measure` from rd.error_measure names the y axis."""
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    knobs = []
    for p in points:
        if not p["is_base"] and p["knob"] not in knobs:
            knobs.append(p["knob"])
    groups = [(knob, f"C{k % 10}", [p for p in points if not p["is_base"] and p["knob"] == knob])
              for k, knob in enumerate(knobs)]
    groups.append(("base", "k", [p for p in points if p["is_base"]]))
    for knob, color, sel in groups:
        if not sel:
            continue
        x = [p["wall_s"] for p in sel]
        ax.plot(x, [p["error"] * 100 for p in sel], "s" if knob == "base" else "o",
                color=color, label="base run" if knob == "base" else knob)
        pbm = [(p["wall_s"], abs(p["error_pbm"]) * 100) for p in sel if p["error_pbm"] is not None]
        if pbm:
            ax.plot(*zip(*pbm), "s" if knob == "base" else "o", mfc="none", color=color,
                    alpha=0.6)
        for p in sel:
            ax.annotate(p["label"], (p["wall_s"], p["error"] * 100),
                        xytext=(4, 3), textcoords="offset points", fontsize=6)
    if front:
        ax.plot([p["wall_s"] for p in front], [p["error"] * 100 for p in front],
                "-", drawstyle="steps-post", color="0.3", lw=1.2, label="Pareto front")
    ax.plot([], [], "o", mfc="none", color="0.4", label="open: |error vs PBM|")
    if not points:
        _no_data(ax, f"no run of {base} finished")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.tick_params(axis="x", which="minor", labelsize=7)
    ax.set_xlabel("wall time (s, log)")
    ax.set_ylabel(TRADE_Y_LABELS.get(measure, "relative error (%)"))
    ax.set_title(f"Speed-accuracy trade: {base}")
    ax.legend(fontsize=6.5)
    ax.grid(True, which="both", alpha=0.3)
    _save(fig, path)


EXTREME_COLORS = {"stable-accurate": "#2e7d32", "refused": "#1565c0", "stopped": "#ef6c00",
                  "unstable-undetected": "#c62828"}


def extremes_figure(entries, path):
    """One bar per extremes run (wall time), coloured by its outcome."""
    height = max(2.5, 0.28 * len(entries) + 1.2)
    fig, ax = plt.subplots(figsize=(FIG_SIZE[0], height))
    names = [e.get("case", "?") for e in entries]
    walls = [e.get("wall_s") or 0.0 for e in entries]
    colors = [EXTREME_COLORS.get(e.get("outcome"), "0.5") for e in entries]
    y = np.arange(len(entries))
    ax.barh(y, walls, color=colors)
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    for outcome, color in EXTREME_COLORS.items():
        ax.barh([0], [0], color=color, label=outcome)
    ax.set_xlabel("wall time (s)")
    ax.set_title("Stability at the extremes: outcome per run")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    _save(fig, path)


def perf_figure(rows, peer, path):
    """ns per particle-step per benchmark, with the peer's number as a separate bar."""
    labels, values, colors = [], [], []
    for r in rows:
        if r["ns_per_particle_step"] is not None:
            # the Google Benchmark options in the name (min_time, real_time) only in the table
            labels.append("/".join(p for p in r["name"].split("/")
                                   if not p.startswith("min_time:") and p != "real_time"))
            values.append(r["ns_per_particle_step"])
            colors.append("C0" if r["kind"] == "BM_dem_step" else "C1")
    if peer and peer.get("peer_ns_per_particle_step") is not None:
        labels.append(f"peer: {peer.get('peer', '?')} ({peer.get('scene', '?')})")
        values.append(peer["peer_ns_per_particle_step"])
        colors.append("C3")
    fig, ax = plt.subplots(figsize=(FIG_SIZE[0] + 1.5, max(2.5, 0.35 * len(labels) + 1.2)))
    y = np.arange(len(labels))
    ax.barh(y, values, color=colors)
    ax.set_yticks(y, labels, fontsize=7)
    ax.invert_yaxis()
    for yi, v in zip(y, values):
        ax.text(v, yi, f" {v:.3g}", va="center", fontsize=7)
    if not labels:
        _no_data(ax, "no benchmark carries ns_per_particle_step")
    ax.set_xlabel("ns per particle-step (lower is faster)")
    ax.set_title("Performance")
    _save(fig, path)
