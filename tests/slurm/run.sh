#!/usr/bin/env bash
# A sweep under a real SLURM on this machine (issue 15).
#
# Installs Debian's slurm-wlm and munge when they are missing (root, apt-get), starts
# a private munged, slurmctld and slurmd on 127.0.0.1 (own key, socket, ports,
# slurm.conf and state in a temporary folder; /etc is not touched), then:
#   1. runs tests/slurm/study.yaml in one local process (the reference);
#   2. `iksph slurm --tasks 3 --submit`: a 3-task array and its afterok merge job;
#      waits for both and checks that the merged folder equals the reference apart
#      from wall_seconds (tests/all/slurm.rs, cluster_folder_equals_local_folder);
#   3. resume: submits again into a new folder, cancels task 1 after its first run
#      (as a time limit would),
#      checks that SLURM cancels the merge job, resubmits the same command and
#      checks that only the missing runs ran, the finished parts were not rewritten,
#      and the merged folder equals the reference.
# Every daemon it started is stopped by pid, and the folder removed, also on failure
# (IKSPH_SLURM_KEEP=1 keeps the folder). Only 127.0.0.1 is ever contacted.
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
STUDY=$ROOT/tests/slurm/study.yaml
TASKS=3
WAIT=${IKSPH_SLURM_WAIT:-300} # seconds one submission may take
START=$SECONDS
T="" POLICY_RC="" CHECKS=0
DAEMON_PIDS=() DAEMON_NAMES=()

say() { printf '[slurm %3ds] %s\n' $((SECONDS - START)) "$*"; }
fail() {
    printf '[slurm %3ds] FAIL: %s\n' $((SECONDS - START)) "$*" >&2
    exit 1
}
pass() {
    CHECKS=$((CHECKS + 1))
    say "ok: $*"
}

# Processes of our jobs and daemons: their working folder is inside $T (daemons start
# there, jobs are submitted from there).
job_pids() {
    local p
    for p in /proc/[0-9]*; do
        [[ $(readlink "$p/cwd" 2>/dev/null) == "$T"* ]] && echo "${p#/proc/}"
    done
}

stop_pid() { # name pid
    kill -TERM "$2" 2>/dev/null || return 0
    for _ in $(seq 50); do kill -0 "$2" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$2" 2>/dev/null; then
        say "$1 (pid $2) ignored SIGTERM: SIGKILL"
        kill -KILL "$2" 2>/dev/null || true
    fi
    wait "$2" 2>/dev/null || true
}

cleanup() {
    local rc=$? i
    set +e
    trap - EXIT INT TERM
    if ((rc != 0)) && [[ -n $T && -d $T ]]; then
        echo "---- logs (exit $rc)" >&2
        for f in "$T"/log/*.log "$T"/*/slurm/logs/*.out; do
            [[ -f $f ]] && { echo "== $f" >&2; tail -n 25 "$f" >&2; }
        done
    fi
    if ((${#DAEMON_PIDS[@]})) && [[ -f $T/slurm.conf ]]; then
        local jobs
        jobs=$(squeue -h -o %i 2>/dev/null | tr '\n' ' ')
        if [[ -n ${jobs// /} ]]; then
            say "cancelling jobs left in the queue: $jobs"
            scancel $jobs 2>/dev/null
            for _ in $(seq 100); do [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break; sleep 0.2; done
        fi
    fi
    for ((i = ${#DAEMON_PIDS[@]} - 1; i >= 0; i--)); do
        stop_pid "${DAEMON_NAMES[i]}" "${DAEMON_PIDS[i]}"
    done
    if [[ -n $T ]]; then
        for p in $(job_pids); do
            say "stopping leftover job process $p: $(tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null)"
            stop_pid job "$p"
        done
    fi
    ((${#DAEMON_PIDS[@]})) && say "stopped ${DAEMON_NAMES[*]} (pids ${DAEMON_PIDS[*]})"
    [[ -n $POLICY_RC ]] && rm -f /usr/sbin/policy-rc.d
    if [[ -n $T ]]; then
        if [[ ${IKSPH_SLURM_KEEP:-0} == 1 ]]; then say "kept $T"; else rm -rf "$T"; fi
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- SLURM and munge, from Debian's packages when missing. (No SLURM client runs
# before SLURM_CONF names our slurm.conf: without one it would look its controller
# up in DNS.)
version() { dpkg-query -W -f '${Version}' "$1" 2>/dev/null || echo '(not from a package)'; }
missing=()
command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null ||
    missing+=(slurm-wlm)
command -v munged >/dev/null || missing+=(munge)
if ((${#missing[@]})); then
    [[ $(id -u) == 0 ]] || fail "${missing[*]} not installed, and only root can install them (apt-get install ${missing[*]})"
    say "installing ${missing[*]} (apt-get)"
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        # Packages must not start the system's own munge or slurm services.
        POLICY_RC=1
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
    fi
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        -o DPkg::Lock::Timeout=300 "${missing[@]}" >/tmp/iksph-slurm-apt.log 2>&1 ||
        { tail -n 30 /tmp/iksph-slurm-apt.log >&2; fail "apt-get install ${missing[*]}"; }
    [[ -n $POLICY_RC ]] && rm -f /usr/sbin/policy-rc.d && POLICY_RC=""
    say "installed slurm-wlm $(version slurm-wlm), munge $(version munge)"
else
    say "already installed: slurm-wlm $(version slurm-wlm), munge $(version munge)"
fi

# ---- iksph and the comparison test, built before any daemon starts
say "building iksph and the comparison test (cargo, release)"
cd "$ROOT"
cargo build --release --quiet --bin iksph
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/iksph
[[ -x $BIN ]] || fail "$BIN was not built"
# The test binary itself, so that comparing needs no further cargo call.
COMPARE=$(cargo test --release --quiet --test all --no-run --message-format=json |
    grep '"name":"all"' | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
[[ -x $COMPARE ]] || fail "the comparison test (tests/all/slurm.rs) was not built"

# ---- private munged, slurmctld, slurmd on 127.0.0.1
T=$(mktemp -d /tmp/iksph-slurm.XXXXXX)
chmod 755 "$T" # munged wants every folder above its socket searchable by all
mkdir -p "$T/munge-key" "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 700 "$T/munge-key"
head -c 1024 /dev/urandom >"$T/munge-key/munge.key"
chmod 400 "$T/munge-key/munge.key"

start() { # name command...: a daemon in the foreground of a background job, in $T
    local name=$1
    shift
    (cd "$T" && exec "$@") >"$T/log/$name.out" 2>&1 &
    DAEMON_PIDS+=($!)
    DAEMON_NAMES+=("$name")
}
until_true() { # seconds what command...
    local deadline=$((SECONDS + $1)) what=$2
    shift 2
    until "$@" >/dev/null 2>&1; do
        ((SECONDS < deadline)) || fail "$what: not within the bound"
        sleep 0.2
    done
}
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
free_port() {
    local p
    for p in $(shuf -i 20000-40000 -n 100); do
        [[ $p != "${1:-}" ]] && port_free "$p" && { echo "$p"; return; }
    done
    fail "no free port on 127.0.0.1"
}

start munged munged -F --key-file="$T/munge-key/munge.key" --socket="$T/munge/munge.sock" \
    --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" --log-file="$T/log/munged.log"
until_true 20 "munged socket" test -S "$T/munge/munge.sock"

CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port "$CTLD_PORT")
HOST=$(hostname -s)
# The node as slurmd sees it: real CPUs, sockets, cores, threads and memory.
NODE=$(slurmd -C | head -n 1)
[[ $NODE == NodeName=* ]] || fail "slurmd -C: $NODE"
export SLURM_CONF=$T/slurm.conf
cat >"$SLURM_CONF" <<EOF
# Written by tests/slurm/run.sh: a one-node cluster on 127.0.0.1.
ClusterName=iksph-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
# No cgroup plugins: processes are tracked through /proc, tasks are not bound.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
MinJobAge=3600
$NODE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
say "node: $NODE; slurmctld on 127.0.0.1:$CTLD_PORT, slurmd on :$SLURMD_PORT"
start slurmctld slurmctld -D -i
until_true 30 "slurmctld answers" scontrol ping
start slurmd slurmd -D
node_idle() { [[ $(sinfo -h -o %T) == idle ]]; }
until_true 60 "node idle" node_idle
say "cluster up ($(sinfo -h -o '%P %T %c CPUs %m MB'))"

# ---- helpers for jobs
submit() { # out: iksph slurm ... --submit; sets A (array job) and M (merge job)
    (cd "$T" && "$BIN" slurm "$STUDY" --tasks "$TASKS" --time 0:10:00 --partition test --out "$1" --submit) |
        tee "$T/submit.txt"
    A=$(sed -n 's/^array job \([0-9]*\):.*/\1/p' "$T/submit.txt")
    M=$(sed -n 's/^merge job \([0-9]*\):.*/\1/p' "$T/submit.txt")
    [[ -n $A && -n $M ]] || fail "iksph slurm --submit printed no job ids"
}
queued() { [[ -z $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; }
wait_done() { # job ids, comma-separated
    until_true "$WAIT" "jobs $1 finished" queued "$1"
}
states() { squeue --states=all -h -j "$1" -o '%i %T %r' | sort; }
expect_states() { # job, wanted "id STATE" lines
    local got want
    got=$(squeue --states=all -h -j "$1" -o '%i %T' | sort)
    want=$(sort <<<"$2")
    [[ $got == "$want" ]] || fail "job $1: states
$got
wanted
$want"
}
compare() { # folder: equal to $T/local apart from wall_seconds (tests/all/slurm.rs)
    if IKSPH_SLURM_LOCAL=$T/local IKSPH_SLURM_CLUSTER=$1 "$COMPARE" --ignored --exact \
        slurm::cluster_folder_equals_local_folder --nocapture >"$T/compare.txt" 2>&1; then
        pass "$(grep 'runs equal' "$T/compare.txt")"
    else
        cat "$T/compare.txt" >&2
        fail "$1 differs from the local run"
    fi
}
parts() { ls "$1/runs" | grep -c '^[0-9]*\.parquet$' || true; }
ran_in_logs() { # folder array-job: runs the tasks of that job say they ran
    cat "$1/slurm/logs/$2"_*.out | sed -n 's/^ran \([0-9]*\) run(s).*/\1/p' | awk '{n += $1} END {print n + 0}'
}
identity() { (cd "$1/runs" && stat -c '%n %i %Y' [0-9]*.parquet); } # name, inode, mtime

# ---- 1. the reference: one local process, one thread
N=$("$BIN" expand "$STUDY" --format csv | tail -n +2 | wc -l)
say "local reference: $N runs of $(basename "$STUDY"), one process, one thread"
"$BIN" run "$STUDY" --out "$T/local" --threads 1 --quiet

# ---- 2. the array and its merge job
say "submit: iksph slurm $(basename "$STUDY") --tasks $TASKS --time 0:10:00 --partition test --out \$T/cluster --submit"
submit "$T/cluster"
squeue -j "$A,$M" | sed 's/^/    /'
wait_done "$A,$M"
expect_states "$A,$M" "$(printf '%s\n' "${A}_0 COMPLETED" "${A}_1 COMPLETED" "${A}_2 COMPLETED" "$M COMPLETED")"
pass "array job $A (3 tasks) and merge job $M completed"
say "task 1 log:"
sed 's/^/    /' "$T/cluster/slurm/logs/${A}_1.out"
say "merge job log:"
sed 's/^/    /' "$T/cluster/slurm/logs/merge_$M.out"
[[ $(ran_in_logs "$T/cluster" "$A") == "$N" ]] || fail "the tasks ran $(ran_in_logs "$T/cluster" "$A") runs, not $N"
pass "the tasks ran $N runs between them"
compare "$T/cluster"

# ---- 3. a task cancelled part way (as at a time limit), then the same command again
R=$T/resume
# Task 1 has the slowest runs of this study (1 and 4): scancel lands during run 4.
say "resume: submit into \$T/resume, cancel task 1 once its first run is written"
submit "$R" >/dev/null
until_true "$WAIT" "task 1's first run" test -e "$R/runs/1.parquet"
scancel "${A}_1"
wait_done "$A,$M"
say "after scancel ${A}_1:"
states "$A,$M" | sed 's/^/    /'
expect_states "$A,$M" "$(printf '%s\n' "${A}_0 COMPLETED" "${A}_1 CANCELLED" "${A}_2 COMPLETED" "$M CANCELLED")"
[[ $(squeue --states=all -h -j "$M" -o %r) == DependencyNeverSatisfied ]] || fail "merge job $M: $(states "$M")"
pass "task 1 cancelled; SLURM cancelled merge job $M (DependencyNeverSatisfied)"
"$BIN" status "$R" | sed 's/^/    /'
DONE=$(parts "$R")
MISSING=$((N - DONE))
((MISSING >= 1)) || fail "task 1 finished all its runs before scancel reached it: nothing to resume"
identity "$R" >"$T/before.txt"
say "resubmit the same command: $DONE runs done, $MISSING missing"
submit "$R"
wait_done "$A,$M"
expect_states "$A,$M" "$(printf '%s\n' "${A}_0 COMPLETED" "${A}_1 COMPLETED" "${A}_2 COMPLETED" "$M COMPLETED")"
for t in 0 1 2; do
    printf '    task %s: %s\n' "$t" "$(grep '^ran ' "$R/slurm/logs/${A}_$t.out")"
done
RAN=$(ran_in_logs "$R" "$A")
[[ $RAN == "$MISSING" ]] || fail "the resubmitted tasks ran $RAN runs; $MISSING were missing"
pass "the resubmitted tasks ran exactly the $MISSING missing run(s)"
identity "$R" | grep -F -x -f "$T/before.txt" | cmp -s - "$T/before.txt" ||
    fail "a part that was already done was written again"
pass "the $DONE finished parts were not rewritten"
compare "$R"

say "$((SECONDS - START)) s in all"
echo "slurm: $CHECKS passed, 0 failed"
