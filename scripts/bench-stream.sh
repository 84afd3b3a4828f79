#!/usr/bin/env bash
# Rows per second of `graspforce solve` on a long wrench stream, file to file and from
# standard input to a pipe, with the peak resident memory of each run.
#
# The stream is the teapot trajectory (examples/teapot_a.toml's load, the paper's Section V)
# tiled: row i has t = i * 0.005 and the teapot wrench at t, written with 17 significant
# digits (made once with awk, then reused). Each binary given runs every case in turn, so
# their figures come from the same conditions; each case runs RUNS times and the median
# is printed.
#
#   scripts/bench-stream.sh                          # target/release/graspforce
#   scripts/bench-stream.sh OLD_BINARY NEW_BINARY    # side by side
#   ROWS=1000000 RUNS=5 scripts/bench-stream.sh      # a shorter stream, more runs
#   INSTRUCTIONS=100000 scripts/bench-stream.sh OLD NEW   # also user-space instructions a row
#   INSTRUCTIONS=100000 RUNS=0 scripts/bench-stream.sh OLD NEW   # the counts alone
#
# Needs GNU time (/usr/bin/time, Debian's `time` package) for the peak memory. On a loaded
# machine the seconds say little; INSTRUCTIONS=N also counts, with valgrind's callgrind,
# the instructions each binary executes on the first N rows (file to file), in total and on
# its busiest thread (`solve` reads and walks on one thread and writes on another, so the
# busiest thread bounds the rows per second on two or more cores).
set -euo pipefail
cd "$(dirname "$0")/.."

rows="${ROWS:-10000000}"
runs="${RUNS:-3}"
dir="${BENCH_DIR:-target/bench-stream}"
grasp=examples/teapot_a.toml
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || binaries=(target/release/graspforce)
for b in "${binaries[@]}"; do
  [ -x "$b" ] || { echo "error: $b is not an executable; build it with cargo build --release -p graspforce-cli" >&2; exit 2; }
done
[ -x /usr/bin/time ] || { echo "error: /usr/bin/time is missing (apt-get install time)" >&2; exit 2; }

mkdir -p "$dir"
input="$dir/teapot-$rows.csv"
if [ ! -s "$input" ]; then
  echo "writing $input ($rows rows) ..." >&2
  awk -v n="$rows" 'BEGIN {
    pi = atan2(0, -1)
    print "t,fx,fy,fz,tx,ty,tz"
    for (i = 0; i < n; i++) {
      t = i * 0.005
      a = 2 + 0.5 * sin(2.4 * pi * t); s12 = sin(1.2 * pi * t); c04 = cos(0.4 * pi * t)
      printf "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 0.5 * cos(2.4 * pi * t),
        a * sin(0.4 * pi * t), a * c04 - 5, cos(s12) * sin(c04), sin(s12), cos(s12) * cos(c04)
    }
  }' > "$input.part"
  mv "$input.part" "$input"
fi

# One timed run: "seconds peak_kib" into $dir/time; the command's summary into
# $dir/last.err.
timed() {
  /usr/bin/time -o "$dir/time" -f "%e %M" "$@" 2> "$dir/last.err" || {
    echo "error: $* failed:" >&2; cat "$dir/last.err" >&2; exit 1; }
}

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

count="${INSTRUCTIONS:-0}"
if [ "$count" -gt 0 ]; then
  command -v valgrind > /dev/null || { echo "error: INSTRUCTIONS needs valgrind" >&2; exit 2; }
  head -n $((count + 1)) "$input" > "$dir/first-$count.csv"
  printf '%-48s %16s %16s\n' binary instr/row busiest_thread/row
  for b in "${binaries[@]}"; do
    rm -f "$dir"/callgrind.out*
    valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$dir/callgrind.out" \
      "$b" solve "$grasp" --wrenches "$dir/first-$count.csv" -o "$dir/out.csv" 2> "$dir/last.err" || {
      echo "error: callgrind on $b failed:" >&2; cat "$dir/last.err" >&2; exit 1; }
    # Each file's "summary:" line is its thread's total.
    cat "$dir"/callgrind.out* | awk -v n="$count" -v b="$b" '
      /^summary:/ { t += $2; if ($2 > m) m = $2 }
      END { printf "%-48s %16.0f %16.0f\n", b, t / n, m / n }'
  done
fi

[ "$runs" -gt 0 ] || exit 0   # RUNS=0: the instruction counts alone

declare -A secs peak
for ((r = 1; r <= runs; r++)); do
  for b in "${binaries[@]}"; do
    timed "$b" solve "$grasp" --wrenches "$input" -o "$dir/out.csv"
    read -r s m < "$dir/time"
    secs["$b file"]+="$s "; peak["$b file"]+="$m "
    cat "$input" | timed "$b" solve "$grasp" --wrenches - | cat > /dev/null
    read -r s m < "$dir/time"
    secs["$b pipe"]+="$s "; peak["$b pipe"]+="$m "
  done
done

echo "graspforce solve $grasp, $rows rows, median of $runs runs ($(nproc) cores, $(uname -m))"
printf '%-48s %-16s %12s %12s %10s\n' binary case seconds rows/s peak_MB
for b in "${binaries[@]}"; do
  for c in file pipe; do
    s=$(tr ' ' '\n' <<< "${secs["$b $c"]}" | grep . | median)
    m=$(tr ' ' '\n' <<< "${peak["$b $c"]}" | grep . | sort -n | tail -1)
    case $c in
      file) what="file to file" ;;
      pipe) what="stdin to a pipe" ;;
    esac
    awk -v b="$b" -v w="$what" -v s="$s" -v m="$m" -v n="$rows" 'BEGIN {
      printf "%-48s %-16s %12.2f %12.0f %10.1f\n", b, w, s, (s > 0 ? n / s : 0), m / 1024 }'
  done
done
echo "commands: solve $grasp --wrenches $input -o $dir/out.csv;" \
  "cat $input | solve $grasp --wrenches - | cat > /dev/null (peak_MB: the largest of the runs)"
