// The workbench's plot: lines over the program's time on a <canvas>, with
// vertical marks (job transitions, operator actions) and a cursor. Small and
// plain on purpose: no library is fetched or bundled.
"use strict";

const PLOT_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                     "#7f7f7f", "#bcbd22"];

class OnikaPlot {
  constructor(canvas, onCursor) {
    this.canvas = canvas;
    this.series = [];          // [{label, color, points: [[t, v], ...]}]
    this.marks = [];           // [{t, label, kind: "transition"|"action"|"bad"}]
    this.window = null;        // seconds shown, ending at the last point; null: everything
    this.cursorT = null;
    this.onCursor = onCursor || null;
    this.pending = false;
    canvas.addEventListener("mousemove", (e) => this.hover(e));
    canvas.addEventListener("mouseleave", () => { this.cursorT = null; this.request(); });
    new ResizeObserver(() => this.request()).observe(canvas);
  }

  request() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  range() {
    let t0 = Infinity, t1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const s of this.series) {
      if (s.points.length) { t0 = Math.min(t0, s.points[0][0]); t1 = Math.max(t1, s.points[s.points.length - 1][0]); }
    }
    if (!isFinite(t0)) return null;
    if (this.window !== null) t0 = Math.max(t0, t1 - this.window);
    for (const s of this.series) {
      for (const [t, v] of s.points) {
        if (t < t0 || v === null || !isFinite(v)) continue;
        if (v < y0) y0 = v;
        if (v > y1) y1 = v;
      }
    }
    if (!isFinite(y0)) { y0 = -1; y1 = 1; }
    if (y1 - y0 < 1e-12) { const c = y0; y0 = c - (Math.abs(c) * 0.1 || 1); y1 = c + (Math.abs(c) * 0.1 || 1); }
    const pad = (y1 - y0) * 0.06;
    if (t1 - t0 < 1e-9) t1 = t0 + 1;
    return { t0, t1, y0: y0 - pad, y1: y1 + pad };
  }

  layout() {
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth || 600, h = c.clientHeight || 260;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
    }
    return { w, h, dpr, left: 64, right: 12, top: 26, bottom: 30 };
  }

  hover(e) {
    const r = this.range();
    if (!r) return;
    const L = this.layout(), rect = this.canvas.getBoundingClientRect();
    const x = e.clientX - rect.left;
    const f = (x - L.left) / (L.w - L.left - L.right);
    if (f < 0 || f > 1) return;
    this.cursorT = r.t0 + f * (r.t1 - r.t0);
    if (this.onCursor) this.onCursor(this.cursorT);
    this.request();
  }

  draw() {
    const L = this.layout(), g = this.canvas.getContext("2d");
    g.setTransform(L.dpr, 0, 0, L.dpr, 0, 0);
    g.clearRect(0, 0, L.w, L.h);
    g.font = "12px 'DejaVu Sans', sans-serif";
    const r = this.range();
    const pw = L.w - L.left - L.right, ph = L.h - L.top - L.bottom;
    g.strokeStyle = "#b0b0b0"; g.lineWidth = 1;
    g.strokeRect(L.left, L.top, pw, ph);
    if (!r) {
      g.fillStyle = "#666"; g.fillText("no samples yet: choose variables above", L.left + 12, L.top + 24);
      return;
    }
    const X = (t) => L.left + (t - r.t0) / (r.t1 - r.t0) * pw;
    const Y = (v) => L.top + (1 - (v - r.y0) / (r.y1 - r.y0)) * ph;
    // grid and ticks
    g.fillStyle = "#333"; g.strokeStyle = "#ececec";
    for (const v of ticks(r.y0, r.y1, 6)) {
      const y = Y(v); g.beginPath(); g.moveTo(L.left, y); g.lineTo(L.left + pw, y); g.stroke();
      g.textAlign = "right"; g.textBaseline = "middle"; g.fillText(fmt(v), L.left - 6, y);
    }
    for (const t of ticks(r.t0, r.t1, 8)) {
      const x = X(t); g.beginPath(); g.moveTo(x, L.top); g.lineTo(x, L.top + ph); g.stroke();
      g.textAlign = "center"; g.textBaseline = "top"; g.fillText(fmt(t), x, L.top + ph + 5);
    }
    g.textAlign = "right"; g.textBaseline = "top"; g.fillText("time (s)", L.left + pw, L.top + ph + 17);
    // marks
    g.save(); g.beginPath(); g.rect(L.left, L.top, pw, ph); g.clip();
    // labels of marks close together go on rows of their own, so that they do not overlap
    const rows = [];
    for (const m of [...this.marks].sort((a, b) => a.t - b.t)) {
      if (m.t < r.t0 || m.t > r.t1) continue;
      const x = X(m.t);
      const wide = g.measureText(m.label).width + 8;
      let row = rows.findIndex((end) => end < x);
      if (row < 0) { row = rows.length; rows.push(0); }
      rows[row] = x + wide;
      g.strokeStyle = m.kind === "transition" ? "#555" : (m.kind === "bad" ? "#c00000" : "#b35900");
      g.setLineDash(m.kind === "transition" ? [5, 4] : [2, 3]);
      g.beginPath(); g.moveTo(x, L.top); g.lineTo(x, L.top + ph); g.stroke();
      g.setLineDash([]);
      g.fillStyle = g.strokeStyle; g.textAlign = "left"; g.textBaseline = "top";
      g.fillText(m.label, x + 3, L.top + 3 + 14 * (row % 6));
    }
    // lines
    for (const s of this.series) {
      g.strokeStyle = s.color; g.lineWidth = 1.6; g.beginPath();
      let up = true;
      for (const [t, v] of s.points) {
        if (t < r.t0 || v === null || !isFinite(v)) { up = true; continue; }
        const x = X(t), y = Y(v);
        if (up) { g.moveTo(x, y); up = false; } else g.lineTo(x, y);
      }
      g.stroke();
    }
    g.restore();
    // legend
    let lx = L.left + 4;
    g.textAlign = "left"; g.textBaseline = "middle";
    for (const s of this.series) {
      g.fillStyle = s.color; g.fillRect(lx, 8, 14, 4);
      g.fillStyle = "#222"; g.fillText(s.label, lx + 18, 10);
      lx += 26 + g.measureText(s.label).width;
      if (lx > L.w - 60) break;
    }
    // cursor
    if (this.cursorT !== null && this.cursorT >= r.t0 && this.cursorT <= r.t1) {
      const x = X(this.cursorT);
      g.strokeStyle = "#000"; g.lineWidth = 1; g.beginPath(); g.moveTo(x, L.top); g.lineTo(x, L.top + ph); g.stroke();
      g.fillStyle = "#000"; g.textAlign = "left"; g.textBaseline = "bottom";
      g.fillText("t = " + this.cursorT.toFixed(3) + " s", Math.min(x + 4, L.left + pw - 90), L.top + ph - 4);
    }
  }
}

function ticks(a, b, n) {
  const span = b - a, raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((k) => k * p).find((s) => span / s <= n) || raw;
  const out = [];
  for (let v = Math.ceil(a / step) * step; v <= b + 1e-12; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function fmt(v) {
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(1);
  return String(Math.round(v * 1000) / 1000);
}
