#!/usr/bin/env python3
"""Sweep runner for the scallop study: each case a separate tellin-swimmer
process, resumable, one summary table at the end.

Whether a case is done is decided by tellin-swimmer, never from a file's
existence: every case is run; a finished case with the same identity (every
result-changing parameter) and manifest reports itself finished in a moment,
an interrupted one resumes from its own checkpoint, and a case directory that
holds a run with other parameters is an error naming them (use a new --root,
or --fresh to move the old outputs aside). A case counts as done when the
process exited 0 and its summary.toml is complete (complete = true) and
carries the identity digest the process printed.

usage: sweep.py [--preset small] [--exe build/scenarios/tellin-swimmer]
                [--root runs/sweep_<preset>] [--only REGEX] [--list] [--fresh] [-- extra args]
       sweep.py ... --slurm JOBDIR [--cpus-per-task 2] [--ranks-per-task 1] [--time 1-00:00:00] [--partition P]

--slurm writes a SLURM job array instead of running (write_slurm): JOBDIR/submit.sh
submits three jobs, each waiting for the one before it: the prepared beds
(every case's `tellin-swimmer --prepare-only`, a bed shared by cases made
once), the array (one task a case, resumable: a task that is requeued or
resubmitted resumes its case from its checkpoint), and this sweep run again
without --slurm (every case then reports itself finished in a moment),
which writes the summary table. With --ranks-per-task K > 1 each array task
is an MPI job of K processes (`mpirun -np K`, or $TELLIN_MPIRUN; each with
--cpus-per-task threads), and every case runs in id order (--run.sum_order
ids, which a split sets), so that the beds job and the summary's single
processes see the same runs.

The default list (issue "Scallop swimmer scenes"):
  geometry: S in {0, 2.75, 5.5, 11, 22} mm, one wing, mid-body, rods at the
            base m_s = 0.60 g, the preset's T, mu = 0.4; the base case at mu = 0
  inertia, for mu = 0.4 and mu = 0: m_s = 0.60 g at T in {2, 1, 0.5, 0.2, 0.1, 0.05} s;
            T = 0.05 s at m_s in {0.012, 1.19, 2.38, 9.53, 29.78} g; m_s = 1370 g at T = 2 s
Prepared beds are shared through --beds (one per geometry, friction, preset).
"""
import argparse
import fcntl
import os
import re
import shlex
import subprocess
import sys
import tomllib


def default_cases():
    cases = []
    for s in (0.0, 2.75, 5.5, 11.0, 22.0):
        cases.append((f"geom_S{s:g}", ["--variant", "base", "--swimmer.gap", f"{s * 1e-3:.6g}"]))
    cases.append(("geom_one_wing", ["--variant", "one_wing"]))
    cases.append(("geom_mid_body", ["--variant", "mid_body"]))
    cases.append(("geom_rods", ["--variant", "rods"]))
    cases.append(("geom_mu0", ["--variant", "frictionless"]))
    for variant, tag in (("base", "mu0.4"), ("frictionless", "mu0")):
        for T in (2, 1, 0.5, 0.2, 0.1, 0.05):
            cases.append((f"inertia_{tag}_m0.60_T{T:g}", ["--variant", variant, "--stroke.period", f"{T:g}"]))
        for m in (0.012, 1.19, 2.38, 9.53, 29.78):
            cases.append((f"inertia_{tag}_m{m:g}_T0.05",
                          ["--variant", variant, "--stroke.period", "0.05", "--swimmer.mass", f"{m * 1e-3:.6g}"]))
        cases.append((f"inertia_{tag}_m1370_T2", ["--variant", variant, "--stroke.period", "2", "--swimmer.mass", "1.37"]))
    return cases


def complete_summary(path):
    """The summary as a dict if it is whole (ends with complete = true), else None."""
    try:
        with open(path, "rb") as f:
            m = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError):
        return None
    return m if m.get("complete") is True and "identity_digest" in m else None


# run_case's exit code for a case that another process (a second worker of the
# same study, on this node or another sharing the folder) is running now
BUSY = "busy"


def lock_path(out):
    """The lock a running case holds (see run_case)."""
    out = os.path.normpath(out)
    return os.path.join(os.path.dirname(out), "." + os.path.basename(out) + ".lock")


def lock_held(path):
    """True while another process holds an flock on `path` (a case's lock, or
    a prepared bed's <name>.lock while it is made)."""
    try:
        with open(path) as lock:
            try:
                fcntl.flock(lock, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except BlockingIOError:
                return True
            fcntl.flock(lock, fcntl.LOCK_UN)
    except FileNotFoundError:
        pass
    return False


def held_elsewhere(out):
    """True while another process runs the case `out` (holds its lock)."""
    return lock_held(lock_path(out))


def run_case(cmd, out):
    """Run one tellin-swimmer case into `out`, its output appended to out/log.txt.
    Returns (exit code, summary or None, last line printed): the summary only when
    it is complete and carries the identity digest this process printed, the one
    rule by which the sweep and scripts/figures.py count a case as done.

    The case holds an exclusive lock on .<case>.lock beside its folder while it
    runs (not in it: tellin-swimmer refuses a new run folder that holds other
    files), so several sweeps or figure jobs started on the same root share its
    cases: a case that another process holds is not started twice, and
    (BUSY, None, why) comes back."""
    os.makedirs(out, exist_ok=True)
    out = os.path.normpath(out)
    with open(lock_path(out), "a") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return BUSY, None, f"{out} is being run by another process"
        with open(os.path.join(out, "log.txt"), "a") as log:
            start = log.tell()
            # the case process holds the lock too (an flock belongs to the open
            # file, which it inherits): a sweep killed while the case runs on
            # leaves the case locked, and the next sweep reports it busy
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, pass_fds=(lock.fileno(),))
    with open(os.path.join(out, "log.txt"), "rb") as log:
        log.seek(start)
        printed = log.read().decode(errors="replace")
    m = complete_summary(os.path.join(out, "summary.toml"))
    digest = re.findall(r"^identity_digest = '([^']+)'", printed, re.M)
    if rc != 0 or m is None or not digest or m["identity_digest"] != digest[-1]:
        m = None
    last = (printed.strip().splitlines() or ["(no output)"])[-1]
    return rc, m, last


def write_slurm(jobdir, cases, commands, sweep_cmd, cpus, time_limit, partition, ranks=1):
    """The study as SLURM jobs (see --slurm): cases.tsv (a case a line: name, then
    its command), beds.sbatch, cases.sbatch (the array), collect.sbatch and
    submit.sh, which submits them in that order with dependencies."""
    os.makedirs(jobdir, exist_ok=True)
    jobdir = os.path.abspath(jobdir)
    logs = os.path.join(jobdir, "logs")
    os.makedirs(logs, exist_ok=True)
    with open(os.path.join(jobdir, "cases.tsv"), "w") as f:
        for (name, _), cmd in zip(cases, commands):
            f.write(name + "\t" + shlex.join(cmd) + "\n")
    head = ["#!/bin/bash", f"#SBATCH --cpus-per-task={cpus}", f"#SBATCH --time={time_limit}"]
    # an array task of `ranks` MPI processes: the case split in a grid of domains (mpi/grid_domain.hpp)
    launch = ('root=; [ "$(id -u)" -eq 0 ] && root=--allow-run-as-root; '
              f'launch="${{TELLIN_MPIRUN:-mpirun}} $root -np {ranks} -x OMP_NUM_THREADS"') if ranks > 1 else 'launch='
    task_head = head + ([f"#SBATCH --ntasks={ranks}"] if ranks > 1 else [])
    if partition:
        head.append(f"#SBATCH --partition={partition}")
    env = ["set -euo pipefail", f"cd {shlex.quote(os.getcwd())}",
           "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}"]

    def script(name, lines):
        path = os.path.join(jobdir, name)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        os.chmod(path, 0o755)

    script("beds.sbatch", head + ["#SBATCH --job-name=tellin-beds", f"#SBATCH --output={logs}/beds_%j.out"] + env + [
        "# every case's bed (a bed several cases share is made once, then found)",
        f"while IFS=$'\\t' read -r name cmd; do eval \"$cmd --prepare-only\"; done < {shlex.quote(jobdir)}/cases.tsv"])
    script("cases.sbatch", task_head + ["#SBATCH --job-name=tellin-cases", f"#SBATCH --array=0-{len(cases) - 1}",
                                   "#SBATCH --requeue", f"#SBATCH --output={logs}/case_%A_%a.out"] + env + [
        "# task k runs line k + 1 of cases.tsv; a rerun resumes the case from its checkpoint",
        f"line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {shlex.quote(jobdir)}/cases.tsv)",
        "cmd=${line#*$'\\t'}",
        "echo \"[slurm] task $SLURM_ARRAY_TASK_ID: ${line%%$'\\t'*}\"",
        launch,
        "eval \"$launch $cmd\""])
    script("collect.sbatch", head + ["#SBATCH --job-name=tellin-collect", f"#SBATCH --output={logs}/collect_%j.out"]
           + env + ["# every case is finished: this reports each in a moment and writes the summary table",
                    shlex.join(sweep_cmd)])
    script("submit.sh", ["#!/bin/bash", "# submits the beds, then the array, then the summary", "set -euo pipefail",
                         f"cd {shlex.quote(jobdir)}",
                         "beds=$(sbatch --parsable beds.sbatch)",
                         "cases=$(sbatch --parsable --dependency=afterok:$beds cases.sbatch)",
                         "collect=$(sbatch --parsable --dependency=afterany:$cases collect.sbatch)",
                         "echo \"beds $beds, cases $cases (array of " + str(len(cases)) + "), collect $collect\""])
    print(f"[sweep] {len(cases)} cases as a SLURM job array in {jobdir}: run {jobdir}/submit.sh")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="small")
    ap.add_argument("--exe", default="build/scenarios/tellin-swimmer")
    ap.add_argument("--root", default=None)
    ap.add_argument("--beds", default="runs/beds")
    ap.add_argument("--only", default=None, help="run only cases whose name matches this regex")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--fresh", action="store_true", help="move earlier outputs of every case aside and rerun")
    ap.add_argument("--slurm", metavar="JOBDIR", default=None,
                    help="write the cases as a SLURM job array into JOBDIR (submit with JOBDIR/submit.sh); run nothing")
    ap.add_argument("--cpus-per-task", type=int, default=2, help="with --slurm: cores (OpenMP threads) per case")
    ap.add_argument("--ranks-per-task", type=int, default=1,
                    help="with --slurm: MPI processes per case (each with --cpus-per-task threads); > 1 runs every "
                         "case in id order")
    ap.add_argument("--time", default="1-00:00:00", help="with --slurm: each job's time limit")
    ap.add_argument("--partition", default=None, help="with --slurm: the partition")
    ap.add_argument("extra", nargs="*", help="arguments passed to every case (after --)")
    a = ap.parse_args()
    root = a.root or f"runs/sweep_{a.preset}"
    cases = [c for c in default_cases() if not a.only or re.search(a.only, c[0])]
    if a.list:
        for name, args in cases:
            print(name, " ".join(args))
        return 0
    if not cases:
        print(f"[sweep] no case matches --only {a.only!r}", file=sys.stderr)
        return 2
    os.makedirs(root, exist_ok=True)
    if a.slurm:
        if a.ranks_per_task < 1:
            ap.error(f"--ranks-per-task = {a.ranks_per_task}: at least 1")
        if a.ranks_per_task > 1 and "--run.sum_order" not in a.extra:
            a.extra = a.extra + ["--run.sum_order", "ids"]  # a split's order: the same runs on one process
        commands = [[os.path.abspath(a.exe), "--preset", a.preset, "--out", os.path.abspath(os.path.join(root, name)),
                     "--beds", os.path.abspath(a.beds)] + args + a.extra for name, args in cases]
        sweep_cmd = [sys.executable, os.path.abspath(__file__), "--preset", a.preset, "--exe", os.path.abspath(a.exe),
                     "--root", os.path.abspath(root), "--beds", os.path.abspath(a.beds)]
        if a.only:
            sweep_cmd += ["--only", a.only]
        if a.extra:
            sweep_cmd += ["--"] + a.extra
        write_slurm(a.slurm, cases, commands, sweep_cmd, a.cpus_per_task, a.time, a.partition, a.ranks_per_task)
        return 0
    failed, busy = [], []
    done = {}
    for name, args in cases:
        out = os.path.join(root, name)
        cmd = [a.exe, "--preset", a.preset, "--out", out, "--beds", a.beds] + args + a.extra
        if a.fresh:
            cmd += ["--run.fresh", "true"]
        print("[sweep] " + " ".join(cmd), flush=True)
        rc, m, last = run_case(cmd, out)
        if rc == BUSY:
            busy.append(name)
            print(f"[sweep] {name}: {last}; skipped here", flush=True)
            continue
        if rc != 0:
            failed.append(name)
            print(f"[sweep] {name}: exit {rc}, see {out}/log.txt", file=sys.stderr)
            if rc in (129, 130, 143):  # interrupted: the case checkpointed; stop the sweep too
                break
            continue
        if m is None:
            failed.append(name)
            print(f"[sweep] {name}: exit 0 but no complete summary of this run, see {out}/log.txt", file=sys.stderr)
            continue
        done[name] = m
        print(f"[sweep] {name}: done, dy/L = {m['dy_over_L_mean']:.6g}", flush=True)
    # every finished case under the root, not only this sweep's: a sweep of a
    # few cases (--only) keeps the others' rows
    finished = dict(done)
    for name in sorted(os.listdir(root)):
        if name not in finished and os.path.isdir(os.path.join(root, name)):
            m = complete_summary(os.path.join(root, name, "summary.toml"))
            if m is not None:
                finished[name] = m
    rows = []
    for name in [n for n, _ in cases if n in finished] + sorted(set(finished) - {n for n, _ in cases}):
        m = finished[name]
        rows.append((name, m["preset"], m["Tc_over_T"], m["dy_over_L_mean"], m["dy_over_L_spread"], m["wall_time_s"]))
    table = os.path.join(root, "summary.csv")
    with open(table + ".tmp", "w") as f:  # whole or not at all
        f.write("case,preset,Tc_over_T,dy_over_L,spread,wall_time_s\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(table + ".tmp", table)
    print(f"[sweep] {len(rows)} cases in {table} ({len(done)} of them run or found finished now); failed: {failed or 'none'}"
          + (f"; run by another process: {busy}" if busy else ""))
    return 1 if failed or busy else 0


if __name__ == "__main__":
    sys.exit(main())
