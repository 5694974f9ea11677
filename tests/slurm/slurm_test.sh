#!/usr/bin/env bash
# A one-node Slurm cluster of Debian 12's own daemons (munged, slurmctld, slurmd) on loopback, private
# to this test: its own munge key and socket, slurm.conf (SLURM_CONF), ports, spool, state and logs
# under WORK, so a real cluster on the machine is untouched. Jobs of `anv1 ... --mpi` over 2 tasks
# (sbatch + srun --mpi=pmix, sbatch + mpirun, srun --mpi=pmix directly) must give the numbers of the
# same command without MPI, and a job ended by scancel must continue with --resume to the numbers of an
# uninterrupted run. Every daemon it started is stopped on exit, whatever happens.
#   slurm_test.sh ANV1 WORK [MPIRUN]      exit 0 pass, 1 fail, 77 skip (not root)
set -euo pipefail
anv1=$(realpath "$1")
work=$2
mpirun=${3:-mpirun}
t0=$(date +%s.%N)
# One deadline for every wait: the test ends in bounded time (ctest's TIMEOUT is above it plus cleanup).
deadline=$(($(date +%s) + 90))
left() { local s=$((deadline - $(date +%s))); echo $((s > 1 ? s : 1)); }
fail() { echo "slurm_test: $*" >&2; exit 1; }

# SlurmUser=root and slurmd's job launch need root; CI runs as root, so there it runs.
if [ "$(id -u)" != 0 ]; then echo "slurm_test: skipped: needs root (SlurmUser=root; slurmd starts the jobs)"; exit 77; fi
# Configured means wanted: missing daemons are a failure (tools/setup-debian.sh installs them).
for b in munged mungekey slurmctld slurmd sbatch srun scancel squeue sinfo scontrol "$mpirun" python3; do
  command -v "$b" >/dev/null || fail "$b not found: run tools/setup-debian.sh (slurmd slurmctld slurm-client munge)"
done

# A test run inside a Slurm job or under mpirun must not talk to that outer job's cluster or PMIx server.
for v in $(compgen -e); do
  case $v in SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | PMIX_* | PMI_* | OMPI_*) unset "$v" ;; esac
done

# What an earlier run left when ctest killed it outright (no trap runs on SIGKILL): the daemons carry
# this marker in their environment; slurmstepd overwrites its own (its process title), so it and the
# job's tasks are found by their open files under WORK and by the SLURM_CONF they were started with.
marker="ANV1_SLURM_TEST=$(realpath -m "$work")"
sweep() {  # sweep SIGNAL [VAR=VALUE]: every process with the marker, files under WORK or VAR=VALUE
  local p
  for p in $( (grep -lzxF -e "$marker" -e "${2:-$marker}" /proc/[0-9]*/environ
               find /proc/[0-9]*/fd -lname "$(realpath -m "$work")/*") 2>/dev/null | cut -d/ -f3 | sort -u); do
    [ "$p" != $$ ] && kill -"$1" "$p" 2>/dev/null || true
  done
}
sweep KILL "SLURM_CONF=$(realpath -m "$work")/slurm.conf"  # before this script sets that SLURM_CONF itself
rm -rf "$work"
mkdir -p "$work"/{munge,state,spool,tmp,log,jobs,runs}
work=$(realpath "$work")
conf=$work/slurm.conf
export SLURM_CONF=$conf
sock=$work/munge/munge.socket
[ ${#sock} -lt 100 ] || fail "WORK is too deep for a Unix socket path (${#sock} characters): $sock"

pids=()
cleanup() {
  local rc=$? q end
  set +e
  if [ ${#pids[@]} -gt 0 ]; then
    # Jobs first, so that slurmd's steps end their tasks; then the daemons, TERM and after 5 s KILL.
    timeout 5 scancel --quiet --user=root >/dev/null 2>&1
    end=$((SECONDS + 5))
    while [ $SECONDS -lt $end ]; do
      q=$(timeout 2 squeue -h -o %i 2>/dev/null) || break  # no controller: nothing to wait for
      [ -z "$q" ] && break
      sleep 0.25
    done
    kill "${pids[@]}" 2>/dev/null
    end=$((SECONDS + 5))
    while [ $SECONDS -lt $end ] && kill -0 "${pids[@]}" 2>/dev/null; do sleep 0.25; done
    sweep KILL
  fi
  if [ "$rc" != 0 ] && [ "$rc" != 77 ]; then
    for f in "$work"/log/*.log "$work"/jobs/*.out; do
      [ -f "$f" ] && { echo "--- $f (last lines)"; tail -n 15 "$f"; }
    done >&2
  fi
  [ "$rc" = 77 ] || echo "slurm_test: $([ "$rc" = 0 ] && echo passed || echo failed) in $(python3 -c \
    "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$t0" "$(date +%s.%N)") s (daemons stopped)"
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "slurm_test: stopped by a signal" >&2; exit 143' TERM INT

# Two free ports next to each other, away from Slurm's 6817/6818 and the ephemeral range.
read -r ctld_port d_port < <(python3 - <<'PY'
import socket
for p in range(36817, 37817, 2):
    try:
        for q in (p, p + 1):
            s = socket.socket(); s.bind(("0.0.0.0", q)); s.close()
        print(p, p + 1); break
    except OSError:
        pass
PY
) || true
[ -n "${d_port:-}" ] || fail "no two free ports in 36817-37817"

mungekey --create --keyfile="$work/munge/munge.key"
# munged wants its socket's folder searchable by all (clients of any user), the key private.
chmod 755 "$work/munge"
env "$marker" munged --foreground --socket="$sock" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" --seed-file="$work/munge/munged.seed" \
  >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 40); do [ -S "$sock" ] && break; sleep 0.25; done
[ -S "$sock" ] || fail "munged did not create $sock in 10 s"

host=$(hostname -s)
cat >"$conf" <<EOF
ClusterName=anv1test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
# The PMIx plugin puts its per-step folders (spmix_appdir_*) in TmpFS, /tmp by default.
TmpFS=$work/tmp
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
# No cgroups in a container: processes tracked by their parent links, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
# Batch jobs start at once, not after the default 3 s that gathers submissions.
SchedulerParameters=batch_sched_delay=0
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
# scancel's SIGTERM is followed by SIGKILL after KillWait: 2 s, not 30, keeps the test short.
KillWait=2
# At least 2 CPUs for the 2 tasks, also on a 1-core machine: slurmd takes the configured count.
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(($(nproc) > 2 ? $(nproc) : 2))
PartitionName=test Nodes=$host Default=YES MaxTime=5 State=UP
EOF

env "$marker" slurmctld -D -c >/dev/null 2>&1 &
pids+=($!)
env "$marker" slurmd -D >/dev/null 2>&1 &
pids+=($!)
state=
for _ in $(seq 120); do
  state=$(timeout 2 sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  kill -0 "${pids[@]}" 2>/dev/null || fail "a daemon exited at start (munged, slurmctld, slurmd: pids ${pids[*]})"
  sleep 0.25
done
[ "$state" = idle ] || fail "node $host is '${state:-unknown}', not idle, 30 s after start"

args=(flappy compare --seeds 2 --pop 10 --generations 3 --threads 1 --quiet)
timeout "$(left)" "$anv1" "${args[@]}" --out "$work/runs/plain" 2>"$work/jobs/plain.out" ||
  fail "the run without MPI failed (exit $?): $(tail -n 1 "$work/jobs/plain.out")"

# Same numbers as the run without MPI: summary.json less the wall-clock, launch and path entries, and
# every per-run CSV less its seconds column; 2 ranks, the second of which had a share.
same() {  # same LABEL DIR
  python3 - "$1" "$work/runs/plain" "$2" <<'PY' || exit 1
import csv, json, pathlib, sys
label, a, b = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
def die(msg):
    print(f"slurm_test: {label}: {msg}", file=sys.stderr); sys.exit(1)
if not (b / "summary.json").exists():
    die(f"no summary.json in {b}")
sa, sb = json.loads((a / "summary.json").read_text()), json.loads((b / "summary.json").read_text())
m = sb.get("mpi") or {}
if m.get("ranks") != 2:
    die(f"summary.json mpi is {sb.get('mpi')}, not 2 ranks")
# Rank 1's share: individuals (a generation spread over the ranks) or whole runs, whichever it counts.
for key in ("evaluations_per_rank", "runs_per_rank"):
    if key in m and (len(m[key]) != 2 or m[key][1] <= 0):
        die(f"summary.json mpi {key} is {m[key]}: rank 1 did nothing")
drop = lambda s: {k: v for k, v in s.items() if k not in ("mpi", "command_line") and not k.endswith("seconds")}
for k in sorted(set(drop(sa)) | set(drop(sb))):
    if sa.get(k) != sb.get(k):
        die(f"summary.json {k}: {sb.get(k)} with MPI, {sa.get(k)} without")
csvs = sorted(p.name for p in a.glob("*.csv"))
if not csvs or csvs != sorted(p.name for p in b.glob("*.csv")):
    die(f"CSVs {sorted(p.name for p in b.glob('*.csv'))} with MPI, {csvs} without")
for name in csvs:
    ra, rb = ([{k: v for k, v in r.items() if k != "seconds"} for r in csv.DictReader(open(d / name))] for d in (a, b))
    for i, (x, y) in enumerate(zip(ra, rb)):
        if x != y:
            die(f"{name} row {i}: {y} with MPI, {x} without")
    if len(ra) != len(rb):
        die(f"{name}: {len(rb)} rows with MPI, {len(ra)} without")
PY
  echo "slurm_test: $1: the numbers of the run without MPI"
}

# sbatch --wait polls after 2 s, then 8, then 32: the test polls the job's state itself, every 0.2 s.
run_batch() {  # run_batch SCRIPT: submits it and waits for the job's end; fails unless it completed
  local job st
  job=$(sbatch --parsable "$1") || fail "sbatch $1 was refused"
  while :; do
    st=$(scontrol -o show job "$job" 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
    case $st in
      JobState=COMPLETED) return 0 ;;
      JobState=PENDING | JobState=CONFIGURING | JobState=RUNNING | JobState=COMPLETING | "") ;;
      *) fail "job $1 ended ${st#JobState=}: $(tail -n 1 "${1%.sh}.out" 2>/dev/null)" ;;
    esac
    [ "$(left)" -gt 1 ] || fail "job $1 did not end in time (${st:-no state})"
    sleep 0.2
  done
}

# 1. A batch script whose step is `srun --mpi=pmix` (Slurm's PMIx server wires up the ranks).
cat >"$work/jobs/pmix.sh" <<EOF
#!/bin/bash
#SBATCH --ntasks=2 --time=2 --output=$work/jobs/pmix.out
srun --mpi=pmix "$anv1" ${args[*]} --mpi --out "$work/runs/sbatch_pmix"
EOF
run_batch "$work/jobs/pmix.sh"
same "sbatch + srun --mpi=pmix" "$work/runs/sbatch_pmix"

# 2. A batch script that runs mpirun in the allocation (Open MPI reads the node and task count from
# Slurm's environment and starts its daemons through Slurm).
cat >"$work/jobs/mpirun.sh" <<EOF
#!/bin/bash
#SBATCH --ntasks=2 --time=2 --output=$work/jobs/mpirun.out
"$mpirun" --allow-run-as-root "$anv1" ${args[*]} --mpi --out "$work/runs/sbatch_mpirun"
EOF
run_batch "$work/jobs/mpirun.sh"
same "sbatch + mpirun" "$work/runs/sbatch_mpirun"

# 3. srun from the login shell, the direct launch docs/slurm.md gives.
timeout "$(left)" srun --mpi=pmix -n 2 --time=2 "$anv1" "${args[@]}" --mpi --out "$work/runs/srun_pmix" \
  >"$work/jobs/srun.out" 2>&1 || fail "srun --mpi=pmix -n 2 failed (exit $?): $(tail -n 1 "$work/jobs/srun.out")"
same "srun --mpi=pmix -n 2" "$work/runs/srun_pmix"

# 4. A job ended from outside (scancel, as a time limit ends one: SIGTERM, then SIGKILL) keeps its last
# complete generation; a second job's --resume goes on to an uninterrupted run's generations.csv and
# champion. 2000 generations cannot finish before the cancel.
train=(flappy train --pop 40 --seed 3 --threads 1 --quiet)
cat >"$work/jobs/long.sh" <<EOF
#!/bin/bash
#SBATCH --ntasks=2 --time=2 --output=$work/jobs/long.out
srun --mpi=pmix "$anv1" ${train[*]} --generations 2000 --mpi --out "$work/runs/resumed"
EOF
job=$(sbatch --parsable "$work/jobs/long.sh") || fail "sbatch of the long job failed"
rows=0
until [ "$rows" -gt 8 ]; do
  [ "$(left)" -gt 30 ] || fail "the long job wrote $rows rows of generations.csv; state $(squeue -h -j "$job" -o %T 2>/dev/null)"
  [ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ] || fail "the long job ended by itself: $(tail -n 1 "$work/jobs/long.out")"
  [ -f "$work/runs/resumed/generations.csv" ] && rows=$(wc -l <"$work/runs/resumed/generations.csv")
  sleep 0.1
done
scancel "$job"
for _ in $(seq 60); do [ -z "$(squeue -h -j "$job" -o %i 2>/dev/null)" ] && break; sleep 0.25; done
[ -z "$(squeue -h -j "$job" -o %i 2>/dev/null)" ] || fail "job $job still in the queue 15 s after scancel"
done_rows=$(($(wc -l <"$work/runs/resumed/generations.csv") - 1))
[ "$done_rows" -lt 2000 ] || fail "the long job finished before the cancel"
total=$((done_rows + 4))
cp "$work/runs/resumed/generations.csv" "$work/runs/cancelled.csv"
timeout "$(left)" srun --mpi=pmix -n 2 --time=2 "$anv1" flappy train --resume "$work/runs/resumed" --generations "$total" \
  --quiet --mpi >"$work/jobs/resume.out" 2>&1 || fail "srun ... --resume failed (exit $?): $(tail -n 1 "$work/jobs/resume.out")"
timeout "$(left)" "$anv1" "${train[@]}" --generations "$total" --out "$work/runs/straight" 2>"$work/jobs/straight.out" ||
  fail "the uninterrupted run failed (exit $?): $(tail -n 1 "$work/jobs/straight.out")"
python3 - "$work/runs/straight" "$work/runs/resumed" "$work/runs/cancelled.csv" <<'PY' || exit 1
import csv, pathlib, sys
a, b, cancelled = (pathlib.Path(p) for p in sys.argv[1:])
# Continued, not started over (which gives the same numbers): the rows before the cancel keep their
# seconds. The last one is left out: the cancel may have come between its row and its checkpoint.
kept = cancelled.read_text().splitlines()[:-1]
if (b / "generations.csv").read_text().splitlines()[:len(kept)] != kept:
    sys.exit(f"slurm_test: --resume after scancel rewrote the {len(kept) - 1} generations before the cancel: it started over")
rows = [[{k: v for k, v in r.items() if k != "seconds"} for r in csv.DictReader(open(d / "generations.csv"))] for d in (a, b)]
if rows[0] != rows[1]:
    bad = next((i for i, (x, y) in enumerate(zip(*rows)) if x != y), min(map(len, rows)))
    sys.exit(f"slurm_test: resumed after scancel: generations.csv differs from row {bad} ({len(rows[1])} rows, uninterrupted {len(rows[0])})")
if (a / "champion.genome").read_bytes() != (b / "champion.genome").read_bytes():
    sys.exit("slurm_test: resumed after scancel: champion.genome differs from the uninterrupted run's")
PY
echo "slurm_test: scancel after $done_rows generations, srun --resume to $total: the uninterrupted run's numbers"
