// The viewer (web/viewer): `npm run viewer` serves it, `npx vite build viewer` builds it into
// viewer/dist. Workers are ES modules (SPMLoader's decoder, draco-worker.js).
import { defineConfig } from 'vite';

// Streams are served as they are, never gzipped on the fly: compressing an entropy-coded
// stream gains nothing, and a compressed body made Chromium's cache answer a later Range
// request with fewer bytes than asked for.
function streamsAsTheyAre() {
  const identity = (req, _res, next) => {
    if (/\.(spm|drc)(\?|$)/i.test(req.url ?? '')) req.headers['accept-encoding'] = 'identity';
    next();
  };
  return {
    name: 'salient-streams-as-they-are',
    configureServer: (server) => { server.middlewares.use(identity); },
    configurePreviewServer: (server) => { server.middlewares.use(identity); },
  };
}

export default defineConfig({
  base: './',
  plugins: [streamsAsTheyAre()],
  server: { fs: { allow: ['..'] } },
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    rollupOptions: { input: { index: 'index.html', bench: 'bench.html' } },
  },
});
