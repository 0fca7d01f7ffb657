// Sizes the main page's heads so that their views and the transport under them fit the viewport (a laptop at
// 1366×768, a tablet at 768×1024, one head or a pair). app.css lays a head out from one number, --view-h (the
// midsagittal view's height), in one of three arrangements: "beside" (front over side to the right of the
// midsagittal view), "below" (front and side under it), with the palate grid at the right of either, or "stacked"
// (as below, the palate grid in a row above the views). This picks the arrangement that gives the larger views
// and the largest --view-h that fits both the head's width and the height left between the top of the page and
// the viewport's bottom.

const kMinViewPx = 180; // smaller than this a view teaches nothing: the page scrolls instead
const kMaxViewPx = 900;
const kBottomMarginPx = 8;

// The heights of the view rows as a function of h (--view-h) and the gap g, from app.css's grid rows.
const kLayouts = {
  beside: {
    rows: (h) => h,
    fromRows: (rows) => rows,
    // mid 4/3·h, front/side (h − g)/2, the palate grid, two gaps
    fromWidth: (w, g, epg) => (w - epg - 1.5 * g) / (4 / 3 + 1 / 2),
  },
  below: {
    // mid h; front and side each (4/3·h − g)/2 wide at 4:3; one gap between
    rows: (h, g) => h + g + ((4 / 3) * h - g) * 3 / 8,
    fromRows: (rows, g) => (rows - g + (3 / 8) * g) / 1.5,
    // mid 4/3·h, a gap, the palate grid
    fromWidth: (w, g, epg) => ((w - epg - g) * 3) / 4,
  },
  stacked: {
    rows: (h, g) => h + g + ((4 / 3) * h - g) * 3 / 8,
    fromRows: (rows, g) => (rows - g + (3 / 8) * g) / 1.5,
    fromWidth: (w) => (w * 3) / 4,
  },
};

// heads: the visible figure.head elements; bottom: the element that must end inside the viewport (the transport).
export function fitHeads(heads, bottom) {
  if (!heads.length || !bottom) return;
  let best = null;
  for (const name of Object.keys(kLayouts)) {
    const h = viewHeightFor(name, heads, bottom);
    if (!best || h > best.h) best = { name, h };
  }
  apply(heads, best.name, best.h);
}

function viewHeightFor(name, heads, bottom) {
  const current = apply(heads, name, null);
  const layout = kLayouts[name];
  const style = getComputedStyle(heads[0]);
  const g = parseFloat(style.getPropertyValue('--view-gap')) || 0;
  const slack = window.innerHeight - kBottomMarginPx - bottom.getBoundingClientRect().bottom - window.scrollY;
  const fromHeight = layout.fromRows(layout.rows(current, g) + slack, g);
  const epg = heads[0].querySelector('.epg-slot')?.getBoundingClientRect().width || 0;
  const width = heads[0].clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight);
  const fromWidth = layout.fromWidth(width, g, epg);
  return Math.floor(Math.min(kMaxViewPx, fromWidth, Math.max(kMinViewPx, fromHeight)));
}

// Sets the arrangement (and --view-h, unless h is null) on every head; returns the --view-h now in force.
function apply(heads, name, h) {
  for (const head of heads) {
    for (const other of Object.keys(kLayouts)) head.classList.toggle(`is-${other}`, name === other);
    if (h !== null) head.style.setProperty('--view-h', `${h}px`);
  }
  return parseFloat(getComputedStyle(heads[0]).getPropertyValue('--view-h'));
}

// Refits on the next frame whenever the window or one of `watched` changes size; returns the refit function,
// which callers call after changing what is above the heads.
export function keepHeadsFitted(stage, bottom, watched) {
  let pending = false;
  const refit = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      fitHeads([...stage.querySelectorAll('.head')].filter((head) => !head.hidden), bottom);
    });
  };
  window.addEventListener('resize', refit);
  const observer = new ResizeObserver(refit);
  for (const el of watched) observer.observe(el);
  refit();
  return refit;
}
