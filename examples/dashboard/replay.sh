#!/usr/bin/env bash
# Replays a recorded (or synthetic) experiment into a live folder, as the acquisition PC
# writes it: the settings and logs first, then one record every SECONDS, each written under a
# temporary name and renamed.
#   examples/dashboard/replay.sh SOURCE DEST [SECONDS]
# SOURCE is a folder with records/ (and pressure.csv), as synth_records writes it.
set -euo pipefail
src=${1:?usage: replay.sh SOURCE DEST [SECONDS]}
dst=${2:?usage: replay.sh SOURCE DEST [SECONDS]}
pause=${3:-0.2}
[ -d "$src/records" ] || { echo "replay.sh: no $src/records" >&2; exit 1; }
mkdir -p "$dst/records"
[ -f "$src/pressure.csv" ] && cp "$src/pressure.csv" "$dst/"
[ -f "$src/records/tof.toml" ] && cp "$src/records/tof.toml" "$dst/records/"
# the settings are in place before the watcher is started (see the example's README)
sleep "${REPLAY_START_S:-2}"
for f in $(ls "$src/records" | grep -v '\.toml$' | sort); do
  cp "$src/records/$f" "$dst/records/.$f.part"
  mv "$dst/records/.$f.part" "$dst/records/$f"
  sleep "$pause"
done
echo "replay.sh: $(ls "$src/records" | grep -vc '\.toml$') records written to $dst/records" >&2
