// Opens a metapg report from disk in headless Chromium (Debian's, driven by puppeteer-core)
// and fails on any console error or network request, on a chart that draws no marks, on a
// missing or empty algorithm card, when clicking the warm start's point in the Pareto chart
// does not open its card, when a card's content runs past its edge at 1,400 px, or when a
// click on a card's drawing does not open it at its own size. Saves screenshots.
//   node browser_test.mjs REPORT.html SCREENSHOT_DIR [running]
// "running": the report of a run before meta-validation, which has no Pareto chart.
// "three": a three-objective run's report, which must also draw the pairwise projections.
import fs from 'node:fs';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const [reportPath, shotDir, mode] = process.argv.slice(2);
const running = mode === 'running';
const three = mode === 'three';
if (!reportPath || !shotDir) {
  console.error('usage: node browser_test.mjs REPORT.html SCREENSHOT_DIR');
  process.exit(2);
}
fs.mkdirSync(shotDir, { recursive: true });
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
const failures = [];
const fail = (message) => { failures.push(message); console.log('FAIL: ' + message); };

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  // root (CI) needs --no-sandbox; no GPU and a small /dev/shm in containers
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  page.on('console', (m) => { if (m.type() === 'error') fail('console error: ' + m.text()); });
  page.on('pageerror', (e) => fail('page error: ' + e));
  page.on('request', (r) => {
    if (!/^(file|data|blob):/.test(r.url())) fail('network request: ' + r.url());
  });
  await page.goto('file://' + path.resolve(reportPath), { waitUntil: 'load' });
  await page.waitForFunction(() => document.body.getAttribute('data-ready') === 'true',
                             { timeout: 60000 });
  const seen = await page.evaluate(() => {
    const r = window.metapgReport;
    const charts = JSON.parse(document.getElementById('metapg-charts').textContent);
    const algorithms = JSON.parse(document.getElementById('metapg-algorithms').textContent);
    return {
      errors: r.errors,
      charts: charts.map((c) => ({
        id: c.id,
        marks: r.views[c.id] ? r.countMarks(r.views[c.id].scenegraph().root) : -1,
        svg: document.querySelectorAll('#chart-' + c.id + ' svg').length,
      })),
      cards: algorithms.map((a) => {
        const card = document.querySelector('[data-card="' + a.hash + '"]');
        const equations = card && card.querySelector('pre.equations');
        return {
          hash: a.hash,
          present: !!card,
          graphNodes: card ? card.querySelectorAll('.card-graph svg g.node').length : 0,
          equations: equations ? equations.textContent.trim().length : 0,
          downloads: card ? card.querySelectorAll('a[download]').length : 0,
        };
      }),
    };
  });
  for (const e of seen.errors) fail('chart error: ' + e);
  const ids = seen.charts.map((c) => c.id);
  if (running && ids.includes('pareto')) fail('a run before validation has a Pareto chart');
  if (three && !ids.includes('projections')) fail('chart missing: projections (three objectives)');
  if (!three && ids.includes('projections')) fail('a two-objective run draws the projections');
  for (const id of [...(running ? [] : ['pareto']), 'generation-fronts', 'hypervolume', 'generation-counts',
                    'generation-time', 'training-return', 'training-entropy',
                    'training-grad-norm']) {
    if (!ids.includes(id)) fail('chart missing: ' + id);
  }
  if (!ids.some((id) => id.startsWith('sweep-'))) fail('no generalization chart');
  for (const c of seen.charts) {
    console.log('chart ' + c.id + ': ' + c.marks + ' marks');
    if (c.marks <= 0) fail('chart ' + c.id + ' draws no marks');
    if (c.svg !== 1) fail('chart ' + c.id + ' has ' + c.svg + ' svg elements');
  }
  if (seen.cards.length === 0) fail('no algorithm cards');
  for (const c of seen.cards) {
    console.log('card ' + c.hash + ': ' + c.graphNodes + ' graph nodes, ' + c.downloads +
                ' downloads');
    if (!c.present) fail('card missing: ' + c.hash);
    if (c.graphNodes === 0) fail('card ' + c.hash + ' draws no graph');
    if (c.equations === 0) fail('card ' + c.hash + ' shows no equations');
    if (c.downloads === 0) fail('card ' + c.hash + ' offers no downloads');
  }
  await page.screenshot({ path: path.join(shotDir, 'report-top.png') });

  // click the warm start's point in the Pareto chart: its card must open and flash
  const target = running ? null : await page.evaluate(() => {
    const view = window.metapgReport.views['pareto'];
    let found = null;
    const visit = (node) => {
      if (!node || found) return;
      if (node.marktype === 'symbol' && node.role === 'mark') {
        for (const item of node.items) {
          if (item.datum && item.datum.kind === 'warm start') found = item;
        }
      }
      for (const child of node.items || []) visit(child);
    };
    visit(view.scenegraph().root);
    // the SVG renderer keeps each item's element; click the middle of the drawn symbol
    if (!found || !found._svg) return null;
    const box = found._svg.getBoundingClientRect();
    return { x: box.left + box.width / 2, y: box.top + box.height / 2, hash: found.datum.hash };
  });
  if (running) {
    // no Pareto chart to click
  } else if (!target) {
    fail('the Pareto chart has no warm start point');
  } else {
    const card = await page.$('[data-card="' + target.hash + '"]');
    await page.evaluate(() => { document.querySelectorAll('.card > details').forEach((d) => { d.open = false; }); });
    await page.mouse.click(target.x, target.y);
    await new Promise((resolve) => setTimeout(resolve, 300));
    const opened = await page.evaluate((el) => el.classList.contains('flash') &&
                                               el.querySelector(':scope > details').open, card);
    if (!opened) fail('clicking the warm start point did not open its card');
    await page.evaluate(() => { document.querySelectorAll('.card > details').forEach((d) => { d.open = true; }); });
  }

  // at 1,400 px every card's content stays inside the card: long lines scroll or wrap in it
  const overflows = await page.evaluate(() => {
    document.querySelectorAll('.card details').forEach((d) => { d.open = true; });
    const out = [];
    const name = (el) => el.tagName.toLowerCase() +
        (typeof el.className === 'string' && el.className ? '.' + el.className.split(' ')[0] : '');
    for (const card of document.querySelectorAll('.card')) {
      const style = getComputedStyle(card);
      const right = card.getBoundingClientRect().right - parseFloat(style.borderRightWidth) -
                    parseFloat(style.paddingRight);
      for (const el of card.querySelectorAll('.card-body *')) {
        if (el.closest('svg') && el.tagName.toLowerCase() !== 'svg') continue;  // a drawing's parts
        // inside a scroll box it is clipped there: the box itself is checked
        let clipped = false;
        for (let up = el.parentElement; up && up !== card; up = up.parentElement) {
          if (getComputedStyle(up).overflowX !== 'visible') clipped = true;
        }
        if (clipped) continue;
        const box = el.getBoundingClientRect();
        const own = getComputedStyle(el).overflowX === 'visible' && el.clientWidth > 0 &&
                    el.tagName.toLowerCase() !== 'svg' ? el.scrollWidth - el.clientWidth : 0;
        if (box.width > 0 && (box.right > right + 0.5 || own > 1)) {
          out.push(card.getAttribute('data-card').slice(0, 12) + ': ' + name(el) +
                   (own > 1 ? "'s text runs " + own + ' px past its box'
                            : ' ends ' + Math.round(box.right - right) + " px past the card's edge"));
          break;  // one a card
        }
      }
    }
    return out;
  });
  for (const o of overflows) fail('card content past the card at 1,400 px: ' + o);

  // a click on a card's drawing opens it at its own size, larger than the card shows it
  const graph = await page.$('.card .card-graph');
  const small = graph && await page.evaluate((g) => {
    const svg = g.querySelector('svg');
    return { shown: svg.getBoundingClientRect().width, own: svg.width.baseVal.value };
  }, graph);
  if (!graph) {
    fail('no card drawing to click');
  } else {
    await graph.click();
    await new Promise((resolve) => setTimeout(resolve, 200));
    const big = await page.evaluate(() => {
      const viewer = document.querySelector('dialog.graph-viewer');
      const svg = viewer && viewer.querySelector('.graph-full svg');
      if (!viewer || !viewer.open || !svg) return null;
      const box = viewer.getBoundingClientRect();
      const top = document.elementFromPoint(box.left + box.width / 2, box.top + box.height / 2);
      return { width: svg.getBoundingClientRect().width, nodes: svg.querySelectorAll('g.node').length,
               onTop: !!top && viewer.contains(top) };
    });
    console.log('drawing: ' + Math.round(small.shown) + ' px in the card, own size ' +
                Math.round(small.own) + ' px, opened ' + (big ? Math.round(big.width) : 0) + ' px');
    if (!big) {
      fail('a click on the drawing opened no viewer');
    } else {
      if (Math.abs(big.width - small.own) > 1) fail('the opened drawing is not at its own size');
      if (small.own > small.shown + 1 && !(big.width > small.shown + 1)) {
        fail('the opened drawing is no larger than in the card');
      }
      if (big.nodes === 0) fail('the opened drawing has no nodes');
      if (!big.onTop) fail('the opened drawing is not in front of the page');
      await page.screenshot({ path: path.join(shotDir, 'graph-viewer.png') });
      await page.keyboard.press('Escape');
      await new Promise((resolve) => setTimeout(resolve, 100));
      if (await page.evaluate(() => document.querySelector('dialog.graph-viewer').open)) {
        fail('Escape did not close the drawing');
      }
    }
  }
  await page.screenshot({ path: path.join(shotDir, 'report-full.png'), fullPage: true });
  if (three) {
    const columns = await page.evaluate(() => [...document.querySelectorAll('table.comparison th')]
        .map((th) => th.textContent.trim()));
    if (!columns.includes('f_sample')) fail('the comparison table has no f_sample column');
  }
  for (const section of ['pareto', 'search', 'generalization', 'training', 'algorithms']) {
    const element = await page.$('#' + section);
    if (element) await element.screenshot({ path: path.join(shotDir, 'section-' + section + '.png') });
  }
} finally {
  await browser.close();
}
console.log(failures.length === 0 ? 'browser test passed' : failures.length + ' failure(s)');
console.log('screenshots in ' + shotDir);
process.exit(failures.length === 0 ? 0 : 1);
