/** The object URL is freed this long after the click [ms]: the browser has taken the bytes by then. */
const REVOKE_AFTER_MS = 1000;

/** Offers bytes or text as a file download (the browser's own save flow). */
export function download(name: string, data: BlobPart, type = 'application/octet-stream'): void {
  const blob = new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), REVOKE_AFTER_MS);
}
