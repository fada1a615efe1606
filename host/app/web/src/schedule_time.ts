// When schedules come due, in the rig's local time (the browser beside the rig keeps the same).
import type { Plant, Schedule } from './api';

export const WEEKDAYS = ['sun', 'mon', 'tue', 'wed', 'thu', 'fri', 'sat'];

// The schedule's slots from `from` (inclusive) to `to` (exclusive).
export function slotsBetween(s: Schedule, from: Date, to: Date): Date[] {
  if (s.once) {
    const t = new Date(s.once);
    return t >= from && t < to ? [t] : [];
  }
  if (!s.weekly || !s.at) return [];
  const [h, m] = s.at.split(':').map(Number);
  const out: Date[] = [];
  const d = new Date(from);
  d.setHours(h, m, 0, 0);
  while (d.getDay() !== WEEKDAYS.indexOf(s.weekly) || d < from) d.setDate(d.getDate() + 1);
  for (; d < to; d.setDate(d.getDate() + 7)) out.push(new Date(d));
  return out;
}

export function schedulesOf(plant: Plant, schedules: Schedule[]): Schedule[] {
  return schedules.filter((s) => s.plants.includes(plant.id) || (plant.group !== '' && s.groups.includes(plant.group)));
}

export function nextSlot(plant: Plant, schedules: Schedule[], now = new Date()): Date | undefined {
  const horizon = new Date(now.getTime() + 366 * 86400e3);
  const all = schedulesOf(plant, schedules).flatMap((s) => slotsBetween(s, now, horizon).slice(0, 1));
  return all.sort((a, b) => a.getTime() - b.getTime())[0];
}

export function localText(d: Date | undefined): string {
  if (!d) return '—';
  const pad = (n: number) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${pad(d.getMonth() + 1)}-${pad(d.getDate())} ${pad(d.getHours())}:${pad(d.getMinutes())}`;
}
