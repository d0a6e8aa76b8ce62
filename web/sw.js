// The service worker: Foldlings opens with the network off (a kiosk, a classroom tablet, a
// phone on a train). It keeps every file of one build (the page, the JS glue, the wasm, the
// manifest and icons) in a cache named after the build's version, and answers the app's own
// requests from there; nothing else is stored (designs live in localStorage, not here).
//
// Updates: scripts/web-build writes the version (a hash of the JS and wasm, which are named
// after it too) and the list of files into the copy in dist/. A new build is a new sw.js, so the
// browser installs it beside the old one: it fetches the new files past the HTTP cache, takes
// over, and deletes the old build's cache. A page already open keeps running the build it
// loaded; the next visit opens the new one.
const VERSION = '@VERSION@';
const SHELL = [/* @SHELL@ */];
const CACHE = `foldlings-${VERSION}`;

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    // All or nothing: a build with a file missing is not installed (the old one stays).
    await cache.addAll(SHELL.map((path) => new Request(path, { cache: 'reload' })));
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const name of await caches.keys()) {
      if (name.startsWith('foldlings-') && name !== CACHE) await caches.delete(name);
    }
    await self.clients.claim();
  })());
});

// The page itself: the worker's folder, or index.html in it (any query; the fragment never
// reaches the worker).
const scope = new URL('./', self.location).pathname;
const isPage = (url) => url.pathname === scope || url.pathname === scope + 'index.html';

self.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET') return;
  const url = new URL(request.url);
  if (url.origin !== self.location.origin) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    const hit = isPage(url) ? await cache.match('./index.html') : await cache.match(request, { ignoreSearch: true });
    // Not part of the build (or the cache was cleared by the browser): the network.
    return hit ?? fetch(request);
  })());
});
