#!/usr/bin/env bash
# One-step set-up on Debian 12: the Debian packages the build needs, then a .venv with pigeonlcm
# (built from this tree) and its test dependencies (PIGEON_SETUP_FFMPEG=1: also ffmpeg, for MP4
# animations). Idempotent: a second run installs nothing new
# and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

debian_packages=(
  build-essential pkg-config cmake ninja-build ccache python3-dev python3-venv
  libeigen3-dev libfcl-dev liblcm-dev liblcm-bin libglib2.0-dev nlohmann-json3-dev libsodium-dev iproute2
  clang-format
  # for tests that would otherwise skip: the live spy view in a terminal, and pigeon_msgs.jar for
  # lcm-spy (built at configure time when javac and lcm.jar are found; ~270 MB, the JDK)
  tmux default-jdk-headless liblcm-java
)
# ffmpeg only when asked for (PIGEON_SETUP_FFMPEG=1 tools/setup.sh): `pigeon-swarm animate` writes
# GIFs without it; MP4s need it.
if [ "${PIGEON_SETUP_FFMPEG:-0}" = 1 ]; then
  debian_packages+=(ffmpeg)
fi

missing=()
for package in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  # DEBIAN_FRONTEND behind sudo: sudo resets the environment and would drop it.
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$python" -m venv .venv
fi
# The build requirements (pyproject.toml's [build-system]) go into the .venv and the build runs
# without pip's build isolation: an isolated build gets a new temporary environment every time, and
# scikit-build-core then clears build/{wheel_tag}, so every run would rebuild the whole core.
mapfile -t build_requirements < <(.venv/bin/python -c \
  'import tomllib; print("\n".join(tomllib.load(open("pyproject.toml", "rb"))["build-system"]["requires"]))')
.venv/bin/python -m pip install --quiet --disable-pip-version-check "${build_requirements[@]}"
echo "setup: building and installing pigeonlcm into .venv"
.venv/bin/python -m pip install --quiet --disable-pip-version-check --no-build-isolation ".[test]"
