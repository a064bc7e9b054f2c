#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for testing `cvarl sweep
# --engine slurm` (docs/sweeps.md): Debian 12's slurm-wlm and munge, a munge
# key, munged, slurmctld and slurmd started directly (no systemd), a minimal
# slurm.conf with this host's name, CPUs and memory (`slurmd -C`), no
# accounting. Everything lives in $CVARL_SLURM_DIR (default /tmp/cvarl-slurm);
# `down` stops exactly what `up` started, by its pidfiles. Needs root.
#   bash scripts/slurm-local.sh up      # then: export SLURM_CONF=/tmp/cvarl-slurm/slurm.conf
#   bash scripts/slurm-local.sh down
set -euo pipefail
state=${CVARL_SLURM_DIR:-/tmp/cvarl-slurm}
conf=$state/slurm.conf

die() { echo "slurm-local: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || die "needs root (it installs packages and starts the daemons)"

install_packages() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "slurm-local: installing ${missing[*]}" >&2
  # No service may start itself during the install: `up` starts what it needs.
  local policy=""
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    policy=/usr/sbin/policy-rc.d
    printf '#!/bin/sh\nexit 101\n' >"$policy"
    chmod +x "$policy"
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null ||
    { apt-get update >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null; }
  [ -z "$policy" ] || rm -f "$policy"
}

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

write_conf() {
  local node host
  node=$(slurmd -C | head -1)
  host=$(hostname -s)
  mkdir -p "$state/slurmctld" "$state/slurmd"
  cat >"$conf.tmp" <<EOF
# Written by scripts/slurm-local.sh: one node, no accounting, no cgroups.
ClusterName=cvarl-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/slurmctld
SlurmdSpoolDir=$state/slurmd
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
ReturnToService=2
KillWait=5
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.tmp" "$conf"
}

up() {
  install_packages
  mkdir -p "$state"
  # munge: a key when there is none, munged unless one is running already.
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /run/munge /var/lib/munge /var/log/munge
  if alive "$state/munged.pid" || pgrep -x munged >/dev/null; then
    echo "slurm-local: munged already running" >&2
  else
    runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/cvarl-munged.pid
    for _ in $(seq 50); do [ -s /run/munge/cvarl-munged.pid ] && break; sleep 0.1; done
    cp /run/munge/cvarl-munged.pid "$state/munged.pid"
  fi
  write_conf
  # Clients (sbatch, squeue) find the config at the default path too, when
  # this machine has none of its own.
  if [ ! -e /etc/slurm/slurm.conf ]; then
    mkdir -p /etc/slurm
    ln -s "$conf" /etc/slurm/slurm.conf
    touch "$state/linked-conf"
  fi
  export SLURM_CONF=$conf
  alive "$state/slurmctld.pid" || slurmctld -f "$conf"
  alive "$state/slurmd.pid" || slurmd -f "$conf"
  # The node comes up idle within a few seconds.
  for _ in $(seq 100); do
    st=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
    case "$st" in idle* | mixed* | allocated*) echo "slurm-local: up (node $(hostname -s) $st; SLURM_CONF=$conf)" >&2; return 0 ;; esac
    sleep 0.2
  done
  die "the node did not come up (sinfo: '${st:-nothing}'); see $state/slurmctld.log and $state/slurmd.log"
}

stop_pidfile() {
  local f=$1 name=$2
  alive "$f" || { rm -f "$f"; return 0; }
  local pid
  pid=$(cat "$f")
  kill "$pid"
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
  rm -f "$f"
  echo "slurm-local: stopped $name ($pid)" >&2
}

down() {
  # Jobs still on this private cluster go first (their steps are slurmd's children).
  if alive "$state/slurmctld.pid"; then
    SLURM_CONF=$conf squeue -h -o %A 2>/dev/null | sort -u | xargs -r env SLURM_CONF="$conf" scancel 2>/dev/null || true
    sleep 1
  fi
  stop_pidfile "$state/slurmd.pid" slurmd
  stop_pidfile "$state/slurmctld.pid" slurmctld
  stop_pidfile "$state/munged.pid" munged
  if [ -f "$state/linked-conf" ]; then
    [ -L /etc/slurm/slurm.conf ] && rm -f /etc/slurm/slurm.conf
    rm -f "$state/linked-conf"
  fi
  echo "slurm-local: down" >&2
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  *) echo "usage: bash scripts/slurm-local.sh up|down" >&2; exit 2 ;;
esac
