// DOM building without innerHTML: every string becomes a text node or an attribute
// value, so nothing the API returns is ever parsed as markup.

const PROPERTIES = new Set(['value', 'checked', 'selected', 'indeterminate']);

/** h('button', {class: 'primary', onclick: fn}, 'Save') -> <button class="primary">Save</button> */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  const properties = [];
  for (const [key, value] of Object.entries(attrs ?? {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') el.className = value;
    else if (key === 'dataset') Object.assign(el.dataset, value);
    else if (key.startsWith('on') && typeof value === 'function') el.addEventListener(key.slice(2), value);
    else if (PROPERTIES.has(key)) properties.push([key, value]);
    else el.setAttribute(key, value === true ? '' : String(value));
  }
  append(el, children);
  for (const [key, value] of properties) el[key] = value;  // after the options of a <select>
  return el;
}

/** Append children (nodes, strings, numbers, nested arrays; null and false are skipped). */
export function append(el, children) {
  for (const child of [children].flat(Infinity)) {
    if (child === null || child === undefined || child === false) continue;
    el.append(child instanceof Node ? child : String(child));
  }
  return el;
}

export function clear(el, ...children) {
  el.replaceChildren();
  return append(el, children);
}

/** A status line: kind is 'info', 'error', 'warning' or 'success'. Errors are alerts. */
export function notice(kind, ...children) {
  const role = kind === 'error' ? 'alert' : 'status';
  return h('div', {class: `notice notice-${kind}`, role}, ...children);
}

export function section(title, ...children) {
  return h('section', {class: 'panel'}, h('h2', {}, title), ...children);
}

/** A <select>; options are [value, label] pairs or plain values. */
export function select(attrs, options, selected) {
  return h('select', attrs, options.map((option) => {
    const [value, label] = Array.isArray(option) ? option : [option, option];
    return h('option', {value, selected: String(value) === String(selected ?? '')}, label);
  }));
}

/** A labelled form control: <div class=field><label>..</label> control <p hint/> <p error/></div>. */
export function field(label, control, hint) {
  const id = control.id || `f-${control.name || Math.random().toString(36).slice(2)}`;
  control.id = id;
  const errorId = `${id}-error`;
  const hintId = hint ? `${id}-hint` : null;
  control.setAttribute('aria-describedby', [hintId, errorId].filter(Boolean).join(' '));
  return h('div', {class: 'field', dataset: {field: control.name || ''}},
    h('label', {for: id}, label),
    control,
    hint ? h('p', {class: 'hint', id: hintId}, hint) : null,
    h('p', {class: 'field-error', id: errorId, 'aria-live': 'polite'}));
}

/** A definition list of [term, value] pairs (metric cards). */
export function cards(pairs) {
  return h('dl', {class: 'cards'}, pairs.map(([term, value, title]) =>
    h('div', {class: 'card', title}, h('dt', {}, term), h('dd', {}, value))));
}

/** A link styled as a button. */
export function linkButton(href, label, attrs = {}) {
  return h('a', {class: 'button', href, ...attrs}, label);
}
