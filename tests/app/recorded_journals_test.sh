#!/usr/bin/env bash
# Journals written by an earlier build (tests/app/recorded/journals.sqlite, made by
# record_journals.py beside it) replay to the digests they recorded, command by command, and
# a server started on them serves every session. Usage: recorded_journals_test.sh <odori binary>
set -u
odori=$1
work=$(mktemp -d)
server=
trap '[ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"

# A copy: opening a database may migrate it.
db=$work/journals.sqlite
cp "$(dirname "$0")/recorded/journals.sqlite" "$db"

for s in s1 s2 s3 s4 s5 s6; do
  check "replay $s" "$odori" replay "$s" --db "$db"
  says "$s digests" "every digest matches; finished"
done
check "replay s7" "$odori" replay s7 --db "$db"
says "s7 digests" "every digest matches; closed, 0 generations finished of 3"
# Closed before its first generation finished: its scores export, with no chart to draw.
check "export s7" "$odori" replay s7 --db "$db" --export "$work/s7"
says "s7 exported without a chart" "report.json (no scores.png: no generation finished)"
check "s7's two scores" test "$(wc -l <"$work/s7/scores.csv")" -eq 3
check "session list" "$odori" session list --db "$db"
says "seven sessions" "s7"

# The server rebuilds each of them from its journal at start and serves them all.
ODORI_OPERATOR_TOKEN=recorded-journals-operator-token-0123456789 \
  "$odori" serve --db "$db" --port 0 --render-workers 0 >"$work/serve.out" 2>"$work/serve.err" &
server=$!
for _ in $(seq 600); do grep -q '^health:' "$work/serve.out" && break; sleep 0.1; done
check "server up" grep -q '^health:' "$work/serve.out"
check "every session served" grep -qF "7 sessions)" "$work/serve.out"
check "none refused" bash -c "! grep -q 'not serving' '$work/serve.err'"
kill -TERM "$server"
check "server stops" wait "$server"
server=
summary
