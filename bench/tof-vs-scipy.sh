#!/usr/bin/env bash
# grainwave tof vs a SciPy loop on the same 1,000 NPY records (issue 23's analysis path), one
# thread each, interleaved repetitions, on this machine:
#
#   bench/tof-vs-scipy.sh [RECORDS=1000] [REPS=3]
#   FORMAT=npz bench/tof-vs-scipy.sh      # the same records as sensor-record NPZ files
#
# The records (3 × 25,000 samples at 1 µs: time and two channels) are written once by
# bench/gen_tof_records.py into $TOF_DIR (default /tmp/grainwave-tof-bench-N). grainwave runs
# `tof DIR --picker peak --filter lowpass --cutoff-hz 50000 --order 4 --no-plots --threads 1`;
# SciPy runs bench/tof_scipy.py (sosfiltfilt on both channels, argmax). Needs numpy and
# scipy in $PYTHON (default: .venv/bin/python, else python3). Prints one line per run, then
# the medians in records/s.
set -euo pipefail
N=${1:-1000}
REPS=${2:-3}
die() { echo "tof-vs-scipy: $*" >&2; exit 1; }
case $N in '' | *[!0-9]* | 0) die "RECORDS must be a positive integer, got '$N'" ;; esac
case $REPS in '' | *[!0-9]* | 0) die "REPS must be a positive integer, got '$REPS'" ;; esac
ROOT=$(cd "$(dirname "$0")/.." && pwd)
GW=${GRAINWAVE:-$ROOT/target/release/grainwave}
PYTHON=${PYTHON:-$ROOT/.venv/bin/python}
[ -x "$PYTHON" ] || PYTHON=python3
"$PYTHON" -c "import numpy, scipy" 2>/dev/null || die "$PYTHON lacks numpy or scipy (pip install numpy scipy)"
if [ ! -x "$GW" ]; then
    echo "tof-vs-scipy: building grainwave (cargo build --release -p grainwave)" >&2
    (cd "$ROOT" && cargo build --release -p grainwave >&2)
fi
FORMAT=${FORMAT:-npy}
case $FORMAT in npy | npz) ;; *) die "FORMAT must be npy or npz, got '$FORMAT'" ;; esac
DIR=${TOF_DIR:-/tmp/grainwave-tof-bench-$FORMAT-$N}
if [ "$(find "$DIR" -name "*.$FORMAT" 2>/dev/null | wc -l)" -ne "$N" ]; then
    rm -rf "$DIR"
    "$PYTHON" "$ROOT/bench/gen_tof_records.py" "$DIR" "$N" 25000 "$FORMAT"
fi
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
echo "  machine $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
echo "  $("$GW" --version), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"
gw_rates=() sp_rates=()
for r in $(seq "$REPS"); do
    rm -rf "$OUT/tof"
    t0=$(date +%s.%N)
    "$GW" tof "$DIR" --picker peak --filter lowpass --cutoff-hz 50000 --order 4 --no-plots \
        --threads 1 --distance-m 0.1 --out "$OUT/tof" -q
    t1=$(date +%s.%N)
    rows=$(($(wc -l < "$OUT/tof/results.csv") - 1))
    [ "$rows" -eq "$N" ] || die "grainwave analysed $rows of $N records (see $OUT/tof/skipped.csv)"
    g=$(awk -v n="$N" -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", n / (b - a)}')
    echo "  grainwave rep $r: $N records in $(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}') s, $g records/s"
    line=$(OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$PYTHON" "$ROOT/bench/tof_scipy.py" "$DIR")
    s=$(echo "$line" | awk '{print $6}')
    echo "  SciPy     rep $r: $line"
    gw_rates+=("$g") sp_rates+=("$s")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
mg=$(median "${gw_rates[@]}") ms=$(median "${sp_rates[@]}")
echo
echo "| code | records/s (median of $REPS, one thread, wall) | vs SciPy |"
echo "|---|---|---|"
echo "| SciPy loop (sosfiltfilt ×2, argmax) | $ms | 1 |"
echo "| grainwave tof --picker peak | $mg | $(awk -v a="$mg" -v b="$ms" 'BEGIN {printf "%.2f×", a / b}') |"
