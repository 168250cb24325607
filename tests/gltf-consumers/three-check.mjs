#!/usr/bin/env node
// Plays a glTF export in three.js inside headless Chromium and compares the animated node's pose
// with the exact motion.
//
//   node three-check.mjs FILE.glb EXPECTED.json
//
// (A single-file .gltf with embedded buffers works as well.)
//
// EXPECTED.json (written by `cargo run -p g3motion-gltf --example export_demo`) gives the
// animated node's index, the root node's rotation, the tolerances and, for each check time `t`,
// the exact pose in the node's local frame: `rotation_xyzw` and `translation`.
//
// A tiny HTTP server on 127.0.0.1 serves a page, three.js from node_modules (no CDN) and the
// file. The page loads the file with GLTFLoader, plays its first animation with an
// AnimationMixer, and for each check time sets the mixer time and reads the node's local and
// world quaternion and position. Errors: the angle between quaternions (sign-insensitive) and the
// distance between positions; world poses are compared with root_rotation · expected. Prints the
// worst errors and exits 1 if any exceeds its tolerance, 2 on bad usage or a failure to run.
//
// Near-pole spans (EXPECTED.json's `blender.near_pole_spans`: where the export's sample spacing
// for Blender's timeline keeps the tolerance from being met, with the largest slerp error the
// exporter measured there, `slerp.rotation_rad` and `slerp.position`): times inside a span are
// held to 1.05 × that error + the tolerance instead, and the worst of each span is printed as a
// WARNING; the file then passes *with warnings*, never silently.
//
// Environment: CHROMIUM (default /usr/bin/chromium), THREE_CHECK_TIMEOUT_MS (default 120000).

import { createServer } from 'node:http';
import { mkdtemp, readFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const THREE_DIR = path.join(HERE, 'node_modules', 'three');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const TIMEOUT_MS = Number(process.env.THREE_CHECK_TIMEOUT_MS || 120000);
// Chromium flags for this machine: no sandbox as root, no GPU, and no background connections
// (the network is closed). Playwright adds --headless itself (headless: true).
const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

const PAGE = `<!doctype html>
<html><head><meta charset="utf-8"><title>g3motion three.js check</title>
<script type="importmap">
{ "imports": { "three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/" } }
</script></head>
<body>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

window.check = async (expected) => {
  const gltf = await new GLTFLoader().loadAsync(window.modelUrl);
  let node = null;
  gltf.scene.traverse((o) => {
    const a = gltf.parser.associations.get(o);
    if (node === null && a && a.nodes === expected.node_index) node = o;
  });
  if (node === null) throw new Error('animated node ' + expected.node_index + ' not found in the three.js scene');
  if (gltf.animations.length !== 1) throw new Error('expected 1 animation, found ' + gltf.animations.length);
  const clip = gltf.animations[0];
  const tracks = clip.tracks.map((t) => ({
    name: t.name,
    type: t.ValueTypeName,
    keys: t.times.length,
    linear: t.getInterpolation() === THREE.InterpolateLinear,
    first: t.times[0],
    last: t.times[t.times.length - 1],
  }));
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const q = new THREE.Quaternion();
  const p = new THREE.Vector3();
  const poses = [];
  for (const e of expected.poses) {
    // A LoopOnce action that reached its end is paused (clampWhenFinished): reset it so that
    // every time is played from the start, independent of the previous one.
    action.reset();
    mixer.setTime(e.t);
    gltf.scene.updateMatrixWorld(true);
    node.getWorldQuaternion(q);
    node.getWorldPosition(p);
    poses.push({
      t: e.t,
      local_q: node.quaternion.toArray(),
      local_p: node.position.toArray(),
      world_q: q.toArray(),
      world_p: p.toArray(),
    });
  }
  return { revision: THREE.REVISION, node: node.name, duration: clip.duration, tracks, poses };
};
window.pageReady = true;
</script></body></html>`;

function contentType(file) {
  if (file.endsWith('.js') || file.endsWith('.mjs')) return 'text/javascript';
  if (file.endsWith('.html')) return 'text/html';
  return 'application/octet-stream';
}

function serve(modelBytes, modelUrl) {
  const server = createServer(async (req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    try {
      if (url.pathname === '/') {
        res.writeHead(200, { 'content-type': 'text/html' }).end(PAGE);
      } else if (url.pathname === '/favicon.ico') {
        res.writeHead(204).end();
      } else if (url.pathname === modelUrl) {
        const type = modelUrl.endsWith('.glb') ? 'model/gltf-binary' : 'model/gltf+json';
        res.writeHead(200, { 'content-type': type }).end(modelBytes);
      } else if (url.pathname.startsWith('/three/')) {
        const file = path.resolve(THREE_DIR, '.' + decodeURIComponent(url.pathname.slice('/three'.length)));
        if (!file.startsWith(THREE_DIR + path.sep)) throw new Error('outside three');
        res.writeHead(200, { 'content-type': contentType(file) }).end(await readFile(file));
      } else {
        res.writeHead(404).end('not found');
      }
    } catch {
      res.writeHead(404).end('not found');
    }
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

// Quaternions as [x, y, z, w].
const qmul = (a, b) => [
  a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
  a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
  a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
  a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
];
const qrotate = (q, v) => {
  const r = qmul(qmul(q, [v[0], v[1], v[2], 0]), [-q[0], -q[1], -q[2], q[3]]);
  return [r[0], r[1], r[2]];
};
const norm = (v) => Math.hypot(...v);
/** Angle of the rotation between two unit quaternions, radians, insensitive to their signs. */
function angle(a, b) {
  const s = a.reduce((acc, x, i) => acc + x * b[i], 0) < 0 ? -1 : 1;
  const diff = a.map((x, i) => x - s * b[i]);
  const sum = a.map((x, i) => x + s * b[i]);
  return 4 * Math.atan2(norm(diff), norm(sum));
}
const distance = (a, b) => norm(a.map((x, i) => x - b[i]));

async function main() {
  const [glbPath, expectedPath] = process.argv.slice(2);
  if (!glbPath || !expectedPath || process.argv.length > 4) {
    console.error('usage: node three-check.mjs FILE.glb EXPECTED.json');
    process.exit(2);
  }
  const expected = JSON.parse(await readFile(expectedPath, 'utf8'));
  if (!Array.isArray(expected.poses) || expected.poses.length < 20) {
    throw new Error(`${expectedPath}: needs at least 20 poses, has ${expected.poses?.length ?? 0}`);
  }
  // A .gltf works too, as long as its buffers are embedded (data URIs).
  const modelUrl = glbPath.toLowerCase().endsWith('.gltf') ? '/model.gltf' : '/model.glb';
  const server = await serve(await readFile(glbPath), modelUrl);
  const profile = await mkdtemp(path.join(tmpdir(), 'three-check-profile-'));
  let context;
  let result;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM,
      headless: true,
      args: CHROMIUM_ARGS,
      timeout: TIMEOUT_MS,
    });
    const page = context.pages()[0] ?? (await context.newPage());
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => {
      if (m.type() === 'error' || m.type() === 'warning') console.log(`  [browser ${m.type()}] ${m.text()}`);
    });
    const { port } = server.address();
    await page.goto(`http://127.0.0.1:${port}/`, { timeout: TIMEOUT_MS });
    await page.waitForFunction(() => window.pageReady === true, null, { timeout: TIMEOUT_MS }).catch((e) => {
      throw new Error(`the page did not load three.js: ${pageErrors.join('; ') || e}`);
    });
    result = await page.evaluate(([e, url]) => {
      window.modelUrl = url;
      return window.check(e);
    }, [expected, modelUrl]);
  } finally {
    await context?.close().catch(() => {});
    server.close();
    await rm(profile, { recursive: true, force: true });
  }

  const rotTol = expected.rotation_tolerance_rad;
  const posTol = expected.position_tolerance;
  const root = expected.root_rotation_xyzw;
  console.log(`three.js r${result.revision}: node "${result.node}", clip duration ${result.duration} s`);
  const failures = [];
  for (const t of result.tracks) {
    console.log(`  track ${t.name} (${t.type}): ${t.keys} keys, ${t.first}..${t.last} s, ${t.linear ? 'linear' : 'NOT linear'}`);
    if (!t.linear) failures.push(`track ${t.name} is not linearly interpolated`);
    if (expected.sample_count !== undefined && t.keys !== expected.sample_count) {
      failures.push(`track ${t.name} has ${t.keys} keys, expected ${expected.sample_count}`);
    }
  }
  const kinds = new Set(result.tracks.map((t) => t.type));
  if (!kinds.has('quaternion') || !kinds.has('vector')) failures.push('expected a quaternion and a vector (position) track');
  if (expected.duration !== undefined && Math.abs(result.duration - expected.duration) > 1e-6) {
    failures.push(`clip duration ${result.duration} s, expected ${expected.duration} s`);
  }

  const spans = expected.blender?.near_pole_spans ?? [];
  const rows = result.poses.map((got, i) => {
    const e = expected.poses[i];
    const span = spans.find((s) => s.start <= got.t && got.t <= s.end) ?? null;
    const worldQ = qmul(root, e.rotation_xyzw);
    const worldP = qrotate(root, e.translation);
    return {
      t: got.t,
      kind: e.kind ?? '',
      rot: angle(got.local_q, e.rotation_xyzw),
      pos: distance(got.local_p, e.translation),
      worldRot: angle(got.world_q, worldQ),
      worldPos: distance(got.world_p, worldP),
      span,
    };
  });
  const inSpans = rows.filter((r) => r.span !== null);
  for (const s of spans) {
    const own = inSpans.filter((r) => r.span === s);
    const rotBound = 1.05 * s.slerp.rotation_rad + rotTol;
    const posBound = 1.05 * s.slerp.position + posTol;
    const worst = (key) => Math.max(0, ...own.map((r) => r[key]));
    console.log(
      `WARNING: near-pole span ${s.start.toFixed(6)}..${s.end.toFixed(6)} s (${own.length} times): ` +
        `rotation error up to ${worst('rot').toExponential(3)} rad (exporter's slerp ${s.slerp.rotation_rad.toExponential(3)}), ` +
        `position error up to ${worst('pos').toExponential(3)} m (exporter's ${s.slerp.position.toExponential(3)})`,
    );
    for (const r of own) {
      for (const [key, bound] of [['rot', rotBound], ['worldRot', rotBound], ['pos', posBound], ['worldPos', posBound]]) {
        if (!(r[key] <= bound)) {
          failures.push(`t = ${r.t} s in a near-pole span: ${key} error ${r[key].toExponential(3)} > the exporter's stated bound ${bound.toExponential(3)}`);
        }
      }
    }
  }
  const fmt = (x) => x.toExponential(3);
  const outside = rows.filter((r) => r.span === null);
  const table = (label, key, tol) => {
    const worst = [...outside].sort((a, b) => b[key] - a[key]).slice(0, 5);
    console.log(`worst ${label} (tolerance ${fmt(tol)}):`);
    for (const r of worst) {
      console.log(`  t = ${r.t.toFixed(6).padStart(10)} s  ${fmt(r[key])}  ${r[key] > tol ? 'FAIL' : 'ok'}  ${r.kind}`);
    }
    const bad = outside.filter((r) => !(r[key] <= tol));
    if (bad.length > 0) failures.push(`${bad.length} of ${outside.length} times (outside near-pole spans) exceed the ${label} tolerance (worst ${fmt(worst[0][key])})`);
  };
  table('local rotation error, rad', 'rot', rotTol);
  table('local position error, m', 'pos', posTol);
  table('world rotation error, rad', 'worldRot', rotTol);
  table('world position error, m', 'worldPos', posTol);

  const max = (key) => Math.max(...outside.map((r) => r[key]));
  console.log(
    `three-check: ${rows.length} times (${inSpans.length} in near-pole spans); outside them max rotation error ${fmt(max('rot'))} rad (world ${fmt(max('worldRot'))}), ` +
      `max position error ${fmt(max('pos'))} m (world ${fmt(max('worldPos'))})`,
  );
  if (failures.length > 0) {
    for (const f of failures) console.log(`FAIL: ${f}`);
    process.exit(1);
  }
  console.log(`three-check: pass${inSpans.length > 0 ? ' with warnings (near-pole spans)' : ''}`);
}

main().catch((e) => {
  console.error(`three-check: ${e?.stack ?? e}`);
  process.exit(2);
});
