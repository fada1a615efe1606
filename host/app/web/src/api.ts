// phenorigd's API as the dashboard calls it. On loopback phenorigd needs no token; elsewhere it
// asks for one, which the login form keeps in this tab's session storage and sends as a bearer
// header (never in a URL). Events come over fetch, not EventSource, for the same reason.

const TOKEN_KEY = 'phenorig-token';

export class ApiError extends Error {
  constructor(readonly status: number, message: string) {
    super(message);
  }
}

export function token(): string {
  return sessionStorage.getItem(TOKEN_KEY) ?? '';
}

export function setToken(value: string): void {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

// Whoever wants to know that the token was refused (the login form).
let onUnauthorized: () => void = () => {};
export function whenUnauthorized(callback: () => void): void {
  onUnauthorized = callback;
}

function headers(extra?: HeadersInit): Headers {
  const h = new Headers(extra);
  if (token()) h.set('Authorization', `Bearer ${token()}`);
  return h;
}

async function request(path: string, init: RequestInit = {}): Promise<Response> {
  const response = await fetch(path, { ...init, headers: headers(init.headers) });
  if (response.ok) return response;
  let message = `HTTP ${response.status}`;
  try {
    const body = await response.json();
    if (typeof body?.error === 'string') message = body.error;
  } catch {
    // not JSON: keep the status
  }
  if (response.status === 401) onUnauthorized();
  throw new ApiError(response.status, message);
}

export async function get<T>(path: string): Promise<T> {
  return (await request(path)).json() as Promise<T>;
}

export async function getText(path: string): Promise<string> {
  return (await request(path)).text();
}

export async function getBytes(path: string): Promise<{ bytes: ArrayBuffer; headers: Headers }> {
  const response = await request(path);
  return { bytes: await response.arrayBuffer(), headers: response.headers };
}

export async function send<T>(method: string, path: string, body?: unknown, type = 'application/json'): Promise<T> {
  const data = body === undefined ? undefined : type === 'application/json' ? JSON.stringify(body) : String(body);
  return (await request(path, { method, body: data, headers: { 'Content-Type': type } })).json() as Promise<T>;
}

// A frame or thumbnail as an object URL (an <img> cannot send the bearer header).
export async function imageUrl(path: string): Promise<string> {
  const response = await request(path);
  return URL.createObjectURL(await response.blob());
}

// phenorigd's progress events, one JSON object each, for as long as `signal` stays unaborted;
// reconnects after a second when the stream ends.
export async function followEvents(onEvent: (event: Record<string, unknown>) => void, signal: AbortSignal): Promise<void> {
  while (!signal.aborted) {
    try {
      const response = await request('/api/events', { signal });
      const reader = response.body!.pipeThrough(new TextDecoderStream()).getReader();
      let buffer = '';
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buffer += value;
        let end: number;
        while ((end = buffer.indexOf('\n\n')) >= 0) {
          const block = buffer.slice(0, end);
          buffer = buffer.slice(end + 2);
          for (const line of block.split('\n'))
            if (line.startsWith('data: ')) {
              try {
                onEvent(JSON.parse(line.slice(6)));
              } catch {
                // a malformed event is skipped, the stream goes on
              }
            }
        }
      }
    } catch (e) {
      if (signal.aborted || (e instanceof ApiError && e.status === 401)) return;
    }
    await new Promise((r) => setTimeout(r, 1000));
  }
}

// The API's shapes the dashboard reads (host/app/api/openapi.yaml has them all).
export interface Plant {
  id: string;
  barcode: string;
  genotype: string;
  treatment: string;
  pot: string;
  sowing_date: string;
  stage: string;
  group: string;
  species: string; // empty: the rig file's [plant] species
}

export interface Scan {
  id: number;
  plant: string;
  stage: string;
  state: string;
  reason: string;
  folder: string;
  images_planned: number;
  images_taken: number;
  created_utc: string;
  updated_utc: string;
  missed: boolean;
  traits?: Record<string, number>;
  quality?: Record<string, unknown> | null;
  jobs?: Job[];
}

export interface Job {
  id: number;
  kind: string;
  scan: number;
  state: string;
  attempts: number;
  error: string;
  backend: string;
  backend_id: string;
  reason: string;
}

export interface TraitRow {
  scan: number;
  plant: string;
  genotype: string;
  date_utc: string;
  trait: string;
  value: number;
  unit: string;
  uncertainty?: number | null;  // one SD, in the trait's unit
  uncertainty_source?: string;  // repeatability (the rig's repeats) or bootstrap (the job's own cloud)
}

export interface Schedule {
  id: number;
  name: string;
  plants: string[];
  groups: string[];
  weekly?: string;
  at?: string;
  once?: string;
  checked_utc: string;
}

export interface Growth {
  trait: string;
  x: string;
  points: { plant: string; x: number; y: number }[];
  notes?: string[];
  error?: string;
}

// GET /api/scans/{id}/organs: the organs of a scan's latest measurement.
export interface ScanOrgans {
  scan: number;
  organs: {
    organ: string;  // leaf, stem, ...
    instance: number;  // its id in organs.ply
    traits: Record<string, number>;  // SI units: metres, square metres, degrees
    uncertainty?: Record<string, number>;  // one SD per trait, in its unit
    uncertainty_source?: Record<string, string>;  // bootstrap (the job's draws of its cloud) or repeatability
  }[];
  cloud: string;
}
