#!/usr/bin/env bash
# Crash consistency of the artifact cache: `mesoshock run` is killed (SIGKILL) at the
# file-changing system calls it makes, and a second run on the same cache must finish,
# publish the same bytes and leave every stage cached.
#
# How: a reference run into a fresh cache gives the sha256 of each stage's output.nc
# (the `stage: path` lines it prints); a run under `strace -f` counts its write,
# pwrite64, rename/renameat/renameat2, unlink/unlinkat, mkdir/mkdirat, fsync/fdatasync,
# openat and link/linkat calls. For each syscall it makes and each N among the first,
# the last and KILL_SAMPLES (default 12) calls spread evenly between them, a run into a
# fresh cache is killed by strace on entering its Nth call of that syscall (so that
# call never happens: `-e inject=SYSCALL:signal=KILL:when=N`). Then, on that cache:
#   - no file in view may be empty (figures, summaries: written whole or not at all),
#   - `mesoshock run` must exit 0 within RERUN_TIMEOUT seconds (default 60; longer is
#     a hang, e.g. on a lock the killed run left behind),
#   - every published <stage>/<key>/output.nc must equal the reference byte for byte,
#   - `mesoshock status` must report every stage cached.
# strace counts calls per syscall and per thread (tracee): N is the count in the
# thread that makes the most of them (the pipeline's file work is on one thread).
#
# By hand (tests/kill_at_every_syscall.rs runs it under `cargo test`; needs strace,
# which .ci/setup installs):
#   cargo build --release
#   tests/kill_at_every_syscall.sh target/release/mesoshock [PIPELINE.yaml]
#   KILL_SAMPLES=4 RERUN_TIMEOUT=10 tests/kill_at_every_syscall.sh target/release/mesoshock
#   KILL_SYSCALLS=write,rename KILL_SAMPLES=1000 tests/kill_at_every_syscall.sh ...
# (KILL_SYSCALLS: the syscalls to kill at, comma- or space-separated; default all above.)
# Prints one line per case (syscall, N, outcome), then "N passed, M failed" alone on a
# line; exits 1 if any case failed, 2 if it cannot start. With the default pipeline
# (experiments/validation/water-wall.yaml, about a second a run) that is 82 cases in
# about 2 min 15 s on 2 cores when nothing hangs; each hang adds RERUN_TIMEOUT.
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 MESOSHOCK_BINARY [PIPELINE.yaml]" >&2
  exit 2
fi
# Paths given are relative to the caller's directory; resolve them before moving.
BIN=$(realpath -e "$1") || exit 2
PIPE=""
if [ $# -eq 2 ]; then PIPE=$(realpath -e "$2") || exit 2; fi
cd "$(dirname "$0")/.."
PIPE=${PIPE:-experiments/validation/water-wall.yaml}
K=${KILL_SAMPLES:-12}
TIMEOUT=${RERUN_TIMEOUT:-60}
ALL_SYSCALLS="write pwrite64 rename renameat renameat2 unlink unlinkat mkdir mkdirat"
ALL_SYSCALLS+=" fsync fdatasync openat link linkat"
IFS=', ' read -ra SYSCALLS <<<"${KILL_SYSCALLS:-$ALL_SYSCALLS}"

if ! command -v strace >/dev/null; then
  echo "strace not found (.ci/setup installs strace)" >&2
  exit 2
fi
if ! [[ "$K" =~ ^[0-9]+$ ]] || [ "$K" -lt 2 ]; then
  echo "KILL_SAMPLES must be an integer >= 2, not '$K'" >&2
  exit 2
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/kill-at-syscall.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
CACHE=$TMP/cache

# The reference: sha256 of each stage's output, by stage, and its path in the cache.
declare -A REF_SUM REF_REL
STAGES=()
"$BIN" run "$PIPE" --artifacts "$TMP/ref" >"$TMP/ref.out" 2>"$TMP/ref.err" || {
  echo "the reference run failed:" >&2
  tail -5 "$TMP/ref.err" >&2
  exit 2
}
while IFS= read -r line; do
  if [[ "$line" =~ ^([a-z_]+):\ (.*/output\.nc)$ ]]; then
    stage=${BASH_REMATCH[1]}
    STAGES+=("$stage")
    REF_REL[$stage]=${BASH_REMATCH[2]#"$TMP/ref/"}
    REF_SUM[$stage]=$(sha256sum "${BASH_REMATCH[2]}" | cut -d' ' -f1)
  fi
done <"$TMP/ref.out"
if [ ${#STAGES[@]} -eq 0 ]; then
  echo "the reference run printed no 'stage: .../output.nc' line" >&2
  exit 2
fi

# How often the run makes each syscall: the most any one thread makes.
trace_set=$(
  IFS=,
  echo "${SYSCALLS[*]}"
)
rm -rf "$CACHE"
strace -f -qq -e trace="$trace_set" -o "$TMP/count.trace" \
  "$BIN" run "$PIPE" --artifacts "$CACHE" >/dev/null 2>"$TMP/count.err" || {
  echo "the run under strace failed:" >&2
  tail -5 "$TMP/count.err" >&2
  exit 2
}
declare -A COUNT
while read -r name n; do COUNT[$name]=$n; done < <(
  awk '$2 !~ /^</ { name = $2; sub(/\(.*/, "", name); c[$1 " " name]++ }
       END { for (k in c) { split(k, p, " "); if (c[k] > m[p[2]]) m[p[2]] = c[k] }
             for (s in m) print s, m[s] }' "$TMP/count.trace"
)

# The N to kill at: all of 1..count, or K of them spread evenly, first and last kept.
samples() {
  local count=$1 i
  if [ "$count" -le "$K" ]; then
    seq 1 "$count"
  else
    for ((i = 0; i < K; i++)); do
      echo $((1 + (i * (count - 1) + (K - 1) / 2) / (K - 1)))
    done | uniq
  fi
}

# $2 (default ": ") and the last line of file $1, cut short; nothing when it is empty.
last_line() {
  local l
  l=$(tail -n 1 "$1" | cut -c1-90)
  if [ -n "$l" ]; then echo "${2:-: }$l"; fi
}

# One case: kill at the nth call of syscall sc, rerun, check. Prints its outcome; the
# exit status says whether it passed.
check_case() {
  local sc=$1 n=$2 krc=0 rrc=0 killed stage f rel key sum bad
  rm -rf "$CACHE"
  mkdir -p "$CACHE"
  # The brace group's redirection hides bash's "Killed" notice for the dead run.
  { timeout -k 5 "$TIMEOUT" strace -f -qq -o /dev/null -e trace="$sc" \
    -e inject="$sc":signal=KILL:when="$n" \
    "$BIN" run "$PIPE" --artifacts "$CACHE" >"$TMP/killed.log" 2>&1; } 2>/dev/null ||
    krc=$?
  case $krc in
  137) killed="killed" ;;
  0) killed="not reached" ;;
  124) echo "FAIL the killed run hung (no kill?)" && return 1 ;;
  *) echo "FAIL the killed run exits $krc, not by the kill$(last_line "$TMP/killed.log")" &&
    return 1 ;;
  esac
  # What the kill left in view must be whole: no empty file outside the unfinished
  # folders and the hidden temporaries (a figure or summary written in place would be).
  bad=$(find "$CACHE" -type f -size 0 ! -name '.*' ! -path '*.partial/*' -printf ' %P')
  if [ -n "$bad" ]; then
    echo "FAIL $killed; empty files left:$bad"
    return 1
  fi
  timeout -k 5 "$TIMEOUT" "$BIN" run "$PIPE" --artifacts "$CACHE" \
    >"$TMP/rerun.out" 2>"$TMP/rerun.err" || rrc=$?
  if [ $rrc -eq 124 ] || [ $rrc -eq 137 ]; then
    echo "FAIL $killed; rerun hangs (killed after ${TIMEOUT} s)$(last_line "$TMP/rerun.err" ", last said: ")"
    return 1
  elif [ $rrc -ne 0 ]; then
    echo "FAIL $killed; rerun exits $rrc$(last_line "$TMP/rerun.err")"
    return 1
  fi
  for stage in "${STAGES[@]}"; do
    if ! grep -qxF "$stage: $CACHE/${REF_REL[$stage]}" "$TMP/rerun.out"; then
      echo "FAIL $killed; the rerun prints no $stage output at ${REF_REL[$stage]}"
      return 1
    fi
  done
  # Every published output (not .partial, not set aside), whatever its key.
  bad=""
  for f in "$CACHE"/*/*/output.nc; do
    [ -e "$f" ] || continue
    rel=${f#"$CACHE/"}
    stage=${rel%%/*}
    key=${rel#*/}
    key=${key%/output.nc}
    [[ "$key" =~ ^[0-9a-f]{64}$ ]] || continue
    sum=$(sha256sum "$f" | cut -d' ' -f1)
    if [ -z "${REF_SUM[$stage]:-}" ] || [ "$rel" != "${REF_REL[$stage]}" ]; then
      bad+=" $stage (unexpected $rel)"
    elif [ "$sum" != "${REF_SUM[$stage]}" ]; then
      bad+=" $stage"
    fi
  done
  if [ -n "$bad" ]; then
    echo "FAIL $killed; bytes differ:$bad"
    return 1
  fi
  rrc=0
  timeout -k 5 "$TIMEOUT" "$BIN" status "$PIPE" --artifacts "$CACHE" \
    >"$TMP/status.out" 2>&1 || rrc=$?
  if [ $rrc -ne 0 ]; then
    echo "FAIL $killed; status exits $rrc$(last_line "$TMP/status.out")"
    return 1
  fi
  bad=$(awk '$2 != "cached" { printf " %s=%s", $1, $2 }' "$TMP/status.out")
  if [ -n "$bad" ] || [ "$(wc -l <"$TMP/status.out")" -lt ${#STAGES[@]} ]; then
    echo "FAIL $killed; status not all cached:${bad:- (too few lines)}"
    return 1
  fi
  echo "ok   $killed"
}

passed=0
failed=0
absent=()
start=$SECONDS
echo "pipeline $PIPE, ${#STAGES[@]} stages; up to $K kills a syscall, rerun timeout ${TIMEOUT} s"
for sc in "${SYSCALLS[@]}"; do
  count=${COUNT[$sc]:-0}
  if [ "$count" -eq 0 ]; then
    absent+=("$sc")
    continue
  fi
  for n in $(samples "$count"); do
    if [ "$n" -gt 65535 ]; then # strace's when= counts to 65535 only
      echo "$sc $n: beyond strace's when= range, not checked"
      continue
    fi
    if outcome=$(check_case "$sc" "$n"); then
      passed=$((passed + 1))
    else
      failed=$((failed + 1))
    fi
    printf '%-9s %5s/%-5s %s\n' "$sc" "$n" "$count" "$outcome"
  done
done
if [ ${#absent[@]} -gt 0 ]; then echo "not called: ${absent[*]}"; fi
echo "$((SECONDS - start)) s"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
