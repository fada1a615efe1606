// Genotypes and groups side by side: one trait's mean and spread (+- one standard deviation of
// the plants) per genotype over days after sowing, the latest value of each plant, and the shown
// numbers as CSV.
import { useMemo, useState } from 'preact/hooks';
import { get, type Plant, type TraitRow } from '../api';
import { useApi } from '../hooks';
import { Chart, type Line } from '../components/chart';
import { csv, day, download, num } from '../format';
import { link } from '../router';

interface Point {
  group: string;
  x: number;
  mean: number;
  sd: number;
  n: number;
}

const DAY_MS = 86400e3;

// Days after sowing, by whole days, where the registry has a sowing date.
function daysAfterSowing(row: TraitRow, plant?: Plant): number | undefined {
  if (!plant?.sowing_date) return undefined;
  const d = (Date.parse(row.date_utc) - Date.parse(plant.sowing_date + 'T00:00:00Z')) / DAY_MS;
  return Number.isFinite(d) ? Math.round(d) : undefined;
}

function summarise(rows: TraitRow[], plants: Map<string, Plant>, by: 'genotype' | 'group'): Point[] {
  const cells = new Map<string, { group: string; x: number; values: number[] }>();
  for (const r of rows) {
    const p = plants.get(r.plant);
    const x = daysAfterSowing(r, p);
    if (x === undefined) continue;
    const group = (by === 'genotype' ? r.genotype : p?.group) || '(none)';
    const key = `${group}\u0000${x}`;
    if (!cells.has(key)) cells.set(key, { group, x, values: [] });
    cells.get(key)!.values.push(r.value);
  }
  return [...cells.values()].map(({ group, x, values }) => {
    const mean = values.reduce((a, b) => a + b, 0) / values.length;
    const sd = values.length > 1 ? Math.sqrt(values.reduce((a, v) => a + (v - mean) ** 2, 0) / (values.length - 1)) : 0;
    return { group, x, mean, sd, n: values.length };
  });
}

export function GenotypesPage() {
  const traits = useApi(() => get<TraitRow[]>('/api/traits'), []);
  const plants = useApi(() => get<Plant[]>('/api/plants'), []);
  const [trait, setTrait] = useState('');
  const [by, setBy] = useState<'genotype' | 'group'>('genotype');
  const [hidden, setHidden] = useState<string[]>([]);
  const names = [...new Set((traits.data ?? []).map((r) => r.trait))].sort();
  const chosen = trait || names[0] || '';
  const registry = useMemo(() => new Map((plants.data ?? []).map((p) => [p.id, p])), [plants.data]);
  const rows = (traits.data ?? []).filter((r) => r.trait === chosen);
  const points = useMemo(() => summarise(rows, registry, by), [traits.data, registry, chosen, by]);
  const groups = [...new Set(points.map((p) => p.group))].sort();
  const lines: Line[] = useMemo(
    () =>
      groups
        .filter((g) => !hidden.includes(g))
        .map((g) => {
          const own = points.filter((p) => p.group === g).sort((a, b) => a.x - b.x);
          return { label: g, x: own.map((p) => p.x), y: own.map((p) => p.mean), spread: own.map((p) => p.sd) };
        }),
    [points, hidden.join()],
  );
  const latest = new Map<string, TraitRow>();
  for (const r of rows) if (r.date_utc > (latest.get(r.plant)?.date_utc ?? '')) latest.set(r.plant, r);
  const unit = rows[0]?.unit ?? '';
  const exportShown = () =>
    download(
      `${chosen}-by-${by}.csv`,
      csv([[by, 'days_after_sowing', `${chosen}_mean`, `${chosen}_sd`, 'plants'], ...points.filter((p) => !hidden.includes(p.group)).sort((a, b) => a.group.localeCompare(b.group) || a.x - b.x).map((p) => [p.group, p.x, p.mean, p.sd, p.n])]),
    );
  return (
    <div>
      <div class="toolbar">
        <select value={chosen} onChange={(e) => setTrait(e.currentTarget.value)} aria-label="trait">
          {names.map((n) => (
            <option value={n}>{n}</option>
          ))}
        </select>
        <select value={by} onChange={(e) => setBy(e.currentTarget.value as 'genotype' | 'group')} aria-label="compare by">
          <option value="genotype">by genotype</option>
          <option value="group">by group</option>
        </select>
        <button onClick={exportShown} disabled={points.length === 0}>
          Export CSV
        </button>
      </div>
      <div class="toolbar">
        {groups.map((g) => (
          <label>
            <input type="checkbox" checked={!hidden.includes(g)} onChange={() => setHidden(hidden.includes(g) ? hidden.filter((h) => h !== g) : [...hidden, g])} /> {g}
          </label>
        ))}
      </div>
      {traits.error && <p class="error">{traits.error}</p>}
      {chosen && <Chart lines={lines} xLabel="days after sowing" yLabel={unit ? `${chosen} (${unit})` : chosen} time={false} />}
      <p class="muted">lines: the mean of each {by}'s plants on each day after sowing; band: ± one standard deviation. Plants without a sowing date are left out.</p>
      <table data-testid="latest">
        <thead>
          <tr>
            <th>plant</th>
            <th>genotype</th>
            <th>group</th>
            <th>date</th>
            <th>{chosen}</th>
          </tr>
        </thead>
        <tbody>
          {[...latest.values()]
            .sort((a, b) => a.genotype.localeCompare(b.genotype) || a.plant.localeCompare(b.plant))
            .map((r) => (
              <tr>
                <td>
                  <a href={link('plant', r.plant)}>{r.plant}</a>
                </td>
                <td>{r.genotype}</td>
                <td>{registry.get(r.plant)?.group}</td>
                <td>{day(r.date_utc)}</td>
                <td>
                  {num(r.value, 4)} {r.unit}
                </td>
              </tr>
            ))}
        </tbody>
      </table>
    </div>
  );
}
