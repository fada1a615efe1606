// copc's LAS reader (Connor Manning's TypeScript COPC/LAS library, not ours) reads a LAS file
// phenorig wrote, and must find in it what phenorig wrote: the point count, every point's world
// coordinates to half the header's scale (the record's rounding), its classification and 8-bit
// colour (stored as value x 257), and the CRS's GeoTIFF key record (EPSG 32614, key 3072).
// Usage: node las_copc_test.mjs field.las field.ply   (field.ply: the same points, double x y z)
import { readFileSync } from 'node:fs';
import { Las, Binary } from 'copc';

const [lasPath, plyPath] = process.argv.slice(2);
const fail = (message) => {
  console.error(`FAIL: ${message}`);
  process.exit(1);
};

// The PLY the LAS was written beside: binary little endian, its properties in header order.
function readPly(path) {
  const bytes = readFileSync(path);
  const end = bytes.indexOf('end_header\n');
  const lines = bytes.subarray(0, end).toString('latin1').split('\n');
  const sizes = { char: 1, uchar: 1, short: 2, ushort: 2, int: 4, uint: 4, float: 4, double: 8 };
  let count = 0;
  const properties = [];
  for (const line of lines) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'element' && t[1] === 'vertex') count = Number(t[2]);
    if (t[0] === 'property') properties.push({ type: t[1], name: t[2] });
  }
  let offset = 0;
  for (const p of properties) (p.offset = offset), (offset += sizes[p.type]);
  const view = new DataView(bytes.buffer, bytes.byteOffset + end + 'end_header\n'.length);
  const read = (p, i) => {
    const at = i * offset + p.offset;
    switch (p.type) {
      case 'double': return view.getFloat64(at, true);
      case 'float': return view.getFloat32(at, true);
      case 'int': return view.getInt32(at, true);
      case 'uchar': return view.getUint8(at);
      default: fail(`unexpected PLY type ${p.type}`);
    }
  };
  const get = (name) => {
    const p = properties.find((q) => q.name === name);
    if (!p) fail(`${path} has no ${name}`);
    return (i) => read(p, i);
  };
  return { count, get };
}

const buffer = new Uint8Array(readFileSync(lasPath));
const header = Las.Header.parse(buffer);
const ply = readPly(plyPath);
if (header.pointCount !== ply.count) fail(`copc reads ${header.pointCount} points, phenorig wrote ${ply.count}`);
const view = Las.View.create(buffer.subarray(header.pointDataOffset), header);
const [x, y, z, cls, red] = ['X', 'Y', 'Z', 'Classification', 'Red'].map(view.getter);
const [px, py, pz, pcls, pred] = ['x', 'y', 'z', 'classification', 'red'].map(ply.get);
let worst = 0;
for (let i = 0; i < header.pointCount; ++i) {
  worst = Math.max(worst, Math.abs(x(i) - px(i)) / header.scale[0], Math.abs(y(i) - py(i)) / header.scale[1],
                   Math.abs(z(i) - pz(i)) / header.scale[2]);
  if (cls(i) !== pcls(i)) fail(`point ${i}: classification ${cls(i)}, phenorig wrote ${pcls(i)}`);
  if (red(i) !== pred(i) * 257) fail(`point ${i}: red ${red(i)}, phenorig wrote ${pred(i)} (x 257)`);
}
// Half a step of the scale, and a hair for the double arithmetic of scale x record + offset.
if (worst > 0.5 + 1e-6) fail(`a coordinate is ${worst.toFixed(3)} scale steps off (at most 0.5: the record's rounding)`);
for (let a = 0; a < 3; ++a)
  if (!(header.min[a] <= header.max[a])) fail(`header bounds ${header.min} - ${header.max}`);

// The CRS: the GeoKeyDirectory record (LASF_Projection 34735), ProjectedCSTypeGeoKey 3072 = 32614.
const vlrs = await Las.Vlr.walk(async (begin, end) => buffer.subarray(begin, end), header);
const keys = Las.Vlr.find(vlrs, 'LASF_Projection', 34735);
if (!keys) fail('no GeoKeyDirectory record (LASF_Projection 34735)');
const body = new DataView(buffer.buffer, buffer.byteOffset + keys.contentOffset, keys.contentLength);
const entries = body.getUint16(6, true);
let epsg = 0;
for (let k = 0; k < entries; ++k)
  if (body.getUint16(8 + 8 * k, true) === 3072) epsg = body.getUint16(8 + 8 * k + 6, true);
if (epsg !== 32614) fail(`ProjectedCSTypeGeoKey is ${epsg}, phenorig wrote 32614`);
console.log(`copc read ${header.pointCount} points of ${lasPath}: coordinates within ${worst.toFixed(3)} scale steps ` +
            `(scale ${header.scale[0]} m), classification and colour as written, EPSG ${epsg}`);
