// A trait over time with uPlot: one series per line (a plant, a genotype's mean), points drawn,
// and an optional band (the uncertainty, or a genotype's spread) around each.
import { useEffect, useRef } from 'preact/hooks';
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

export interface Line {
  label: string;
  x: number[];
  y: number[];
  spread?: number[];  // +- this much around y, drawn as a band
}

const COLOURS = ['#2b7a0b', '#1f5fbf', '#c0392b', '#8e44ad', '#d68910', '#117a65', '#5d6d7e', '#a04000'];

// uPlot wants one shared x; lines that lack a value at some x get null there.
function aligned(lines: Line[]): { data: uPlot.AlignedData; bands: [number, number][] } {
  const xs = [...new Set(lines.flatMap((l) => l.x))].sort((a, b) => a - b);
  const columns: (number | null)[][] = [];
  const bands: [number, number][] = [];
  for (const l of lines) {
    const at = new Map(l.x.map((x, i) => [x, i]));
    const pick = (f: (i: number) => number) => xs.map((x) => (at.has(x) ? f(at.get(x)!) : null));
    columns.push(pick((i) => l.y[i]));
    if (l.spread) {
      columns.push(pick((i) => l.y[i] + l.spread![i]), pick((i) => l.y[i] - l.spread![i]));
      bands.push([columns.length - 1, columns.length]);  // 1-based series indices of high, low
    }
  }
  return { data: [xs, ...columns] as uPlot.AlignedData, bands };
}

// A lone x (one scan so far) gets room either side: a day on a time axis, one unit elsewhere.
// (uPlot's own padding of a lone time stamp spans 1,000 days when stamps are in seconds.)
function padded(time: boolean) {
  return (u: uPlot, min: number, max: number): uPlot.Range.MinMax => {
    const xs = u.data[0];
    if (xs.length === 0 || xs[0] !== xs[xs.length - 1]) return [min, max];
    const pad = time ? 86400 : 1;
    return [xs[0] - pad, xs[0] + pad];
  };
}

function translucent(hex: string): string {
  const v = parseInt(hex.slice(1), 16);
  return `rgba(${v >> 16},${(v >> 8) & 255},${v & 255},0.15)`;
}

export function Chart({ lines, xLabel, yLabel, time }: { lines: Line[]; xLabel: string; yLabel: string; time: boolean }) {
  const box = useRef<HTMLDivElement>(null);
  useEffect(() => {
    if (!box.current) return;
    const { data, bands } = aligned(lines);
    const series: uPlot.Series[] = [{ label: xLabel }];
    const fills: string[] = [];
    lines.forEach((l, i) => {
      const stroke = COLOURS[i % COLOURS.length];
      series.push({ label: l.label, stroke, width: 2, spanGaps: true, points: { show: true, size: 7, fill: stroke } });
      if (l.spread) {
        const edge = { stroke: 'transparent', spanGaps: true, points: { show: false } };
        series.push({ ...edge, label: `${l.label} +` }, { ...edge, label: `${l.label} −` });
        fills.push(translucent(stroke));
      }
    });
    const plot = new uPlot(
      {
        width: Math.max(320, box.current.clientWidth),
        height: 280,
        legend: { show: false },  // ours, below: uPlot's would list each band's edges too
        scales: { x: { time, range: padded(time) } },
        axes: [{ label: xLabel }, { label: yLabel, size: 70 }],
        series,
        bands: bands.map(([hi, lo], i) => ({ series: [hi, lo] as [number, number], fill: fills[i] })),
      },
      data,
      box.current,
    );
    const resize = () => box.current && plot.setSize({ width: Math.max(320, box.current.clientWidth), height: 280 });
    addEventListener('resize', resize);
    return () => {
      removeEventListener('resize', resize);
      plot.destroy();
    };
  }, [lines, xLabel, yLabel, time]);
  // What is drawn, for a test (or a user's script) to read back.
  return (
    <div>
      <div class="chart" ref={box} data-testid="chart" data-x={JSON.stringify(lines.map((l) => l.x))} data-y={JSON.stringify(lines.map((l) => l.y))} data-spread={JSON.stringify(lines.map((l) => l.spread ?? []))} />
      {lines.length > 1 && (
        <p class="legend">
          {lines.map((l, i) => (
            <span>
              <i style={{ background: COLOURS[i % COLOURS.length] }} /> {l.label}
            </span>
          ))}
        </p>
      )}
    </div>
  );
}
