/** At most this many messages show at once; the oldest goes first. */
export const MAX_TOASTS = 4;
/** How long a message stays [ms]: errors longer, they carry a reason to read. */
export const TOAST_MS = 4000;
export const ERROR_TOAST_MS = 9000;

/** Short messages for the user. */
export function toast(host: HTMLElement, message: string, level: 'info' | 'warn' | 'error' = 'info'): void {
  const el = document.createElement('div');
  el.className = 'toast';
  el.dataset.level = level;
  el.setAttribute('role', level === 'error' ? 'alert' : 'status');
  el.textContent = message;
  host.appendChild(el);
  while (host.children.length > MAX_TOASTS) host.firstElementChild?.remove();
  setTimeout(() => el.remove(), level === 'error' ? ERROR_TOAST_MS : TOAST_MS);
}
