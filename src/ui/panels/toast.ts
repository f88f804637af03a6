/** Short messages for the user (errors stay longer: they carry a reason to read). */
export function toast(host: HTMLElement, message: string, level: 'info' | 'warn' | 'error' = 'info'): void {
  const el = document.createElement('div');
  el.className = 'toast';
  el.dataset.level = level;
  el.setAttribute('role', level === 'error' ? 'alert' : 'status');
  el.textContent = message;
  host.appendChild(el);
  while (host.children.length > 4) host.firstElementChild?.remove();
  setTimeout(() => el.remove(), level === 'error' ? 9000 : 4000);
}
