#!/bin/bash
# A real single-node Slurm cluster (munged + slurmctld + slurmd from Debian's slurm-wlm, as root, no systemd and
# no cgroups: proctrack/linuxproc, task/none) runs docs/slurm/render-array.sbatch on a 6-item manifest as a
# 3-task array; its dependent merge job must produce the same report as one plain `gesture batch` run. Then the
# same array again with task 1 requeued (`scontrol requeue`) while it renders: the merge must still agree.
# ctest label `slurm` (not in the default run). Exit 77 (skipped) without slurm-wlm/munge or without root.
#   tests/batch/slurm_array_test.sh GESTURE_BINARY SOURCE_ROOT
set -euo pipefail
GESTURE="$1"
ROOT="$2"
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not found (apt-get install slurm-wlm munge)"; exit 77; }
done
[[ "$(id -u)" == 0 ]] || { echo "SKIP: this test runs slurmd as root (SlurmdUser=root)"; exit 77; }

D="$(mktemp -d /tmp/gesture_slurm_XXXXXX)"
chmod 755 "$D"
cleanup() {
  set +e
  for pidfile in "$D/run/slurmd.pid" "$D/run/slurmctld.pid" "$D/munge/munged.pid"; do
    [[ -f "$pidfile" ]] && kill "$(cat "$pidfile")" 2>/dev/null
  done
  sleep 1
  if [[ "${KEEP:-0}" != 1 ]]; then rm -rf "$D"; else echo "kept $D"; fi
}
trap cleanup EXIT
on_error() {
  echo "FAILED at line $1; cluster state and logs:"
  squeue 2>&1; sinfo 2>&1
  for f in "$D"/log/*.log "$D"/work/*.log "$D"/work/out/*.log; do [[ -f "$f" ]] && { echo "== $f"; tail -40 "$f"; }; done
}
trap 'on_error $LINENO' ERR

# munge: a fresh key and socket in the test folder.
mkdir -p "$D/munge" "$D/run" "$D/spool/ctld" "$D/spool/d" "$D/log" "$D/work"
chmod 755 "$D/munge"
dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$D/munge/munge.key"
munged -f -S "$D/munge/socket" --key-file="$D/munge/munge.key" --log-file="$D/munge/munged.log" \
       --pid-file="$D/munge/munged.pid" --seed-file="$D/munge/munged.seed"

# slurm.conf for this host; ports picked from the pid so parallel runs do not collide.
HOST="$(hostname -s)"
PORT=$((20000 + ($$ % 20000)))
export SLURM_CONF="$D/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=gesturetest
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge/socket
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
StateSaveLocation=$D/spool/ctld
SlurmdSpoolDir=$D/spool/d
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
NodeName=$HOST CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -i
slurmd
for _ in $(seq 1 30); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || { echo "node never became idle"; tail -20 "$D"/log/*.log; exit 1; }

# The manifest: six drafts at 160x120 with the lexical baseline (as tests/batch/run_batch_test.cc).
cd "$D/work"
cat > six.jsonl <<'JSONL'
# six drafts, rendered by a Slurm array
{"id": "wave", "text": "The huge wave crashed on the tiny boat.", "emotion": "surprise", "model": "baseline", "quality": "draft", "size": "160x120"}
{"id": "calm", "text": "I never saw such a huge calm sea.", "emotion": "neutral", "model": "baseline", "quality": "draft", "size": "160x120"}
{"id": "storm", "text": "Then the storm broke!", "emotion": "anger", "model": "baseline", "quality": "draft", "size": "160x120"}
{"id": "rain", "text": "I hate this cold rain.", "emotion": "disgust", "model": "baseline", "quality": "draft", "size": "160x120"}
{"id": "dark", "text": "It was very dark outside.", "emotion": "fear", "model": "baseline", "quality": "draft", "size": "160x120"}
{"id": "sun", "text": "Finally the huge sun came out over the sea.", "emotion": "joy", "model": "baseline", "quality": "draft", "size": "160x120", "video": false}
JSONL

# The example script as shipped; only the array size and CPUs per task are given on the command line.
JOB=$(sbatch --parsable --array=0-2 --cpus-per-task=1 --output="$D/work/task-%A_%a.log" \
             --export="ALL,MANIFEST=six.jsonl,OUT=out,GESTURE=$GESTURE" "$ROOT/docs/slurm/render-array.sbatch")
echo "submitted array job $JOB"
# Wait until neither the array's tasks nor the merge job they submit are queued or running (squeue -j would fail
# once slurmctld purges the finished job, so the jobs are counted by name).
deadline=$((SECONDS + 600))
sleep 2
while (( $(squeue -h -o %j | grep -c '^gesture-batch' || true) > 0 )); do
  (( SECONDS < deadline )) || { echo "timed out"; on_error $LINENO; exit 1; }
  sleep 2
done
[[ -f out/merged/batch.json ]] || { echo "the merge job wrote no out/merged/batch.json"; on_error $LINENO; exit 1; }
cat task-*.log out/merge-*.log

# The same manifest as one plain run; the reports must agree except for wall times and provenance.
"$GESTURE" batch six.jsonl -o one --jobs 2
python3 - out/merged/batch.json one/batch.json <<'PY'
import json, sys
def comparable(path):
    r = json.load(open(path))
    for item in r["items"]:
        item.pop("wall_s")
    r["totals"].pop("wall_s")
    return {k: r[k] for k in ("items", "totals", "manifest_items", "manifest_fingerprint")}
merged, one = comparable(sys.argv[1]), comparable(sys.argv[2])
assert [i["id"] for i in merged["items"]] == ["wave", "calm", "storm", "rain", "dark", "sun"], merged["items"]
assert merged == one, (merged, one)
assert merged["totals"]["all_passed"], merged["totals"]
print("merged report of the Slurm array equals the single run:", merged["totals"])
PY
for k in 0 1 2; do
  python3 -c "import json,sys; r=json.load(open('out/shard-$k/batch.json')); assert r['shard']=={'index':$k,'count':3}, r['shard']"
done

# Requeue: the same array again; once task 1 has begun a render, `scontrol requeue` kills it (SIGTERM: the
# batch stops its render processes and records the interrupted items) and puts it back in the queue; the task
# runs again, resumes in its shard folder, and the merge (which waits for the requeued task) equals the plain run.
requeue_start=$SECONDS
JOB2=$(sbatch --parsable --requeue --array=0-2 --cpus-per-task=1 --output="$D/work/requeue-%A_%a.log" \
              --open-mode=append \
              --export="ALL,MANIFEST=six.jsonl,OUT=out2,GESTURE=$GESTURE" "$ROOT/docs/slurm/render-array.sbatch")
echo "submitted array job $JOB2 (to requeue task 1)"
deadline=$((SECONDS + 300))
until compgen -G "out2/shard-1/*/.staging-*" >/dev/null; do
  (( SECONDS < deadline )) || { echo "task 1 never began a render"; on_error $LINENO; exit 1; }
  sleep 0.05
done
scontrol requeue "${JOB2}_1"
echo "requeued ${JOB2}_1 while it rendered"
deadline=$((SECONDS + 600))
sleep 2
while (( $(squeue -h -o %j | grep -c '^gesture-batch' || true) > 0 )); do
  (( SECONDS < deadline )) || { echo "timed out after the requeue"; on_error $LINENO; exit 1; }
  sleep 2
done
[[ -f out2/merged/batch.json ]] || { echo "no out2/merged/batch.json after the requeue"; on_error $LINENO; exit 1; }
scontrol show job "${JOB2}_1" 2>/dev/null | grep -o 'Restarts=[0-9]*' || true
grep -h "stopped by SIGTERM\|\[batch\]" requeue-*.log || true
python3 - out2/merged/batch.json one/batch.json <<'PY'
import json, sys
def comparable(path):
    r = json.load(open(path))
    for item in r["items"]:
        item.pop("wall_s")
        if item["status"] == "skipped_complete" and item["pass"]:
            item["status"] = "passed"  # the requeued task found some of its items complete
    t = r["totals"]
    t.pop("wall_s")
    t["passed"] += t.pop("skipped_complete")
    return {k: r[k] for k in ("items", "totals", "manifest_items", "manifest_fingerprint")}
merged, one = comparable(sys.argv[1]), comparable(sys.argv[2])
assert merged == one, (merged, one)
print("merged report after requeueing task 1 equals the single run:", merged["totals"])
PY
for id in wave calm storm rain dark sun; do
  cmp "out2/merged/$id/timing.json" "one/$id/timing.json"
  ! compgen -G "out2/shard-*/$id/.staging-*" >/dev/null || { echo "staging left in $id"; exit 1; }
done
echo "requeue case: $((SECONDS - requeue_start)) s"
echo PASS
