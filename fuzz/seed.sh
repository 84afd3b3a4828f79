#!/usr/bin/env bash
# Seeds the fuzz corpora from the bundled examples: grasp files, a wrench stream, and the
# payloads (the bytes after the 24-byte header) of two small tables, one of point contacts
# and one with a contact of each model, which the table target frames with a correct
# header and checksum before it mutates them.
set -euo pipefail
cd "$(dirname "$0")"
mkdir -p corpus/grasp_file corpus/wrench_csv corpus/table_file
cp ../examples/*.toml seeds/*.toml corpus/grasp_file/
printf 't,fx,fy,fz,tx,ty,tz\n0,0,0,-1,0,0,0\n0.005,1e-33,-2.5,3,0.1,0,-1e3\n' > corpus/wrench_csv/two.csv
table="$(mktemp)"
cargo run --release -q --manifest-path ../Cargo.toml -- build seeds/pinch3.toml -o "$table" --quiet
tail -c +25 "$table" > corpus/table_file/pinch3.payload
cargo run --release -q --manifest-path ../Cargo.toml -- build seeds/mixed3.toml -o "$table" --quiet
tail -c +25 "$table" > corpus/table_file/mixed3.payload
rm -f "$table"
