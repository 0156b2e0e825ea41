// A node's panel in the recording (Groot2's node view): the blackboard keys its class reads and
// writes, and its status history over the run (when it ran, succeeded or failed, with the
// feedback it gave then); a click on a line seeks there.
var RexNodeInfo = (function () {
  "use strict";
  const WORD = {R: "RUNNING", S: "SUCCESS", F: "FAILURE", I: "idle"};
  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({"&": "&amp;", "<": "&lt;", ">": "&gt;",
      '"': "&quot;"}[c]));
  }
  function history(R, i) {  // the snapshots where node i changed status or feedback
    const out = [];
    let last = null;
    R.snaps.forEach((s) => {
      const letter = (s.st || "")[i] || "I", fb = (s.fb || {})[String(i)] || "";
      const key = letter + "|" + fb;
      if (key !== last) out.push({a: s.a, t: s.t, letter, fb});
      last = key;
    });
    return out;
  }
  function show(box, node, R, keys, fmt, seek) {
    const bb = (keys || {})[node.cls] || {reads: [], writes: []};
    const lines = history(R, node.i);
    const rows = lines.filter((h) => h.letter !== "I" || h.fb).map((h) =>
      '<div class="rex-hist ' + h.letter + '" data-a="' + h.a + '">' + fmt(h.t) + " "
      + WORD[h.letter] + (h.fb ? ": " + esc(h.fb) : "") + "</div>");
    box.innerHTML = "<b>" + esc(node.name) + "</b> (" + esc(node.cls || node.kind) + ")"
      + '<div class="rex-bb">blackboard reads: <span class="reads">'
      + (esc(bb.reads.join(", ")) || "none") + '</span>; writes: <span class="writes">'
      + (esc(bb.writes.join(", ")) || "none") + "</span></div>"
      + '<div class="rex-hist-list">' + (rows.join("") || "(never ticked)") + "</div>";
    box.hidden = false;
    box.querySelectorAll(".rex-hist").forEach((el) =>
      el.addEventListener("click", () => seek(parseFloat(el.dataset.a), false)));
    return lines;
  }
  return {show, history};
})();
