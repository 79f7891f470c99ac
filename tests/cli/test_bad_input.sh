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
passes=0

expect_input_error() { # name, expected text in message, prm content
  printf '%s\n' "$3" > case.prm
  expect_file_error "$1" "$2" case.prm
}

expect_file_error() { # name, expected text in message, the file to run
  local name="$1" text="$2"
  "$softgrain" "$3" > stdout.txt 2> stderr.txt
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
    passes=$((passes+1)); echo "ok   $name: $(cat stderr.txt)"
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
'set Scene = annulus
set Output directory = out
subsection Mesh
  set Global refinement = 10
end
subsection Finite element
  set Polynomial degree = 4
end'

expect_input_error boundary_layer_in_a_verification_scene "Boundary refinements" \
'set Scene = annulus
set Output directory = out
subsection Mesh
  set Boundary refinements = 2
end'

expect_input_error impossible_geometry "case.prm:5: parameter 'Annulus/Outer radius'" \
'set Scene = annulus
set Output directory = out
subsection Annulus
  set Inner radius = 2
  set Outer radius = 1
end'

expect_input_error missing_include "missing.prm" \
'include missing.prm
set Output directory = out'

expect_input_error impossible_packing "Initial solid fraction" \
'set Scene = isotropic_compression
set Output directory = out
subsection Sample
  set Number of particles = 64
  set Initial solid fraction = 0.85
end'

expect_input_error assembly_needs_pressure_walls "Walls/Mode" \
'set Scene = isotropic_compression
set Output directory = out
subsection Walls
  set Mode = velocity
end'

# parameters that moved: the message names the new place (prm files of older versions)
expect_input_error moved_time_step "has moved to 'Time step control/Time step'" \
'set Scene = single_particle
set Output directory = out
subsection Time integration
  set Theta = 1
  set Time step = 3
end'

printf 'subsection Time integration\n  # a comment\n  set Density = 2\nend\n' > included.prm
expect_input_error moved_density_in_include "included.prm:3: parameter 'Time integration/Density' has moved to 'Material/Density'" \
'set Output directory = out
include included.prm'

# hostile files: include cycles, no Scene, a directory, bytes that are not text
printf 'include b.prm\n' > a.prm
printf 'include a.prm\n' > b.prm
expect_input_error include_cycle "include cycle: a.prm includes b.prm includes a.prm" \
'set Scene = annulus
include a.prm'
expect_input_error self_include "include cycle: case.prm includes case.prm" \
'include case.prm'
expect_input_error empty_file "no Scene given" ''
expect_input_error comments_only "no Scene given" \
'# a parameter file of comments only
   # and blank lines'
mkdir -p directory.prm
expect_file_error directory_as_file "'directory.prm' is a directory" directory.prm
printf '\xef\xbb\xbfset Scene = annulus\n' > bom.prm
expect_file_error byte_order_mark "bom.prm:1: the file starts with a byte-order mark" bom.prm
printf 'set Scene = annulus\nsubsection Material\n  set Poisson ratio = 0.3\0x\nend\n' > nul.prm
expect_file_error nul_byte "nul.prm:3: a NUL byte" nul.prm
expect_input_error huge_value_is_not_echoed "(100000 characters)" \
"set Scene = annulus
subsection Material
  set Poisson ratio = $(head -c 100000 /dev/zero | tr '\0' 7)
end"
expect_input_error empty_list_entry "case.prm:4: parameter 'Pressure programme/Levels': entry 2 of '1e-4,,1e-3' is empty" \
'set Scene = single_particle
set Output directory = out
subsection Pressure programme
  set Levels = 1e-4,,1e-3
end'
expect_input_error disk_too_coarse_for_contact "case.prm:4: parameter 'Mesh/Global refinement' = 0 .* gives a disk of 4 boundary faces and 8 boundary nodes" \
'set Scene = single_particle
set Output directory = out
subsection Mesh
  set Global refinement = 0
end'

# a valid run into a folder that holds another run's files, without Output/Overwrite
expect_input_error refuses_to_mix_with_another_run "holds the files of another run" \
'set Scene = annulus
set Output directory = out
subsection Output
  set Overwrite = false
end'

# unreadable file
"$softgrain" does_not_exist.prm > /dev/null 2> stderr.txt
status=$?
if [ "$status" = 2 ] && grep -q "does_not_exist.prm" stderr.txt; then
  passes=$((passes+1)); echo "ok   unreadable_file: $(cat stderr.txt)"
else
  echo "FAIL unreadable_file: status $status"; cat stderr.txt; failures=$((failures+1))
fi

# --solve-fc2d: unreadable problem, bad option value, unknown option, malformed file
expect_cli_error() { # name, expected text, arguments...
  local name="$1" text="$2"
  shift 2
  "$softgrain" "$@" > stdout.txt 2> stderr.txt
  local status=$?
  if [ "$status" = 2 ] && grep -q -- "$text" stderr.txt && [ "$(wc -l < stderr.txt)" = 1 ]; then
    passes=$((passes+1)); echo "ok   $name: $(cat stderr.txt)"
  else
    echo "FAIL $name: status $status"; cat stderr.txt; failures=$((failures+1))
  fi
}
printf '2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n' > truncated.dat
printf '2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n0.3\n' > good.dat
expect_cli_error fc2d_missing_file "missing.dat" --solve-fc2d missing.dat
expect_cli_error fc2d_bad_tolerance "tolerance" --solve-fc2d good.dat --tolerance abc
expect_cli_error fc2d_unknown_option "--frobnicate" --solve-fc2d good.dat --frobnicate 1
expect_cli_error fc2d_unknown_method "--method must be nlgs or active-set" --solve-fc2d good.dat --method newton
expect_cli_error fc2d_truncated "unexpected end of file" --solve-fc2d truncated.dat
# 5e7 contacts declared in a few bytes: refused before anything is allocated
printf '2\n50000000\n2\n100000000\n100000000\n' > oversized.dat
expect_cli_error fc2d_declared_sizes "the header declares 50000000 contacts" --solve-fc2d oversized.dat
cp good.dat garbage.dat && printf '0.3 trailing\n' >> garbage.dat
expect_cli_error fc2d_trailing_garbage "unexpected '0.3' after the last number" --solve-fc2d garbage.dat
expect_cli_error fc2d_fractional_integer "'2.5' is not an integer" --solve-fc2d good.dat --max-iterations 2.5
mkdir -p solution_directory
expect_cli_error fc2d_output_is_a_directory "is a directory" --solve-fc2d good.dat --output solution_directory
[ ! -e solution_directory.tmp ] || { echo "FAIL fc2d_output_is_a_directory: left solution_directory.tmp"; failures=$((failures+1)); }
echo "precious" > solution.csv
expect_cli_error fc2d_output_kept "tolerance" --solve-fc2d good.dat --tolerance 7 --output solution.csv
[ "$(cat solution.csv)" = "precious" ] || { echo "FAIL fc2d_output_kept: overwritten"; failures=$((failures+1)); }

echo "$passes passed, $failures failed"
[ "$failures" = 0 ]
