#!/usr/bin/env bash
# The test command (README, .ci/run): the Rust tests of the whole workspace, then the Python
# bindings: a virtual environment (.venv, or $GRAINWAVE_VENV) with pytest, numpy, scipy,
# obspy and pims from the package index, the extension (the workspace's release build of
# crates/grainwave-py, copied into python/grainwave/) and pytest python/tests.
#
# Everything is built with the release profile, once: the tests (`cargo test --release`),
# the `grainwave` binary they run (target/release/grainwave) and the extension share the
# compiled crates, so `cargo build --release --workspace` afterwards only links.
#
#   scripts/test.sh              # everything
#   scripts/test.sh --rust       # only cargo test --workspace --locked --release
#   scripts/test.sh --python     # only the Python part
#   scripts/test.sh --slurm      # only the cluster sweeps against a real one-node Slurm
#
# Without python3 the Python part is skipped with a warning, unless GRAINWAVE_REQUIRE_PYTHON=1
# (CI), where it is an error. A failing pip install always fails the script. Likewise the
# Slurm part (scripts/slurm-test.sh: root, Debian's slurm-wlm and munge) is skipped with a
# warning without them, unless GRAINWAVE_REQUIRE_SLURM=1 (CI installs them). The dashboard's
# browser tests (crates/grainwave/tests/dashboard_browser.rs: Debian's chromium, headless)
# pass with a warning here without chromium, unless GRAINWAVE_REQUIRE_BROWSER=1 (CI). The
# decomposed runs on 2 and 3 MPI ranks (crates/grainwave-mpi, feature `mpi`: Debian's
# openmpi-bin, libopenmpi-dev and libclang-dev) are skipped with a warning without them,
# unless GRAINWAVE_REQUIRE_MPI=1 (CI installs them).
set -euo pipefail
cd "$(dirname "$0")/.."

what="${1:-all}"
case "$what" in
  all | --rust | --python | --slurm) ;;
  *) echo "usage: scripts/test.sh [--rust | --python | --slurm]" >&2; exit 2 ;;
esac

slurm_part() {
  echo "== scripts/slurm-test.sh (a one-node Slurm cluster)"
  if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1 || [ "$(id -u)" != 0 ]; then
    if [ "${GRAINWAVE_REQUIRE_SLURM:-0}" = 1 ]; then
      echo "error: the Slurm tests need root, slurm-wlm and munge (apt-get install -y slurm-wlm munge), and GRAINWAVE_REQUIRE_SLURM=1" >&2
      exit 1
    fi
    echo "warning: no slurmctld/munged (or not root): the Slurm tests were NOT run (apt-get install -y slurm-wlm munge)" >&2
    return 0
  fi
  scripts/slurm-test.sh target/release/grainwave
}
# The MPI tests run inside the one workspace test build (feature grainwave-mpi/mpi), so they
# share its compiled crates; without MPI the workspace is tested without the feature.
mpi_features() {
  if ! command -v mpirun >/dev/null 2>&1 || ! command -v mpicc >/dev/null 2>&1 \
    || ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1; then
    if [ "${GRAINWAVE_REQUIRE_MPI:-0}" = 1 ]; then
      echo "error: the MPI tests need mpirun, mpicc and libclang (apt-get install -y openmpi-bin libopenmpi-dev libclang-dev), and GRAINWAVE_REQUIRE_MPI=1" >&2
      exit 1
    fi
    echo "warning: no mpirun/mpicc/libclang: the MPI tests (crates/grainwave-mpi, mpirun -np 2 and 3) will NOT run (apt-get install -y openmpi-bin libopenmpi-dev libclang-dev)" >&2
    return 0
  fi
  echo "--features grainwave-mpi/mpi"
}

if [ "$what" = --slurm ]; then
  cargo build --release --locked -p grainwave
  slurm_part
  exit 0
fi

if [ "$what" != --python ]; then
  mpi=$(mpi_features)
  echo "== cargo test --workspace --locked --release $mpi"
  if ! command -v chromium >/dev/null 2>&1 && [ -z "${GRAINWAVE_CHROMIUM:-}" ]; then
    if [ "${GRAINWAVE_REQUIRE_BROWSER:-0}" = 1 ]; then
      echo "error: chromium not found and GRAINWAVE_REQUIRE_BROWSER=1 (apt-get install -y chromium)" >&2
      exit 1
    fi
    echo "warning: no chromium: the dashboard's browser tests will NOT run (apt-get install -y chromium)" >&2
  fi
  # shellcheck disable=SC2086 # $mpi is empty or one flag and its value
  cargo test --workspace --locked --release $mpi
  # files over ~600 lines and functions over ~150 need their reason in docs/developing.md
  if command -v python3 >/dev/null 2>&1; then
    echo "== scripts/sizes.py --check"
    python3 scripts/sizes.py --check >/dev/null || { python3 scripts/sizes.py | grep "no reason"; exit 1; }
  fi
fi
[ "$what" = --rust ] && exit 0

echo "== Python bindings"
PY="${PYTHON:-python3}"
if ! command -v "$PY" >/dev/null 2>&1; then
  if [ "${GRAINWAVE_REQUIRE_PYTHON:-0}" = 1 ]; then
    echo "error: $PY not found, and GRAINWAVE_REQUIRE_PYTHON=1: install Python >= 3.10 (with venv)" >&2
    exit 1
  fi
  echo "warning: $PY not found: the Python tests were NOT run (set PYTHON=/path/to/python3)" >&2
  exit 0
fi
# The extension and the CLI binary from the workspace build that `cargo test --workspace
# --release` compiled for (same crates, same features: only the links are new; `maturin
# develop` would select grainwave-py alone and compile everything again). Built before the
# virtual environment is active: pyo3's build script reruns when VIRTUAL_ENV changes.
cargo build --release --workspace --locked
VENV="${GRAINWAVE_VENV:-.venv}"
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV" || {
    echo "error: cannot create the virtual environment $VENV (on Debian/Ubuntu: apt-get install python3-venv)" >&2
    exit 1
  }
fi
export VIRTUAL_ENV="$PWD/$VENV"
export PATH="$VIRTUAL_ENV/bin:$PATH"
if ! python -m pip install --quiet --disable-pip-version-check \
  pytest numpy scipy obspy pims; then
  echo "error: pip could not install pytest/numpy/scipy/obspy/pims (network? proxy?): the Python tests did not run" >&2
  exit 1
fi
# The extension goes beside the package in python/grainwave/, as `maturin develop` puts it.
cp target/release/lib_grainwave.so python/grainwave/_grainwave.abi3.so
export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"
GRAINWAVE_BIN="$PWD/target/release/grainwave" python -m pytest -p no:cacheprovider -q python/tests
slurm_part
