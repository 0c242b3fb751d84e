#!/usr/bin/env bash
# Set up semireg on a Debian bookworm machine: install the packages, fetch the
# CGAL demo meshes into data/meshes/, configure and build (Release).
# Idempotent: a second run only rebuilds what changed.
#   scripts/setup.sh [--no-build] [--build-dir DIR] [--sanitize]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
do_build=1
sanitize=OFF
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --build-dir) build_dir=$2; shift ;;
    --sanitize) sanitize=ON ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"

packages=(build-essential cmake ninja-build pkg-config ccache clang clang-format clang-tidy libclang-rt-14-dev
  libosd-dev libopenmesh-dev libcgal-dev libopenimageio-dev openimageio-tools
  libembree-dev libceres-dev libeigen3-dev libtbb-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev python3 time
  chromium  # chromium (+ node and npm below): the TinyUSDZ browser check of `semireg export`
  slurm-wlm munge)  # the one-node cluster of tests/slurm (semireg batch --slurm, docs/batch.md)
# Debian's nodejs and npm only where no node/npm is installed: a machine's own Node.js build
# (e.g. one that bundles npm) conflicts with Debian's npm package.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] || [ ! -d "$here/data/meshes" ]; then
  echo "setup: apt-get update" >&2
  $sudo_cmd apt-get update -q >&2
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q "${missing[@]}" >&2
fi

# The test meshes: Debian's libcgal-demo ships them in a data.tar.gz per demo folder.
meshes="$here/data/meshes"
if [ ! -f "$meshes/.complete" ]; then
  echo "setup: fetching libcgal-demo meshes into data/meshes/" >&2
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  (cd "$tmp" && apt-get download -q libcgal-demo >&2)
  dpkg-deb -x "$tmp"/libcgal-demo_*.deb "$tmp/pkg"
  mkdir -p "$meshes"
  find "$tmp/pkg" -name 'data.tar.gz' -o -name '*.tar.gz' | while read -r tgz; do
    mkdir -p "$tmp/x" && tar -xzf "$tgz" -C "$tmp/x"
  done
  # Keep every mesh file, flattened by basename (first one wins).
  find "$tmp/x" "$tmp/pkg" -type f \( -iname '*.off' -o -iname '*.obj' -o -iname '*.ply' -o -iname '*.stl' \) | sort |
    while read -r f; do
      b=$(basename "$f")
      [ -e "$meshes/$b" ] || cp "$f" "$meshes/$b"
    done
  touch "$meshes/.complete"
  echo "setup: $(ls "$meshes" | wc -l) meshes in data/meshes/" >&2
fi

# The browser checks (tests/browser, CTest label browser): the npm packages tinyusdz (WebAssembly,
# the check of `semireg export`), playwright-core (drives /usr/bin/chromium) and three (the HTML
# report's viewer, inlined into every page at build time: tools/CMakeLists.txt) in the build
# folder, pinned to the versions the checks and the page were written against.
if { [ ! -f "$build_dir/browser/node_modules/tinyusdz/tinyusdz.wasm" ] ||
     [ ! -f "$build_dir/browser/node_modules/three/build/three.core.js" ]; } && command -v npm >/dev/null; then
  echo "setup: npm install tinyusdz playwright-core three into $build_dir/browser" >&2
  mkdir -p "$build_dir/browser"
  (cd "$build_dir/browser" &&
     npm install --no-audit --no-fund tinyusdz@0.9.0-rc10 playwright-core@1.66.0 three@0.187.0 >&2)
fi

if [ "$do_build" -eq 1 ]; then
  cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSEMIREG_SANITIZE="$sanitize" >&2
  build_start=$(date +%s)
  cmake --build "$build_dir" -j"$(nproc)" >&2
  echo "setup: build done in $(( $(date +%s) - build_start )) s ($build_dir)" >&2
fi
