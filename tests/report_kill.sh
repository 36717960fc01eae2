#!/usr/bin/env bash
# report_kill.sh GAINTUNE SUITE WORKDIR: killing `gaintune report` (SIGKILL) while its plot
# script runs stops the script too (it is tied to the report's process), and the report
# directory receives none of the report's files (they are staged and installed at the end).
set -u
g=$1 suite=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work/analysis" || exit 1
"$g" run "$suite" --out "$work/suite" --quiet > /dev/null || fail "suite run"
# A plot script that announces itself and then hangs.
cat > "$work/analysis/plot_report.py" <<'PY'
import os, sys, time
with open(os.environ["PIDFILE"], "w") as f:
    f.write(str(os.getpid()))
time.sleep(120)
PY
PIDFILE="$work/plot.pid" GAINTUNE_ANALYSIS_DIR="$work/analysis" "$g" report "$work/suite" --out "$work/rep" --quiet > /dev/null 2>&1 &
report=$!
for _ in $(seq 1 200); do [ -s "$work/plot.pid" ] && break; sleep 0.05; done
[ -s "$work/plot.pid" ] || fail "the plot script did not start"
child=$(cat "$work/plot.pid")
kill -0 "$child" 2> /dev/null || fail "the plot script is not running"
kill -9 $report
wait $report 2> /dev/null
for _ in $(seq 1 100); do kill -0 "$child" 2> /dev/null || break; sleep 0.05; done
kill -0 "$child" 2> /dev/null && { kill -9 "$child"; fail "the plot script outlived the killed report"; }
for f in report.json report.md report.html; do [ -e "$work/rep/$f" ] && fail "$f was installed by a killed report"; done
echo "ok: a killed report stops its plot script; no report file installed"
# The next report removes the killed one's staging directory and writes the whole report.
"$g" report "$work/suite" --out "$work/rep" --quiet > /dev/null || fail "report after the kill"
[ -s "$work/rep/report.html" ] || fail "no report.html after the kill"
ls -A "$work/rep" | grep -q '^\.staging' && fail "a staging directory was left behind"
echo "ok: the next report cleans up and completes"
