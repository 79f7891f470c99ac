#!/usr/bin/env bash
# Mesh convergence of the single particle under pressure control (issue 22, item 5):
# prm/single_particle.prm on the paper's levels 1-29 (P/E 1e-4 .. 0.373, phi_p up to
# 0.979) at global refinements R and R + 1, each with M boundary refinements and C
# contact refinements; then P/E of R against R + 1 at the same phi over phi_p in
# [0.80, 0.985] (postprocess/compare_pressure_curves.py), and b and phi_pmax.
# Exit status 1 if P differs by more than TOLERANCE or the fits by more than 2 %.
#
# usage: scripts/single_particle_mesh_study.sh OUTPUT_DIR [R=3] [M=3] [C=1] [TOLERANCE=5e-3]
# Run from the repository root after the build; R = 3 and 4 take ~7 and ~35 minutes.
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUTPUT_DIR [R=3] [M=3] [C=1] [TOLERANCE=5e-3]" >&2
  exit 2
fi
out="$1"
r="${2:-3}"
m="${3:-3}"
c="${4:-1}"
tolerance="${5:-5e-3}"
softgrain="${SOFTGRAIN:-./build/softgrain}"
for value in "$r" "$m" "$c"; do
  if ! [[ "$value" =~ ^[0-9]$ ]]; then
    echo "$0: refinements must be 0..9, got '$value'" >&2
    exit 2
  fi
done
mkdir -p "$out"
runs=()
for refinement in "$r" "$((r + 1))"; do
  run="$out/refinement_$refinement"
  runs+=("$run")
  prm="$out/refinement_$refinement.prm"
  cat > "$prm" <<PRM
include $(pwd)/prm/single_particle.prm
set Output directory = $(cd "$out" && pwd)/refinement_$refinement
subsection Mesh
  set Global refinement    = $refinement
  set Boundary refinements = $m
end
subsection Single particle
  set Contact refinements = $c
end
subsection Pressure programme
  set Maximum P over E = 0.3727514268
  set Number of levels = 29
end
PRM
  "$softgrain" "$prm"
done
/usr/bin/python3 postprocess/compare_pressure_curves.py "${runs[0]}" "${runs[1]}" \
  --tolerance "$tolerance" --fit-tolerance 0.02
