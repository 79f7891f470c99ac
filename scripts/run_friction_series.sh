#!/usr/bin/env bash
# The friction series (the paper's Fig. 4): mu = 0, 0.2, 0.4, 0.6, 0.8 on the default
# sample, then the plots. Usage: scripts/run_friction_series.sh [NUMBER_OF_LEVELS]
# (default 30; fewer levels make a quicker, coarser K(phi)). Run from the repository root.
set -euo pipefail
levels="${1:-30}"
for mu in 0 0.2 0.4 0.6 0.8; do
  prm="prm/isotropic_compression_mu_$mu.prm"
  tmp="$(mktemp --suffix=.prm)"
  printf 'include %s\nsubsection Pressure programme\n  set Number of levels = %s\nend\n' "$prm" "$levels" > "$tmp"
  ./build/softgrain "$tmp"
  rm -f "$tmp"
done
/usr/bin/python3 postprocess/plot_bulk_modulus.py out/isotropic_compression_mu_0 \
  out/isotropic_compression_mu_0.2 out/isotropic_compression_mu_0.4 \
  out/isotropic_compression_mu_0.6 out/isotropic_compression_mu_0.8
