// The report page's 3D replay: draws the model's shapes with three.js, poses the moving bodies
// from the recorded motion at the time on the slider, and shows the feet's walked and planned
// tracks, the sockets with their axes and the events (closest approach, contact) at their time.
// The page works without it: everything else is plain HTML and SVG.
(function () {
  'use strict';
  const root = document.getElementById('replay3d');
  const source = document.getElementById('replay3d-data');
  if (!root || !source) return;
  const data = JSON.parse(source.textContent);
  const canvas = root.querySelector('canvas');
  const say = (text) => {
    const msg = root.querySelector('.r3-msg');
    msg.textContent = text;
    msg.hidden = false;
  };
  if (typeof THREE === 'undefined') {
    say('The 3D replay could not start: three.js did not load.');
    return;
  }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    say('The 3D replay needs WebGL, which this browser does not offer here (' + e.message + ').');
    return;
  }
  THREE.Object3D.DefaultUp.set(0, 0, 1); // MuJoCo's z is up

  const motion = data.motion;
  const nBodies = data.geometry.bodies.length;
  const times = motion.times;
  const duration = times.length ? times[times.length - 1] : 0;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f6f8);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x7f8a99, 0.85));
  const sun = new THREE.DirectionalLight(0xffffff, 0.65);
  sun.position.set(1, -1.5, 2.5);
  scene.add(sun);

  // Where the walk happens: the feet's tracks and the route's sockets.
  const focus = new THREE.Box3();
  for (let k = 0; k < motion.feet.length; k += 3) {
    focus.expandByPoint(new THREE.Vector3(motion.feet[k], motion.feet[k + 1], motion.feet[k + 2]));
  }
  for (const s of data.sockets) {
    if (data.route.includes(s.name)) focus.expandByPoint(new THREE.Vector3(...s.position));
  }
  if (focus.isEmpty()) focus.expandByPoint(new THREE.Vector3(0, 0, 0));
  const centre = focus.getCenter(new THREE.Vector3());
  const extent = Math.max(focus.getSize(new THREE.Vector3()).length(), 0.2);

  const quat = (q) => new THREE.Quaternion(q[1], q[2], q[3], q[0]); // MuJoCo: w x y z
  function shapeGeometry(s) {
    const [a, b, c] = s.size;
    switch (s.kind) {
      case 'box': return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
      case 'sphere': return new THREE.SphereGeometry(a, 24, 16);
      case 'ellipsoid': return new THREE.SphereGeometry(1, 24, 16).scale(a, b, c);
      case 'capsule': return new THREE.CapsuleGeometry(a, 2 * b, 8, 20).rotateX(Math.PI / 2);
      case 'cylinder': return new THREE.CylinderGeometry(a, a, 2 * b, 28).rotateX(Math.PI / 2);
      case 'plane': return new THREE.PlaneGeometry(a > 0 ? 2 * a : 4 * extent, b > 0 ? 2 * b : 4 * extent);
      case 'mesh': {
        const m = data.geometry.meshes[s.mesh];
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
        g.setIndex(m.faces);
        g.computeVertexNormals();
        return g;
      }
      default: return null;
    }
  }

  const bodies = data.geometry.bodies.map(() => {
    const group = new THREE.Group();
    scene.add(group);
    return group;
  });
  const byGeom = new Map();
  for (const s of data.geometry.shapes) {
    const geometry = shapeGeometry(s);
    if (!geometry) continue;
    const [r, g, b, alpha] = s.rgba;
    const material = new THREE.MeshStandardMaterial({
      color: new THREE.Color(r, g, b), roughness: 0.75, metalness: 0.05,
      transparent: alpha < 1, opacity: alpha, side: s.kind === 'plane' ? THREE.DoubleSide : THREE.FrontSide,
    });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.set(...s.pos);
    mesh.quaternion.copy(quat(s.quat));
    (s.body === null ? scene : bodies[s.body]).add(mesh);
    byGeom.set(s.geom, mesh);
  }

  function label(text, colour) {
    const c = document.createElement('canvas');
    c.width = 256;
    c.height = 64;
    const g = c.getContext('2d');
    g.font = '600 34px system-ui, sans-serif';
    g.fillStyle = colour;
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText(text, 128, 32);
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
    sprite.scale.set(extent * 0.2, extent * 0.05, 1);
    return sprite;
  }
  for (const s of data.sockets) {
    const origin = new THREE.Vector3(...s.position);
    const axis = new THREE.Vector3(...s.axis).normalize();
    const onRoute = data.route.includes(s.name);
    const colour = onRoute ? 0x1f4e8c : 0x8a94a3;
    scene.add(new THREE.ArrowHelper(axis, origin, extent * 0.08, colour, extent * 0.02, extent * 0.012));
    const tag = label(s.name, onRoute ? '#1f4e8c' : '#6b7585');
    tag.position.copy(origin).addScaledVector(axis, extent * 0.11);
    scene.add(tag);
  }

  const line = (points, material) => {
    const g = new THREE.BufferGeometry().setFromPoints(points);
    const l = new THREE.Line(g, material);
    if (material.isLineDashedMaterial) l.computeLineDistances();
    scene.add(l);
    return l;
  };
  const feetColours = [0x1f77b4, 0xd9730d];
  for (let f = 0; f < 2; f++) {
    const points = [];
    for (let k = 0; k < times.length; k++) {
      const o = 6 * k + 3 * f;
      points.push(new THREE.Vector3(motion.feet[o], motion.feet[o + 1], motion.feet[o + 2]));
    }
    if (points.length > 1) line(points, new THREE.LineBasicMaterial({ color: feetColours[f] }));
  }
  const planned = new THREE.LineDashedMaterial({ color: 0x39424e, dashSize: extent * 0.012, gapSize: extent * 0.008 });
  for (const track of data.planned) {
    if (track.length > 1) line(track.map((p) => new THREE.Vector3(...p)), planned);
  }

  const camera = new THREE.PerspectiveCamera(40, 16 / 9, extent / 500, extent * 100);
  camera.position.copy(centre).add(new THREE.Vector3(0.9, -1.3, 0.8).multiplyScalar(extent * 1.5));
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.target.copy(centre);
  controls.update();

  // The pose at time t: the samples either side, blended.
  function sampleAt(t) {
    let lo = 0;
    let hi = times.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    const span = times[hi] - times[lo];
    const w = span > 0 ? Math.min(Math.max((t - times[lo]) / span, 0), 1) : 0;
    return [lo, hi, w];
  }
  const qa = new THREE.Quaternion();
  const qb = new THREE.Quaternion();
  function pose(t) {
    if (!times.length) return 0;
    const [lo, hi, w] = sampleAt(t);
    for (let b = 0; b < nBodies; b++) {
      const i = 7 * (lo * nBodies + b);
      const j = 7 * (hi * nBodies + b);
      const p = motion.poses;
      bodies[b].position.set(
        p[i] + w * (p[j] - p[i]), p[i + 1] + w * (p[j + 1] - p[i + 1]), p[i + 2] + w * (p[j + 2] - p[i + 2]));
      qa.set(p[i + 4], p[i + 5], p[i + 6], p[i + 3]);
      qb.set(p[j + 4], p[j + 5], p[j + 6], p[j + 3]);
      bodies[b].quaternion.copy(qa.slerp(qb, w));
    }
    return w < 0.5 ? lo : hi;
  }

  // Events light their two geoms: a closest approach around its time, a contact from then on.
  const lit = new Set();
  function highlight(t) {
    const now = new Set();
    for (const e of data.events) {
      const on = e.kind === 'contact' ? t >= e.t - 0.05 : Math.abs(t - e.t) <= 0.4;
      if (on) e.geoms.forEach((g) => now.add(g));
    }
    for (const [g, mesh] of byGeom) {
      const want = now.has(g);
      if (want !== lit.has(g)) {
        mesh.material.emissive.setHex(want ? 0xd0201a : 0x000000);
        if (want) lit.add(g); else lit.delete(g);
      }
    }
  }

  const slider = root.querySelector('.r3-time');
  const readout = root.querySelector('.r3-now');
  const hud = root.querySelector('.r3-hud');
  const play = root.querySelector('.r3-play');
  const speed = root.querySelector('.r3-speed');
  let now = 0;
  function draw() {
    renderer.render(scene, camera);
  }
  function setTime(t) {
    now = Math.min(Math.max(Number(t) || 0, 0), duration);
    const k = pose(now);
    highlight(now);
    slider.value = String(now);
    readout.textContent = now.toFixed(2) + ' s';
    if (times.length) {
      const step = motion.steps[k];
      hud.textContent = (step ? 'step ' + step : 'start') + ' · ' + motion.phase_names[motion.phases[k]] +
        ' · ' + now.toFixed(2) + ' s';
    }
    draw();
  }
  function resize() {
    const width = canvas.clientWidth || 640;
    const height = Math.round(width * 9 / 16);
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    draw();
  }

  let playing = false;
  let last = 0;
  function tick(stamp) {
    if (!playing) return;
    const dt = last ? (stamp - last) / 1000 : 0;
    last = stamp;
    setTime(now + dt * Number(speed.value));
    if (now >= duration) {
      playing = false;
      play.textContent = 'Play';
      return;
    }
    requestAnimationFrame(tick);
  }
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'Pause' : 'Play';
    if (playing) {
      if (now >= duration) setTime(0);
      last = 0;
      requestAnimationFrame(tick);
    }
  });
  slider.addEventListener('input', () => setTime(slider.value));
  root.querySelectorAll('[data-t]').forEach((el) => el.addEventListener('click', () => setTime(el.dataset.t)));
  controls.addEventListener('change', draw);
  window.addEventListener('resize', resize);

  // What a test or a script can drive: the time, a redraw.
  window.stationarmReplay = { duration, setTime, draw, get time() { return now; } };
  resize();
  // Opens at `#t=SECONDS`, else at a contact (where a failed walk stopped), else at the start.
  const asked = /(?:^|[#&])t=([0-9.]+)/.exec(location.hash);
  const contact = data.events.find((e) => e.kind === 'contact');
  setTime(asked ? asked[1] : contact ? contact.t : 0);
})();
