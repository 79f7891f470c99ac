#!/bin/bash
# The cost of the compression against N_p, with an older build beside it: for each N_p,
# `bench_compression LEVELS THREADS N_p PRM` of BUILD (and of OLD_BUILD, one after the
# other, each N_p in a process of its own so that its peak memory is its own), and then
# one line per N_p: steps, seconds per particle-step, that figure over N_p = 64's (the
# growth that should stay within 1.2x), the phase shares, the peak memory, and with
# OLD_BUILD the ratios new / old of the seconds and of the seconds per particle-step.
# Measure alone on the machine. Build the old commit into its own folder first:
#   git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build \
#     -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build -j2
# Usage (from the repository root):
#   bench/bench_scaling.sh [BUILD=build] [OLD_BUILD] [LEVELS=3] [N_LIST=16,64,256,1024,1500]
#                          [PRM=auto] [THREADS=2]
# PRM auto: prm/isotropic_compression.prm below N_p = 256 (its deposit at phi 0.7; the
# paper's 0.78 cannot be placed with few disks), prm/isotropic_compression_paper.prm
# (deposit at 0.78, time step 4) from 256 on, as in doc/benchmarks.md.
set -euo pipefail
build=${1:-build}
old=${2:-}
levels=${3:-3}
sizes=${4:-16,64,256,1024,1500}
prm=${5:-auto}
threads=${6:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

for exe in "$build/bench/bench_compression" ${old:+"$old/bench/bench_compression"}; do
  [ -x "$exe" ] || { echo "bench_scaling: $exe not found (build it first)" >&2; exit 1; }
done

# the row "all" of one bench_compression run, and its peak memory [MB] from time -v
run() {
  local folder=$1 n=$2 tag=$3 file=$prm
  if [ "$file" = auto ]; then
    file=prm/isotropic_compression_paper.prm
    [ "$n" -lt 256 ] && file=prm/isotropic_compression.prm
  fi
  /usr/bin/time -f '%M' -o "$work/$tag.$n.mem" \
    "$folder/bench/bench_compression" "$levels" "$threads" "$n" "$file" \
    > "$work/$tag.$n.out"
  cat "$work/$tag.$n.out"
}

echo "# $prm, levels 1-$levels, $threads threads; build $build${old:+, old build $old}"
for n in ${sizes//,/ }; do
  run "$build" "$n" new
  [ -n "$old" ] && run "$old" "$n" old
done

# columns of bench_compression's rows: N_p level P/E phi contacts steps cuts seconds
# s/step s/(N*st) fact% | assem% fact% cond% det% cont% peak_MB
summary() {
  local tag=$1
  for n in ${sizes//,/ }; do
    # (the first 18 columns, which every build prints, and the peak memory)
    awk -v n="$n" -v mem="$(( $(cat "$work/$tag.$n.mem") / 1024 ))" \
      '$1 == n && $2 == "all" { for (i = 1; i <= 18; ++i) printf "%s ", $i; print mem }' \
      "$work/$tag.$n.out"
  done
}
echo
for tag in new ${old:+old}; do
  folder=$build
  [ "$tag" = old ] && folder=$old
  echo "== $folder: all levels, per N_p (growth: s/(N*st) over that of N_p = 64)"
  summary "$tag" | awk '
    BEGIN { printf "%6s %6s %5s %9s %10s %7s | %6s %6s %6s %6s %6s %8s\n",
            "N_p", "steps", "cuts", "seconds", "s/(N*st)", "growth",
            "assem%", "fact%", "cond%", "det%", "cont%", "peak_MB" }
    { row[NR] = $0; if ($1 == 64) base = $10 }
    END { for (i = 1; i <= NR; ++i) { split(row[i], f, " ");
            printf "%6s %6s %5s %9s %10s %7s | %6s %6s %6s %6s %6s %8s\n",
              f[1], f[6], f[7], f[8], f[10],
              (base > 0 ? sprintf("%.2f", f[10] / base) : "-"),
              f[13], f[14], f[15], f[16], f[17], f[19] } }'
done
if [ -n "$old" ]; then
  echo "== new / old, per N_p"
  printf '%6s %10s %12s %10s\n' N_p seconds "s/(N*st)" steps
  paste -d' ' <(summary new) <(summary old) | awk '{ n = NF / 2;
    printf "%6s %10.3f %12.3f %10.3f\n", $1, $8 / $(n + 8), $10 / $(n + 10), $6 / $(n + 6) }'
fi
