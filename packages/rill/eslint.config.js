// The package is linted with the app's rules (web/eslint.config.js), whose
// TypeScript project includes these sources: `npm run lint` in web/.
export { default } from '../../web/eslint.config.js';
