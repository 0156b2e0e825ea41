// Camera presets of the recording and the console: REX_CAMERA = {presets: {name: {target,
// offset}}, tools: [meshcat paths of the tool tips]}, positions in the Z-up site frame [m].
// "follow tool" keeps the overview's offset and moves the target with the visible tool tip.
var RexCamera = (function () {
  "use strict";
  // meshcat's orbit controls look at their `target` in world coordinates (the origin unless
  // moved): the camera's group stays at the origin, the camera sits at target + offset and the
  // controls' target is the preset's, so every preset looks where it says (and orbits there).
  function apply(viewer, target, offset, zoom, floorZ) {
    viewer.handle_command({type: "set_transform", path: "/Cameras/default",
      matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]});
    let z = target[2] + offset[2];
    if (floorZ !== undefined && z < floorZ) z = floorZ;  // never under the ground
    // three.js is Y-up under "rotated": site (x, y, z) is (x, z, -y) there
    const pos = [target[0] + offset[0], z, -(target[1] + offset[1])];
    viewer.handle_command({type: "set_property", path: "/Cameras/default/rotated/<object>",
      property: "position", value: pos});
    if (viewer.controls) {
      viewer.controls.target.set(target[0], target[2], -target[1]);
      viewer.controls.update();
    }
    viewer.camera.zoom = zoom || 1;
    viewer.camera.updateProjectionMatrix();
    viewer.set_dirty();
  }
  function setVisible(viewer, paths, on) {
    for (const p of paths || []) {
      viewer.handle_command({type: "set_property", path: p, property: "visible", value: on});
    }
  }
  function toolTip(viewer, paths) {
    for (const p of paths) {
      let node;
      try { node = viewer.scene_tree.find(p.split("/").filter((s) => s)); } catch (e) { continue; }
      const obj = node && node.object;
      if (!obj || !obj.visible) continue;
      obj.updateWorldMatrix(true, false);
      const e = obj.matrixWorld.elements;
      return [e[12], -e[14], e[13]];  // three.js world (Y-up) back to the site frame
    }
    return null;
  }
  function install(viewer, cfg, bar) {
    if (!cfg || !cfg.presets || !bar) return null;
    let mode = "overview";
    const buttons = Array.from(bar.querySelectorAll("[data-camera]"));
    let hidden = [];
    function choose(name) {
      mode = name;
      buttons.forEach((b) => b.classList.toggle("on", b.dataset.camera === name));
      const p = cfg.presets[name === "follow tool" ? "overview" : name];
      setVisible(viewer, hidden, true);
      hidden = (p && p.hide) || [];
      setVisible(viewer, hidden, false);
      if (p) {
        const off = [p.offset[0], p.offset[1], p.offset[2] + (p.lift || 0)];
        apply(viewer, p.target, off, p.zoom, cfg.floor_z);
      }
      follow();
    }
    function follow() {
      if (mode !== "follow tool") return;
      const tip = toolTip(viewer, cfg.tools || []);
      if (tip) apply(viewer, tip, cfg.presets.follow.offset, cfg.presets.follow.zoom, cfg.floor_z);
    }
    buttons.forEach((b) => b.addEventListener("click", () => choose(b.dataset.camera)));
    choose("overview");
    return {choose, follow, get mode() { return mode; }};
  }
  // the soil see-through (the buried belief shows) or opaque (the pit reads), as asked
  function xray(viewer, on, opacity) {
    let node;
    try { node = viewer.scene_tree.find(["meshcat", "site", "soil"]); } catch (e) { return; }
    if (!node || !node.object) return;
    node.object.traverse((o) => {
      if (!o.material) return;
      o.material.transparent = on;
      o.material.opacity = on ? opacity : 1.0;
      o.material.depthWrite = !on;
      o.material.needsUpdate = true;
    });
    viewer.set_dirty();
  }
  return {install, apply, xray};
})();
