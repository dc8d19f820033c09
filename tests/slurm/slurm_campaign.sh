#!/usr/bin/env bash
# a campaign on a real single-node Slurm (tools/slurm_local.sh): 12 runs as 4 array tasks plus
# the merge give the results of the same campaign run locally with --jobs 2; a task cancelled
# with scancel leaves its runs missing (campaign status says which), and the same submit
# command then finishes them into the same results.
# usage: slurm_campaign.sh CABLESIM CAMPAIGN_FILE SCRATCH_DIR SOURCE_ROOT PYTHON
set -u
bin=$1 file=$2 dir=$3 root=$4 py=$5
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || fail "cannot make $dir"
slurm="$dir/slurm-local"
"$root/tools/slurm_local.sh" start "$slurm" 2>&1 || fail "the local Slurm did not start (see above)"
trap '"$root/tools/slurm_local.sh" stop "$slurm" > /dev/null 2>&1' EXIT
export SLURM_CONF="$slurm/slurm.conf"

# waits until none of the given jobs is pending or running
wait_jobs() {
  local ids
  ids=$(echo "$*" | tr ' ' ',')
  for _ in $(seq 1200); do
    [ "$(squeue -h -j "$ids" -t PD,R,CG,CF,S -o %i 2> /dev/null | wc -l)" -eq 0 ] && return 0
    sleep 0.1
  done
  squeue
  fail "jobs $ids still queued after 120 s"
}
count() { ls "$1"/results/run-*.json 2> /dev/null | wc -l; }

t0=$(date +%s.%N)
"$bin" campaign "$file" --out "$dir/local" --jobs 2 2> "$dir/local.log" || fail "local campaign: $(tail -3 "$dir/local.log")"
t1=$(date +%s.%N)
ids=$("$bin" campaign submit "$file" --slurm --tasks 4 --out "$dir/cluster" 2> "$dir/submit.log") ||
  fail "submit: $(cat "$dir/submit.log")"
wait_jobs $ids
t2=$(date +%s.%N)
grep -q "12 runs: .* 0 missing" "$dir/cluster/slurm/merge.log" 2> /dev/null || fail "merge job: $(cat "$dir/cluster/slurm/merge.log")"
"$py" "$root/tests/slurm/same_results.py" "$dir/local" "$dir/cluster" || fail "the cluster's results differ"
echo "local --jobs 2: $(awk "BEGIN { print $t1 - $t0 }") s; Slurm, 4 tasks and merge: $(awk "BEGIN { print $t2 - $t1 }") s"

# cancel task 2 once it has recorded a run, while it runs the next
set -- $("$bin" campaign submit "$file" --slurm --tasks 4 --out "$dir/cancel" 2> "$dir/submit2.log") ||
  fail "submit: $(cat "$dir/submit2.log")"
array=$1 merge=$2
for _ in $(seq 1200); do [ "$(count "$dir/cancel/tasks/task-2")" -ge 1 ] && break; sleep 0.05; done
scancel "${array}_2" || fail "scancel ${array}_2 failed"
wait_jobs "$array" "$merge"
done2=$(count "$dir/cancel/tasks/task-2")
[ "$done2" -ge 1 ] && [ "$done2" -lt 3 ] || fail "task 2 recorded $done2 of its 3 runs: the cancel did not interrupt it"
status=$("$bin" campaign status "$dir/cancel")
[ $? -eq 1 ] || fail "campaign status exited 0 with task 2 cancelled: $status"
echo "$status" | grep -q "incomplete tasks: 2 of 4" || fail "campaign status: $status"
echo "after scancel: $status" | tr '\n' ' '; echo
ids=$("$bin" campaign submit "$file" --slurm --tasks 4 --out "$dir/cancel" 2> "$dir/submit3.log") ||
  fail "resubmit: $(cat "$dir/submit3.log")"
grep -q "tasks 2 of 4" "$dir/submit3.log" || fail "the resubmission is not of task 2 alone: $(cat "$dir/submit3.log")"
wait_jobs $ids
"$py" "$root/tests/slurm/same_results.py" "$dir/local" "$dir/cancel" || fail "the resubmitted campaign differs"
echo "slurm campaign checked"
