#!/usr/bin/env bash
# Installs the Debian 12 packages osclab needs. Idempotent: does nothing when all are present.
#
#   bash scripts/setup.sh          everything: the library, the programs and the whole test suite
#   bash scripts/setup.sh --main   what the main job (scripts/run.sh) builds and runs
set -euo pipefail

main_only=0
case "${1:-}" in
    --main) main_only=1 ;;
    "") ;;
    *) echo "usage: bash scripts/setup.sh [--main]" >&2; exit 2 ;;
esac

# The library, the osclab program and the studies.
packages=(
    build-essential cmake g++
    ninja-build                       # Ninja: the build's scheduler (scripts/build.sh)
    libsimbody-dev libeigen3-dev libsundials-dev libyaml-cpp-dev
    nlohmann-json3-dev                # the sidecar JSON, escaped
    gnuplot-x11 fonts-dejavu-core     # gnuplot with its X11 terminal (the shell's live plots)
    liburdfdom-dev                    # URDF models
    libx11-dev                        # the live view checks the display
    libjs-three                       # three.js, inlined into the 3-D view's pages
    libmuparser-dev                   # muparser: the sweep's formula parameters
    libedit-dev                       # line editing in the shell on a terminal (BSD)
    libssl-dev                        # OpenSSL's SHA-256: a controller plugin's hash
    pybind11-dev python3-dev python3-numpy  # the Python module, for Debian's /usr/bin/python3
    bubblewrap                        # osclab check lab4: a student's code in a namespace
)
# The tests and benchmarks only.
test_packages=(
    libgtest-dev googletest libbenchmark-dev
    liborocos-kdl-dev libmujoco-dev   # the benchmark peers and their cross-check tests
    parallel                          # GNU parallel: sweeps in shards on one machine (and its test)
    slurm-wlm munge                   # Slurm: the sweep's job array, tested on a loopback cluster
    python3-pytest                    # the Python module's tests
    python3-matplotlib python3-nbclient python3-nbformat python3-ipykernel python3-nbconvert
                                      # its notebooks, run and exported by the tests
)
# The 3-D views' tests: a real browser (headless, WebGL through SwiftShader), and Xvfb with
# Mesa's software GL for Simbody's Visualizer, xwd and ImageMagick for its screenshots, xwininfo
# for the live plot's window. Installed
# with their recommended packages (xauth for xvfb-run, the GL drivers, the browser's fonts).
view_packages=(chromium xvfb xauth x11-apps x11-utils imagemagick libgl1-mesa-dri libglx-mesa0)
if [ "$main_only" -eq 1 ]; then
    test_packages=()
    view_packages=()
fi
packages+=("${test_packages[@]}")

absent() {
    local p
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
    done
}
mapfile -t missing < <(absent "${packages[@]}")
mapfile -t missing_view < <(absent "${view_packages[@]}")

if [ ${#missing[@]} -eq 0 ] && [ ${#missing_view[@]} -eq 0 ]; then
    echo "setup: all $((${#packages[@]} + ${#view_packages[@]})) packages present"
    exit 0
fi

echo "setup: installing ${missing[*]} ${missing_view[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
if [ ${#missing[@]} -gt 0 ]; then
    $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ ${#missing_view[@]} -gt 0 ]; then
    $SUDO apt-get install -y -q "${missing_view[@]}"
fi
