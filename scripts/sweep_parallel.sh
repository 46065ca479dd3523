#!/usr/bin/env bash
# A wirewave study split into N shares run side by side with GNU parallel (xargs -P when
# parallel is not installed), then merged:
#   scripts/sweep_parallel.sh STUDY N OUT       ->  OUT/shard_1..N, OUT/merged
# On several machines, give each machine its own `wirewave sweep STUDY --shard K/N -o ...`
# (e.g. parallel's --sshlogin) and run sweep-merge on the collected folders.
set -euo pipefail
study="$1" n="$2" out="$3"
WIREWAVE="${WIREWAVE:-wirewave}"
export WIREWAVE study n out
mkdir -p "$out"
run_share() { "$WIREWAVE" sweep "$study" --shard "$1/$n" --jobs 1 --no-case-reports --quiet -o "$out/shard_$1"; }
export -f run_share
if command -v parallel >/dev/null 2>&1; then
  seq 1 "$n" | parallel --halt now,fail=1 run_share {}
else
  seq 1 "$n" | xargs -P "$n" -I{} bash -c 'run_share {}'
fi
shards=()
for k in $(seq 1 "$n"); do shards+=("$out/shard_$k"); done
"$WIREWAVE" sweep-merge "${shards[@]}" -o "$out/merged" --quiet
