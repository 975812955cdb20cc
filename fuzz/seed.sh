#!/bin/sh
# Seeds the corpora of the cargo fuzz targets (docs/reliability.md) from the shipped
# files: fuzz/corpus/urdf from models/*.urdf and the test fixtures, fuzz/corpus/scenario
# from scenarios/*.toml but the two 4 × 5-link box scenarios, fuzz/corpus/trace from the first rows of traces that
# `slung run` writes for three shipped scenarios (a vehicle, a closed loop with its
# control.csv, an assembly) and a five-row trace.parquet, fuzz/corpus/sweep from sweeps/*.toml and one sweep per
# dimension key, fuzz/corpus/replay from the same three runs (run.json, NUL, the
# trace's first rows, and for the closed loop NUL and its control.csv's first rows).
# The corpora are not kept in git (fuzz/.gitignore).
#
#   fuzz/seed.sh            # builds slung (dev profile) if SLUNG is not set
#   SLUNG=target/release/slung fuzz/seed.sh
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
corpus="$root/fuzz/corpus"
mkdir -p "$corpus/urdf" "$corpus/scenario" "$corpus/trace" "$corpus/sweep" "$corpus/replay"

cp models/*.urdf models/tests/data/*.urdf "$corpus/urdf/"
# Not ch4-box*.toml: loading them designs the LQR gains of the 4 × 5-link box, about
# 25 s per execution under the address sanitizer (500 a second for the others); the
# assembly controller's code is that of ch4-rod.toml and a3-unequal-hover-swing.toml.
for s in scenarios/*.toml; do
    case "$s" in scenarios/ch4-box*) ;; *) cp "$s" "$corpus/scenario/" ;; esac
done

if [ -z "${SLUNG:-}" ]; then
    cargo build --quiet -p slung-harness --bin slung
    SLUNG="${CARGO_TARGET_DIR:-$root/target}/debug/slung"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in ch3-open-loop-swing ch2-flip ch4-rod; do
    "$SLUNG" run "scenarios/$s.toml" --out "$tmp/$s" --quiet
    head -n 6 "$tmp/$s/trace.csv" > "$corpus/trace/$s.trace.csv"
    if [ -f "$tmp/$s/control.csv" ]; then
        head -n 6 "$tmp/$s/control.csv" > "$corpus/trace/$s.control.csv"
    fi
    {
        cat "$tmp/$s/run.json"
        printf '\0'
        head -n 6 "$tmp/$s/trace.csv"
        if [ -f "$tmp/$s/control.csv" ]; then
            printf '\0'
            head -n 6 "$tmp/$s/control.csv"
        fi
    } > "$corpus/replay/$s"
done

# A Parquet trace of five rows (`slung run --format parquet`): the Ch. 3 swing cut to
# 0.04 s at its 10 ms output step, run from a copy beside scenarios/ so that its model
# path holds.
sed 's/^duration = 2.0$/duration = 0.04/' scenarios/ch3-open-loop-swing.toml > scenarios/.seed-short.toml
"$SLUNG" run scenarios/.seed-short.toml --format parquet --out "$tmp/short" --quiet
rm -f scenarios/.seed-short.toml
cp "$tmp/short/trace.parquet" "$corpus/trace/ch3-open-loop-swing.trace.parquet"

# Sweeps: the shipped ones, and one random sweep of the Ch. 3 five-link controller per
# dimension key (fuzz/fuzz_targets/sweep.rs finds ../scenarios/ beside its sweeps/).
cp sweeps/*.toml "$corpus/sweep/"
for key in initial.rotation_angle initial.random_rotation initial.link_deflection \
    initial.Omega initial.v initial.x_offset model.quadrotor_mass \
    model.quadrotor_inertia model.payload_mass model.link_mass model.link_length \
    disturbance.delta_x disturbance.delta_R; do
    case "$key" in
    initial.random_rotation) values='psi = [0.1, 0.5]' ;;
    initial.* | disturbance.*) values='axis = [0.0, 1.0, 0.0]
uniform = [0.1, 0.3]' ;;
    *) values='lognormal = [0.0, 0.1]' ;;
    esac
    printf '%s\n' \
        'scenario = "../scenarios/ch3-five-link.toml"' \
        'plants = ["analytic", "rapier"]' 'duration = 2.0' 'seed = 7' 'samples = 3' '' \
        '[judge]' 'settle = 1.0' 'position = 0.05' 'payload_position = 0.1' 'psi = 0.05' '' \
        '[[dimension]]' "key = \"$key\"" "$values" > "$corpus/sweep/$key.toml"
done
for t in urdf scenario trace sweep replay; do
    echo "$t: $(ls "$corpus/$t" | wc -l) files, $(cat "$corpus/$t"/* | wc -c) bytes"
done
