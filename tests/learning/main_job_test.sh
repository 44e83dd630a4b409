#!/usr/bin/env bash
# scripts/main_job.sh's stage markers and signals (issue 16, item 6), without running the experiment:
# other settings and marker-less outputs are refused before anything starts; SIGTERM stops the
# stage command it runs (no pg-collect left behind) and no marker is written for the stage.
# Usage: main_job_test.sh SOURCE_DIR (the build in SOURCE_DIR/build).
set -u
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Other settings: one line, exit 2, nothing written.
mkdir -p "$tmp/a/.stages"
echo "full=0 play_minutes=1" > "$tmp/a/.stages/settings"
err=$("$src/scripts/main_job.sh" --out "$tmp/a" 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] || fail "other settings: exit $rc ($err)"
grep -q "was made with other settings" <<<"$err" || fail "other settings: message '$err'"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "other settings: more than one line: $err"
[ ! -e "$tmp/a/main_job.json" ] || fail "other settings: main_job.json rewritten"

# Outputs without markers (an older main_job.sh's directory): refused.
mkdir -p "$tmp/b/eval"
err=$("$src/scripts/main_job.sh" --out "$tmp/b" 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] || fail "no markers: exit $rc ($err)"
grep -q "no stage markers" <<<"$err" || fail "no markers: message '$err'"

# SIGTERM while a stage runs: the script and everything it started end; the stage is not marked done.
PG_PLAY_MINUTES=10000 setsid "$src/scripts/main_job.sh" --out "$tmp/c" --threads 1 > "$tmp/c.log" 2>&1 &
pid=$!
for _ in $(seq 1200); do
  pgrep -s "$pid" -f 'pg-collect play' > /dev/null && break
  sleep 0.1
done
pgrep -s "$pid" -f 'pg-collect play' > /dev/null || fail "pg-collect never started: $(cat "$tmp/c.log")"
kill -TERM "$pid"
wait "$pid"; rc=$?
[ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143"
for _ in $(seq 100); do
  pgrep -s "$pid" > /dev/null || break
  sleep 0.1
done
if pgrep -s "$pid" > /dev/null; then
  left=$(pgrep -a -s "$pid"); pkill -KILL -s "$pid"; fail "left running after SIGTERM: $left"
fi
[ ! -e "$tmp/c/.stages/collect_play.done" ] || fail "collect_play marked done after SIGTERM"
grep -q "stopped by a signal" "$tmp/c.log" || fail "no stop message: $(cat "$tmp/c.log")"
echo "main_job.sh markers and signals: ok"
