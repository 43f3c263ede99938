// Hash routing (#/configurations/3?tab=x): the server serves only '/', so every client
// route survives a reload and no server route is shadowed.
import {withQuery} from './url.js';

/** '#/compare', {ids: '1,2'} -> '#/compare?ids=1%2C2' (empty values dropped). */
export const href = (path, query) => `#${withQuery(path, query)}`;

export function navigate(path, query) {
  location.hash = href(path, query);
}

function current() {
  const raw = location.hash.replace(/^#/, '') || '/';
  const [path, search = ''] = raw.split('?');
  return {path: path || '/', query: Object.fromEntries(new URLSearchParams(search))};
}

/**
 * routes: [{pattern: /^\/configurations\/(?<id>\d+)$/, page: module, nav: 'configurations'}].
 * A page module exports render(container, {params, query, signal, onLeave}); `signal` aborts
 * and `onLeave` callbacks run when the user navigates away; a page that throws gets
 * onError(container, error). The page's container gets data-ready when render settles.
 */
export function startRouter(routes, outlet, {notFound, onRoute, onError}) {
  let leave = null;

  async function render() {
    const {path, query} = current();
    let route = notFound;
    let params = {};
    for (const candidate of routes) {
      const match = candidate.pattern.exec(path);
      if (match) {
        route = candidate;
        params = match.groups ?? {};
        break;
      }
    }
    leave?.();
    const controller = new AbortController();
    const callbacks = [];
    leave = () => {
      controller.abort();
      callbacks.forEach((fn) => fn());
    };
    const container = document.createElement('div');
    container.className = 'page';
    container.dataset.route = location.hash;
    outlet.replaceChildren(container);
    onRoute?.(route);
    try {
      await route.page.render(container, {params, query, signal: controller.signal,
        onLeave: (fn) => callbacks.push(fn)});
    } catch (error) {
      if (error.name !== 'AbortError') onError(container, error);
    }
    container.dataset.ready = 'true';  // everything the page loads on arrival has arrived
  }

  window.addEventListener('hashchange', render);
  return render();
}

/** Record page state in the address (shareable, reloadable) without re-rendering. */
export function replaceQuery(path, query) {
  history.replaceState(null, '', href(path, query));
}
