// Drives a headless Chromium over the DevTools protocol (--remote-debugging-pipe: JSON
// messages ending in NUL on file descriptors 3 and 4, no extra package) for the report's
// browser tests (tests/all/report_browser.rs). Usage:
//
//   node cdp.mjs BROWSER URL OUT_DIR viewer    the 3D viewer once loaded (viewer-before.png),
//                                              a mouse drag across it through the browser's
//                                              input pipeline, then again (viewer-after.png)
//   node cdp.mjs BROWSER URL OUT_DIR noscript  scripting disabled: the first screen
//                                              (noscript.png)
//   node cdp.mjs BROWSER URL OUT_DIR hotspots  the 3D viewer once loaded (hotspots.png) and
//                                              where each note's hotspot shows in it
//
// Prints one JSON line: {"ok": true, ...} or {"ok": false, "error": "..."}; exit 0 either way
// once the browser ran.
import { spawn } from "node:child_process";
import { mkdtempSync, writeFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [browser, url, outDir, mode] = process.argv.slice(2);
if (!browser || !url || !outDir || !["viewer", "noscript", "hotspots"].includes(mode)) {
  console.error("usage: node cdp.mjs BROWSER URL OUT_DIR viewer|noscript|hotspots");
  process.exit(2);
}
const profile = mkdtempSync(join(tmpdir(), "fullcircle-cdp-"));
const chrome = spawn(
  browser,
  [
    "--headless",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--hide-scrollbars",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--window-size=1280,900",
    `--user-data-dir=${profile}`,
    "--remote-debugging-pipe",
    "about:blank",
  ],
  { stdio: ["ignore", "ignore", "ignore", "pipe", "pipe"] },
);
const toBrowser = chrome.stdio[3];
const fromBrowser = chrome.stdio[4];

let nextId = 1;
const pending = new Map();
const listeners = [];
let buffer = Buffer.alloc(0);
fromBrowser.on("data", (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  let end;
  while ((end = buffer.indexOf(0)) >= 0) {
    const msg = JSON.parse(buffer.subarray(0, end).toString("utf8"));
    buffer = buffer.subarray(end + 1);
    if (msg.id && pending.has(msg.id)) {
      const { ok, no } = pending.get(msg.id);
      pending.delete(msg.id);
      msg.error ? no(new Error(`${msg.error.message} (${msg.error.code})`)) : ok(msg.result);
    } else {
      for (const l of listeners) l(msg);
    }
  }
});

function send(method, params = {}, sessionId) {
  const id = nextId++;
  const msg = { id, method, params };
  if (sessionId) msg.sessionId = sessionId;
  toBrowser.write(JSON.stringify(msg) + "\0");
  return new Promise((ok, no) => pending.set(id, { ok, no }));
}

function event(method, sessionId) {
  return new Promise((ok) => {
    const l = (msg) => {
      if (msg.method === method && msg.sessionId === sessionId) {
        listeners.splice(listeners.indexOf(l), 1);
        ok(msg.params);
      }
    };
    listeners.push(l);
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function main() {
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId: s } = await send("Target.attachToTarget", { targetId, flatten: true });
  await send("Page.enable", {}, s);
  await send("Runtime.enable", {}, s);
  if (mode === "noscript") {
    await send("Emulation.setScriptExecutionDisabled", { value: true }, s);
  }
  const loaded = event("Page.loadEventFired", s);
  await send("Page.navigate", { url }, s);
  await loaded;
  const shot = async (name, clip) => {
    const params = { format: "png" };
    if (clip) params.clip = { ...clip, scale: 1 };
    const { data } = await send("Page.captureScreenshot", params, s);
    writeFileSync(join(outDir, name), Buffer.from(data, "base64"));
    return name;
  };
  if (mode === "noscript") {
    await sleep(300);
    return { ok: true, files: [await shot("noscript.png")] };
  }
  // The viewer: in view, its model loaded, a few frames drawn.
  const ready = await send(
    "Runtime.evaluate",
    {
      awaitPromise: true,
      returnByValue: true,
      expression: `(async () => {
        const mv = document.getElementById("scene-3d");
        if (!mv) throw new Error("no model-viewer element");
        const fig = document.getElementById("viewer");
        if (fig.hidden) throw new Error("the viewer's figure is still hidden");
        mv.scrollIntoView({ block: "center" });
        await customElements.whenDefined("model-viewer");
        if (!mv.loaded) await new Promise((ok, no) => {
          mv.addEventListener("load", ok);
          mv.addEventListener("error", (e) => no(new Error("model-viewer: " + JSON.stringify(e.detail))));
          setTimeout(() => no(new Error("model-viewer did not load in 30 s")), 30000);
        });
        await new Promise((r) => setTimeout(r, 1000));
        const r = mv.getBoundingClientRect();
        // The screenshot's clip is in the page's coordinates, not the viewport's.
        return { x: r.left + window.scrollX, y: r.top + window.scrollY,
                 vx: r.left, vy: r.top, width: r.width, height: r.height,
                 orbit: mv.getCameraOrbit().toString() };
      })()`,
    },
    s,
  );
  if (ready.exceptionDetails) {
    throw new Error(ready.exceptionDetails.exception?.description ?? ready.exceptionDetails.text);
  }
  const rect = ready.result.value;
  const clip = { x: rect.x, y: rect.y, width: rect.width, height: rect.height };
  if (mode === "hotspots") {
    // Each hotspot: its slot, its text, whether model-viewer shows it (data-visible), and
    // where it stands relative to the viewer.
    const spots = await send(
      "Runtime.evaluate",
      {
        returnByValue: true,
        expression: `(() => {
          const mv = document.getElementById("scene-3d");
          const r = mv.getBoundingClientRect();
          return [...mv.querySelectorAll("[slot^='hotspot-']")].map((h) => {
            const b = h.getBoundingClientRect();
            return { slot: h.getAttribute("slot"), text: h.textContent,
                     elements: h.querySelectorAll("*").length,
                     visible: h.hasAttribute("data-visible"),
                     x: b.left - r.left, y: b.top - r.top, width: b.width, height: b.height };
          });
        })()`,
      },
      s,
    );
    const file = await shot("hotspots.png", clip);
    return { ok: true, rect, hotspots: spots.result.value, files: [file] };
  }
  const before = await shot("viewer-before.png", clip);
  // A drag from the middle to the right and down, as a mouse makes it.
  const x0 = rect.vx + rect.width / 2;
  const y0 = rect.vy + rect.height / 2;
  const mouse = (type, x, y, buttons) =>
    send("Input.dispatchMouseEvent", { type, x, y, button: "left", buttons, clickCount: 1 }, s);
  await mouse("mouseMoved", x0, y0, 0);
  await mouse("mousePressed", x0, y0, 1);
  for (let k = 1; k <= 20; k++) {
    await mouse("mouseMoved", x0 + 12 * k, y0 + 3 * k, 1);
    await sleep(20);
  }
  await mouse("mouseReleased", x0 + 240, y0 + 60, 0);
  await sleep(1500);
  const orbit = await send(
    "Runtime.evaluate",
    { returnByValue: true, expression: `document.getElementById("scene-3d").getCameraOrbit().toString()` },
    s,
  );
  const after = await shot("viewer-after.png", clip);
  return { ok: true, rect, orbit_before: rect.orbit, orbit_after: orbit.result.value, files: [before, after] };
}

const watchdog = setTimeout(() => finish({ ok: false, error: "timed out after 90 s" }), 90000);
function finish(result) {
  clearTimeout(watchdog);
  console.log(JSON.stringify(result));
  chrome.kill();
  try {
    rmSync(profile, { recursive: true, force: true });
  } catch {}
  process.exit(0);
}
main().then(finish, (e) => finish({ ok: false, error: String(e && e.message ? e.message : e) }));
