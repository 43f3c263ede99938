// Query strings for API addresses and client routes alike.

/** ('/x', {page: 2, q: ''}) -> '/x?page=2': empty, null and undefined values are dropped. */
export function withQuery(path, query = {}) {
  const params = new URLSearchParams();
  for (const [key, value] of Object.entries(query)) {
    if (value !== undefined && value !== null && value !== '') params.set(key, value);
  }
  const search = params.toString();
  return search ? `${path}?${search}` : path;
}
