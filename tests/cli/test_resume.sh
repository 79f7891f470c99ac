#!/usr/bin/env bash
# Checkpoint and resume: the 9-disk scene killed with SIGKILL at six moments (two of
# them inside a checkpoint write) and resumed each time ends with a statistics.csv equal
# to the uninterrupted run's in every non-timing column; a SIGTERM'ed run says how to
# go on and does; a damaged newest checkpoint is named and the older one used; no
# valid checkpoint, another run's parameters or a folder without one are exit 2. The
# single particle (pressure control) is killed and resumed the same way.
set -u
softgrain="$1"
source_dir="$2"
compare="$source_dir/tests/cli/compare_statistics.py"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source_dir"
set -m # job control: a background job keeps SIGINT / SIGTERM
failures=0
fail() { echo "FAIL $*"; failures=$((failures+1)); }

# prm of scene $1 into folder $2, checkpoints every $3 s
make_prm() {
  printf 'include %s\nset Output directory = %s\nsubsection Output\n  set Checkpoint interval = %s\nend\n' \
    "$1" "$2" "$3" > "$2.prm"
}
rows() { [ -f "$1/statistics.csv" ] && echo $(($(wc -l < "$1/statistics.csv") - 1)) || echo 0; }
complete() { grep -q '"complete": true' "$1/summary.json" 2> /dev/null; }

# start (run or resume) in the background, wait until $2 level rows are written (and
# a checkpoint exists), wait $3 s more, kill -9; says whether the kill hit a live run
kill_after() { # folder, rows, delay, command...
  local out="$1" n="$2" delay="$3"; shift 3
  "$@" >> "$out.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 3000); do
    if [ "$(rows "$out")" -ge "$n" ] && [ -f "$out/checkpoint.bin" ]; then break; fi
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.02
  done
  sleep "$delay"
  if complete "$out" || ! kill -9 "$pid" 2> /dev/null; then
    wait "$pid"; echo "ended before the kill"; return 1
  fi
  wait "$pid" 2> /dev/null
  echo "SIGKILL in level $(($(rows "$out") + 1))"
}

# --- the reference: uninterrupted
reference="$work/reference"
make_prm prm/isotropic_compression_9.prm "$reference" 0
"$softgrain" "$reference.prm" > "$reference.log" 2>&1 || fail "the reference run: $(tail -1 "$reference.log")"

# --- killed six times, resumed each time
run="$work/killed"
make_prm prm/isotropic_compression_9.prm "$run" 0.1
moments=0
note() { echo "  moment $((moments + 1)): $1"; moments=$((moments + 1)); }
r=$(kill_after "$run" 0 0.05 "$softgrain" "$run.prm") && note "$r" || fail "kill 1: $r"
r=$(kill_after "$run" 2 0 "$softgrain" --resume "$run") && note "$r" || fail "kill 2: $r"
# inside a checkpoint write: the temporary file half written
SOFTGRAIN_TEST_KILL_IN_CHECKPOINT=3,payload "$softgrain" --resume "$run" >> "$run.log" 2>&1
status=$?
[ "$status" = 137 ] && note "half-way through writing checkpoint 3 (after $(rows "$run") levels)" \
  || fail "the kill inside a checkpoint write did not happen (status $status)"
# between its two renames: only checkpoint.previous.bin in place
SOFTGRAIN_TEST_KILL_IN_CHECKPOINT=5,rotation "$softgrain" --resume "$run" >> "$run.log" 2>&1
status=$?
if [ "$status" = 137 ] && [ ! -f "$run/checkpoint.bin" ] && [ -f "$run/checkpoint.previous.bin" ]; then
  note "between the renames of checkpoint 5 (after $(rows "$run") levels)"
else
  fail "the kill between the renames did not happen as planned (status $status)"
fi
r=$(kill_after "$run" 5 0.1 "$softgrain" --resume "$run") && note "$r" || fail "kill 5: $r"
r=$(kill_after "$run" 6 0.3 "$softgrain" --resume "$run") && note "$r" || fail "kill 6: $r"
"$softgrain" --resume "$run" >> "$run.log" 2>&1 || fail "the last resume: $(tail -1 "$run.log")"
echo "  $(grep -c '^resuming from' "$run.log") resumes; $(grep -h 'not used' "$run.log" | head -2 | tr '\n' ' ')"
[ "$moments" -ge 6 ] || fail "only $moments kills landed inside the run"
if result=$(python3 "$compare" "$reference/statistics.csv" "$run/statistics.csv"); then
  echo "ok   killed at $moments moments and resumed: statistics.csv $result"
else
  fail "resumed statistics differ from the uninterrupted run: $result"
fi
complete "$run" || fail "the resumed run's summary.json is not complete"
ls "$run" | grep -q '\.tmp$' && ls "$run" | grep '\.tmp$' | grep -qv '^checkpoint' \
  && fail "a temporary file other than a checkpoint's was left"

# --- a damaged newest checkpoint: named, the older one used, the same result
printf 'X' | dd of="$run/checkpoint.bin" bs=1 seek=2000 conv=notrunc 2> /dev/null
"$softgrain" --resume "$run" > "$work/damaged.log" 2>&1
status=$?
if [ "$status" != 0 ] || ! grep -q "not used: .*checkpoint.bin: checksum mismatch" "$work/damaged.log" \
   || ! grep -q "resuming from .*checkpoint.previous.bin" "$work/damaged.log"; then
  fail "damaged checkpoint: status $status"; cat "$work/damaged.log"
elif result=$(python3 "$compare" "$reference/statistics.csv" "$run/statistics.csv"); then
  echo "ok   damaged checkpoint named, the previous one used: $(grep 'not used' "$work/damaged.log")"
else
  fail "resumed from the previous checkpoint, statistics differ: $result"
fi

# --- exit 2: no valid checkpoint, another run's parameters, no checkpoint at all
expect_refusal() { # name, expected text, folder
  "$softgrain" --resume "$3" > "$work/$1.out" 2> "$work/$1.err"
  local status=$?
  if [ "$status" != 2 ] || ! grep -q -- "$2" "$work/$1.err" || [ "$(wc -l < "$work/$1.err")" != 1 ]; then
    fail "$1: status $status, expected 2 and one line with '$2':"; cat "$work/$1.err"
  else
    echo "ok   $1: $(cat "$work/$1.err")"
  fi
}
cp -r "$run" "$work/truncated"
for f in checkpoint.bin checkpoint.previous.bin; do
  head -c 5000 "$run/$f" > "$work/truncated/$f"
done
expect_refusal truncated_both "no valid checkpoint .*checkpoint.bin: truncated" "$work/truncated"
cp -r "$run" "$work/edited"
sed -i 's/set Number of particles *= 9$/set Number of particles = 10/' "$work/edited/parameters.prm"
grep -q 'set Number of particles = 10' "$work/edited/parameters.prm" || fail "the parameters.prm edit did not apply"
expect_refusal other_parameters "other parameters than its parameters.prm" "$work/edited"
cp -r "$run" "$work/other_version"
for f in checkpoint.bin checkpoint.previous.bin; do # "state layout 1" -> "state layout 0"
  printf '0' | dd of="$work/other_version/$f" bs=1 seek=44 conv=notrunc 2> /dev/null
done
expect_refusal other_version "written by another version of softgrain" "$work/other_version"
mkdir -p "$work/empty"
expect_refusal no_checkpoint "not the folder of a run with a checkpoint" "$work/empty"
expect_refusal no_folder "no such folder" "$work/nowhere"

# --- SIGTERM: one line with the command that goes on, then that command finishes
term="$work/terminated"
make_prm prm/isotropic_compression_9.prm "$term" 0
"$softgrain" "$term.prm" > "$term.log" 2> "$term.err" &
pid=$!
for _ in $(seq 1 3000); do [ "$(rows "$term")" -ge 3 ] && break; kill -0 "$pid" 2> /dev/null || break; sleep 0.02; done
kill -TERM "$pid" 2> /dev/null
wait "$pid"
status=$?
if [ "$status" != 143 ] || [ "$(wc -l < "$term.err")" != 1 ] \
   || ! grep -q "stopped by SIGTERM at level .*; checkpoint written, go on with: $softgrain --resume $term" "$term.err"; then
  fail "SIGTERM: status $status"; cat "$term.err"
else
  # the command as printed: this softgrain, --resume, the folder
  resume_folder=$(sed 's/.*go on with: .* --resume //' "$term.err")
  [ "$resume_folder" = "$term" ] || fail "SIGTERM: the printed folder is '$resume_folder'"
  "$softgrain" --resume "$resume_folder" >> "$term.log" 2>&1 || fail "the resume after SIGTERM: $(tail -1 "$term.log")"
  if result=$(python3 "$compare" "$reference/statistics.csv" "$term/statistics.csv"); then
    echo "ok   SIGTERM: $(cat "$term.err"); resumed: $result"
  else
    fail "resumed after SIGTERM, statistics differ: $result"
  fi
fi

# --- the single particle, pressure control (a coarse disk: 30 levels in ~3 s)
printf 'include prm/single_particle.prm\nsubsection Mesh\n  set Global refinement = 1\n  set Boundary refinements = 1\nend\n' \
  > "$work/particle_base.prm"
particle_ref="$work/particle_reference"
make_prm "$work/particle_base.prm" "$particle_ref" 0
"$softgrain" "$particle_ref.prm" > "$particle_ref.log" 2>&1 || fail "single particle reference"
particle="$work/particle"
make_prm "$work/particle_base.prm" "$particle" 0.1
kills=0
r=$(kill_after "$particle" 3 0.1 "$softgrain" "$particle.prm") && kills=$((kills+1)) || fail "particle kill 1: $r"
r=$(kill_after "$particle" 20 0.2 "$softgrain" --resume "$particle") && kills=$((kills+1)) || fail "particle kill 2: $r"
"$softgrain" --resume "$particle" >> "$particle.log" 2>&1 || fail "particle resume: $(tail -1 "$particle.log")"
if result=$(python3 "$compare" "$particle_ref/statistics.csv" "$particle/statistics.csv") \
   && cmp -s "$particle_ref/shapes.csv" "$particle/shapes.csv"; then
  echo "ok   single particle killed $kills times and resumed: statistics.csv $result, shapes.csv equal"
else
  fail "single particle resumed: $result"
fi

[ "$failures" = 0 ]
