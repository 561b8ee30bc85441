#!/usr/bin/env bash
# On the GPU machine: one device call's worth of tools/gpu-check.sh, in the order asked, within
# a budget. Each argument is a group of stages and the most seconds it may take, "STAGE,STAGE:S";
# a group starts only while at least a minute of the budget is left, and gets at most what is
# left. gpu-check runs its stages in its own order within a group, so groups set the priority.
# Lines of every group go to $OUT/summary.txt as they come; then everything under $OUT is
# packed into one archive (tools/gpu-pack-out.sh TAG).
#   BUDGET=540 DFPBF_COMMIT=abc1234 tools/gpu-batch.sh TAG build,gputest,bodies:240 video:60 paper1m:200
# Extra environment (REPRODUCE_PARTS, GPU_TEST_REPEAT, ...) passes through to gpu-check.
set -uo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: tools/gpu-batch.sh TAG STAGE[,STAGE...]:SECONDS ..." >&2; exit 2; }
tag=$1; shift
for group in "$@"; do
  if ! [[ "${group##*:}" =~ ^[0-9]+$ ]] || [ "${group%:*}" = "$group" ]; then
    echo "gpu-batch: '$group' is not STAGE[,STAGE...]:SECONDS" >&2; exit 2
  fi
done
export OUT=${OUT:-/tmp/dfpbf-gpu-out}
mkdir -p "$OUT"
export SUMMARY_FILE=$OUT/summary.txt
: >"$SUMMARY_FILE"
budget=${BUDGET:-540}
start=$SECONDS
n=0
for group in "$@"; do
  stages=${group%:*} limit=${group##*:}
  left=$((budget - (SECONDS - start)))
  if [ $left -lt 60 ]; then echo "gpu-batch: skipped $stages (${left} s left)" >>"$SUMMARY_FILE"; continue; fi
  [ $limit -le $left ] || limit=$left
  n=$((n + 1))
  IFS=, read -r -a list <<<"$stages"
  timeout "$limit" tools/gpu-check.sh "${list[@]}" >"$OUT/gpu-check-$n.log" 2>&1
  echo "gpu-batch: $stages rc $? at $((SECONDS - start)) s" >>"$SUMMARY_FILE"
done
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader >>"$SUMMARY_FILE" 2>&1
echo "commit ${DFPBF_COMMIT:-unknown}" >>"$SUMMARY_FILE"
cp "$SUMMARY_FILE" /tmp/gpu-batch-summary.txt
tools/gpu-pack-out.sh "$tag" >/dev/null 2>&1
cat /tmp/gpu-batch-summary.txt
