#!/usr/bin/env bash
# `semireg batch --slurm` on a one-node Slurm cluster started here (docs/batch.md): munged,
# slurmctld and slurmd from Debian's munge and slurm-wlm, run as the current user with a
# generated key, slurm.conf, free ports and every state/log/pid file in a temporary folder. A
# dozen catalog meshes go through a job array (2 inputs per task) and its dependent merge job;
# the merged summary and the .smr files must match a local batch of the same inputs. The cluster
# is stopped on every exit (trap).
# Usage: slurm_batch_test.sh SEMIREG_BINARY MESH_DIR
#   SLURM_ROOT=DIR: use munge and Slurm unpacked with `dpkg -x` into DIR instead of the installed
#   packages (a machine where they are not installed system-wide; docs/batch.md says how).
set -u
semireg="$(readlink -f "${1:?semireg binary}")"
meshes="$(cd "${2:?mesh dir}" && pwd)"
ctld=slurmctld slurmd=slurmd stepd_option=() plugin_dir=""
if [ -n "${SLURM_ROOT:-}" ]; then
  r="$(cd "$SLURM_ROOT" && pwd)"
  export PATH="$r/usr/bin:$r/usr/sbin:$PATH"
  export LD_LIBRARY_PATH="$r/usr/lib/x86_64-linux-gnu:$r/usr/lib/x86_64-linux-gnu/slurm-wlm${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  ctld=slurmctld-wlm slurmd=slurmd-wlm stepd_option=(-d "$r/usr/sbin/slurmstepd-wlm")
  plugin_dir="PluginDir=$r/usr/lib/x86_64-linux-gnu/slurm-wlm"
fi
for tool in munged $ctld $slurmd sbatch squeue sinfo; do
  command -v "$tool" > /dev/null || { echo "slurm_test: SKIPPED: $tool not found: install slurm-wlm and munge (scripts/setup.sh) or set SLURM_ROOT" >&2; exit 77; }
done
tmp="$(mktemp -d /tmp/semireg-slurm.XXXXXX)"
chmod 700 "$tmp"
started=$(date +%s)
stop_cluster() {
  for f in slurmd slurmctld munged; do
    [ -f "$tmp/$f.pid" ] && kill "$(cat "$tmp/$f.pid")" 2> /dev/null
  done
  sleep 1
  for f in slurmd slurmctld munged; do
    [ -f "$tmp/$f.pid" ] && kill -KILL "$(cat "$tmp/$f.pid")" 2> /dev/null
  done
  if [ "${KEEP_SLURM_TMP:-0}" = 1 ]; then echo "slurm_test: kept $tmp" >&2; else rm -rf "$tmp"; fi
}
trap stop_cluster EXIT
die() {
  echo "slurm_test: $*" >&2
  for log in slurmctld slurmd munged; do [ -f "$tmp/$log.log" ] && tail -n 15 "$tmp/$log.log" >&2; done
  exit 1
}

# --- munge: its own key and socket (no /etc/munge, no system service)
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none && chmod 400 "$tmp/munge.key"
mkdir -m 700 "$tmp/munge"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" ||
  die "munged did not start"

# --- slurm.conf: this host as controller and only node, the current user as SlurmUser
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host="$(hostname -s)"
user="$(id -un)"
cpus="$(nproc)"
mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" << CONF
ClusterName=semiregtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
$plugin_dir
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
$ctld -f "$SLURM_CONF" || die "slurmctld did not start"
$slurmd -f "$SLURM_CONF" "${stepd_option[@]}" || die "slurmd did not start"
for _ in $(seq 60); do
  [ "$(sinfo -h -o %T 2> /dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %T 2> /dev/null)" = idle ] || die "the node did not become idle: $(sinfo 2>&1)"
echo "slurm_test: cluster up in $(($(date +%s) - started)) s"

# --- the same dozen meshes through Slurm and locally
inputs=()
for n in 3torus P beam blob cactus corner cross cube-meshed cylinder eight geosphere pipe; do
  inputs+=("$meshes/$n.off")
done
"$semireg" -q --threads 1 batch "${inputs[@]}" -o "$tmp/slurm_out" --slurm --per-task 2 --levels 3 \
  > "$tmp/submit.txt" 2>&1 || die "submission failed: $(cat "$tmp/submit.txt")"
cat "$tmp/submit.txt"
merge_job="$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' "$tmp/submit.txt")"
[ -n "$merge_job" ] || die "no merge job id in: $(cat "$tmp/submit.txt")"
"$semireg" -q batch "${inputs[@]}" -o "$tmp/local_out" --jobs 2 --levels 3 || die "the local batch failed"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h)" ] || die "jobs still queued after 300 s: $(squeue)"
[ -f "$tmp/slurm_out/summary.json" ] || die "no merged summary; merge log: $(cat "$tmp/slurm_out/batch/slurm/merge.log" 2>&1)"

python3 - "$tmp/slurm_out/summary.json" "$tmp/local_out/summary.json" << 'PY' || die "the summaries differ"
import json, sys
cluster, local = (json.load(open(p))["rows"] for p in sys.argv[1:3])
keys = ("name", "input", "status", "faces", "base_faces", "levels", "rms_error_percent", "hausdorff_percent")
pick = lambda rows: [tuple(r[k] for k in keys) for r in rows]
bad = [(a, b) for a, b in zip(pick(cluster), pick(local)) if a != b]
print(f"slurm_test: {len(cluster)} merged rows, {len(local)} local rows, "
      f"{sum(r['status'] == 'ok' for r in cluster)} ok, {len(bad)} differ")
sys.exit(0 if len(cluster) == len(local) == 12 and not bad and all(r["status"] == "ok" for r in cluster) else 1)
PY
for f in "$tmp"/local_out/*.smr; do
  cmp -s "$f" "$tmp/slurm_out/$(basename "$f")" || die "$(basename "$f") differs between Slurm and the local batch"
done
tasks="$(ls "$tmp"/slurm_out/batch/slurm/summary_task_*.json | wc -l)"
[ "$tasks" = 6 ] || die "$tasks task summaries, not 6"
echo "slurm_test: passed in $(($(date +%s) - started)) s"
