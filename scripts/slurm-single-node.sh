#!/usr/bin/env bash
# A private single-node Slurm (slurmctld + slurmd on this machine) for the ignored test
# harness/tests/sweep_slurm.rs, which submits docs/sweeps/slurm-array.sh as a real array.
#
#   scripts/slurm-single-node.sh start [DIR]   # install if missing, configure, start, wait for idle
#   eval "$(scripts/slurm-single-node.sh env [DIR])"
#   cargo test -p slung-harness --test sweep_slurm -- --ignored
#   scripts/slurm-single-node.sh stop [DIR]    # stop the daemons this script started
#
# DIR (else $SLURM_TEST_DIR, else /tmp/slung-slurm) holds everything: slurm.conf, the munge
# key and socket, state, spool, logs and pid files. Nothing under /etc is configured and no
# system service is started, so it does not disturb a Slurm or munge already on the machine
# (the ports are Slurm's defaults, 6817/6818, unless SLURMCTLD_PORT/SLURMD_PORT are set).
#
# Debian 12's slurm-wlm is 22.05, whose only authentication is munge (auth/slurm, which
# needs no munged, came with 23.11), so a private munged runs too.
# Needs root: to install, and because slurmd runs jobs as their submitting user.
set -euo pipefail

cmd=${1:-}
dir=${2:-${SLURM_TEST_DIR:-/tmp/slung-slurm}}
conf=$dir/slurm.conf
node=$(hostname -s)
ctld_port=${SLURMCTLD_PORT:-6817}
slurmd_port=${SLURMD_PORT:-6818}
timeout=${SLURM_START_TIMEOUT:-60}

say() { echo "slurm-single-node: $*" >&2; }
die() { say "$*"; exit 1; }

install_if_missing() {
    local missing=
    for b in sbatch sinfo scontrol slurmctld slurmd munged mungekey; do
        command -v "$b" >/dev/null 2>&1 || missing="$missing $b"
    done
    [ -z "$missing" ] && return
    [ "$(id -u)" -eq 0 ] || die "missing:$missing; run as root to install slurm-wlm and munge"
    command -v apt-get >/dev/null 2>&1 || die "missing:$missing and no apt-get to install them"
    say "missing:$missing; installing slurm-wlm and munge with apt-get"
    apt-get update
    # --no-install-recommends: the recommends are docs and mail tools a test does not need.
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
}

# The node's memory in MB, a little under MemTotal: slurmd drains a node whose configured
# RealMemory is more than it finds, and what it finds can be a few MB under /proc's figure.
real_memory() {
    awk '/^MemTotal:/ { printf "%d\n", $2 / 1024 * 0.95 }' /proc/meminfo
}

write_config() {
    mkdir -p "$dir"/{state,spool,log,run,munge}
    # munged wants its key private and its socket's directory open to all (clients of
    # any user connect), so the key is in munge/ (0700) and the socket in run/ (0755).
    chmod 700 "$dir/munge"
    chmod 755 "$dir/run"
    if [ ! -s "$dir/munge/munge.key" ]; then
        mungekey --create --keyfile="$dir/munge/munge.key"
    fi
    chmod 600 "$dir/munge/munge.key"
    cat >"$conf" <<EOF
# Written by scripts/slurm-single-node.sh: a private single-node Slurm for tests.
ClusterName=slung-test
# The controller and the only node are this machine. NodeAddr pins the node to loopback so
# name resolution of the host name (often odd in containers) does not matter.
SlurmctldHost=$node
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$(real_memory) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
# Root runs the daemons (the script is run as root); no slurm system user is needed.
SlurmUser=root
SlurmdUser=root
# Munge, through the private munged's socket (also used for the job credentials).
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/run/munge.socket
# No cgroups: proctrack/linuxproc follows a job's processes through /proc, task/none binds
# nothing, so the node needs no cgroup.conf or cgroup mounts (often missing in containers).
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# cons_tres schedules CPUs, so two tasks of an array can share the node.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# No slurmdbd: no accounting storage and no per-job accounting gathering.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
# A node that was DOWN (e.g. a previous run stopped uncleanly) returns to service when its
# slurmd registers with a valid configuration, instead of waiting for an administrator.
ReturnToService=2
# Everything the daemons write stays in the state directory.
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldDebug=info
SlurmdDebug=info
# No mail program is installed; jobs never ask for mail.
MailProg=/bin/true
EOF
}

# The pid in FILE if that process is alive.
live_pid() {
    local f=$1 pid
    [ -s "$f" ] || return 1
    pid=$(cat "$f")
    kill -0 "$pid" 2>/dev/null || return 1
    echo "$pid"
}

logs() {
    for f in "$dir"/log/*.log; do
        [ -f "$f" ] || continue
        echo "----- $f (last 40 lines)" >&2
        tail -n 40 "$f" >&2
    done
}

start() {
    install_if_missing
    write_config
    export SLURM_CONF=$conf
    if live_pid "$dir/run/munged.pid" >/dev/null; then
        say "munged already running"
    else
        munged --socket="$dir/run/munge.socket" --key-file="$dir/munge/munge.key" \
            --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
            --seed-file="$dir/munge/munged.seed"
    fi
    if live_pid "$dir/run/slurmctld.pid" >/dev/null; then
        say "slurmctld already running"
    else
        # -c: a clean start, ignoring any saved jobs and node state of an earlier run.
        slurmctld -f "$conf" -c
    fi
    if live_pid "$dir/run/slurmd.pid" >/dev/null; then
        say "slurmd already running"
    else
        slurmd -f "$conf"
    fi
    local t=0 state=
    while [ "$t" -lt "$timeout" ]; do
        state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
        case $state in
        idle | mix | alloc) say "node $node is $state (after ${t} s); $(sinfo -V)"; return ;;
        esac
        sleep 1
        t=$((t + 1))
    done
    say "node $node is not idle after $timeout s (sinfo: '${state}')"
    sinfo -N -l >&2 || true
    logs
    exit 1
}

stop() {
    local d pid
    for d in slurmd slurmctld munged; do
        if pid=$(live_pid "$dir/run/$d.pid"); then
            kill "$pid"
            for _ in $(seq 1 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
            if kill -0 "$pid" 2>/dev/null; then
                say "$d ($pid) did not stop on SIGTERM; SIGKILL"
                kill -9 "$pid"
            fi
            say "stopped $d ($pid)"
        fi
        rm -f "$dir/run/$d.pid"
    done
}

case $cmd in
start) start ;;
stop) stop ;;
env) echo "export SLURM_CONF=$conf" ;;
*) die "usage: $0 start|stop|env [STATE_DIR]  (default \$SLURM_TEST_DIR or /tmp/slung-slurm)" ;;
esac
