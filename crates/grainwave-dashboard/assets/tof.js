// grainwave tof --watch --serve: records, arrivals, speed against amplitude, live.
"use strict";
(() => {
  const { $, el, num, us } = GW;
  let meta = {}, records = [], skipped = [], fits = null, shown = null, arrivals = [], cloudData = null;
  const flagsText = (f) => (f && f.length ? f.join("; ") : "");
  const table = GW.table($("#records"), [
    { key: "index", label: "#" },
    { key: "file", label: "file" },
    { key: "time_s", label: "time", fmt: (v, r) => r.time_text || num(v, 6) },
    { key: "phase", label: "phase", fmt: (v) => v ?? "" },
    { key: "pressure", label: "pressure", fmt: (v) => num(v) },
    { key: "amplitude", label: "amplitude", fmt: (v) => num(v) },
    { key: "tof_s", label: "TOF", fmt: (v) => us(v) },
    { key: "speed_m_per_s", label: "speed [m/s]", fmt: (v) => num(v, 5) },
    { key: "snr", label: "SNR (A, B)", fmt: (v, r) => `${num(r.snr_a, 3)}, ${num(r.snr_b, 3)}` },
    { key: "flags_text", label: "flags / why rejected" },
  ], (r) => load(r.index));
  const waves = GW.plot($("#waves"), { xlabel: "t [µs]", height: 300, uplot: { scales: { x: { time: false } }, axes: [{ label: "t after trigger [µs]" }, { label: "signal" }] } });
  const cloud = GW.plot($("#cloud"), { xlabel: "amplitude", height: 320, uplot: {
    scales: { x: { time: false, distr: 3 }, y: { distr: 3 } },
    axes: [{ label: "amplitude" }, { label: "speed [m/s]" }],
    hooks: { draw: [drawErrorBars] },
    cursor: { dataIdx: (u, s, i) => i },
  } });
  const vtime = GW.plot($("#vtime"), { xlabel: "time", height: 260, uplot: { scales: { x: { time: false } }, axes: [{ label: "record time [s]" }, { label: "speed [m/s]" }] } });
  const vpressure = GW.plot($("#vpressure"), { xlabel: "pressure", height: 220, uplot: { scales: { x: { time: false } }, axes: [{ label: "pressure" }, { label: "speed [m/s]" }] } });

  function drawErrorBars(u) {
    if (!fits || !fits.bins) return;
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = "#111";
    ctx.lineWidth = 1.5 * devicePixelRatio;
    for (const b of fits.bins) {
      if (b.amplitude_mean == null || b.speed_mean == null) continue;
      const e = b.speed_sem ?? 0;
      const x = u.valToPos(b.amplitude_mean, "x", true);
      const y0 = u.valToPos(Math.max(b.speed_mean - e, b.speed_mean * 1e-3), "y", true);
      const y1 = u.valToPos(b.speed_mean + e, "y", true);
      ctx.beginPath(); ctx.moveTo(x, y0); ctx.lineTo(x, y1);
      ctx.moveTo(x - 4, y0); ctx.lineTo(x + 4, y0); ctx.moveTo(x - 4, y1); ctx.lineTo(x + 4, y1);
      ctx.stroke();
    }
    ctx.restore();
  }

  const redraw = GW.throttled(() => {
    $("#n-records").textContent = `(${records.length})`;
    table.set(records);
    // the cloud: usable points, rejected points, bin means, fitted laws
    const use = records.filter((r) => r.usable && r.amplitude > 0 && r.speed_m_per_s > 0);
    const flagged = records.filter((r) => !r.usable && r.amplitude > 0 && r.speed_m_per_s > 0);
    const series = [{ x: use.map((r) => r.amplitude), y: use.map((r) => r.speed_m_per_s), id: use.map((r) => r.index) }];
    const labels = [GW.scatter("records", "#1f6fb2", 5)];
    if (flagged.length) { series.push({ x: flagged.map((r) => r.amplitude), y: flagged.map((r) => r.speed_m_per_s), id: flagged.map((r) => r.index) }); labels.push(GW.scatter("flagged", "#adb5bd", 4)); }
    if (fits) {
      const bins = fits.bins.filter((b) => b.amplitude_mean != null && b.speed_mean != null);
      if (bins.length) { series.push({ x: bins.map((b) => b.amplitude_mean), y: bins.map((b) => b.speed_mean) }); labels.push(GW.scatter("bin mean ± s.e.m.", "#111", 8)); }
      fits.fits.forEach((f, k) => { series.push({ x: f.curve[0], y: f.curve[1] }); labels.push(GW.line(f.model, GW.palette[(k + 1) % GW.palette.length], 2)); });
    }
    $("#n-points").textContent = fits ? `(${fits.n_points} points in the fits, amplitude in ${fits.amplitude_unit})` : "";
    if (use.length + flagged.length > 0) {
      cloudData = GW.aligned(series);
      cloud.update(cloudData, labels);
      if (cloud.u && !cloud.u.clickable) {
        // a click on a point shows that record's waveforms
        cloud.u.clickable = true;
        cloud.u.over.addEventListener("click", () => {
          const row = cloud.u.cursor.idx;
          if (row == null || !cloudData) return;
          const id = cloudData.ids.map((col) => col[row]).find((v) => v != null);
          if (id != null) load(id);
        });
      }
    }
    // speed against time, one series per flight phase
    const phases = [...new Set(records.map((r) => r.phase ?? "–"))];
    const byPhase = phases.map((p) => records.filter((r) => (r.phase ?? "–") === p && r.speed_m_per_s > 0 && r.time_s != null));
    const t0 = Math.min(...records.filter((r) => r.time_s != null).map((r) => r.time_s));
    if (byPhase.some((l) => l.length)) {
      vtime.update(GW.aligned(byPhase.map((l) => ({ x: l.map((r) => r.time_s - (meta.time_kind === "unix" ? t0 : 0)), y: l.map((r) => r.speed_m_per_s) }))),
        phases.map((p, k) => GW.scatter(phases.length === 1 && p === "–" ? "speed" : `phase ${p}`, GW.palette[k % GW.palette.length], 5)));
    }
    const withP = records.filter((r) => r.pressure != null && r.speed_m_per_s > 0);
    $("#vpressure-box").hidden = withP.length === 0;
    if (withP.length) vpressure.update(GW.aligned([{ x: withP.map((r) => r.pressure), y: withP.map((r) => r.speed_m_per_s) }]), [GW.scatter("speed", "#2b8a3e", 5)]);
    $("#n-skipped").textContent = `(${skipped.length})`;
    $("#skipped tbody").replaceChildren(...skipped.map((s) => el("tr", { class: "rejected" }, el("td", { textContent: s.file }), el("td", { textContent: s.reason }))));
  }, 300);

  function showFits() {
    const body = $("#fits tbody");
    body.replaceChildren(...fits.fits.map((f) => el("tr", { "data-model": f.model },
      el("td", { textContent: f.model }), el("td", { textContent: f.formula }),
      el("td", { textContent: f.params.map((p) => `${p.name} = ${num(p.value)} ± ${num(p.std_error, 2)}`).join(", ") }),
      el("td", { class: "exponent", textContent: f.exponent == null ? "–" : num(f.exponent, 4) }),
      el("td", { textContent: num(f.r_squared, 4) }), el("td", { textContent: String(f.n_points) }))));
    $("#fits-failed").textContent = fits.failed.map(([m, why]) => `${m}: ${why}`).join("; ");
  }

  function showWaves(w) {
    shown = w.index;
    table.select(w.index);
    $("#wave-file").textContent = `#${w.index} ${w.file}`;
    const a = w.arrivals_s;
    const arr = $("#wave-arrivals");
    arr.textContent = `arrivals A ${us(a[0])}, B ${us(a[1])}`;
    arr.dataset.arrivalA = a[0] ?? ""; arr.dataset.arrivalB = a[1] ?? "";
    const t = w.t_us;
    const cols = [t], labels = [];
    w.channels.forEach((c, k) => {
      cols.push(c.raw); labels.push(GW.line(`${c.name} raw`, GW.palette[2 * k] + "66", 1));
      cols.push(c.filtered); labels.push(GW.line(`${c.name} filtered`, GW.palette[2 * k], 1.5));
    });
    arrivals = a;
    waves.update(cols, labels, { hooks: { draw: [(u) => {
      const ctx = u.ctx; ctx.save(); ctx.setLineDash([6, 4]); ctx.lineWidth = 1.5 * devicePixelRatio;
      arrivals.forEach((s, k) => { if (s == null) return; const x = u.valToPos(s * 1e6, "x", true); ctx.strokeStyle = GW.palette[2 * k]; ctx.beginPath(); ctx.moveTo(x, u.bbox.top); ctx.lineTo(x, u.bbox.top + u.bbox.height); ctx.stroke(); });
      ctx.restore(); }] } });
    // open on the arrivals: from before A's to well after B's (drag to zoom, double-click for all)
    const ok = a.filter((s) => s != null);
    if (ok.length && t.length) {
      const lo = Math.min(...ok) * 1e6, hi = Math.max(...ok) * 1e6, span = Math.max(hi - lo, 1);
      waves.u.setScale("x", { min: Math.max(t[0], lo - span), max: Math.min(t[t.length - 1], hi + 2 * span) });
    }
  }

  async function load(i) {
    try {
      const r = await fetch(`/api/record/${i}`);
      const j = await r.json();
      if (!r.ok) { $("#wave-arrivals").textContent = j.error || `record ${i}: ${r.status}`; return; }
      showWaves(j);
    } catch (e) { $("#wave-arrivals").textContent = `record ${i}: ${e}`; }
  }

  GW.connect({
    reset() { meta = {}; records = []; skipped = []; fits = null; redraw(); },
    meta(m) {
      meta = m;
      $("#title").textContent = m.dir;
      $("#downloads").replaceChildren(...m.downloads.map((d) => el("a", { href: `/download/${encodeURIComponent(d)}`, textContent: d, download: d })).flatMap((a) => [a, " "]));
    },
    record(r) { r.flags_text = flagsText(r.flags); records.push(r); redraw(); },
    skipped(s) { skipped.push(s); redraw(); },
    fits(f) { fits = f; showFits(); redraw(); },
    last(w) { showWaves(w); },
    state(s) {
      const kv = [["seen", s.files_seen], ["analysed", s.analysed], ["rejected", s.skipped], ["passed over", s.passed_over],
        ["lag", s.lag_s == null ? "–" : num(s.lag_s, 3) + " s"], ["last error", s.last_error || "none"]];
      $("#state").replaceChildren(...kv.map(([k, v]) => el("span", { "data-key": k }, el("b", { textContent: k + ": " }), String(v))));
    },
  });
})();
