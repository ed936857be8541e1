// grainwave dashboard: what both pages share (the event stream, numbers, tables, plots).
"use strict";
const GW = (() => {
  const $ = (sel) => document.querySelector(sel);
  const el = (tag, attrs, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v; else if (k.startsWith("data-")) e.setAttribute(k, v); else e[k] = v;
    }
    for (const k of kids) e.append(k);
    return e;
  };
  // a number with `digits` significant digits, trailing zeros of the fraction dropped; "–" for none
  const num = (v, digits = 4) => {
    if (v === null || v === undefined || !isFinite(v)) return "–";
    const trim = (m) => (m.includes(".") ? m.replace(/0+$/, "").replace(/\.$/, "") : m);
    const s = Number(v).toPrecision(digits);
    if (s.includes("e")) { const [m, e] = s.split("e"); return trim(m) + "e" + e.replace("+", ""); }
    return trim(s);
  };
  const us = (s) => (s === null || s === undefined) ? "–" : num(s * 1e6, 5) + " µs";
  const duration = (s) => {
    if (!isFinite(s)) return "–";
    s = Math.max(0, s);
    const h = Math.floor(s / 3600), m = Math.floor(s / 60) % 60, r = Math.floor(s % 60);
    return (h ? h + " h " : "") + (h || m ? m + " min " : "") + r + " s";
  };
  // the event stream: handlers[kind](data); `reset` clears, `caught_up` follows the
  // history, `end` marks the work over. `?snapshot=1` stops listening once caught up (a
  // still page for screenshots).
  const query = new URLSearchParams(location.search);
  function connect(handlers) {
    const conn = $("#conn");
    const set = (cls, text) => { if (conn) { conn.className = cls; conn.textContent = text; } };
    const es = new EventSource("/events");
    const stop = (why) => { es.close(); set("ended", why); document.body.dataset.stopped = "1"; };
    es.addEventListener("caught_up", () => { set("live", "live"); document.body.dataset.caughtUp = "1"; if (query.get("snapshot") === "1") stop("snapshot"); });
    es.addEventListener("end", () => { set("ended", "finished: the data stay on this page"); es.close(); document.body.dataset.ended = "1"; });
    es.addEventListener("error", () => { if (document.body.dataset.ended !== "1" && document.body.dataset.stopped !== "1") set("lost", "connection lost, retrying…"); });
    for (const [kind, f] of Object.entries(handlers)) {
      es.addEventListener(kind, (ev) => { try { f(JSON.parse(ev.data)); } catch (e) { console.error(kind, e); } });
    }
    return es;
  }
  // redraw at most every `ms` milliseconds
  function throttled(f, ms = 250) {
    let due = false;
    return () => { if (!due) { due = true; setTimeout(() => { due = false; f(); }, ms); } };
  }
  // merges [{x:[], y:[], id?:[]}] into uPlot's aligned data: one sorted x, a y column per
  // series; `data.ids[k][row]` is the id of series k's point at that row (for clicks)
  function aligned(series) {
    const xs = [];
    series.forEach((s, k) => s.x.forEach((x, i) => { if (isFinite(x) && isFinite(s.y[i])) xs.push([x, k, s.y[i], s.id ? s.id[i] : null]); }));
    xs.sort((a, b) => a[0] - b[0]);
    const out = [[]].concat(series.map(() => []));
    const ids = series.map(() => []);
    for (const [x, k, y, id] of xs) {
      const n = out[0].length;
      if (n > 0 && out[0][n - 1] === x && out[k + 1][n - 1] === null) { out[k + 1][n - 1] = y; ids[k][n - 1] = id; continue; }
      out[0].push(x);
      series.forEach((_, j) => { out[j + 1].push(j === k ? y : null); ids[j].push(j === k ? id : null); });
    }
    out.ids = ids;
    return out;
  }
  const palette = ["#1f6fb2", "#d9480f", "#2b8a3e", "#862e9c", "#c2255c", "#e67700", "#0b7285", "#495057", "#5c940d", "#364fc7"];
  // a uPlot in `host`, rebuilt when the series change; returns {update(data, series)}
  function plot(host, opts) {
    let u = null, key = "";
    const width = () => Math.max(300, host.clientWidth || 560);
    const api = {
      update(data, series, extra = {}) {
        const k = JSON.stringify(series.map((s) => s.label));
        if (!u || k !== key) {
          if (u) u.destroy();
          key = k;
          const o = Object.assign({ width: width(), height: opts.height || 260, series: [{ label: opts.xlabel }].concat(series) }, opts.uplot, extra);
          // tick labels with significant digits (uPlot's default rounds 2e-4 s to 0)
          o.axes = (o.axes || [{}, {}]).map((a, i) => Object.assign({ values: (u, vals) => vals.map((v) => (v == null ? "" : num(v, 3))) }, i === 1 ? { size: 70 } : {}, a));
          u = new uPlot(o, data, host);
        } else {
          u.setData(data);
        }
        api.u = u;
      },
    };
    window.addEventListener("resize", throttled(() => { if (u) u.setSize({ width: width(), height: opts.height || 260 }); }, 200));
    return api;
  }
  const scatter = (label, color, size = 5) => ({ label, stroke: color, fill: color, paths: () => null, points: { show: true, size, fill: color }, spanGaps: false });
  const line = (label, color, width = 1.5, dash) => ({ label, stroke: color, width, spanGaps: true, points: { show: false }, dash });
  // a sortable table: columns [{key, label, fmt}], rows of objects; onClick(row)
  function table(host, columns, onClick, pageSize = 100) {
    let rows = [], sortKey = null, desc = false, page = 0, selected = null;
    const head = el("tr");
    const tbody = el("tbody");
    const info = el("span", { class: "muted" });
    const prev = el("button", { textContent: "◀", onclick: () => { page = Math.max(0, page - 1); render(); } });
    const next = el("button", { textContent: "▶", onclick: () => { page += 1; render(); } });
    columns.forEach((c) => {
      const th = el("th", { textContent: c.label, title: "sort" });
      th.onclick = () => { if (sortKey === c.key) desc = !desc; else { sortKey = c.key; desc = false; } render(); };
      c.th = th;
      head.append(th);
    });
    host.append(el("div", { class: "pager" }, prev, next, info), el("table", {}, el("thead", {}, head), tbody));
    function sorted() {
      if (sortKey === null) return rows;
      const v = (r) => { const x = r[sortKey]; return x === null || x === undefined ? -Infinity : x; };
      return rows.slice().sort((a, b) => { const p = v(a), q = v(b); const c = p < q ? -1 : p > q ? 1 : 0; return desc ? -c : c; });
    }
    function render() {
      const all = sorted();
      const pages = Math.max(1, Math.ceil(all.length / pageSize));
      page = Math.min(page, pages - 1);
      columns.forEach((c) => { c.th.className = c.key === sortKey ? (desc ? "sorted-desc" : "sorted-asc") : ""; });
      tbody.replaceChildren(...all.slice(page * pageSize, (page + 1) * pageSize).map((r) => {
        const tr = el("tr", { "data-index": String(r.index) });
        if (r.rejected) tr.className = "rejected";
        if (r.index === selected) tr.classList.add("selected");
        columns.forEach((c) => tr.append(el("td", { textContent: c.fmt ? c.fmt(r[c.key], r) : (r[c.key] ?? "") })));
        tr.onclick = () => { selected = r.index; render(); onClick && onClick(r); };
        return tr;
      }));
      info.textContent = `${all.length} row${all.length === 1 ? "" : "s"}, page ${page + 1} of ${pages}`;
    }
    return { set(r) { rows = r; render(); }, select(i) { selected = i; render(); }, render };
  }
  return { $, el, num, us, duration, connect, throttled, aligned, palette, plot, scatter, line, table };
})();
