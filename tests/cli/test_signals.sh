#!/usr/bin/env bash
# SIGINT / SIGTERM: the run stops between two steps, keeps its results so far
# (statistics.csv, summary.json with "complete": false), writes a checkpoint, says in
# one line how to go on and exits with 128 + the signal's number (130, 143). That the
# resumed run ends as the uninterrupted one is tests/cli/test_resume.sh.
set -u
softgrain="$1"
source_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source_dir"
set -m # job control: a background job keeps SIGINT (a shell would ignore it for it)
failures=0

stop_and_check() { # name, prm file, signal, expected status
  local name="$1" prm="$2" signal="$3" expected="$4"
  local out="$work/$name"
  printf 'include %s\nset Output directory = %s\n' "$prm" "$out" > "$work/$name.prm"
  "$softgrain" "$work/$name.prm" > "$work/$name.log" 2> "$work/$name.err" &
  local pid=$!
  # once the first level is written, well inside the run (these runs take a minute)
  for _ in $(seq 1 3000); do
    [ -f "$out/summary.json" ] && break
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  if [ ! -f "$out/summary.json" ] || ! kill -0 "$pid" 2> /dev/null; then
    wait "$pid"
    echo "FAIL $name: the run ended (status $?) or wrote no first level before the signal"
    cat "$work/$name.err"; failures=$((failures+1)); return
  fi
  kill -"$signal" "$pid"
  wait "$pid"
  local status=$?
  if [ "$status" != "$expected" ]; then
    echo "FAIL $name: exit status $status, expected $expected"; cat "$work/$name.err"
    failures=$((failures+1))
  elif [ "$(wc -l < "$work/$name.err")" != 1 ] || ! grep -q "stopped by SIG$signal at level .*; checkpoint written, go on with: $softgrain --resume $out\$" "$work/$name.err"; then
    echo "FAIL $name: expected one line 'stopped by SIG$signal at level ...; checkpoint written, go on with: ... --resume $out':"; cat "$work/$name.err"
    failures=$((failures+1))
  elif ! grep -q '"complete": false' "$out/summary.json" || [ ! -s "$out/statistics.csv" ]; then
    echo "FAIL $name: no summary so far"; failures=$((failures+1))
  elif ls "$out" | grep -q '\.tmp$'; then
    echo "FAIL $name: a temporary file was left"; failures=$((failures+1))
  else
    echo "ok   $name: $(cat "$work/$name.err")"
  fi
}

stop_and_check assembly_sigterm prm/isotropic_compression.prm TERM 143
stop_and_check single_particle_sigint prm/single_particle.prm INT 130
[ "$failures" = 0 ]
