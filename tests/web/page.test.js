// hexnav-bridge's page in Debian's headless Chromium (driven by playwright-core) during a real-time
// mission: the page speaks foxglove.websocket.v1 itself; from its DOM the vehicle moves, the path
// is drawn, the pop-ups appear, the status reaches "arrived"; a screenshot is written
// (docs/bridge.md#tests). Env: HEXNAV_BIN, HEXNAV_SCENARIO, HEXNAV_DOMAIN, HEXNAV_WORK,
// HEXNAV_SCREENSHOT (where the mid-flight screenshot goes), HEXNAV_CHROMIUM (default /usr/bin/chromium).
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { spawn } from "node:child_process";
import { chromium } from "playwright-core";
import { startBridge, stopProcess, waitFor } from "./lib/bridge.js";

const E = (k) => {
  if (!process.env[k]) throw new Error(`set ${k}`);
  return process.env[k];
};

test("the bridge's page draws the map, the path and the moving vehicle, and shows the end state", async () => {
  const bin = E("HEXNAV_BIN"), domain = E("HEXNAV_DOMAIN"), work = E("HEXNAV_WORK");
  const bridge = startBridge(bin, ["--domain", domain], process.env);
  let browser, mission;
  try {
    const port = await bridge.port;
    // A fresh profile directory every run (playwright passes it as --user-data-dir).
    browser = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "hexnav-chromium-")), {
      executablePath: process.env.HEXNAV_CHROMIUM || "/usr/bin/chromium",
      headless: true,
      viewport: { width: 1200, height: 760 },
      args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync"],
    });
    const page = await browser.newPage();
    await page.goto(`http://127.0.0.1:${port}/`);
    await page.waitForFunction(() => document.getElementById("conn").textContent.startsWith("connected"), null, { timeout: 10000 });
    // The mission in real time at 40x (630 s simulated in about 16 s), so the page is seen mid-flight.
    mission = spawn(`${bin}/hexnav`, ["mission", E("HEXNAV_SCENARIO"), "--domain", domain, "--out", `${work}/mission`, "--realtime",
      "--speed", "40", "--timeout", "300"], { env: process.env, stdio: "ignore" });
    const exited = new Promise((r) => mission.on("exit", r));

    await page.waitForSelector("#vehicle-1", { timeout: 30000 });
    const obstacles = await page.$eval("#obstacles", (e) => (e.getAttribute("d") || "").split("Z").length - 1);
    assert.ok(obstacles > 0, "obstacle triangles drawn");
    assert.ok((await page.$$("#threats circle")).length > 0, "static threats drawn");
    const path = await page.$eval("#path-1", (e) => e.getAttribute("points").trim().split(/\s+/).length);
    assert.ok(path >= 2, "the path is drawn through its key nodes");
    const pos = () => page.$eval("#vehicle-1", (e) => [Number(e.dataset.x), Number(e.dataset.y)]);
    const p0 = await pos();
    await page.waitForFunction(([x, y]) => {
      const e = document.getElementById("vehicle-1");
      return Math.hypot(Number(e.dataset.x) - x, Number(e.dataset.y) - y) > 1000;
    }, p0, { timeout: 60000 });
    const p1 = await pos();
    assert.ok(Math.hypot(p1[0] - p0[0], p1[1] - p0[1]) > 1000, "the vehicle moved more than 1 km");
    // Mid-flight: a pop-up on the map, then the picture.
    await page.waitForSelector("#popups circle", { timeout: 60000 });
    await page.waitForTimeout(1500);
    await page.screenshot({ path: E("HEXNAV_SCREENSHOT") });
    // The end: arrived, full progress.
    await page.waitForFunction(() => document.getElementById("status-1")?.dataset.mode === "arrived", null, { timeout: 120000 });
    assert.equal(await page.$eval("#status-1", (e) => e.dataset.progress), "1");
    assert.match(await page.$eval("#status-1", (e) => e.textContent), /arrived at the goal/);
    await page.screenshot({ path: E("HEXNAV_SCREENSHOT").replace(/\.png$/, "-end.png") });
    assert.equal(await exited, 0);
  } finally {
    if (browser) await browser.close();
    if (mission && mission.exitCode === null) mission.kill("SIGTERM");
    assert.equal(await stopProcess(bridge.proc), 0, bridge.log());
  }
});
