#!/usr/bin/env bash
# Install the Debian packages tetrapore needs to build, if any is missing.
# Idempotent: does nothing when everything is there already.
set -euo pipefail
PYTHON=${PYTHON:-python3}
packages=(g++ make libcgal-dev libgmp-dev libmpfr-dev libboost-dev)

# A Debian python3 needs its headers and venv module; pyenv/conda Pythons ship them.
if ! "$PYTHON" -c 'import sysconfig, os, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))'; then
  packages+=(python3-dev)
fi
if ! "$PYTHON" -c 'import ensurepip' 2>/dev/null; then
  packages+=(python3-venv)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "Installing missing system packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
