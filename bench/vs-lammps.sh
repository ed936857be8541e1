#!/usr/bin/env bash
# grainwave vs LAMMPS on the dense Hertz packing of ../shared/bench/packing/, on this machine,
# one code after the other (interleaved repetitions), with 1 and 2 threads / MPI ranks.
#
#   bench/vs-lammps.sh [STEPS] [REPS] [THREADS...]      (defaults: 500 3 1 2)
#
# Environment: PACKING_DIR (default: ../shared/bench/packing from the repository root),
# GRAINWAVE (the binary; default: target/release/grainwave, built if missing),
# GRAINWAVE_BEFORE (optional: a second grainwave binary, e.g. built from an earlier commit;
# each repetition then also runs it, interleaved, on the packing and on `grainwave bench
# chain`, and the tables compare the two),
# GRAINWAVE_MPI (optional: a grainwave binary built with `--features mpi`; for each thread
# count T > 1 each repetition then also runs `mpirun -np T GRAINWAVE_MPI bench packing
# --threads 1`, the packing decomposed over T ranks, beside LAMMPS on T ranks),
# RESULTS (a file to which the table is also written),
# FRICTION (optional: a friction coefficient μ > 0; both codes then run the frictional
# elastic deck, grainwave with `--friction μ --velocity-arm radius` and LAMMPS with
# bench/in.friction (`tangential mindlin_rescale/force NULL 0.0 μ`); the kinetic energies are
# translational, LAMMPS's `ke`, and each run line also shows the rotational energy),
# RESTITUTION and TANGENTIAL_DAMPING (optional, with FRICTION: e in (0, 1) and the tangential
# dashpot ratio x ≥ 0; grainwave adds `--restitution e --damping-rule lammps_tsuji
# --tangential-damping x`, LAMMPS `-var dmodel tsuji -var ecoef e -var xgt x`, i.e.
# `damping tsuji limit_damping`: the damped frictional deck, the same physics in both).
#
# Prints one line per run, then a table: code, threads, median particle-steps/s (min–max),
# ratio to LAMMPS at the same thread count, grainwave's scaling over its own single-thread
# figure, and both codes' translational kinetic energy after STEPS steps (they must agree:
# 0.0052855345 J after 500 steps).
set -euo pipefail

STEPS=${1:-500}
REPS=${2:-3}
shift $(($# < 2 ? $# : 2))
THREADS=("$@")
[ ${#THREADS[@]} -gt 0 ] || THREADS=(1 2)

ROOT=$(cd "$(dirname "$0")/.." && pwd)
DIR=${PACKING_DIR:-$ROOT/../shared/bench/packing}
GW=${GRAINWAVE:-$ROOT/target/release/grainwave}

die() { echo "vs-lammps: $*" >&2; exit 1; }
FRICTION=${FRICTION:-}
GW_CONTACT=()
LMP_DECK=(-in in.packing)
if [ -n "$FRICTION" ]; then
    awk -v m="$FRICTION" 'BEGIN {exit !(m ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ && m + 0 > 0)}' ||
        die "FRICTION must be a number > 0, got '$FRICTION'"
    GW_CONTACT=(--friction "$FRICTION" --velocity-arm radius)
    LMP_DECK=(-in "$ROOT/bench/in.friction" -var mu "$FRICTION")
    RESTITUTION=${RESTITUTION:-}
    TANGENTIAL_DAMPING=${TANGENTIAL_DAMPING:-0}
    if [ -n "$RESTITUTION" ]; then
        awk -v e="$RESTITUTION" 'BEGIN {exit !(e ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ && e + 0 > 0 && e + 0 < 1)}' ||
            die "RESTITUTION must be a number in (0, 1), got '$RESTITUTION'"
        awk -v x="$TANGENTIAL_DAMPING" 'BEGIN {exit !(x ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/)}' ||
            die "TANGENTIAL_DAMPING must be a number >= 0, got '$TANGENTIAL_DAMPING'"
        GW_CONTACT+=(--restitution "$RESTITUTION" --damping-rule lammps_tsuji --tangential-damping "$TANGENTIAL_DAMPING")
        LMP_DECK+=(-var dmodel tsuji -var ecoef "$RESTITUTION" -var xgt "$TANGENTIAL_DAMPING")
    fi
elif [ -n "${RESTITUTION:-}" ]; then
    die "RESTITUTION needs FRICTION (the damped deck is the frictional one)"
fi
case $STEPS in '' | *[!0-9]* | 0) die "STEPS must be a positive integer, got '$STEPS'" ;; esac
case $REPS in '' | *[!0-9]* | 0) die "REPS must be a positive integer, got '$REPS'" ;; esac
for t in "${THREADS[@]}"; do
    case $t in '' | *[!0-9]* | 0) die "thread counts must be positive integers, got '$t'" ;; esac
done
[ -f "$DIR/packing.csv" ] || die "no $DIR/packing.csv (set PACKING_DIR)"
[ -f "$DIR/in.packing" ] && [ -f "$DIR/packing.data" ] || die "no in.packing/packing.data in $DIR"

if ! command -v lmp >/dev/null; then
    echo "vs-lammps: installing LAMMPS (apt-get install -y lammps)" >&2
    SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get install -y lammps >&2 || { $SUDO apt-get update >&2 && $SUDO apt-get install -y lammps >&2; } ||
        die "could not install LAMMPS; install the 'lammps' package (binary lmp) and rerun"
fi
if [ ! -x "$GW" ]; then
    echo "vs-lammps: building grainwave (cargo build --release -p grainwave)" >&2
    (cd "$ROOT" && cargo build --release -p grainwave >&2)
fi
MPIRUN=(mpirun)
[ "$(id -u)" = 0 ] && MPIRUN+=(--allow-run-as-root)
MPIRUN+=(--bind-to none)

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
RAW=$TMP/raw # code threads particle_steps_per_s kinetic_energy_J per_cpu_second_per_thread

json_num() { sed -n "s/^ *\"$1\": *\([-0-9.eE+]*\),\{0,1\}$/\1/p" "$2" | head -1; }

GWB=${GRAINWAVE_BEFORE:-}
[ -z "$GWB" ] || [ -x "$GWB" ] || die "GRAINWAVE_BEFORE=$GWB is not an executable"

run_grainwave() { # threads rep [label binary]
    local code=${3:-grainwave} bin=${4:-$GW}
    local out=$TMP/$code-$1-$2.json
    "$bin" bench packing "$DIR/packing.csv" --steps "$STEPS" --threads "$1" ${GW_CONTACT[@]+"${GW_CONTACT[@]}"} --json >"$out" ||
        die "$code failed (threads $1)"
    local pss ke err rb cpu rot
    pss=$(json_num particle_steps_per_second "$out")
    rot=$(json_num rotational_energy_j "$out")
    ke=$(json_num kinetic_energy_j "$out")
    err=$(json_num relative_energy_error "$out")
    rb=$(json_num neighbor_rebuilds "$out")
    cpu=$(json_num particle_steps_per_cpu_second_per_thread "$out")
    echo "$code $1 $pss $ke ${cpu:-nan}" >>"$RAW"
    printf '  %-10s threads %d  rep %d: %.4g particle-steps/s, KE %.10g J (rotational %.10g J), energy error %.2g, %d rebuilds\n' \
        "$code" "$1" "$2" "$pss" "$ke" "${rot:-0}" "$err" "$rb" >&2
}

GWM=${GRAINWAVE_MPI:-}
[ -z "$GWM" ] || [ -x "$GWM" ] || die "GRAINWAVE_MPI=$GWM is not an executable"

run_grainwave_mpi() { # ranks rep: the packing decomposed over MPI ranks, one thread each
    local out=$TMP/grainwave-mpi-$1-$2.json
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "${MPIRUN[@]}" -np "$1" "$GWM" bench packing "$DIR/packing.csv" \
        --steps "$STEPS" --threads 1 ${GW_CONTACT[@]+"${GW_CONTACT[@]}"} --json >"$out" || die "grainwave on $1 MPI ranks failed"
    local pss ke err
    pss=$(json_num particle_steps_per_second "$out")
    ke=$(json_num kinetic_energy_j "$out")
    err=$(json_num relative_energy_error "$out")
    echo "grainwave-mpi $1 $pss $ke nan" >>"$RAW"
    printf '  %-10s ranks %d    rep %d: %.4g particle-steps/s, KE %.10g J, energy error %.2g\n' \
        grainwave-mpi "$1" "$2" "$pss" "$ke" "$err" >&2
}

run_chain() { # rep label binary: `grainwave bench chain` (100 beads, measured every step)
    local out=$TMP/chain-$2-$1.json
    "$3" bench chain --repeat 1 --json >"$out" || die "$2 bench chain failed"
    local pss
    pss=$(json_num particle_steps_per_second "$out")
    echo "chain-$2 1 $pss 0 nan" >>"$RAW"
    printf '  %-10s chain      rep %d: %.4g particle-steps/s\n' "$2" "$1" "$pss" >&2
}

run_lammps() { # ranks rep
    local out=$TMP/lmp-$1-$2.txt
    if [ "$1" = 1 ]; then
        (cd "$DIR" && OMP_NUM_THREADS=1 lmp "${LMP_DECK[@]}" -var nsteps "$STEPS" -log none -nocite) >"$out" 2>&1 ||
            die "LAMMPS failed (1 rank): $(tail -3 "$out")"
    else
        (cd "$DIR" && OMP_NUM_THREADS=1 "${MPIRUN[@]}" -np "$1" lmp "${LMP_DECK[@]}" -var nsteps "$STEPS" -log none -nocite) \
            >"$out" 2>&1 || die "LAMMPS failed ($1 ranks): $(tail -3 "$out")"
    fi
    # "Loop time of T on P procs for S steps with N atoms"; thermo line "S ke pe etotal"
    # (frictional deck: "S ke erot pe")
    local t n ke
    read -r t n < <(awk '/^Loop time of/ {print $4, $(NF-1)}' "$out")
    local rot
    ke=$(awk -v s="$STEPS" '$1 == s && NF == 4 {print $2}' "$out" | tail -1)
    rot=$(awk -v s="$STEPS" '$1 == s && NF == 4 {print $3}' "$out" | tail -1)
    [ -n "$t" ] && [ -n "$ke" ] || die "cannot read LAMMPS's loop time or ke from its output: $(tail -3 "$out")"
    # "97.5% CPU use with 1 MPI tasks": each rank's CPU time over the wall time
    local pss pct cpu
    pct=$(awk '/% CPU use with/ {sub("%", "", $1); print $1}' "$out" | tail -1)
    pss=$(awk -v t="$t" -v n="$n" -v s="$STEPS" 'BEGIN {printf "%.6e", n * s / t}')
    cpu=$(awk -v p="${pct:-0}" -v x="$pss" 'BEGIN {if (p > 0) printf "%.6e", x * 100 / p; else print "nan"}')
    echo "LAMMPS $1 $pss $ke $cpu" >>"$RAW"
    if [ -n "$FRICTION" ]; then
        printf '  LAMMPS     ranks   %d  rep %d: %.4g particle-steps/s, KE %s J (rotational %s J) (loop %s s)\n' "$1" "$2" "$pss" "$ke" "$rot" "$t" >&2
    else
        printf '  LAMMPS     ranks   %d  rep %d: %.4g particle-steps/s, KE %s J (loop %s s)\n' "$1" "$2" "$pss" "$ke" "$t" >&2
    fi
}

echo "vs-lammps: $STEPS steps, $REPS repetitions, threads ${THREADS[*]}, $(nproc) cores, $(date -u +%FT%TZ)" >&2
[ -z "$FRICTION" ] || echo "  frictional deck: μ = $FRICTION, restitution ${RESTITUTION:-1} (grainwave ${GW_CONTACT[*]}; LAMMPS bench/in.friction)" >&2
echo "  grainwave $("$GW" --version 2>/dev/null | head -1), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')" >&2
echo "  $(lmp -h 2>/dev/null | grep -m1 'Large-scale' | sed 's/^ *//')" >&2
for rep in $(seq 1 "$REPS"); do
    for t in "${THREADS[@]}"; do
        run_grainwave "$t" "$rep"
        [ -z "$GWB" ] || run_grainwave "$t" "$rep" grainwave-before "$GWB"
        [ -z "$GWM" ] || [ "$t" = 1 ] || run_grainwave_mpi "$t" "$rep"
        run_lammps "$t" "$rep"
    done
    if [ -n "$GWB" ]; then
        run_chain "$rep" grainwave "$GW"
        run_chain "$rep" grainwave-before "$GWB"
    fi
done

stat() { # code threads column → "median min max"
    awk -v c="$1" -v t="$2" -v k="$3" '$1 == c && $2 == t {print $k}' "$RAW" | sort -g |
        awk '{v[NR] = $1} END {
            if (NR == 0) exit 1
            m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
            print m, v[1], v[NR] }'
}
last_ke() { awk -v c="$1" -v t="$2" '$1 == c && $2 == t {k = $4} END {print k}' "$RAW"; }

{
    echo
    echo "| code | threads | particle-steps/s (median of $REPS) | min–max | vs LAMMPS | vs own 1 thread | per CPU-second per thread (median) | vs LAMMPS | KE after $STEPS steps [J] |"
    echo "|---|---|---|---|---|---|---|---|---|"
    gw1=
    lmp1=
    for t in "${THREADS[@]}"; do
        read -r lm lmin lmax < <(stat LAMMPS "$t" 3)
        read -r gm gmin gmax < <(stat grainwave "$t" 3)
        read -r lc _ _ < <(stat LAMMPS "$t" 5)
        read -r gc _ _ < <(stat grainwave "$t" 5)
        [ "$t" = 1 ] && gw1=$gm && lmp1=$lm
        awk -v t="$t" -v lm="$lm" -v lmin="$lmin" -v lmax="$lmax" -v lke="$(last_ke LAMMPS "$t")" \
            -v gm="$gm" -v gmin="$gmin" -v gmax="$gmax" -v gke="$(last_ke grainwave "$t")" -v g1="$gw1" -v l1="$lmp1" \
            -v lc="$lc" -v gc="$gc" 'BEGIN {
            ls = (l1 != "") ? sprintf("%.2f×", lm / l1) : "–"
            gs = (g1 != "") ? sprintf("%.2f×", gm / g1) : "–"
            cr = (lc + 0 > 0 && gc + 0 > 0) ? sprintf("%.2f×", gc / lc) : "–"
            printf "| LAMMPS | %d | %.3g | %.3g–%.3g | 1 | %s | %.3g | 1 | %s |\n", t, lm, lmin, lmax, ls, lc, lke
            printf "| grainwave | %d | %.3g | %.3g–%.3g | **%.2f×** | %s | %.3g | %s | %.8g |\n", t, gm, gmin, gmax, gm / lm, gs, gc, cr, gke
        }'
        if [ -n "$GWM" ] && [ "$t" != 1 ]; then
            read -r mm mmin mmax < <(stat grainwave-mpi "$t" 3)
            awk -v t="$t" -v mm="$mm" -v mmin="$mmin" -v mmax="$mmax" -v lm="$lm" -v g1="$gw1" \
                -v mke="$(last_ke grainwave-mpi "$t")" 'BEGIN {
                gs = (g1 != "") ? sprintf("%.2f×", mm / g1) : "–"
                printf "| grainwave, %d MPI ranks | %d | %.3g | %.3g–%.3g | **%.2f×** | %s | – | – | %.8g |\n", t, t, mm, mmin, mmax, mm / lm, gs, mke
            }'
        fi
        if [ -n "$GWB" ]; then
            read -r bm bmin bmax < <(stat grainwave-before "$t" 3)
            awk -v t="$t" -v bm="$bm" -v bmin="$bmin" -v bmax="$bmax" -v lm="$lm" -v gm="$gm" \
                -v bke="$(last_ke grainwave-before "$t")" 'BEGIN {
                printf "| grainwave (before) | %d | %.3g | %.3g–%.3g | %.2f× | after/before %.3f | – | – | %.8g |\n", t, bm, bmin, bmax, bm / lm, gm / bm, bke
            }'
        fi
    done
    if [ -n "$GWB" ]; then
        read -r cm cmin cmax < <(stat chain-grainwave 1 3)
        read -r bm bmin bmax < <(stat chain-grainwave-before 1 3)
        echo
        echo "| grainwave bench chain (100 beads, 60000 steps) | particle-steps/s (median of $REPS) | min–max |"
        echo "|---|---|---|"
        printf '| after | %.3g | %.3g–%.3g |\n| before | %.3g | %.3g–%.3g |\n| after/before | %.3f | |\n' \
            "$cm" "$cmin" "$cmax" "$bm" "$bmin" "$bmax" "$(awk -v a="$cm" -v b="$bm" 'BEGIN {print a / b}')"
    fi
    echo
    echo "uptime: $(uptime)"
} | tee ${RESULTS:+"$RESULTS"}
