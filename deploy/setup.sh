#!/usr/bin/env bash
# Installs every Debian package dcada uses, then configures and builds into build/.
# Usage: deploy/setup.sh [--no-build] [--build-type Release|Debug|RelWithDebInfo] [--werror]
# (without --werror, build/ keeps the -Werror setting it was configured with; a new one has none)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_type=Release
do_build=1
werror=
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --build-type) build_type=$2; shift ;;
    --werror) werror=ON ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done

packages=(
  build-essential cmake pkg-config git clang-format clang-tidy
  libeigen3-dev
  cyclonedds-dev cyclonedds-tools
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libpcap-dev libssl-dev tshark
  python3 python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update
  $sudo_cmd apt-get install -y --no-install-recommends "${packages[@]}"
else
  echo "setup: all Debian packages present"
fi

if [ "$do_build" = 1 ]; then
  jobs=$(nproc)
  # -DDCADA_WERROR only when asked: switching it off again would rebuild every object of a tree
  # that the test command (CI=true) configured with -Werror
  werror_arg=()
  [ -n "$werror" ] && werror_arg=(-DDCADA_WERROR="$werror")
  cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE="$build_type" "${werror_arg[@]}"
  cmake --build "$here/build" -j "$jobs"
fi
