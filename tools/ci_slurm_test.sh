#!/bin/sh
# CI: the farm recipe of README on a real Slurm. Installs Debian's slurm-wlm
# and munge, starts munged, slurmctld and slurmd on this machine with a
# one-node configuration written to a temporary directory, submits
# tools/slurm_submit.sh's job array of 4 renders (CPU renderer, 128x128, 4 spp
# each, seeds 100..103) and its merge job (--dependency=afterok), waits for
# them (bounded), and checks with hairvk_farm_check that the merge agrees
# with single renders of the same 16 spp and that the parts are independent
# (exact sign tests, family-wise false-alarm rate 1e-4; tests/farm_check.cpp).
# The daemons are stopped at the end, pass or fail. Needs root (apt-get, the
# daemons) and a built build/ (BUILD_DIR).
#   tools/ci_slurm_test.sh [BUILD_DIR]
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
build=$(cd "${1:-build}" && pwd)
hairvk="$build/hairvk"
check="$build/tests/hairvk_farm_check"
[ -x "$hairvk" ] && [ -x "$check" ] || { echo "ci_slurm_test: build $build (hairvk, tests/hairvk_farm_check) first" >&2; exit 2; }

export DEBIAN_FRONTEND=noninteractive
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge
fi

# Everything the daemons use lives here; mode 700 keeps munge's key private.
work=$(mktemp -d /tmp/hairvk-slurm-XXXXXX)
chmod 755 "$work"
pids=""
stop_daemons() {
  status=$?
  for pid in $pids; do kill "$pid" 2>/dev/null || true; done
  for pid in $pids; do wait "$pid" 2>/dev/null || true; done
  if [ "$status" -ne 0 ]; then
    for log in "$work"/*.log "$work"/out/*.log; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 30 "$log"; }
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap stop_daemons EXIT
trap 'exit 1' INT TERM

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  limit=$1
  shift
  waited=0
  until "$@"; do
    waited=$((waited + 1))
    [ "$waited" -le "$limit" ] || { echo "ci_slurm_test: timed out after $limit s waiting for: $*" >&2; return 1; }
    sleep 1
  done
}

mkdir -m 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
# --force: root runs it, and /tmp is writable by all.
munged --foreground --force --socket="$socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" --log-file="$work/munged.log" \
  >"$work/munged.log" 2>&1 &
pids="$pids $!"
wait_for 20 sh -c "munge -S '$socket' -n 2>/dev/null | unmunge -S '$socket' >/dev/null 2>&1"

node=$(hostname -s)
mkdir "$work/state" "$work/spool" "$work/out"
cat >"$work/slurm.conf" <<EOF
ClusterName=hairvk-ci
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
MailProg=/bin/true
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=20 State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -c >"$work/slurmctld.log" 2>&1 &
pids="$pids $!"
slurmd -D >"$work/slurmd.log" 2>&1 &
pids="$pids $!"
wait_for 60 sh -c 'sinfo -h -o %T 2>/dev/null | grep -qx idle'

# The farm: 4 tasks of 4 spp; each task's hairvk runs on its 1 CPU.
scene="$root/scenes/furball.json"
out="$work/out"
ids=$(HAIRVK="$hairvk" SLURM_SUBMIT_OPTIONS="--time=5" tools/slurm_submit.sh 4 4 100 "$scene" "$out" --res 128x128 --threads 1)
array=${ids% *}
merge=${ids#* }
echo "ci_slurm_test: submitted array job $array and merge job $merge"
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
merge_done() { case $(job_state "$merge") in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) return 0 ;; esac; return 1; }
wait_for 300 merge_done
state=$(job_state "$merge")
[ "$state" = COMPLETED ] || { echo "ci_slurm_test: the merge job ended $state" >&2; exit 1; }
for task in 0 1 2 3; do
  [ -f "$out/part_$task.exr" ] || { echo "ci_slurm_test: task $task wrote no part" >&2; exit 1; }
done

# Two independent renders of the same total spp, seeds far from the parts'.
"$hairvk" render "$scene" --res 128x128 --spp 16 --seed 1000 -o "$out/reference_a.exr" 2>/dev/null
"$hairvk" render "$scene" --res 128x128 --spp 16 --seed 2000 -o "$out/reference_b.exr" 2>/dev/null
"$check" "$out/merged.exr" "$out/reference_a.exr" "$out/reference_b.exr" \
  "$out/part_0.exr" "$out/part_1.exr" "$out/part_2.exr" "$out/part_3.exr"
echo "ci_slurm_test: passed"
