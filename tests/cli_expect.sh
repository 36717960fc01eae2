#!/usr/bin/env bash
# cli_expect.sh STATUS REGEX CMD ARGS...: runs CMD, checks its exit status is STATUS and that
# its stderr (for STATUS 2: exactly one line) matches the extended REGEX.
set -u
want=$1 regex=$2
shift 2
err=$(mktemp)
"$@" > /dev/null 2> "$err"
got=$?
msg=$(cat "$err")
rm -f "$err"
if [ "$got" != "$want" ]; then echo "exit status $got, expected $want; stderr: $msg"; exit 1; fi
if [ "$want" = 2 ] && [ "$(printf '%s\n' "$msg" | wc -l)" != 1 ]; then echo "expected one line on stderr, got: $msg"; exit 1; fi
if ! printf '%s\n' "$msg" | grep -Eq -- "$regex"; then echo "stderr does not match /$regex/: $msg"; exit 1; fi
echo "ok: status $got, stderr: $msg"
