#!/usr/bin/env bash
# Install, with apt-get, whatever abrade needs to build, test and plot that is not
# already on this Debian machine. Safe to run again: it only installs what is missing.
# With --fuzz, also what the fuzz preset needs (scripts/fuzz.sh): clang and its libFuzzer
# and sanitizer runtimes, and its OpenMP (the sanitized unit tests, scripts/sanitize.sh).
set -euo pipefail

packages=(
  cmake g++ ninja-build pkg-config
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang libclang-rt-dev libomp-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
