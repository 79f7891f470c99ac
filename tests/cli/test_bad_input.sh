#!/usr/bin/env bash
# Bad input: one message naming what is wrong, exit status 2, output directory untouched.
set -u
softgrain="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir -p out
echo "precious" > out/summary.json
failures=0

expect_input_error() { # name, expected text in message, prm content
  local name="$1" text="$2"
  printf '%s\n' "$3" > case.prm
  "$softgrain" case.prm > stdout.txt 2> stderr.txt
  local status=$?
  local lines
  lines=$(wc -l < stderr.txt)
  if [ "$status" != 2 ]; then
    echo "FAIL $name: exit status $status, expected 2"; cat stderr.txt; failures=$((failures+1))
  elif ! grep -q -- "$text" stderr.txt; then
    echo "FAIL $name: message does not name '$text':"; cat stderr.txt; failures=$((failures+1))
  elif [ "$lines" != 1 ]; then
    echo "FAIL $name: expected one line of error, got $lines:"; cat stderr.txt; failures=$((failures+1))
  elif [ "$(cat out/summary.json)" != "precious" ] || [ -n "$(ls out | grep -v summary.json)" ]; then
    echo "FAIL $name: output directory was touched"; failures=$((failures+1))
  else
    echo "ok   $name: $(cat stderr.txt)"
  fi
}

expect_input_error unknown_parameter "Polynomial degre" \
'set Output directory = out
subsection Finite element
  set Polynomial degre = 2
end'

expect_input_error value_out_of_range "Polynomial degree" \
'set Output directory = out
subsection Finite element
  set Polynomial degree = 7
end'

expect_input_error unknown_scene "Scene" \
'set Scene = bouncing_ball
set Output directory = out'

expect_input_error bad_number "Poisson ratio" \
'set Output directory = out
subsection Material
  set Poisson ratio = 0.5
end'

expect_input_error bad_study_list "Refinements" \
'set Output directory = out
subsection Refinement study
  set Enabled = true
  set Refinements = 1,x
end'

expect_input_error too_many_dofs "Global refinement" \
'set Output directory = out
subsection Mesh
  set Global refinement = 10
end
subsection Finite element
  set Polynomial degree = 4
end'

expect_input_error impossible_geometry "Outer radius" \
'set Output directory = out
subsection Annulus
  set Inner radius = 2
  set Outer radius = 1
end'

expect_input_error missing_include "missing.prm" \
'include missing.prm
set Output directory = out'

# unreadable file
"$softgrain" does_not_exist.prm > /dev/null 2> stderr.txt
status=$?
if [ "$status" = 2 ] && grep -q "does_not_exist.prm" stderr.txt; then
  echo "ok   unreadable_file: $(cat stderr.txt)"
else
  echo "FAIL unreadable_file: status $status"; cat stderr.txt; failures=$((failures+1))
fi

echo "$((9 - failures)) passed, $failures failed"
[ "$failures" = 0 ]
