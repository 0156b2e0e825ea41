// The behaviour tree as SVG boxes coloured by status, as in Groot2: children top to bottom in
// tick order, zoom (wheel, +/-), pan (drag), fit, search by name, and subtrees that are idle and
// off the running path collapsed until someone opens them. RexTree.create(container, nodes,
// opts) -> {update(letters, feedback), ...}; `nodes` is the runner's `tree_shape` list (pre-order
// {i, p, name, kind, cls}); `letters` one of R/S/F/I per node. Every node is a
// <g class="rex-node" data-name data-id data-status> in pre-order (collapsed ones hidden); the
// small box at a composite's right end opens or closes it; a click on a node calls
// opts.onSelect(node) (the recording shows its history there).
var RexTree = (function () {
  "use strict";
  const NS = "http://www.w3.org/2000/svg";
  const STATUS = {R: "RUNNING", S: "SUCCESS", F: "FAILURE", I: "INVALID"};
  const FILL = {RUNNING: "#ffb020", SUCCESS: "#6cc070", FAILURE: "#e05050", INVALID: "#eeeeee"};
  const COMPOSITE = /Sequence|Fallback|Parallel|Decorator/;
  const GLYPH = {ReactiveSequence: "\u2192 ", Sequence: "\u2192 ", ReactiveFallback: "? ",
                 Fallback: "? ", Parallel: "\u21c9 ", Decorator: "\u25c7 "};
  const FONT_PX = 12, ROW_PX = 24, BOX_H = 19, GAP_X = 26, CHAR_PX = 6.6;

  function el(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  function create(container, nodes, opts) {
    opts = opts || {};
    const kids = nodes.map(() => []);
    nodes.forEach((n) => { if (n.p >= 0) kids[n.p].push(n.i); });
    const chosen = {};  // node -> true (open) / false (closed), set by a person: never overridden
    let letters = "I".repeat(nodes.length), feedback = {}, view = {k: 1, x: 4, y: 4};
    let query = "", selected = -1, collapsed = new Set();
    container.innerHTML = "";
    container.classList.add("rex-tree-host");
    const tools = document.createElement("div");
    tools.className = "rex-tree-tools";
    tools.innerHTML = '<button data-z="in" title="zoom in">+</button>'
      + '<button data-z="out" title="zoom out">\u2212</button>'
      + '<button data-z="fit" title="fit the tree">fit</button>'
      + '<button data-z="one" title="labels at full size">1:1</button>'
      + '<input class="rex-tree-search" type="search" placeholder="search nodes">';
    container.appendChild(tools);
    const svg = el("svg", {"class": "rex-tree", "font-family": "sans-serif",
      "font-size": String(FONT_PX), width: "100%", height: "100%"}, container);
    const world = el("g", {"class": "rex-world"}, svg);
    const edgeLayer = el("g", {"class": "rex-edges"}, world);
    const nodeLayer = el("g", {"class": "rex-nodes"}, world);
    const parts = nodes.map((n) => {
      const g = el("g", {"class": "rex-node", "data-name": n.name, "data-id": String(n.i),
        "data-kind": n.kind, "data-status": "INVALID"}, nodeLayer);
      const title = el("title", {}, g);
      const round = COMPOSITE.test(n.kind) ? 3 : 8;
      const rect = el("rect", {rx: round, ry: round, height: BOX_H, stroke: "#555"}, g);
      const text = el("text", {x: 6, y: 14}, g);
      let toggle = null;
      if (kids[n.i].length) {
        toggle = el("text", {"class": "rex-toggle", y: 14, "font-weight": "bold"}, g);
        toggle.addEventListener("click", (ev) => {
          ev.stopPropagation();
          chosen[n.i] = collapsed.has(n.i);
          layout();
        });
      }
      g.addEventListener("click", (ev) => {
        ev.stopPropagation();
        selected = n.i;
        paint();
        if (opts.onSelect) opts.onSelect(n);
      });
      return {g, rect, text, title, toggle, w: 40, x: 0, y: 0, edge: null};
    });
    nodes.forEach((n) => {
      if (n.p >= 0) parts[n.i].edge = el("path", {fill: "none", stroke: "#999"}, edgeLayer);
    });

    function onRunningPath(i) {  // running itself, or a running node lies below it
      if (letters[i] === "R") return true;
      return kids[i].some(onRunningPath);
    }
    function idle(i) { return letters[i] === "I" && kids[i].every(idle); }
    function matches(i) { return query && nodes[i].name.toLowerCase().includes(query); }
    function hasMatch(i) { return kids[i].some((c) => matches(c) || hasMatch(c)); }
    function autoCollapsed() {
      const out = new Set();
      nodes.forEach((n) => {
        if (!kids[n.i].length) return;
        if (chosen[n.i] !== undefined) { if (!chosen[n.i]) out.add(n.i); return; }
        if (hasMatch(n.i)) return;  // a search opens the way to what it found
        if (opts.collapse ? opts.collapse(n) : (idle(n.i) && !onRunningPath(n.i))) out.add(n.i);
      });
      return out;
    }
    function hidden(i) {
      for (let p = nodes[i].p; p >= 0; p = nodes[p].p) if (collapsed.has(p)) return true;
      return false;
    }

    function layout() {
      collapsed = autoCollapsed();
      const depthW = [];
      nodes.forEach((n) => {
        const part = parts[n.i];
        const more = collapsed.has(n.i) ? " [+" + kids[n.i].length + "]" : "";
        part.text.textContent = (GLYPH[n.kind] || "") + n.name + more;
        part.w = Math.max(40, CHAR_PX * part.text.textContent.length + 14 + (part.toggle ? 14 : 0));
        part.rect.setAttribute("width", part.w);
        if (part.toggle) {
          part.toggle.setAttribute("x", part.w - 13);
          part.toggle.textContent = collapsed.has(n.i) ? "+" : "\u2212";
        }
        let d = 0;
        for (let p = n.p; p >= 0; p = nodes[p].p) d++;
        part.depth = d;
        if (!hidden(n.i)) depthW[d] = Math.max(depthW[d] || 0, part.w);
      });
      const colX = [0];
      for (let d = 1; d < depthW.length; d++) colX[d] = colX[d - 1] + (depthW[d - 1] || 0) + GAP_X;
      let row = 0;
      function place(i) {  // children in tick order, top to bottom; a parent beside its first
        const part = parts[i], open = kids[i].filter(() => !collapsed.has(i));
        part.x = colX[part.depth];
        if (!open.length) { part.y = row * ROW_PX; row++; return; }
        open.forEach(place);
        part.y = parts[open[0]].y;
      }
      place(0);
      let width = 0;
      nodes.forEach((n) => {
        const part = parts[n.i], off = hidden(n.i);
        part.g.style.display = off ? "none" : "";
        if (part.edge) part.edge.style.display = off ? "none" : "";
        if (off) return;
        width = Math.max(width, part.x + part.w);
        part.g.setAttribute("transform", "translate(" + part.x + "," + part.y + ")");
        if (part.edge) {
          const pp = parts[n.p], x0 = pp.x + pp.w, y0 = pp.y + BOX_H / 2, y1 = part.y + BOX_H / 2;
          const xm = part.x - GAP_X / 2;
          part.edge.setAttribute("d", "M" + x0 + "," + y0 + "H" + xm + "V" + y1 + "H" + part.x);
        }
      });
      size = {w: width, h: row * ROW_PX};
      paint();
      apply();
    }
    let size = {w: 1, h: 1};

    function apply() {
      world.setAttribute("transform",
        "translate(" + view.x.toFixed(1) + "," + view.y.toFixed(1) + ") scale(" + view.k + ")");
      container.dataset.zoom = view.k.toFixed(3);
    }
    function zoomAt(factor, cx, cy) {
      const k = Math.max(0.2, Math.min(4, view.k * factor));
      view.x = cx - (cx - view.x) * k / view.k;
      view.y = cy - (cy - view.y) * k / view.k;
      view.k = k;
      apply();
    }
    function fit() {
      const w = svg.clientWidth || container.clientWidth, h = svg.clientHeight || 200;
      view.k = Math.min(4, Math.max(0.2, Math.min((w - 8) / size.w, (h - 8) / size.h)));
      view.x = 4; view.y = 4;
      apply();
    }
    function show(i) {  // pan (keeping the zoom) so node i is in the box
      const part = parts[i], w = svg.clientWidth || 400, h = svg.clientHeight || 200;
      const sx = view.x + part.x * view.k, sy = view.y + part.y * view.k;
      if (sx < 0 || sx + part.w * view.k > w) view.x = Math.min(4, w / 3 - part.x * view.k);
      if (sy < 0 || sy + BOX_H * view.k > h) view.y = h / 2 - part.y * view.k;
      apply();
    }
    tools.addEventListener("click", (ev) => {
      const z = ev.target.dataset && ev.target.dataset.z;
      const w = svg.clientWidth / 2, h = svg.clientHeight / 2;
      if (z === "in") zoomAt(1.25, w, h);
      else if (z === "out") zoomAt(0.8, w, h);
      else if (z === "fit") fit();
      else if (z === "one") { view.k = 1; apply(); }
    });
    svg.addEventListener("wheel", (ev) => {
      ev.preventDefault();
      const r = svg.getBoundingClientRect();
      zoomAt(ev.deltaY < 0 ? 1.15 : 1 / 1.15, ev.clientX - r.left, ev.clientY - r.top);
    }, {passive: false});
    let drag = null;
    svg.addEventListener("pointerdown", (ev) => { drag = [ev.clientX, ev.clientY, view.x, view.y]; });
    window.addEventListener("pointermove", (ev) => {
      if (!drag) return;
      view.x = drag[2] + ev.clientX - drag[0];
      view.y = drag[3] + ev.clientY - drag[1];
      apply();
    });
    window.addEventListener("pointerup", () => { drag = null; });
    const box = tools.querySelector(".rex-tree-search");
    box.addEventListener("input", () => search(box.value));
    box.addEventListener("keydown", (ev) => ev.stopPropagation());  // not the replay's keys

    function search(text) {
      query = String(text || "").trim().toLowerCase();
      layout();
      const first = nodes.find((n) => matches(n.i));
      if (first) show(first.i);
      return nodes.filter((n) => matches(n.i)).map((n) => n.i);
    }

    function paint() {
      nodes.forEach((n) => {
        const part = parts[n.i];
        const status = STATUS[letters[n.i]] || "INVALID";
        part.g.setAttribute("data-status", status);
        part.g.classList.toggle("match", !!matches(n.i));
        part.g.classList.toggle("selected", n.i === selected);
        part.rect.setAttribute("fill", FILL[status]);
        const onPath = status === "RUNNING";
        part.rect.setAttribute("stroke", matches(n.i) ? "#1060ff" : onPath ? "#b05000" : "#555");
        part.rect.setAttribute("stroke-width", matches(n.i) || onPath ? 2.5 : 1);
        if (part.edge) {
          part.edge.setAttribute("stroke", onPath ? "#e07000" : "#999");
          part.edge.setAttribute("stroke-width", onPath ? 3 : 1);
        }
        const why = feedback[String(n.i)] || "";
        part.title.textContent = n.name + " (" + n.kind + "): " + status + (why ? "\n" + why : "");
      });
    }

    layout();
    return {
      update(newLetters, newFeedback) {
        const before = letters;
        letters = newLetters || letters;
        feedback = newFeedback || {};
        const auto = autoCollapsed();
        if (auto.size !== collapsed.size || [...auto].some((i) => !collapsed.has(i))) layout();
        else paint();
        if (before !== letters) {
          const run = nodes.filter((n) => letters[n.i] === "R").pop();
          if (run && !drag) show(run.i);  // keep the running leaf in sight
        }
      },
      feedbackLines() {
        return nodes.filter((n) => feedback[String(n.i)] && letters[n.i] !== "I")
          .map((n) => ({name: n.name, status: STATUS[letters[n.i]], text: feedback[String(n.i)]}));
      },
      zoomBy(f) { zoomAt(f, 0, 0); }, fit, search, show,
      get zoom() { return view.k; },
      count: nodes.length,
    };
  }

  return {create, STATUS, FILL};
})();
