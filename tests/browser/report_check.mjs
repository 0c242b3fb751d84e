// The HTML report (semireg convert --html) in headless Chromium: the page opens from disk
// (file://, no server), the viewer starts, no console errors, the level slider shows each level
// with the vertex count the JSON report gives, the plots have one point per measured level and
// series, the fold table one row per level; a screenshot of each section goes to OUT_DIR.
// usage: node report_check.mjs NODE_MODULES OUT_DIR PAGE.html REPORT.json NAME [PAGE REPORT NAME ...]
//   (REPORT "-": the page of a failed run). One browser for every page.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, outDir, ...pages] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modules), 'noop.js'));
const { chromium } = require('playwright-core');

const problems = [];
const check = (ok, what) => { if (!ok) problems.push(what); };

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
async function checkPage(page, reportPath, name) {
  const failed = reportPath === '-';
  const report = failed ? null : JSON.parse(readFileSync(reportPath, 'utf8'));
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const tab = await ctx.newPage();
  const consoleErrors = [];
  tab.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  tab.on('pageerror', (e) => consoleErrors.push(String(e)));
  tab.on('requestfailed', (r) => consoleErrors.push('request failed: ' + r.url().slice(0, 80)));
  const t0 = Date.now();
  await tab.goto(pathToFileURL(path.resolve(page)).href);
  await tab.waitForFunction(() => window.semireg && window.semireg.ready === true, null, { timeout: 60000 });
  const loadSeconds = (Date.now() - t0) / 1000;
  const viewer = await tab.evaluate(() => window.semireg.viewer);

  if (failed) {
    const failure = await tab.evaluate(() => (document.getElementById('failure') || {}).textContent || '');
    check(/failed \(exit 4\)/.test(failure), `${name}: the failure banner says exit 4 (got "${failure}")`);
    const log = await tab.evaluate(() => document.getElementById('log').textContent);
    check(log.includes('[convert]'), `${name}: the progress up to the failure is shown`);
    check(viewer === 'empty', `${name}: the viewer says there are no levels (got ${viewer})`);
    const panels = await tab.evaluate(() => document.querySelectorAll('figure.panel img').length);
    check(panels >= 4, `${name}: the panels drawn before the failure are shown (got ${panels})`);
  } else {
    check(viewer === 'ready', `${name}: the viewer started (got ${viewer})`);
    const cap = await tab.evaluate(() => JSON.parse(document.getElementById('semireg-data').textContent).display_faces);
    const levels = report.levels;
    // Every level through the slider: the vertices on screen are the level's (or, above the
    // display cap, those of the finest level within it), counted from the report, not the page.
    for (const l of levels) {
      let k = l.level;
      while (k > 0 && levels[k].faces > cap) --k;
      const shown = await tab.evaluate((j) => window.semireg.setLevel(j), l.level);
      check(+shown.level === l.level && +shown.vertices === levels[k].vertices && +shown.faces === levels[k].faces,
        `${name}: level ${l.level} shows ${shown.vertices} vertices / ${shown.faces} faces, want ${levels[k].vertices} / ${levels[k].faces}`);
      const control = await tab.evaluate(() => window.semireg.setMode('control'));
      check(+control.vertices === levels[k].vertices && control.mode === 'control', `${name}: level ${l.level} control mesh`);
      await tab.evaluate(() => window.semireg.setMode('limit'));
    }
    const regions = await tab.evaluate(() => window.semireg.setMode('regions'));
    check(regions.mode === 'regions' && +regions.vertices === report.input.vertices,
      `${name}: regions on the input show ${regions.vertices} vertices, want ${report.input.vertices}`);
    const error = await tab.evaluate(() => window.semireg.setMode('error'));
    check(error.mode === 'error' && +error.level === levels.length - 1, `${name}: error colours on the finest level`);
    const scale = await tab.evaluate(() => document.getElementById('scale').textContent);
    check(/distance to the input: 0 .*% of the diagonal/.test(scale), `${name}: the error scale bar (got "${scale}")`);

    // Plots: 3 measures x 2 axes; each fitted series has a point per measured level.
    const measured = levels.filter((l) => l.limit_error).length;
    const plots = await tab.evaluate(() => [...document.querySelectorAll('svg.plot')].map((s) => {
      const per = {};
      for (const c of s.querySelectorAll('circle.pt')) per[c.dataset.series] = (per[c.dataset.series] || 0) + 1;
      return { title: s.dataset.title, per };
    }));
    check(plots.length === 6, `${name}: 6 error plots (got ${plots.length})`);
    for (const p of plots)
      for (const s of ['remesh → input', 'input → remesh'])
        check(p.per[s] === measured, `${name}: plot "${p.title}" series "${s}" has ${p.per[s]} points, want ${measured}`);
    const foldRows = await tab.evaluate(() => document.querySelectorAll('#folds-table tr').length - 1);
    check(foldRows === levels.length + 1, `${name}: fold table rows ${foldRows}, want ${levels.length + 1}`);
    const bars = await tab.evaluate(() => document.querySelectorAll('#times-chart rect').length);
    check(bars === Object.keys(report.seconds).length - 1, `${name}: one time bar per stage (got ${bars})`);
    const panels = await tab.evaluate(() => [...document.querySelectorAll('figure.panel img')].map((i) => i.naturalWidth > 0));
    check(panels.length >= 6 && panels.every(Boolean), `${name}: the six decomposition panels load (got ${panels.length})`);
    const legend = await tab.evaluate(() => document.querySelectorAll('#legend .sw').length);
    const numRegions = report.base.decompose.stages.quantize.num_regions;
    check(legend === numRegions, `${name}: legend has ${legend} colours, want ${numRegions}`);
    await tab.evaluate(() => { window.semireg.setMode('limit'); window.semireg.setLevel(0); });
  }
  check(consoleErrors.length === 0, `${name}: console errors: ${consoleErrors.join(' | ')}`);
  for (const id of ['run', 'decomposition', 'errors', 'viewer-section']) {
    await tab.locator('#' + id).screenshot({ path: path.join(outDir, `${name}_${id}.png`) });
  }
  if (!failed) {  // the viewer twice more: the regions on the input, the finest level's error
    for (const mode of ['regions', 'error']) {
      await tab.evaluate((m) => window.semireg.setMode(m), mode);
      await tab.locator('#viewer-section').screenshot({ path: path.join(outDir, `${name}_viewer-${mode}.png`) });
    }
  }
  console.log(`${name}: page loaded in ${loadSeconds.toFixed(2)} s, viewer ${viewer}, ${problems.length} problems so far`);
  await ctx.close();
}

try {
  for (let i = 0; i + 2 < pages.length; i += 3) await checkPage(pages[i], pages[i + 1], pages[i + 2]);
} finally {
  await browser.close();
}
if (problems.length) {
  for (const p of problems) console.error('FAIL ' + p);
  process.exit(1);
}
