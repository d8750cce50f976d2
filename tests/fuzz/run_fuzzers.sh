#!/usr/bin/env bash
# Runs each libFuzzer target for a bounded time on a copy of its seed corpus (the repository's corpus is not
# changed). A crash, leak, timeout or sanitizer report stops the target; its input is saved under the work
# directory and the script exits 1. Such an input becomes a regression test: copy it to
# tests/fuzz/regressions/<dictionary|state>/ (tests/unit/test_reliability_fuzz.cpp replays that directory) and
# fix the reader.
# Usage: bash tests/fuzz/run_fuzzers.sh <build dir with the fuzz targets> [seconds per target, default 60]
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:?usage: run_fuzzers.sh <build dir> [seconds]}
seconds=${2:-60}
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_fuzz.XXXXXX")
# The dictionary target writes each input as a file: in memory where possible, removed at the end whatever happens.
if [[ -d /dev/shm && -w /dev/shm ]]; then scratch=$(mktemp -d /dev/shm/sphfoam_fuzz.XXXXXX); else scratch="$work/scratch"; fi
export SPHFOAM_FUZZ_SCRATCH="$scratch"
trap 'rm -rf "$scratch"' EXIT
status=0
for pair in fuzzDictionary:dictionary fuzzStateFile:state; do
    target=${pair%%:*}
    name=${pair##*:}
    bin="$build/tests/fuzz/$target"
    [[ -x "$bin" ]] || { echo "run_fuzzers: $bin not built" >&2; exit 1; }
    mkdir -p "$work/$name/corpus" "$work/$name/artifacts"
    cp "$src/corpus/$name/"* "$work/$name/corpus/"
    [[ -d "$src/regressions/$name" ]] && find "$src/regressions/$name" -type f -exec cp {} "$work/$name/corpus/" \;
    args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1
          -artifact_prefix="$work/$name/artifacts/")
    [[ $name == dictionary ]] && args+=(-dict="$src/dictionary.dict")
    echo "=== $target: $seconds s (corpus: $(ls "$work/$name/corpus" | wc -l) inputs)"
    if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$bin" "${args[@]}" "$work/$name/corpus" > "$work/$name/log" 2>&1; then
        status=1
        tail -n 60 "$work/$name/log"
        echo "run_fuzzers: $target FAILED; inputs in $work/$name/artifacts:" >&2
        ls -la "$work/$name/artifacts" >&2
        continue
    fi
    grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$work/$name/log" || tail -n 5 "$work/$name/log"
    echo "$target: corpus grew to $(ls "$work/$name/corpus" | wc -l) inputs, no failure"
done
if [[ $status -eq 0 ]]; then rm -rf "$work"; fi
exit $status
