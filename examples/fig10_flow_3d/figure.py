"""Figure 10: 3D coarse-grained velocity and strong contacts (paper appendix)."""
NUMBER = 10
TITLE = "3D coarse-grained velocity and strong contacts"
CASE = "geom_S11"
ANGLES = (29, 50, 71)


def cases(ctx):
    return [ctx.sweep_case(CASE, 5, snapshots=ANGLES, snapshot_cycles=5)]


def make(ctx, runs):
    raise NotImplementedError("figure 10 is not drawn yet")
