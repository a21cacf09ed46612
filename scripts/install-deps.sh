#!/usr/bin/env bash
# Installs the Debian packages kspin needs to build, test and benchmark (Debian 12).
set -euo pipefail
packages=(cmake g++ make libeigen3-dev catch2 libbenchmark-dev)
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update
$sudo apt-get install -y --no-install-recommends "${packages[@]}"
