#!/usr/bin/env bash
# odori's one entry point on a Debian 12 machine: installs what is missing, builds, and runs.
#
#   scripts/bootstrap.sh run    install, build (release), run the demos, then serve (Ctrl-C stops)
#   scripts/bootstrap.sh test   install, build (dev and asan-ubsan), run the whole test suite
#   scripts/bootstrap.sh bench  install, build (release), run the benchmarks
#   scripts/bootstrap.sh deps   install only
#
# Run as root or with sudo. On a machine that has everything, it only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache (below) shares objects between clones: paths are hashed relative to the checkout.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

# Every dependency is a Debian 12 package.
PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  nlohmann-json3-dev libsqlite3-dev sqlite3 libcli11-dev libspdlog-dev
  libboost1.81-dev libbullet-dev libopencv-dev libosmesa6-dev libdeflate-dev libwebp-dev
  libsndfile1-dev libssl-dev libtinyxml2-dev libassimp-dev
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev libswresample-dev
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-jsonschema python3-websockets
  clang libclang-rt-14-dev ccache
)

# Only the tests need a browser and Node.js (the web client's end-to-end tests drive Debian's
# Chromium with playwright-core from npm), and FFmpeg's own tools, which read odori's videos
# back as a player would. Node.js comes with npm; a machine that already has a Node.js of its
# own keeps it.
TEST_PACKAGES=(chromium ffmpeg)
command -v npm >/dev/null || TEST_PACKAGES+=(nodejs npm)
# The beat-tracking benchmark runs aubio's aubiotrack on the same music, for comparison.
BENCH_PACKAGES=(aubio-tools)

install_missing() {  # install_missing [extra packages...]
  local missing=()
  local status
  for p in "${PACKAGES[@]}" "$@"; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$p")
  done
  ((${#missing[@]} == 0)) && return 0
  echo "odori: installing ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "odori: run as root (or install sudo) to install packages" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

install_web_test_modules() {
  # npm ci installs exactly what tests/web/package-lock.json pins, from npm's registry.
  if ! cmp -s tests/web/package-lock.json tests/web/node_modules/.odori-installed-lock; then
    echo "odori: installing the web tests' npm modules"
    (cd tests/web && npm ci --no-audit --no-fund --loglevel=error &&
      cp package-lock.json node_modules/.odori-installed-lock)
  fi
}

build() {  # build <preset>
  local preset=$1
  if [[ ! -f "build/$preset/build.ninja" ]]; then
    # ccache keeps compiled objects between builds, so a rebuild compiles only what changed.
    CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache cmake --preset "$preset" >/dev/null
  fi
  cmake --build --preset "$preset"
}

run_tests() {  # run_tests <preset>
  echo "odori: tests ($1)"
  ctest --preset "$1" -j "$(nproc)"
}

mode=${1:-}
case "$mode" in
  deps)
    install_missing "${TEST_PACKAGES[@]}"
    install_web_test_modules
    ;;
  run)
    install_missing
    build release
    mkdir -p var
    ./build/release/server/app/odori space demo --db var/odori.sqlite
    ./build/release/server/app/odori play --db var/odori.sqlite tap_phrase_b \
      --report var/tap_phrase_b-playback.json --plot var/tap_phrase_b-margins.png
    # The server, in the foreground until Ctrl-C: it prints the operator token and an
    # evaluator's URL for the demo session.
    exec ./build/release/server/app/odori serve --db var/odori.sqlite --demo \
      --host "${ODORI_HOST:-127.0.0.1}" --port "${ODORI_PORT:-8080}"
    ;;
  test)
    install_missing "${TEST_PACKAGES[@]}"
    install_web_test_modules
    build dev
    run_tests dev
    build asan-ubsan
    run_tests asan-ubsan
    ;;
  bench)
    install_missing "${BENCH_PACKAGES[@]}"
    build release
    for b in build/release/bench/*_bench; do "$b"; done
    ;;
  *)
    echo "usage: $0 run|test|bench|deps" >&2
    exit 2
    ;;
esac
