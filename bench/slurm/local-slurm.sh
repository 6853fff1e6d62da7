# A one-node Slurm on localhost in a directory of its own, for trying bench/slurm/ and measuring it on one
# machine (bench/slurm/local-sweep.sh) and for its test (tests/slurm/slurm_sweep_test.sh). Sourced, not
# run. Needs root and Debian's slurm-wlm and munge; starts munged (a key made here), slurmctld and slurmd
# with everything — key, state, spool, logs, pid files, two free loopback ports — under DIR, leaving the
# machine's own munge and Slurm configuration alone. Every directory above DIR must be searchable by all
# (munged refuses a socket that some user cannot reach).
#
#   local_slurm_start DIR   # exports SLURM_CONF; returns 1, saying why, when the daemons do not start
#   env "$LOCAL_SLURM_MARKER" sbatch ...   # (what the jobs carry, so that local_slurm_stop finds them)
#   local_slurm_stop        # cancels the jobs, stops the daemons, kills whatever carries the marker
#
# proctrack/linuxproc and task/none: no cgroups needed; cons_tres with CR_CPU: one task per CPU.
# KillWait=5: a requeued or cancelled task is killed within seconds. MinJobAge=86400: finished jobs stay
# visible to scontrol (there is no accounting database) for a day, as long as a measured sweep may last.

LOCAL_SLURM_DIR="" LOCAL_SLURM_MARKER="" LOCAL_SLURM_PIDS=()

local_slurm_start() {
  local dir="$1" tool ports ctld_port slurmd_port
  if [ "$(id -u)" -ne 0 ]; then
    echo "local-slurm: slurmctld, slurmd and munged are started as root, and this is uid $(id -u)" >&2
    return 1
  fi
  local missing=()
  for tool in munged mungekey munge slurmctld slurmd sbatch squeue scontrol scancel sinfo python3; do
    command -v "$tool" > /dev/null || missing+=("$tool")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "local-slurm: ${missing[*]} not installed (Debian's slurm-wlm and munge: bash scripts/install-deps.sh)" >&2
    return 1
  fi
  mkdir -p "$dir"
  LOCAL_SLURM_DIR="$(cd "$dir" && pwd)"
  dir="$LOCAL_SLURM_DIR"
  chmod 755 "$dir"
  # Every process of this cluster carries this variable (the daemons, the job steps they fork, and the
  # jobs submitted with it), so that local_slurm_stop finds exactly those.
  LOCAL_SLURM_MARKER="CERTNAV_LOCAL_SLURM=$dir"
  export SLURM_CONF="$dir/slurm.conf"

  mkdir -p "$dir/munge"
  chmod 755 "$dir/munge"
  mungekey --create --force --keyfile="$dir/munge/munge.key" || return 1
  env "$LOCAL_SLURM_MARKER" munged --foreground --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    > "$dir/munged.out" 2>&1 &
  LOCAL_SLURM_PIDS=($!)
  local _
  for _ in $(seq 1 50); do
    munge -S "$dir/munge/socket" -n > /dev/null 2>&1 && break
    kill -0 "${LOCAL_SLURM_PIDS[0]}" 2> /dev/null || break
    sleep 0.1
  done
  if ! munge -S "$dir/munge/socket" -n > /dev/null 2>&1; then
    tail -n 5 "$dir/munged.out" >&2
    echo "local-slurm: munged did not start" >&2
    return 1
  fi

  ports="$(python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks: s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))')"
  read -r ctld_port slurmd_port <<< "$ports"
  mkdir -p "$dir/state" "$dir/spool"
  cat > "$SLURM_CONF" << EOF
ClusterName=certnav-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=5
MinJobAge=86400
NodeName=certnav-node NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=certnav-node Default=YES MaxTime=INFINITE State=UP
EOF
  env "$LOCAL_SLURM_MARKER" slurmctld -D -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  env "$LOCAL_SLURM_MARKER" slurmd -D -f "$SLURM_CONF" -N certnav-node > "$dir/slurmd.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  local pid
  for _ in $(seq 1 150); do  # the node idle within 30 s
    for pid in "${LOCAL_SLURM_PIDS[@]}"; do
      if ! kill -0 "$pid" 2> /dev/null; then
        tail -n 5 "$dir/slurmctld.out" "$dir/slurmd.out" >&2
        echo "local-slurm: a daemon exited at start (ports $ctld_port, $slurmd_port)" >&2
        return 1
      fi
    done
    if [ "$(sinfo -h -n certnav-node -o %T 2> /dev/null)" = "idle" ]; then
      echo "local-slurm: slurmctld on 127.0.0.1:$ctld_port, slurmd on :$slurmd_port, one node of $(nproc) CPUs" >&2
      return 0
    fi
    sleep 0.2
  done
  tail -n 5 "$dir/slurmctld.out" "$dir/slurmd.out" >&2
  echo "local-slurm: the node did not come up in 30 s (ports $ctld_port, $slurmd_port)" >&2
  return 1
}

local_slurm_stop() {
  [ -n "$LOCAL_SLURM_DIR" ] || return 0
  local pid proc _
  # (the jobs of this private cluster are all the caller's)
  if [ ${#LOCAL_SLURM_PIDS[@]} -ge 2 ] && kill -0 "${LOCAL_SLURM_PIDS[1]}" 2> /dev/null; then
    scancel --user="$(id -un)" 2> /dev/null || true
    for _ in $(seq 1 100); do  # until the job steps are gone (at most 20 s)
      [ -n "$(squeue -h -o %i 2> /dev/null)" ] || break  # (squeue lists unfinished jobs only)
      sleep 0.2
    done
  fi
  # slurmd, slurmctld, munged: the reverse of their start
  for ((k = ${#LOCAL_SLURM_PIDS[@]} - 1; k >= 0; --k)); do
    pid="${LOCAL_SLURM_PIDS[k]}"
    kill "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
  LOCAL_SLURM_PIDS=()
  # Whatever outlived its daemon (a job step slurmd left, a job's processes): by the marker, one by one.
  for proc in /proc/[0-9]*; do
    if { tr '\0' '\n' < "$proc/environ"; } 2> /dev/null | grep -qxF "$LOCAL_SLURM_MARKER"; then
      kill -KILL "${proc#/proc/}" 2> /dev/null || true
    fi
  done
  LOCAL_SLURM_DIR=""
}

# local_slurm_field JOB NAME: NAME's value in `scontrol show job JOB` (JobState, Reason, Restarts, ...;
# for a task, JOB is ARRAYID_K), empty when the job is unknown.
local_slurm_field() {
  scontrol -o show job "$1" 2> /dev/null | head -n 1 | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}

# local_slurm_wait JOB SECONDS: returns 0 once JOB is COMPLETED; 1, saying why, when it ended otherwise,
# its dependency can never be met (a shard failed), or SECONDS passed.
local_slurm_wait() {
  local job="$1" deadline=$(($(date +%s) + $2)) state
  while [ "$(date +%s)" -le "$deadline" ]; do
    state="$(local_slurm_field "$job" JobState)"
    case "$state" in
      COMPLETED) return 0 ;;
      PENDING | RUNNING | CONFIGURING | COMPLETING | REQUEUED) ;;
      *)
        echo "local-slurm: job $job ended $state ($(local_slurm_field "$job" Reason))" >&2
        return 1
        ;;
    esac
    if [ "$(local_slurm_field "$job" Reason)" = "DependencyNeverSatisfied" ]; then
      echo "local-slurm: job $job will never start: a job it depends on failed" >&2
      return 1
    fi
    sleep 0.2
  done
  echo "local-slurm: job $job is still $(local_slurm_field "$job" JobState) after $2 s" >&2
  return 1
}
