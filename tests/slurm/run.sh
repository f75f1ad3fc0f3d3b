#!/bin/bash
# A real single-node Slurm cluster on this machine, for `terrell farm`: munged, slurmctld and
# slurmd started here with their state in a temporary folder, stopped by pid when the test ends.
#   tests/slurm/run.sh TERRELL SOURCE_DIR SCENARIO     (SCENARIO: merge | requeue)
# merge:   a 4-task sample split and a 2-task frame split of a moving scene; the merged EXR (and
#          the frames) equal the single-process render.
# requeue: a 2-task tile split; task 0 is requeued mid-render (Slurm sends SIGTERM, the task
#          writes its part so far), runs again, resumes its part; the merge equals the
#          single-process render.
set -u
TERRELL=$(readlink -f "$1")
SRC=$(readlink -f "$2")
SCENARIO=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || fail "needs root (munged and slurmd run as root); run make test as root"
for b in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v $b >/dev/null || fail "$b not found: install slurm-wlm and munge (make setup-test does)"
done

DIR=$(mktemp -d /tmp/terrell-slurm.XXXXXX)
PIDS=()
cleanup() {
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
    for p in "${PIDS[@]}"; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null
    done
    rm -rf "$DIR"
}
trap cleanup EXIT

port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
HOST=$(hostname -s)
mkdir -p "$DIR/state" "$DIR/spool" "$DIR/work"
mungekey --create --keyfile="$DIR/munge.key" || fail "mungekey"
munged -F -f --key-file="$DIR/munge.key" --socket="$DIR/munge.socket" --pid-file="$DIR/munged.pid" \
    --seed-file="$DIR/munged.seed" --log-file="$DIR/munged.log" >"$DIR/munged.out" 2>&1 &
PIDS+=($!)
cat >"$DIR/slurm.conf" <<CONF
ClusterName=terrelltest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(port)
SlurmdPort=$(port)
AuthType=auth/munge
AuthInfo=socket=$DIR/munge.socket
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
KillWait=10
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$DIR/slurm.conf
for _ in $(seq 50); do [ -S "$DIR/munge.socket" ] && break; sleep 0.1; done
slurmctld -D -f "$SLURM_CONF" >"$DIR/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$DIR/slurmd.out" 2>&1 &
PIDS+=($!)
up=0
for _ in $(seq 150); do
    [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && { up=1; break; }
    sleep 0.2
done
[ $up = 1 ] || { tail -5 "$DIR"/slurmctld.log "$DIR"/slurmd.log; fail "the cluster did not come up"; }
echo "cluster up in $DIR (node $HOST)"

# Waits until the farm's output is complete and nothing of it is queued, or fails.
await() {  # OUT.exr TIMEOUT
    for _ in $(seq $(($2 * 5))); do
        if [ -z "$(squeue -h 2>/dev/null)" ]; then
            "$TERRELL" farm status "$1"
            return 0
        fi
        sleep 0.2
    done
    "$TERRELL" farm status "$1"; squeue
    fail "$1: not finished after $2 s"
}
same() {  # REFERENCE TEST: equal up to float summation order
    "$TERRELL" compare "$1" "$2" --max rgb.relmse=1e-10 --max de2000.mean=1e-4 >"$DIR/compare.txt" ||
        { cat "$DIR/compare.txt"; fail "$2 differs from the single-process render $1"; }
}

cd "$DIR/work"
SCENE=$SRC/data/scenes/terrell-cube.gltf
case $SCENARIO in
merge)
    OPTS=(--width 48 --height 27 --spp 16 --aov alpha,depth,object)
    "$TERRELL" render "$SCENE" "${OPTS[@]}" -o single.exr -q || fail "single-process render"
    "$TERRELL" farm slurm "$SCENE" "${OPTS[@]}" -o farm/cube.exr --tasks 4 --cpus-per-task 1 \
        || fail "farm slurm"
    await farm/cube.exr 120
    [ -f farm/cube.exr ] || { cat farm/cube.parts/logs/*.log; fail "no merged image"; }
    same single.exr farm/cube.exr
    grep -q "merged 4 parts" farm/cube.parts/logs/merge.log || fail "merge log: $(cat farm/cube.parts/logs/merge.log)"
    # A motion picture split by frames: each task renders its frames, the last job checks them.
    FOPTS=(--width 24 --height 14 --spp 4 --frames 4 --frame-dt 0.5)
    mkdir -p single
    "$TERRELL" render "$SCENE" "${FOPTS[@]}" -o single/f.exr -q || fail "single-process frames"
    "$TERRELL" farm slurm "$SCENE" "${FOPTS[@]}" -o frames/f.exr --tasks 2 || fail "farm slurm frames"
    await frames/f.exr 120
    for k in 0000 0001 0002 0003; do same single/f.$k.exr frames/f.$k.exr; done
    grep -q "all 4 frames" frames/f.parts/logs/merge.log || fail "frame check: $(cat frames/f.parts/logs/merge.log)"
    ;;
requeue)
    CORNELL=$SRC/tests/data/cornell.gltf
    # 512 spp: each task renders for about 3 s, long enough to be requeued mid-render after its
    # first checkpoint (at 128 spp a task took 0.7 s, and the requeue could come after it ended).
    OPTS=(--width 96 --height 72 --spp 512 --aov alpha,object)
    "$TERRELL" render "$CORNELL" "${OPTS[@]}" -o single.exr -q || fail "single-process render"
    "$TERRELL" farm slurm "$CORNELL" "${OPTS[@]}" -o farm/c.exr --tasks 2 --split tiles --checkpoint 0.2 \
        || fail "farm slurm"
    PART=farm/c.parts/parts/part-0000.exr
    for _ in $(seq 300); do [ -f $PART ] && break; sleep 0.05; done
    [ -f $PART ] || fail "task 0 wrote no checkpoint"
    TASK=$(squeue -h --array -o "%i %T" | awk '/_0 RUNNING/ {print $1}')
    [ -n "$TASK" ] || { squeue; fail "task 0 is not running"; }
    scontrol requeue "$TASK" || fail "scontrol requeue $TASK"
    # Slurm holds a requeued job for a while (BeginTime); release it now.
    for _ in $(seq 100); do
        squeue -h -j "$TASK" -o %T 2>/dev/null | grep -q PENDING && break; sleep 0.1
    done
    scontrol update JobId="$TASK" StartTime=now || fail "scontrol update $TASK"
    await farm/c.exr 180
    [ -f farm/c.exr ] || { cat farm/c.parts/logs/*.log; fail "no merged image"; }
    grep -q "resuming" farm/c.parts/logs/task-0000.log || { cat farm/c.parts/logs/task-0000.log; fail "task 0 did not resume its part"; }
    grep -q "attempt 2" farm/c.parts/logs/task-0000.log || fail "task 0 ran once"
    same single.exr farm/c.exr
    ;;
*) fail "unknown scenario $SCENARIO" ;;
esac
echo "PASS: $SCENARIO"
