#!/usr/bin/env bash
# On the GPU machine, after tools/gpu-check.sh: packs everything under $OUT into one archive
# ($OUT/results-TAG.tgz), since at most 8 files come back from a device run, and keeps the summary
# and the log beside it.   tools/gpu-pack-out.sh TAG
set -uo pipefail
tag=${1:?usage: tools/gpu-pack-out.sh TAG}
[ -n "${OUT:-}" ] && [ -d "$OUT" ] || { echo "gpu-pack-out: \$OUT is not a folder" >&2; exit 2; }
tmp=$(mktemp -d)
tar czf "$tmp/results-$tag.tgz" -C "$OUT" .
mkdir "$tmp/keep"
for f in summary.txt gpu-check.log; do [ -f "$OUT/$f" ] && cp "$OUT/$f" "$tmp/keep/"; done
rm -rf "${OUT:?}"/*
mv "$tmp/results-$tag.tgz" "$OUT/"
cp "$tmp"/keep/* "$OUT/" 2>/dev/null || true
rm -rf "$tmp"
ls -la "$OUT"
