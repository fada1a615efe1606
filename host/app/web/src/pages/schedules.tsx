// The schedules: the week's slots as a calendar (slots whose plants wait to be placed are due,
// slots that passed without their scans are missed), and adding and removing schedules.
import { useState } from 'preact/hooks';
import { get, send, type Schedule, type Scan } from '../api';
import { useApi } from '../hooks';
import { WEEKDAYS, localText, slotsBetween } from '../schedule_time';

// A scheduled scan's reason names its slot: "scheduled: slot 2027-01-04T08:00:00Z of schedule 'weekly'".
function slotOf(scan: Scan): { name: string; time: number } | undefined {
  const m = /slot (\S+) of schedule '(.*)'/.exec(scan.reason);
  return m ? { name: m[2], time: Date.parse(m[1]) } : undefined;
}

function startOfWeek(d: Date): Date {
  const s = new Date(d);
  s.setHours(0, 0, 0, 0);
  s.setDate(s.getDate() - ((s.getDay() + 6) % 7));  // Monday
  return s;
}

function AddSchedule({ onDone }: { onDone: () => void }) {
  const [name, setName] = useState('');
  const [who, setWho] = useState('');
  const [kind, setKind] = useState<'plants' | 'groups'>('groups');
  const [weekly, setWeekly] = useState('mon');
  const [at, setAt] = useState('09:00');
  const [error, setError] = useState('');
  const submit = async (e: Event) => {
    e.preventDefault();
    try {
      const names = who.split(',').map((s) => s.trim()).filter(Boolean);
      await send('POST', '/api/schedules', { name, weekly, at, [kind]: names });
      onDone();
    } catch (err) {
      setError((err as Error).message);
    }
  };
  return (
    <form class="card form" onSubmit={submit} data-testid="schedule-form">
      <h3>Add a weekly schedule</h3>
      <label>
        name <input value={name} onInput={(e) => setName(e.currentTarget.value)} />
      </label>
      <label>
        for{' '}
        <select value={kind} onChange={(e) => setKind(e.currentTarget.value as 'plants' | 'groups')}>
          <option value="groups">groups</option>
          <option value="plants">plants</option>
        </select>
        <input value={who} placeholder="comma separated" onInput={(e) => setWho(e.currentTarget.value)} />
      </label>
      <label>
        every{' '}
        <select value={weekly} onChange={(e) => setWeekly(e.currentTarget.value)}>
          {WEEKDAYS.map((d) => (
            <option value={d}>{d}</option>
          ))}
        </select>{' '}
        at <input type="time" value={at} onInput={(e) => setAt(e.currentTarget.value)} />
      </label>
      <button type="submit">Add</button>
      {error && <p class="error" role="alert">{error}</p>}
    </form>
  );
}

export function SchedulesPage() {
  const schedules = useApi(() => get<Schedule[]>('/api/schedules'), []);
  const scans = useApi(() => get<Scan[]>('/api/scans'), [], 15000);
  const [week, setWeek] = useState(() => startOfWeek(new Date()));
  const [adding, setAdding] = useState(false);
  const end = new Date(week.getTime() + 7 * 86400e3);
  const now = new Date();
  const waiting = new Map<string, number>();
  const missed = new Map<string, number>();
  for (const s of scans.data ?? []) {
    const slot = slotOf(s);
    if (!slot) continue;
    const key = `${slot.name}@${slot.time}`;
    if (s.state === 'waiting') waiting.set(key, (waiting.get(key) ?? 0) + 1);
    if (s.missed) missed.set(key, (missed.get(key) ?? 0) + 1);
  }
  const days = Array.from({ length: 7 }, (_, i) => new Date(week.getTime() + i * 86400e3));
  const slots = (schedules.data ?? []).flatMap((s) => slotsBetween(s, week, end).map((t) => ({ s, t })));
  const remove = async (id: number) => {
    await send('DELETE', `/api/schedules/${id}`);
    schedules.reload();
  };
  return (
    <div>
      <div class="toolbar">
        <button onClick={() => setWeek(new Date(week.getTime() - 7 * 86400e3))}>◀ week</button>
        <strong>week of {localText(week).slice(0, 10)}</strong>
        <button onClick={() => setWeek(new Date(week.getTime() + 7 * 86400e3))}>week ▶</button>
        <button onClick={() => setAdding(!adding)}>Add schedule</button>
      </div>
      {adding && <AddSchedule onDone={() => (setAdding(false), schedules.reload())} />}
      <div class="calendar" data-testid="calendar">
        {days.map((d) => (
          <div class="day">
            <h4>
              {WEEKDAYS[d.getDay()]} {d.getDate()}
            </h4>
            {slots
              .filter(({ t }) => t.toDateString() === d.toDateString())
              .sort((a, b) => a.t.getTime() - b.t.getTime())
              .map(({ s, t }) => {
                const key = `${s.name}@${t.getTime()}`;
                const state = missed.has(key) ? 'missed' : waiting.has(key) ? 'due' : t > now ? 'planned' : 'past';
                return (
                  <div class={`slot ${state}`} data-state={state}>
                    {localText(t).slice(11)} {s.name || `schedule ${s.id}`} <small>{state}{waiting.get(key) ? `: ${waiting.get(key)} plants to place` : ''}</small>
                  </div>
                );
              })}
          </div>
        ))}
      </div>
      <table>
        <thead>
          <tr>
            <th>id</th>
            <th>name</th>
            <th>when</th>
            <th>plants</th>
            <th>groups</th>
            <th />
          </tr>
        </thead>
        <tbody>
          {(schedules.data ?? []).map((s) => (
            <tr>
              <td>{s.id}</td>
              <td>{s.name}</td>
              <td>{s.weekly ? `every ${s.weekly} at ${s.at}` : `once, ${s.once}`}</td>
              <td>{s.plants.join(', ')}</td>
              <td>{s.groups.join(', ')}</td>
              <td>
                <button onClick={() => remove(s.id)}>Remove</button>
              </td>
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}
