#!/usr/bin/env bash
# Quick start: install the Debian 12 build dependencies if they are missing,
# configure p3dt with the "default" preset, build and run the quickstart
# example.
set -euo pipefail

export DEBIAN_FRONTEND=noninteractive

packages=(
  cmake
  ninja-build
  g++
  libcgal-dev
  libgmp-dev
  libmpfr-dev
  libboost-dev
  libgtest-dev
  googletest
)

# Repository root is the parent of this script's directory.
script_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo_root="$(cd "${script_dir}/.." && pwd)"
cd "${repo_root}"

is_installed() {
  local status
  status="$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)"
  [[ "${status}" == "install ok installed" ]]
}

missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${packages[@]}"; do
    if ! is_installed "${p}"; then
      missing+=("${p}")
    fi
  done
else
  missing=("${packages[@]}")
fi

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "==> All required Debian packages are already installed"
else
  echo "==> Installing missing packages: ${missing[*]}"
  if [[ "$(id -u)" -eq 0 ]]; then
    SUDO=()
  elif command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo --preserve-env=DEBIAN_FRONTEND)
  else
    echo "error: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  "${SUDO[@]}" apt-get update
  "${SUDO[@]}" apt-get install -y --no-install-recommends "${packages[@]}"
fi

echo "==> Configuring (cmake --preset default)"
cmake --preset default

echo "==> Building the quickstart example"
cmake --build --preset default --target quickstart

echo "==> Running build/default/examples/quickstart"
./build/default/examples/quickstart
