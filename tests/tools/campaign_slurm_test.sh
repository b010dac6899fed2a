#!/usr/bin/env bash
# tools/campaign on a real job engine: a single-node Slurm cluster on localhost (munged,
# slurmctld and slurmd, configured in the build tree, started here and stopped on exit), a
# 20-run campaign submitted as a job array (sbatch --array), and the same campaign on GNU
# parallel: the two reports must be the same in everything but the wall clock.
#   campaign_slurm_test.sh SOURCE_DIR WORK_DIR        (as root; exit 77 = skipped otherwise)
set -euo pipefail
src="$1" work="$2"
fail() { echo "FAILED: $*" >&2; exit 1; }
[[ $(id -u) -eq 0 ]] || { echo "skipped: the single-node Slurm runs its daemons as root"; exit 77; }
for p in munged slurmctld slurmd sbatch squeue sinfo scontrol parallel; do
  command -v "$p" >/dev/null || fail "$p not installed (tools/setup installs munge, slurm-wlm, parallel)"
done
rm -rf "$work" && mkdir -p "$work"/{munge,state,spool}
work=$(realpath "$work")
chmod 700 "$work/munge"

# --- munge: a key of its own and a socket in the work folder ---------------------------------
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
munged --force --socket="$socket" --key-file="$work/munge/munge.key" \
  --log-file="$work/munge/munged.log" --pid-file="$work/munge/munged.pid" \
  --seed-file="$work/munge/munged.seed" || fail "munged: $(cat "$work/munge/munged.log")"

# --- slurm: one node (this machine, 2 CPUs) in one partition -----------------------------------
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctl_port=$(free_port) d_port=$(free_port)
node=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=airtube-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=airtube Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
stop() {
  scontrol shutdown >/dev/null 2>&1 || true
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    [[ -s "$pid_file" ]] && kill "$(cat "$pid_file")" 2>/dev/null || true
  done
  munged --stop --socket="$socket" >/dev/null 2>&1 || true
}
trap stop EXIT
slurmctld -c -f "$SLURM_CONF" || fail "slurmctld: $(cat "$work/slurmctld.log")"
slurmd -f "$SLURM_CONF" || fail "slurmd: $(cat "$work/slurmd.log")"
for _ in $(seq 100); do
  [[ "$(sinfo -h -o %t 2>/dev/null)" == idle ]] && break; sleep 0.2
done
[[ "$(sinfo -h -o %t)" == idle ]] || fail "the node is not idle: $(sinfo; tail -5 "$work/slurmctld.log" "$work/slurmd.log")"
echo "slurm: $(sinfo -h -o '%P %a %D %t %N %c') (a cluster of one node, $cpus CPUs)"

# --- the campaign on both engines -------------------------------------------------------------
file="$src/tools/campaigns/short_twenty.toml"
"$src/tools/campaign" run "$file" --engine slurm --out "$work/slurm" 2>&1 | tee "$work/slurm.out" ||
  fail "the Slurm campaign did not pass"
grep -q "as Slurm job array" "$work/slurm.out" || fail "not submitted as a job array"
grep -q "20 of 20 runs done" "$work/slurm.out" || fail "no progress to the end: $(cat "$work/slurm.out")"
ls "$work/slurm/slurm/"task-*.out >/dev/null || fail "no task outputs"
[[ $(ls "$work/slurm/slurm/"task-*.out | wc -l) -eq 20 ]] || fail "not 20 tasks"
"$src/tools/campaign" run "$file" --engine parallel --jobs "$cpus" --out "$work/parallel" \
  >"$work/parallel.out" 2>&1 || fail "the GNU parallel campaign did not pass: $(cat "$work/parallel.out")"
python3 - "$work/slurm" "$work/parallel" <<'PY' || fail "the two engines' reports differ"
import json, sys
a_dir, b_dir = sys.argv[1:3]
def load(d):
    with open(f"{d}/campaign.json") as f:
        text = f.read().replace(d, "CAMPAIGN_DIR")  # the replay commands name their folder
    c = json.loads(text)
    # The wall clock is the one thing two engines may not agree on.
    for r in c["runs"] + c["summary"]["worst_runs"]:
        r.pop("solve_us_max", None)
    c["summary"].pop("solve_us_max")
    return c
a, b = load(a_dir), load(b_dir)
assert a["summary"]["runs"] == 20 and a["summary"]["passed"] == 20, a["summary"]
assert a == b, "campaign.json differs between Slurm and GNU parallel"
def md(d):
    with open(f"{d}/summary.md") as f:
        return [l.replace(d, "CAMPAIGN_DIR") for l in f if not l.startswith("| solve_us_max")]
assert md(a_dir) == md(b_dir), "summary.md differs"
print(f"Slurm and GNU parallel: the same 20 runs, {a['summary']['passed']} passed, worst "
      f"deviation {a['summary']['max_box_deviation_m']['max']:.2f} m")
PY
echo "campaign on slurm: ok"
