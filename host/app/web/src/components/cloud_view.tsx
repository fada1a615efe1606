// A scan's cloud in 3D: three.js loaded only when a view is shown, the cloud thinned by
// phenorigd, coloured by its RGB, by height, or by organ. Rotate with the mouse or a finger,
// zoom with the wheel or a pinch.
import { useEffect, useRef, useState } from 'preact/hooks';
import { getBytes } from '../api';

export type Colouring = 'rgb' | 'height' | 'organ';

// The organ codes phenorig's organs.ply carries: 2 stem, 3 petiole, 4 leaf, 7 other.
const ORGAN_COLOURS: Record<number, [number, number, number]> = {
  2: [0.55, 0.35, 0.15],
  3: [0.95, 0.75, 0.1],
  4: [0.2, 0.7, 0.2],
  7: [0.6, 0.6, 0.6],
};

function heightColour(t: number): [number, number, number] {
  // blue (low) to yellow (high), through green
  return [Math.min(1, 2 * t), 0.3 + 0.6 * t, Math.max(0, 1 - 2 * t)];
}

export function CloudView({ scan, colouring, maxPoints = 200000 }: { scan: number; colouring: Colouring; maxPoints?: number }) {
  const box = useRef<HTMLDivElement>(null);
  const [info, setInfo] = useState('loading…');
  useEffect(() => {
    let disposed = false;
    let cleanup = () => {};
    (async () => {
      const [THREE, { PLYLoader }, { OrbitControls }] = await Promise.all([
        import('three'),
        import('three/examples/jsm/loaders/PLYLoader.js'),
        import('three/examples/jsm/controls/OrbitControls.js'),
      ]);
      let reply;
      try {
        reply = await getBytes(`/api/scans/${scan}/cloud?max_points=${maxPoints}`);
      } catch (e) {
        setInfo((e as Error).message);
        return;
      }
      if (disposed || !box.current) return;
      const loader = new PLYLoader();
      loader.setCustomPropertyNameMapping({ organ: ['organ'] });
      const geometry = loader.parse(reply.bytes);
      const position = geometry.getAttribute('position');
      const n = position.count;
      const organ = geometry.getAttribute('organ');
      const colours = new Float32Array(n * 3);
      geometry.computeBoundingBox();
      const bb = geometry.boundingBox!;
      const span = Math.max(1e-6, bb.max.z - bb.min.z);
      const rgb = geometry.getAttribute('color');
      // Every palette is in sRGB, as the cloud's own colours are; three.js works in linear light
      // and converts back on output, so each is taken to linear first (else every colour would
      // be drawn lighter than the camera saw it).
      const linear = new THREE.Color();
      for (let i = 0; i < n; i++) {
        let c: [number, number, number];
        if (colouring === 'organ' && organ) c = ORGAN_COLOURS[Math.round(organ.getX(i))] ?? [0.6, 0.6, 0.6];
        else if (colouring === 'rgb' && rgb) c = [rgb.getX(i), rgb.getY(i), rgb.getZ(i)];
        else c = heightColour((position.getZ(i) - bb.min.z) / span);
        linear.setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace);
        colours.set([linear.r, linear.g, linear.b], 3 * i);
      }
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      const width = box.current.clientWidth || 480;
      const height = Math.round(width * 0.75);
      // preserveDrawingBuffer: a test (or a user's screenshot) can read what was drawn.
      const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
      renderer.setPixelRatio(Math.min(2, devicePixelRatio));
      renderer.setSize(width, height, false);  // the stylesheet sizes the canvas; the buffer follows below
      renderer.setClearColor(0xffffff);
      box.current.replaceChildren(renderer.domElement);
      const scene = new THREE.Scene();
      const centre = new THREE.Vector3();
      bb.getCenter(centre);
      const size = bb.getSize(new THREE.Vector3()).length();
      const material = new THREE.PointsMaterial({ size: size / 250, vertexColors: true });
      scene.add(new THREE.Points(geometry, material));
      const camera = new THREE.PerspectiveCamera(45, 4 / 3, size / 100, size * 10);
      camera.up.set(0, 0, 1);  // the plant stands on z
      camera.position.set(centre.x + size, centre.y - size, centre.z + size * 0.4);
      const controls = new OrbitControls(camera, renderer.domElement);
      controls.target.copy(centre);
      controls.update();
      let frame = 0;
      const draw = () => {
        renderer.render(scene, camera);
        frame = 0;
      };
      controls.addEventListener('change', () => (frame ||= requestAnimationFrame(draw)));
      // A rotated tablet or a resized window: the drawing buffer follows the canvas's size.
      const resized = new ResizeObserver(() => {
        const w = renderer.domElement.clientWidth;
        if (!w || w === renderer.domElement.width / renderer.getPixelRatio()) return;
        renderer.setSize(w, Math.round(w * 0.75), false);
        camera.aspect = 4 / 3;
        camera.updateProjectionMatrix();
        frame ||= requestAnimationFrame(draw);
      });
      resized.observe(renderer.domElement);
      draw();
      const points = reply.headers.get('X-Phenorig-Points') ?? `${n}`;
      setInfo(`${points} points from ${reply.headers.get('X-Phenorig-Source') ?? 'the cloud'}`);
      box.current.dataset.drawn = String(n);
      // For benchmarks: one frame drawn and waited for (a pixel read back makes the GL finish),
      // its milliseconds returned. rAF timing cannot tell: the GL draws after the call returns.
      (box.current as HTMLElement & { drawOnce?: () => number }).drawOnce = () => {
        const t0 = performance.now();
        renderer.render(scene, camera);
        const gl = renderer.getContext();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        return performance.now() - t0;
      };
      cleanup = () => {
        resized.disconnect();
        cancelAnimationFrame(frame);
        controls.dispose();
        geometry.dispose();
        material.dispose();
        renderer.dispose();
      };
    })();
    return () => {
      disposed = true;
      cleanup();
    };
  }, [scan, colouring, maxPoints]);
  return (
    <figure class="cloud">
      <div ref={box} class="cloud-canvas" data-testid="cloud-view" />
      <figcaption>
        scan {scan}: {info}
      </figcaption>
    </figure>
  );
}
