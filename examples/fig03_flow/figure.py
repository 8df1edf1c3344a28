"""Figure 3: coarse-grained velocity and strain rate in the swimmer's mid-plane
(paper section 3.3)."""
NUMBER = 3
TITLE = "coarse-grained velocity and strain rate in the mid-plane"
CASE = "geom_S11"
ANGLES = (29, 50, 71)


def cases(ctx):
    return [ctx.sweep_case(CASE, 5, snapshots=ANGLES, snapshot_cycles=5)]


def make(ctx, runs):
    raise NotImplementedError("figure 3 is not drawn yet")
