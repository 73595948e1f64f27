#!/usr/bin/env bash
# The compose fleet (deploy/containers/compose.yaml) in podman: two planners, an aggregator and
# three robot cells, built from the release binaries. While the campaigns run, one planner, the
# aggregator and one cell are each killed (SIGKILL) and started again, in turn. Passes when the
# aggregate holds exactly the outcomes of the cells' journals, each once, no trial went without
# a plan while a planner was down, and every trial begun has its one outcome.
#
#   container_fleet_test.sh BUILD_DIR SOURCE_DIR    (exit 77, a skip, where podman cannot run)
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
here=$source/deploy/containers
export CONTAINERS_CONF=$here/containers.conf
work=$build/test-scratch/container_fleet
project=seekci
cells=(seek-cell-1 seek-cell-2 seek-cell-3)
trials=10

skip() { echo "container fleet: SKIPPED: $1"; exit 77; }
step() { echo "container fleet: $(date +%T) $1"; }
compose() { podman-compose -p "$project" -f "$here/compose.yaml" "$@"; }
keep_logs() {
  for container in seek-planner-1 seek-planner-2 seek-aggregator "${cells[@]}"; do
    podman logs "$container" >"$work/$container.log" 2>&1 || true
  done
}
fail() {
  echo "container fleet: FAILED: $1" >&2
  keep_logs
  for container in seek-planner-1 seek-planner-2 seek-aggregator "${cells[@]}"; do
    echo "--- $container (log tail; whole in $work/$container.log)"
    # Without the periodic lines (the planners' ListTrials, seek-sim's progress), which would
    # hide what a stuck program said last.
    grep -v -E 'method=ListTrials|^ +[0-9.]+ s simulated \(' "$work/$container.log" | tail -n 16
  done >&2
  exit 1
}

((EUID == 0)) || skip "the container test runs podman as root; run the test command as root (CI does)"
command -v podman >/dev/null || skip "podman is not installed (deploy/install-deps.sh installs it)"
command -v podman-compose >/dev/null || skip "podman-compose is not installed"
podman info >/dev/null 2>&1 || skip "podman cannot run here: $(podman info 2>&1 | tail -1)"

cleanup() {
  compose down -t 2 >/dev/null 2>&1 || true
  podman network rm -f "${project}_default" >/dev/null 2>&1 || true
}
trap cleanup EXIT
cleanup
rm -rf "$work"
mkdir -p "$work"/{aggregator,cell-1,cell-2,cell-3}
chown -R 10001:10001 "$work"/{aggregator,cell-1,cell-2,cell-3}

# The base image from Debian packages, then the images from the binaries already built.
start=$SECONDS
if ! "$here/make-base-image" >"$work/base.log" 2>&1; then
  cat "$work/base.log" >&2
  skip "no base image could be made (mmdebstrap needs the Debian mirror; see the log above)"
fi
"$here/build-images" --local-base --bin "$build/bin" | tee "$work/images.txt"
step "base and images ready in $((SECONDS - start)) s"
podman run --rm localhost/seek-planner:latest --help >/dev/null 2>&1 \
  || skip "podman cannot run a container here: $(podman run --rm localhost/seek-planner:latest --help 2>&1 | tail -1)"

start=$SECONDS
SEEK_DATA=$work SEEK_TRIALS=$trials SEEK_SKILL=$source/tests/fixtures/skills/example_skill.json \
  compose up -d >"$work/compose-up.log" 2>&1 || { cat "$work/compose-up.log" >&2; fail "podman-compose up failed"; }
for container in seek-planner-1 seek-planner-2 seek-aggregator; do
  healthy=0
  for _ in $(seq 60); do
    if podman healthcheck run "$container" >"$work/health.txt" 2>&1; then healthy=1; break; fi
    sleep 0.5
  done
  ((healthy)) || fail "$container is not healthy: $(cat "$work/health.txt")"
done
step "fleet up and healthy in $((SECONDS - start)) s"

stored_ids() {
  podman exec seek-aggregator seekctl trials --server 127.0.0.1:50052 --format json -n 1000 2>/dev/null \
    | grep -o '"trial_id": *"[^"]*"' | tr -d ' ' | sort
}
journalled_ids() { cat "$work"/cell-*/agent.journal 2>/dev/null | grep '"outcome"' | grep -o '"trial_id":"[^"]*"' | sort; }
# await_journalled N [CELL]: until the journals (or one cell's) hold at least N outcomes.
await_journalled() {
  local files=("$work"/cell-*/agent.journal)
  [[ $# -ge 2 ]] && files=("$work/$2/agent.journal")
  for _ in $(seq 1200); do
    (($(cat "${files[@]}" 2>/dev/null | grep -c '"outcome"') >= $1)) && return 0
    sleep 0.25
  done
  fail "the journals did not reach $1 outcomes"
}
# kill_and_restart CONTAINER SECONDS: SIGKILL while trials run, down for SECONDS, started again.
kill_and_restart() {
  local before
  before=$(journalled_ids | wc -l)
  podman kill --signal KILL "$1" >/dev/null
  down_since=$(date -u +%Y-%m-%dT%H:%M:%S)
  step "killed $1 with $before outcomes journalled"
  sleep "$2"
  down_until=$(date -u +%Y-%m-%dT%H:%M:%S)
  podman start "$1" >/dev/null
  step "started $1 again"
}
# Plans a planner served between two log times (its log lines begin with the UTC time).
plans_served() {
  podman logs "$1" 2>&1 | awk -v from="$2" -v to="$3" \
    '/method=PlanSearch status=OK/ && substr($1, 1, 19) >= from && substr($1, 1, 19) <= to' | wc -l
}

# Each kill lands while trials run: every cell's campaign is $trials trials.
await_journalled 2
kill_and_restart seek-planner-1 10
served=$(plans_served seek-planner-2 "$down_since" "$down_until")
((served > 0)) || fail "seek-planner-2 served no plan while seek-planner-1 was down"
step "seek-planner-2 served $served plans while seek-planner-1 was down"
await_journalled $(($(journalled_ids | wc -l) + 3))
kill_and_restart seek-aggregator 4
await_journalled 4 cell-3
kill_and_restart seek-cell-3 2

# Every campaign to its end. A cell whose journal stands still for 300 s (a trial takes seconds,
# and a plan at most the agents' 120 s of patience) is stuck: fail then, not at a long timeout.
for container in "${cells[@]}"; do
  journal=$work/${container#seek-}/agent.journal
  lines=-1
  since=$SECONDS
  while [[ $(podman inspect -f '{{.State.Running}}' "$container" 2>/dev/null) == true ]]; do
    now=$(wc -l <"$journal" 2>/dev/null || echo 0)
    ((now == lines)) || { lines=$now; since=$SECONDS; }
    ((SECONDS - since < 300)) || fail "$container's journal has stood still for 300 s: its campaign is stuck"
    sleep 1
  done
done
step "every campaign ended"

# Published: what the journals hold. Stored: what the aggregate holds. Each once.
journalled_ids >"$work/journalled.txt"
for _ in $(seq 120); do
  stored_ids >"$work/stored.txt"
  cmp -s "$work/journalled.txt" "$work/stored.txt" && break
  sleep 0.5
done
published=$(wc -l <"$work/journalled.txt")
stored=$(wc -l <"$work/stored.txt")
lost=$(comm -23 "$work/journalled.txt" "$work/stored.txt" | wc -l)
duplicated=$(($(uniq -d "$work/journalled.txt" | wc -l) + $(uniq -d "$work/stored.txt" | wc -l)))
echo "container fleet: outcomes published $published, stored $stored, lost $lost, duplicated $duplicated"
diff "$work/journalled.txt" "$work/stored.txt" >&2 || fail "the aggregate is not the journals (< journal only, > aggregate only)"
((duplicated == 0)) || fail "$duplicated outcomes recorded twice"
for cell in 1 2 3; do
  journal=$work/cell-$cell/agent.journal
  begins=$(grep -c '"begin"' "$journal" || true)
  outcomes=$(grep -c '"outcome"' "$journal" || true)
  ((begins == outcomes)) || fail "cell-$cell began $begins trials and recorded $outcomes outcomes"
  ! grep -q '"outcome":"planner unavailable"' "$journal" || fail "cell-$cell gave a trial up for want of a plan"
done
grep -q '"outcome":"interrupted"' "$work/cell-3/agent.journal" \
  && step "cell-3's killed trial is recorded as interrupted" \
  || step "cell-3 was killed between trials (no trial to record as interrupted)"
keep_logs
echo "container fleet: passed"
