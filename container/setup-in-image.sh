#!/bin/bash
# The container image's one build step (docs/image.md), run as root inside a fresh Debian 12 root filesystem
# holding a copy of the repository: by the Containerfile's RUN, and by tests/container/build_rootfs.sh, which runs
# the Containerfile's RUN lines in an mmdebstrap root filesystem, so the two cannot differ.
#   container/setup-in-image.sh PREFIX USER UID
# Installs the build and runtime packages and the gesture program with its data into PREFIX (./setup.sh image),
# puts it on PATH, then removes the toolchain and -dev packages again while keeping every package that owns a
# shared library the program links (and the runtime packages: ffmpeg, espeak-ng-data, fonts), and creates the
# non-root user the program runs as. The image's build folder lives in /tmp and is removed.
# KEEP_APT_ARCHIVES=1 leaves the downloaded .debs in /var/cache/apt/archives (the rootfs test's cache).
set -euo pipefail
PREFIX=$1
RUN_USER=$2
RUN_UID=$3
SRC=$(cd "$(dirname "$0")/.." && pwd)
export DEBIAN_FRONTEND=noninteractive
log() { printf '[image] %s\n' "$*"; }

BUILD_DIR=/tmp/gesture-image-build "$SRC/setup.sh" image "$PREFIX"
PROGRAMS=("$PREFIX/bin/gesture" "$PREFIX/libexec/gesture/gesture-espeak-child")
ln -sf "$PREFIX/bin/gesture" /usr/local/bin/gesture

# The packages to keep: runtime ones, and the owner of every shared library the programs load (gesture and its
# espeak-ng helper). dpkg records some
# libraries under /lib and others under /usr/lib (bookworm's merged /usr), so both spellings are asked.
mapfile -t runtime < <("$SRC/setup.sh" packages runtime)
keep=("${runtime[@]}")
while read -r lib; do
  real=$(readlink -f "$lib")
  owner=""
  for candidate in "$lib" "$real" "${real#/usr}" "/usr${real}"; do
    owner=$(dpkg-query -S "$candidate" 2>/dev/null | head -n1 | cut -d: -f1) && [ -n "$owner" ] && break
  done
  [ -n "$owner" ] || { echo "no package owns $lib (needed by ${PROGRAMS[*]})" >&2; exit 1; }
  keep+=("$owner")
done < <(for p in "${PROGRAMS[@]}"; do ldd "$p"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u)
mapfile -t keep < <(printf '%s\n' "${keep[@]}" | sort -u)
log "keeping ${#keep[@]} packages: ${keep[*]}"
apt-mark manual "${keep[@]}" >/dev/null

mapfile -t build < <("$SRC/setup.sh" packages build)
log "removing the build packages: ${build[*]}"
apt-get purge -y -qq "${build[@]}" >/dev/null
# Recommends are not kept either: dpkg-dev recommends gcc, which would keep the whole compiler (~250 MB).
apt-get autoremove --purge -y -qq -o APT::AutoRemove::RecommendsImportant=false \
  -o APT::AutoRemove::SuggestsImportant=false >/dev/null
# The programs must still start with every library they link, and speak.
for p in "${PROGRAMS[@]}"; do
  if ldd "$p" | grep -q "not found"; then
    ldd "$p" | grep "not found" >&2
    exit 1
  fi
done
"$PREFIX/bin/gesture" --version
"$PREFIX/bin/gesture" speak --text "The image speaks." -o /tmp/gesture-image-speech >/dev/null
rm -rf /tmp/gesture-image-speech

useradd --uid "$RUN_UID" --user-group --create-home --shell /bin/bash "$RUN_USER"
mkdir -p /data
chown "$RUN_USER:$RUN_USER" /data

# apt's package caches (/var/cache/apt/*.bin, 80 MB) are rebuilt on demand: removed even where the .debs are kept.
rm -rf /tmp/gesture-image-build /var/lib/apt/lists/* /var/cache/apt/*.bin
[ "${KEEP_APT_ARCHIVES:-0}" = 1 ] || apt-get clean
log "done: $(du -sh "$PREFIX" | cut -f1) in $PREFIX"
