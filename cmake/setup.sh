#!/usr/bin/env bash
# Installs every build, test and tool dependency from Debian packages (and the npm DBC reader).
# Non-interactive and idempotent: packages already present are skipped.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libgtest-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libpng-dev
  libopencv-calib3d-dev libopencv-imgproc-dev libturbojpeg0-dev
  python3 python3-matplotlib python3-numpy
  clang clang-14 libclang-rt-14-dev clang-format
  can-utils
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib binutils-arm-none-eabi
  qemu-system-arm qemu-system-x86 busybox-static cpio kmod
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

# Node.js ships with these machines; Debian's nodejs is only a fallback when none is present.
if ! command -v npm >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends nodejs npm
fi

# The third-party DBC reader used to cross-check our decoder (npm package candied), outside the repository.
npm_dir="${DIFFBOT_NPM_DIR:-$HOME/.cache/diffbot-npm}"
if [ ! -f "$npm_dir/node_modules/candied/package.json" ]; then
  echo "setup: installing candied into $npm_dir"
  mkdir -p "$npm_dir"
  npm install --silent --no-audit --no-fund --prefix "$npm_dir" candied@2 >/dev/null
else
  echo "setup: candied present in $npm_dir"
fi
