// wavebuoy report pages (src/report/report.js, embedded in every page): draws each figure of the
// JSON in #wb-figures into its <div id="wb-plot-N"> with the embedded plotly.js. When every plot
// is drawn, <body> gets data-wb-ready="N" (N plots); on a failure, data-wb-error.
(function () {
  'use strict';
  var body = document.body;
  try {
    var figures = JSON.parse(document.getElementById('wb-figures').textContent);
    var options = { responsive: true, displaylogo: false,
                    toImageButtonOptions: { format: 'png', scale: 2 } };
    var drawn = figures.map(function (figure, i) {
      var layout = Object.assign({
        title: { text: figure.title, x: 0, xanchor: 'left', font: { size: 15 } },
        margin: { t: 48, r: 24, b: 56, l: 72 },
        hovermode: 'closest',
        font: { family: 'system-ui, -apple-system, Segoe UI, Roboto, Arial, sans-serif' }
      }, figure.layout);
      return Plotly.newPlot('wb-plot-' + i, figure.data, layout, options);
    });
    Promise.all(drawn).then(function () {
      body.setAttribute('data-wb-ready', String(figures.length));
    }, function (err) {
      body.setAttribute('data-wb-error', String(err));
      console.error('wavebuoy report: a plot failed: ' + err);
    });
  } catch (err) {
    body.setAttribute('data-wb-error', String(err));
    console.error('wavebuoy report: ' + err);
  }
})();
