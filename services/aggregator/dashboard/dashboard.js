// seek fleet dashboard: follows seek-aggregator's event stream (/api/events) and draws the
// robots it brings, then reads the success rates with their Wilson intervals, time to success
// and the recent trials whenever a new trial is stored. No framework and nothing fetched from
// elsewhere; the figures are SVG drawn here.
"use strict";
const kSvg = "http://www.w3.org/2000/svg";

const timing = { updates: 0, totalMs: 0, firstRenderMs: null };
// /api/about: outcome_classes maps each outcome to success, failure (the search's own) or ended
// (the system ended the trial), from seek's one table (services/records/outcome_classes.h).
let about = { traces: false, outcome_classes: {} };

function outcomeClass(outcome) {
  return about.outcome_classes[outcome] || "ended";
}

function element(tag, attributes = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text !== "") e.textContent = text;
  return e;
}

function svgElement(tag, attributes = {}, text = "") {
  const e = document.createElementNS(kSvg, tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, String(v));
  if (text !== "") e.textContent = text;
  return e;
}

function percent(x) { return (100 * x).toFixed(0); }
function seconds(x) { return x < 10 ? x.toFixed(1) : x.toFixed(0); }
function clock(unixSeconds) {
  return unixSeconds > 0 ? new Date(unixSeconds * 1000).toLocaleTimeString() : "-";
}

async function json(url) {
  const reply = await fetch(url, { cache: "no-store" });
  const body = await reply.json();
  if (!reply.ok) throw new Error(body.error || reply.statusText);
  return body;
}

function renderRobots(robots) {
  const body = document.querySelector("#robots tbody");
  body.replaceChildren();
  if (robots.length === 0) {
    const row = body.appendChild(element("tr"));
    row.appendChild(element("td", { colspan: 11, class: "empty" }, "no robot heard from yet"));
    return;
  }
  for (const r of robots) {
    const row = body.appendChild(element("tr", { "data-robot": r.robot_id }));
    row.appendChild(element("td", {}, r.robot_id));
    row.appendChild(element("td", { class: r.alive ? "alive" : "dead" },
                            r.alive ? "● alive" : "○ silent"));
    row.appendChild(element("td", {}, r.current_trial || "idle"));
    row.appendChild(element("td", {}, r.phase || "-"));
    const last = row.appendChild(element("td"));
    if (r.last_outcome) {
      last.appendChild(element("span", { class: "outcome " + outcomeClass(r.last_outcome),
                                         title: r.last_trial }, r.last_outcome));
    } else {
      last.textContent = "-";
    }
    row.appendChild(element("td", {}, r.fri_state || "-"));
    row.appendChild(element("td", {}, r.fri_quality || "-"));
    row.appendChild(element("td", { class: "number" },
                            r.states_received > 0 ? r.latency_max_us.toFixed(0) + " µs" : "-"));
    row.appendChild(element("td", { class: "number" }, String(r.missed_cycles)));
    row.appendChild(element("td", { class: "number" }, String(r.trials_done)));
    row.appendChild(element("td", { class: "number" }, String(r.outcomes_unacknowledged)));
  }
}

function groupName(row) { return row.key.length ? row.key.join(" · ") : "all trials"; }

// The hole-found reflex's triggers, and how many seated (zero counts are absent from the JSON).
function reflexNote(row) {
  const triggers = row.reflex_triggers || 0;
  return triggers ? ` · reflex ${triggers}, ${row.reflex_seated || 0} seated` : "";
}

// One line per group: the rate as a dot on [0, 1] and its 95 % Wilson interval as a bar.
function renderRates(stats) {
  const figure = document.getElementById("rates");
  figure.replaceChildren();
  if (stats.rows.length === 0) {
    figure.appendChild(element("p", { class: "empty" }, "no trials yet"));
    return;
  }
  const left = 220, width = 520, right = 330, line = 26, top = 24;
  const svg = svgElement("svg", { width: left + width + right,
                                  height: top + line * stats.rows.length + 10,
                                  role: "img", "aria-label": "success rates" });
  for (const p of [0, 0.25, 0.5, 0.75, 1]) {
    const x = left + p * width;
    svg.appendChild(svgElement("line", { class: "axis", x1: x, x2: x, y1: top - 8,
                                         y2: top + line * stats.rows.length }));
    svg.appendChild(svgElement("text", { class: "tick", x: x, y: top - 12,
                                         "text-anchor": "middle" }, percent(p) + " %"));
  }
  stats.rows.forEach((row, i) => {
    const y = top + line * i + line / 2;
    const g = svg.appendChild(svgElement("g", { class: "rate", "data-group": groupName(row),
                                                "data-rate": row.success_rate,
                                                "data-low": row.rate_low,
                                                "data-high": row.rate_high,
                                                "data-triggers": row.reflex_triggers || 0,
                                                "data-seated": row.reflex_seated || 0 }));
    g.appendChild(svgElement("text", { x: left - 10, y: y + 4, "text-anchor": "end" },
                             groupName(row)));
    g.appendChild(svgElement("line", { class: "interval", x1: left + row.rate_low * width,
                                       x2: left + row.rate_high * width, y1: y, y2: y }));
    g.appendChild(svgElement("circle", { class: "estimate", cx: left + row.success_rate * width,
                                         cy: y, r: 4.5 }));
    g.appendChild(svgElement("text", { class: "label", x: left + width + 10, y: y + 4 },
                             `${percent(row.success_rate)} % [${percent(row.rate_low)}, ` +
                             `${percent(row.rate_high)}] of ${row.trials}` + reflexNote(row)));
  });
  figure.appendChild(svg);
}

// One line per group: p10 to p90 of the successes' time to success, the median, the mean.
function renderTimes(stats) {
  const figure = document.getElementById("times");
  figure.replaceChildren();
  const rows = stats.rows.filter((r) => r.successes > 0);
  if (rows.length === 0) {
    figure.appendChild(element("p", { class: "empty" }, "no successful trials yet"));
    return;
  }
  const longest = Math.max(...rows.map((r) => Math.max(r.time_to_success_p90,
                                                       r.time_to_success_mean)));
  const step = [1, 2, 5, 10, 20, 30, 60, 120, 300].find((s) => longest / s <= 6) || 600;
  const end = Math.max(step, Math.ceil(longest / step) * step);
  const left = 220, width = 520, right = 220, line = 26, top = 24;
  const x = (t) => left + (t / end) * width;
  const svg = svgElement("svg", { width: left + width + right, height: top + line * rows.length + 10,
                                  role: "img", "aria-label": "time to success" });
  for (let t = 0; t <= end + 1e-9; t += step) {
    svg.appendChild(svgElement("line", { class: "axis", x1: x(t), x2: x(t), y1: top - 8,
                                         y2: top + line * rows.length }));
    svg.appendChild(svgElement("text", { class: "tick", x: x(t), y: top - 12,
                                         "text-anchor": "middle" }, t + " s"));
  }
  rows.forEach((row, i) => {
    const y = top + line * i + line / 2;
    const g = svg.appendChild(svgElement("g", { class: "time", "data-group": groupName(row) }));
    g.appendChild(svgElement("text", { x: left - 10, y: y + 4, "text-anchor": "end" },
                             groupName(row)));
    g.appendChild(svgElement("line", { class: "range", x1: x(row.time_to_success_p10),
                                       x2: x(row.time_to_success_p90), y1: y, y2: y }));
    g.appendChild(svgElement("circle", { class: "median", cx: x(row.time_to_success_median),
                                         cy: y, r: 4.5 }));
    const m = x(row.time_to_success_mean);
    g.appendChild(svgElement("path", { class: "mean",
                                       d: `M${m} ${y - 5}L${m + 4} ${y}L${m} ${y + 5}L${m - 4} ${y}Z` }));
    g.appendChild(svgElement("text", { x: left + width + 10, y: y + 4 },
                             `median ${seconds(row.time_to_success_median)} s of ${row.successes}`));
  });
  figure.appendChild(svg);
}

function renderTrials(trials) {
  const body = document.querySelector("#trials tbody");
  body.replaceChildren();
  if (trials.length === 0) {
    const row = body.appendChild(element("tr"));
    row.appendChild(element("td", { colspan: 8, class: "empty" }, "no trials yet"));
    return;
  }
  for (const t of trials) {
    const row = body.appendChild(element("tr", { "data-trial": t.trial_id }));
    row.appendChild(element("td", {}, clock(t.finished_at)));
    row.appendChild(element("td", {}, t.trial_id));
    row.appendChild(element("td", {}, t.robot_id));
    const samples = t.options && t.options.tshix && t.options.tshix.samples;
    row.appendChild(element("td", {}, t.planner + (samples ? " " + samples : "")));
    row.appendChild(element("td")).appendChild(
        element("span", { class: "outcome " + outcomeClass(t.outcome) }, t.outcome || "unknown"));
    row.appendChild(element("td", { class: "number" },
                            t.success ? seconds(t.time_to_success) + " s" : "-"));
    row.appendChild(element("td", { class: "number" }, t.max_force.toFixed(1) + " N"));
    const trace = row.appendChild(element("td"));
    if (about.traces) {
      trace.appendChild(element("a", { href: "/trace.svg?trial=" + encodeURIComponent(t.trial_id),
                                       target: "_blank" }, "figure"));
    } else {
      trace.appendChild(element("span", { title: "start seek-aggregator with --traces DIR" }, "-"));
    }
  }
}

function grouping() {
  return [...document.querySelectorAll("#grouping input:checked")].map((i) => i.value).join(",");
}

// The statistics and recent trials: read again when a trial is stored or the grouping changes.
async function refreshTrials() {
  const [stats, trials] = await Promise.all([
    json("/api/stats?group_by=" + encodeURIComponent(grouping())),
    json("/api/trials?limit=20"),
  ]);
  renderRates(stats);
  renderTimes(stats);
  renderTrials(trials.trials);
  fleet.trials = stats.trials;
}

const fleet = { robots: 0, trials: 0, newest: null };

function showStale(message) {
  const status = document.getElementById("status");
  status.className = "stale";
  status.textContent = `cannot read the aggregator (${message}); reconnecting`;
}

// One `fleet` event: its robots drawn at once, the trials read if a new one was stored.
async function update(news) {
  const started = performance.now();
  try {
    renderRobots(news.robots.robots);
    fleet.robots = news.robots.robots.length;
    if (news.newest.error) throw new Error(news.newest.error);
    if (news.newest.trial_id !== fleet.newest) {
      await refreshTrials();
      fleet.newest = news.newest.trial_id;
    }
    const took = performance.now() - started;
    timing.updates += 1;
    timing.totalMs += took;
    if (timing.firstRenderMs === null) timing.firstRenderMs = performance.now();
    // For benchmarks: when the first full render finished, and what an update costs.
    document.body.dataset.firstRenderMs = timing.firstRenderMs.toFixed(1);
    document.body.dataset.updates = timing.updates;
    document.body.dataset.updateMeanMs = (timing.totalMs / timing.updates).toFixed(2);
    const status = document.getElementById("status");
    status.className = "";
    status.textContent = `${fleet.trials} trials · ${fleet.robots} robots · updated ` +
                         `${new Date().toLocaleTimeString()} in ${took.toFixed(0)} ms`;
  } catch (e) {
    showStale(e.message);
  }
}

async function start() {
  try {
    about = await json("/api/about");
    document.getElementById("about").textContent =
        `seek-aggregator ${about.version} · store ${about.store}`;
  } catch (e) {
    document.getElementById("about").textContent = "seek-aggregator (unreachable)";
  }
  document.getElementById("grouping").addEventListener("change", () => {
    refreshTrials().catch((e) => showStale(e.message));
  });
  // The browser reconnects a lost stream by itself; the page says so meanwhile. With
  // ?snapshot the page draws the fleet once and stops following it (a screenshot, a print).
  const snapshot = new URLSearchParams(location.search).has("snapshot");
  const events = new EventSource("/api/events");
  let updating = Promise.resolve();
  events.addEventListener("fleet", (event) => {
    const news = JSON.parse(event.data);
    updating = updating.then(() => update(news));  // in order, one at a time
    if (snapshot) updating.then(() => events.close());
  });
  events.addEventListener("error", () => showStale("the event stream was cut"));
}

start();
