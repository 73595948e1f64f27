#!/usr/bin/env bash
# The trial stores under a fleet, and the dashboard over it: what the store issue's note reports.
#   1. ingest: AGENTS simulated agents (default 32; fleet_load, real Cyclone DDS on loopback) publishing outcomes
#      at offered rates (each agent one outcome every PERIOD s, default 0.1 and 0.032) into
#      seek-aggregator on each of STORES (default "sqlite postgresql"; PostgreSQL is a throwaway
#      server): outcomes acknowledged per second, acknowledgement latency p50 and p99;
#   2. the dashboard with AGENTS live robots: each JSON endpoint's time as curl sees it (median of
#      20), and headless Chromium in real time (no virtual time), the page's own measurements
#      read over the DevTools protocol (dashboard_timing.mjs, node 20): first contentful paint,
#      first full render (data drawn), mean update (fetch + draw).
# It measures and asserts nothing.
#   tests/bench/store_figures.sh [BUILD_DIR] [SECONDS] [AGENTS] [PERIODS] [STORES]
# e.g. the ingest ceiling on PostgreSQL: store_figures.sh build 20 32 "0.008 0.004" postgresql
set -euo pipefail
build=${1:-build}
seconds=${2:-20}
agents=${3:-32}
periods=${4:-0.1 0.032}
stores=${5:-sqlite postgresql}
bin="$build/bin"
config="$(cd "$(dirname "$0")/../../deploy/cyclonedds" && pwd)/loopback.xml"
work=$(mktemp -d /tmp/seek-store-figures-XXXXXX)
children=()
cleanup() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

"$bin/scratch_postgres" fleet >"$work/postgres.uri" 2>"$work/postgres.log" &
children+=($!)
for _ in $(seq 200); do [[ -s "$work/postgres.uri" ]] && break; sleep 0.05; done
postgres=$(cat "$work/postgres.uri")
[[ -n "$postgres" ]] || { echo "store_figures: PostgreSQL did not start: $(cat "$work/postgres.log")" >&2; exit 1; }

# Starts seek-aggregator on store $1 (fleet $2); sets aggregator, dashboard, aggregator_pid.
start_aggregator() {
  local log="$work/aggregator-$2.log"
  "$bin/seek-aggregator" --listen 127.0.0.1:0 --metrics off --db "$1" --fleet "$2" \
    --dds-config "$config" --http 127.0.0.1:0 >"$log" 2>&1 &
  aggregator_pid=$!
  children+=($aggregator_pid)
  for _ in $(seq 200); do grep -q "listening on" "$log" && break; sleep 0.05; done
  aggregator=$(sed -n 's/.*listening on \([0-9.:]*\);.*/\1/p' "$log")
  dashboard=$(sed -n 's|.*dashboard on http://\([0-9.:]*\)/.*|\1|p' "$log")
}

echo "== ingest: $agents agents, $seconds s per run"
printf '%-11s %-16s %-14s %-10s %-10s %s\n' store "offered /s" "acked /s" "p50 ms" "p99 ms" missing
run=0
for store in $stores; do
  for period in $periods; do
    run=$((run + 1))
    fleet="store-figures-$run"
    if [[ $store == sqlite ]]; then db="$work/trials-$run.db"; else db="$postgres"; fi
    start_aggregator "$db" "$fleet"
    out=$("$bin/fleet_load" --agents "$agents" --state-rate 100 --seconds "$seconds" --outcome-period "$period" \
      --folder "$work/agents-$run" --robot-prefix "r$run-" --fleet "$fleet" --dds-config "$config" \
      --ack-timeout 60 --aggregator "$aggregator" --aggregator-pid "$aggregator_pid" 2>&1 || true)
    published=$(sed -n 's/^outcomes: \([0-9]*\) published, \([0-9]*\) acknowledged, \([0-9]*\) missing/\1 \2 \3/p' <<<"$out")
    latency=$(sed -n 's/^acknowledgement latency.*p50 \([0-9.]*\) ms, p99 \([0-9.]*\) ms.*/\1 \2/p' <<<"$out")
    read -r sent acked missing <<<"$published"
    read -r p50 p99 <<<"$latency"
    printf '%-11s %-16s %-14s %-10s %-10s %s\n' "$store" "$(awk "BEGIN{printf \"%.0f\", $agents/$period}")" \
      "$(awk "BEGIN{printf \"%.0f\", $acked/$seconds}")" "$p50" "$p99" "$missing"
    kill "$aggregator_pid"; wait "$aggregator_pid" 2>/dev/null || true
  done
done

echo "== the dashboard with $agents live robots (PostgreSQL store)"
start_aggregator "$postgres" store-figures-dashboard
"$bin/fleet_load" --agents "$agents" --state-rate 100 --seconds 60 --outcome-period 0.5 --folder "$work/agents-dash" \
  --robot-prefix live- --fleet store-figures-dashboard --dds-config "$config" --ack-timeout 30 >/dev/null 2>&1 &
children+=($!)
sleep 5
for endpoint in "/" "/api/robots" "/api/stats?group_by=planner,samples" "/api/trials?limit=20"; do
  times=()
  for _ in $(seq 20); do times+=("$(curl -s -o /dev/null -w '%{time_total}' "http://$dashboard$endpoint")"); done
  median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n '10p')
  bytes=$(curl -s "http://$dashboard$endpoint" | wc -c)
  printf '  %-40s median %.1f ms, %s bytes\n' "$endpoint" "$(awk "BEGIN{print $median*1000}")" "$bytes"
done
# The page's own timings after it has run 10 s in real time, read over the DevTools protocol.
if command -v node >/dev/null; then
  for i in 1 2 3; do
    port=$((9300 + i))
    /usr/bin/chromium --headless --no-sandbox --disable-gpu --user-data-dir="$work/chromium-$i" \
      --remote-debugging-port=$port --window-size=1300,1300 "http://$dashboard/" >/dev/null 2>&1 &
    browser=$!
    echo "  browser run $i: $(node --experimental-websocket "$(dirname "$0")/dashboard_timing.mjs" $port 10 2>/dev/null)"
    kill $browser; wait $browser 2>/dev/null || true
  done
else
  echo "  browser timings skipped: they need node 20 or newer (Debian's nodejs) for the DevTools protocol"
fi
