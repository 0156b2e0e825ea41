// The recording's replay: our own clock drives meshcat's animation (seek every frame), the
// SVG tree (the snapshot at the clock), the timeline's marks, the steps and the state panel.
// Keys: Space play/pause, Left/Right previous/next tick, Up/Down previous/next step, Home/End.
(function () {
  "use strict";
  const D = REX_DATA, R = D.replay;
  const an = viewer.animator;
  an.pause();
  if (an.folder && an.folder.domElement) an.folder.domElement.style.display = "none";
  // meshcat's "Open Controls" bar would cover the top of the view (our bar has the controls)
  if (viewer.gui && viewer.gui.domElement) viewer.gui.domElement.style.display = "none";
  const $ = (id) => document.getElementById(id);
  const slider = $("rex-slider"), clock = $("rex-clock"), play = $("rex-play");
  const stepsEls = Array.from(document.querySelectorAll(".rex-step"));
  const eventEls = Array.from(document.querySelectorAll(".rex-event"));
  const tree = RexTree.create($("rex-tree"), R.shape,
    {onSelect: (n) => RexNodeInfo.show($("rex-node-info"), n, R, D.blackboard, fmt, seek)});
  slider.max = D.duration;
  const cam = RexCamera.install(viewer, D.camera, $("rex-cameras"));
  const labels = RexLabels.create(viewer, R.labels, $("rex-view"));
  const plots = RexPlots.create($("rex-plots"), R.series, D.duration, (x) => seek(x, false));
  labels.onTop();
  let a = 0, playing = true, speed = 1, loop = false, last = null, shownA = -1, legendDue = true;

  function fmt(t) {  // h:mm:ss, rounded to the second as the listing and the statistics are
    const s = Math.round(Math.max(0, t)), h = Math.floor(s / 3600), m = Math.floor(s / 60) % 60;
    return h + ":" + String(m).padStart(2, "0") + ":" + String(s % 60).padStart(2, "0");
  }
  function simOf(x) {
    const k = D.anim, s = D.sim;
    if (x <= k[0]) return s[0];
    for (let i = 1; i < k.length; i++) {
      if (x <= k[i]) return s[i - 1] + (s[i] - s[i - 1]) * (x - k[i - 1]) / ((k[i] - k[i - 1]) || 1);
    }
    return s[s.length - 1];
  }
  function lastAt(list, x) {  // index of the last item whose time a <= x, or -1
    let lo = 0, hi = list.length - 1, out = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (list[mid] <= x + 1e-6) { out = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return out;
  }
  const snapA = R.snaps.map((s) => s.a), stateA = R.state.map((s) => s.a);
  const markA = R.marks.map((m) => m.a);

  // --- replaced objects (soil columns): swap in the version current at the clock ----------
  const versions = R.versions || {}, shownVersion = {}, decoded = {};
  function bytesOf(b64) {
    if (!decoded[b64]) {
      const bin = atob(b64), out = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
      decoded[b64] = out;
    }
    return decoded[b64];
  }
  const xrayBox = $("rex-xray");
  function swapVersions(x) {
    let swapped = false;
    for (const path in versions) {
      const list = versions[path];
      const i = lastAt(versionTimes[path], x);  // -1: before its first version, nothing shows
      if (shownVersion[path] === i) continue;
      shownVersion[path] = i;
      swapped = true;
      const b64 = i >= 0 ? list[i][1] : null;
      if (b64 !== null) viewer.handle_command_bytearray(bytesOf(b64));
      viewer.handle_command({type: "set_property", path: path, property: "visible",
        value: b64 !== null});
    }
    if (swapped && xrayBox.checked) RexCamera.xray(viewer, true, D.camera.xray || 0.45);
    if (swapped) labels.onTop();
  }
  xrayBox.addEventListener("change", () => RexCamera.xray(viewer, xrayBox.checked,
    D.camera.xray || 0.45));
  const versionTimes = {};
  for (const path in versions) versionTimes[path] = versions[path].map((v) => v[0]);

  // --- the timeline's marks -----------------------------------------------------------------
  const marks = $("rex-marks");
  function pct(x) { return (100 * x / (D.duration || 1)).toFixed(3) + "%"; }
  R.step_a.forEach((x, i) => {
    const b = document.createElement("button");
    b.className = "m step"; b.style.left = pct(x); b.textContent = String(D.steps[i].n);
    b.title = "step " + D.steps[i].n + ": " + D.steps[i].activity + " at " + fmt(D.steps[i].t_s);
    b.dataset.step = String(i);
    b.addEventListener("click", () => seek(x, false));
    marks.appendChild(b);
  });
  const EV_WORD = {halt: "halt", pause: "pause", fault: "fault", clear: "clear", resume: "resume",
    tool: "tool", outcome: "end", strike: "STRIKE"};
  R.marks.forEach((m) => {
    const b = document.createElement("button");
    b.className = "m ev " + m.kind; b.style.left = pct(m.a); b.title = fmt(m.t) + " " + m.text;
    b.textContent = m.kind === "tool" ? m.text.split(/-> |: /).pop()
      : m.kind === "outcome" ? (m.outcome || "end") : (EV_WORD[m.kind] || m.kind);
    if (m.outcome) b.classList.add(m.outcome);
    b.addEventListener("click", () => seek(m.a, false));
    marks.appendChild(b);
  });
  const stepMarks = Array.from(marks.querySelectorAll(".m.step"));
  // labels that would overlap go to the next row (steps 1-3 at t = 0; events close together)
  function stack() {
    const rowH = 13;
    function rows(els, top) {
      const ends = [];
      els.forEach((el) => {
        el.style.top = top + "px";
        const left = el.offsetLeft - (el.classList.contains("ev") ? el.offsetWidth / 2 : 0);
        let r = ends.findIndex((end) => end < left - 2);
        if (r < 0) { r = ends.length; ends.push(0); }
        ends[r] = left + el.offsetWidth;
        el.style.top = (top + r * rowH) + "px";
      });
      return Math.max(1, ends.length) * rowH;
    }
    const stepH = rows(stepMarks, 0);
    const evH = rows(Array.from(marks.querySelectorAll(".m.ev")), stepH + 1);
    marks.style.height = (stepH + evH + 2) + "px";
  }
  stack();
  window.addEventListener("resize", stack);
  stepsEls.forEach((el, i) => el.addEventListener("click", () => seek(R.step_a[i], false)));
  eventEls.forEach((el, i) => el.addEventListener("click", () => seek(markA[i], false)));

  // --- what the panel shows at animation time x ---------------------------------------------
  function stateAt(x) {
    const upto = lastAt(stateA, x), now = {};
    for (let i = 0; i <= upto; i++) now[R.state[i].f] = R.state[i].v;
    return now;
  }
  function renderState(x) {
    const now = stateAt(x), rows = [];
    const add = (k, v) => rows.push("<dt>" + k + "</dt><dd>" + esc(v) + "</dd>");
    const path = Object.keys(now).find((k) => k.startsWith("bb:") && k.endsWith("/path"));
    add("enabled path", path ? now[path] : "(none yet)");
    add("active domain", now.domain || "(none)");
    add("tool", now.tool || "(first tool)");
    add("command under way", now.command || "(none)");
    const objs = Object.keys(now).filter((k) => k.startsWith("obj:"));
    rows.push("<dt>believed objects (" + objs.length + ")</dt>");
    objs.forEach((k) => rows.push("<dd><b>" + esc(k.slice(4)) + "</b>: " + esc(now[k]) + "</dd>"));
    const guards = Object.keys(now).filter((k) => k.startsWith("guard:"));
    if (guards.length) {
      rows.push("<dt>guards</dt>");
      guards.forEach((k) => rows.push("<dd>" + esc(k.slice(6)) + ": " + esc(now[k]) + "</dd>"));
    }
    Object.keys(now).filter((k) => k.startsWith("bb:") && k !== path).forEach((k) =>
      add("blackboard " + k.slice(3), now[k]));
    if (now.outcome) {  // issue 28's outcomes and what they rest on
      const kind = now.outcome.split(" - ")[0];
      rows.push('<dt class="rex-outcome ' + esc(kind) + '">outcome</dt><dd class="rex-outcome '
        + esc(kind) + '">' + esc(now.outcome) + "</dd>");
    }
    if (now.evidence) now.evidence.split("\n").forEach((line) => {
      const cut = line.indexOf(": ");
      add(cut > 0 ? line.slice(0, cut) : "evidence", cut > 0 ? line.slice(cut + 2) : line);
    });
    $("rex-state").innerHTML = rows.join("");
  }
  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({"&": "&amp;", "<": "&lt;", ">": "&gt;",
      '"': "&quot;"}[c]));
  }
  function scrollInto(box, el) {  // only this box scrolls, never the page or the panel
    const top = el.offsetTop, bottom = top + el.offsetHeight;
    if (top < box.scrollTop || bottom > box.scrollTop + box.clientHeight) {
      box.scrollTop = Math.max(0, top - box.clientHeight / 3);
    }
  }
  let shownStep = -2, shownSnap = -2;
  function render(force) {
    if (!force && a === shownA) return;
    shownA = a;
    an.seek(a);
    swapVersions(a);
    const t = simOf(a), step = lastAt(R.step_a, a), snap = lastAt(snapA, a);
    if (snap !== shownSnap) {
      const s = snap >= 0 ? R.snaps[snap] : {st: "", fb: {}};
      tree.update(s.st || "I".repeat(R.shape.length), s.fb);
      $("rex-feedback").innerHTML = tree.feedbackLines().map((f) =>
        "<div><b>" + esc(f.name) + "</b> [" + f.status + "]: " + esc(f.text) + "</div>").join("");
      shownSnap = snap;
    }
    if (step !== shownStep) {
      stepsEls.forEach((el, i) => el.classList.toggle("now", i === step));
      stepMarks.forEach((el, i) => el.classList.toggle("now", i === step));
      if (step >= 0) scrollInto($("rex-steps-box"), stepsEls[step]);
      shownStep = step;
    }
    eventEls.forEach((el, i) => {
      el.classList.toggle("past", markA[i] <= a + 1e-6);
      el.classList.toggle("future", markA[i] > a + 1e-6);
    });
    renderState(a);
    labels.update(a);
    plots.update(a);
    legendDue = true;
    // ticks counted as the statistics count them: the tick shown is the n-th of `ticks`
    const tick = snap >= 0 ? R.snaps[snap].tick + 1 : 0;
    clock.textContent = fmt(t) + " / " + fmt(D.sim[D.sim.length - 1]) + "  step "
      + (step >= 0 ? D.steps[step].n : "-") + " of " + D.steps.length + "  tick " + tick
      + " of " + R.ticks;
    if (document.activeElement !== slider) slider.value = a;
    play.textContent = playing ? "\u275a\u275a pause" : "\u25b6 play";
  }
  function seek(x, keepPlaying) {
    a = Math.max(0, Math.min(D.duration, x));
    if (!keepPlaying) playing = false;
    render(true);
  }
  function frame(now) {
    if (last !== null && playing) {
      a += (now - last) / 1000 * speed;
      if (a >= D.duration) {
        if (loop) a = 0; else { a = D.duration; playing = false; }
      }
    }
    last = now;
    render(false);
    if (cam) cam.follow();
    labels.place();
    if (legendDue) {  // after meshcat has applied the animation's visibility at the new time
      legendDue = false;
      requestAnimationFrame(() => RexLabels.legend(viewer, $("rex-legend"), R.legend));
    }
    requestAnimationFrame(frame);
  }
  slider.addEventListener("input", () => seek(parseFloat(slider.value), false));
  play.addEventListener("click", () => {
    if (!playing && a >= D.duration - 1e-6) a = 0;
    playing = !playing; render(true);
  });
  $("rex-speed").addEventListener("change", (e) => { speed = parseFloat(e.target.value); });
  $("rex-loop").addEventListener("change", (e) => { loop = e.target.checked; });
  function neighbour(list, dir) {
    if (dir > 0) { const i = list.findIndex((x) => x > a + 1e-6); return i < 0 ? a : list[i]; }
    const i = lastAt(list, a - 2e-6); return i < 0 ? 0 : list[i];
  }
  document.addEventListener("keydown", (e) => {
    if (e.target && (e.target.tagName === "SELECT" || e.target.tagName === "INPUT")
        && e.key !== " ") return;
    const keys = {
      " ": () => play.click(),
      ArrowRight: () => seek(neighbour(snapA, 1), false),
      ArrowLeft: () => seek(neighbour(snapA, -1), false),
      ArrowDown: () => seek(neighbour(R.step_a, 1), false),
      ArrowUp: () => seek(neighbour(R.step_a, -1), false),
      Home: () => seek(0, false), End: () => seek(D.duration, false),
    };
    if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
  });
  window.rexReplay = {seek, get time() { return a; }, get playing() { return playing; },
    duration: D.duration, tree};
  const m = /t=([0-9.]+)/.exec(location.hash);
  if (m) seek(parseFloat(m[1]), false);
  render(true);
  requestAnimationFrame(frame);
})();
