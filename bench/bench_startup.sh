#!/bin/bash
# Start-up cost of softgrain's trivial commands: median wall time and peak memory of
# `--print-parameters`, `--solve-fc2d` on a 1-contact problem and `--check` of the
# 9-disk file, over REPEATS runs each, with what the dynamic loader does (shared
# libraries and symbol relocations of the `softgrain` front end and, where the build
# has one, of softgrain-full, which runs every command but the fc2d solver). With a
# second build folder, the same figures for it in the same run and the ratios
# (measure alone on the machine).
# Usage: bench/bench_startup.sh [BUILD=build] [OLD_BUILD] (from the repository root)
set -euo pipefail
build=${1:-build}
old=${2:-}
repeats=${REPEATS:-7}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the 1-contact problem (tests/cli/test_bad_input.sh)
printf '2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n0.3\n' > "$work/two.dat"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# median wall time [s] and largest peak memory [MB] of REPEATS runs of "$@"
# (the wall time from bash's clock, to the millisecond: time's %e has 10 ms steps)
measure() {
  local times=() memory=0
  for _ in $(seq "$repeats"); do
    local start=$EPOCHREALTIME
    /usr/bin/time -f '%M' -o "$work/time" "$@" > /dev/null 2>&1 || true
    local end=$EPOCHREALTIME
    read -r kilobytes < "$work/time"
    times+=("$(echo "$end - $start" | bc -l | awk '{printf "%.3f", $1}')")
    memory=$(( kilobytes > memory ? kilobytes : memory ))
  done
  local median
  median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n "$(( (repeats + 1) / 2 ))p")
  echo "$median $(( memory / 1024 ))"
}

declare -A figures
for folder in "$build" ${old:+"$old"}; do
  exe="$folder/softgrain"
  for program in "$exe" "$folder/softgrain-full"; do
    [ -x "$program" ] || continue
    libraries=$(ldd "$program" | wc -l)
    # the fc2d command, which the front end runs itself, so that the figures are its own
    relocations=$(LD_DEBUG=statistics "$program" --solve-fc2d "$work/two.dat" 2>&1 \
                  > /dev/null | awk '/final number of relocations:/ {print $NF; exit}')
    echo "== $program: $libraries shared libraries, $relocations symbol relocations at start"
  done
  printf '%-22s %10s %10s\n' command wall_s peak_MB
  for command in print-parameters solve-fc2d check; do
    case $command in
      print-parameters) result=$(measure "$exe" --print-parameters) ;;
      solve-fc2d) result=$(measure "$exe" --solve-fc2d "$work/two.dat") ;;
      check) result=$(measure "$exe" --check prm/isotropic_compression_9.prm) ;;
    esac
    figures[$folder,$command]=$result
    printf '%-22s %10s %10s\n' "$command" $result
  done
done
if [ -n "$old" ]; then
  echo "== wall time, $build / $old"
  for command in print-parameters solve-fc2d check; do
    read -r new_s _ <<< "${figures[$build,$command]}"
    read -r old_s _ <<< "${figures[$old,$command]}"
    printf '%-22s %10.2f\n' "$command" "$(echo "$new_s / $old_s" | bc -l)"
  done
fi
