#!/usr/bin/env bash
# Installs the Debian packages ncslam builds against (docs/ARCHITECTURE.md section 2), and only those that
# are missing, so running it again is cheap. Uses sudo when not root.
#   scripts/install-deps.sh           install what is missing
#   scripts/install-deps.sh --check   list what is missing and exit 1 if anything is
#   scripts/install-deps.sh --fuzz    also clang and libFuzzer (make fuzz); --check --fuzz works
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config ccache
  libeigen3-dev
  libceres-dev libsuitesparse-dev
  libopencv-dev libopencv-contrib-dev
  libembree-dev
  libopenvdb-dev libboost-iostreams-dev
  libassimp-dev
  libtorch-dev
  libyaml-cpp-dev
  libcli11-dev
  libspdlog-dev libfmt-dev
  libnanoflann-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
)

# clang and libFuzzer, for `make fuzz` only.
for arg in "$@"; do
  [[ $arg == --fuzz ]] && PACKAGES+=(clang libclang-rt-14-dev)
done

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$pkg")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [[ " $* " == *" --check "* ]]; then
  echo "install-deps: missing: ${missing[*]}"
  exit 1
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: apt-get not found; ncslam expects Debian 12. Missing: ${missing[*]}" >&2
  exit 1
fi

SUDO=()
if ((EUID != 0)); then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "install-deps: not root and no sudo; install as root: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
