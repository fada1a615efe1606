// The dashboard is built into ../../../build/web (phenorigd serves it from web/ beside its bin/).
// Nothing is fetched at run time from elsewhere: every module is bundled, three.js in a chunk of
// its own that only pages with a 3D view load.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  esbuild: { jsx: 'automatic', jsxImportSource: 'preact' },
  build: {
    outDir: process.env.PHENORIG_WEB_OUT ?? '../../../build/web',
    emptyOutDir: true,
    chunkSizeWarningLimit: 800,
  },
  server: { proxy: { '/api': 'http://127.0.0.1:8750' } },
});
