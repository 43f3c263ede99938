// Pieces every page uses: the heading (focused after navigation), loading and error views.
import {h, notice} from '../dom.js';

/** The page's <h1> and intro; focus moves to the heading so screen readers announce it. */
export function pageHeader(root, title, intro, ...actions) {
  document.title = `${title} · heavylift`;
  const heading = h('h1', {tabindex: '-1'}, title);
  root.append(h('div', {class: 'page-header'}, h('div', {}, heading, intro ? h('p', {class: 'intro'}, intro) : null),
    actions.length ? h('div', {class: 'actions'}, actions) : null));
  heading.focus({preventScroll: true});
  return heading;
}

export const loading = (what = 'Loading') => h('p', {class: 'loading', role: 'status'}, `${what} …`);

/** An API error as a page-level alert. */
export function errorView(error) {
  const status = error.status ? `${error.status} ${error.title || ''}`.trim() : 'Error';
  return notice('error', h('strong', {}, `${status}: `), error.detail || error.message);
}

/** A checkbox with its label. */
export function checkbox(name, label, checked = false, attrs = {}) {
  return h('label', {class: 'check'}, h('input', {type: 'checkbox', name, checked, ...attrs}), ' ', label);
}
