#!/usr/bin/env bash
# The `softgrain` front end: it solves fc2d problems without deal.II or MPI loaded, as
# softgrain-full does, and hands every other command to softgrain-full unchanged
# (output, messages, exit status); without softgrain-full beside it, one clear error.
set -u
softgrain="$1"
full="$(dirname "$softgrain")/softgrain-full"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; failures=$((failures+1)); fi; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# what makes a trivial run cheap: the front end links neither deal.II nor MPI
check front_end_without_deal_ii "! ldd '$softgrain' | grep -q -i 'deal.ii\|libmpi\|trilinos'"
check full_with_deal_ii "ldd '$full' | grep -q -i 'deal.ii'"

# the same answer from both (all but the measured seconds)
printf '2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n0.3\n' > "$work/two.dat"
for method in nlgs active-set; do
  "$softgrain" --solve-fc2d "$work/two.dat" --method $method --tolerance 1e-12 \
      --output "$work/front_$method.csv" | sed 's/seconds=[^ ]*//' > "$work/front_$method.txt"
  front_status=${PIPESTATUS[0]}
  "$full" --solve-fc2d "$work/two.dat" --method $method --tolerance 1e-12 \
      --output "$work/full_$method.csv" | sed 's/seconds=[^ ]*//' > "$work/full_$method.txt"
  check "fc2d_${method}_status" "[ $front_status = 0 ]"
  check "fc2d_${method}_same_line" "grep -q 'contacts=1' '$work/front_$method.txt' && cmp -s '$work/front_$method.txt' '$work/full_$method.txt'"
  check "fc2d_${method}_same_solution" "cmp -s '$work/front_$method.csv' '$work/full_$method.csv'"
done
"$softgrain" --solve-fc2d "$work/two.dat" --tolerance abc > /dev/null 2> "$work/bad.err"
check fc2d_bad_option_exit_2 "[ $? = 2 ] && grep -q 'tolerance' '$work/bad.err'"

# every other command is softgrain-full's, to the byte and the exit status
"$softgrain" --print-parameters > "$work/front_parameters.txt"
check print_parameters_status "[ $? = 0 ]"
"$full" --print-parameters > "$work/full_parameters.txt"
check print_parameters_same "[ -s '$work/front_parameters.txt' ] && cmp -s '$work/front_parameters.txt' '$work/full_parameters.txt'"
"$softgrain" > /dev/null 2> "$work/usage.err"
check usage_exit_2 "[ $? = 2 ] && grep -q 'usage: softgrain' '$work/usage.err'"
"$softgrain" "$work/missing.prm" > /dev/null 2> "$work/missing.err"
check missing_file_exit_2 "[ $? = 2 ] && grep -q 'missing.prm' '$work/missing.err'"

# alone, without softgrain-full: one error naming it, exit 1
mkdir "$work/alone" && cp "$softgrain" "$work/alone/softgrain"
"$work/alone/softgrain" --print-parameters > "$work/alone.out" 2> "$work/alone.err"
check alone_exit_1 "[ $? = 1 ] && grep -q 'softgrain-full' '$work/alone.err' && [ ! -s '$work/alone.out' ]"
"$work/alone/softgrain" --solve-fc2d "$work/two.dat" > /dev/null
check alone_still_solves_fc2d "[ $? = 0 ]"

echo "$failures failure(s)"
[ "$failures" = 0 ]
