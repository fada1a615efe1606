// How numbers, dates and CSV look on every page.

export function num(v: unknown, digits = 3): string {
  return typeof v === 'number' && Number.isFinite(v) ? v.toPrecision(digits) : '—';
}

export function day(utc: string): string {
  return utc ? utc.slice(0, 10) : '—';
}

export function when(utc: string): string {
  return utc ? utc.replace('T', ' ').replace(/Z$/, ' UTC') : '—';
}

// RFC 4180 quoting, so a genotype with a comma stays one cell.
export function csv(rows: (string | number)[][]): string {
  const cell = (v: string | number) => {
    const s = String(v);
    return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
  };
  return rows.map((r) => r.map(cell).join(',')).join('\n') + '\n';
}

export function download(name: string, text: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: 'text/csv' }));
  a.download = name;
  a.click();
  URL.revokeObjectURL(a.href);
}
