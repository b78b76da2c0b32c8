// trigrasp grasp viewer: draws one planned grasp from the JSON scene that the C++ page writer
// embeds in <script id="trigrasp-scene" type="application/json">. Bundled with three.js and
// OrbitControls into one IIFE at build time (build.mjs), so the page needs no network.
//
// Everything is in the object frame (metres, z up). The page reports how it went in
// document.title ("trigrasp viewer: ok" or "trigrasp viewer: error: <message>") and in
// #viewer-status[data-status]; #viewer-camera carries the camera so tests can project geometry.
// URL hash options (for tests and links): #hide=object,hand,contacts,cones,primitive,panel

import * as THREE from 'three';
import {OrbitControls} from 'three/examples/jsm/controls/OrbitControls.js';

const kColors = {
  background: 0xffffff,
  object: 0x4f7fc0,     // steel blue
  hand: 0xd9822b,       // orange
  handContact: 0xe0a040,
  contact: 0xd62728,    // red
  cone: 0x2ca02c,       // green
  primitive: 0x8a2be2,  // violet wireframe
  table: 0xbbbbbb,
};

function reportStatus(ok, message) {
  document.title = ok ? 'trigrasp viewer: ok' : 'trigrasp viewer: error: ' + message;
  const el = document.getElementById('viewer-status');
  if (el) {
    el.dataset.status = ok ? 'ok' : 'error';
    el.textContent = ok ? '' : 'Viewer error: ' + message;
  }
}

window.addEventListener('error', (e) => reportStatus(false, String(e.message || e)));

function decodeBase64(text) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}

// mesh: {"positions": base64 float32 xyz..., "indices": base64 uint32 abc...}
function makeGeometry(mesh) {
  const positions = new Float32Array(decodeBase64(mesh.positions));
  const indices = new Uint32Array(decodeBase64(mesh.indices));
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setIndex(new THREE.BufferAttribute(indices, 1));
  g.computeVertexNormals();
  g.computeBoundingSphere();
  return g;
}

function setPose(obj, pose) {
  obj.position.set(pose.position[0], pose.position[1], pose.position[2]);
  const q = pose.quaternion;  // [w, x, y, z]
  obj.quaternion.set(q[1], q[2], q[3], q[0]);
}

function vec(a) { return new THREE.Vector3(a[0], a[1], a[2]); }

// The virtual primitive in its own frame P (axis = local z, origin at the geometric centre).
function makePrimitive(prim) {
  const d = prim.dimensions;
  let g;
  switch (prim.primitive) {
    case 'box': g = new THREE.BoxGeometry(d.size[0], d.size[1], d.size[2]); break;
    case 'sphere': g = new THREE.SphereGeometry(d.radius, 24, 16); break;
    case 'cylinder':
      g = new THREE.CylinderGeometry(d.radius, d.radius, d.height, 32, 1);
      g.rotateX(Math.PI / 2);  // three.js cylinders run along y; ours along z
      break;
    case 'cone':
      g = new THREE.CylinderGeometry(d.top_radius, d.bottom_radius, d.height, 32, 1);
      g.rotateX(Math.PI / 2);  // +y (top) -> +z: bottom at z = -h/2
      break;
    default: throw new Error('unknown primitive "' + prim.primitive + '"');
  }
  const group = new THREE.Group();
  group.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial(
      {color: kColors.primitive, transparent: true, opacity: 0.08, depthWrite: false})));
  // Outline: creases sharper than 30 degrees (box edges, cylinder/cone rims); a sphere has
  // none, so it gets a coarse wireframe.
  // (Lat-long quads are planar: a 1 degree crease angle keeps meridians and parallels only.)
  const outline = prim.primitive === 'sphere'
      ? new THREE.EdgesGeometry(new THREE.SphereGeometry(d.radius, 12, 6), 1)
      : new THREE.EdgesGeometry(g, 30);
  group.add(new THREE.LineSegments(outline,
                                   new THREE.LineBasicMaterial({color: kColors.primitive})));
  setPose(group, prim.pose);
  return group;
}

// Friction cone at contact p: the m edge forces f_j (into the object, contract section 2) drawn
// as a pyramid outside the object, apex at p, each edge from p - L f_j/|f_j| to p.
function makeCone(contact, length) {
  const p = vec(contact.point);
  const edges = contact.cone_edges.map((e) => vec(e).normalize());
  const verts = [p.x, p.y, p.z];
  for (const e of edges) {
    const b = p.clone().addScaledVector(e, -length);
    verts.push(b.x, b.y, b.z);
  }
  const idx = [];
  const lines = [];
  const m = edges.length;
  for (let j = 0; j < m; ++j) {
    const a = 1 + j, b = 1 + ((j + 1) % m);
    if (m > 1) idx.push(0, a, b);
    lines.push(0, a);
    if (m > 2) lines.push(a, b);
  }
  const pos = new THREE.Float32BufferAttribute(verts, 3);
  const group = new THREE.Group();
  const faces = new THREE.BufferGeometry();
  faces.setAttribute('position', pos);
  faces.setIndex(idx);
  // Drawn over everything (no depth test): cones sit between object and finger, where the
  // finger would hide them.
  group.add(new THREE.Mesh(faces, new THREE.MeshBasicMaterial(
      {color: kColors.cone, transparent: true, opacity: 0.25, side: THREE.DoubleSide,
       depthWrite: false, depthTest: false})));
  const wire = new THREE.BufferGeometry();
  wire.setAttribute('position', pos);
  wire.setIndex(lines);
  group.add(new THREE.LineSegments(wire, new THREE.LineBasicMaterial(
      {color: kColors.cone, depthTest: false, transparent: true})));
  group.renderOrder = 10;
  for (const child of group.children) child.renderOrder = 10;
  return group;
}

function formatNumber(x, digits) {
  if (x === null || x === undefined) return '∞';
  if (typeof x !== 'number') return String(x);
  return x.toPrecision(digits);
}

// The facts table for grasp `g` ({grasp_type, quality, contacts}) of the scene.
function fillPanel(scene, g) {
  const rows = [
    ['object', scene.object.source],
    ['hand', scene.hand ? scene.hand.name + (scene.hand.pose === 'open' ? ' (open, no grasp)' : '')
                        : '—'],
    ['status', scene.status],
    ['grasp type', g.grasp_type || '—'],
  ];
  if (scene.status !== 'success' && scene.message) rows.push(['reason', scene.message]);
  if (g.quality) {
    rows.push(['force closure', g.quality.force_closure ? 'yes' : 'no']);
    rows.push(['J', formatNumber(g.quality.J, 4)]);
    rows.push(['J normalized', formatNumber(g.quality.J_normalized, 4)]);
    rows.push(['ε (L1)', formatNumber(g.quality.epsilon, 4)]);
  }
  rows.push(['friction μ', formatNumber(scene.friction, 3)]);
  rows.push(['cone edges m', String(scene.cone_edges)]);
  rows.push(['contacts', String(g.contacts.length)]);
  const table = document.getElementById('viewer-facts');
  table.replaceChildren();
  for (const [k, v] of rows) {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.textContent = k;
    const td = document.createElement('td');
    td.textContent = v;
    td.dataset.key = k;
    tr.append(th, td);
    table.append(tr);
  }
  document.getElementById('viewer-status-line').textContent = scene.status;
  document.getElementById('viewer-status-line').className = 'status-' + scene.status;
}

function hiddenFromHash() {
  const m = /(?:^|[#&])hide=([a-z,]*)/.exec(window.location.hash);
  return new Set(m ? m[1].split(',') : []);
}

// The grasp of a set the page opens with: #grasp=N (0 = the best), else 0.
function graspFromHash(count) {
  const m = /(?:^|[#&])grasp=([0-9]+)/.exec(window.location.hash);
  const i = m ? Number(m[1]) : 0;
  return i < count ? i : 0;
}

// A grasp selector in the panel for a grasp set: "1: spherical, J = 1.23", ...; calls
// onSelect(index) on change.
function addGraspSelector(set, selected, onSelect) {
  const label = document.createElement('label');
  label.textContent = 'grasp ';
  const select = document.createElement('select');
  select.id = 'viewer-grasp';
  set.forEach((g, i) => {
    const option = document.createElement('option');
    option.value = String(i);
    const J = g.quality ? formatNumber(g.quality.J, 3) : '—';
    option.textContent = `${i + 1}: ${g.grasp_type || '—'}, J = ${J}`;
    select.append(option);
  });
  select.value = String(selected);
  select.addEventListener('change', () => onSelect(Number(select.value)));
  label.append(select, ` of ${set.length}`);
  const div = document.createElement('div');
  div.id = 'viewer-set';
  div.append(label);
  document.getElementById('viewer-facts').before(div);
}

function main() {
  const scene = JSON.parse(document.getElementById('trigrasp-scene').textContent);
  const set = scene.set && scene.set.length > 1 ? scene.set : null;
  let current = set ? graspFromHash(set.length) : 0;
  const grasp = () => set ? set[current] :
      {grasp_type: scene.grasp_type, quality: scene.quality, contacts: scene.contacts,
       links: scene.hand ? scene.hand.links : null};
  fillPanel(scene, grasp());
  const hidden = hiddenFromHash();
  if (hidden.has('panel')) document.getElementById('viewer-panel').hidden = true;

  const canvas = document.getElementById('viewer-canvas');
  const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight, false);
  renderer.setClearColor(kColors.background, 1);

  const world = new THREE.Scene();
  world.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -2, 3);
  world.add(sun);

  const layers = {};
  function layer(name) {
    const g = new THREE.Group();
    g.name = name;
    g.visible = !hidden.has(name);
    world.add(g);
    layers[name] = g;
    return g;
  }

  // Object mesh.
  const objectLayer = layer('object');
  const objectGeometry = makeGeometry(scene.object.mesh);
  objectLayer.add(new THREE.Mesh(objectGeometry, new THREE.MeshLambertMaterial(
      {color: kColors.object, side: THREE.DoubleSide})));

  // Posed hand (each link's mesh at X_OL: the grasp's wrist pose times FK), contacts and
  // friction cones of the shown grasp; a set's selector redraws them.
  const handLayer = layer('hand');
  const geometries = scene.hand ? scene.hand.meshes.map(makeGeometry) : [];
  const radius = objectGeometry.boundingSphere.radius;
  const coneLength = scene.cone_length > 0 ? scene.cone_length : 0.25 * radius;
  const contactLayer = layer('contacts');
  const coneLayer = layer('cones');
  const dot = new THREE.SphereGeometry(0.06 * coneLength, 12, 8);
  function drawGrasp(g) {
    handLayer.clear();
    contactLayer.clear();
    coneLayer.clear();
    for (const link of (scene.hand && g.links) || []) {
      const mesh = new THREE.Mesh(geometries[link.mesh], new THREE.MeshLambertMaterial(
          {color: link.in_contact ? kColors.handContact : kColors.hand, side: THREE.DoubleSide}));
      mesh.name = link.name;
      setPose(mesh, link.pose);
      handLayer.add(mesh);
    }
    for (const c of g.contacts) {
      const s = new THREE.Mesh(dot, new THREE.MeshBasicMaterial(
          {color: kColors.contact, depthTest: false, transparent: true}));
      s.renderOrder = 11;
      s.position.copy(vec(c.point));
      contactLayer.add(s);
      const n = vec(c.normal).normalize();
      const arrow = new THREE.ArrowHelper(n, vec(c.point).addScaledVector(n, -coneLength * 1.2),
                                          coneLength * 1.2, kColors.contact,
                                          0.25 * coneLength, 0.12 * coneLength);
      contactLayer.add(arrow);
      coneLayer.add(makeCone(c, coneLength));
    }
  }
  drawGrasp(grasp());

  // Virtual primitive (toggle).
  const primitiveLayer = layer('primitive');
  if (scene.primitive) primitiveLayer.add(makePrimitive(scene.primitive));

  // Camera: looks at the centre of everything drawn, from a fixed direction, far enough to fit
  // the bounding sphere in the smaller field of view.
  // The same camera whatever is hidden, so views with and without the hand line up.
  const box = new THREE.Box3();
  box.expandByObject(objectLayer, true);
  box.expandByObject(handLayer, true);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const aspect = window.innerWidth / window.innerHeight;
  const fovDeg = 40;
  const camera = new THREE.PerspectiveCamera(fovDeg, aspect, sphere.radius / 100,
                                             sphere.radius * 100);
  camera.up.set(0, 0, 1);
  const halfFov = THREE.MathUtils.degToRad(fovDeg / 2);
  const fitHalf = Math.min(halfFov, Math.atan(Math.tan(halfFov) * aspect));
  const distance = 1.15 * sphere.radius / Math.sin(fitHalf);
  const dir = new THREE.Vector3(1.0, -1.6, 0.9).normalize();
  camera.position.copy(sphere.center).addScaledVector(dir, distance);
  camera.lookAt(sphere.center);

  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(sphere.center);
  controls.update();

  // With the panel shown, centre the scene in the free part of the window (a view offset of
  // half the panel's width; none when the panel is hidden, e.g. #hide=panel).
  function placeView() {
    const panel = document.getElementById('viewer-panel');
    const w = window.innerWidth, h = window.innerHeight;
    const shift = panel.hidden ? 0 : Math.min(panel.offsetWidth + 8, w / 3) / 2;
    if (shift > 0) {
      camera.setViewOffset(w, h, -shift, 0, w, h);
    } else {
      camera.clearViewOffset();
    }
  }
  placeView();

  function render() {
    renderer.render(world, camera);
    const cam = document.getElementById('viewer-camera');
    cam.dataset.position = camera.position.toArray().join(',');
    cam.dataset.target = controls.target.toArray().join(',');
    cam.dataset.up = camera.up.toArray().join(',');
    cam.dataset.fov = String(camera.fov);
    cam.dataset.width = String(window.innerWidth);
    cam.dataset.height = String(window.innerHeight);
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    placeView();
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight, false);
    render();
  });

  if (set) {
    addGraspSelector(set, current, (i) => {
      current = i;
      fillPanel(scene, grasp());
      drawGrasp(grasp());
      render();
    });
  }

  // Toggles.
  for (const box of document.querySelectorAll('#viewer-toggles input[data-layer]')) {
    const l = layers[box.dataset.layer];
    box.checked = l.visible;
    box.addEventListener('change', () => { l.visible = box.checked; render(); });
  }

  render();
  const gl = renderer.getContext();
  const err = gl.getError();
  if (err !== gl.NO_ERROR) throw new Error('WebGL error ' + err);
  reportStatus(true, '');
}

try {
  main();
} catch (e) {
  reportStatus(false, e && e.message ? e.message : String(e));
}
