#!/usr/bin/env bash
# deps.sh [--cross|--train] - install the Debian packages lrv needs, only when
# missing.
#
# Idempotent: when every package is present it prints one line and changes
# nothing.  Runs as root with no terminal (CI); as another user it names the
# missing packages and fails.  --cross adds the cross compilers, qemu-user and
# the arm64/i386 multiarch libraries that `make cross` links against; --train
# adds Debian's CPU PyTorch for the offline trainers in scripts/ (`make
# weights`; ~200 MB, not needed to build, run or test lrv) and matplotlib for
# the plots of `make eval`, and scikit-learn for the LLE baselines of `make
# drlim`.
set -euo pipefail

host_pkgs=(
  build-essential pkg-config
  libcmocka-dev libzstd-dev zstd zlib1g-dev
  cyclonedds-dev cyclonedds-tools libddsc0debian
  libosmesa6-dev libopencv-dev libeigen3-dev libccd-dev
  valgrind clang libclang-rt-14-dev
  python3 python3-numpy
)
cross_pkgs=(
  gcc-aarch64-linux-gnu libc6-dev-arm64-cross
  gcc-i686-linux-gnu libc6-dev-i386-cross
  qemu-user
  libcmocka-dev:arm64 libzstd-dev:arm64 libccd-dev:arm64
  libcmocka-dev:i386 libzstd-dev:i386 libccd-dev:i386
)

train_pkgs=(
  python3 python3-numpy python3-torch python3-matplotlib python3-sklearn
)

want=("${host_pkgs[@]}")
cross=0
kind=host
case "${1:-}" in
  --cross) cross=1; kind=cross; want=("${cross_pkgs[@]}") ;;
  --train) kind=train; want=("${train_pkgs[@]}") ;;
  "") ;;
  *) echo "deps: unknown option '$1' (use --cross or --train)" >&2; exit 2 ;;
esac

# A package counts as present when its native (or arch-independent) instance
# is installed; an explicit :arch names that architecture's instance.
native=$(dpkg --print-architecture)
have=$(dpkg-query -W -f='${binary:Package} ${db:Status-Status}\n' 2>/dev/null \
       | awk '$2 == "installed" {print $1}')
missing=()
for p in "${want[@]}"; do
  if [[ "$p" == *:* ]]; then
    grep -qxF "$p" <<<"$have" || missing+=("$p")
  else
    grep -qxF -e "$p" -e "$p:$native" <<<"$have" || missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "deps: all ${#want[@]} $kind packages present"
  exit 0
fi

echo "deps: missing ${#missing[@]} package(s): ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "deps: not root; install them with: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
if [[ $cross == 1 ]]; then
  for a in arm64 i386; do
    dpkg --print-foreign-architectures | grep -qx "$a" || dpkg --add-architecture "$a"
  done
fi
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}" </dev/null
echo "deps: installed ${missing[*]}"
