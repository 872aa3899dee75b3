import { defineConfig } from 'vite';

// base './': the built page uses relative URLs, so it works from any path
// the C++ apps (or a reverse proxy) serve it under.
export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    chunkSizeWarningLimit: 1500, // three.js is one large chunk; that is fine here
  },
  server: {
    // `npx vite` for live editing: forward the API to a running twin or to
    // dev/fake-server.mjs (default port 8080).
    proxy: {
      '/api': 'http://127.0.0.1:8080',
      '/ws': { target: 'ws://127.0.0.1:8080', ws: true },
    },
  },
});
