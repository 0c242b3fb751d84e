// node usd_check.mjs NODE_MODULES FILE.usda [--expect JSON] [--dump]
// Reads FILE.usda with TinyUSDZ (a USD implementation that is not ours, WebAssembly) in headless
// Chromium (playwright-core, /usr/bin/chromium), over a loopback HTTP server this script starts
// (module scripts and fetch() do not work from file://). Exit 0 when the file loads without
// warnings and every --expect field matches, 1 otherwise (the mismatches are printed).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const [modules, usda, ...rest] = process.argv.slice(2);
if (!modules || !usda) {
  console.error('usage: node usd_check.mjs NODE_MODULES FILE.usda [--expect JSON] [--dump]');
  process.exit(2);
}
const expect = rest.includes('--expect') ? JSON.parse(rest[rest.indexOf('--expect') + 1]) : {};
const dump = rest.includes('--dump');
const { chromium } = await import(path.resolve(modules, 'playwright-core', 'index.mjs'));
const here = path.dirname(fileURLToPath(import.meta.url));

// The facts the test checks, from TinyUSDZ's serialisation of its parse and its render scene.
function summary(r) {
  const t = r.layerText;
  const token = (name) => (t.match(new RegExp(name + ' = "([^"]*)"')) || [])[1] ?? null;
  const s = {
    defaultPrim: token('defaultPrim'), upAxis: token('upAxis'),
    metersPerUnit: Number((t.match(/metersPerUnit = ([^\s]+)/) || [])[1]),
    subdivisionScheme: token('subdivisionScheme'), interpolateBoundary: token('interpolateBoundary'),
    orientation: token('orientation'), variantSelection: token('string level'),
    variants: {}, meshes: r.meshes.length,
  };
  if (r.meshes.length) Object.assign(s, { points: r.meshes[0].points, faces: r.meshes[0].faces });
  // The crease and corner arrays TinyUSDZ parsed (the first prim or variant that has them):
  // element counts, and the distinct sharpness values.
  const items = (name) => {
    const m = t.match(new RegExp(name + ' = \\[([^\\]]*)\\]'));
    return m ? m[1].split(',').map((x) => x.trim()).filter((x) => x.length) : [];
  };
  for (const name of ['creaseIndices', 'creaseLengths', 'cornerIndices']) s[name] = items(name).length;
  for (const name of ['creaseSharpnesses', 'cornerSharpnesses'])
    s[name] = [...new Set(items(name).map(Number))].sort((a, b) => a - b);
  s.creaseLengthValues = [...new Set(items('creaseLengths').map(Number))];
  // Each variant of the set `level`: the point count of its points array.
  const vs = t.indexOf('variantSet "level"');
  if (vs >= 0) {
    const re = /"([^"]+)" \{[^}]*?point3f\[\] points = \[([^\]]*)\]/g;
    re.lastIndex = vs;
    for (let m; (m = re.exec(t));) s.variants[m[1]] = (m[2].match(/\(/g) || []).length;
  }
  return s;
}

function compare(got, want, failures) {
  for (const [k, v] of Object.entries(want))
    if (JSON.stringify(got[k]) !== JSON.stringify(v))
      failures.push(`${k}: TinyUSDZ read ${JSON.stringify(got[k])}, expected ${JSON.stringify(v)}`);
  if (!failures.length) console.log('usd_check: ' + JSON.stringify(got));
}

const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  const file = url === '/page.html' ? path.join(here, 'usd_check.html')
    : url === '/file.usda' ? usda
    : url.startsWith('/tinyusdz/') ? path.join(modules, 'tinyusdz', path.basename(url)) : null;
  if (url === '/favicon.ico') { res.writeHead(204); res.end(); return; }
  if (!file || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const base = `http://127.0.0.1:${server.address().port}`;

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox'] });
let failures = [];
try {
  const page = await browser.newPage();
  const console_lines = [];
  page.on('console', (m) => console_lines.push(m.type() + ': ' + m.text()));
  page.on('pageerror', (e) => failures.push('page error: ' + e.message));
  await page.goto(base + '/page.html');
  await page.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  const r = await page.evaluate((u) => window.readUsd(u), base + '/file.usda');
  if (dump) console.log(JSON.stringify(r, null, 1), console_lines);
  if (!r.ok) failures.push('TinyUSDZ did not load the file: ' + r.error);
  else if (!r.scene) failures.push('TinyUSDZ made no render scene: ' + r.sceneError);
  for (const l of console_lines) if (/^(warning|error)/.test(l)) failures.push('console ' + l);
  if (r.ok) compare(summary(r), expect, failures);
} finally {
  await browser.close();
  server.close();
}
for (const f of failures) console.error('usd_check: ' + f);
process.exit(failures.length ? 1 : 0);
