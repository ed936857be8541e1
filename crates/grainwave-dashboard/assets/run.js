// grainwave run --serve: progress, energy ledger, walls, sensors, front, space–time map.
"use strict";
(() => {
  const { $, el, num } = GW;
  let meta = null, frames = [], front = null, sensorPlots = null;
  const E_TERMS = [["kinetic_j", "kinetic"], ["rotational_j", "rotational"], ["elastic_j", "elastic"], ["gravity_j", "gravity"], ["wall_j", "walls"], ["total_j", "total"], ["work_in_j", "work in"], ["dissipated_j", "dissipated"]];
  const tAxis = { scales: { x: { time: false } } };
  const energy = GW.plot($("#energy"), { xlabel: "t [s]", uplot: Object.assign({ axes: [{ label: "t [s]" }, { label: "J" }] }, tAxis) });
  const drift = GW.plot($("#drift"), { xlabel: "t [s]", uplot: Object.assign({ axes: [{ label: "t [s]" }, { label: "relative error" }] }, tAxis) });
  const walls = GW.plot($("#walls"), { xlabel: "t [s]", uplot: Object.assign({ axes: [{ label: "t [s]" }, { label: "normal force [N]" }] }, tAxis) });
  const frontPlot = GW.plot($("#front"), { xlabel: "arrival [s]", uplot: Object.assign({ axes: [{ label: "arrival time [s]" }, { label: "distance [m]" }] }, tAxis) });

  function setupSensors() {
    const host = $("#sensors");
    host.replaceChildren();
    sensorPlots = [];
    $("#sensors-none").hidden = meta.sensors.length > 0;
    meta.sensors.forEach((s) => {
      const box = el("div", { class: "plot" });
      host.append(el("h2", { textContent: `${s.name} [${s.unit}]`, class: "muted" }), box);
      sensorPlots.push(GW.plot(box, { xlabel: "t [s]", height: 200, uplot: Object.assign({ axes: [{ label: "t [s]" }, { label: s.unit }], legend: { show: false } }, tAxis) }));
    });
  }

  const redraw = GW.throttled(() => {
    if (!meta || frames.length === 0) return;
    if (!sensorPlots) setupSensors();
    const f = frames[frames.length - 1];
    const t = frames.map((x) => x.time_s);
    const frac = (f.step - meta.start_step) / Math.max(1, meta.steps - meta.start_step);
    $("#bar").style.width = `${(100 * f.step / meta.steps).toFixed(1)}%`;
    const end = f.eta_s == null ? "–" : new Date(Date.now() + 1000 * f.eta_s).toLocaleTimeString();
    const kv = [["step", `${f.step} / ${meta.steps}`], ["done", `${(100 * f.step / meta.steps).toFixed(1)} %`], ["t", `${num(f.time_s, 4)} s of ${num(meta.duration_s, 4)} s`],
      ["elapsed", GW.duration(f.elapsed_s)], ["left", f.eta_s == null ? "–" : GW.duration(f.eta_s)], ["expected end", end]];
    $("#progress").replaceChildren(...kv.map(([k, v]) => el("span", { "data-key": k }, el("b", { textContent: k + ": " }), v)));
    $("#progress").dataset.fraction = String(frac);
    energy.update([t].concat(E_TERMS.map(([k]) => frames.map((x) => x.energy[k]))), E_TERMS.map(([, l], k) => GW.line(l, GW.palette[k], k === 5 ? 2.5 : 1.5)));
    drift.update([t, frames.map((x) => x.energy.relative_error)], [GW.line("relative error", "#b3261e", 2)]);
    $("#drift-now").textContent = `now ${num(f.energy.relative_error, 3)}`;
    $("#walls-none").hidden = meta.walls.length > 0;
    if (meta.walls.length) walls.update([t].concat(meta.walls.map((_, k) => frames.map((x) => x.walls[k]))), meta.walls.map((w, k) => GW.line(w, GW.palette[k % 10], 1.5)));
    // each frame carries the sensor samples recorded since the one before
    sensorPlots.forEach((p, k) => {
      const d = { t: [], v: [] };
      frames.forEach((x) => { const s = (x.sensors || [])[k]; if (s) { d.t.push(...s.t); d.v.push(...s.v); } });
      if (d.t.length) p.update([d.t, d.v], [GW.line(meta.sensors[k].name, GW.palette[k % 10], 1.2)]);
    });
    $("#front-none").hidden = !!meta.slabs;
    if (front && front.arrivals.length) {
      const a = front.arrivals;
      const series = [{ x: a.map((p) => p[1]), y: a.map((p) => p[0]) }];
      const labels = [GW.scatter("slab arrivals", "#1f6fb2", 6)];
      if (front.fit) { const [v, x0] = front.fit; const ts = [a[0][1], a[a.length - 1][1]]; series.push({ x: ts, y: ts.map((s) => x0 + v * s) }); labels.push(GW.line("least squares", "#d9480f", 2)); }
      frontPlot.update(GW.aligned(series), labels);
      const s = $("#front-speed");
      s.textContent = front.speed_m_per_s == null ? `${a.length} slab(s) reached` : `${num(front.speed_m_per_s, 5)} m/s (live estimate over ${a.length} slabs; the summary's is final)`;
      s.dataset.speed = front.speed_m_per_s ?? "";
    }
    drawMap();
  }, 300);

  function drawMap() {
    const c = $("#map");
    $("#map-none").hidden = !!meta.slabs;
    const rows = [];
    frames.forEach((f) => (f.slab_rows || []).forEach(([t, v]) => rows.push({ t, v })));
    if (!meta.slabs || rows.length === 0) return;
    const ctx = c.getContext("2d");
    const n = meta.slabs.distances_m.length;
    const w = c.width, h = c.height;
    const base = rows[0].v;
    let peak = 0;
    rows.forEach((r) => r.v.forEach((x, k) => { peak = Math.max(peak, Math.abs(x - base[k])); }));
    $("#map-scale").textContent = `${meta.slabs.quantity}, change from t = 0; full colour = ${num(peak, 3)} ${meta.slabs.unit}; time → (0 to ${num(meta.duration_s, 3)} s), distance ↑`;
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
    rows.forEach((r, i) => {
      // each row fills the time up to the next one
      const x = Math.floor(w * r.t / meta.duration_s);
      const x1 = i + 1 < rows.length ? Math.ceil(w * rows[i + 1].t / meta.duration_s) : x + 2;
      const cw = Math.max(1, x1 - x);
      r.v.forEach((v, k) => {
        const s = peak > 0 ? Math.min(1, Math.abs(v - base[k]) / peak) : 0;
        const g = Math.round(255 * (1 - s));
        ctx.fillStyle = `rgb(255,${g},${Math.round(g * 0.6)})`;
        ctx.fillRect(x, h - (k + 1) * h / n, cw, Math.ceil(h / n));
      });
    });
  }

  GW.connect({
    reset() { meta = null; frames = []; front = null; sensorPlots = null; $("#sensors").replaceChildren(); },
    meta(m) {
      meta = m;
      $("#title").textContent = m.scenario;
      $("#about").textContent = `${m.description} · ${m.particles} particles in ${m.dimension}-D · ${m.steps} steps of ${num(m.dt_s, 4)} s · ${m.threads} thread(s)`;
      sensorPlots = null;
      redraw();
    },
    frame(f) { frames.push(f); redraw(); },
    front(fr) { front = fr; redraw(); },
    done(d) {
      const box = $("#done");
      box.dataset.ok = d.ok ? "1" : "0";
      box.replaceChildren(el("p", { class: d.ok ? "" : "bad", textContent: d.ok ? `finished: ${d.text}` : `failed: ${d.error}` }));
      $("#downloads").replaceChildren(...(d.downloads || []).map((n) => el("a", { href: `/download/${encodeURIComponent(n)}`, textContent: n, download: n })).flatMap((a) => [a, " "]));
    },
  });
})();
