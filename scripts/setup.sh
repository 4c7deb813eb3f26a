#!/usr/bin/env bash
# Installs everything ptet builds and tests with, as Debian packages. Idempotent: quiet and
# quick when all of it is already there.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libhdf5-dev zlib1g-dev   # the archive
  libdeflate-dev           # the archive's deflated datasets, inflated at twice zlib's speed
  libvtk9-dev              # VTU I/O, vtkHDFReader interop, the reference decimator in bench/
  libcgal-dev              # exact orientation and intersection predicates
  libcli11-dev             # the command-line parser
  catch2                   # tests
  tetgen python3-meshio    # independent clients in the interop tests
  python3-h5py             # spec/reader/: the reader written from spec/FORMAT.md alone
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
