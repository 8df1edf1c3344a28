"""Figure 5a: net displacement per cycle dy/L against the gap S/d, with the
one-wing swimmer (S = infinity, a horizontal line), the inert mid-body and the
frictionless medium (paper section 3.2). Gaps are the paper's in mm
{0, 2.75, 5.5, 11, 22}; at a coarse preset S/d shrinks with them, and a gap the
container cannot hold is skipped and listed. Error bars: the cycle-to-cycle
spread (sample standard deviation, as the paper's) of cycles 2..n; the
standard error is in the CSV. Panel b (dy/L against dN_c) needs the strong-
contact counts and is not built yet."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NUMBER = 5
TITLE = "dy/L against the gap S/d (panel a)"
TOLERATES_MISSING = True  # a gap the preset's container cannot hold is skipped
GAPS = ("geom_S0", "geom_S2.75", "geom_S5.5", "geom_S11", "geom_S22")
OTHERS = ("geom_one_wing", "geom_mid_body", "geom_mu0")


def cases(ctx):
    return [ctx.sweep_case(name, 5) for name in GAPS + OTHERS]


def stats(dy):
    from figures import mean_stderr  # scripts/figures.py
    rest = dy[1:] if len(dy) > 1 else dy
    mean, se = mean_stderr(dy)
    spread = (sum((x - mean) ** 2 for x in rest) / (len(rest) - 1)) ** 0.5 if len(rest) > 1 else float("nan")
    return mean, se, spread


def make(ctx, runs):
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    rows, values, skipped = [], [], [n for n in GAPS + OTHERS if n not in runs]
    xs, ys, es = [], [], []
    for name in GAPS:
        if name in runs:
            m = runs[name].summary
            mean, se, spread = stats(m["dy_over_L_per_cycle"])
            xs.append(m["S_over_d"]), ys.append(mean), es.append(spread)
            rows.append((name, m["variant"], m["S_over_d"], mean, se, spread, len(m["dy_over_L_per_cycle"])))
    ax.errorbar(xs, ys, yerr=es, fmt="o-", capsize=3, label="two wings, mu = 0.4")
    styles = {"geom_one_wing": ("one wing (S = inf)", "C1"), "geom_mid_body": ("inert mid-body", "C2"),
              "geom_mu0": ("mu = 0", "C3")}
    for name in OTHERS:
        if name not in runs:
            continue
        m = runs[name].summary
        mean, se, spread = stats(m["dy_over_L_per_cycle"])
        label, color = styles[name]
        if name == "geom_one_wing":
            ax.axhline(mean, color=color, ls="--", label=label)
            ax.axhspan(mean - spread, mean + spread, color=color, alpha=0.15)
        else:
            ax.errorbar([m["S_over_d"]], [mean], yerr=[spread], fmt="s", color=color, capsize=3, label=label)
        rows.append((name, m["variant"], m["S_over_d"] if name != "geom_one_wing" else float("inf"), mean, se, spread,
                     len(m["dy_over_L_per_cycle"])))
    if ys:
        peak = max(range(len(ys)), key=lambda i: ys[i])
        values.append((5, "S_over_d_of_peak", ctx.preset, xs[peak], float("nan"), 6, "",
                       f"largest mean dy/L among S/d = {', '.join(f'{x:.3g}' for x in xs)} (paper: near S/d ~ 6)"))
    for name, q in (("geom_mid_body", "dy_over_L_mid_body"), ("geom_one_wing", "dy_over_L_one_wing"),
                    ("geom_mu0", "dy_over_L_frictionless_gap")):
        if name in runs:
            mean, se, _ = stats(runs[name].summary["dy_over_L_per_cycle"])
            values.append((5, q, ctx.preset, mean, se, "", "", "paper: the mid-body raises dy/L, mu = 0 gives about 0"))
    ax.axhline(0, color="0.7", lw=0.5)
    ax.set_xlabel("S / d")
    ax.set_ylabel("dy / L per cycle")
    note = f"; skipped (container too small or failed): {', '.join(skipped)}" if skipped else ""
    ax.set_title(f"preset {ctx.preset}{note}", fontsize=7)
    ax.legend(fontsize=7)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "variant", "S_over_d", "dy_over_L_mean", "stderr", "spread", "cycles"],
                  rows + [(n, "skipped", float("nan"), float("nan"), float("nan"), float("nan"), 0) for n in skipped],
                  [runs[n] for n in GAPS + OTHERS if n in runs])
    return values
