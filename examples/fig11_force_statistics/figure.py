"""Figure 11: contact-force distributions of the static bed and of the
swimming states at theta = 25, 50, 75 deg in each stroke, mu = 0.4 and mu = 0
(paper appendix): P(F), P(F/<F>), S(F) = P(X >= F) and S(F/<F>), over every
particle-particle contact of the system, from F = <F>/100 up (the static bed's
<F>). A swimming state pools its probes of the cycles after the first. The departure force is where the swimming
states' S(F), pooled over the six states, first exceeds the static bed's by
half (S_swim / S_static > 1.5) above <F>, with at least 20 static contacts
beyond it: the paper reads about 1 mN, about 5 <F>, the top 0.1 %."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 11
TITLE = "contact-force distributions P(F), S(F): static bed and swimming states"
MEDIA = (("mu0.4", "geom_S11", "mu = 0.4"), ("mu0", "geom_mu0", "mu = 0"))
STATES = ((25, "opening"), (50, "opening"), (75, "opening"), (25, "closing"), (50, "closing"), (75, "closing"))


def cases(ctx):
    return [ctx.sweep_case(name, 5) for _, name, _ in MEDIA]


def pooled(run, theta, stroke):
    p = run.probes()
    cycles = int(run.summary["cycles"])
    parts = [p[(k, stroke, float(theta))].force for k in range(1, cycles) if (k, stroke, float(theta)) in p]
    return np.concatenate(parts) if parts else np.array([])


def survival_at(sorted_f, x):
    """S(x) = fraction of values >= x, for each x."""
    return 1.0 - np.searchsorted(sorted_f, x, side="left") / len(sorted_f)


def departure(static, swimming, mean_f, min_count=20):
    s_sorted, w_sorted = np.sort(static), np.sort(swimming)
    grid = np.geomspace(mean_f, s_sorted[-1], 400)
    ss, sw = survival_at(s_sorted, grid), survival_at(w_sorted, grid)
    ok = ss * len(s_sorted) >= min_count
    above = np.nonzero(ok & (sw > 1.5 * ss))[0]
    if not len(above):
        return float("nan"), float("nan")
    k = above[0]
    return float(grid[k]), float(sw[k])


def make(ctx, runs):
    fig, ax = plt.subplots(2, 4, figsize=(15, 6.5))
    rows, values = [], []
    for r, (medium, name, label) in enumerate(MEDIA):
        if name not in runs:
            continue
        run = runs[name]
        static = run.probes()["static"].force
        states = [("static bed", static)] + [(f"{th} deg {st}", pooled(run, th, st)) for th, st in STATES]
        # from a hundredth of <F> up: below it are contacts just touching, which stretch the axis and say nothing
        lo = 1e-2 * float(static.mean())
        hi = max(f.max() for _, f in states if len(f))
        edges = np.geomspace(lo, hi * 1.0001, 41)
        for i, (state, f) in enumerate(states):
            if not len(f):
                continue
            mean_f = float(f.mean())
            style = dict(color="k", lw=2) if i == 0 else dict(color=f"C{i - 1}", lw=1)
            for norm, col in ((1.0, 0), (mean_f, 1)):
                x = f / norm
                e = edges / norm
                hist, _ = np.histogram(x, bins=e)
                dens = hist / (len(x) * np.diff(e))
                centre = np.sqrt(e[1:] * e[:-1])
                nz = hist > 0
                ax[r, col].loglog(centre[nz], dens[nz], label=state, **style)
                xs = np.sort(x)
                ax[r, col + 2].loglog(xs, 1.0 - np.arange(len(xs)) / len(xs), **style)
                if norm == 1.0:
                    for c, d, n in zip(centre, dens, hist):
                        rows.append((medium, state, "P(F)", c, d, int(n)))
            values.append((11, f"mean_force_{medium}_{state.replace(' ', '_')}", ctx.preset, mean_f * 1e3, float("nan"),
                           0.25, "mN", f"<F> of all contacts, {name}{'' if i == 0 else ', cycles 2..n pooled'}"))
        swimming = np.concatenate([f for _, f in states[1:] if len(f)])
        if len(swimming):
            mean_static = float(static.mean())
            f_dep, s_dep = departure(static, swimming, mean_static)
            note = ("S(F) of the six swimming states pooled first exceeds the static bed's by 1.5x "
                    f"(at S = {s_dep:.2g} of contacts)")
            values.append((11, f"departure_force_{medium}", ctx.preset, f_dep * 1e3, float("nan"),
                           1.0 if medium == "mu0.4" else "", "mN", note + ("; paper: ~1 mN" if medium == "mu0.4" else "; paper: mu = 0 tails unchanged")))
            values.append((11, f"departure_over_mean_{medium}", ctx.preset, f_dep / mean_static, float("nan"),
                           5.0 if medium == "mu0.4" else "", "", "departure force / <F> of the static bed (paper: ~5)"))
            values.append((11, f"departure_survival_{medium}", ctx.preset, s_dep, float("nan"),
                           1e-3 if medium == "mu0.4" else "", "", "fraction of swimming-state contacts above the departure force (paper: top 0.1 %)"))
        for col in (2, 3):
            ax[r, col].set_xlim(lo / (1.0 if col == 2 else float(static.mean())), None)
        for col, xl in enumerate(("F (N)", "F / <F>", "F (N)", "F / <F>")):
            ax[r, col].set_xlabel(xl)
            ax[r, col].set_ylabel(("P", "P", "S", "S")[col])
            ax[r, col].set_title(f"{label}", fontsize=8)
        ax[r, 0].legend(fontsize=6)
    fig.suptitle(f"figure 11, preset {ctx.preset}: static bed (black) and swimming states, cycles 2..n pooled", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["medium", "state", "quantity", "F_bin_centre_N", "density_per_N", "count"], rows,
                  [runs[n] for _, n, _ in MEDIA if n in runs])
    from figures import threshold_rows
    return values + threshold_rows(11, ctx.preset, runs)
