// Reads the dashboard's own timings from a running headless Chromium over the DevTools
// protocol, after the page has run in real time for a while: first contentful paint, the first
// full render (data drawn), and the mean update (fetch + draw) over the updates so far.
//   node --experimental-websocket tests/bench/dashboard_timing.mjs DEVTOOLS_PORT SECONDS
const [port, seconds] = process.argv.slice(2);
await new Promise((done) => setTimeout(done, Number(seconds) * 1000));
const pages = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
const page = pages.find((p) => p.type === "page");
const socket = new WebSocket(page.webSocketDebuggerUrl);
await new Promise((done) => socket.addEventListener("open", done));
const expression = `JSON.stringify({
  first_contentful_paint_ms: (performance.getEntriesByName("first-contentful-paint")[0] || {}).startTime,
  first_full_render_ms: Number(document.body.dataset.firstRenderMs),
  updates: Number(document.body.dataset.updates),
  update_mean_ms: Number(document.body.dataset.updateMeanMs),
  robots: document.querySelectorAll("#robots tr[data-robot]").length })`;
socket.send(JSON.stringify({ id: 1, method: "Runtime.evaluate", params: { expression, returnByValue: true } }));
socket.addEventListener("message", (event) => {
  const reply = JSON.parse(event.data);
  if (reply.id !== 1) return;
  console.log(reply.result.result.value);
  socket.close();
});
