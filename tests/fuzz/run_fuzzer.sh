#!/usr/bin/env bash
# Runs one libFuzzer target from a -DWASHBOARD_FUZZ=ON build:
#   tests/fuzz/run_fuzzer.sh BUILD_DIR TARGET [SECONDS]
# The working corpus grows in BUILD_DIR/fuzz-corpus/TARGET (seeded from seeds/TARGET);
# crashing inputs land in BUILD_DIR/fuzz-artifacts/TARGET: copy each one into
# regression/TARGET/ once fixed, so that CTest replays it.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=$1 target=$2 seconds=${3:-600}
corpus=$build/fuzz-corpus/$target artifacts=$build/fuzz-artifacts/$target
mkdir -p "$corpus" "$artifacts"
cp -n "$here/seeds/$target"/* "$corpus"/ 2>/dev/null || true
[[ -d $here/regression/$target ]] && cp -n "$here/regression/$target"/* "$corpus"/ 2>/dev/null || true
dict=()
[[ -f $here/$target.dict ]] && dict=("-dict=$here/$target.dict")
exec "$build/tests/fuzz/fuzz_$target" "$corpus" "${dict[@]}" -artifact_prefix="$artifacts/" \
  -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1
