#!/usr/bin/env bash
# Installs Kumite's build dependencies from Debian 12 packages and builds it in build/.
# Usage: bash tools/setup.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev libenet-dev libsfml-dev libboost-program-options-dev catch2 nlohmann-json3-dev
  xvfb xauth libx11-dev libgl1-mesa-dri fonts-dejavu-core
  clang-14 libclang-rt-14-dev
  redis-server libhiredis-dev zlib1g-dev
  libfontconfig-dev nlohmann-json3-dev xdg-user-dirs
  jq  # the tests parse every --json file with it
  help2man dpkg-dev appstream
  libminiupnpc-dev libnatpmp-dev
  # the NAT tests (tests/nat): namespaces, routers that masquerade, a UPnP router, a STUN server
  iproute2 nftables miniupnpd-nftables miniupnpc coturn
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Debug information as line tables only (-g1): a backtrace still names every function, file
# and line, and the build (the longest part of CI) takes about a third less time than with
# full -g. The code generated is the same either way.
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "$@" >/dev/null
cmake --build build -j"$(nproc)"
echo "setup: built into build/bin"
