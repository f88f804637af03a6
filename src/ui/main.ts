import './style.css';
import { App } from './app.js';

const app = new App();
// A handle for the browser console and the e2e tests (reads state, converts coordinates).
(window as unknown as { rumbo: App }).rumbo = app;
