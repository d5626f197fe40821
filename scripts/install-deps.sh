#!/usr/bin/env bash
# Installs azt's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are left alone. Uses sudo only when
# not root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libceres-dev libeigen3-dev libgeographiclib-dev libgflags-dev
  libgoogle-glog-dev libgtest-dev libbenchmark-dev libyaml-cpp-dev
  nlohmann-json3-dev gnuplot-nox libxml2-utils
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
