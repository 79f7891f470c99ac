#!/usr/bin/env bash
# Installs the Debian packages softgrain needs on a fresh Debian 12 machine.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
packages=(cmake g++ make ccache libdeal.ii-dev libeigen3-dev zlib1g-dev libgtest-dev libbenchmark-dev
          python3-numpy python3-matplotlib python3-scipy python3-siconos
          libsiconos-numerics-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "all Debian packages present"
fi
