/** Test helper: the TUM grammar evo reads, as a checker (shared by the CLI and app export tests). */
/**
 * evo's TUM reader (file_interface.read_tum_trajectory_file): lines starting with '#' are
 * skipped, every other line is split on single spaces (csv, delimiter ' ') into exactly 8
 * fields that numpy's float() accepts: no blank lines, no double or trailing spaces.
 */
export function evoAccepts(text: string): { ok: true; rows: number[][] } | { ok: false; why: string } {
  const float = /^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$|^[+-]?(inf|nan)$/i;
  const rows: number[][] = [];
  const lines = text.split('\n');
  if (lines[lines.length - 1] === '') lines.pop(); // the final newline ends the last row
  for (const [i, line] of lines.entries()) {
    if (line.startsWith('#')) continue;
    const fields = line.split(' ');
    if (fields.length !== 8) return { ok: false, why: `line ${i + 1}: ${fields.length} fields` };
    if (!fields.every((f) => float.test(f))) return { ok: false, why: `line ${i + 1}: not floats: '${line}'` };
    rows.push(fields.map(Number));
  }
  return rows.length > 0 ? { ok: true, rows } : { ok: false, why: 'no rows' };
}
