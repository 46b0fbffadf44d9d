#!/bin/bash
# The container image without a container registry or engine: Debian's mmdebstrap builds a Debian 12 (bookworm)
# root filesystem from the Debian mirror apt uses here, then this script carries out the Containerfile's
# instructions in it (COPY, RUN in a chroot with the Containerfile's ENV, in its own mount and PID namespace), and
# runs shard 1 of 2 of a four-item manifest in it exactly as docs/kubernetes/render-job.yaml's pod does (its
# command, args and env, read from the YAML), as the Containerfile's USER in its WORKDIR; then checks the outputs.
# ctest label `container` (also `slow`; not in the default run): `ctest --test-dir build -L container`.
#   tests/container/build_rootfs.sh SOURCE_ROOT [WORK_DIR]     (WORK_DIR default SOURCE_ROOT/build/container)
# WORK_DIR/apt-cache keeps the downloaded .debs between runs; WORK_DIR/rootfs is the last image's root filesystem
# (removed at the start of the next run; KEEP_ROOTFS=0 removes it at the end). JOBS: build jobs (default nproc),
# run at nice 10. TARBALL=1 also writes WORK_DIR/gesture-rootfs.tar (for `podman import`). Exit 77 (skipped)
# without root, mmdebstrap or unshare.
set -euo pipefail
ROOT=$(cd "$1" && pwd)
WORK=${2:-$ROOT/build/container}
for tool in mmdebstrap unshare chroot python3; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not found (apt-get install mmdebstrap)"; exit 77; }
done
[[ "$(id -u)" == 0 ]] || { echo "SKIP: building a root filesystem with chroot needs root"; exit 77; }
renice -n 10 $$ >/dev/null
export JOBS=${JOBS:-$(nproc)}
start=$SECONDS
phase() { printf '[container test] %4d s  %s (load %s)\n' $((SECONDS - start)) "$*" "$(cut -d' ' -f1-3 /proc/loadavg)"; }

mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
CACHE=$WORK/apt-cache
ROOTFS=$WORK/rootfs
mkdir -p "$CACHE"
rm -rf "$ROOTFS"

# The instructions, one per line (continuations joined, comments dropped), as `KEYWORD rest`.
STEPS="python3 $ROOT/tests/container/image_steps.py"
mapfile -t steps < <($STEPS steps "$ROOT/Containerfile")
from=${steps[0]}
[[ "$from" == "FROM debian:12" || "$from" == "FROM debian:bookworm" ]] || { echo "Containerfile: first instruction '$from' is not FROM debian:12"; exit 1; }

# FROM: a minbase bookworm (Priority required + apt, as the debian:12 image) from this machine's Debian sources.
SOURCES=()
[[ -f /etc/apt/sources.list.d/debian.sources ]] && SOURCES=(/etc/apt/sources.list.d/debian.sources)
phase "mmdebstrap bookworm into $ROOTFS (sources: ${SOURCES[*]:-the default mirror})"
mmdebstrap --quiet --variant=minbase --skip=essential/unlink \
  --setup-hook='mkdir -p "$1"/var/cache/apt/archives' \
  --setup-hook="sync-in $CACHE /var/cache/apt/archives/" \
  --customize-hook="sync-out /var/cache/apt/archives $CACHE" \
  bookworm "$ROOTFS" "${SOURCES[@]}"
du -sh "$ROOTFS" | sed 's/^/[container test] base root filesystem: /'

# One Containerfile RUN: /bin/sh -c CMD in the root filesystem, as root, with the Containerfile's ENV so far, in a
# private mount namespace (so /proc, /dev and the .deb cache bind mount vanish with it) and PID namespace.
declare -a ENVS=()
RUN_USER=root
RUN_DIR=/
ENTRYPOINT='[]'
CMD='[]'
in_rootfs() {  # in_rootfs USERSPEC DIR CMD...: run CMD in the root filesystem
  local userspec=$1 dir=$2
  shift 2
  local home=/root
  [[ "$userspec" == root ]] || home=$(chroot "$ROOTFS" getent passwd "$userspec" | cut -d: -f6)
  unshare --mount --pid --fork --kill-child -- /bin/bash -c '
    set -e
    R=$1 CACHE=$2; shift 2
    mount -t proc proc "$R/proc"
    mount --rbind /dev "$R/dev"
    mount --bind "$CACHE" "$R/var/cache/apt/archives"
    exec "$@"' bash "$ROOTFS" "$CACHE" \
    chroot --userspec="$userspec" "$ROOTFS" /usr/bin/env -i \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME="$home" HOSTNAME=gesture-test \
      "${ENVS[@]}" /bin/sh -c 'cd "$1" && shift && exec "$@"' sh "$dir" "$@"
}
cp /etc/resolv.conf "$ROOTFS/etc/resolv.conf"  # as a container engine provides it, for apt during RUN

ONE_ASSIGNMENT='^[A-Za-z_][A-Za-z0-9_]*=[^ ]*$'
for step in "${steps[@]:1}"; do
  keyword=${step%% *}
  rest=${step#* }
  case "$keyword" in
    ENV)
      [[ "$rest" =~ $ONE_ASSIGNMENT ]] || { echo "Containerfile: ENV '$rest' is not one KEY=VALUE"; exit 1; }
      ENVS+=("$rest") ;;
    COPY)
      read -r src dest extra <<<"$rest"
      [[ "$src" == . && -n "$dest" && -z "$extra" ]] || { echo "Containerfile: only 'COPY . DIR' is carried out, not '$rest'"; exit 1; }
      phase "COPY . $dest (leaving out what .containerignore names)"
      $STEPS copy "$ROOT" "$ROOTFS$dest"
      ;;
    RUN)
      phase "RUN $rest"
      in_rootfs root / env KEEP_APT_ARCHIVES=1 JOBS="$JOBS" /bin/sh -c "$rest" ;;
    USER) RUN_USER=$rest ;;
    WORKDIR) RUN_DIR=$rest ;;
    ENTRYPOINT) ENTRYPOINT=$rest ;;
    CMD) CMD=$rest ;;
    *) echo "Containerfile: instruction '$keyword' is not carried out by this test; add it here"; exit 1 ;;
  esac
done
rm -f "$ROOTFS/etc/resolv.conf"
rm -rf "$ROOTFS"/var/cache/apt/archives/*.deb "$ROOTFS"/tmp/*
build_s=$((SECONDS - start))
phase "image built"

# What must and must not be in the image.
fail() { echo "FAIL: $*"; exit 1; }
[[ ! -e "$ROOTFS/usr/src/gesture" ]] || fail "the copied sources are still in the image"
[[ ! -e "$ROOTFS/tmp/gesture-image-build" ]] || fail "the build folder is still in the image"
for tool in gcc g++ make cmake ninja; do
  [[ ! -e "$ROOTFS/usr/bin/$tool" ]] || fail "the toolchain ($tool) is still in the image"
done
for path in opt/gesture/robots/haru/scene.xml opt/gesture/animations/library.json opt/gesture/models/default.json \
            usr/bin/ffmpeg usr/bin/ffprobe; do
  [[ -e "$ROOTFS/$path" ]] || fail "/$path missing from the image"
done
[[ "$(readlink "$ROOTFS/usr/local/bin/gesture")" == /opt/gesture/bin/gesture ]] || fail "gesture is not on PATH"
uid=$(chroot "$ROOTFS" id -u "$RUN_USER")
[[ "$uid" != 0 ]] || fail "USER $RUN_USER is root"

# ENTRYPOINT + CMD as the engine would run them: the image's default command must succeed.
mapfile -t default_argv < <($STEPS argv "$ENTRYPOINT" "$CMD")
((${#default_argv[@]})) || fail "no ENTRYPOINT/CMD"
in_rootfs "$RUN_USER" "$RUN_DIR" "${default_argv[@]}" >/dev/null || fail "ENTRYPOINT+CMD (${default_argv[*]}) failed"

# The Kubernetes pod's command, args and env, as render-job.yaml writes them; the volume is /data.
mapfile -t job_argv < <($STEPS job "$ROOT/docs/kubernetes/render-job.yaml")
((${#job_argv[@]})) || fail "no command in render-job.yaml"
# This test renders shard 1 of 2 (the YAML's count would only make each shard smaller).
mkdir -p "$ROOTFS/data"
cat > "$ROOTFS/data/renders.jsonl" <<'JSONL'
# four drafts; shard 1 of 2 renders "calm" and "sun"
{"id": "wave", "text": "The huge wave crashed on the tiny boat.", "emotion": "surprise", "quality": "draft", "size": "160x120"}
{"id": "calm", "text": "I never saw such a huge calm sea.", "emotion": "neutral", "quality": "draft", "size": "160x120"}
{"id": "storm", "text": "Then the storm broke!", "emotion": "anger", "quality": "draft", "size": "160x120"}
{"id": "sun", "text": "Finally the huge sun came out over the sea.", "emotion": "joy", "quality": "draft", "size": "160x120", "video": false}
JSONL
chown -R "$uid:$uid" "$ROOTFS/data"
phase "running the pod's command as $RUN_USER in $RUN_DIR: ${job_argv[*]}"
shard_start=$SECONDS
ENVS+=("JOB_COMPLETION_INDEX=1" "GESTURE_SHARD_COUNT=2")
status=0
in_rootfs "$RUN_USER" "$RUN_DIR" "${job_argv[@]}" || status=$?
shard_s=$((SECONDS - shard_start))
[[ "$status" == 0 ]] || fail "the pod's command exited $status"

$STEPS check "$ROOTFS/data/out/shard-1" "$uid"
size=$(du -sh "$ROOTFS" | cut -f1)
phase "PASS: image built in ${build_s} s, shard rendered in ${shard_s} s, root filesystem $size"
if [[ "${TARBALL:-0}" == 1 ]]; then
  tar --numeric-owner -C "$ROOTFS" -cf "$WORK/gesture-rootfs.tar" .
  phase "wrote $WORK/gesture-rootfs.tar ($(du -sh "$WORK/gesture-rootfs.tar" | cut -f1))"
fi
[[ "${KEEP_ROOTFS:-1}" == 1 ]] || rm -rf "$ROOTFS"
echo PASS
