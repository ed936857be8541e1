#!/usr/bin/env bash
# Cluster sweeps against a real Slurm: starts a one-node cluster (scripts/slurm-cluster.sh:
# munged, slurmctld, slurmd from ci/slurm/slurm.conf.in, state in a temporary folder), and
#  1. submits a 4-variant chain sweep and a 2-variant 2-D packing sweep, waits for them,
#     collects, and checks that sweep.csv equals the local sweep's byte for byte;
#  2. a variant that fails (its --set names a state file not made yet) is a failed row with
#     its error in sweep.csv and `status`; once the file exists, --resubmit-failed sends
#     only that variant and leaves the finished one alone;
#  3. a task sent SIGTERM mid-run (as Slurm does at the time limit) leaves no summary.json
#     but its checkpoint; resubmitted, it resumes from the checkpoint and completes.
# The daemons are stopped by their process ids at the end, also on failure.
#
#   scripts/slurm-test.sh [GRAINWAVE_BINARY]     # default target/release/grainwave
#
# Needs root, Debian's slurm-wlm and munge; fails loudly when they are missing.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
G="$(realpath "${1:-$here/target/release/grainwave}")"
[[ -x "$G" ]] || { echo "slurm-test.sh: no grainwave binary at $G (cargo build --release)" >&2; exit 1; }
work="$(mktemp -d /tmp/grainwave-slurm-test.XXXXXX)"
state="$work/cluster"
cleanup() {
  "$here/scripts/slurm-cluster.sh" stop "$state" || true
  if [[ "${KEEP:-0}" != 1 ]]; then rm -rf "$work"; else echo "kept $work"; fi
}
trap cleanup EXIT
eval "$("$here/scripts/slurm-cluster.sh" start "$state")"
export SLURM_CONF
fail() { echo "slurm-test.sh: FAILED: $*" >&2; exit 1; }

# waits (at most $2 s) until no variant of sweep $1 is pending or running
wait_sweep() {
  local dir="$1" limit="${2:-180}" t=0
  while true; do
    left="$("$G" sweep status "$dir" --json | python3 -c 'import json,sys; print(sum(s["state"] in ("pending","running") for s in json.load(sys.stdin)))')"
    [[ "$left" == 0 ]] && return 0
    (( t >= limit )) && { "$G" sweep status "$dir"; squeue || true; fail "$dir: not finished after $limit s"; }
    sleep 1; t=$((t + 1))
  done
}
state_of() { "$G" sweep status "$1" --json | python3 -c "import json,sys; print(json.load(sys.stdin)[$2]['state'])"; }

cd "$work"
cp "$here/examples/packings/drop_on_disks.toml" "$here/examples/packings/disk_column.csv" .

echo "== 1. a chain sweep and a 2-D packing sweep on Slurm equal the local sweeps"
chain="$here/examples/thesis/hertz_chain.toml"
"$G" sweep "$chain" --set striker.velocity=0.05,0.1,1,2 --out chain-local -q
"$G" sweep "$chain" --set striker.velocity=0.05,0.1,1,2 --slurm --out chain-slurm --max-parallel 2 --submit
"$G" sweep drop_on_disks.toml --set walls.0.drop_height=0.005,0.01 --out disks-local -q
"$G" sweep drop_on_disks.toml --set walls.0.drop_height=0.005,0.01 --slurm --out disks-slurm --cpus-per-task 2 --submit
grep -q -- "--array=0-3%2" chain-slurm/sweep.sbatch || fail "the chain script lacks --array=0-3%2"
wait_sweep chain-slurm
wait_sweep disks-slurm
"$G" sweep collect chain-slurm -q
"$G" sweep collect disks-slurm -q
cmp chain-local/sweep.csv chain-slurm/sweep.csv || fail "chain sweep.csv differs from the local sweep's"
cmp disks-local/sweep.csv disks-slurm/sweep.csv || fail "2-D sweep.csv differs from the local sweep's"
for f in sweep_speed.png sweep_arrivals.png summary.json; do
  [[ -f chain-slurm/$f ]] || fail "collect wrote no $f"
done
grep -q '"threads": 2' disks-slurm/tasks/0000.json || fail "the 2-D task did not run on its 2 CPUs"
# idempotent: the same command again submits nothing
out="$("$G" sweep "$chain" --set striker.velocity=0.05,0.1,1,2 --slurm --out chain-slurm --submit)"
grep -q "already submitted" <<<"$out" || fail "a second --submit sent the sweep again: $out"

echo "== 2. a failed variant is a row with its error; --resubmit-failed reruns only it"
"$G" sweep drop_on_disks.toml --set particles.file=disk_column.csv,column_b.csv --slurm --out files --submit
wait_sweep files
[[ "$(state_of files 1)" == failed ]] || fail "variant 1 is not failed"
"$G" sweep status files | grep -q "column_b.csv" || fail "status does not show the error"
"$G" sweep collect files -q
grep -q "^1,column_b.csv,failed,.*column_b.csv" files/sweep.csv || fail "sweep.csv lacks the failed row: $(cat files/sweep.csv)"
before="$(stat -c %Y.%i files/runs/0000/summary.json)"
cp disk_column.csv column_b.csv
out="$("$G" sweep drop_on_disks.toml --set particles.file=disk_column.csv,column_b.csv --slurm --out files --resubmit-failed)"
grep -q "1 variant (1)" <<<"$out" || fail "--resubmit-failed did not send only variant 1: $out"
wait_sweep files
[[ "$(state_of files 1)" == done ]] || fail "variant 1 did not complete after the fix"
[[ "$(stat -c %Y.%i files/runs/0000/summary.json)" == "$before" ]] || fail "variant 0 was run again"
"$G" sweep collect files -q
grep -q "^1,column_b.csv,ok," files/sweep.csv || fail "sweep.csv lacks the fixed row"

echo "== 3. SIGTERM mid-run leaves no summary; resubmitted, the task resumes and completes"
"$G" sweep drop_on_disks.toml --set simulation.duration=10,0.01 --slurm --checkpoint-every 0.1s --out killed --submit
for _ in $(seq 120); do [[ -f killed/checkpoints/0000.npz ]] && break; sleep 0.5; done
[[ -f killed/checkpoints/0000.npz ]] || fail "no checkpoint appeared"
job="$(python3 -c 'import json; print(json.load(open("killed/jobs.json"))[0]["job_id"])')"
scancel --full --signal=TERM "${job}_0"
for _ in $(seq 60); do [[ "$(state_of killed 0)" == interrupted ]] && break; sleep 0.5; done
[[ "$(state_of killed 0)" == interrupted ]] || fail "variant 0 is $(state_of killed 0), not interrupted"
[[ ! -e killed/runs/0000/summary.json ]] || fail "a killed task left summary.json"
# Slurm drops the job from its queue (the status turns "interrupted") while the task may still
# be removing its staging folder after the signal: give it up to 10 s, then it must be gone
for _ in $(seq 20); do ls -a killed/runs | grep -q partial || break; sleep 0.5; done
ls -a killed/runs | grep -q partial && fail "a killed task left its unfinished folder"
[[ -f killed/checkpoints/0000.npz ]] || fail "the checkpoint did not survive"
wait_sweep killed
"$G" sweep drop_on_disks.toml --set simulation.duration=10,0.01 --slurm --checkpoint-every 0.1s --out killed --resubmit-failed
wait_sweep killed 300
[[ "$(state_of killed 0)" == done ]] || fail "the resubmitted variant did not complete"
python3 - <<'EOF' || fail "the resubmitted variant did not resume from its checkpoint"
import json
r = json.load(open("killed/runs/0000/summary.json"))["restart"]
assert r["resumed_at_step"] > 0, r
print("resumed at step", r["resumed_at_step"], "of", json.load(open("killed/runs/0000/summary.json"))["steps"])
EOF
echo "slurm-test.sh: all passed"
