// Starts what the dashboard's tests drive, as processes: rig-sim (the turntable firmware and a
// simulated GigE camera turning a synthetic soybean), phenorigd on a data folder seeded with a
// short season, and a second phenorigd that demands a token. Returns the teardown.
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { connect } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const bin = process.env.PHENORIG_BIN_DIR ?? '../../build/bin';
const source = process.env.PHENORIG_SOURCE_DIR ?? '../..';
const web = process.env.PHENORIG_WEB_DIR ?? '../../build/web';
const port = Number(process.env.PHENORIG_BROWSER_PORT ?? '19750');
export const TOKEN_PORT = port + 1;
const MODBUS_PORT = port - 248;  // 19502 by default
export const TOKEN = 'browser-test-token';

async function waitFor(url: string, what: ChildProcess, headers: Record<string, string> = {}) {
  for (let i = 0; i < 300; i++) {
    if (what.exitCode !== null) throw new Error(`${what.spawnargs[0]} exited with ${what.exitCode}`);
    try {
      const r = await fetch(url, { headers });
      if (r.status < 500) return;
    } catch {
      // not listening yet
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`${url} did not answer within 30 s`);
}

// Until something accepts TCP connections on `port` (rig-sim's turntable).
async function waitForPort(port: number, what: ChildProcess) {
  for (let i = 0; i < 300; i++) {
    if (what.exitCode !== null) throw new Error(`${what.spawnargs[0]} exited with ${what.exitCode}`);
    const open = await new Promise<boolean>((resolve) => {
      const socket = connect(port, '127.0.0.1', () => (socket.end(), resolve(true)));
      socket.on('error', () => resolve(false));
    });
    if (open) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`nothing listens on ${port} after 30 s`);
}

export default async function setup(): Promise<() => Promise<void>> {
  const dir = mkdtempSync(join(tmpdir(), 'phenorig-browser-'));
  const rig = join(dir, 'rig.toml');
  // A soybean rig: each job also finds the plant's organs (for the 3D view's organ colours).
  const text = readFileSync(join(source, 'rigs/sim.toml'), 'utf8').replace('tcp://127.0.0.1:1502', `tcp://127.0.0.1:${MODBUS_PORT}`);
  writeFileSync(rig, `${text}\n[plant]\nspecies = "soybean"\n`);
  const seeded = spawnSync(join(bin, 'browser-seed'), [join(dir, 'data')], { encoding: 'utf8' });
  if (seeded.status !== 0) throw new Error(`browser-seed: ${seeded.stderr}`);

  const children: ChildProcess[] = [];
  const start = (program: string, args: string[], env: Record<string, string> = {}) => {
    const child = spawn(join(bin, program), args, { stdio: ['ignore', 'ignore', 'inherit'], env: { ...process.env, ...env } });
    children.push(child);
    return child;
  };
  const sim = start('rig-sim', ['--rig', rig, '--genicam', join(source, 'rigs/sim-camera.xml'), '--camera-serial', 'PHENORIG-WEB',
    '--plant', 'soybean', '--stage', 'V3', '--seed', '3', '--time-scale', '3', '--ground-truth', join(dir, 'truth.json')]);
  await waitForPort(MODBUS_PORT, sim);
  const daemon = start('phenorigd', ['--rig', rig, '--data', join(dir, 'data'), '--listen', `127.0.0.1:${port}`, '--sparse', 'none', '--web', web,
    '--schedule-tick-s', '1', '--missed-after-s', '30'], { PHENORIG_TOKEN: '' });
  const guarded = start('phenorigd', ['--rig', rig, '--data', join(dir, 'guarded'), '--listen', `127.0.0.1:${TOKEN_PORT}`, '--web', web], { PHENORIG_TOKEN: TOKEN });
  await waitFor(`http://127.0.0.1:${port}/api/status`, daemon);
  await waitFor(`http://127.0.0.1:${TOKEN_PORT}/api/status`, guarded);
  if (sim.exitCode !== null) throw new Error('rig-sim exited');
  return async () => {
    for (const c of children) c.kill('SIGTERM');
    await Promise.all(children.map((c) => (c.exitCode !== null ? Promise.resolve() : new Promise((r) => c.once('exit', r)))));
  };
}
