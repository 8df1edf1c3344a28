#!/usr/bin/env bash
# The study as a SLURM job array on a real one-node cluster: sweep.py --slurm
# writes the jobs for three `ci` cases, submit.sh submits them (beds, then the
# array, then the summary), and every case must finish with a complete
# summary, the table listing all three; then one case as an array task of 2
# MPI processes (--ranks-per-task 2). Needs root (it starts munged,
# slurmctld and slurmd, local_cluster.sh) and installs slurm-wlm if missing;
# skipped, saying so, elsewhere.
# usage: job_array.sh TELLIN_SWIMMER SOURCE_DIR
set -euo pipefail
swimmer=$(realpath "$1"); src=$(realpath "$2")
[ "$(id -u)" -eq 0 ] || { echo "skipped: a local SLURM (munged, slurmctld, slurmd) needs root"; exit 77; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "installing slurm-wlm and munge"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge > /dev/null
fi
work=$(mktemp -d /tmp/tellin_slurm.XXXXXX)
cleanup() { "$src/tests/slurm/local_cluster.sh" stop "$work/cluster" || true; }
trap cleanup EXIT
"$src/tests/slurm/local_cluster.sh" start "$work/cluster"
export SLURM_CONF=$work/cluster/slurm.conf
cd "$work"
only='^geom_(S0|one_wing|mu0)$'
python3 "$src/scenarios/scallop/sweep.py" --preset ci --exe "$swimmer" --root "$work/runs" --beds "$work/beds" \
  --only "$only" --slurm "$work/jobs" --cpus-per-task 1 --time 20
"$work/jobs/submit.sh"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h)" ] || { echo "FAIL: jobs still queued after 600 s:"; squeue; exit 1; }
status=0
for c in geom_S0 geom_one_wing geom_mu0; do
  s=$work/runs/$c/summary.toml
  if grep -q '^complete = true' "$s" 2>/dev/null; then
    echo "$c: $(grep -E '^dy_over_L_mean' "$s")"
  else
    echo "FAIL: $c has no complete summary"; status=1
  fi
done
grep -q "prepared bed:" "$work"/jobs/logs/beds_*.out || { echo "FAIL: the beds job prepared nothing"; status=1; }
rows=$(($(wc -l < "$work/runs/summary.csv") - 1))
[ "$rows" -eq 3 ] || { echo "FAIL: summary.csv has $rows cases, not 3"; status=1; }
# each array task an MPI job of 2 processes (--ranks-per-task 2): the case split in slabs
python3 "$src/scenarios/scallop/sweep.py" --preset ci --exe "$swimmer" --root "$work/runs_mpi" --beds "$work/beds" \
  --only '^geom_S11$' --slurm "$work/jobs_mpi" --cpus-per-task 1 --ranks-per-task 2 --time 20
"$work/jobs_mpi/submit.sh"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
s=$work/runs_mpi/geom_S11/summary.toml
# (the task's own summary says 2 processes; the summary job's one-process look rewrites it with 1)
if grep -q '^complete = true' "$s" 2>/dev/null && grep -q '^processes = 2$' "$work"/jobs_mpi/logs/case_*.out &&
    grep -q "^mpi traffic (2 processes" "$work"/jobs_mpi/logs/case_*.out; then
  echo "geom_S11 as a 2-process array task: $(grep -E '^dy_over_L_mean' "$s"); the summary job found it finished"
  grep -q "is finished" "$work/runs_mpi/geom_S11/log.txt" || { echo "FAIL: the summary job did not find the split run finished"; status=1; }
else
  echo "FAIL: geom_S11 did not finish as a 2-process MPI task"; status=1
fi
[ $status -eq 0 ] && echo PASS || { tail -n 20 "$work"/jobs/logs/*.out; grep -h -E "^processes|^mpi|rror" "$work"/jobs_mpi/logs/*.out "$s"; }
exit $status
