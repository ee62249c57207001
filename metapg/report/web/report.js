// metapg report: draws the charts (Vega-Lite specs that the C++ side wrote into the page)
// with vega-embed, and links the Pareto chart's points to the algorithm cards. Everything it
// needs is inlined in the page: it runs from a file on disk with no network.
(function () {
  'use strict';
  const charts = JSON.parse(document.getElementById('metapg-charts').textContent);
  // read by the browser test (metapg/report/web/browser_test.mjs)
  const report = { views: {}, errors: [], ready: null, countMarks: countMarks };
  window.metapgReport = report;

  // Items drawn by data marks (not axes, legends or titles) under a scenegraph node.
  function countMarks(node) {
    if (!node) return 0;
    let n = 0;
    if (node.marktype && node.marktype !== 'group' && node.role === 'mark') {
      n += (node.items || []).length;
    }
    for (const child of node.items || []) n += countMarks(child);
    return n;
  }

  function openCard(hash) {
    const card = document.getElementById('card-' + hash);
    if (!card) return false;
    const details = card.querySelector(':scope > details');
    if (details) details.open = true;
    card.scrollIntoView({ behavior: 'smooth', block: 'start' });
    card.classList.remove('flash');
    void card.offsetWidth;  // restart the animation
    card.classList.add('flash');
    return true;
  }
  report.openCard = openCard;

  const jobs = charts.map(function (chart) {
    return vegaEmbed('#chart-' + chart.id, chart.spec, { renderer: 'svg', actions: false })
      .then(function (result) {
        report.views[chart.id] = result.view;
        if (chart.id === 'pareto') {
          result.view.addEventListener('click', function (event, item) {
            if (item && item.datum && item.datum.hash) openCard(item.datum.hash);
          });
        }
      })
      .catch(function (error) {
        report.errors.push(chart.id + ': ' + error);
        console.error('metapg report: chart ' + chart.id + ' failed: ' + error);
      });
  });
  report.ready = Promise.all(jobs).then(function () {
    document.body.setAttribute('data-ready', 'true');
  });

  // A card's drawing is scaled down to its column; a click (or Enter) opens it at its own
  // size in a dialog, which Escape, the close button or a click beside it closes.
  const viewer = document.createElement('dialog');
  viewer.className = 'graph-viewer';
  viewer.innerHTML = '<div class="viewer-bar"><b class="viewer-title"></b>' +
                     '<button type="button" class="viewer-close">close (Esc)</button></div>' +
                     '<div class="graph-full"></div>';
  document.body.appendChild(viewer);
  viewer.querySelector('.viewer-close').addEventListener('click', function () { viewer.close(); });
  viewer.addEventListener('click', function (event) {
    if (event.target === viewer) viewer.close();  // the backdrop
  });
  function openGraph(graph) {
    const svg = graph.querySelector('svg');
    if (!svg) return false;
    const card = graph.closest('.card');
    const label = card && card.querySelector('summary b');
    viewer.querySelector('.viewer-title').textContent =
        (label ? label.textContent : 'algorithm') + ': loss graph';
    const full = viewer.querySelector('.graph-full');
    full.replaceChildren(svg.cloneNode(true));  // Graphviz's width and height: its own size
    viewer.showModal();
    return true;
  }
  report.openGraph = openGraph;
  for (const graph of document.querySelectorAll('.card-graph')) {
    graph.tabIndex = 0;
    graph.setAttribute('role', 'button');
    graph.title = 'click to open the drawing full size';
    graph.addEventListener('click', function () { openGraph(graph); });
    graph.addEventListener('keydown', function (event) {
      if (event.key === 'Enter' || event.key === ' ') {
        event.preventDefault();
        openGraph(graph);
      }
    });
  }

  // "Vega-Lite spec" links download the chart's spec (data inline), for the Vega editor.
  const specs = {};
  for (const chart of charts) specs[chart.id] = chart.spec;
  for (const link of document.querySelectorAll('a.spec-link')) {
    link.addEventListener('click', function (event) {
      event.preventDefault();
      const id = link.getAttribute('data-spec');
      const blob = new Blob([JSON.stringify(specs[id], null, 1)], { type: 'application/json' });
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = id + '.vl.json';
      document.body.appendChild(a);
      a.click();
      a.remove();
    });
  }
})();
