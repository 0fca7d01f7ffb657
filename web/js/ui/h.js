// The element builder of the pages that make their markup in code: the staff pages (through staff.js) and the page
// header (header.js).

// h('td', {className: 'x', dataset: {id: 1}}, 'text', childNode): an element with properties and children.
// Properties that are not DOM properties (aria-*, for) go through setAttribute.
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(props || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'dataset') Object.assign(el.dataset, value);
    else if (key === 'on') for (const [name, fn] of Object.entries(value)) el.addEventListener(name, fn);
    else if (key.startsWith('aria-') || key === 'for' || key === 'role' || key === 'lang') el.setAttribute(key, value);
    else el[key] = value;
  }
  for (const child of children.flat()) {
    if (child === null || child === undefined || child === false) continue;
    el.append(child instanceof Node ? child : String(child));
  }
  return el;
}
