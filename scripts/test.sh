#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite twice: a normal optimised build and an
# AddressSanitizer + UndefinedBehaviorSanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

bash scripts/build.sh build
(cd build && ctest --output-on-failure -j "$(nproc)")

bash scripts/build.sh build-sanitize -DPTET_SANITIZE=ON -DPTET_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
(cd build-sanitize && ctest --output-on-failure -j "$(nproc)")
