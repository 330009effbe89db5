#!/usr/bin/env bash
# Installs every Debian 12 package the whole project needs (build, tests, demo).
# Safe to run twice: apt-get only installs what is missing, and the package
# index is refreshed only when a package is actually missing.
# usage: launch_scripts/install_deps.sh   (no arguments; as root, or with sudo)
set -euo pipefail
case ${1:-} in
  "") ;;
  -h|--help) sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "install_deps.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  nlohmann-json3-dev          # HLSP problem/solution files and stack configs (JSON)
  libgtest-dev libgmock-dev libbenchmark-dev
  liburdfdom-dev liburdfdom-headers-dev
  libfcl-dev libccd-dev libassimp-dev libtinyxml2-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  iproute2 procps python3
  gnuplot-nox                 # docs/figures: launch_scripts/paper_plots.sh
  tshark                      # RTPS dissector: inspection test and docs/deployment.md
  cyclonedds-dev cyclonedds-tools  # an independent DDS participant (idlc, libddsc) for the interop test
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# wireshark-common asks whether non-root users may capture: answer "no" up front so that the
# install never stops at a prompt (captures here run as root anyway).
if printf '%s\n' "${missing[@]}" | grep -qx tshark; then
  echo "wireshark-common wireshark-common/install-setuid boolean false" | $SUDO debconf-set-selections
fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
