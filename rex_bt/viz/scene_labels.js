// Labels over the 3-D view (RViz-style markers with text): REX_DATA.replay.labels is a list of
// {a, path, text, pos} (animation s, meshcat path, words, site position [m]); at clock `a` each
// path shows its latest label, projected onto the view every frame. `onTop` draws the markers
// over the earth (no depth test), so the closest-approach line is never hidden by a wall.
var RexLabels = (function () {
  "use strict";
  function onTop(viewer) {
    let node;
    try { node = viewer.scene_tree.find(["meshcat", "markers"]); } catch (e) { return; }
    if (!node || !node.object) return;
    node.object.traverse((o) => {
      if (!o.material) return;
      o.material.depthTest = false;
      o.material.needsUpdate = true;
      o.renderOrder = 50;
    });
    viewer.set_dirty();
  }
  function create(viewer, labels, box) {
    const layer = document.createElement("div");
    layer.id = "rex-labels";
    box.appendChild(layer);
    const byPath = {};
    (labels || []).forEach((l) => { (byPath[l.path] = byPath[l.path] || []).push(l); });
    const els = {};
    Object.keys(byPath).forEach((p) => {
      const d = document.createElement("div");
      d.className = "rex-label" + (p.indexOf("strikes") >= 0 ? " strike" : "")
        + (p.indexOf("danger") >= 0 ? " danger" : "");
      d.dataset.path = p;
      d.hidden = true;
      layer.appendChild(d);
      els[p] = d;
    });
    let shown = {};
    function update(a) {
      shown = {};
      Object.keys(byPath).forEach((p) => {
        let cur = null;
        for (const l of byPath[p]) if (l.a <= a + 1e-6) cur = l;
        if (cur && !cur.text) cur = null;  // an empty label: nothing to say from then on
        els[p].hidden = cur === null;
        if (cur) { els[p].textContent = cur.text; shown[p] = cur; }
      });
      place();
    }
    function place() {
      const cam = viewer.camera;
      cam.updateMatrixWorld(true);
      const w = box.clientWidth, h = box.clientHeight;
      Object.keys(shown).forEach((p) => {
        const [x, y, z] = shown[p].pos;
        const v = new cam.position.constructor(x, z, -y).project(cam);
        const el = els[p];
        const off = v.z > 1 || v.z < -1;
        el.style.display = off ? "none" : "";
        el.style.left = ((v.x + 1) / 2 * w).toFixed(1) + "px";
        el.style.top = ((1 - v.y) / 2 * h).toFixed(1) + "px";
      });
    }
    return {update, place, onTop: () => onTop(viewer)};
  }
  // is anything under one of `paths` drawn (itself and all its parents visible)?
  function drawn(viewer, paths) {
    for (const p of paths) {
      let node;
      try { node = viewer.scene_tree.find(p.split("/").filter((s) => s)); } catch (e) { continue; }
      let on = false;
      if (node && node.object) node.object.traverse((o) => {
        if (on || !o.geometry) return;
        let v = true;
        for (let q = o; q; q = q.parent) v = v && q.visible;
        on = v;
      });
      if (on) return true;
    }
    return false;
  }
  // the legend names only what the scene shows at this moment
  function legend(viewer, box, keys) {
    box.querySelectorAll("[data-key]").forEach((el) => {
      el.hidden = !drawn(viewer, (keys || {})[el.dataset.key] || []);
    });
  }
  return {create, onTop, drawn, legend};
})();
