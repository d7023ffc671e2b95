// The studio's API as the pages call it: every request carries the session's token (the page
// has it from the server), and is never answered from the browser's cache.
export const token = document.querySelector('meta[name="swh-token"]').content;

export function api(path, options = {}) {
  const headers = Object.assign({ "X-Swh-Token": token }, options.headers || {});
  return fetch(path, Object.assign({}, options, { headers, cache: "no-store" }));
}
