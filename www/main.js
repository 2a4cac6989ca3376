// The aloft check-case page. JavaScript does the UI only: aloft runs each case, verifies it
// against NASA's data, draws every figure (plotters, in WebAssembly) and answers the readout.
// The script is ES modules by concern: state.js (what they share), data.js, table.js, plots.js,
// trim.js, url.js and editor.js; this one shows a case and starts the page.
import { guardModule } from "./guard.js";
import { fmtValue } from "./format.js";
import { $, $$, state, select, setStatus, showError, showNotice } from "./state.js";
import { loadFiles, loadIndex, loadLinear, loadModels } from "./data.js";
import { renderSummary, renderTools, verdictText } from "./table.js";
import { drawAll, fileStem, hideReadout, renderPicker, save, setWindow, wireFigure } from "./plots.js";
import { renderTrim } from "./trim.js";
import { encodeScenario, fromHash, sameScenario } from "./url.js";

$("#download-csv").addEventListener("click", () => {
  if (state.view) save(`${fileStem()}.csv`, new Blob([state.view.csv()], { type: "text/csv" }));
});
// The table shows every compared channel: opening it completes a case shown from its first part.
// (A case still loading completes itself at the end of its show() when the table is open.)
$("#table-details").addEventListener("toggle", () => {
  if ($("#table-details").open && !state.showing) completeView();
});
$("#download-report").addEventListener("click", async () => {
  // The report of every channel, not of the drawn ones only.
  if (!(await completeView())) return;
  const report = state.view.report() ?? { scenario: state.shown?.edited, note: "an edited scenario is not verified" };
  save(`${fileStem()}-report.json`, new Blob([`${JSON.stringify(report, null, 2)}\n`], { type: "application/json" }));
});
$("#zoom-reset").addEventListener("click", () => setWindow(0, Infinity));
// The editor's module loads when the editor is first opened: a first visit does without it.
let editorModule = null;
$("#edit-open").addEventListener("click", async () => {
  editorModule ??= import("./editor.js").then((m) => {
    m.wireEditor(show);
    return m;
  });
  (await editorModule).openEditor();
});
// A channel picked whose NASA data the first visit left for the table downloads it.
$("#channel-pick").addEventListener("change", () => {
  state.pick = $("#channel-pick").value;
  if (!state.view) return;
  if (renderPicker()) completeView();
  drawAll();
});
$("#pick-note").addEventListener("click", (e) => {
  if (e.target.id === "pick-download") completeView();
});

/**
 * Show case `id` (or the `edited` scenario). A first visit downloads and verifies only the
 * channels the figures draw (`first` in data/index.json); the rest of NASA's data downloads,
 * and every channel is verified, with `complete` or once the verification table is open.
 */
function show(id, edited = null, complete = false) {
  const p = showNow(id, edited, complete);
  state.showing = p;
  p.catch(() => {}).finally(() => {
    if (state.showing === p) state.showing = null;
  });
  return p;
}

/** Verify the case on screen on every channel (downloading the rest of its data) if it is not. */
async function completeView() {
  for (let tries = 0; tries < 3; tries++) {
    if (state.showing) await state.showing.catch(() => {});
    if (!state.view || !state.shown || state.shown.edited || !state.view.deferred().length) return Boolean(state.view);
    if (!state.showing) await show(state.shown.id, null, true);
  }
  return !state.view.deferred().length;
}

async function showNow(id, edited = null, complete = false) {
  // Whether this load is a new history entry; taken now, so a load that a newer one
  // supersedes leaves nothing for the next.
  const push = state.pushNext;
  state.pushNext = false;
  const mine = ++state.generation;
  $("#message").hidden = true;
  document.body.dataset.deferred = "";
  const entry = state.index.cases[id];
  const whole = complete || $("#table-details").open || !entry?.more || !entry?.first?.length || !entry?.files?.length;
  try {
    const [{ files, failed }, models, linear] = edited
      ? [{ files: {}, failed: [] }, { ...(await loadModels(id)), ...state.uploads }, null]
      : await Promise.all([loadFiles(id, mine, whole), loadModels(id), loadLinear(id)]);
    if (mine !== state.generation) return; // the user picked another case meanwhile
    const span = state.aloft.caseScenario(id).duration;
    setStatus("loading", edited ? "Running the edited scenario…" : `Running case ${id} (${typeof span === "number" ? `${span} s` : span} of flight, and the verification's runs)…`);
    // Let the status paint before the run takes the thread.
    await new Promise((r) => setTimeout(r, 0));
    if (mine !== state.generation) return;
    const next = edited
      ? await inPieces(state.aloft.CaseView.fromScenario(edited, models, false), mine,
        (v) => `Running the edited scenario: t = ${fmtValue(v.flown)} s of ${fmtValue(v.toFly)} s…`)
      : await inPieces(new state.aloft.CaseView(id, files, entry?.data, models, { ...(whole ? {} : { channels: entry.first }), run: false }), mine,
        (v) => `Verifying case ${id}: ${fmtValue(v.flown)} s of ${fmtValue(v.toFly)} s of flight flown (the verification's runs)…`);
    if (!next) return; // the user picked another case while the edited one ran
    if (edited) {
      // The case as shown before the edit (or, from a link, as defined), drawn faint beneath;
      // none if the case as defined cannot be flown here (an upload stands in for its model).
      let before = state.view && state.shown?.id === id ? state.view : null;
      try {
        before ??= state.aloft.CaseView.fromScenario(state.aloft.caseScenario(id), models);
        next.setBaseline(before);
      } catch {
        // the edited run is shown on its own
      }
      if (before && before !== state.view) before.free();
    }
    state.view?.free();
    state.view = next;
    const sameCase = state.shown?.id === id;
    state.shown = { id, edited };
    if (!sameCase) state.windowT = null;
    hideReadout();
    const report = state.view.report();
    const scenario = edited ?? state.aloft.caseScenario(id);
    $("#case-title").textContent = `Case ${id}${edited ? ", edited" : ""}: ${scenario.name ?? "unnamed"}`;
    $("#case-description").textContent = scenario.description ?? "";
    // Tools the case leaves out, with the reason its case file gives (from CASES.md).
    // And what a tool is measured to fly that the files do not define (compared all the same).
    $("#exclusions").replaceChildren(
      ...(report?.excluded ?? []).map((e) => Object.assign(document.createElement("li"), {
        textContent: `sim ${e.tool} left out of ${e.channels.length ? e.channels.join(", ") : "every channel"}: ${e.reason}`,
      })),
      ...(report?.departures ?? []).map((d) => Object.assign(document.createElement("li"), {
        className: "departure",
        textContent: `sim ${d.tool} departs from the case's files (compared all the same): ${d.what}`,
      })),
    );
    $("#timing").textContent =
      `aloft flew ${fmtValue(state.view.duration)} s of this ${edited ? "scenario" : "case"} in ${state.view.runMs.toFixed(1)} ms in your browser` +
      (edited || !state.view.hasData ? "." : ` (its verification's other runs and comparisons ${state.view.verifyMs.toFixed(1)} ms).`) +
      (state.view.stopReason ? ` The run stopped early: ${state.view.stopReason}.` : "");
    const notices = [...state.view.notices(), ...failed.filter((f) => !state.view.notices().some((n) => n.startsWith(f))).map((f) => `${f} did not load and is left out`)];
    const list = $("#notices");
    list.replaceChildren(...notices.map((n) => Object.assign(document.createElement("li"), { textContent: n })));
    list.hidden = notices.length === 0;
    renderSummary(report);
    renderTrim(state.view.trimResult, linear, Boolean(edited));
    renderTools();
    renderPicker();
    $("#errors").hidden = !state.view.hasData;
    $("#summary").hidden = !report || report.status === "no-data";
    const note = $("#data-note");
    if (edited) {
      note.textContent = "This is an edited scenario: it is plotted on its own, not against NASA's data. " +
        "\"Back to the case\" in the editor returns to the verified case.";
      note.hidden = false;
    } else if (state.view.hasData) {
      note.hidden = true;
    } else {
      note.textContent = state.haveIndex
        ? "No NASA data for this case in the data folder: the plots show aloft's curves only."
        : "This page was built without NASA data (data/index.json is missing): the plots show aloft's curves only. " +
          "Build it with the data folder (npm run build -- --data DIR).";
      note.hidden = false;
    }
    // How many compared channels wait for the rest of the data (for whoever inspects the page).
    document.body.dataset.deferred = String(state.view.deferred().length);
    $("#table-hint").hidden = state.view.deferred().length === 0;
    const verdict = verdictText(id, report, edited);
    $("#verdict").textContent = verdict;
    drawAll();
    // "ready" only once the case is drawn.
    setStatus("ready", verdict);
    // A case the user picked, or an edit run, is a new entry in the history (Back returns to
    // the one before); a link followed, or a case completed, replaces its own.
    const hash = edited ? `#case=${id}&scenario=${encodeScenario(edited)}` : `#case=${id}`;
    if (push && hash !== location.hash) history.pushState(null, "", hash);
    else history.replaceState(null, "", hash);
    // The table was opened while this case loaded its first part: complete it now.
    if (!edited && state.view.deferred().length && $("#table-details").open) return showNow(id, null, true);
    return true;
  } catch (e) {
    if (mine !== state.generation) return false;
    if (edited) throw e; // the editor shows it beside the field
    // Keep the case that is on screen, and say so.
    if (state.shown) select.value = state.shown.id;
    showError(`Case ${id}: ${e.message ?? e}` + (state.shown ? ` (still showing case ${state.shown.id})` : ""));
    return false;
  }
}

/**
 * A view flown a piece at a time (an edited scenario's run, or a case's verification), the
 * status line saying how far it is (`say(view)`; pieces of about a tenth of a second each,
 * from 1 s of flight, at most four times the last); null if the user picked something else
 * meanwhile.
 */
async function inPieces(view, mine, say) {
  let piece = 1;
  for (;;) {
    const t0 = performance.now();
    let done;
    try {
      done = view.advance(piece);
    } catch (e) {
      view.free();
      throw e;
    }
    if (done) return view;
    const ms = performance.now() - t0;
    piece = Math.min(4 * piece, Math.max(piece / 2, (piece * 100) / Math.max(ms, 1)));
    setStatus("loading", say(view));
    await new Promise((r) => setTimeout(r, 0));
    if (mine !== state.generation) {
      view.free();
      return null;
    }
  }
}


/**
 * Show what a link asks for. One the page cannot follow (an unknown case, a scenario it cannot
 * read or run) shows the case as defined, or keeps the one on screen, says why above it, and
 * leaves the link in the address bar as it was. A link followed, or a case picked, while this
 * one loads makes this one give way: it says nothing and leaves the address bar alone.
 */
async function showLink(target) {
  const mine = ++state.linkGeneration;
  const link = location.hash;
  let problem = target.problem;
  if (target.id === null) {
    // Whatever is loading first: "still showing" is said of what ends up on screen.
    if (state.showing) await state.showing.catch(() => {});
    if (mine !== state.linkGeneration) return;
    if (state.shown) {
      select.value = state.shown.id;
      showNotice(`${problem} Still showing case ${state.shown.id}.`);
      history.replaceState(null, "", link);
      return;
    }
  }
  const id = target.id ?? "01";
  if (!problem && !state.showing && id === state.shown?.id && sameScenario(target.edited, state.shown?.edited)) return;
  select.value = id;
  let done;
  try {
    done = await show(id, target.edited);
  } catch (e) {
    if (mine !== state.linkGeneration) return;
    problem = `The scenario in this link could not be run: ${e.message ?? e}.`;
    done = await show(id);
  }
  // Given way to a newer show, or the case itself failed (its error is on screen).
  if (mine !== state.linkGeneration || done !== true) return;
  if (problem) {
    showNotice(`${problem} Showing case ${id} as defined instead.`);
    history.replaceState(null, "", link);
  }
}

let resizeTimer = 0;
window.addEventListener("resize", () => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => {
    try {
      drawAll();
    } catch (e) {
      showError(`Redrawing failed: ${e.message ?? e}`);
    }
  }, 120);
});

/** The wasm module: its gzip copy when the page has one and the browser can inflate it. */
async function wasmSource() {
  if (state.index.compressed && typeof DecompressionStream === "function") {
    try {
      const r = await fetch("pkg/aloft_bg.wasm.gz");
      if (r.ok) return await new Response(r.body.pipeThrough(new DecompressionStream("gzip"))).arrayBuffer();
    } catch {
      // the plain module instead
    }
  }
  return undefined; // wasm-bindgen fetches pkg/aloft_bg.wasm itself
}

async function main() {
  if (typeof WebAssembly !== "object" || typeof WebAssembly.instantiate !== "function") {
    showError("This browser does not support WebAssembly, which aloft needs to run the simulations. " +
      "Use a current version of Firefox, Chrome, Safari or Edge.");
    return;
  }
  const loaded = await loadIndex();
  if (loaded) {
    state.index = loaded;
    state.haveIndex = true;
  }
  try {
    setStatus("loading", "Downloading aloft (WebAssembly)…");
    state.aloft = await import("./pkg/aloft.js");
    const source = await wasmSource();
    const raw = await state.aloft.default(source ? { module_or_path: source } : undefined);
    guardModule(state.aloft, raw);
  } catch (e) {
    showError(`Could not load aloft's WebAssembly module (pkg/aloft.js): ${e.message ?? e}. ` +
      "Build the page with `npm run build`.");
    return;
  }
  for (const id of state.aloft.caseIds()) {
    const option = document.createElement("option");
    option.value = id;
    const has = (state.index.cases[id]?.files.length ?? 0) > 0;
    option.textContent = `${id} · ${state.aloft.caseScenario(id).name}${has ? "" : " (no NASA data)"}`;
    select.append(option);
  }
  for (const fig of $$("figure[data-kind]")) wireFigure(fig);
  select.disabled = false;
  $("#edit-open").disabled = false;
  select.addEventListener("change", () => {
    state.uploads = {};
    state.linkGeneration++; // a link still loading gives way to the case picked
    state.pushNext = true;
    show(select.value);
  });
  window.addEventListener("hashchange", () => {
    const target = fromHash();
    if (target) showLink(target).catch((e) => showError(`The page failed: ${e.message ?? e}`));
  });
  await showLink(fromHash() ?? { id: "01", edited: null, problem: null });
}

main().catch((e) => showError(`The page failed: ${e.message ?? e}`));
