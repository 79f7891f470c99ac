#!/usr/bin/env bash
# --print-parameters lists every parameter with default, range and documentation;
# a prm file may include another and override values; a run writes its outputs.
set -u
softgrain="$1"
source_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; failures=$((failures+1)); fi; }

"$softgrain" --print-parameters > "$work/parameters.txt"
check print_parameters_status "[ $? = 0 ]"
check documents_degree "grep -q 'Degree k of the displacement element' '$work/parameters.txt'"
check shows_range "grep -B1 'set Polynomial degree = 2' '$work/parameters.txt' | grep -q 'Integer range 1...4'"
check shows_default_and_selection "grep -B1 'set Formulation = three-field' '$work/parameters.txt' | grep -q 'three-field|displacement'"
check output_is_a_valid_prm "cd '$work' && sed 's|^set Output directory = .*|set Output directory = $work/printed|' parameters.txt > printed.prm && sed -i 's|set Global refinement = 2|set Global refinement = 0|' printed.prm && '$softgrain' printed.prm > /dev/null"


cd "$source_dir"
cat > "$work/override.prm" <<PRM
include prm/verification/annulus.prm
set Output directory = $work/out
subsection Finite element
  set Polynomial degree = 1
end
subsection Mesh
  set Global refinement = 1
end
subsection Output
  set Write VTU = true
end
PRM
"$softgrain" "$work/override.prm" > "$work/run.log" 2>&1
check include_run_status "[ $? = 0 ]"
check override_degree "grep -q '\"degree\": 1' '$work/out/summary.json'"
check override_refinement "grep -q '\"refinement\": 1' '$work/out/summary.json'"
check included_stretch_kept "grep -q '\"exact_inner_pressure_over_mu\": 0.4282' '$work/out/summary.json'"
check statistics_header "head -1 '$work/out/statistics.csv' | grep -q '^step,load_factor,newton_iterations'"
check statistics_rows "[ \$(wc -l < '$work/out/statistics.csv') -ge 2 ]"
check vtu_and_pvd "[ -s '$work/out/solution.pvd' ] && ls '$work/out'/solution-0001.vtu > /dev/null"
check vtu_has_J "grep -q 'J_minus_1' '$work/out/solution-0001.vtu'"
echo "$((13 - failures)) passed, $failures failed"
[ "$failures" = 0 ]
