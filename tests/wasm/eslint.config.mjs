// ESLint for the demo page (wasm/www, browser modules; law-worker.js a module worker) and its
// tests (node modules that also pass functions to the page). Run by tests/wasm/run.sh from the
// repository root: tests/wasm/node_modules/.bin/eslint -c tests/wasm/eslint.config.mjs wasm/www tests/wasm
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['**/node_modules/**', 'wasm/www/pkg/**', 'wasm/www/vendor/**'] },
  js.configs.recommended,
  {
    languageOptions: { ecmaVersion: 2024, sourceType: 'module' },
    rules: {
      eqeqeq: 'error',
      'no-var': 'error',
      'prefer-const': 'error',
      'no-shadow': 'error',
      'no-unused-vars': ['error', { args: 'after-used', caughtErrors: 'none' }],
      'no-implicit-globals': 'error',
      'no-restricted-globals': ['error', 'event', 'name', 'status'],
    },
  },
  { files: ['wasm/www/**/*.js', 'tests/wasm/page-hooks.js'], languageOptions: { globals: globals.browser } },
  { files: ['wasm/www/law-worker.js'], languageOptions: { globals: globals.worker } },
  // page.evaluate's functions run in the page: browser globals beside node's.
  { files: ['tests/wasm/**/*.mjs'], languageOptions: { globals: { ...globals.node, ...globals.browser } } },
];
