#!/bin/sh
# a campaign interrupted by SIGINT exits 130 with some runs recorded; the same
# command then finishes it, and its aggregate equals an uninterrupted one's
# (timing aside). usage: interrupt.sh CABLESIM CAMPAIGN_FILE SCRATCH_DIR
set -u
bin=$1 file=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$bin" campaign "$file" --out "$dir/once" --jobs 1 2> /dev/null || exit 1
"$bin" campaign "$file" --out "$dir/twice" --jobs 1 2> "$dir/first.log" &
pid=$!
# wait for the first recorded run, then interrupt
n=0
until ls "$dir/twice/results/"run-*.json > /dev/null 2>&1; do
  n=$((n + 1)); [ $n -gt 600 ] && { echo "no run recorded"; kill $pid; exit 1; }
  sleep 0.05
done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || { echo "interrupted campaign exited $rc, expected 130"; cat "$dir/first.log"; exit 1; }
recorded=$(ls "$dir/twice/results/" | grep -c '^run-.*\.json$')
[ "$recorded" -lt 8 ] || { echo "all runs finished before the interrupt"; exit 1; }
"$bin" campaign "$file" --out "$dir/twice" --jobs 1 2> "$dir/second.log" || exit 1
grep -q "8 of 8 runs recorded ($((8 - recorded)) now, $recorded before)" "$dir/second.log" || { cat "$dir/second.log"; exit 1; }
# the aggregates without their timing sections
strip() { sed '/"timing"/,$d' "$1"; }
strip "$dir/once/campaign.json" > "$dir/a" && strip "$dir/twice/campaign.json" > "$dir/b" || exit 1
cmp "$dir/a" "$dir/b" || exit 1
echo "interrupted after $recorded of 8 runs, resumed, same aggregate"
