// The Onika workbench (onika view): the project's documents as pictures, and
// a running program's state, plots and commands. Plain JavaScript. Every text
// that comes from a document, a diagnostic or the program goes into the page
// through textContent; the only markup taken from the server is the SVG of
// `onika draw`, which is parsed as SVG and stripped of scripts first.
"use strict";

const TOKEN = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
const STATE_COLORS = { on: "#2e8b57", off: "#8a8a8a", error: "#c00000", created: "#b0b0b0", not_created: "#d0d0d0" };
const STATE_WORDS = { on: "on", off: "off", error: "suspended (error)", created: "created, not in this job",
                      not_created: "not created" };
const SVGNS = "http://www.w3.org/2000/svg";

const S = {
  docs: [], root: "", docId: null, doc: null, stripId: null, strip: null,
  live: null,        // {address, describe, status}
  ws: null, nextId: 1, waiting: new Map(),
  task: null,        // the task panel's {subsystem, job, task}
  plotVars: [], series: new Map(), marks: [], runData: null, frames: [],
  lastJobs: new Map(), describeVersion: 0,
};

// --- small helpers ---------------------------------------------------------------

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

async function api(path, params) {
  const q = new URLSearchParams(Object.assign({ token: TOKEN }, params || {}));
  const r = await fetch(`/api/${path}?${q}`);
  const body = await r.json().catch(() => ({ error: `HTTP ${r.status}` }));
  if (!r.ok) throw new Error(body.error || `HTTP ${r.status}`);
  return body;
}

function banner(text, kind) {
  const b = $("banner");
  b.hidden = !text;
  b.textContent = text || "";
  b.className = kind || "";
}

function secs(t) {
  if (t === null || t === undefined) return "";
  if (t < 1e-6) return Math.round(t * 1e9) + " ns";
  if (t < 1e-3) return (t * 1e6).toFixed(1) + " µs";
  if (t < 1) return (t * 1e3).toFixed(2) + " ms";
  return t.toFixed(3) + " s";
}

function valueText(v) {
  if (Array.isArray(v)) return v.map(valueText).join(", ");
  if (typeof v === "number") return String(Math.round(v * 1e6) / 1e6);
  return String(v);
}

// --- SVG pictures --------------------------------------------------------------------

// dot's SVG, parsed as SVG (never as HTML), without scripts, foreign objects,
// event attributes or links out of the page.
function safeSvg(text) {
  const doc = new DOMParser().parseFromString(text, "image/svg+xml");
  const svg = doc.documentElement;
  if (!svg || svg.nodeName !== "svg" || doc.getElementsByTagName("parsererror").length) return null;
  for (const bad of svg.querySelectorAll("script, foreignObject, iframe, object, embed")) bad.remove();
  for (const n of svg.querySelectorAll("*")) {
    for (const a of Array.from(n.attributes)) {
      const name = a.name.toLowerCase(), val = a.value.trim().toLowerCase();
      if (name.startsWith("on") || ((name === "href" || name === "xlink:href") && !val.startsWith("#")
          && !val.startsWith("data:image/"))) n.removeAttribute(a.name);
    }
  }
  const w = parseFloat(svg.getAttribute("width")), h = parseFloat(svg.getAttribute("height"));
  svg.removeAttribute("width"); svg.removeAttribute("height");
  if (w && h) { svg.style.maxWidth = (w * 1.25) + "pt"; svg.style.aspectRatio = `${w} / ${h}`; }
  const out = document.importNode(svg, true);
  out.dataset.width = w || "";
  return out;
}

function nodesOf(svg) {
  const out = new Map();
  if (!svg) return out;
  for (const g of svg.querySelectorAll("g.node")) {
    const t = g.querySelector("title");
    if (t) out.set(t.textContent, g);
  }
  return out;
}

function showPicture(box, data, natural) {
  box.replaceChildren();
  if (!data.svg) {
    box.append(el("p", { class: "muted", text: data.why || "no picture" }));
    return null;
  }
  const svg = safeSvg(data.svg);
  if (!svg) { box.append(el("p", { class: "bad", text: "the picture could not be read" })); return null; }
  const w = parseFloat(svg.dataset.width);
  if (natural && w) svg.style.width = (w * 0.8) + "pt";   // a long strip scrolls sideways, at a size to read
  box.append(svg);
  return svg;
}

// A coloured frame behind a node, and a line of text under it.
function mark(g, cls, color, label) {
  for (const old of g.querySelectorAll(".ov")) old.remove();
  g.classList.remove("current", "past", "state");
  if (!cls) return;
  g.classList.add(cls);
  const b = g.getBBox();
  const r = document.createElementNS(SVGNS, "rect");
  r.setAttribute("class", "ov ov-" + cls);
  r.setAttribute("x", b.x - 5); r.setAttribute("y", b.y - 5);
  r.setAttribute("width", b.width + 10); r.setAttribute("height", b.height + 10);
  r.setAttribute("rx", 6);
  r.setAttribute("fill", color); r.setAttribute("fill-opacity", cls === "past" ? "0.08" : "0.22");
  r.setAttribute("stroke", color); r.setAttribute("stroke-width", cls === "past" ? "1" : "4");
  g.insertBefore(r, g.firstChild);
  if (label) {
    const t = document.createElementNS(SVGNS, "text");
    t.setAttribute("class", "ov ov-label");
    t.setAttribute("x", b.x + b.width / 2); t.setAttribute("y", b.y + b.height + 17);
    t.setAttribute("text-anchor", "middle"); t.setAttribute("fill", color);
    t.textContent = label;
    g.append(t);
  }
}

// --- the documents -------------------------------------------------------------------

async function loadProject() {
  let p;
  try { p = await api("project"); } catch (e) { banner("cannot list the documents: " + e.message, "bad"); return; }
  S.docs = p.documents; S.root = p.root;
  $("project").textContent = p.root;
  if (p.watch_error) banner(p.watch_error, "bad");
  drawDocList();
  if (p.run) await loadRun();
  if (S.live) showLiveApp();
  if (!S.docId && !S.stripId && !p.run) {
    const first = S.docs.find((d) => d.id === p.open) || S.docs.find((d) => d.kind === "application") || S.docs[0];
    if (first) openDoc(first.id);
  }
}

function drawDocList() {
  const box = $("docs"), f = $("filter").value.trim().toLowerCase();
  box.replaceChildren();
  const groups = { application: "Applications", job: "Jobs", module: "Modules", types: "Object types" };
  for (const [kind, title] of Object.entries(groups)) {
    const docs = S.docs.filter((d) => d.kind === kind && (!f || d.name.toLowerCase().includes(f)
                                                            || d.id.toLowerCase().includes(f)));
    if (!docs.length) continue;
    const ul = el("ul");
    for (const d of docs) {
      const badge = d.errors ? el("span", { class: "badge err", text: String(d.errors), title: `${d.errors} error(s)` })
        : d.warnings ? el("span", { class: "badge warn", text: String(d.warnings), title: `${d.warnings} warning(s)` }) : null;
      const a = el("a", { href: "#", class: "doc" + (d.id === S.docId || d.id === S.stripId ? " sel" : ""),
                          title: d.id, "data-id": d.id,
                          onclick: (e) => { e.preventDefault(); openDoc(d.id); } }, el("span", { text: d.name }), badge);
      ul.append(el("li", {}, a));
    }
    box.append(el("h3", { text: title }), ul);
  }
}

async function openDoc(id, keepTask) {
  const d = S.docs.find((x) => x.id === id);
  if (!d) return;
  if (d.kind === "application") { S.stripId = id; await drawStrip(); if (!S.docId) showDiagnostics(S.strip); }
  else { S.docId = id; if (!keepTask) S.task = null; await drawCanvas(); }
  drawDocList();
}

// Each picture keeps only the answer to its latest request (a slow answer
// to an earlier choice must not replace a later one).
const asked = { strip: 0, canvas: 0 };

async function drawStrip() {
  if (!S.stripId) { $("strip-box").hidden = true; return; }
  let data;
  const n = ++asked.strip;
  try { data = await api("doc", { id: S.stripId }); } catch (e) { S.stripId = null; $("strip-box").hidden = true; return; }
  if (n !== asked.strip) return;
  S.strip = data;
  $("strip-box").hidden = false;
  $("strip-title").textContent = "application " + data.name;
  const svg = showPicture($("strip"), data, true);
  const nodes = nodesOf(svg);
  for (const sub of data.actions) {
    for (const icon of sub.icons) {
      const g = nodes.get(icon.node);
      if (!g) continue;
      g.classList.add("clickable");
      g.addEventListener("click", () => {
        const id = docIdOf(icon.kind === "job" ? "job" : "application", icon.job);
        if (id) { $("follow").checked = false; openDoc(id); }
      });
    }
  }
  if (!S.docId) showDiagnostics(data);
  markStrip();
}

async function drawCanvas() {
  if (!S.docId) return;
  let data;
  const n = ++asked.canvas;
  try { data = await api("doc", { id: S.docId }); }
  catch (e) { if (n === asked.canvas) $("canvas").replaceChildren(el("p", { class: "bad", text: e.message })); return; }
  if (n !== asked.canvas) return;
  S.doc = data;
  if (S.task && !data.tasks.some((t) => t.task === S.task.task)) S.task = null;   // not a task of this job
  $("canvas-title").textContent = `${data.kind === "types" ? "object types" : data.kind} ${data.name}`;
  $("why").textContent = data.svg ? "" : (data.why || "");
  const svg = showPicture($("canvas"), data);
  const nodes = nodesOf(svg);
  for (const t of data.tasks) {
    const g = nodes.get(t.task);
    if (!g) continue;
    g.classList.add("clickable");
    g.addEventListener("click", () => { S.task = { job: data.name, task: t.task, module: t.module }; drawTask(); });
  }
  showDiagnostics(data);
  if (data.kind === "job" && data.svg) loadLexicon(data.id); else $("lexicon-box").hidden = true;
  markCanvas();
  drawTask();
}

function docIdOf(kind, name) {
  const d = S.docs.find((x) => x.kind === kind && x.name === name);
  return d ? d.id : null;
}

function showDiagnostics(data) {
  const ul = $("diags");
  ul.replaceChildren();
  const diags = data ? data.diagnostics : [];
  const count = (sev) => diags.filter((d) => d.severity === sev).length;
  const parts = [["error", count("error")], ["warning", count("warning")], ["note", count("note")]]
    .filter(([, n]) => n).map(([w, n]) => `${n} ${w}${n === 1 ? "" : "s"}`);
  $("diag-count").textContent = diags.length ? `${parts.join(", ")} in ${data.id}` : (data ? `none in ${data.id}` : "");
  for (const d of diags) {
    const where = d.file ? `${d.file}:${d.line}:${d.col}` : "";
    const li = el("li", { class: d.severity },
      el("span", { class: "sev", text: `${d.severity}[${d.code}]` }), " ",
      where ? el("a", { href: "#", class: "where", text: where,
                         onclick: (e) => { e.preventDefault(); showSource(d.file, d.line, d.col); pointAt(d, where); } }) : null,
      " ", el("span", { class: "msg", text: d.message }));
    for (const n of d.notes) {
      li.append(el("div", { class: "note" }, "note: ",
        n.file ? el("a", { href: "#", class: "where", text: `${n.file}:${n.line}:${n.col}`,
                           onclick: (e) => { e.preventDefault(); showSource(n.file, n.line, n.col); } }) : null,
        " " + n.message));
    }
    if (d.help) li.append(el("div", { class: "help", text: "help: " + d.help }));
    ul.append(li);
  }
}

// The note of a diagnostic on the pictures (draw.py writes "CODE FILE:LINE:COL ..."
// beside the icon at fault), framed for a moment and scrolled into view.
function pointAt(d, where) {
  const want = `${d.code} ${where}`;
  for (const box of ["#canvas", "#strip"]) {
    for (const g of document.querySelectorAll(`${box} g.node`)) {
      if (!g.textContent.includes(want)) continue;
      g.classList.remove("flash");
      void g.getBBox();
      g.classList.add("flash");
      g.scrollIntoView({ block: "nearest", inline: "nearest" });
      setTimeout(() => g.classList.remove("flash"), 2500);
      return g;
    }
  }
  return null;
}

async function showSource(file, line) {
  let src;
  try { src = await api("source", { path: file }); } catch (e) { banner(e.message, "bad"); return; }
  $("source-box").hidden = false;
  $("source-title").textContent = `${src.path}:${line}`;
  const pre = $("source");
  pre.replaceChildren();
  src.lines.forEach((text, i) => {
    const row = el("span", { class: "line" + (i + 1 === line ? " hit" : "") },
                   el("span", { class: "ln", text: String(i + 1).padStart(4) }), " " + text + "\n");
    pre.append(row);
  });
  const hit = pre.querySelector(".hit");
  if (hit) hit.scrollIntoView({ block: "center" });
}

async function loadLexicon(id) {
  let lx;
  try { lx = await api("lexicon", { id }); } catch (e) { $("lexicon-box").hidden = true; return; }
  if (!S.doc || S.doc.id !== id) return;
  $("lexicon-box").hidden = false;
  const can = lx.entries.filter((e) => !e.reasons.length).length;
  $("lexicon-info").textContent = `for ${lx.job}: ${can} of ${lx.entries.length} can join`;
  const ul = $("lexicon");
  ul.replaceChildren();
  for (const e of lx.entries) {
    const why = e.reasons.length ? "cannot join: " + e.reasons.join("; ")
      : (e.needs.length ? "can join; needs a writer for: " + e.needs.join(", ") : "can join");
    ul.append(el("li", { class: e.reasons.length ? "dim" : "can", title: why, "data-module": e.module },
      el("b", { text: e.module }), el("span", { class: "muted", text: " " + e.summary })));
  }
}

// --- the running program ---------------------------------------------------------------

function connectWs() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  const ws = new WebSocket(`${proto}//${location.host}/ws?token=${encodeURIComponent(TOKEN)}`);
  S.ws = ws;
  ws.onmessage = (e) => { let m; try { m = JSON.parse(e.data); } catch (x) { return; } onMessage(m); };
  ws.onclose = () => {
    banner("the connection to the workbench server was lost; trying again", "bad");
    setTimeout(connectWs, 1000);
  };
  ws.onopen = () => { if ($("banner").className === "bad") banner(""); };
}

function send(msg) {
  return new Promise((resolve) => {
    if (!S.ws || S.ws.readyState !== WebSocket.OPEN) { resolve({ type: "error", message: "no connection to the workbench" }); return; }
    const id = S.nextId++;
    S.waiting.set(id, resolve);
    S.ws.send(JSON.stringify(Object.assign({ id }, msg)));
  });
}

function onMessage(m) {
  if ((m.type === "reply" || m.type === "error") && m.id !== null && S.waiting.has(m.id)) {
    const r = S.waiting.get(m.id); S.waiting.delete(m.id); r(m); return;
  }
  switch (m.type) {
    case "live":
      $("events").replaceChildren();
      for (const e of m.events || []) addEvent(e);
      if (m.describe) setLive({ address: m.address, describe: m.describe, status: m.status });
      else setLive(null);
      break;
    case "attached":
      S.series.clear(); S.marks = []; S.lastJobs.clear();
      setLive({ address: m.address, describe: m.describe, status: m.status });
      break;
    case "detached": setLive(null, m.why); break;
    case "describe": if (S.live) { S.live.describe = m.describe; S.describeVersion++; drawTask(); } break;
    case "status": if (S.live) { S.live.status = m.status; onStatus(); } break;
    case "event": addEvent(m); break;
    case "samples": addSamples(m.samples); break;
    case "changed": onChanged(m.paths); break;
    case "error": banner("workbench: " + m.message, "bad"); break;
  }
}

function setLive(live, why) {
  S.live = live;
  S.describeVersion++;
  const on = !!live;
  $("conn").className = "conn " + (on ? "on" : "off");
  $("conn").textContent = on ? `attached: ${live.describe.application} (${live.describe.clock} clock)` : "not attached";
  $("detach-btn").disabled = !on;
  $("controls").hidden = !on;
  $("follow-box").hidden = !on;
  if (on) {
    $("address").value = live.address;
    banner("");
    showLiveApp();
    const subs = live.describe.subsystems.filter((s) => !s.service);
    const sel = $("subsystem");
    sel.replaceChildren(...subs.map((s) => el("option", { value: s.name, text: "subsystem " + s.name })));
    sel.hidden = subs.length < 2;
    setupPlot();
    onStatus();
  } else {
    if (why) banner(`detached: ${why}. The documents stay open; attach again with the box above.`, "warn");
    $("live-jobs").textContent = "";
    markStrip(); markCanvas(); drawTask();
    if (!S.runData) $("plot-box").hidden = true;
  }
}

function showLiveApp() {
  const app = docIdOf("application", S.live.describe.application);
  if (app && app !== S.stripId) { S.stripId = app; drawStrip(); drawDocList(); }
}

function currentOf(subName) {
  if (!S.live || !S.live.status) return null;
  return S.live.status.subsystems.find((s) => s.name === subName) || null;
}

function onStatus() {
  const st = S.live.status;
  const jobs = st.subsystems.filter((s) => !s.service)
    .map((s) => `${s.name}: ${s.done ? "done" : s.job}${s.waiting ? " (waiting for the operator)" : ""}`);
  $("live-jobs").textContent = `t = ${st.time.toFixed(2)} s, cycle ${st.cycle}` + (st.paused ? ", paused" : "")
    + " · " + jobs.join(" · ");
  for (const s of st.subsystems) {
    const key = s.name, was = S.lastJobs.get(key);
    if (was !== undefined && was !== s.step) S.marks.push({ t: s.time, label: s.job || "done", kind: "transition" });
    S.lastJobs.set(key, s.step);
  }
  markStrip();
  if ($("follow").checked) {
    const sub = currentOf($("subsystem").value || (st.subsystems.find((s) => !s.service) || {}).name);
    if (sub && sub.job) {
      const id = docIdOf("job", sub.job);
      if (id && id !== S.docId) { S.docId = id; S.task = S.task && { ...S.task, job: sub.job }; drawCanvas(); drawDocList(); return; }
    }
  }
  markCanvas();
  drawTask();
}

function markStrip() {
  const svg = $("strip").querySelector("svg");
  if (!svg || !S.strip) return;
  const nodes = nodesOf(svg);
  const running = S.live && S.live.describe.application === S.strip.name;
  for (const sub of S.strip.actions) {
    const live = running && currentOf(sub.subsystem);
    const steps = S.live && (S.live.describe.subsystems.find((s) => s.name === sub.subsystem) || {}).steps;
    let at = -1;
    if (live) {
      if (live.done) at = sub.icons.length;
      else if (steps && steps.length === sub.icons.length && sub.icons[live.step] && sub.icons[live.step].job === live.job) at = live.step;
      else at = sub.icons.findIndex((i) => i.job === live.job);
    }
    sub.icons.forEach((icon, i) => {
      const g = nodes.get(icon.node);
      if (!g) return;
      if (!live) mark(g, null);
      else if (i === at) {
        mark(g, "current", live.waiting ? "#c00000" : "#e08a00", live.waiting ? "running: waiting for the operator" : "running");
        scrollToNode($("strip"), g);
      }
      else if (i < at) mark(g, "past", "#2e8b57", "done");
      else mark(g, null);
    });
  }
}

// The strip scrolls sideways (never the page) to keep the running icon in view.
function scrollToNode(box, g) {
  const b = g.getBoundingClientRect(), c = box.getBoundingClientRect();
  if (b.left < c.left || b.right > c.right) box.scrollLeft += (b.left + b.right) / 2 - (c.left + c.right) / 2;
}

// The running task that is this job's task: TASK@JOB (the job's own), else
// TASK, else TASK@SUBSYSTEM (split by a subsystem's settings), never the
// task of another job.
function liveTask(taskName, jobName, subName) {
  if (!S.live || !S.live.status) return null;
  const tasks = S.live.status.tasks.filter((t) => !subName || t.subsystem === subName);
  const jobs = ((S.live.describe.subsystems.find((s) => s.name === subName) || {}).jobs) || [];
  return tasks.find((t) => t.name === `${taskName}@${jobName}`) || tasks.find((t) => t.name === taskName)
    || tasks.find((t) => t.name.startsWith(taskName + "@") && !jobs.includes(t.name.slice(taskName.length + 1))) || null;
}

function subsystemOfJob(jobName) {
  if (!S.live) return null;
  const subs = S.live.describe.subsystems.filter((s) => s.jobs.includes(jobName));
  const chosen = $("subsystem").value;
  return (subs.find((s) => s.name === chosen) || subs[0] || {}).name || null;
}

function markCanvas() {
  const svg = $("canvas").querySelector("svg");
  if (!svg || !S.doc || S.doc.kind !== "job") return;
  const nodes = nodesOf(svg);
  const sub = subsystemOfJob(S.doc.name);
  for (const t of S.doc.tasks) {
    const g = nodes.get(t.task);
    if (!g) continue;
    const lt = sub ? liveTask(t.task, S.doc.name, sub) : null;
    if (!lt) { mark(g, null); continue; }
    const ct = lt.cycle_time ? ` · cycle ${secs(lt.cycle_time.last)} (mean ${secs(lt.cycle_time.mean)})` : "";
    mark(g, "state", STATE_COLORS[lt.state] || "#888", `${STATE_WORDS[lt.state] || lt.state}${ct}`);
    g.setAttribute("data-state", lt.state);
  }
}

// --- the task panel ----------------------------------------------------------------------

function drawTask() {
  const box = $("task");
  if (!S.task) { $("task-box").hidden = true; return; }
  $("task-box").hidden = false;
  const { job, task, module } = S.task;
  const sub = subsystemOfJob(job);
  const lt = sub ? liveTask(task, job, sub) : null;
  $("task-name").textContent = lt ? lt.name : task;
  const keep = box.querySelector(".reply");
  // the panel is made again only for another task, never under the
  // operator's typing; its state line and the modifiers' values (from
  // describe) follow every message
  const key = lt ? `${lt.subsystem}/${lt.name}` : `none/${job}/${task}/${!!S.live}`;
  if (box.dataset.key === key) { if (lt) updateTaskState(lt); return; }
  box.replaceChildren();
  box.dataset.key = key;
  box.append(el("p", {}, el("span", { class: "muted", text: `module ${module}, in job ${job}` })));
  if (!lt) {
    box.append(el("p", { class: "muted", text: S.live ? "this job's task is not in the running program"
                                                        : "attach to a running program to see and change this task" }));
    if (keep) box.append(keep);
    return;
  }
  const name = qualified(lt);
  box.append(el("p", { id: "task-state" }));
  const buttons = el("p", { class: "buttons" },
    el("button", { id: "task-toggle", type: "button", onclick: () => command(S.task.state === "on" ? "off" : "on", { task: name }) }),
    el("button", { id: "task-clear", type: "button", class: "danger", onclick: () => command("clear", { task: name }) }, "Clear the error"));
  box.append(buttons);
  const mods = modifiersOf(lt);
  if (mods.length) {
    const table = el("table", { class: "mods" }, el("tr", {}, el("th", { text: "modifier" }), el("th", { text: "now" }),
                                                 el("th", { text: "new value" }), el("th", { text: "" })));
    for (const m of mods) {
      const editable = m.kind !== "string" && m.kind !== "path";
      const range = m.min !== undefined && m.min !== null ? `${valueText(m.min)} to ${valueText(m.max)}` : "";
      const unit = m.unit ? ` ${m.unit}` : "";
      const input = editable ? el("input", { id: `mod-${m.name}`, type: "text", size: 12, "data-modifier": m.name,
                                              placeholder: range, "aria-label": `${m.name}: new value`,
                                              title: `${range}${unit}` + (m.count > 1 ? `; one value for all ${m.count}, or ${m.count} separated by commas` : "") })
                              : el("span", { class: "muted", text: "only --set" });
      const setBtn = editable ? el("button", { type: "button", id: `set-${m.name}`, class: "small",
        title: m.live ? "applied at the next tick" : "not live: applied at the task's next On",
        onclick: () => setModifier(name, m, input) }, "Set") : null;
      table.append(el("tr", {}, el("td", { text: m.name + (m.live ? "" : " *"), title: m.live ? "live: changes at the next tick" : "not live: changes at the task's next On" }),
                      el("td", { class: "now", id: `now-${m.name}` }),
                      el("td", {}, input), el("td", {}, setBtn)));
      if (editable) input.addEventListener("keydown", (e) => { if (e.key === "Enter") setModifier(name, m, input); });
    }
    box.append(table);
    if (mods.some((m) => !m.live)) box.append(el("p", { class: "muted small", text: "* not live: a new value waits for the task's next On" }));
  } else box.append(el("p", { class: "muted", text: "no modifiers" }));
  box.append(keep || el("p", { class: "reply", id: "task-reply" }));
  updateTaskState(lt);
}

function modifiersOf(lt) {
  const dt = S.live.describe.tasks.find((t) => t.name === lt.name && t.subsystem === lt.subsystem);
  return dt ? dt.modifiers : [];
}

function updateTaskState(lt) {
  const p = $("task-state");
  if (!p) return;
  S.task.state = lt.state;
  for (const m of modifiersOf(lt)) {
    const td = $(`now-${m.name}`);
    if (!td) continue;
    const unit = m.unit ? ` ${m.unit}` : "";
    td.textContent = valueText(m.value) + unit + (m.pending !== undefined ? ` (next On: ${valueText(m.pending)})` : "");
  }
  const ct = lt.cycle_time ? `cycle time ${secs(lt.cycle_time.last)}, mean ${secs(lt.cycle_time.mean)}, max ${secs(lt.cycle_time.max)}` : "not timed yet";
  p.replaceChildren(el("span", { class: "state-dot", style: `background:${STATE_COLORS[lt.state] || "#888"}` }),
                    el("b", { text: " " + (STATE_WORDS[lt.state] || lt.state) }),
                    el("span", { class: "muted", text: ` · ${lt.cycles} cycles · ${ct}` + (lt.period ? ` · period ${secs(lt.period)}` : "") }));
  const tg = $("task-toggle");
  tg.textContent = lt.state === "on" ? "Turn off" : "Turn on";
  tg.disabled = !(lt.state === "on" || lt.state === "off");
  $("task-clear").hidden = lt.state !== "error";
}

function qualified(lt) {
  const many = S.live.describe.subsystems.length > 1 &&
    S.live.status.tasks.filter((t) => t.name === lt.name).length > 1;
  return many ? `${lt.subsystem}/${lt.name}` : lt.name;
}

function parseValue(m, text) {
  const parts = text.split(",").map((s) => s.trim()).filter((s) => s !== "");
  if (!parts.length) return { error: "give a value" };
  const out = [];
  for (const p of parts) {
    let v;
    if (m.kind === "bool") {
      if (p !== "true" && p !== "false") return { error: `${m.name} takes true or false` };
      v = p === "true";
    } else {
      v = Number(p);
      if (!isFinite(v) || p === "") return { error: `'${p}' is not a number` };
      if (m.kind === "int" && !Number.isInteger(v)) return { error: `${m.name} takes whole numbers` };
      if (m.min !== null && m.min !== undefined && v < m.min) return { error: `${p} is below ${m.name}'s minimum ${m.min}` };
      if (m.max !== null && m.max !== undefined && v > m.max) return { error: `${p} is above ${m.name}'s maximum ${m.max}` };
    }
    out.push(v);
  }
  if (out.length !== 1 && out.length !== m.count) return { error: `${m.name} takes 1 value (for every element) or ${m.count}` };
  return { value: out.length === 1 ? out[0] : out };
}

async function setModifier(task, m, input) {
  const v = parseValue(m, input.value);
  if (v.error) { taskReply(v.error, true); return; }
  await command("set", { target: `${task}.${m.name}`, value: v.value });
}

function taskReply(text, bad) {
  const r = $("task-reply");
  if (!r) return;
  r.textContent = text;
  r.className = "reply " + (bad ? "bad" : "good");
}

async function command(method, params) {
  const r = await send({ op: "command", method, params });
  let text;
  if (r.type === "reply") {
    const res = r.result;
    text = `${method}${params.target ? " " + params.target : params.task ? " " + params.task : ""}: ${res.status}`
      + (res.cycle !== undefined ? ` at cycle ${res.cycle} (t = ${Number(res.time).toFixed(3)} s)` : "")
      + (res.status === "deferred" ? ", at the task's next On" : "");
  } else text = `${method}: ${r.message}`;
  taskReply(text, r.type !== "reply");
  return r;
}

// --- events --------------------------------------------------------------------------------

function addEvent(e) {
  const ol = $("events");
  const when = e.time !== null && e.time !== undefined ? `t = ${Number(e.time).toFixed(3)} s` : "";
  const cyc = e.cycle !== null && e.cycle !== undefined ? `cycle ${e.cycle}` : "";
  const bad = ["refused", "failed", "error"].includes(e.status) || e.kind === "detached";
  ol.prepend(el("li", { class: `ev ev-${e.kind}` + (bad ? " bad" : "") },
    el("span", { class: "when", text: [when, cyc].filter(Boolean).join(", ") }), " ",
    el("span", { class: "what", text: e.text })));
  while (ol.children.length > 300) ol.lastChild.remove();
  if (e.kind === "command" && e.time !== null && e.time !== undefined) {
    S.marks.push({ t: e.time, label: e.text.split(":")[0], kind: bad ? "bad" : "action" });
  }
}

// --- plots ----------------------------------------------------------------------------------

let PLOT = null;

function plotter() {
  if (!PLOT) PLOT = new OnikaPlot($("plot"), onCursor);
  return PLOT;
}

function setupPlot() {
  $("plot-box").hidden = false;
  $("plot-title").textContent = "Plot (live)";
  const vars = S.live.describe.variables.filter((v) => v.type !== "bool" && v.type !== "string");
  const box = $("plot-vars");
  box.replaceChildren();
  const want = S.plotVars.length ? S.plotVars : vars.filter((v) => /^q_err|^q$/.test(v.name)).map((v) => v.name).slice(0, 2);
  for (const v of vars) {
    const cb = el("input", { type: "checkbox", value: v.name, checked: want.includes(v.name), "data-var": v.name });
    cb.addEventListener("change", choosePlot);
    box.append(el("label", { class: "var", title: `${v.type}${v.count > 1 ? "[" + v.count + "]" : ""}${v.unit ? " " + v.unit : ""}` }, cb, " " + v.name));
  }
  choosePlot();
}

async function choosePlot() {
  S.plotVars = Array.from($("plot-vars").querySelectorAll("input:checked")).map((c) => c.value);
  if (S.runData) { drawRunPlot(); return; }
  S.series.clear();
  const r = await send({ op: "plot", vars: S.plotVars });
  $("plot-info").textContent = r.type === "reply" ? (S.plotVars.length ? `${S.plotVars.join(", ")} at ${r.result.rate} Hz` : "")
    : r.message;
  const p = plotter(); p.window = 20; p.series = []; p.request();
}

function elementNames(name) {
  const v = S.live && S.live.describe.variables.find((x) => x.name === name);
  return v && v.elements ? v.elements : null;
}

function addSamples(samples) {
  for (const [t, values] of samples) {
    for (const [name, v] of Object.entries(values)) {
      const arr = Array.isArray(v) ? v : [v];
      const names = elementNames(name);
      arr.forEach((x, i) => {
        const key = arr.length > 1 ? `${name}[${names && names[i] ? names[i] : i}]` : name;
        if (!S.series.has(key)) S.series.set(key, []);
        const pts = S.series.get(key);
        pts.push([t, typeof x === "boolean" ? (x ? 1 : 0) : x]);
        if (pts.length > 20000) pts.splice(0, pts.length - 15000);
      });
    }
  }
  const p = plotter();
  p.series = Array.from(S.series.entries()).map(([label, points], i) => ({ label, points, color: PLOT_COLORS[i % PLOT_COLORS.length] }));
  p.marks = S.marks;
  p.request();
}

// --- a finished run ----------------------------------------------------------------------------

async function loadRun() {
  let run;
  try { run = await api("run"); } catch (e) { banner("the run log: " + e.message, "bad"); return; }
  S.runData = run;
  document.body.classList.add("run");
  $("plot-box").hidden = false;
  $("plot-title").textContent = `Run ${run.file}`;
  $("plot-info").textContent = `${run.application || ""}, ${run.clock || ""} clock, ${run.rows} rows` +
    (run.shown_rows < run.rows ? ` (every ${Math.ceil(run.rows / run.shown_rows)}th shown)` : "") +
    (run.complete === false ? ", incomplete" : "") + (run.end ? `, ${run.end.reason || ""}` : "");
  const vars = [...new Set(run.columns.map((c) => c.variable))];
  const box = $("plot-vars");
  box.replaceChildren();
  const want = vars.filter((v) => /^q_err|^q$/.test(v)).slice(0, 2);
  for (const v of vars) {
    const cb = el("input", { type: "checkbox", value: v, checked: want.includes(v), "data-var": v });
    cb.addEventListener("change", choosePlot);
    box.append(el("label", { class: "var" }, cb, " " + v));
  }
  S.marks = run.transitions.filter((t) => t.from !== "start" || t.time > 0)
    .map((t) => ({ t: t.time, label: run.transitions.some((u) => u.subsystem !== t.subsystem) ? `${t.subsystem}: ${t.to}` : t.to,
                   kind: "transition" }));
  $("events").replaceChildren();
  for (const t of run.transitions) addEvent({ kind: "transition", time: t.time, cycle: t.cycle, text: `${t.subsystem}: ${t.from} -> ${t.to}` });
  for (const a of run.operator_actions) {   // each also marks the plot (addEvent)
    addEvent({ kind: "command", time: a.time, cycle: a.cycle, status: a.status,
               text: `${actionText(a)}: ${a.status}${a.why ? " (" + a.why + ")" : ""}` });
  }
  S.frames = run.frames || [];
  $("frame-box").hidden = !S.frames.length;
  if (S.frames.length) onCursor(S.frames[0].time);
  const app = run.application && docIdOf("application", run.application);
  if (app) { S.stripId = app; drawStrip(); }
  choosePlot();
}

// An operator action of the run log's metadata (its "text", else its parts).
function actionText(a) {
  if (a.text) return a.text;
  const target = a.task ? " " + a.task + (a.modifier ? "." + a.modifier : "") : "";
  return `${a.action || "?"}${target}${a.values !== undefined ? " = " + valueText(a.values) : ""}`;
}

function drawRunPlot() {
  const run = S.runData, p = plotter();
  p.window = null;
  p.series = run.columns.filter((c) => S.plotVars.includes(c.variable)).map((c, i) => ({
    label: c.element !== null && c.element !== undefined && c.name !== c.variable ? c.name : c.variable,
    color: PLOT_COLORS[i % PLOT_COLORS.length], points: run.time.map((t, k) => [t, c.values[k]]) }));
  p.marks = S.marks;
  p.request();
}

function onCursor(t) {
  if (!S.frames.length) return;
  let best = S.frames[0];
  for (const f of S.frames) { if (f.time <= t + 1e-9) best = f; else break; }
  const img = $("frame");
  const src = `/api/frame/${encodeURIComponent(best.name)}?token=${encodeURIComponent(TOKEN)}`;
  if (img.getAttribute("src") !== src) img.setAttribute("src", src);
  $("frame-cap").textContent = `${best.name}: t = ${best.time.toFixed(3)} s${best.job ? ", job " + best.job : ""}`;
}

// --- files changed on disk ----------------------------------------------------------------------

let changeTimer = null;
function onChanged(paths) {
  clearTimeout(changeTimer);
  changeTimer = setTimeout(async () => {
    try { const p = await api("project"); S.docs = p.documents; } catch (e) { return; }
    if (S.docId && !S.docs.find((d) => d.id === S.docId)) { S.docId = null; S.doc = null; $("canvas").replaceChildren(); }
    if (S.stripId && !S.docs.find((d) => d.id === S.stripId)) { S.stripId = null; S.strip = null; }
    drawDocList();
    await drawStrip();
    await drawCanvas();
    if (!S.docId) showDiagnostics(S.strip);
    document.body.dataset.redrawn = String(Date.now());
  }, 50);
}

// --- start -----------------------------------------------------------------------------------------

function start() {
  $("filter").addEventListener("input", drawDocList);
  $("connect").addEventListener("submit", async (e) => {
    e.preventDefault();
    const address = $("address").value.trim();
    if (!address) { banner("give the program's socket (it printed 'onika: serving on ...')", "warn"); return; }
    $("conn").textContent = "attaching...";
    const r = await send({ op: "attach", address });
    if (r.type !== "reply") { $("conn").textContent = "not attached"; banner(r.message, "bad"); }
  });
  $("detach-btn").addEventListener("click", () => send({ op: "detach" }));
  $("pause").addEventListener("click", () => command("pause", {}));
  $("resume").addEventListener("click", () => command("resume", {}));
  $("step").addEventListener("click", () => command("step", { n: Math.max(1, parseInt($("step-n").value, 10) || 1) }));
  $("stop").addEventListener("click", () => command("stop", {}));
  $("source-close").addEventListener("click", () => { $("source-box").hidden = true; });
  $("subsystem").addEventListener("change", () => { if (S.live) onStatus(); });
  if (!TOKEN) banner("this page needs the token: open the address that 'onika view' printed", "bad");
  connectWs();
  loadProject();
}

document.addEventListener("DOMContentLoaded", start);
