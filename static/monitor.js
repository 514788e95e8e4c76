// The monitor's time slider follows the match: each live refresh of the panel says the match's now, and the
// slider's range grows to it (a slider moved into the past keeps its place).
document.addEventListener("htmx:afterSwap", (event) => {
  const panel = document.getElementById("monitor-panel");
  const range = document.getElementById("t-range");
  if (!panel || !range || panel.dataset.live !== "true") return;
  const now = Number(panel.dataset.now);
  if (!Number.isFinite(now)) return;
  const following = Number(range.value) >= Number(range.max) - 0.5;
  range.max = String(Math.max(Number(range.max), now));
  if (following) {
    range.value = String(now);
    const shown = range.parentElement.querySelector("output");
    if (shown) shown.textContent = `${now.toFixed(1)} s`;
  }
});
