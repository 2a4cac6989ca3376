// The web page in a real browser: headless Chromium (Debian's package) driven by
// playwright-core loads the built www/ from a local static server, draws every defined case,
// and checks what a user sees. Saves a screenshot to artifacts/.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { chromium } from "playwright-core";
import { serve } from "../../tools/serve.mjs";
import { Simulation, caseIds, caseScenario, verifyCase } from "../../pkg/index.js";
import { caseFiles, caseModels, dataDir } from "../../examples/node/nasa.mjs";
import { fmt } from "../../www/format.js";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const executablePath = process.env.CHROMIUM ?? "/usr/bin/chromium";
// The cases the page has NASA data for, from the data copy it was built with: those of the
// data folder (checked in `before`, so that a page built from a partial copy fails).
const WITH_DATA = Object.entries(JSON.parse(readFileSync(path.join(root, "www/data/index.json"), "utf8")).cases)
  .filter(([, c]) => c.files.length > 0)
  .map(([id]) => id);

let server;
let browser;
let base;

before(async () => {
  assert.ok(existsSync(path.join(root, "www/pkg/aloft.js")), "build the page first (npm run build)");
  assert.deepEqual(
    [...WITH_DATA].sort(),
    caseIds().filter((id) => Object.keys(caseFiles(dataDir(), id)).length > 0).sort(),
    "the page's data is that of the data folder (npm run build)",
  );
  assert.ok(existsSync(executablePath), `no Chromium at ${executablePath} (scripts/setup installs Debian's chromium)`);
  server = await serve(0);
  base = `http://127.0.0.1:${server.address().port}/`;
  browser = await chromium.launch({
    executablePath,
    headless: true,
    args: [
      "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ],
  });
});

after(async () => {
  await browser?.close();
  server?.close();
});

/** A page with its console errors collected. */
async function open(options = {}) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 }, ...options });
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(String(e)));
  return { page, errors };
}

async function settled(page) {
  await page.waitForFunction(() => ["ready", "error"].includes(document.body.dataset.status), null, { timeout: 60_000 });
  return page.evaluate(() => ({ status: document.body.dataset.status, text: document.querySelector("#status").textContent }));
}

/**
 * Per figure on screen: its canvas size, how much of it is drawn (not white), how many pixels
 * have aloft's colour (its wide translucent red line: 45 % of #d62728 on white or on the band) and how many
 * have the colour of tool `tool` (default "01").
 */
function canvasStats(page, tool = "#e69f00") {
  return page.$$eval("figure[data-kind]", (figures, tool) => {
    const [tr, tg, tb] = [1, 3, 5].map((i) => parseInt(tool.slice(i, i + 2), 16));
    return figures.filter((f) => f.offsetParent !== null).map((f) => {
      const c = f.querySelector("canvas");
      const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
      let ink = 0;
      let red = 0;
      let toolPixels = 0;
      for (let i = 0; i < data.length; i += 4) {
        const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
        if (r < 235 || g < 235 || b < 235) ink++;
        // (on a difference figure, also over the band the verdict allows: #d8ecdf)
        if ((r > 215 && r - g > 60 && Math.abs(g - b) < 14) || (r > 180 && g < 80 && b < 80) ||
          (Math.abs(r - 215) < 6 && Math.abs(g - 147) < 8 && Math.abs(b - 141) < 8)) red++;
        if (Math.abs(r - tr) < 6 && Math.abs(g - tg) < 6 && Math.abs(b - tb) < 6) toolPixels++;
      }
      return { name: `${f.dataset.kind}:${f.dataset.channel ?? "track"}`, width: c.width, height: c.height, ink: ink / (c.width * c.height), red, tool: toolPixels };
    });
  }, tool);
}

/** A point inside figure `selector`'s plotting area, at fraction `fx` of its width, in page coordinates. */
async function plotPoint(page, selector, fx, fy = 0.5) {
  return page.$eval(selector, (fig, [fx, fy]) => {
    const c = fig.querySelector("canvas").getBoundingClientRect();
    // The plotting area is what the last draw returned; the page keeps it for the pointer.
    const l = fig.dataset.layout ? JSON.parse(fig.dataset.layout) : null;
    const left = c.left + (l ? l.left : 0.15 * c.width);
    const right = c.left + (l ? l.right : 0.95 * c.width);
    const top = c.top + (l ? l.top : 0.2 * c.height);
    const bottom = c.top + (l ? l.bottom : 0.85 * c.height);
    return { x: left + fx * (right - left), y: top + fy * (bottom - top) };
  }, [fx, fy]);
}

/** Value of column `name` in the row of a NASA CSV whose time is exactly `t`, or undefined. */
function csvValueAt(text, name, t) {
  const lines = text.replace(/^\uFEFF/, "").trim().split(/\r?\n/);
  const header = lines[0].split(",").map((h) => h.trim());
  const [ti, ci] = [header.indexOf("time"), header.indexOf(name)];
  // The row at t: NASA's tools write times as float32 (0.0099999997) or with the rounding of
  // a sum (0.10000000000000007), which the verification reads as the nominal time.
  for (const line of lines.slice(1)) {
    const f = line.split(",");
    if (Math.abs(Number(f[ti]) - t) <= 1e-6) return Number(f[ci]);
  }
  return undefined;
}

/** Hold the page's requests matching `pattern` until the function this returns is called. */
async function holdRequests(page, pattern) {
  let release;
  const held = new Promise((r) => (release = r));
  await page.route(pattern, async (route) => {
    await held;
    await route.continue();
  });
  return release;
}

/** Open the verification table and wait until the case on screen is verified on every channel. */
async function openTable(page) {
  if (!(await page.$eval("#table-details", (d) => d.open))) await page.click("#table-details > summary");
  await page.waitForFunction(() => document.body.dataset.status === "ready" && document.body.dataset.deferred === "0", null, { timeout: 60_000 });
}

/** What the verdict line says of `passing` of `total` judged channels: a pass counts the passes, a failure the failures. */
function verdictCount(status, passing, total) {
  assert.ok(["pass", "fail", "compared"].includes(status), `status ${status}`);
  // One tool (case 17): compared, no verdict, nothing counted as passing or failing.
  if (status === "compared") return "is compared with one tool on every channel (no verdict)";
  return status === "pass" ? `passes on ${passing}/${total} channels` : `FAILS on ${total - passing} of ${total} channels`;
}

/** Bytes a page has downloaded: the document and every resource, headers included. */
function downloaded(page) {
  return page.evaluate(() => performance.getEntriesByType("navigation").concat(performance.getEntriesByType("resource"))
    .reduce((sum, e) => sum + (e.transferSize || e.encodedBodySize), 0));
}

test("a first visit of every case downloads at most 0.5 MB and verifies the drawn channels as the Node API does", async () => {
  const sizes = {};
  for (const id of caseIds()) {
    // A new page is a new browser context: nothing cached.
    const { page, errors } = await open();
    await page.goto(`${base}#case=${id}`);
    const { status, text } = await settled(page);
    assert.equal(status, "ready", `case ${id}: ${text}`);
    sizes[id] = await downloaded(page);
    assert.ok(sizes[id] <= 500_000, `case ${id}: the first visit downloads ${sizes[id]} bytes`);
    if (WITH_DATA.includes(id)) {
      // The channels the figures draw are verified as the Node API verifies them on NASA's
      // original files; the table says the others wait for it.
      const report = verifyCase(id, caseFiles(dataDir(), id), caseModels(dataDir(), id));
      // (the picker's figure aside: what it shows waits for the rest of the data)
      const drawn = await page.$$eval("figure[data-kind=values]:not([data-picked])", (f) => f.map((x) => x.dataset.channel));
      const rows = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => [x.dataset.channel, x.dataset.pass]));
      const expected = report.channels.filter((c) => drawn.includes(c.name)).map((c) => [c.name, String(c.pass)]);
      assert.deepEqual(rows, expected, `case ${id}: the drawn channels`);
      const rest = report.channels.length - expected.length;
      assert.equal(await page.evaluate(() => document.body.dataset.deferred), String(rest));
      assert.equal(await page.isVisible("#table-hint"), rest > 0, `case ${id}: the table says opening it downloads the rest`);
      if (report.status === "compared") {
        // One tool (case 17): no verdict on any channel, drawn or not.
        assert.equal(text, `Case ${id} ${verdictCount(report.status, 0, 0)} against NASA sims ${report.tools.join(", ")}` +
          (rest > 0 ? `; the verification table shows the other ${rest}` : ""));
      } else if (rest > 0) {
        // First what `aloft verify` says of the whole case (as the Node API says it), then the
        // drawn channels verified in the browser.
        const passing = report.channels.filter((c) => c.pass).length;
        const drawnPassing = expected.filter(([, pass]) => pass === "true").length;
        const total = report.channels.length + report.missing.length;
        assert.ok(text.startsWith(`Case ${id} ${verdictCount(report.status, passing, total)} (aloft verify, when this page was built); ` +
          `${drawnPassing}/${expected.length} drawn channels pass against NASA sims `), `case ${id}: ${text}`);
        assert.ok(text.endsWith(` in your browser; the verification table checks the other ${rest}`), `case ${id}: ${text}`);
      }
    }
    assert.deepEqual(errors, [], `case ${id}: console errors`);
    await page.close();
  }
  console.log(`first visit, bytes downloaded: ${JSON.stringify(sizes)}`);
});

test("the verdict line counts what passes, and of a failing case what fails", async () => {
  // Case 09 against NASA's data with every tool's altitude 1000 ft higher (the page's own
  // reduced CSVs, served in place of the binary form): the altitude fails, nothing else.
  const { page, errors } = await open();
  await page.route(/\/data\/09\/[^/]+\.(bin|bin\.gz|csv\.gz)$/, (route) => route.fulfill({ status: 404, body: "not found" }));
  await page.route(/\/data\/09\/[^/]+\.csv$/, (route) => {
    const name = new URL(route.request().url()).pathname.split("/").at(-1);
    const lines = readFileSync(path.join(root, "www/data/09", name), "utf8").trim().split(/\r?\n/);
    const k = lines[0].split(",").map((h) => h.trim()).indexOf("altitudeMsl_ft");
    assert.ok(k > 0, `${name} has the altitude`);
    const shifted = lines.map((line, i) => (i === 0 ? line : line.split(",").map((f, j) => (j === k ? String(Number(f) + 1000) : f)).join(",")));
    return route.fulfill({ status: 200, contentType: "text/csv", body: `${shifted.join("\n")}\n` });
  });
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "ready");
  const node = verifyCase("09", caseFiles(dataDir(), "09"), caseModels(dataDir(), "09"));
  assert.equal(node.status, "pass");
  // The build's verdict (NASA's own data) first, then the drawn channels: 5 of 6 pass here.
  assert.ok((await page.textContent("#verdict")).startsWith(`Case 09 passes on ${node.channels.length}/${node.channels.length} channels (aloft verify, when this page was built); 5/6 drawn channels pass against NASA sims `));
  await openTable(page);
  const fails = await page.$$eval("#summary-table tbody tr[data-pass=false]", (r) => r.map((x) => x.dataset.channel));
  assert.deepEqual(fails, ["altitudeMsl_ft"]);
  assert.equal(await page.textContent("#verdict"), `Case 09 FAILS on 1 of ${node.channels.length} channels against NASA sims 01, 02, 03, 04, 05, 06`);
  assert.equal(await page.textContent("#status"), await page.textContent("#verdict"));
  await page.close();
  // What `aloft verify` said when the page was built, had it failed: the failures counted.
  const built = await open();
  await built.page.route(/\/data\/index\.json$/, async (route) => {
    const index = JSON.parse(readFileSync(path.join(root, "www/data/index.json"), "utf8"));
    index.cases["11"].verified = { ...index.cases["11"].verified, status: "fail", passing: 28, total: 31 };
    return route.fulfill({ status: 200, contentType: "application/json", body: JSON.stringify(index) });
  });
  await built.page.goto(`${base}#case=11`);
  assert.equal((await settled(built.page)).status, "ready");
  assert.match(await built.page.textContent("#verdict"), /^Case 11 FAILS on 3 of 31 channels \(aloft verify, when this page was built\); 6\/6 drawn channels pass against NASA sims 04, 05 /);
  assert.deepEqual([...errors, ...built.errors].filter((e) => !/404/.test(e)), []);
  await built.page.close();
});

test("every defined case is drawn, with the verification the Node API computes", async () => {
  const { page, errors } = await open();
  await page.goto(base);
  assert.equal((await settled(page)).status, "ready");
  // With the table open, every case is verified on every channel.
  await openTable(page);
  assert.equal(await page.isVisible("#table-hint"), false, "a complete table does not offer to download the rest");
  const ids = await page.$$eval("#case option", (o) => o.map((x) => x.value));
  assert.deepEqual(ids, caseIds());
  for (const id of ids) {
    await page.selectOption("#case", id);
    await page.waitForFunction((id) => document.querySelector("#case-title").textContent.startsWith(`Case ${id}:`), id);
    const { status, text } = await settled(page);
    assert.equal(status, "ready", `case ${id}: ${text}`);
    const rows = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => [x.dataset.channel, x.dataset.pass]));
    if (WITH_DATA.includes(id)) {
      const channels = caseScenario(id).verification.channels;
      assert.equal(rows.length, channels.length, `case ${id} shows every compared channel`);
      // The same verdict per channel as the Node API on NASA's original files.
      const report = verifyCase(id, caseFiles(dataDir(), id), caseModels(dataDir(), id));
      assert.deepEqual(rows, report.channels.map((c) => [c.name, String(c.pass)]), `case ${id}: rows`);
      // Each row names the rule that judged it, as the report does.
      const rules = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => x.dataset.rule));
      assert.deepEqual(rules, report.channels.map((c) => c.rule), `case ${id}: rules`);
      // A case flown under interpretations names the one shown.
      assert.equal(await page.isVisible("#interpretation"), Boolean(report.interpretation), `case ${id}: interpretation`);
      if (report.interpretation) assert.match(await page.textContent("#interpretation"), new RegExp(`^Interpretation shown: ${report.interpretation}`));
      // The verdict can be read off the table: its judged distance and diameter + floor are shown
      // with the digits that order them (case 11 has channels a few 1e-4 over).
      const shownPairs = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => [...x.querySelectorAll("td")].slice(6, 8).map((td) => Number(td.textContent))));
      // (A channel one tool compares has no verdict: its row says "compared".)
      shownPairs.forEach(([d, b], k) => report.channels[k].rule === "single" ||
        assert.equal(d <= b, report.channels[k].pass, `case ${id}, ${report.channels[k].name}: ${d} against ${b}`));
      const passing = report.channels.filter((c) => c.pass).length;
      assert.ok(text.startsWith(`Case ${id} ${verdictCount(report.status, passing, channels.length)} against NASA sims `), `case ${id}: ${text}`);
    } else {
      assert.equal(rows.length, 0);
      assert.ok(await page.isVisible("#data-note"), `case ${id} says it has no NASA data`);
      assert.match(await page.textContent("#data-note"), /No NASA data for this case/);
    }
    for (const c of await canvasStats(page)) {
      assert.ok(c.ink > 0.02, `case ${id}, ${c.name}: canvas is blank (${(c.ink * 100).toFixed(2)} % drawn)`);
      // A track that stays over one point is its start and end marks only; on a difference
      // figure the tools' lines are drawn over aloft's, which shows at their sides.
      assert.ok(c.red > (c.name.startsWith("track") ? 100 : c.name.startsWith("errors") ? 150 : 300), `case ${id}, ${c.name}: aloft's curve is missing (${c.red} px)`);
    }
    // Plots first: the first figure starts near the top, above the table.
    const [figTop, tableTop] = await page.evaluate(() => [
      document.querySelector("figure[data-kind]").getBoundingClientRect().top + scrollY,
      document.querySelector("#summary").getBoundingClientRect().top + scrollY,
    ]);
    assert.ok(figTop < 420, `case ${id}: the first figure starts ${figTop} px down`);
    assert.ok(figTop < tableTop || !WITH_DATA.includes(id), `case ${id}: the table comes after the figures`);
    if (id === "09" || id === "15") {
      mkdirSync(path.join(root, "artifacts"), { recursive: true });
      await page.screenshot({ path: path.join(root, `artifacts/page-case-${id}.png`), fullPage: true });
    }
  }
  assert.deepEqual(errors, [], "console errors");
  await page.close();
});

test("switching cases quickly shows the last one picked", async () => {
  const { page, errors } = await open();
  await page.goto(base);
  await settled(page);
  // Hold the data of the earlier picks back until the last pick has been drawn, so an earlier
  // load always finishes after the last one: the page must drop it.
  let release;
  const held = new Promise((r) => (release = r));
  await page.route(/\/data\/(02|04|07)\//, async (route) => {
    await held;
    await route.continue();
  });
  for (const id of ["02", "04", "07", "10"]) await page.selectOption("#case", id);
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 10:"));
  assert.equal((await settled(page)).status, "ready");
  release();
  // Let the held loads arrive and be dropped.
  await page.waitForLoadState("networkidle");
  assert.match(await page.textContent("#case-title"), /^Case 10:/, "a slower earlier load must not win");
  assert.match(await page.textContent("#status"), /^Case 10 /);
  assert.equal(await page.inputValue("#case"), "10");
  assert.deepEqual(errors, []);
  await page.close();
});

test("a page built without NASA data says which model file a case needs", async () => {
  const { page } = await open();
  await page.route("**/data/**", (route) => route.fulfill({ status: 404, body: "not found" }));
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "error");
  assert.match(await page.textContent("#message"),
    /data\/models\/All_models\/cannonball_\w+\.dml: HTTP 404: this case flies NASA's model .*npm run build -- --data DIR/);
  await page.close();
});

test("resizing the window redraws the plots at the new size", async () => {
  const { page, errors } = await open();
  await page.goto(`${base}#case=06`);
  await settled(page);
  const wide = await canvasStats(page);
  await page.setViewportSize({ width: 700, height: 900 });
  await page.waitForFunction(
    (w) => document.querySelector("canvas").width !== w,
    wide[0].width,
    { timeout: 10_000 },
  );
  const narrow = await canvasStats(page);
  const css = await page.$eval("canvas", (c) => [Math.round(c.clientWidth * devicePixelRatio), Math.round(c.clientHeight * devicePixelRatio)]);
  assert.notEqual(narrow[0].width, wide[0].width);
  assert.deepEqual([narrow[0].width, narrow[0].height], css, "the canvas matches its new on-screen size");
  for (const c of narrow) assert.ok(c.ink > 0.02 && c.red > 300, `${c.name} after resize`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("a browser without WebAssembly gets a clear message", async () => {
  const { page } = await open();
  await page.addInitScript(() => {
    delete globalThis.WebAssembly;
  });
  await page.goto(base);
  const { status } = await settled(page);
  assert.equal(status, "error");
  assert.match(await page.textContent("#message"), /does not support WebAssembly/);
  await page.close();
});

test("the readout shows aloft's recorded value and each tool's NASA value at the time under the pointer", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "ready");
  const sim = Simulation.fromCase("09", caseModels(dataDir(), "09"));
  sim.run();
  const times = sim.channel("time");
  const nasa = caseFiles(dataDir(), "09");
  for (const [channel, fx] of [["altitudeMsl_ft", 0.37], ["eulerAngle_deg_Pitch", 0.81], ["longitude_deg", 0.12]]) {
    const fig = `figure[data-kind=values][data-channel=${channel}]`;
    await page.$eval(fig, (f) => f.scrollIntoView({ block: "center" }));
    const p = await plotPoint(page, fig, fx);
    await page.mouse.move(p.x, p.y);
    await page.waitForFunction((c) => !document.querySelector("#readout").hidden && document.querySelector("#readout").dataset.figure === `values:${c}`, channel);
    const r = JSON.parse(await page.$eval("#readout", (e) => e.dataset.json));
    const k = times.indexOf(r.t);
    assert.ok(k >= 0, `${channel}: readout time ${r.t} is an output time`);
    // The pointer's time, to within half an output step.
    const expected = fx * times.at(-1);
    assert.ok(Math.abs(r.t - expected) <= 0.05 + 1e-9 + times.at(-1) / 500, `${channel}: t = ${r.t}, pointer at ${expected}`);
    assert.equal(r.aloft, sim.channel(channel)[k], `${channel}: aloft at t = ${r.t}`);
    assert.ok(r.tools.length >= 4);
    for (const { tool, value } of r.tools) {
      const text = nasa[`Atmos_09_sim_${tool}.csv`];
      const atRow = csvValueAt(text, channel, r.t);
      assert.notEqual(atRow, undefined, `${channel}: sim ${tool} has a row at t = ${r.t}`);
      assert.equal(value, atRow, `${channel}: sim ${tool} at t = ${r.t}`);
    }
    const shown = await page.textContent("#readout");
    assert.match(shown, new RegExp(`${channel} at t = `));
  }
  // Leaving the figure hides it.
  await page.mouse.move(5, 5);
  await page.waitForFunction(() => document.querySelector("#readout").hidden);
  sim.free();
  assert.deepEqual(errors, []);
  await page.close();
});

test("dragging zooms every time figure, the wheel zooms, and the reset shows the whole run", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  await settled(page);
  const fig = "figure[data-kind=values][data-channel=altitudeMsl_ft]";
  await page.$eval(fig, (f) => f.scrollIntoView({ block: "center" }));
  assert.equal(await page.isDisabled("#zoom-reset"), true);
  const before = await page.evaluate(() => (document.body.dataset.window ? JSON.parse(document.body.dataset.window) : null));
  assert.equal(before, null);
  const a = await plotPoint(page, fig, 0.25);
  const b = await plotPoint(page, fig, 0.5);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, a.y, { steps: 4 });
  await page.mouse.move(b.x, b.y, { steps: 4 });
  await page.mouse.up();
  const w = await page.evaluate(() => (document.body.dataset.window ? JSON.parse(document.body.dataset.window) : null));
  assert.ok(Math.abs(w[0] - 7.5) < 0.2 && Math.abs(w[1] - 15) < 0.2, `window ${w}`);
  assert.equal(await page.isDisabled("#zoom-reset"), false);
  // Every time figure now spans the window.
  const spans = await page.evaluate(() => [...document.querySelectorAll("figure[data-kind=values], figure[data-kind=errors]")]
    .filter((f) => f.offsetParent !== null).map((f) => JSON.parse(f.dataset.layout)).map((l) => [l.x0, l.x1]));
  assert.ok(spans.length >= 13, "the picked channel's figure too");
  for (const [x0, x1] of spans) assert.deepEqual([x0, x1], w);
  // The wheel zooms in further around the pointer.
  const m = await plotPoint(page, fig, 0.5);
  await page.mouse.move(m.x, m.y);
  await page.mouse.wheel(0, -200);
  await page.waitForFunction((w) => { const v = (document.body.dataset.window ? JSON.parse(document.body.dataset.window) : null); return v && v[1] - v[0] < w[1] - w[0] - 1e-9; }, w);
  const z = await page.evaluate(() => (document.body.dataset.window ? JSON.parse(document.body.dataset.window) : null));
  assert.ok(z[0] > w[0] && z[1] < w[1], `wheel window ${z} inside ${w}`);
  // However far the wheel zooms in, the window keeps four output steps (0.1 s each), so it
  // always holds samples to draw; the readout of the old window is put away.
  await page.mouse.move(m.x, m.y + 2);
  await page.waitForFunction(() => !document.querySelector("#readout").hidden);
  for (let k = 0; k < 40; k++) await page.mouse.wheel(0, -500);
  await page.waitForFunction(() => { const v = JSON.parse(document.body.dataset.window ?? "null"); return v && v[1] - v[0] < 0.41; });
  const narrowest = await page.evaluate(() => JSON.parse(document.body.dataset.window));
  assert.ok(narrowest[1] - narrowest[0] >= 0.4 - 1e-9, `window ${narrowest}`);
  assert.equal(await page.isHidden("#readout"), true);
  // (An empty figure falls back to the axes −1 to 1; the altitude is near 10 000 ft.)
  const zl = await page.evaluate((s) => JSON.parse(document.querySelector(s).dataset.layout), fig);
  assert.ok(zl.y0 > 1000, `the altitude is drawn at the narrowest zoom: y from ${zl.y0} to ${zl.y1}`);
  await page.click("#zoom-reset");
  assert.equal(await page.evaluate(() => (document.body.dataset.window ? JSON.parse(document.body.dataset.window) : null)), null);
  const l = await page.evaluate((s) => JSON.parse(document.querySelector(s).dataset.layout), fig);
  assert.deepEqual([l.x0, l.x1], [0, 30]);
  assert.deepEqual(errors, []);
  await page.close();
});

/**
 * On the difference figure of `channel`: the values spanned by the band's pixels (#d8ecdf) in
 * the pixel column of time `t`, the one pixel's worth of value, and how many band pixels the
 * legend strip above the plotting area has.
 */
function bandAt(page, channel, t) {
  return page.$eval(`figure[data-kind=errors][data-channel=${channel}]`, (fig, t) => {
    const c = fig.querySelector("canvas");
    const l = JSON.parse(fig.dataset.layout);
    const k = c.width / c.clientWidth;
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    const band = (x, y) => {
      const i = 4 * (y * c.width + x);
      return Math.abs(data[i] - 0xd8) < 3 && Math.abs(data[i + 1] - 0xec) < 3 && Math.abs(data[i + 2] - 0xdf) < 3;
    };
    const x = Math.round(k * (l.left + ((t - l.x0) / (l.x1 - l.x0)) * (l.right - l.left)));
    const rows = [];
    for (let y = Math.round(k * l.top); y < Math.round(k * l.bottom); y++) if (band(x, y)) rows.push(y);
    let legend = 0;
    for (let y = 0; y < Math.round(k * l.top); y++) for (let xx = 0; xx < c.width; xx++) legend += band(xx, y);
    const value = (y) => l.y1 - ((y / k - l.top) / (l.bottom - l.top)) * (l.y1 - l.y0);
    return { hi: rows.length ? value(rows[0]) : null, lo: rows.length ? value(rows.at(-1)) : null, pixel: (l.y1 - l.y0) / (l.bottom - l.top), legend };
  }, t);
}

test("the difference figures draw the band the verdict allows, and no tool under aloft's line", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  for (const [id, channel, t] of [["09", "altitudeMsl_ft", 20], ["09", "eulerAngle_deg_Pitch", 12.5], ["11", "altitudeMsl_ft", 90], ["11", "eulerAngle_deg_Roll", 150]]) {
    await page.goto(`${base}#case=${id}`);
    assert.equal((await settled(page)).status, "ready");
    await page.$eval(`figure[data-kind=errors][data-channel=${channel}]`, (f) => f.scrollIntoView({ block: "center" }));
    // What the rule allows at t, from NASA's original files and the Node API's report: the
    // family, within diameter + floor of every tool; the pair, of the span between its two.
    const report = verifyCase(id, caseFiles(dataDir(), id), caseModels(dataDir(), id));
    const c = report.channels.find((x) => x.name === channel);
    const files = caseFiles(dataDir(), id);
    const values = c.tools.map((tool) => csvValueAt(files[Object.keys(files).find((f) => f.endsWith(`_sim_${tool}.csv`))], channel, t));
    assert.ok(values.every(Number.isFinite), `${id} ${channel}: every tool has a row at t = ${t}`);
    const sorted = [...values].sort((a, b) => a - b);
    const n = sorted.length;
    const median = n % 2 ? sorted[(n - 1) / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    const [min, max, bound] = [sorted[0] - median, sorted.at(-1) - median, c.diameter + c.floor];
    const [lo, hi] = c.rule === "pair" ? [min - bound, max + bound] : [max - bound, min + bound];
    assert.equal(c.rule, id === "09" ? "family" : "pair");
    const band = await bandAt(page, channel, t);
    assert.ok(band.hi !== null, `${id} ${channel}: a band at t = ${t}`);
    assert.ok(Math.abs(band.hi - hi) <= 2.5 * band.pixel && Math.abs(band.lo - lo) <= 2.5 * band.pixel,
      `${id} ${channel} at t = ${t}: band drawn ${band.lo}..${band.hi}, the rule allows ${lo}..${hi} (a pixel is ${band.pixel})`);
    assert.ok(band.legend > 50, `${id} ${channel}: the band is in the legend`);
  }
  // Case 11: aloft sits on sim05 (to a fraction of the pair's width), whose thin line
  // (#444444) is drawn over aloft's wide one on every difference figure.
  const stats = (await canvasStats(page, "#444444")).filter((x) => x.name.startsWith("errors:"));
  assert.equal(stats.length, 6);
  // (a plotting area is about 365 px wide here: most of sim05's line is on top)
  for (const x of stats) assert.ok(x.tool > 200, `${x.name}: sim05's line has ${x.tool} px`);
  assert.deepEqual(errors, []);
  await page.close();
});

/**
 * In the page: whether pixel `i` of RGBA `data` is the events' line (#b08a3e), at any
 * coverage from a third to full over white (a one-pixel line on a canvas spreads over two
 * columns).
 */
const EVENT_INK = `function eventInk(data, i) {
  const a = (255 - data[i + 2]) / (255 - 0x3e);
  return a > 0.3 && a < 1.05 && Math.abs(data[i] - (255 - a * (255 - 0xb0))) < 8 && Math.abs(data[i + 1] - (255 - a * (255 - 0x8a))) < 8;
}`;

test("case 17's figures mark its burnouts and staging where the Node API's run has them", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=17`);
  assert.equal((await settled(page)).status, "ready");
  const sim = Simulation.fromCase("17", caseModels(dataDir(), "17"));
  sim.run();
  const events = sim.triggeredEvents();
  sim.free();
  assert.deepEqual(events.map((e) => e.name), ["stage 1 burnout", "staging", "stage 2 burnout"]);
  // Per time figure: the share of the plotting area's rows in the events' colour (#b08a3e) in
  // the pixel column of each event's time, and of a time with no event.
  await page.addScriptTag({ content: EVENT_INK });
  const columns = await page.$$eval("figure[data-kind=values], figure[data-kind=errors]", (figures, times) =>
    figures.filter((f) => f.offsetParent !== null).map((fig) => {
      const c = fig.querySelector("canvas");
      const l = JSON.parse(fig.dataset.layout);
      const k = c.width / c.clientWidth;
      const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
      const share = (t) => {
        const x = Math.round(k * (l.left + ((t - l.x0) / (l.x1 - l.x0)) * (l.right - l.left)));
        let n = 0;
        let rows = 0;
        for (let y = Math.round(k * l.top) + 1; y < Math.round(k * l.bottom) - 1; y++, rows++) {
          // (the line is one CSS pixel wide, and plotters rounds its own way: look two
          // device pixels either side of x)
          n += [-2, -1, 0, 1, 2].some((d) => {
            return eventInk(data, 4 * (y * c.width + x + d));
          });
        }
        return n / rows;
      };
      return { name: `${fig.dataset.kind}:${fig.dataset.channel}`, at: times.map(share), none: share(100) };
    }), events.map((e) => e.time));
  // The case's departures are listed beside its tools, as the report gives them.
  const listed = await page.$$eval("#exclusions li.departure", (lis) => lis.map((li) => li.textContent));
  assert.equal(listed.length, 3, listed.join("\n"));
  assert.ok(listed.every((t) => t.startsWith("sim 06 departs from the case's files (compared all the same): ")), listed.join("\n"));
  assert.ok(columns.length >= 6, `${columns.length} time figures`);
  for (const c of columns) {
    // (curves cross the line in places; most of it shows)
    for (const [i, v] of c.at.entries()) assert.ok(v > 0.5, `${c.name}: ${events[i].name} marked on ${(100 * v).toFixed(0)} % of the column`);
    assert.ok(c.none < 0.02, `${c.name}: ${(100 * c.none).toFixed(0)} % of the column at t = 100 s, where nothing happens`);
  }
  // A case without events has no marks.
  await page.goto(`${base}#case=11`);
  assert.equal((await settled(page)).status, "ready");
  await page.addScriptTag({ content: EVENT_INK });
  const brown = await page.$$eval("figure[data-kind=values] canvas", (cs) => cs.map((c) => {
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) n += eventInk(data, i);
    return n;
  }));
  assert.ok(brown.every((n) => n < 20), `case 11's figures have ${brown} pixels in the events' colour`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the channel picker plots any recorded channel, with the NASA tools' data where they have it", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=11`);
  assert.equal((await settled(page)).status, "ready");
  const sim = Simulation.fromCase("11", caseModels(dataDir(), "11"));
  sim.run();
  const times = sim.channel("time");
  // Every channel the run records (the F-16's controls, thrust, forces, α...), time aside.
  const options = await page.$$eval("#channel-pick option", (o) => o.map((x) => x.value));
  assert.deepEqual(options.sort(), sim.availableChannels().filter((n) => n !== "time").sort());
  const nasa = await page.$$eval("#channel-pick optgroup", (g) => g.map((x) => [x.label, x.children.length]));
  assert.deepEqual(nasa[0], ["with NASA's data", caseScenario("11").verification.channels.length]);
  assert.equal(await page.inputValue("#channel-pick"), "angleOfAttack_deg", "α first");
  const fig = "figure[data-kind=values][data-picked]";
  /** The readout of the picked figure at fraction `fx` of the run. */
  const readAt = async (channel, fx) => {
    await page.$eval(fig, (f) => f.scrollIntoView({ block: "center" }));
    const p = await plotPoint(page, fig, fx);
    await page.mouse.move(p.x, p.y);
    await page.waitForFunction((c) => !document.querySelector("#readout").hidden && document.querySelector("#readout").dataset.figure === `values:${c}`, channel);
    const r = JSON.parse(await page.$eval("#readout", (e) => e.dataset.json));
    await page.mouse.move(5, 5);
    return r;
  };
  // A vehicle's own signal: the elevator, as the npm package records it.
  await page.selectOption("#channel-pick", "elevatorDeflection_deg");
  const el = await readAt("elevatorDeflection_deg", 0.4);
  assert.equal(el.aloft, sim.channel("elevatorDeflection_deg")[times.indexOf(el.t)]);
  assert.equal(el.unit, "deg");
  assert.deepEqual(el.tools, []);
  assert.ok(await page.isHidden("figure[data-kind=errors][data-picked]"), "no NASA data: no difference figure");
  assert.match(await page.textContent("#pick-note"), /NASA's tools do not report this channel/);
  // A compared channel the first visit did not download (Mach): picking it downloads the rest,
  // and the figure has the tools' values, as in NASA's files, and their difference figure.
  assert.notEqual(await page.evaluate(() => document.body.dataset.deferred), "0");
  await page.selectOption("#channel-pick", "mach");
  await page.waitForFunction(() => document.body.dataset.status === "ready" && document.body.dataset.deferred === "0", null, { timeout: 60_000 });
  assert.equal(await page.inputValue("#channel-pick"), "mach");
  assert.ok(await page.isVisible("figure[data-kind=errors][data-picked]"));
  const m = await readAt("mach", 0.7);
  assert.equal(m.aloft, sim.channel("mach")[times.indexOf(m.t)]);
  const files = caseFiles(dataDir(), "11");
  assert.deepEqual(m.tools.map((t) => t.tool), ["04", "05"]);
  for (const { tool, value } of m.tools) assert.equal(value, csvValueAt(files[`Atmos_11_sim_${tool}.csv`], "mach", m.t), `sim ${tool}`);
  const picked = (await canvasStats(page, "#444444")).filter((c) => c.name.endsWith(":mach"));
  assert.equal(picked.length, 2);
  for (const c of picked) assert.ok(c.red > 150 && c.tool > 150, `${c.name}: aloft ${c.red} px, sim05 ${c.tool} px`);
  // The pick stays across cases that record it.
  await page.selectOption("#case", "09");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09:"));
  await settled(page);
  assert.equal(await page.inputValue("#channel-pick"), "mach");
  sim.free();
  assert.deepEqual(errors, []);
  await page.close();
});

/** Pixels of colour `hex` (within 6 of each component) on the canvas of `selector`. */
function colourPixels(page, selector, hex) {
  return page.$eval(selector, (fig, hex) => {
    const [r0, g0, b0] = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
    const c = fig.querySelector("canvas");
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) n += Math.abs(data[i] - r0) < 6 && Math.abs(data[i + 1] - g0) < 6 && Math.abs(data[i + 2] - b0) < 6;
    return n;
  }, hex);
}

test("an edited run draws the case as it was beneath, faint; a track near a pole is also drawn about the pole", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "ready");
  const fig = "figure[data-kind=values][data-channel=altitudeMsl_ft]";
  const before = "#a0a8c8";
  assert.ok((await colourPixels(page, fig, before)) < 20, "the case as defined has no faint line of its own");
  // 2000 ft higher: the figure spans both runs, the case's (#a0a8c8) beneath the edited one.
  await page.click("#edit-open");
  await page.fill('[data-path="initial.altitude"]', "2000 ft");
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09, edited:"));
  assert.equal((await settled(page)).status, "ready");
  const sim = Simulation.fromCase("09", caseModels(dataDir(), "09"));
  sim.run();
  const original = sim.channel("altitudeMsl_ft");
  sim.free();
  const spans = async () => {
    const l = await page.$eval(fig, (f) => JSON.parse(f.dataset.layout));
    return [l.y0, l.y1];
  };
  const [y0, y1] = await spans();
  assert.ok(y0 <= Math.min(...original) && y1 >= Math.max(...original) + 2000, `the altitude axis ${y0}..${y1} spans both runs`);
  assert.ok((await colourPixels(page, fig, before)) > 300, "the case is drawn beneath");
  // A second edit still shows the case as defined, not the first edit.
  await page.click("#edit-open");
  await page.fill('[data-path="initial.altitude"]', "4000 ft");
  await page.click("#editor-run");
  await page.waitForFunction(() => {
    const p = new URLSearchParams(location.hash.slice(1)).get("scenario");
    return document.body.dataset.status === "ready" && p && JSON.parse(atob(p.replace(/-/g, "+").replace(/_/g, "/"))).initial.altitude === "4000 ft";
  });
  const [z0, z1] = await spans();
  assert.ok(z0 <= Math.min(...original) && z1 >= Math.max(...original) + 4000, `the axis ${z0}..${z1} holds the case's run and the second edit`);
  // Followed from a link, an edit has the case beneath too.
  const link = await page.evaluate(() => location.hash);
  const other = await open({ viewport: { width: 1400, height: 1000 } });
  await other.page.goto(`${base}${link}`);
  assert.equal((await settled(other.page)).status, "ready");
  assert.match(await other.page.textContent("#case-title"), /^Case 09, edited:/);
  assert.ok((await colourPixels(other.page, fig, before)) > 300, "a link's edit has the case beneath");
  await other.page.close();
  // No pole near case 09; case 15 circles the North Pole, seen from above it.
  assert.ok(await page.isHidden("figure[data-polar]"));
  await page.selectOption("#case", "15");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 15:"));
  assert.equal((await settled(page)).status, "ready");
  assert.ok(await page.isVisible("figure[data-polar]"));
  await page.$eval("figure[data-polar]", (f) => f.scrollIntoView({ block: "center" }));
  const s15 = Simulation.fromCase("15", caseModels(dataDir(), "15"));
  s15.run();
  const [lat, lon] = [s15.channel("latitude_deg"), s15.channel("longitude_deg")];
  s15.free();
  const l = await page.$eval("figure[data-polar]", (f) => JSON.parse(f.dataset.layout));
  // One scale on both axes (a circle is round), and aloft's end, the filled dot, where the
  // projection puts it: (90° − latitude) from the pole, at its longitude.
  const [kx, ky] = [(l.x1 - l.x0) / (l.right - l.left), (l.y1 - l.y0) / (l.bottom - l.top)];
  assert.ok(Math.abs(kx / ky - 1) < 0.08, `scales ${kx} and ${ky} per pixel`);
  const r = 90 - lat.at(-1);
  const [ex, ey] = [r * Math.sin((lon.at(-1) * Math.PI) / 180), -r * Math.cos((lon.at(-1) * Math.PI) / 180)];
  const dot = await page.$eval("figure[data-polar]", (f, [ex, ey, l]) => {
    const c = f.querySelector("canvas");
    const k = c.width / c.clientWidth;
    const px = Math.round(k * (l.left + ((ex - l.x0) / (l.x1 - l.x0)) * (l.right - l.left)));
    const py = Math.round(k * (l.top + ((l.y1 - ey) / (l.y1 - l.y0)) * (l.bottom - l.top)));
    const { data } = c.getContext("2d").getImageData(px - 2, py - 2, 5, 5);
    let red = 0;
    for (let i = 0; i < data.length; i += 4) red += data[i] > 180 && data[i + 1] < 80 && data[i + 2] < 80;
    return red;
  }, [ex, ey, l]);
  assert.ok(dot >= 20, `aloft's end dot at (${ex}, ${ey}): ${dot} of 25 px red`);
  assert.ok(Math.abs(l.x0) < 0.2 && Math.abs(l.y1) < 0.2, "about the pole, a few nautical miles out");
  assert.deepEqual(errors, []);
  await page.close();
});

test("a long run says how far it has flown: a case its verification's runs, an edited one its simulated time, and each runs as one run", async () => {
  const { page, errors } = await open({ acceptDownloads: true, viewport: { width: 1400, height: 1000 } });
  // Every text the status line shows, in order.
  await page.addInitScript(() => {
    window.__statuses = [];
    document.addEventListener("DOMContentLoaded", () => {
      const el = document.querySelector("#status");
      new MutationObserver(() => window.__statuses.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
    });
  });
  await page.goto(`${base}#case=11`);
  assert.equal((await settled(page)).status, "ready");
  const statuses = () => page.evaluate(() => window.__statuses.splice(0));
  const first = await statuses();
  assert.ok(first.includes("Running case 11 (180 s of flight, and the verification's runs)…"));
  // Case 11 (no readings to choose between) is flown with its dispersed twin: 360 s, said as
  // they go, at least 1, 5, 21 and 85 s of it.
  const verifying = first.map((t) => /^Verifying case 11: ([\d.]+) s of 360 s of flight flown \(the verification's runs\)…$/.exec(t)).filter(Boolean).map((m) => Number(m[1]));
  assert.ok(verifying.length >= 4, `progress: ${first}`);
  assert.ok(verifying.every((t, i) => t < 360 && (i === 0 || t > verifying[i - 1])), `progress: ${verifying}`);
  // Flown in pieces, the run shown is the npm package's run of the case (the report itself is
  // compared in "every defined case is drawn").
  const [shown] = await Promise.all([page.waitForEvent("download"), page.click("#download-csv")]);
  const asWritten = Simulation.fromCase("11", caseModels(dataDir(), "11"));
  asWritten.run();
  assert.equal(readFileSync(await shown.path(), "utf8"), asWritten.toCsv());
  asWritten.free();
  await page.click("#edit-open");
  await page.fill('[data-path="initial.altitude"]', "12000 ft");
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11, edited:"));
  assert.equal((await settled(page)).status, "ready");
  // From 1 s of flight, each piece at most four times the last: at least 1, 5, 21 and 85 s
  // are said before the 180 s are flown, whatever the machine's speed.
  const times = (await statuses()).map((t) => /^Running the edited scenario: t = ([\d.]+) s of 180 s…$/.exec(t)).filter(Boolean).map((m) => Number(m[1]));
  assert.ok(times.length >= 4, `progress: ${times}`);
  assert.ok(times.every((t, i) => t < 180 && (i === 0 || t > times[i - 1])), `progress: ${times}`);
  // Flown in pieces, it is the one run the npm package flies.
  const edited = JSON.parse(Buffer.from(new URLSearchParams((await page.evaluate(() => location.hash)).slice(1)).get("scenario"), "base64url").toString("utf8"));
  assert.equal(edited.initial.altitude, "12000 ft");
  const [d] = await Promise.all([page.waitForEvent("download"), page.click("#download-csv")]);
  const sim = new Simulation(edited, caseModels(dataDir(), "11"));
  sim.run();
  assert.equal(readFileSync(await d.path(), "utf8"), sim.toCsv());
  sim.free();
  assert.deepEqual(errors, []);
  await page.close();
});

test("each NASA tool can be hidden and shown, on every figure", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=02`);
  await settled(page);
  const tools = await page.$$eval("#tool-list input", (i) => i.map((x) => x.value));
  assert.deepEqual(tools, verifyCase("02", caseFiles(dataDir(), "02"), caseModels(dataDir(), "02")).tools);
  // The last tool is drawn last, so where the tools agree to the pixel its curve is the one on top.
  const last = tools.at(-1);
  const colour = await page.$$eval("#tool-list .swatch", (s) => getComputedStyle(s.at(-1)).backgroundColor);
  const hex = `#${colour.match(/\d+/g).slice(0, 3).map((v) => Number(v).toString(16).padStart(2, "0")).join("")}`;
  const shown = await canvasStats(page, hex);
  const values = shown.filter((c) => !c.name.startsWith("track"));
  // Visible over aloft's line wherever it is not under another tool's (the altitude always is).
  assert.ok(shown.find((c) => c.name === "values:altitudeMsl_ft").tool > 150, `sim ${last} on the altitude figure`);
  assert.ok(values.filter((c) => c.tool > 150).length >= values.length / 2, `sim ${last} is drawn on the time figures: ${values.map((c) => c.tool)}`);
  await page.uncheck(`#tool-list input[value="${last}"]`);
  const off = await canvasStats(page, hex);
  for (const c of off) assert.ok(c.tool < 5, `${c.name}: sim ${last} is hidden (${c.tool} px left)`);
  await page.check(`#tool-list input[value="${last}"]`);
  const again = await canvasStats(page, hex);
  assert.deepEqual(again.map((c) => c.tool), shown.map((c) => c.tool));
  assert.deepEqual(errors, []);
  await page.close();
});

test("downloads: aloft's run as CSV, the report as JSON, and each figure as PNG", async () => {
  const { page, errors } = await open({ acceptDownloads: true });
  await page.goto(`${base}#case=09`);
  await settled(page);
  const fetchDownload = async (click) => {
    const [d] = await Promise.all([page.waitForEvent("download"), click()]);
    return { name: d.suggestedFilename(), bytes: readFileSync(await d.path()) };
  };
  const csv = await fetchDownload(() => page.click("#download-csv"));
  assert.equal(csv.name, "aloft-case-09.csv");
  const sim = Simulation.fromCase("09", caseModels(dataDir(), "09"));
  sim.run();
  assert.equal(csv.bytes.toString("utf8"), sim.toCsv(), "the page's CSV is the run's, as `aloft run --csv` writes it");
  sim.free();
  const report = await fetchDownload(() => page.click("#download-report"));
  const r = JSON.parse(report.bytes.toString("utf8"));
  const node = verifyCase("09", caseFiles(dataDir(), "09"), caseModels(dataDir(), "09"));
  assert.equal(r.id, "09");
  assert.equal(r.digest, node.digest);
  assert.deepEqual(r.channels.map((c) => [c.name, c.pass, c.distance, c.diameter]), node.channels.map((c) => [c.name, c.pass, c.distance, c.diameter]));
  const png = await fetchDownload(() => page.click("figure[data-kind=values][data-channel=altitudeMsl_ft] .png"));
  assert.equal(png.name, "aloft-case-09-altitudeMsl_ft.png");
  assert.deepEqual([...png.bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  const [w, h] = [png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)];
  const size = await page.$eval("figure[data-kind=values][data-channel=altitudeMsl_ft] canvas", (c) => [c.width, c.height]);
  assert.deepEqual([w, h], size);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the scenario editor runs an edited case in the browser exactly as the CLI does, and shares it by URL", async () => {
  const { page, errors } = await open({ acceptDownloads: true, viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  await settled(page);
  await page.click("#edit-open");
  // A bare number where degrees were meant: the error says so, beside the field.
  await page.fill('[data-path="initial.latitude"]', "45");
  await page.click("#editor-run");
  await page.waitForSelector(".field-error");
  const note = await page.$eval(".field-error", (e) => [e.previousElementSibling.querySelector("input").dataset.path, e.textContent]);
  assert.equal(note[0], "initial.latitude");
  assert.match(note[1], /bare number is SI, radians/);
  assert.equal(await page.$eval("#editor", (d) => d.open), true, "the editor stays open on an error");
  // An edit that runs: a higher start, a west wind, a speed instead of NED components.
  await page.fill('[data-path="initial.latitude"]', "10 deg");
  await page.fill('[data-path="initial.altitude"]', "1500 ft");
  await page.selectOption("#wind-mode", "constant");
  await page.fill('[data-path="wind.velocity_ned[1]"]', "15 knots");
  await page.selectOption("#velocity-mode", "ground_speed");
  await page.fill('[data-path="initial.velocity.ground_speed"]', "1200 ft/s");
  await page.fill('[data-path="initial.velocity.flight_path"]', "40 deg");
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09, edited:"));
  const { status } = await settled(page);
  assert.equal(status, "ready");
  assert.equal(await page.$eval("#editor", (d) => d.open), false);
  assert.ok(await page.isHidden("#errors"), "an edited scenario has no NASA comparison");
  assert.match(await page.textContent("#verdict"), /Edited scenario, run on its own/);
  const hash = await page.evaluate(() => location.hash);
  assert.match(hash, /^#case=09&scenario=/);
  const edited = JSON.parse(Buffer.from(new URLSearchParams(hash.slice(1)).get("scenario"), "base64url").toString("utf8"));
  assert.equal(edited.initial.altitude, "1500 ft");
  assert.deepEqual(edited.initial.velocity, { ground_speed: "1200 ft/s", flight_path: "40 deg" });
  for (const c of await canvasStats(page)) assert.ok(c.red > 300, `${c.name} drawn`);
  const [d] = await Promise.all([page.waitForEvent("download"), page.click("#download-csv")]);
  const csv = readFileSync(await d.path(), "utf8");
  // The CLI, on the same scenario.
  const work = mkdtempSync(path.join(tmpdir(), "aloft-editor-"));
  try {
    writeFileSync(path.join(work, "edited.json"), JSON.stringify(edited));
    const cli = path.join(root, "target/release/aloft");
    execFileSync(cli, ["run", path.join(work, "edited.json"), "--data", dataDir(), "--csv", path.join(work, "cli.csv")], { stdio: "pipe" });
    assert.equal(csv, readFileSync(path.join(work, "cli.csv"), "utf8"), "the page's run of the edited scenario equals the CLI's");
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
  // The URL brings the edited scenario back.
  const again = await browser.newPage();
  await again.goto(`${base}${hash}`);
  await again.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09, edited:"));
  assert.equal((await settled(again)).status, "ready");
  await again.close();
  // Back to the case: verified again.
  await page.click("#edit-open");
  await page.click("#editor-reset");
  await page.waitForFunction(() => /^Case 09 (passes|FAILS)/.test(document.querySelector("#status").textContent));
  assert.equal(await page.evaluate(() => location.hash), "#case=09");
  assert.deepEqual(errors, []);
  await page.close();
});

test("a link the page cannot follow says why, shows the case as defined and keeps the link", async () => {
  const { page, errors } = await open();
  const bad = caseScenario("09");
  delete bad.verification;
  bad.initial.altitude = "100 fts";
  for (const [hash, id, says] of [
    [`#case=09&scenario=${Buffer.from(JSON.stringify(bad)).toString("base64url")}`, "09", /^The scenario in this link could not be run: .*initial\.altitude.*fts.* Showing case 09 as defined instead\.$/],
    ["#case=09&scenario=not*base64", "09", /^The scenario in this link could not be read \(it is not base64url-encoded JSON\)\. Showing case 09 as defined instead\.$/],
    ["#case=99", "01", /^This link names case '99', which is not one of aloft's check-cases \(01, .*\)\. Showing case 01 as defined instead\.$/],
  ]) {
    await page.goto("about:blank");
    await page.goto(`${base}${hash}`);
    await page.waitForFunction(() => document.body.dataset.status === "ready" && !document.querySelector("#message").hidden, null, { timeout: 60_000 });
    assert.match(await page.textContent("#message"), says, hash);
    assert.match(await page.textContent("#case-title"), new RegExp(`^Case ${id}: `), hash);
    assert.equal(await page.evaluate(() => location.hash), hash, "the link is left as it was");
  }
  // Followed from a page already showing a case, an unknown case keeps that one.
  await page.evaluate(() => { location.hash = "#case=77"; });
  await page.waitForFunction(() => /Still showing case 01\.$/.test(document.querySelector("#message").textContent));
  assert.match(await page.textContent("#case-title"), /^Case 01: /);
  assert.deepEqual(errors, []);
  await page.close();
});

test("an edited scenario that records only some channels shows the rest as not recorded", async () => {
  const { page, errors } = await open();
  const scenario = caseScenario("09");
  delete scenario.verification;
  scenario.record = { channels: ["altitudeMsl_ft", "latitude_deg", "longitude_deg"] };
  const hash = `#case=09&scenario=${Buffer.from(JSON.stringify(scenario)).toString("base64url")}`;
  await page.goto(`${base}${hash}`);
  const { status } = await settled(page);
  assert.equal(status, "ready");
  const notes = await page.$$eval("figure[data-kind=values] .fig-note", (n) => n.map((x) => [x.parentElement.dataset.channel, x.textContent]));
  assert.deepEqual(notes.map((n) => n[0]).sort(), ["eulerAngle_deg_Pitch", "eulerAngle_deg_Roll", "eulerAngle_deg_Yaw"]);
  assert.match(notes[0][1], /not one aloft records in this run/);
  const drawn = (await canvasStats(page)).filter((c) => /altitude|itude_deg|track/.test(c.name));
  for (const c of drawn) assert.ok(c.red > 100, `${c.name} is drawn`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("an unmodified case run from the editor is verified against NASA's data", async () => {
  const { page, errors } = await open();
  await page.goto(`${base}#case=06`);
  await settled(page);
  await page.click("#edit-open");
  await page.click("#editor-run");
  await page.waitForFunction(() => /^Case 06 (passes|FAILS)/.test(document.querySelector("#status").textContent));
  assert.match(await page.textContent("#case-title"), /^Case 06: /);
  assert.ok(await page.isVisible("#errors"));
  assert.deepEqual(errors, []);
  await page.close();
});

test("a missing NASA file leaves its tool out, with a notice, and the case is verified against the rest", async () => {
  const { page, errors } = await open();
  await page.route(/\/data\/09\/Atmos_09_sim_03\.(csv|bin)(\.gz)?$/, (route) => route.fulfill({ status: 404, body: "not found" }));
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "ready");
  await openTable(page);
  const text = await page.textContent("#status");
  assert.match(text, /^Case 09 incomplete: \d+\/\d+ channels pass against the NASA sims 01, 02, 04, 05, 06 that loaded \(missing: Atmos_09_sim_03\.csv\)/);
  assert.ok(await page.isVisible("#notices"));
  assert.match(await page.textContent("#notices"), /Atmos_09_sim_03\.csv did not load/);
  assert.deepEqual(await page.$$eval("#tool-list input", (i) => i.map((x) => x.value)), ["01", "02", "04", "05", "06"]);
  // The comparison with the tools that remain is the Node API's on the same files.
  const files = caseFiles(dataDir(), "09");
  delete files["Atmos_09_sim_03.csv"];
  const node = verifyCase("09", files, caseModels(dataDir(), "09"));
  const rows = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => [x.dataset.channel, x.dataset.pass]));
  assert.deepEqual(rows, node.channels.map((c) => [c.name, String(c.pass)]));
  assert.deepEqual(errors.filter((e) => !/404/.test(e)), []);
  await page.close();
  // A damaged file is left out the same way (a new page: the last one keeps what it downloaded).
  // Damaged: bytes that are not the binary form (and, had the page fallen back to it, a CSV
  // with a field that is not a number); in the first part, and in the rest.
  for (const part of ["bin", "more\\.bin"]) {
    const { page, errors } = await open();
    await page.route(new RegExp(`/data/09/Atmos_09_sim_05\\.${part}(\\.gz)?$`), (route) => route.fulfill({ status: 200, body: "ALOFTTD1garbage" }));
    await page.goto(`${base}#case=09`);
    await settled(page);
    await openTable(page);
    assert.match(await page.textContent("#status"), /^Case 09 incomplete/, part);
    assert.match(await page.textContent("#notices"), /Atmos_09_sim_05\.csv could not be read and is left out: .*(header|bytes)/, part);
    assert.deepEqual(errors, [], part);
    await page.close();
  }
});

test("on a phone the page fits its width, one figure per row, legends inside each figure, a sticky table column", async () => {
  const { page, errors } = await open({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
  mkdirSync(path.join(root, "artifacts"), { recursive: true });
  for (const id of ["09", "11"]) {
    await page.goto(`${base}#case=${id}`);
    assert.equal((await settled(page)).status, "ready");
    await openTable(page);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    assert.ok(overflow <= 0, `case ${id}: the page overflows sideways by ${overflow} px`);
    const boxes = await page.$$eval("figure[data-kind] canvas", (cs) => cs.filter((c) => c.offsetParent).map((c) => c.getBoundingClientRect()).map((r) => [r.left, r.right, r.top]));
    for (const [left, right] of boxes) assert.ok(left >= 0 && right <= 390, `a figure spans ${left}..${right}`);
    const tops = boxes.map((b) => b[2]);
    assert.ok(tops.every((t, i) => i === 0 || t > tops[i - 1]), "one figure per row");
    for (const c of await canvasStats(page)) assert.ok(c.ink > 0.02 && c.red > 300, `case ${id}, ${c.name} on the phone`);
    const sticky = await page.$eval("#summary-table tbody th", (th) => getComputedStyle(th).position);
    assert.equal(sticky, "sticky");
    await page.screenshot({ path: path.join(root, `artifacts/page-phone-case-${id}.png`), fullPage: true });
  }
  // A tap on a figure shows its readout (a touch has no hover), and stays after the finger
  // lifts; a touch elsewhere puts it away.
  const fig = "figure[data-kind=values][data-channel=altitudeMsl_ft]";
  await page.$eval(fig, (f) => f.scrollIntoView({ block: "center" }));
  const p = await plotPoint(page, fig, 0.5);
  await page.touchscreen.tap(p.x, p.y);
  await page.waitForFunction(() => !document.querySelector("#readout").hidden && document.querySelector("#readout").dataset.figure === "values:altitudeMsl_ft");
  await page.touchscreen.tap(5, 5);
  await page.waitForFunction(() => document.querySelector("#readout").hidden);
  assert.deepEqual(errors, []);
  await page.close();
  const desktop = await open({ viewport: { width: 1400, height: 1000 } });
  await desktop.page.goto(`${base}#case=09`);
  await settled(desktop.page);
  await desktop.page.screenshot({ path: path.join(root, "artifacts/page-desktop-case-09.png") });
  await desktop.page.close();
});

test("on a phone each channel's result is on screen beside its name; at 1280 px no editor field cuts its value off", async () => {
  const { page, errors } = await open({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
  await page.goto(`${base}#case=11`);
  assert.equal((await settled(page)).status, "ready");
  await openTable(page);
  await page.$eval("#summary-table", (t) => t.scrollIntoView({ block: "start" }));
  // Where each row's channel name and result are on screen, and what is drawn at the result's middle.
  const seen = () => page.$$eval("#summary-table tbody tr", (rows) => rows.map((tr) => {
    const [th, td] = [tr.querySelector("th"), tr.querySelector("td.result")];
    const [a, b] = [th.getBoundingClientRect(), td.getBoundingClientRect()];
    const top = document.elementFromPoint((b.left + b.right) / 2, (b.top + b.bottom) / 2);
    return { channel: tr.dataset.channel, name: [a.left, a.right], result: [b.left, b.right], text: td.textContent, onTop: top === td };
  }));
  const wrap = await page.$eval("#summary .table-wrap", (w) => [w.scrollWidth, w.clientWidth]);
  assert.ok(wrap[0] > wrap[1] + 100, `the table is wider than the phone (${wrap}), so it scrolls`);
  for (const scroll of [0, 0.5, 1]) {
    await page.$eval("#summary .table-wrap", (w, f) => { w.scrollLeft = f * (w.scrollWidth - w.clientWidth); }, scroll);
    const rows = await seen();
    assert.equal(rows.length, 31);
    for (const r of rows.slice(0, 12)) {
      // (rows below the fold are off screen vertically; their columns are placed the same)
      assert.ok(r.name[0] >= 0 && r.name[1] <= 390, `${r.channel}: its name at ${r.name} (scrolled ${scroll})`);
      assert.ok(r.result[0] >= r.name[1] - 1 && r.result[1] <= 390, `${r.channel}: its result at ${r.result} (scrolled ${scroll})`);
      assert.ok(r.onTop, `${r.channel}: its result is not covered (scrolled ${scroll})`);
      assert.match(r.text, /^pass/);
    }
  }
  assert.deepEqual(errors, []);
  await page.close();
  // The editor at 1280 px: every field shows its whole value (the F-16's KFFA latitude has 17 digits).
  const desk = await open({ viewport: { width: 1280, height: 900 } });
  for (const id of ["11", "09"]) {
    await desk.page.goto(`${base}#case=${id}`);
    assert.equal((await settled(desk.page)).status, "ready");
    await desk.page.click("#edit-open");
    for (const [select, value] of [["#velocity-mode", "ned"], ["#velocity-mode", "airspeed"], ["#vehicle-mode", "simple"]]) {
      await desk.page.selectOption(select, value);
      const fields = await desk.page.$$eval("#editor-form .editor-grid input:not([type=file])", (is) => is.filter((i) => i.offsetParent)
        .map((i) => ({ path: i.dataset.path, value: i.value, scroll: i.scrollWidth, width: i.clientWidth })));
      assert.ok(fields.some((f) => f.value.length > 0), `case ${id}: fields are filled`);
      for (const f of fields) assert.ok(f.scroll <= f.width, `case ${id}, ${f.path}: "${f.value}" needs ${f.scroll} px, shown in ${f.width}`);
    }
    const lat = await desk.page.$eval('[data-path="initial.latitude"]', (i) => i.value);
    if (id === "11") assert.ok(lat.length >= 20, lat);
    await desk.page.click("#editor-cancel");
  }
  assert.deepEqual(desk.errors, []);
  await desk.page.close();
});

test("the editor flies a vehicle given by numbers, and a DAVE-ML file the user uploads", async () => {
  const { page, errors } = await open({ acceptDownloads: true, viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  await settled(page);
  const csvOfPage = async () => {
    const [d] = await Promise.all([page.waitForEvent("download"), page.click("#download-csv")]);
    return readFileSync(await d.path(), "utf8");
  };
  // The sphere written out as mass and coefficients, with twice the drag.
  await page.click("#edit-open");
  await page.selectOption("#vehicle-mode", "simple");
  assert.equal(await page.inputValue('[data-path="vehicle.mass"]'), "1 slug");
  await page.fill('[data-path="vehicle.aero.coefficients.CD"]', "0.2");
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09, edited:"));
  await settled(page);
  const edited = JSON.parse(Buffer.from(new URLSearchParams((await page.evaluate(() => location.hash)).slice(1)).get("scenario"), "base64url").toString("utf8"));
  assert.equal(edited.vehicle.aero.coefficients.CD, 0.2);
  const sim = new Simulation(edited);
  sim.run();
  assert.equal(await csvOfPage(), sim.toCsv(), "the page flies the written-out vehicle as Node does");
  sim.free();
  // NASA's cannonball aerodynamics with CD = 0.3, uploaded in place of NASA's file.
  await page.click("#edit-open");
  await page.selectOption("#vehicle-mode", "models");
  const models = caseModels(dataDir(), "09");
  const aeroRef = Object.keys(models).find((r) => r.endsWith("cannonball_aero.dml"));
  const changed = models[aeroRef].replace('varID="CD" units="nd" initialValue="0.1"', 'varID="CD" units="nd" initialValue="0.3"');
  assert.notEqual(changed, models[aeroRef]);
  await page.setInputFiles(`#model-list input[aria-label="replace ${aeroRef}"]`, { name: "my_aero.dml", mimeType: "application/xml", buffer: Buffer.from(changed) });
  await page.waitForFunction(() => document.querySelector("#scenario-json").value.includes("upload:my_aero.dml"));
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#scenario-json") && document.querySelector("#status").textContent.startsWith("Edited"));
  await settled(page);
  const uploaded = JSON.parse(Buffer.from(new URLSearchParams((await page.evaluate(() => location.hash)).slice(1)).get("scenario"), "base64url").toString("utf8"));
  const files = { ...models, "upload:my_aero.dml": changed };
  const node = new Simulation(uploaded, files);
  node.run();
  const pageCsv = await csvOfPage();
  assert.equal(pageCsv, node.toCsv(), "the page flies the uploaded model as Node does");
  node.free();
  const reference = Simulation.fromCase("09", models);
  reference.run();
  assert.notEqual(pageCsv, reference.toCsv(), "the upload changed the flight");
  reference.free();
  // A model, uploaded or not, can be taken out again.
  await page.click("#edit-open");
  await page.setInputFiles("#model-add", { name: "bad.dml", mimeType: "application/xml", buffer: Buffer.from("<root/>") });
  await page.waitForFunction(() => document.querySelector("#scenario-json").value.includes("upload:bad.dml"));
  await page.click('#model-list button[aria-label="remove upload:bad.dml"]');
  assert.doesNotMatch(await page.inputValue("#scenario-json"), /upload:bad\.dml/);
  assert.equal(await page.$$eval("#model-list li", (l) => l.length), Object.keys(models).length);
  await page.click("#editor-cancel");
  assert.deepEqual(errors, []);
  await page.close();
});

test("a tool the case leaves out is shown as left out, not downloaded, and not a toggle that does nothing", async () => {
  const { page, errors } = await open();
  const fetched = [];
  page.on("request", (r) => fetched.push(r.url()));
  await page.goto(`${base}#case=11`);
  await settled(page);
  assert.ok(fetched.some((u) => /Atmos_11_sim_04\.bin/.test(u)), "the compared tools are downloaded");
  assert.ok(!fetched.some((u) => /Atmos_11_sim_02\./.test(u)), "sim02, left out of every channel, is not downloaded");
  assert.equal(await page.isVisible("#notices"), false, "a tool left out by the case is not a missing file");
  const tools = await page.$$eval("#tool-list input", (i) => i.map((x) => [x.value, x.disabled, x.checked]));
  const report = verifyCase("11", caseFiles(dataDir(), "11"), caseModels(dataDir(), "11"));
  const everywhere = report.excluded.filter((e) => e.channels.length === 0 || e.channels.length >= report.channels.length).map((e) => e.tool);
  assert.ok(everywhere.includes("02"), "CASES.md leaves sim02 out of the F-16 cases");
  for (const [id, disabled, checked] of tools) {
    assert.equal(disabled, everywhere.includes(id), `sim ${id}`);
    assert.equal(checked, !everywhere.includes(id), `sim ${id}`);
  }
  assert.match(await page.getAttribute("#tool-list label.excluded", "title"), /left out of this case's comparison/);
  assert.match(await page.textContent("#status"), /against NASA sims 04, 05 \(sim 02 left out, as CASES.md says\)( in your browser;|$)/);
  assert.match(await page.textContent("#exclusions"), /sim 02 left out of every channel: .*CASES\.md/);
  assert.deepEqual(errors, []);
  await page.close();
});

test("while NASA's data downloads the status says so", async () => {
  const { page, errors } = await open();
  await page.goto(`${base}#case=01`);
  await settled(page);
  const release = await holdRequests(page, /\/data\/06\/Atmos_06_sim_02\./);
  await page.selectOption("#case", "06");
  await page.waitForFunction(() => /^Downloading NASA's data for case 06 \(\d\/\d files\)/.test(document.querySelector("#status").textContent));
  assert.equal(await page.evaluate(() => document.body.dataset.status), "loading");
  release();
  const { status, text } = await settled(page);
  assert.equal(status, "ready");
  assert.match(text, /^Case 06 (passes|FAILS)/);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the table opened while a case loads completes it, and a rest part that does not download falls back to the CSV", async () => {
  const { page, errors } = await open();
  const fetched = [];
  page.on("request", (r) => fetched.push(r.url()));
  await page.goto(`${base}#case=01`);
  await settled(page);
  const release = await holdRequests(page, /\/data\/06\/Atmos_06_sim_02\.bin/);
  await page.route(/\/data\/06\/Atmos_06_sim_04\.more\.bin/, (route) => route.fulfill({ status: 404, body: "not found" }));
  await page.selectOption("#case", "06");
  await page.waitForFunction(() => /^Downloading NASA's data for case 06/.test(document.querySelector("#status").textContent));
  // Opened while the first part downloads: the case completes once that part is in.
  await page.evaluate(() => (document.querySelector("#table-details").open = true));
  release();
  await page.waitForFunction(() => document.body.dataset.status === "ready" && document.body.dataset.deferred === "0", null, { timeout: 60_000 });
  const report = verifyCase("06", caseFiles(dataDir(), "06"), caseModels(dataDir(), "06"));
  const rows = await page.$$eval("#summary-table tbody tr", (r) => r.map((x) => [x.dataset.channel, x.dataset.pass]));
  assert.deepEqual(rows, report.channels.map((c) => [c.name, String(c.pass)]), "every channel, as the Node API verifies it");
  const passing = report.channels.filter((c) => c.pass).length;
  assert.equal(await page.textContent("#status"), `Case 06 ${verdictCount(report.status, passing, report.channels.length)} against NASA sims 01, 02, 03, 04, 05, 06`);
  // sim04's rest did not download: its CSV stood in, so no tool is left out.
  assert.ok(fetched.some((u) => /\/data\/06\/Atmos_06_sim_04\.csv/.test(u)), "sim04's CSV was fetched");
  assert.equal(await page.isVisible("#notices"), false);
  assert.deepEqual(errors.filter((e) => !/404/.test(e)), []);
  await page.close();
});

test("small things a first user meets: NASA's case names, no-data wording, trimmed angles, null JSON, a run that cannot go on", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  // NASA's own names for the cases lead to them.
  await page.goto(`${base}#case=13.1`);
  assert.equal((await settled(page)).status, "ready");
  assert.match(await page.textContent("#case-title"), /^Case 13p1:/);
  // A case without data says nothing of a verification, and shows no empty tool list.
  await page.selectOption("#case", "16");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 16:"));
  await settled(page);
  assert.doesNotMatch(await page.textContent("#timing"), /verification/);
  assert.equal(await page.isVisible("#tool-toggles"), false);
  // The trim varies case 11's pitch: the editor says what its field is.
  await page.selectOption("#case", "11");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11:"));
  await settled(page);
  await page.click("#edit-open");
  // (the editor's script loads the first time it opens)
  await page.waitForFunction(() => document.querySelector("#editor").open);
  assert.match(await page.$eval('[data-path="initial.attitude.pitch"]', (e) => e.closest("label").textContent), /the trim sets it; this is where it starts/);
  assert.doesNotMatch(await page.$eval('[data-path="initial.attitude.roll"]', (e) => e.closest("label").textContent), /the trim sets it/);
  // A trim of the start's speed and flight path says so at their fields.
  const noted = () => page.$$eval("#speed-field, [data-path='initial.velocity.flight_path']", (es) => es.map((e) => /the trim sets it/.test(e.closest("label").textContent)));
  assert.deepEqual(await noted(), [false, false]);
  await page.$eval("#json-details", (d) => { d.open = true; });
  await page.$eval("#scenario-json", (t) => {
    const v = JSON.parse(t.value);
    v.trim.vary = [...v.trim.vary.filter((x) => x !== "pitch"), "speed", "flight_path"];
    t.value = JSON.stringify(v);
    t.dispatchEvent(new Event("input", { bubbles: true }));
  });
  assert.deepEqual(await noted(), [true, true]);
  assert.doesNotMatch(await page.$eval('[data-path="initial.attitude.pitch"]', (e) => e.closest("label").textContent), /the trim sets it/);
  await page.click("#editor-reset");
  await settled(page);
  await page.click("#edit-open");
  await page.waitForFunction(() => document.querySelector("#editor").open);
  // null is not a scenario. (With the JSON open the buttons stay in view, at the foot of
  // the dialog.)
  await page.$eval("#json-details", (d) => { d.open = true; });
  const runBox = await page.$eval("#editor-run", (b) => { const r = b.getBoundingClientRect(); return { bottom: r.bottom, height: innerHeight }; });
  assert.ok(runBox.bottom <= runBox.height, `Run is in view: ${runBox.bottom} of ${runBox.height} px`);
  await page.fill("#scenario-json", "null");
  await page.click("#editor-run");
  await page.waitForFunction(() => !document.querySelector("#editor-error").hidden);
  assert.match(await page.textContent("#editor-error"), /^scenario JSON: expected an object .*, got null$/);
  await page.click("#editor-reset");
  await settled(page);
  // A run that cannot go on is shown up to where it stopped, and says why.
  await page.selectOption("#case", "09");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09:"));
  await settled(page);
  await page.click("#edit-open");
  const scenario = JSON.parse(await page.inputValue("#scenario-json"));
  scenario.initial.velocity_ned = ["0 ft/s", "0 ft/s", "1000 ft/s"];
  scenario.stop = { ground: false };
  await page.$eval("#json-details", (d) => { d.open = true; });
  await page.fill("#scenario-json", JSON.stringify(scenario));
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09, edited:"));
  await settled(page);
  assert.match(await page.textContent("#notices"), /The run could not go on past t = [\d.]+ s and is shown up to there: below −5 km/);
  for (const c of await canvasStats(page)) assert.ok(c.ink > 0.02, `${c.name} is drawn`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("a trimmed case shows its trim and the modes about it as the npm package computes them; an edited one its own trim", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  // A case without a trim has no trim section.
  await page.goto(`${base}#case=01`);
  await settled(page);
  assert.equal(await page.isVisible("#trim"), false);
  await page.selectOption("#case", "11");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11:"));
  assert.equal((await settled(page)).status, "ready");
  assert.ok(await page.isVisible("#trim"));
  const table = (sel) => page.$$eval(`${sel} tbody tr`, (rows) => rows.map((r) => [...r.children].map((c) => c.textContent)));
  // The trim is the page's own run's: as the npm package finds it, to the digits shown.
  const sim = Simulation.fromCase("11", caseModels(dataDir(), "11"));
  const trim = sim.trimResult;
  assert.deepEqual(await table("#trim-values"), Object.entries(trim.values).map(([k, v]) => [k, fmt(v, 7)]));
  assert.deepEqual(await table("#trim-residuals"), Object.entries(trim.residuals).map(([k, v]) => [k, fmt(v, 3)]));
  // The modes: those of the npm package's linear model about the same trim (the page's were
  // computed natively when it was built), every named mode with its frequency and damping.
  const lin = sim.linearize({ about: "trim" });
  sim.free();
  const modes = await table("#modes-table");
  assert.deepEqual(modes.map((m) => m[0]), lin.modes.map((m) => m.name));
  assert.ok(["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral"].every((n) => modes.some((m) => m[0] === n)));
  assert.deepEqual(modes.map((m) => [m[2], m[3]]), lin.modes.map((m) => [fmt(m.natural_frequency), fmt(m.damping_ratio)]));
  assert.match(await page.textContent("#modes-note"), /computed by aloft natively when the page was built/);
  // An autopilot case: the airframe's modes about the trim as written, before its events engage the laws.
  await page.selectOption("#case", "13p1");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 13p1:"));
  assert.equal((await settled(page)).status, "ready");
  assert.ok(await page.isVisible("#modes"));
  assert.match(await page.textContent("#modes-note"), /before its events at t = 0 engage the control laws/);
  await page.selectOption("#case", "11");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11:"));
  await settled(page);
  // An edited start: its own trim (another pitch), and no modes that belong to the case as defined.
  await page.click("#edit-open");
  await page.fill('[data-path="initial.altitude"]', "15000 ft");
  await page.click("#editor-run");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11, edited:"));
  assert.equal((await settled(page)).status, "ready");
  const edited = await table("#trim-values");
  const pitch = (rows) => rows.find((r) => r[0] === "pitch_deg")[1];
  assert.notEqual(pitch(edited), fmt(trim.values.pitch_deg, 7), "the edited start is trimmed again");
  assert.equal(await page.isVisible("#modes"), false);
  assert.match(await page.textContent("#modes-note"), /aloft linearize/);
  assert.deepEqual(errors, []);
  await page.close();
});

test("Back returns to the case shown before a case was picked or an edit was run", async () => {
  const { page, errors } = await open({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}#case=09`);
  await settled(page);
  await page.selectOption("#case", "11");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11:"));
  await settled(page);
  assert.equal(await page.evaluate(() => location.hash), "#case=11");
  await page.goBack();
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09:"));
  assert.equal(await page.evaluate(() => location.hash), "#case=09");
  assert.equal(await page.inputValue("#case"), "09");
  await page.goForward();
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 11:"));
  assert.deepEqual(errors, []);
  await page.close();
});

test("a thousand panics inside aloft leave the page and the module's other objects working", async () => {
  const { page, errors } = await open();
  await page.goto(`${base}#case=09`);
  assert.equal((await settled(page)).status, "ready");
  const before = await page.textContent("#status");
  const golden = JSON.parse(readFileSync(path.join(root, "tests/golden/digests.json"), "utf8"))["09"].split(" ")[0];
  // The page's own module instance (an import of the same URL is the same module).
  const r = await page.evaluate(async () => {
    const m = await import("./pkg/aloft.js");
    const files = {};
    for (const ref of m.caseModelFiles("09")) files[ref] = await (await fetch(`data/models/${ref.replace(/^nesc:/, "")}`)).text();
    const other = m.Simulation.fromCase("09", files);
    const messages = new Set();
    let unusable = 0;
    for (let i = 0; i < 1000; i++) {
      const s = m.Simulation.fromCase("09", files);
      try {
        s.__provokePanic();
      } catch (e) {
        messages.add(`${e instanceof WebAssembly.RuntimeError ? "trap" : "error"}: ${e.message.replace(/:\d+:\d+:/, ":L:C:")}`);
      }
      try {
        s.step();
      } catch (e) {
        unusable += /is unusable/.test(e.message);
      }
    }
    other.step();
    const sim = m.Simulation.fromCase("09", files);
    sim.run();
    return { messages: [...messages], unusable, otherTime: other.time, digest: sim.digest() };
  });
  assert.equal(r.messages.length, 1, r.messages.join("\n"));
  assert.match(r.messages[0], /^error: Simulation\.__provokePanic failed inside aloft: panicked at .*provoked at t = 0 s.*This object is unusable now/s);
  assert.equal(r.unusable, 1000);
  assert.equal(r.otherTime, 0.01);
  assert.equal(r.digest, golden, "the module computes as before");
  // The page goes on: another case, then this one again, with the same verdict.
  await page.selectOption("#case", "06");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 06:"));
  assert.equal((await settled(page)).status, "ready");
  await page.selectOption("#case", "09");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.startsWith("Case 09:"));
  assert.equal((await settled(page)).status, "ready");
  assert.equal(await page.textContent("#status"), before);
  assert.deepEqual(errors, []);
  await page.close();
});
