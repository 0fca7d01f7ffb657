// The one import map of every page. Each page loads this classic script with a plain <script src> in its <head>,
// before any module script: it blocks the parser, so the map it inserts right after itself is in place before the
// first module is fetched, and every module imports three, three's addons, uPlot and meshoptimizer's decoder by
// their bare names. Versions are pinned in package.json; the files come from web/node_modules (npm ci), which
// `fayin serve --web` serves at /node_modules/.
//
// The map is one constant string, so a Content-Security-Policy can allow this one inline script by its hash
// (web/README.md gives it; tests/web/importmap.test.mjs checks that it is still the hash of this text). Change the
// text and the hash changes with it.
(function insertImportMap() {
  const kImportMap = '{"imports":{"three":"/node_modules/three/build/three.module.js","three/addons/":"/node_modules/three/examples/jsm/","uplot":"/node_modules/uplot/dist/uPlot.esm.js","meshoptimizer/decoder":"/node_modules/meshoptimizer/meshopt_decoder.mjs"}}';
  const map = document.createElement('script');
  map.type = 'importmap';
  map.textContent = kImportMap;
  document.currentScript.after(map);
})();
