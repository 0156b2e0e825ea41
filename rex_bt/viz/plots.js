// Time series under the timeline (Foxglove-style plots on the replay's clock): one strip per
// series of REX_DATA.replay.series ({key, title, unit, pts: [[a, t_s, value], ...]}), drawn on
// the slider's scale so a strip's x is the clock; a cursor follows the clock and a click seeks.
// A "band" series (the tool in use) is drawn as coloured spans with their words.
var RexPlots = (function () {
  "use strict";
  const NS = "http://www.w3.org/2000/svg";
  const BAND = {scanner: "#7aa6e0", primary: "#e0a040", secondary: "#60c0a0"};
  function el(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmtValue(v, unit) {
    if (unit === "band") return String(v);
    return (Math.abs(v) >= 100 ? v.toFixed(0) : v.toFixed(3).replace(/\.?0+$/, "")) + " " + unit;
  }
  function create(box, series, duration, onSeek) {
    const rows = [];
    (series || []).forEach((s) => {
      const row = document.createElement("div");
      row.className = "rex-plot"; row.dataset.key = s.key;
      const label = document.createElement("span");
      label.className = "rex-plot-label";
      row.appendChild(label);
      const svg = el("svg", {viewBox: "0 0 1000 20", preserveAspectRatio: "none"}, row);
      const X = (a) => 1000 * a / (duration || 1);
      const pts = s.pts;
      if (s.unit === "band") {
        pts.forEach((p, i) => {
          const x0 = X(p[0]), x1 = i + 1 < pts.length ? X(pts[i + 1][0]) : 1000;
          el("rect", {x: x0, y: 2, width: Math.max(0.5, x1 - x0), height: 16,
            fill: BAND[p[2]] || "#bbb"}, svg);
        });
      } else if (pts.length) {
        const vals = pts.map((p) => p[2]);
        const lo = Math.min(0, ...vals), hi = Math.max(...vals, lo + 1e-9);
        const Y = (v) => 18 - 16 * (v - lo) / (hi - lo);
        let d = "M0," + Y(pts[0][2]);
        pts.forEach((p, i) => { d += "H" + X(p[0]).toFixed(2) + "V" + Y(p[2]).toFixed(2); });
        d += "H1000";
        el("path", {d, fill: "none", stroke: "#2050b0", "stroke-width": 1.5,
          "vector-effect": "non-scaling-stroke"}, svg);
      }
      const cursor = el("line", {x1: 0, x2: 0, y1: 0, y2: 20, stroke: "#c05000",
        "stroke-width": 1.5, "vector-effect": "non-scaling-stroke"}, svg);
      svg.addEventListener("click", (ev) => {
        const r = svg.getBoundingClientRect();
        onSeek(duration * (ev.clientX - r.left) / (r.width || 1));
      });
      box.appendChild(row);
      rows.push({s, label, cursor, X});
    });
    function update(a) {
      rows.forEach(({s, label, cursor, X}) => {
        cursor.setAttribute("x1", X(a)); cursor.setAttribute("x2", X(a));
        let cur = null;
        for (const p of s.pts) { if (p[0] <= a + 1e-6) cur = p; else break; }
        label.textContent = s.title + ": " + (cur ? fmtValue(cur[2], s.unit) : "\u2013");
      });
    }
    return {update};
  }
  return {create};
})();
