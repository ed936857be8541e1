#!/usr/bin/env bash
# Runs the same three commands with two grainwave binaries and compares every summary.json
# and every CSV they write, number for number, except wall times, throughputs, versions and
# provenance (scripts/compare_outputs.py lists the keys it ignores).
#
#   scripts/compare-runs.sh OLD_BINARY NEW_BINARY [WORK_FOLDER]
#
# The runs (issue 19's refactoring check):
#   1. examples/thesis/hertz_chain.toml (the whole run);
#   2. examples/waves/photoelastic_cell.toml with --set simulation.duration=0.002;
#   3. grainwave tof on 60 records of the synthetic flight of examples/tof (made by the
#      grainwave-signal example `synth_records`, built here in release mode);
#   4. grainwave pressure on that data set's pressure log, attached to run 3's results.csv.
# Exit status 0 when every file matches; otherwise the differences are printed.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
cd "$root"

if [ ! -d "$work/tof-data/records" ]; then
  cargo run --quiet --release --locked -p grainwave-signal --example synth_records -- "$work/tof-data" 60 >/dev/null
fi

for tag in old new; do
  bin=$old
  [ "$tag" = new ] && bin=$new
  rm -rf "$work/$tag"
  mkdir -p "$work/$tag"
  "$bin" run examples/thesis/hertz_chain.toml --out "$work/$tag/hertz_chain" >/dev/null
  "$bin" run examples/waves/photoelastic_cell.toml --set simulation.duration=0.002 \
    --out "$work/$tag/photoelastic_cell" >/dev/null
  "$bin" tof "$work/tof-data/records" --out "$work/$tag/tof" >/dev/null
  "$bin" pressure "$work/tof-data/pressure.csv" --config "$work/tof-data/records/tof.toml" \
    --results "$work/$tag/tof/results.csv" --out "$work/$tag/pressure" --no-plots -q >/dev/null
done

python3 "$root/scripts/compare_outputs.py" "$work/old" "$work/new"
