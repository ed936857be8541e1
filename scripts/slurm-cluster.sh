#!/usr/bin/env bash
# A one-node Slurm cluster for tests: munged, slurmctld and slurmd started from
# ci/slurm/slurm.conf.in with state under a temporary folder, and stopped by their process ids.
#
#   scripts/slurm-cluster.sh start STATE_DIR   # prints `export SLURM_CONF=...` on success
#   scripts/slurm-cluster.sh stop STATE_DIR    # kills the daemons whose pids are in STATE_DIR
#
# Needs Debian's slurm-wlm and munge (apt-get install -y slurm-wlm munge) and root (SlurmUser
# root); fails loudly, never skips, when they are missing.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cmd="${1:?usage: slurm-cluster.sh start|stop STATE_DIR}"
state="${2:?usage: slurm-cluster.sh start|stop STATE_DIR}"

stop() {
  for f in slurmd slurmctld munged; do
    if [[ -f "$state/$f.pid" ]]; then
      pid="$(cat "$state/$f.pid")"
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$state/$f.pid"
    fi
  done
}

case "$cmd" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "slurm-cluster.sh: unknown command $cmd (start or stop)" >&2; exit 2 ;;
esac

for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" >/dev/null || {
    echo "slurm-cluster.sh: $tool not found: install Debian's slurm-wlm and munge (apt-get install -y slurm-wlm munge)" >&2
    exit 1
  }
done
[[ "$(id -u)" == 0 ]] || { echo "slurm-cluster.sh: needs root (SlurmUser=root in the test cluster)" >&2; exit 1; }

mkdir -p "$state"/{ctld,spool,munge}
state="$(cd "$state" && pwd)"
host="$(hostname -s)"
cpus="$(nproc)"
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
# free ports, so that a second cluster (or a site's) does not collide
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
ctld_port="$(port)"; slurmd_port="$(port)"
sed -e "s|@HOST@|$host|g" -e "s|@STATE@|$state|g" -e "s|@CPUS@|$cpus|g" -e "s|@MEM_MB@|$mem_mb|g" \
    -e "s|@CTLD_PORT@|$ctld_port|g" -e "s|@SLURMD_PORT@|$slurmd_port|g" \
    "$here/ci/slurm/slurm.conf.in" > "$state/slurm.conf"
export SLURM_CONF="$state/slurm.conf"

# munge: a fresh key and socket of our own
dd if=/dev/urandom bs=1 count=1024 of="$state/munge/munge.key" status=none
chmod 700 "$state/munge"; chmod 400 "$state/munge/munge.key"
munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
       --pid-file="$state/munged.pid" --log-file="$state/munged.log" --seed-file="$state/munge/seed"
for _ in $(seq 50); do [[ -S "$state/munge/munge.socket" ]] && break; sleep 0.1; done
# slurm finds munge's socket through the auth plugin's option
echo "AuthInfo=socket=$state/munge/munge.socket" >> "$state/slurm.conf"

trap 'echo "slurm-cluster.sh: start failed; logs in $state" >&2; stop' ERR
slurmctld -f "$state/slurm.conf"
slurmd -f "$state/slurm.conf"
# wait until the node is idle
for _ in $(seq 150); do
  if sinfo -h -o "%t" 2>/dev/null | grep -qE '^idle'; then
    trap - ERR
    echo "export SLURM_CONF=$state/slurm.conf"
    exit 0
  fi
  sleep 0.2
done
echo "slurm-cluster.sh: the node did not become idle in 30 s; sinfo says: $(sinfo -h 2>&1 || true)" >&2
tail -n 20 "$state/slurmctld.log" "$state/slurmd.log" >&2 || true
stop
exit 1
