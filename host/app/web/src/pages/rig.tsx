// The rig: controller and camera (faults named, with what to do and the buttons to do it),
// the air temperature, the scan in progress live from phenorigd's events, and the job queue.
import { useEffect, useState } from 'preact/hooks';
import { followEvents, get, send, type Job } from '../api';
import { useApi } from '../hooks';
import { num, when } from '../format';

interface Controller {
  reachable: boolean;
  error?: string;
  state?: string;
  fault?: string;
  fault_action?: string;
  homed?: boolean;
  angle_deg?: number;
  speed_rpm?: number;
  firmware?: string;
  url?: string;
}

interface RigState {
  name: string;
  controller?: Controller;
  camera?: { present: boolean | null; driver?: string; id?: string; vendor?: string; model?: string; serial?: string; error?: string };
  busy?: string;
  scan: null | { id: number; plant?: string; state: string; stage?: string; frames?: number; planned?: number; angle_deg?: number };
}

interface Status {
  climate: null | { time_utc: string; status: string; temperature_c?: number; humidity_pct?: number };
  current_job: string | null;
  warnings: string[];
  waiting_scans: { id: number; plant: string; reason: string }[];
  missed_scans: { id: number; plant: string; reason: string }[];
}

// What the event stream says of the scan and its reconstruction, latest first.
interface Live {
  scan?: number;
  state?: string;
  stage?: string;
  frames?: number;
  planned?: number;
  angle_deg?: number;
  reason?: string;
  job?: number;
  job_stage?: string;
  job_fraction?: number;
  job_state?: string;
}

function ControllerCard({ c, busy, onAction }: { c?: Controller; busy?: string; onAction: (path: string) => void }) {
  if (!c) return <section class="card">Controller: …</section>;
  const fault = c.fault ?? '';
  return (
    <section class="card" data-testid="controller">
      <h3>Turntable controller</h3>
      {!c.reachable && <p class="error">unreachable: {c.error}</p>}
      {c.reachable && (
        <dl>
          <dt>state</dt>
          <dd data-testid="controller-state">{c.state}</dd>
          {c.angle_deg !== undefined && (
            <>
              <dt>angle</dt>
              <dd>{num(c.angle_deg, 4)}°</dd>
            </>
          )}
          {c.homed !== undefined && (
            <>
              <dt>homed</dt>
              <dd>{c.homed ? 'yes' : 'no'}</dd>
            </>
          )}
          {c.firmware && (
            <>
              <dt>firmware</dt>
              <dd>{c.firmware}</dd>
            </>
          )}
        </dl>
      )}
      {fault && (
        <p class="fault" role="alert">
          Fault: <strong>{fault}</strong> — {c.fault_action}
        </p>
      )}
      {busy && <p class="muted">{busy}</p>}
      <div class="actions">
        <button onClick={() => onAction('/api/rig/home')} disabled={!!busy}>
          Home table
        </button>
        {fault && (
          <button onClick={() => onAction('/api/rig/clear-fault')} disabled={!!busy}>
            Clear fault
          </button>
        )}
      </div>
    </section>
  );
}

function ScanProgress({ live, current, onCancel }: { live: Live; current: RigState['scan']; onCancel: (scan: number) => void }) {
  const scan = current?.id ?? live.scan;
  if (!scan) return <section class="card">No scan is running.</section>;
  const frames = current?.frames ?? live.frames ?? 0;
  const planned = current?.planned ?? live.planned ?? 0;
  const state = live.scan === scan && live.state ? live.state : current?.state;
  return (
    <section class="card" data-testid="scan-progress">
      <h3>
        Scan {scan} {current?.plant && <>of {current.plant}</>}
      </h3>
      <p>
        <span data-testid="scan-state">{state}</span>
        {live.stage && <> ({live.stage})</>}
        {live.reason && <> — {live.reason}</>}
      </p>
      {planned > 0 && (
        <>
          <progress max={planned} value={frames} />
          <p>
            {frames} of {planned} frames, table at {num(current?.angle_deg ?? live.angle_deg, 4)}°
          </p>
        </>
      )}
      {current?.id === scan && (
        <div class="actions">
          <button onClick={() => onCancel(scan)}>Cancel scan</button>
        </div>
      )}
      {live.job && (
        <p data-testid="job-progress">
          Job {live.job}: {live.job_state ?? 'running'}
          {live.job_stage && (
            <>
              {' '}
              — {live.job_stage} {num((live.job_fraction ?? 0) * 100, 3)} %
            </>
          )}
        </p>
      )}
    </section>
  );
}

export function RigPage() {
  const rig = useApi(() => get<RigState>('/api/rig'), [], 3000);
  const status = useApi(() => get<Status>('/api/status'), [], 3000);
  const jobs = useApi(() => get<Job[]>('/api/jobs'), [], 5000);
  const [live, setLive] = useState<Live>({});
  const [message, setMessage] = useState('');

  useEffect(() => {
    const stop = new AbortController();
    followEvents((e) => {
      setLive((l) => {
        if (e.event === 'scan') return { ...l, scan: e.scan as number, state: e.state as string, reason: (e.reason as string) || '' };
        if (e.event === 'progress')
          return { ...l, scan: e.scan as number, stage: e.stage as string, frames: e.frames as number, planned: e.planned as number, angle_deg: e.angle_deg as number };
        if (e.event === 'job_progress') return { ...l, job: e.job as number, job_stage: e.stage as string, job_fraction: e.fraction as number };
        if (e.event === 'job')
          return { ...l, job: e.job as number, job_state: 'ok' in e ? (e.ok ? 'done' : `failed: ${e.error}`) : (e.state as string) };
        return l;
      });
      if (e.event === 'job' || e.event === 'scan') jobs.reload();
    }, stop.signal);
    return () => stop.abort();
  }, []);

  const act = async (path: string) => {
    setMessage(path.endsWith('home') ? 'homing…' : path.endsWith('cancel') ? 'cancelling…' : 'clearing…');
    try {
      await send('POST', path, {});
      setMessage(path.endsWith('cancel') ? 'the table is stopping; the frames taken are kept' : 'done');
    } catch (e) {
      setMessage((e as Error).message);
    }
    rig.reload();
  };

  const s = status.data;
  return (
    <div class="grid">
      <ControllerCard c={rig.data?.controller} busy={rig.data?.busy} onAction={act} />
      <section class="card" data-testid="camera">
        <h3>Camera</h3>
        {rig.data?.camera?.present === true && (
          <p>
            {rig.data.camera.vendor} {rig.data.camera.model}, serial {rig.data.camera.serial} ({rig.data.camera.driver}
            {rig.data.camera.id ? ` ${rig.data.camera.id}` : ''})
          </p>
        )}
        {rig.data?.camera?.present === false && <p class="error">absent: {rig.data.camera.error}</p>}
        <h3>Air</h3>
        {s?.climate ? (
          <p data-testid="climate">
            {s.climate.temperature_c !== undefined ? `${num(s.climate.temperature_c, 3)} °C` : s.climate.status}
            {s.climate.humidity_pct !== undefined && `, ${num(s.climate.humidity_pct, 3)} % RH`} at {when(s.climate.time_utc)}
          </p>
        ) : (
          <p class="muted">no sample yet</p>
        )}
      </section>
      <ScanProgress live={live} current={rig.data?.scan ?? null} onCancel={(scan) => act(`/api/scans/${scan}/cancel`)} />
      {message && <p class="note">{message}</p>}
      {(rig.error || status.error) && <p class="error">{rig.error || status.error}</p>}
      {s && s.warnings?.length > 0 && (
        <section class="card warn">
          <h3>Warnings</h3>
          <ul>{s.warnings.map((w) => <li>{w}</li>)}</ul>
        </section>
      )}
      {s && (s.waiting_scans?.length > 0 || s.missed_scans?.length > 0) && (
        <section class="card">
          <h3>Waiting for their plant</h3>
          <ul>
            {s.waiting_scans.map((w) => (
              <li>
                scan {w.id}: {w.plant} {w.reason}
              </li>
            ))}
            {s.missed_scans.map((w) => (
              <li class="missed">
                missed: scan {w.id}, {w.plant} {w.reason}
              </li>
            ))}
          </ul>
        </section>
      )}
      <section class="card wide">
        <h3>Jobs</h3>
        <table>
          <thead>
            <tr>
              <th>job</th>
              <th>scan</th>
              <th>kind</th>
              <th>state</th>
              <th>backend</th>
              <th>attempts</th>
              <th>reason</th>
            </tr>
          </thead>
          <tbody>
            {(jobs.data ?? [])
              .slice(-20)
              .reverse()
              .map((j) => (
                <tr>
                  <td>{j.id}</td>
                  <td>{j.scan}</td>
                  <td>{j.kind}</td>
                  <td class={j.state}>{j.state}</td>
                  <td>
                    {j.backend} {j.backend_id}
                  </td>
                  <td>{j.attempts}</td>
                  <td>{j.error || j.reason}</td>
                </tr>
              ))}
          </tbody>
        </table>
      </section>
    </div>
  );
}
