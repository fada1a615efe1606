// The plant registry: search, sort, add, edit, import a CSV, and scan a plant now.
import { useMemo, useState } from 'preact/hooks';
import { get, send, type Plant, type Scan, type Schedule } from '../api';
import { useApi } from '../hooks';
import { link } from '../router';
import { day } from '../format';
import { localText, nextSlot } from '../schedule_time';

const FIELDS: [keyof Plant, string][] = [
  ['id', 'id'],
  ['barcode', 'barcode'],
  ['genotype', 'genotype'],
  ['treatment', 'treatment'],
  ['pot', 'pot'],
  ['sowing_date', 'sown (YYYY-MM-DD)'],
  ['stage', 'stage'],
  ['group', 'group'],
  ['species', "species (empty: the rig's)"],
];

const EMPTY: Plant = { id: '', barcode: '', genotype: '', treatment: '', pot: '', sowing_date: '', stage: '', group: '', species: '' };

function PlantForm({ plant, onSaved, onCancel }: { plant: Plant | null; onSaved: () => void; onCancel: () => void }) {
  const [p, setP] = useState<Plant>(plant ?? EMPTY);
  const [error, setError] = useState('');
  const editing = plant !== null;
  const save = async (e: Event) => {
    e.preventDefault();
    try {
      if (editing) {
        const { id, ...fields } = p;
        await send('PATCH', `/api/plants/${encodeURIComponent(id)}`, fields);
      } else {
        await send('POST', '/api/plants', p);
      }
      onSaved();
    } catch (err) {
      setError((err as Error).message);
    }
  };
  return (
    <form class="card form" onSubmit={save} data-testid="plant-form">
      <h3>{editing ? `Edit ${p.id}` : 'Register a plant'}</h3>
      {FIELDS.map(([key, label]) => (
        <label>
          {label}
          <input
            name={key}
            value={p[key]}
            disabled={editing && key === 'id'}
            onInput={(e) => setP({ ...p, [key]: e.currentTarget.value })}
          />
        </label>
      ))}
      <div class="actions">
        <button type="submit">{editing ? 'Save' : 'Register'}</button>
        <button type="button" onClick={onCancel}>
          Cancel
        </button>
      </div>
      {error && <p class="error" role="alert">{error}</p>}
    </form>
  );
}

function CsvImport({ onDone }: { onDone: () => void }) {
  const [text, setText] = useState('');
  const [result, setResult] = useState('');
  const [error, setError] = useState('');
  const submit = async () => {
    setError('');
    try {
      const r = await send<{ imported: number }>('POST', '/api/plants/import', text, 'text/csv');
      setResult(`imported ${r.imported} plants`);
      onDone();
    } catch (err) {
      setError((err as Error).message);
    }
  };
  const pick = async (e: Event) => {
    const file = (e.currentTarget as HTMLInputElement).files?.[0];
    if (file) setText(await file.text());
  };
  return (
    <section class="card form" data-testid="csv-import">
      <h3>Import plants from CSV</h3>
      <p class="muted">header: id,barcode,genotype,treatment,pot,sowing_date,stage,group,species (any order; id required). All rows or none.</p>
      <input type="file" accept=".csv,text/csv" onChange={pick} />
      <textarea rows={6} value={text} onInput={(e) => setText(e.currentTarget.value)} placeholder="id,genotype,sowing_date" />
      <button onClick={submit} disabled={!text}>
        Import
      </button>
      {result && <p>{result}</p>}
      {error && <p class="error" role="alert">{error}</p>}
    </section>
  );
}

export function PlantsPage() {
  const plants = useApi(() => get<Plant[]>('/api/plants'), []);
  const scans = useApi(() => get<Scan[]>('/api/scans'), [], 10000);
  const schedules = useApi(() => get<Schedule[]>('/api/schedules'), []);
  const [search, setSearch] = useState('');
  const [sort, setSort] = useState<{ key: string; up: boolean }>({ key: 'id', up: true });
  const [form, setForm] = useState<Plant | null | undefined>(undefined);  // undefined: closed; null: new
  const [importing, setImporting] = useState(false);
  const [note, setNote] = useState('');

  const rows = useMemo(() => {
    const last = new Map<string, string>();
    for (const s of scans.data ?? []) if (s.state === 'stored' && s.created_utc > (last.get(s.plant) ?? '')) last.set(s.plant, s.created_utc);
    const q = search.toLowerCase();
    const list = (plants.data ?? [])
      .map((p) => ({ ...p, last_scan: day(last.get(p.id) ?? ''), next_scan: localText(nextSlot(p, schedules.data ?? [])) }))
      .filter((p) => !q || Object.values(p).some((v) => String(v).toLowerCase().includes(q)));
    const key = sort.key as keyof (typeof list)[number];
    return list.sort((a, b) => String(a[key]).localeCompare(String(b[key]), undefined, { numeric: true }) * (sort.up ? 1 : -1));
  }, [plants.data, scans.data, schedules.data, search, sort]);

  const scanNow = async (id: string) => {
    try {
      const r = await send<{ id: number }>('POST', '/api/scans', { plant: id });
      setNote(`scan ${r.id} of ${id} queued: see the Rig page for its progress`);
    } catch (e) {
      setNote((e as Error).message);
    }
  };
  const columns = ['id', 'barcode', 'genotype', 'treatment', 'group', 'stage', 'last_scan', 'next_scan'];
  return (
    <div>
      <div class="toolbar">
        <input type="search" placeholder="search plants" value={search} onInput={(e) => setSearch(e.currentTarget.value)} aria-label="search plants" />
        <button onClick={() => setForm(null)}>Add plant</button>
        <button onClick={() => setImporting(!importing)}>Import CSV</button>
      </div>
      {form !== undefined && (
        <PlantForm plant={form} onCancel={() => setForm(undefined)} onSaved={() => (setForm(undefined), plants.reload())} />
      )}
      {importing && <CsvImport onDone={plants.reload} />}
      {note && <p class="note" data-testid="note">{note}</p>}
      {plants.error && <p class="error">{plants.error}</p>}
      <table data-testid="plants">
        <thead>
          <tr>
            {columns.map((c) => (
              <th onClick={() => setSort({ key: c, up: sort.key === c ? !sort.up : true })} class="sortable">
                {c.replace('_', ' ')} {sort.key === c ? (sort.up ? '▲' : '▼') : ''}
              </th>
            ))}
            <th />
          </tr>
        </thead>
        <tbody>
          {rows.map((p) => (
            <tr data-plant={p.id}>
              <td>
                <a href={link('plant', p.id)}>{p.id}</a>
              </td>
              <td>{p.barcode}</td>
              <td>{p.genotype}</td>
              <td>{p.treatment}</td>
              <td>{p.group}</td>
              <td>{p.stage}</td>
              <td>{p.last_scan}</td>
              <td>{p.next_scan}</td>
              <td class="actions">
                <button onClick={() => setForm(p)}>Edit</button>
                <button onClick={() => scanNow(p.id)}>Scan now</button>
              </td>
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}
