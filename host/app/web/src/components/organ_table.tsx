// A scan's organs as a table: each leaf's and stem's traits with ± one SD where the job's
// bootstrap (or the rig's repeats) gave one. A leaf whose length spreads by more than a tenth of
// itself is marked: the segmentation moved it between draws, so its numbers are suspect.
import { get, type ScanOrgans } from '../api';
import { useApi } from '../hooks';
import { num } from '../format';

// The traits shown, in the units a grower reads: [key, heading, factor from the SI unit].
const COLUMNS: [string, string, number][] = [
  ['rank', 'rank', 1],
  ['length_m', 'length (mm)', 1000],
  ['width_m', 'width (mm)', 1000],
  ['mesh_area_m2', 'area (cm²)', 1e4],
  ['angle_deg', 'angle (°)', 1],
  ['insertion_height_m', 'insertion (mm)', 1000],
  ['azimuth_deg', 'azimuth (°)', 1],
  ['height_m', 'height (mm)', 1000],
  ['base_diameter_m', 'base Ø (mm)', 1000],
];

const UNSTABLE_SPREAD = 0.1;

type Organ = ScanOrgans['organs'][number];

function Cell({ organ, trait, factor }: { organ: Organ; trait: string; factor: number }) {
  const v = organ.traits[trait];
  if (v === undefined) return <td />;
  const sd = organ.uncertainty?.[trait];
  return (
    <td data-trait={trait}>
      {trait === 'rank' ? String(v) : num(v * factor)}
      {sd !== undefined && Number.isFinite(sd) && <span class="sd"> ± {num(sd * factor, 2)}</span>}
    </td>
  );
}

function unstable(o: Organ): boolean {
  const sd = o.uncertainty?.length_m;
  const length = o.traits.length_m;
  return sd !== undefined && length > 0 && sd > UNSTABLE_SPREAD * length;
}

export function OrganTable({ scan }: { scan: number }) {
  const reply = useApi(() => get<ScanOrgans>(`/api/scans/${scan}/organs`), [scan]);
  if (reply.error) return <p class="muted">{reply.error}</p>;
  if (!reply.data) return null;
  const organs = [...reply.data.organs].sort((a, b) => a.organ.localeCompare(b.organ) || (a.traits.rank ?? 0) - (b.traits.rank ?? 0) || a.instance - b.instance);
  const shown = COLUMNS.filter(([key]) => organs.some((o) => o.traits[key] !== undefined));
  const sources = [...new Set(organs.flatMap((o) => Object.values(o.uncertainty_source ?? {})))];
  const flagged = organs.filter(unstable).length;
  return (
    <div class="organs" data-testid="organs">
      <h4>Scan {scan} organs</h4>
      <table>
        <thead>
          <tr>
            <th>organ</th>
            <th>instance</th>
            {shown.map(([, heading]) => (
              <th>{heading}</th>
            ))}
          </tr>
        </thead>
        <tbody>
          {organs.map((o) => (
            <tr data-organ={o.organ} data-instance={o.instance} class={unstable(o) ? 'suspect' : ''}>
              <td>{o.organ}</td>
              <td>{o.instance}</td>
              {shown.map(([key, , factor]) => (
                <Cell organ={o} trait={key} factor={factor} />
              ))}
            </tr>
          ))}
        </tbody>
      </table>
      <p class="muted">
        {sources.length
          ? `± one SD (${sources.map((s) => (s === 'bootstrap' ? "the job's bootstrap of its cloud" : "the rig's repeatability")).join(', ')})`
          : 'no uncertainty stored for these organs'}
        {flagged > 0 && `; ${flagged} marked: the length moved by over ${UNSTABLE_SPREAD * 100} % between draws, so the segmentation of that leaf is unstable`}
      </p>
    </div>
  );
}
