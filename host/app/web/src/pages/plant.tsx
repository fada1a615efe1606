// One plant: its scans by date with a frame of each, the 3D view of one scan or two side by
// side, every trait as a time series (by date, days after sowing or thermal time) with its
// uncertainty where the rig's repeatability gives one, and each scan's quality figures and its
// organs' traits with their SD.
import { useEffect, useMemo, useRef, useState } from 'preact/hooks';
import { ApiError, get, imageUrl, type Growth, type Plant, type Scan, type TraitRow } from '../api';
import { useApi } from '../hooks';
import { Chart, type Line } from '../components/chart';
import { CloudView, type Colouring } from '../components/cloud_view';
import { OrganTable } from '../components/organ_table';
import { day, num } from '../format';

function Thumbnail({ scan }: { scan: Scan }) {
  const [src, setSrc] = useState('');
  useEffect(() => {
    let url = '';
    get<{ frames: { name: string }[] }>(`/api/scans/${scan.id}/frames`)
      .then((f) => (f.frames.length ? imageUrl(`/api/scans/${scan.id}/frames/${encodeURIComponent(f.frames[0].name)}?width=160`) : ''))
      .then((u) => setSrc((url = u)))
      .catch(() => setSrc(''));
    return () => url && URL.revokeObjectURL(url);
  }, [scan.id]);
  return src ? <img class="thumb" src={src} alt={`scan ${scan.id}, first frame`} /> : <div class="thumb empty">no frame</div>;
}

// Every frame of a scan as a thumbnail strip, each loaded as it scrolls into view; a click opens
// the frame whole.
function Frames({ scan }: { scan: number }) {
  const frames = useApi(() => get<{ frames: { name: string; angle_deg?: number }[] }>(`/api/scans/${scan}/frames`), [scan]);
  return (
    <div class="frames" data-testid="frames">
      {(frames.data?.frames ?? []).map((f) => (
        <FrameThumb scan={scan} name={f.name} angle={f.angle_deg} />
      ))}
      {frames.error && <p class="muted">{frames.error}</p>}
    </div>
  );
}

function FrameThumb({ scan, name, angle }: { scan: number; name: string; angle?: number }) {
  const [src, setSrc] = useState('');
  const box = useRef<HTMLButtonElement>(null);
  useEffect(() => {
    let url = '';
    const seen = new IntersectionObserver(([e]) => {
      if (!e.isIntersecting || url) return;
      url = 'loading';
      imageUrl(`/api/scans/${scan}/frames/${encodeURIComponent(name)}?width=120`).then((u) => setSrc((url = u)), () => setSrc(''));
    });
    if (box.current) seen.observe(box.current);
    return () => {
      seen.disconnect();
      if (url.startsWith('blob:')) URL.revokeObjectURL(url);
    };
  }, [scan, name]);
  const open = async () => window.open(await imageUrl(`/api/scans/${scan}/frames/${encodeURIComponent(name)}`), '_blank');
  return (
    <button ref={box} class="frame" onClick={open} title={`${name}: open the whole frame`}>
      {src ? <img src={src} alt={name} /> : <span class="thumb-space" />}
      <small>{angle !== undefined ? `${num(angle, 3)}°` : name}</small>
    </button>
  );
}

function Quality({ id }: { id: number }) {
  const scan = useApi(() => get<Scan>(`/api/scans/${id}`), [id]);
  const q = scan.data?.quality as Record<string, unknown> | null | undefined;
  if (!q) return <p class="muted">scan {id}: no reconstruction yet</p>;
  const rows: [string, unknown][] = [
    ['frames registered', `${q.images_registered} of ${q.images_total}`],
    ['reference disagreement', typeof q.reference_disagreement === 'number' ? `${num(q.reference_disagreement * 100, 2)} %` : '—'],
    ['reprojection error', `${num(q.reprojection_error_px)} px`],
    ['silhouette coverage', typeof q.silhouette_coverage === 'number' ? `${num(q.silhouette_coverage * 100, 3)} %` : '—'],
  ];
  return (
    <div class={q.suspect ? 'quality suspect' : 'quality'} data-testid="quality">
      <h4>Scan {id} quality {q.suspect ? '(suspect)' : ''}</h4>
      {typeof q.suspect_reason === 'string' && q.suspect_reason && <p class="error">{q.suspect_reason}</p>}
      <dl>
        {rows.map(([k, v]) => (
          <>
            <dt>{k}</dt>
            <dd>{String(v)}</dd>
          </>
        ))}
      </dl>
    </div>
  );
}

type Axis = 'date' | 'days' | 'gdd';

function TraitChart({ plant, rows, trait }: { plant: string; rows: TraitRow[]; trait: string }) {
  const [axis, setAxis] = useState<Axis>('date');
  const [growth, setGrowth] = useState<Growth | null>(null);
  const [note, setNote] = useState('');
  const [sem, setSem] = useState<number | undefined>();
  useEffect(() => {
    setSem(undefined);
    get<Record<string, { sem?: number }>>(`/api/repeatability?trait=${encodeURIComponent(trait)}`)
      .then((r) => setSem(r[trait]?.sem))
      .catch(() => setSem(undefined));
  }, [trait]);
  useEffect(() => {
    setGrowth(null);
    setNote('');
    if (axis === 'date') return;
    get<Growth>(`/api/growth?trait=${encodeURIComponent(trait)}&plant=${encodeURIComponent(plant)}&x=${axis}`)
      .then((g) => (setGrowth(g), setNote([g.error, ...(g.notes ?? [])].filter(Boolean).join('; '))))
      .catch((e) => setNote(e instanceof ApiError ? e.message : String(e)));
  }, [plant, trait, axis]);
  const own = rows.filter((r) => r.trait === trait).sort((a, b) => a.date_utc.localeCompare(b.date_utc));
  const line: Line =
    axis === 'date'
      ? { label: trait, x: own.map((r) => Date.parse(r.date_utc) / 1000), y: own.map((r) => r.value) }
      : { label: trait, x: (growth?.points ?? []).map((p) => p.x), y: (growth?.points ?? []).map((p) => p.y) };
  // The band: each value's own stored uncertainty (the rig's repeatability where it has repeats,
  // else the job's bootstrap of that scan's cloud), else the rig's standard error of measurement.
  // A growth point is its scan's stored value, so it finds its uncertainty by that value.
  const own_sd = new Map(own.filter((r) => r.uncertainty != null && Number.isFinite(r.uncertainty)).map((r) => [r.value, r.uncertainty as number]));
  const sources = [...new Set(own.map((r) => r.uncertainty_source).filter(Boolean))];
  const spread = line.y.map((y) => own_sd.get(y) ?? sem ?? NaN);
  if (spread.some((v) => Number.isFinite(v))) line.spread = spread.map((v) => (Number.isFinite(v) ? v : 0));
  const unit = own[0]?.unit ?? '';
  const lines = useMemo(() => [line], [JSON.stringify(line)]);
  return (
    <div>
      <div class="toolbar">
        <h4>{trait}</h4>
        <label>
          x{' '}
          <select value={axis} onChange={(e) => setAxis(e.currentTarget.value as Axis)} aria-label="x axis">
            <option value="date">date</option>
            <option value="days">days after sowing</option>
            <option value="gdd">thermal time (°C d)</option>
          </select>
        </label>
      </div>
      <Chart lines={lines} xLabel={axis === 'date' ? 'date' : axis === 'days' ? 'days after sowing' : '°C d since sowing'} yLabel={unit ? `${trait} (${unit})` : trait} time={axis === 'date'} />
      <p class="muted">
        {own_sd.size > 0
          ? `band: ± each value's own uncertainty (one SD; ${sources.map((s) => (s === 'bootstrap' ? 'the job\'s bootstrap of its cloud' : 'the rig\'s repeatability')).join(', ')})`
          : sem !== undefined
            ? `band: ± the rig's standard error of measurement, ${num(sem)} ${unit} (from repeated scans)`
            : 'no uncertainty yet: scan plants several times on one day to measure the rig\'s repeatability'}
        {note && ` — ${note}`}
      </p>
    </div>
  );
}

export function PlantPage({ id }: { id: string }) {
  const plants = useApi(() => get<Plant[]>('/api/plants'), []);
  const scans = useApi(() => get<Scan[]>(`/api/scans?plant=${encodeURIComponent(id)}`), [id], 10000);
  const traits = useApi(() => get<TraitRow[]>(`/api/traits?plant=${encodeURIComponent(id)}`), [id], 10000);
  const [shown, setShown] = useState<number[]>([]);
  const [colouring, setColouring] = useState<Colouring>('rgb');
  const [maxPoints, setMaxPoints] = useState(200000);
  const [trait, setTrait] = useState('');
  const plant = plants.data?.find((p) => p.id === id);
  const stored = (scans.data ?? []).filter((s) => s.state === 'stored').sort((a, b) => a.created_utc.localeCompare(b.created_utc));
  const names = [...new Set((traits.data ?? []).map((r) => r.trait))].sort();
  const chosen = trait || names[0] || '';
  const toggle = (scan: number) => setShown((s) => (s.includes(scan) ? s.filter((x) => x !== scan) : [...s.slice(-1), scan]));
  if (plants.data && !plant) return <p class="error">no plant {id} is registered</p>;
  return (
    <div>
      <h2>
        {id} {plant && <span class="muted">{[plant.species, plant.genotype, plant.treatment, plant.group, plant.sowing_date && `sown ${plant.sowing_date}`].filter(Boolean).join(' · ')}</span>}
      </h2>
      <section class="card wide">
        <h3>Scans</h3>
        <div class="scans" data-testid="scans">
          {stored.map((s) => (
            <button class={shown.includes(s.id) ? 'scan selected' : 'scan'} onClick={() => toggle(s.id)} title="show in 3D (two side by side)">
              <Thumbnail scan={s} />
              <span>
                {day(s.created_utc)} · {s.stage} · scan {s.id}
              </span>
            </button>
          ))}
          {stored.length === 0 && <p class="muted">no stored scan yet</p>}
        </div>
      </section>
      {shown.length > 0 && (
        <section class="card wide">
          <div class="toolbar">
            <h3>3D</h3>
            <label>
              colour by{' '}
              <select value={colouring} onChange={(e) => setColouring(e.currentTarget.value as Colouring)} aria-label="colour by">
                <option value="rgb">RGB</option>
                <option value="height">height</option>
                <option value="organ">organ</option>
              </select>
            </label>
            <label>
              points{' '}
              <select value={maxPoints} onChange={(e) => setMaxPoints(Number(e.currentTarget.value))} aria-label="points">
                <option value={50000}>50,000</option>
                <option value={200000}>200,000</option>
                <option value={1000000}>1,000,000</option>
                <option value={5000000}>all (up to 5 million)</option>
              </select>
            </label>
          </div>
          <div class="side-by-side">
            {shown.map((s) => (
              <div>
                <CloudView scan={s} colouring={colouring} maxPoints={maxPoints} />
                <Quality id={s} />
                <OrganTable scan={s} />
                <Frames scan={s} />
              </div>
            ))}
          </div>
        </section>
      )}
      <section class="card wide">
        <div class="toolbar">
          <h3>Traits</h3>
          <select value={chosen} onChange={(e) => setTrait(e.currentTarget.value)} aria-label="trait">
            {names.map((n) => (
              <option value={n}>{n}</option>
            ))}
          </select>
        </div>
        {chosen ? <TraitChart plant={id} rows={traits.data ?? []} trait={chosen} /> : <p class="muted">no traits measured yet</p>}
      </section>
    </div>
  );
}
