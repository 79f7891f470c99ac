#!/usr/bin/env bash
# A run's contact problems written and solved again: the 9-disk sample with
# --write-contact-problems N --from-level L writes one file for every N-th contact solve
# of levels L on (as many as statistics.csv counts) and the same statistics.csv as
# without the option; --solve-contact-problems solves each from its warm start to the
# run's answer, digit for digit, with the run's sets, primal sets and factorisations,
# and the proximal sets to a tighter tolerance reach the run's velocities. A run
# stopped and resumed with the option writes from the resume on. Bad options, a level
# beyond the programme, a scene without contact and a damaged file are exit 2 with one
# message; the refused run writes nothing.
set -u
softgrain="$1"
source_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source_dir"
set -m # job control: a background job keeps SIGTERM
failures=0
fail() { echo "FAIL $*"; failures=$((failures+1)); }
make_prm() { printf 'include %s\nset Output directory = %s\n' "$1" "$2" > "$2.prm"; }
# the contact solves of levels $2 ... in statistics.csv $1
solves_from() {
  awk -F, -v from="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "contact_solves") c = i; next }
    $1 >= from { s += $c } END { print s + 0 }' "$1"
}
# every row of a replay's CSV reproduces the run: no difference, the same counts
replay_matches() {
  awk -F, 'NR == 1 { next } { n++ } $15 != 0 || $16 != 0 || $6 != $11 || $7 != $12 || $8 != $13 || $17 != $18 { bad++ }
    END { exit !(n > 0 && bad == 0) }' "$1"
}

# --- a whole run, every 3rd solve of levels 6 and 7
run="$work/run"
make_prm prm/isotropic_compression_9.prm "$run"
"$softgrain" --write-contact-problems 3 --from-level 6 "$run.prm" > "$run.log" 2>&1 \
  || fail "the run with --write-contact-problems: $(tail -1 "$run.log")"
solves=$(solves_from "$run/statistics.csv" 6)
files=$(ls "$run/contact_problems" 2> /dev/null | wc -l)
expected=$(((solves + 2) / 3))
if [ "$files" = "$expected" ] && [ "$files" -gt 0 ] && ! ls "$run/contact_problems" | grep -qv '^level-00[67]-'; then
  echo "ok   $files problem files for the $solves solves of levels 6-7"
else
  fail "$files problem files for $solves solves of levels 6-7 (expected $expected, only levels 6, 7)"
fi
# writing changes nothing the run computes
plain="$work/plain"
make_prm prm/isotropic_compression_9.prm "$plain"
"$softgrain" "$plain.prm" > "$plain.log" 2>&1 || fail "the run without the option: $(tail -1 "$plain.log")"
if result=$(python3 "$source_dir/tests/cli/compare_statistics.py" "$plain/statistics.csv" "$run/statistics.csv"); then
  echo "ok   statistics.csv as without the option $result"
else
  fail "the run that wrote its problems differs from the one that did not: $result"
fi
grep -q '^contact_problems/level-006-solve-0000001.bin$' "$run/run_files.txt" \
  || fail "the problem files are not listed in run_files.txt"
"$softgrain" --solve-contact-problems "$run"/contact_problems/*.bin > "$work/replay.csv" 2> "$work/replay.err" \
  || fail "--solve-contact-problems: exit $? $(cat "$work/replay.err")"
if replay_matches "$work/replay.csv"; then
  echo "ok   solved again, the run's answers and counts: $(cat "$work/replay.err")"
else
  fail "the replay differs from the run:"; head -5 "$work/replay.csv"
fi
"$softgrain" --solve-contact-problems "$run"/contact_problems/level-007-*.bin --active-set proximal --tolerance 1e-10 \
  > "$work/proximal.csv" 2> "$work/proximal.err" \
  || fail "--active-set proximal --tolerance 1e-10: $(cat "$work/proximal.err")"
# another method, another tolerance: the impulses may differ where the two-pass rows are
# redundant, the velocities (N r + q, unique for a positive semidefinite N) may not
if awk -F, 'NR > 1 && $16 > 1e-6 { bad++ } END { exit bad > 0 }' "$work/proximal.csv"; then
  echo "ok   the proximal sets to 1e-10, the run's velocities: $(cat "$work/proximal.err")"
else
  fail "the proximal replay's velocities differ from the run's by more than 1e-6 |q|:"
  awk -F, 'NR == 1 || $16 > 1e-6' "$work/proximal.csv" | head -5
fi

# --- stopped in its 3rd or 4th level and resumed with the option from level 6
stopped="$work/stopped"
make_prm prm/isotropic_compression_9.prm "$stopped"
"$softgrain" "$stopped.prm" > "$stopped.log" 2>&1 &
pid=$!
for _ in $(seq 1 3000); do
  [ -f "$stopped/statistics.csv" ] && [ "$(wc -l < "$stopped/statistics.csv")" -ge 3 ] && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.02
done
kill -TERM "$pid" 2> /dev/null
wait "$pid"
status=$?
if [ "$status" = 143 ]; then
  "$softgrain" --resume "$stopped" --write-contact-problems 2 --from-level 6 >> "$stopped.log" 2>&1 \
    || fail "--resume with --write-contact-problems: $(tail -1 "$stopped.log")"
  solves=$(solves_from "$stopped/statistics.csv" 6)
  files=$(ls "$stopped/contact_problems" 2> /dev/null | wc -l)
  [ "$files" = $(((solves + 1) / 2)) ] && echo "ok   resumed: $files files for $solves solves" \
    || fail "resumed: $files problem files for $solves solves of levels 6-7"
else
  fail "the run to stop ended with status $status before SIGTERM (it takes ~3 s)"
fi

# --- bad input: one message, exit 2, nothing written
expect_input_error() { # what, expected part of the message, command...
  local what="$1" part="$2"; shift 2
  "$@" > "$work/out" 2> "$work/err"
  local status=$?
  if [ "$status" = 2 ] && [ "$(wc -l < "$work/err")" = 1 ] && grep -q -- "$part" "$work/err"; then
    echo "ok   $what: $(cat "$work/err")"
  else
    fail "$what: status $status, expected 2 and one line with '$part':"; cat "$work/err"
  fi
}
bad="$work/bad"
make_prm prm/isotropic_compression_9.prm "$bad"
expect_input_error "a level beyond the programme" "the pressure programme has 7 levels" \
  "$softgrain" --write-contact-problems 1 --from-level 8 "$bad.prm"
[ -e "$bad" ] && fail "the refused run created its output folder"
expect_input_error "--from-level alone" "is for --write-contact-problems" \
  "$softgrain" --from-level 2 "$bad.prm"
expect_input_error "N = 0" "is not an integer in \[1" \
  "$softgrain" --write-contact-problems 0 "$bad.prm"
expect_input_error "a scene without contact" "this scene solves no contact problems" \
  "$softgrain" --write-contact-problems 1 prm/verification/annulus.prm
expect_input_error "--check with a level beyond" "the pressure programme has 7 levels" \
  "$softgrain" --check --write-contact-problems 1 --from-level 9 "$bad.prm"
first=$(ls "$run"/contact_problems/*.bin | head -1)
head -c 1000 "$first" > "$work/cut.bin"
expect_input_error "a truncated problem file" "cut.bin': the payload has" \
  "$softgrain" --solve-contact-problems "$work/cut.bin"
expect_input_error "a missing problem file" "no such file" \
  "$softgrain" --solve-contact-problems "$work/none.bin"
expect_input_error "an unknown option" "unknown option --frobnicate" \
  "$softgrain" --solve-contact-problems "$first" --frobnicate 1
[ "$failures" = 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all contact problem checks passed"
