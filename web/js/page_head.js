// What every page's <head> shares, written once. Each page's <head> holds its charset, its title and then this
// classic script, before any module script, naming the page's stylesheets in order:
//
//   <script src="/js/page_head.js" data-css="ui account records"></script>
//
// It has no type, async or defer, so it blocks the parser: what it adds is in the <head> before the parser reads
// the <body> or fetches the first module.
//
// - The one import map, inserted right after this script, so that every module imports three, three's addons,
//   uPlot, meshoptimizer's decoder and uqr (QR codes) by their bare names. Versions are pinned in package.json; the files come
//   from web/node_modules (npm ci), which `fayin serve --web` serves at /node_modules/. The map is one constant
//   string, so a Content-Security-Policy can allow this one inline script by its hash (web/README.md gives it;
//   tests/web/page_head.test.mjs checks that it is still the hash of this text). Change the text and the hash
//   changes with it.
// - The viewport, an empty icon (no request for /favicon.ico) and the stylesheets: `uplot` is uPlot's, any other
//   name NAME is /css/NAME.css. They are written with document.write, so that the parser makes them as it would
//   from the page's own markup: such a stylesheet holds back the first paint (no flash of unstyled content) and
//   the module scripts until it has loaded, which a <link> made by createElement would not.
(function writePageHead() {
  const kImportMap = '{"imports":{"three":"/node_modules/three/build/three.module.js","three/addons/":"/node_modules/three/examples/jsm/","uplot":"/node_modules/uplot/dist/uPlot.esm.js","meshoptimizer/decoder":"/node_modules/meshoptimizer/meshopt_decoder.mjs","uqr":"/node_modules/uqr/dist/index.mjs"}}';
  const kStylesheets = { uplot: '/node_modules/uplot/dist/uPlot.min.css' };
  const kName = /^[a-z][a-z0-9_-]*$/;  // the names are written into markup: nothing that could end an attribute

  const script = document.currentScript;
  const map = document.createElement('script');
  map.type = 'importmap';
  map.textContent = kImportMap;
  script.after(map);

  const names = (script.dataset.css ?? '').split(/\s+/).filter(Boolean);
  const links = names.map((name) => {
    if (!kName.test(name)) throw new Error(`page_head.js: data-css: '${name}' is not a stylesheet name`);
    return `<link rel="stylesheet" href="${kStylesheets[name] ?? `/css/${name}.css`}">`;
  });
  document.write('<meta name="viewport" content="width=device-width, initial-scale=1">',
                 '<link rel="icon" href="data:,">', ...links);
})();
