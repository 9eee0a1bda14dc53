// Opens an islets HTML view in Debian's Chromium (headless, WebGL on SwiftShader), works
// its controls and prints what it saw as one JSON object: console errors, requests that
// failed or left the machine, the share of the canvas that is not background, how much
// a drag, the slider and the wheel changed the picture, and colour classes; for the level
// of detail, what the frames of a drag drew and how the picture after it compares with a
// full and a coarse frame drawn from the same view. The checks themselves are in
// test_html.py.
//
//   node view_check.mjs PAGE.html [--webgl1] [--shot FILE.png] [--bench FRAMES]
//
// --webgl1 hides WebGL2 from the page (its fallback); --shot writes a screenshot of the
// view with its legend (900x560); --bench also times FRAMES frames of the full mesh and
// of the coarse one, the frames of a drag, and the load.
import { chromium } from "playwright-core";
import { mkdtempSync, rmSync, writeFileSync, statSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { inflateSync } from "node:zlib";

const CHROMIUM_FLAGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  // WebGL without a GPU: ANGLE on SwiftShader, which Chromium asks to allow explicitly.
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
  // performance.memory to the byte, for --bench.
  "--enable-precise-memory-info",
];

function parseArgs(argv) {
  const opts = { page: null, webgl1: false, shot: null, bench: 0 };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === "--webgl1") opts.webgl1 = true;
    else if (a === "--shot") opts.shot = argv[++i];
    else if (a === "--bench") opts.bench = Number(argv[++i]);
    else if (!opts.page) opts.page = a;
    else throw new Error("unexpected argument " + a);
  }
  if (!opts.page) throw new Error("usage: node view_check.mjs PAGE.html [--webgl1] [--shot FILE] [--bench N]");
  return opts;
}

// A PNG decoder for what Chromium writes: 8-bit RGB or RGBA, not interlaced.
function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error("not a PNG");
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString("latin1", pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const depth = body[8], colour = body[9], interlace = body[12];
      if (depth !== 8 || interlace !== 0 || (colour !== 2 && colour !== 6)) {
        throw new Error(`PNG kind not handled: depth ${depth} colour ${colour} interlace ${interlace}`);
      }
      channels = colour === 6 ? 4 : 3;
    } else if (type === "IDAT") {
      idat.push(body);
    } else if (type === "IEND") {
      break;
    }
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const px = new Uint8Array(width * height * 4);
  let prev = new Uint8Array(stride), line = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? line[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let v = src[i];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      line[i] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) px[(y * width + x) * 4 + k] = line[x * channels + k];
      px[(y * width + x) * 4 + 3] = channels === 4 ? line[x * channels + 3] : 255;
    }
    [prev, line] = [line, prev];
  }
  return { width, height, px };
}

// Share of pixels farther than 12/255 from the background in some channel.
function coverage(img, bg) {
  let n = 0;
  for (let i = 0; i < img.px.length; i += 4) {
    if (Math.max(...[0, 1, 2].map((k) => Math.abs(img.px[i + k] - bg[k]))) > 12) n++;
  }
  return n / (img.width * img.height);
}

// Share of pixels that differ at all, and the largest difference in a channel.
function exactDifference(a, b) {
  if (a.width !== b.width || a.height !== b.height) return { share: 1, max: 255 };
  let n = 0, max = 0;
  for (let i = 0; i < a.px.length; i += 4) {
    let d = 0;
    for (let k = 0; k < 3; k++) d = Math.max(d, Math.abs(a.px[i + k] - b.px[i + k]));
    if (d > 0) n++;
    max = Math.max(max, d);
  }
  return { share: n / (a.width * a.height), max };
}

// Share of pixels that differ by more than 16/255 in some channel.
function difference(a, b) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let n = 0;
  for (let i = 0; i < a.px.length; i += 4) {
    for (let k = 0; k < 3; k++) {
      if (Math.abs(a.px[i + k] - b.px[i + k]) > 16) {
        n++;
        break;
      }
    }
  }
  return n / (a.width * a.height);
}

// Shares of pixels by hue: water blue, green (low land), and tan/brown (high land).
function colours(img) {
  const c = { water: 0, green: 0, brown: 0 };
  for (let i = 0; i < img.px.length; i += 4) {
    const [r, g, b] = [img.px[i], img.px[i + 1], img.px[i + 2]];
    if (b > r + 40 && b > g + 15) c.water++;
    else if (g > r + 12 && g > b + 12) c.green++;
    else if (r > b + 40 && r >= g - 4) c.brown++;
  }
  const n = img.width * img.height;
  return { water: c.water / n, green: c.green / n, brown: c.brown / n };
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const url = pathToFileURL(resolve(opts.page)).href;
  const profile = mkdtempSync(join(tmpdir(), "islets-view-"));
  const out = { errors: [], warnings: [], failed: [], remote: [] };
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: CHROMIUM_FLAGS,
    viewport: { width: 960, height: 600 },
  });
  try {
    const page = await context.newPage();
    if (opts.webgl1) {
      await page.addInitScript(() => {
        const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, attrs) {
          return kind === "webgl2" ? null : get.call(this, kind, attrs);
        };
      });
    }
    page.on("console", (m) => {
      if (m.type() === "error") out.errors.push(m.text());
      else if (m.type() === "warning") out.warnings.push(m.text());
    });
    page.on("pageerror", (e) => out.errors.push(String(e)));
    page.on("requestfailed", (r) => out.failed.push(r.url() + " " + (r.failure()?.errorText ?? "")));
    page.on("request", (r) => {
      if (!/^(file|data|blob):/.test(r.url())) out.remote.push(r.url());
    });
    await page.goto(url, { waitUntil: "load", timeout: 300000 });
    await page.waitForFunction(() => window.isletsView && (window.isletsView.ready || document.getElementById("failure").hidden === false), null, { timeout: 300000 });
    const view = await page.evaluate(() => {
      const s = window.isletsView;
      return { ready: s.ready, webgl: s.webgl, timing: s.timing, frames: s.frames, lod: s.lod };
    });
    Object.assign(out, view);
    out.failure = await page.locator("#failure").textContent();
    out.legend = await page.locator("#overlay").innerText();
    out.renderer = await page.evaluate(() => {
      const gl = document.createElement("canvas").getContext("webgl");
      const ext = gl && gl.getExtension("WEBGL_debug_renderer_info");
      return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : null;
    });
    if (!view.ready) return out;
    if (opts.shot) {
      await page.setViewportSize({ width: 900, height: 560 });
      await waitFrames(page, view.frames);
      await page.screenshot({ path: opts.shot });
      out.shotBytes = statSync(opts.shot).size;
    }
    await page.setViewportSize({ width: 960, height: 600 });
    const bg = await page.evaluate(() => window.isletsView.background.map((c) => Math.round(c * 255)));
    const canvas = page.locator("#view");
    // The canvas alone: the legend is hidden while the picture is taken.
    const overlay = (v) => page.evaluate((s) => (document.getElementById("overlay").style.visibility = s), v);
    const shot = async () => {
      await overlay("hidden");
      const png = await canvas.screenshot();
      await overlay("");
      return decodePng(png);
    };
    const frames = () => page.evaluate(() => window.isletsView.frames);
    await page.evaluate(() => window.isletsView.redraw());
    await waitFrames(page, 0);
    const first = await shot();
    out.coverage = coverage(first, bg);
    out.colours = colours(first);

    const drawing = () => page.evaluate(() => {
      const s = window.isletsView;
      return { coarseFrames: s.coarseFrames, fullFrames: s.fullFrames, drawn: s.drawn,
        attribute: document.getElementById("view").dataset.lod };
    });
    let n = await frames();
    const beforeDrag = await drawing();
    await page.mouse.move(480, 300);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(480 + 18 * i, 300 + 4 * i);
    await page.mouse.up();
    await waitFrames(page, n);
    const dragged = await shot();
    out.drag = { difference: difference(first, dragged), coverage: coverage(dragged, bg) };
    // The same view drawn again now, of the full mesh, then of the coarse one.
    const afterDrag = await drawing();
    await page.evaluate(() => window.isletsView.draw(false));
    await waitFrames(page, 0);
    const full = await shot();
    await page.evaluate(() => window.isletsView.draw(true));
    await waitFrames(page, 0);
    const coarseDrawn = await drawing();
    const coarse = await shot();
    await page.evaluate(() => window.isletsView.draw(false));
    await waitFrames(page, 0);
    out.lodDrag = {
      coarseFrames: afterDrag.coarseFrames - beforeDrag.coarseFrames,
      fullFrames: afterDrag.fullFrames - beforeDrag.fullFrames,
      drawnAfter: afterDrag.drawn,
      attributeBefore: beforeDrag.attribute,
      attributeAfter: afterDrag.attribute,
      versusFull: exactDifference(dragged, full),
      coarse: {
        drawn: coarseDrawn.drawn,
        attribute: coarseDrawn.attribute,
        versusFull: exactDifference(full, coarse),
        difference: difference(full, coarse),
        coverage: coverage(coarse, bg),
        colours: colours(coarse),
      },
      coverageFull: coverage(full, bg),
      coloursFull: colours(full),
    };

    n = await frames();
    out.sliderDisabled = await page.locator("#exag").isDisabled();
    if (!out.sliderDisabled) {
      const before = await page.evaluate(() => window.isletsView.exaggeration);
      await page.locator("#exag").focus();
      await page.keyboard.press("End");
      await waitFrames(page, n);
      const raised = await shot();
      const after = await page.evaluate(() => window.isletsView.exaggeration);
      out.slider = { difference: difference(dragged, raised), before, after };
      n = await frames();
      await page.locator("#exag").focus();
      await page.keyboard.press("Home");
      await waitFrames(page, n);
    }

    n = await frames();
    const before = await shot();
    const dist = await page.evaluate(() => window.isletsView.camera.dist);
    await page.mouse.move(480, 300);
    await page.mouse.wheel(0, -400);
    await waitFrames(page, n);
    const zoomed = await shot();
    out.wheel = {
      difference: difference(before, zoomed),
      coverageBefore: coverage(before, bg),
      coverageAfter: coverage(zoomed, bg),
      distBefore: dist,
      distAfter: await page.evaluate(() => window.isletsView.camera.dist),
    };

    if (opts.bench > 0) {
      out.bench = {
        fileBytes: statSync(opts.page).size,
        frameMs: await page.evaluate((k) => window.isletsView.bench(k, false), opts.bench),
        coarseFrameMs: await page.evaluate((k) => window.isletsView.bench(k, true), opts.bench),
        frames: opts.bench,
        heapBytes: await page.evaluate(() => performance.memory ? performance.memory.usedJSHeapSize : null),
      };
      await waitFrames(page, 0);
      await page.evaluate(() => window.isletsView.finish());
      // A drag of 2*FRAMES moves, each waited for until its frame is drawn and finished.
      const drag = [];
      await page.mouse.move(300, 300);
      await page.mouse.down();
      for (let i = 1; i <= 2 * opts.bench; i++) {
        const k = await frames();
        const t0 = Date.now();
        await page.mouse.move(300 + 12 * i, 300);
        await page.waitForFunction((c) => window.isletsView.frames > c, k, { timeout: 60000 });
        await page.evaluate(() => window.isletsView.finish());
        drag.push(Date.now() - t0);
      }
      await page.mouse.up();
      await waitFrames(page, 0);
      out.bench.dragFrameMsInOrder = drag.slice();
      drag.sort((a, b) => a - b);
      out.bench.dragFrameMs = {
        median: drag[drag.length >> 1],
        max: drag[drag.length - 1],
        min: drag[0],
        drawn: (await drawing()).drawn,
      };
    }
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
  return out;
}

// Waits until the page drew a frame after `count` frames and is no longer moving (its
// full frame, when it has a coarse one, asked for), and the next frame is shown.
async function waitFrames(page, count) {
  await page.waitForFunction((k) => window.isletsView.frames > k && !window.isletsView.moving,
    count, { timeout: 60000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

main().then(
  (out) => {
    process.stdout.write(JSON.stringify(out) + "\n");
  },
  (e) => {
    process.stderr.write(String(e && e.stack ? e.stack : e) + "\n");
    process.exit(1);
  },
);
