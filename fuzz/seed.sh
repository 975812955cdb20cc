#!/bin/sh
# Seeds the corpora of the cargo fuzz targets (docs/reliability.md) from the shipped
# files: fuzz/corpus/urdf from models/*.urdf and the test fixtures, fuzz/corpus/scenario
# from scenarios/*.toml but the two 4 × 5-link box scenarios, fuzz/corpus/trace from the first rows of traces that
# `slung run` writes for three shipped scenarios (a vehicle, a closed loop with its
# control.csv, an assembly). The corpora are not kept in git (fuzz/.gitignore).
#
#   fuzz/seed.sh            # builds slung (dev profile) if SLUNG is not set
#   SLUNG=target/release/slung fuzz/seed.sh
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
corpus="$root/fuzz/corpus"
mkdir -p "$corpus/urdf" "$corpus/scenario" "$corpus/trace"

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
done
for t in urdf scenario trace; do
    echo "$t: $(ls "$corpus/$t" | wc -l) files, $(cat "$corpus/$t"/* | wc -c) bytes"
done
