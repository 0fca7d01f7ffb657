// The talking head drawn from several cameras: one three.js scene holding the head's glTF (docs/head.md), one
// <canvas> + WebGLRenderer + OrbitControls per view. Part geometry is shared by all views, so a streamed frame
// written once shows everywhere. Rendering is on demand: a view is drawn when its camera moved or a part
// changed, not on every animation frame.
//
// Coordinates: the glTF's root node `head` scales mm to m and rotates the EMA frame (x anterior, y to the
// speaker's left, z up, origin at the upper incisor edge) into glTF's y-up; the part meshes are its children,
// so node-local space is the EMA frame in mm. Camera placements below are written in that frame.

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { contactOn } from './frame_decoder.js';
import { midsagittalSection } from './mesh_section.js';

const kFovDeg = 30;
const kBackground = 0xbfc9d4; // mid blue-grey: light enough for the 70 % see-through skin, dark enough to outline it
// Where each view looks from and at, in EMA mm. The front view frames nose to chin; the side view looks
// through the speaker's left cheek at the tongue, palate and velum (the face is translucent).
// The midsagittal cutaway (mid) looks from the same side at the cut plane y = 0, closer (server/render/camera.cpp).
const kViewSpecs = {
  front: { target: [0, 0, 5], eye: [340, 0, 5], up: [0, 0, 1] },
  side: { target: [-28, 0, 2], eye: [-28, 290, 2], up: [0, 0, 1] },
  mid: { target: [-27, 0, -2], eye: [-27, 187, -2], up: [0, 0, 1] },
};
// The mid view cuts the head at the midsagittal plane and keeps the far half (y <= 0, the speaker's right);
// each part's cut face is capped in a flat colour by the stencil method: the part's clipped back faces add 1
// and its front faces subtract 1 where they lie behind a pixel, so the count is non-zero exactly inside the
// part's section, where a plane at the cut then draws (and clears the count for the next part). The stencil
// meshes and caps live on a layer only the mid camera sees. Parts are capped in this order, later over earlier
// (the jaw by its section instead: kSectionCapped).
const kCapLayer = 1;
// The pair ghost (setGhost) is drawn as an outline through the stencil in the views that have a stencil buffer,
// and as a flat see-through silhouette in the others: each view's camera sees one of these two layers. A stencil
// buffer in every view costs frame rate in a software renderer (a room's three screens in the browser test drew
// fewer frames and fell out of step), so only the mid view has one unless the page asks (HeadView.load).
const kOutlineLayer = 2;
const kSilhouetteLayer = 3;
// From the front the jaw hides what lies behind it, see-through as it is drawn: a copy of it that writes depth
// only, drawn before every opaque part on a layer only the front camera sees, so that the tongue's underside does
// not show through the chin as a peg below the lips (the mandible hides it); the tongue shows through the mouth's
// opening. The same as the server's renderer (server/render/part_style.hpp, occludes). The parts panel's jaw made
// fainter than its default opacity (kDefaultOpacity) switches it off (setPartOpacity).
const kOccluderLayer = 4;
// The front camera draws the occluder only while it looks at the face from within this angle of the front:
// orbited round to the side, the jaw drawn to depth first would hide the tongue the user turned to look at.
const kOccluderMaxTurnDeg = 30;
const kOccluderRenderOrder = -1;
const kCapOrder = ['jaw', 'lower_teeth', 'lower_gum', 'upper_teeth', 'hard_palate', 'velum', 'upper_lip', 'lower_lip', 'tongue'];
const kCapRenderOrderBase = 100;
const kCapOffsetMm = 0.05; // the cap plane this far behind the cut, inside the kept half
const kCapMarginMm = 25;
// The jaw is capped by its section, computed once from its rest pose (mesh_section.js), not by the stencil: it is
// the largest part (a quarter of the head's triangles), and its two stencil passes on every frame would cost a
// room's software-rendered screens the frame rate they keep in step with (docs/rooms.md: in SwiftShader a 768 × 432
// mid view took about 270 ms a render capped so, about 225 ms with the section or uncapped). It is rigid and turns
// about a lateral axis through its hinge (layout.jaw_axis), so its rest section, turned with it, is its section in
// every frame. The section lies a little behind the stencil caps, which cover it where they overlap.
const kSectionCapped = new Set(['jaw']);
const kSectionCapOffsetMm = 2 * kCapOffsetMm;
// The palate-contact patches of the mid view (setElectrodes).
const kPatchRadiusMm = 1.3;
const kPatchOff = new THREE.Color(0xf4ecd8);
const kPatchOn = new THREE.Color(0xc0392b);
const kCapDarken = 0.85; // caps a shade darker than the lit surfaces, as a cut face reads
// Opacity factors a view applies on top of the parts panel's. Seen from the side the crowns cover exactly the
// height where the tongue tip tells zh from z (a few mm above the incisal edge), so they are see-through there.
const kViewOpacityFactor = {
  side: { upper_teeth: 0.35, lower_teeth: 0.35 },
};
// Translucent parts are drawn after the opaque ones, in this order: jaw, then the face over everything. The
// pair ghost's outline is opaque and drawn last of the opaque ones, after the mid view's caps (it must not be
// covered by this head's own tongue section, which is where the two tongues differ).
const kJawRenderOrder = 7;
const kFaceRenderOrder = 10;
const kGhostRenderOrder = 200;
// The mandible hides the tongue from the side; see-through by default, opaque again from the parts panel.
const kDefaultOpacity = { jaw: 0.3 };
// The glb's tongue and palate pinks are too close to tell apart where they touch; the tongue, the part to
// watch, is drawn a deeper red (linear RGB).
const kColorOverrides = { tongue: [0.62, 0.1, 0.14] };
const kGhostColor = 0x2f7de1; // blue: no part of the head is blue, so the other pronunciation stands out
const kSilhouetteOpacity = 0.45;
// The ghost is an outline this wide around the other head's part as the view sees it (0.8 mm is 4 px in the mid
// view at 640x480): its inside is left to this head's own part, so the two never mix into one colour.
const kGhostOutlineMm = 0.8;
// Pair mode's distinguishing articulator (setEmphasis): a saturated orange, the blue ghost's complement, that no
// part of the head has.
const kEmphasisColor = new THREE.Color(0xff6a00);
// When the tongue tip tells a pair apart (zh / z, sh / s, d / g: articulator.js), only the tongue's front is drawn in
// that colour, so the eye goes to the tip and blade and not to the whole tongue: fully within the first radius
// (mm) of the apex as it moves, fading to the tongue's own colour at the second. The tip sensor sits about 10 mm
// behind the tip (data/default_speaker/SOURCES.md), the blade about 10 mm more.
const kTipEmphasisMm = [10, 18];

export class HeadView {
  // Loads the head glb and builds one canvas per view name (see kViewSpecs) inside container. stencil: 'mid'
  // (a stencil buffer in the mid view only) or 'all' (every view: the pair ghost is an outline in each).
  static async load(url, container, viewNames, { stencil = 'mid' } = {}) {
    if (!['mid', 'all'].includes(stencil)) throw new Error(`head: stencil must be 'mid' or 'all', got '${stencil}'`);
    const gltf = await new GLTFLoader().loadAsync(url);
    return new HeadView(gltf, container, viewNames, stencil);
  }

  constructor(gltf, container, viewNames, stencil = 'mid') {
    this.stencilAll = stencil === 'all';
    this.apexTint = { value: new THREE.Vector3() }; // the tip-only emphasis's centre (setEmphasis), EMA mm
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(kBackground);
    this.root = gltf.scene.getObjectByName('head');
    if (!this.root) throw new Error("head: the glb has no node named 'head'");
    this.scene.add(gltf.scene);
    this.meshes = collectParts(this.root);
    this.parts = [...this.meshes.keys()];
    this.ghosts = new Map();
    this.views = [];
    this.renderPending = false;
    this.prepareMaterials();
    this.addLights();
    this.scene.updateMatrixWorld(true);
    this.views = viewNames.map((name) => this.createView(container, name));
  }

  prepareMaterials() {
    for (const [name, mesh] of this.meshes) {
      // Streamed frames move vertices outside the rest pose's bounding sphere; culling against it would hide
      // parts that are still on screen.
      mesh.frustumCulled = false;
      const m = mesh.material;
      if (name === 'face') {
        m.transparent = true;
        m.depthWrite = false; // so the parts behind it are never hidden by its own depth
        // Only the near skin: the far side's inner surface would add a second haze over the inner parts (and
        // double the cost of the largest translucent surface).
        m.side = THREE.FrontSide;
        mesh.renderOrder = kFaceRenderOrder;
      }
      if (name === 'jaw') {
        mesh.renderOrder = kJawRenderOrder;
        // A child, so that it shares the jaw's geometry, its turn (setJawAngle) and its visibility.
        const occluder = new THREE.Mesh(mesh.geometry, new THREE.MeshBasicMaterial({ colorWrite: false }));
        occluder.name = 'jaw_occluder';
        occluder.renderOrder = kOccluderRenderOrder;
        occluder.frustumCulled = false;
        occluder.layers.set(kOccluderLayer);
        mesh.add(occluder);
      }
      if (kColorOverrides[name]) m.color.setRGB(...kColorOverrides[name]);
    }
    // The tongue's apex, its most anterior vertex at rest (the glb holds the rest pose), which setEmphasis's
    // tip-only colour follows frame by frame.
    const tongue = this.meshes.get('tongue');
    if (tongue) this.apexVertex = mostAnteriorVertex(tongue.geometry.attributes.position.array);
    for (const [part, alpha] of Object.entries(kDefaultOpacity)) {
      if (this.meshes.has(part)) this.setPartOpacity(part, alpha);
    }
  }

  addLights() {
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d7f78, 1.1));
    // A light at the camera of the view being drawn (moved before each render): every view is lit from the
    // front of what it looks at, however the user orbits.
    this.headlight = new THREE.DirectionalLight(0xffffff, 1.4);
    this.scene.add(this.headlight, this.headlight.target);
  }

  createView(container, name) {
    const spec = kViewSpecs[name];
    if (!spec) throw new Error(`head: unknown view '${name}' (expected ${Object.keys(kViewSpecs).join(', ')})`);
    const canvas = document.createElement('canvas');
    canvas.dataset.view = name;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', `${name} view of the talking head`);
    canvas.tabIndex = 0; // focusable, so the orbit controls' keys work and the focus outline shows
    container.appendChild(canvas);
    const mid = name === 'mid';
    const stencil = mid || this.stencilAll;
    const camera = new THREE.PerspectiveCamera(kFovDeg, 1, 0.01, 5);
    if (mid) {
      camera.layers.enable(kCapLayer);
      this.addCaps();
    }
    camera.layers.enable(stencil ? kOutlineLayer : kSilhouetteLayer);
    const controls = new OrbitControls(camera, canvas);
    controls.enableDamping = false; // damping needs a render loop running all the time
    const view = { name, spec, canvas, renderer: null, mid, stencil, camera, controls, dirty: true };
    controls.addEventListener('change', () => {
      this.aimOccluder(view);
      this.invalidate(view);
    });
    this.placeCamera(view);
    view.resizeObserver = new ResizeObserver(() => this.resize(view));
    view.resizeObserver.observe(canvas);
    this.resize(view);
    return view;
  }

  // The cap of every capped part (kCapOrder), once: children of the part's mesh, so they share its streamed
  // geometry, its rigid motion (the jaw turns about y, so its cap stays in the cut plane) and its visibility.
  addCaps() {
    if (this.capsAdded) return;
    this.capsAdded = true;
    kCapOrder.forEach((part, k) => {
      const mesh = this.meshes.get(part);
      if (!mesh) return;
      const order = kCapRenderOrderBase + 3 * k;
      const color = mesh.material.color.clone().multiplyScalar(kCapDarken);
      const cap = (kSectionCapped.has(part) && sectionCap(mesh, color)) || stencilCap(part, mesh, color, order);
      cap.name = `${part}_cap`;
      cap.renderOrder = order + 2;
      cap.layers.set(kCapLayer);
      cap.frustumCulled = false;
      mesh.add(cap);
    });
  }

  // The palate's EPG electrodes (EMA mm) as small patches on the roof, seen in the mid view only: the ones the
  // tongue touches in the frame shown (showContacts) lit in the tongue's red. The near half of the palate is cut
  // away there, so the patches on the far half (the speaker's right) show.
  setElectrodes(positionsMm) {
    if (this.patches) return;
    const patches = new THREE.InstancedMesh(new THREE.SphereGeometry(kPatchRadiusMm, 10, 6),
      new THREE.MeshBasicMaterial(), positionsMm.length);
    positionsMm.forEach((p, i) => {
      patches.setMatrixAt(i, new THREE.Matrix4().makeTranslation(p[0], p[1], p[2]));
      patches.setColorAt(i, kPatchOff);
    });
    patches.name = 'palate_contacts';
    patches.layers.set(kCapLayer);
    patches.frustumCulled = false;
    this.root.add(patches);
    this.patches = patches;
    this.patchContacts = null;
    this.contactsShown = 0;
    this.invalidateAll();
  }

  // contacts: [low, high] 32-bit halves of the frame's 62 contact bits.
  showContacts(contacts) {
    if (!this.patches || !contacts) return;
    if (this.patchContacts && this.patchContacts[0] === contacts[0] && this.patchContacts[1] === contacts[1]) return;
    this.patchContacts = contacts;
    let on = 0;
    for (let i = 0; i < this.patches.count; i++) {
      const lit = contactOn(contacts, i);
      this.patches.setColorAt(i, lit ? kPatchOn : kPatchOff);
      on += lit ? 1 : 0;
    }
    this.patches.instanceColor.needsUpdate = true;
    this.contactsShown = on;
    this.invalidateAll();
  }

  // A view's WebGL context is made the first time its canvas is on the page (a room's view mode hides two of its
  // three canvases; with a context for each, every screen of the room's browser test drew fewer frames per second).
  ensureRenderer(view) {
    if (view.renderer) return true;
    if (view.canvas.offsetParent === null) return false;
    const renderer = new THREE.WebGLRenderer({ canvas: view.canvas, antialias: !softwareRendering(), stencil: view.stencil });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    if (view.mid) {
      // Keep y <= 0 (three.js cuts away the side the plane's normal points away from).
      renderer.clippingPlanes = [new THREE.Plane().setFromNormalAndCoplanarPoint(
        this.toWorldDirection([0, -1, 0]).normalize(), this.toWorld([0, 0, 0]))];
    }
    view.renderer = renderer;
    return true;
  }

  placeCamera(view) {
    const { camera, controls, spec } = view;
    camera.position.copy(this.toWorld(spec.eye));
    camera.up.copy(this.toWorldDirection(spec.up));
    controls.target.copy(this.toWorld(spec.target));
    camera.lookAt(controls.target);
    controls.update();
    this.aimOccluder(view);
  }

  // The front view's camera sees the jaw's occluder (kOccluderLayer) while it looks within kOccluderMaxTurnDeg
  // of the front; the other views never do.
  aimOccluder(view) {
    if (view.name !== 'front') return;
    const front = this.toWorldDirection([1, 0, 0]).normalize();
    const looking = view.camera.position.clone().sub(view.controls.target).normalize();
    if (looking.dot(front) >= Math.cos(kOccluderMaxTurnDeg * Math.PI / 180)) view.camera.layers.enable(kOccluderLayer);
    else view.camera.layers.disable(kOccluderLayer);
  }

  resize(view) {
    const w = Math.max(1, view.canvas.clientWidth);
    const h = Math.max(1, view.canvas.clientHeight);
    if (!this.ensureRenderer(view)) return;
    view.renderer.setSize(w, h, false);
    view.camera.aspect = w / h;
    view.camera.updateProjectionMatrix();
    this.invalidate(view);
  }

  toWorld(pointMm) {
    return new THREE.Vector3(...pointMm).applyMatrix4(this.root.matrixWorld);
  }

  toWorldDirection(dir) {
    return new THREE.Vector3(...dir).transformDirection(this.root.matrixWorld);
  }

  view(name) {
    const view = this.views.find((v) => v.name === name);
    if (!view) throw new Error(`head: no view '${name}'`);
    return view;
  }

  mesh(part) {
    const mesh = this.meshes.get(part);
    if (!mesh) throw new Error(`head: no part '${part}' (parts: ${this.parts.join(', ')})`);
    return mesh;
  }

  // The part's position array (#V by 3, mm, node-local = EMA frame) for the caller to write into; call
  // partChanged(part) afterwards.
  positionArray(part) {
    return this.mesh(part).geometry.attributes.position.array;
  }

  partChanged(part) {
    if (part === 'tongue' && this.emphasisAround === 'apex') this.followApex();
    const geometry = this.mesh(part).geometry;
    geometry.attributes.position.needsUpdate = true;
    // Area-weighted vertex normals from the shared index: a few ms for all streamed parts, once per drawn frame.
    geometry.computeVertexNormals();
    this.invalidateAll();
  }

  // Rotates the rigid parts (jaw, lower teeth) by angleRad, right-handed about axis through hingeMm.
  setJawAngle(rigidParts, hingeMm, axis, angleRad) {
    const h = new THREE.Vector3(...hingeMm);
    const m = new THREE.Matrix4().makeTranslation(h.x, h.y, h.z)
      .multiply(new THREE.Matrix4().makeRotationAxis(new THREE.Vector3(...axis).normalize(), angleRad))
      .multiply(new THREE.Matrix4().makeTranslation(-h.x, -h.y, -h.z));
    for (const part of rigidParts) {
      const mesh = this.meshes.get(part);
      if (!mesh) continue;
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(m);
      mesh.matrixWorldNeedsUpdate = true;
    }
    this.invalidateAll();
  }

  // Current positions of a part in mm (EMA frame), rigid motion included; a new array.
  positionsOf(part) {
    const mesh = this.mesh(part);
    const out = Float32Array.from(mesh.geometry.attributes.position.array);
    if (mesh.matrixAutoUpdate) return out;
    const v = new THREE.Vector3();
    for (let i = 0; i < out.length; i += 3) {
      v.set(out[i], out[i + 1], out[i + 2]).applyMatrix4(mesh.matrix);
      out[i] = v.x; out[i + 1] = v.y; out[i + 2] = v.z;
    }
    return out;
  }

  setPartVisible(part, on) {
    this.mesh(part).visible = Boolean(on);
    this.invalidateAll();
  }

  setPartOpacity(part, alpha) {
    const mesh = this.mesh(part);
    const m = mesh.material;
    const a = Math.min(1, Math.max(0, Number(alpha)));
    const transparent = a < 1 || part === 'face';
    if (m.transparent !== transparent) m.needsUpdate = true; // switches the shader variant and render list
    m.transparent = transparent;
    m.opacity = a;
    // An opaque part writes depth; a see-through one must not, or it hides what it should let show through.
    m.depthWrite = !transparent;
    // Made fainter than its default, the jaw is asked to be looked through: its front-view occluder stops hiding.
    const occluder = mesh.getObjectByName('jaw_occluder');
    if (occluder) occluder.visible = a >= kDefaultOpacity.jaw;
    this.invalidateAll();
  }

  opacityOf(part) {
    return this.mesh(part).material.opacity;
  }

  // Draws the outline of part at the given positions (#V by 3, mm) in blue over this head, or removes it for
  // null: in pair mode, the other head's articulator where this head's own shows inside it.
  setGhost(part, positions) {
    let ghost = this.ghosts.get(part);
    if (positions === null || positions === undefined) {
      if (ghost) for (const mesh of Object.values(ghost)) mesh.visible = false;
      this.invalidateAll();
      return;
    }
    if (!ghost) ghost = this.createGhost(part);
    const inner = ghost.mask.geometry;
    const attribute = inner.attributes.position;
    if (positions.length !== attribute.array.length) {
      throw new Error(`head: ghost of ${part} needs ${attribute.array.length / 3} vertices, got ${positions.length / 3}`);
    }
    attribute.array.set(positions);
    attribute.needsUpdate = true;
    inner.computeVertexNormals();
    // The outline's surface: each vertex kGhostOutlineMm out along its normal.
    const n = inner.attributes.normal.array;
    const out = ghost.outline.geometry.attributes.position;
    for (let i = 0; i < positions.length; i++) out.array[i] = positions[i] + kGhostOutlineMm * n[i];
    out.needsUpdate = true;
    for (const mesh of Object.values(ghost)) mesh.visible = true;
    this.invalidateAll();
  }

  // Two meshes drawn after everything opaque, without depth test (so nothing hides them and they compete with no
  // surface for a pixel: the same frame draws the same pixels every time): the part as given marks its pixels in
  // the stencil (both faces: the mid view's cut leaves it open); the part grown by kGhostOutlineMm then draws in
  // blue where nothing is marked, which is a band around the part's silhouette. The mid view's caps leave the
  // stencil clear before them. Views without a stencil buffer see a third: the part as a flat see-through blue
  // silhouette, its front faces only.
  createGhost(part) {
    const source = this.mesh(part);
    const surface = () => {
      const geometry = new THREE.BufferGeometry();
      geometry.setIndex(source.geometry.index);
      geometry.setAttribute('position', source.geometry.attributes.position.clone());
      return geometry;
    };
    const flat = { depthWrite: false, depthTest: false, side: THREE.DoubleSide, stencilWrite: true };
    const mask = new THREE.Mesh(surface(), new THREE.MeshBasicMaterial({
      ...flat, colorWrite: false, stencilRef: 1, stencilFunc: THREE.AlwaysStencilFunc,
      stencilFail: THREE.ReplaceStencilOp, stencilZFail: THREE.ReplaceStencilOp, stencilZPass: THREE.ReplaceStencilOp,
    }));
    const outline = new THREE.Mesh(surface(), new THREE.MeshBasicMaterial({
      ...flat, color: kGhostColor, stencilRef: 1, stencilFunc: THREE.NotEqualStencilFunc,
    }));
    const silhouette = new THREE.Mesh(mask.geometry, new THREE.MeshBasicMaterial({
      color: kGhostColor, transparent: true, opacity: kSilhouetteOpacity, depthWrite: false, depthTest: false,
      side: THREE.FrontSide,
    }));
    for (const [mesh, name, order, layer] of [[mask, 'mask', 0, kOutlineLayer], [outline, 'outline', 1, kOutlineLayer],
      [silhouette, 'silhouette', 2, kSilhouetteLayer]]) {
      mesh.name = `${part}_ghost_${name}`;
      mesh.renderOrder = kGhostRenderOrder + 3 * this.ghosts.size + order;
      mesh.layers.set(layer);
      mesh.frustumCulled = false;
      source.parent.add(mesh);
    }
    const ghost = { mask, outline, silhouette };
    this.ghosts.set(part, ghost);
    return ghost;
  }

  // Draws parts (and their caps in the mid view) in the strong colour of pair mode's distinguishing articulator,
  // and every other part in its own colour again; [] or null for none. around 'apex': the tongue, if named, only
  // near its apex (kTipEmphasisMm), the rest of it in its own colour.
  setEmphasis(parts, around = null) {
    const strong = new Set(parts || []);
    const tipOnly = around === 'apex' && strong.has('tongue') && this.apexVertex !== undefined;
    for (const [name, mesh] of this.meshes) {
      mesh.userData.baseColor ??= mesh.material.color.clone();
      const local = tipOnly && name === 'tongue';
      const color = strong.has(name) && !local ? kEmphasisColor : mesh.userData.baseColor;
      mesh.material.color.copy(color);
      const cap = mesh.getObjectByName(`${name}_cap`);
      if (cap) cap.material.color.copy(color).multiplyScalar(kCapDarken);
      if (local || mesh.userData.tint) {
        for (const [m, darken] of [[mesh.material, 1], [cap?.material, kCapDarken]]) {
          if (m) tintNear(m, this.apexTint, kEmphasisColor.clone().multiplyScalar(darken), local);
        }
        mesh.userData.tint = local;
      }
    }
    this.emphasized = [...strong];
    this.emphasisAround = tipOnly ? 'apex' : null;
    if (tipOnly) this.followApex();
    this.invalidateAll();
  }

  // Moves the tip-only emphasis to where the tongue's apex is in the frame drawn.
  followApex() {
    const p = this.positionArray('tongue');
    const i = 3 * this.apexVertex;
    this.apexTint.value.set(p[i], p[i + 1], p[i + 2]);
  }

  resetView() {
    for (const view of this.views) {
      this.placeCamera(view);
      this.invalidate(view);
    }
  }

  // An EMA-frame point in mm → CSS pixels from the top-left of that view's canvas.
  project(viewName, pointMm) {
    const view = this.view(viewName);
    this.root.updateMatrixWorld(true);
    view.camera.updateMatrixWorld(true);
    const p = this.toWorld(pointMm).project(view.camera);
    return {
      x: ((p.x + 1) / 2) * view.canvas.clientWidth,
      y: ((1 - p.y) / 2) * view.canvas.clientHeight,
    };
  }

  invalidate(view) {
    view.dirty = true;
    this.requestRender();
  }

  invalidateAll() {
    for (const view of this.views) view.dirty = true;
    this.requestRender();
  }

  requestRender() {
    if (this.renderPending) return;
    this.renderPending = true;
    requestAnimationFrame(() => {
      this.renderPending = false;
      this.render();
    });
  }

  // Draws every view whose camera or content changed since it was last drawn and that is on the page: a
  // canvas hidden by CSS (a room's view mode shows one of three) stays dirty and is drawn once it shows (its
  // ResizeObserver invalidates it then).
  render() {
    for (const view of this.views) {
      if (!view.dirty || view.canvas.offsetParent === null || !this.ensureRenderer(view)) continue;
      view.dirty = false;
      this.headlight.position.copy(view.camera.position);
      this.headlight.target.position.copy(view.controls.target);
      this.headlight.target.updateMatrixWorld();
      const saved = this.applyViewOpacity(view.name);
      view.renderer.render(this.scene, view.camera);
      restoreMaterials(saved);
    }
  }

  // Each renderer always sees the same override, so its compiled shader variants stay valid.
  applyViewOpacity(viewName) {
    const saved = [];
    for (const [part, factor] of Object.entries(kViewOpacityFactor[viewName] || {})) {
      const m = this.meshes.get(part)?.material;
      if (!m) continue;
      saved.push({ m, opacity: m.opacity, transparent: m.transparent, depthWrite: m.depthWrite });
      m.opacity *= factor;
      m.transparent = true;
      m.depthWrite = false;
    }
    return saved;
  }

  dispose() {
    for (const view of this.views) {
      view.resizeObserver.disconnect();
      view.controls.dispose();
      view.renderer?.dispose();
      view.renderer?.forceContextLoss();
      view.canvas.remove();
    }
    this.views = [];
    this.scene.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    });
  }
}

// The stencil meshes of a part (added to its mesh) and the cap that draws where they leave the count non-zero.
function stencilCap(part, mesh, color, order) {
  for (const [side, op] of [[THREE.BackSide, THREE.IncrementWrapStencilOp], [THREE.FrontSide, THREE.DecrementWrapStencilOp]]) {
    const m = new THREE.MeshBasicMaterial({
      side, colorWrite: false, depthWrite: false, depthTest: false, stencilWrite: true,
      stencilFunc: THREE.AlwaysStencilFunc, stencilFail: op, stencilZFail: op, stencilZPass: op,
    });
    const counter = new THREE.Mesh(mesh.geometry, m);
    counter.name = `${part}_cap_stencil`;
    counter.renderOrder = order + (side === THREE.BackSide ? 0 : 1);
    counter.layers.set(kCapLayer);
    counter.frustumCulled = false;
    mesh.add(counter);
  }
  // The cap covers the part's rest extent in x and z and kCapMarginMm around it (its frames move it less
  // than that), not the whole view: a software rasterizer pays for every pixel a cap plane covers.
  mesh.geometry.computeBoundingBox();
  const { min, max } = mesh.geometry.boundingBox;
  return new THREE.Mesh(
    new THREE.PlaneGeometry(max.x - min.x + 2 * kCapMarginMm, max.z - min.z + 2 * kCapMarginMm).rotateX(Math.PI / 2)
      .translate((min.x + max.x) / 2, -kCapOffsetMm, (min.z + max.z) / 2),
    new THREE.MeshBasicMaterial({
      color, side: THREE.DoubleSide, stencilWrite: true, stencilRef: 0, stencilFunc: THREE.NotEqualStencilFunc,
      stencilFail: THREE.ZeroStencilOp, stencilZFail: THREE.ZeroStencilOp, stencilZPass: THREE.ZeroStencilOp,
    }));
}

// A rigid part's section at rest as a flat mesh in the cut plane (kSectionCapped), or null when the part does not
// reach the plane or is open where it cuts it (the stencil then caps it as any other part).
function sectionCap(mesh, color) {
  let regions;
  try {
    regions = midsagittalSection(mesh.geometry.attributes.position.array, mesh.geometry.index.array);
  } catch {
    return null;
  }
  if (!regions.length) return null;
  const path = (loop) => loop.map(([x, z]) => new THREE.Vector2(x, z));
  const shapes = regions.map(({ outer, holes }) => {
    const shape = new THREE.Shape(path(outer));
    shape.holes = holes.map((hole) => new THREE.Path(path(hole)));
    return shape;
  });
  // The shapes are drawn in x and y; turned about x, their y becomes z and they lie in the plane y = 0.
  const geometry = new THREE.ShapeGeometry(shapes).rotateX(Math.PI / 2).translate(0, -kSectionCapOffsetMm, 0);
  return new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color, side: THREE.DoubleSide }));
}

// True when WebGL runs on a CPU rasterizer (SwiftShader, llvmpipe: headless browsers, machines without a GPU
// driver). Multisampling there costs more than the rest of the frame, so those get no antialiasing.
let software = null;
function softwareRendering() {
  if (software !== null) return software;
  const gl = document.createElement('canvas').getContext('webgl2');
  const info = gl?.getExtension('WEBGL_debug_renderer_info');
  const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
  software = /swiftshader|llvmpipe|softpipe|software/i.test(name);
  gl?.getExtension('WEBGL_lose_context')?.loseContext();
  return software;
}

function restoreMaterials(saved) {
  for (const { m, opacity, transparent, depthWrite } of saved) Object.assign(m, { opacity, transparent, depthWrite });
}

// The index of the vertex with the largest x (the EMA frame's anterior) among positions (#V by 3).
function mostAnteriorVertex(positions) {
  let best = 0;
  for (let i = 3; i < positions.length; i += 3) if (positions[i] > positions[3 * best]) best = i / 3;
  return best;
}

// Colours the fragments of material within kTipEmphasisMm of centre.value (node-local mm: a part's own frame,
// which its cap shares) in color, fading to the material's own colour, while on; off, the material draws as
// before. The shader is patched once; on and off only set a uniform.
function tintNear(material, centre, color, on) {
  if (!material.userData.tint) {
    const uniforms = {
      tintCentre: centre,
      tintColor: { value: new THREE.Color() },
      tintRadii: { value: new THREE.Vector2(...kTipEmphasisMm) },
      tintOn: { value: 0 },
    };
    material.onBeforeCompile = (shader) => {
      Object.assign(shader.uniforms, uniforms);
      shader.vertexShader = `varying vec3 vTintPosition;\n${shader.vertexShader}`.replace('#include <begin_vertex>',
        '#include <begin_vertex>\n  vTintPosition = transformed;');
      shader.fragmentShader = ['uniform vec3 tintCentre;', 'uniform vec3 tintColor;', 'uniform vec2 tintRadii;',
        'uniform float tintOn;', 'varying vec3 vTintPosition;', shader.fragmentShader].join('\n')
        .replace('#include <color_fragment>', `#include <color_fragment>
  diffuseColor.rgb = mix(diffuseColor.rgb, tintColor,
                         tintOn * (1.0 - smoothstep(tintRadii.x, tintRadii.y, distance(vTintPosition, tintCentre))));`);
    };
    material.customProgramCacheKey = () => 'tint-near';
    material.needsUpdate = true;
    material.userData.tint = uniforms;
  }
  material.userData.tint.tintColor.value.copy(color);
  material.userData.tint.tintOn.value = on ? 1 : 0;
}

// The part meshes under the root node, by name. The glTF nodes each hold one single-primitive mesh, which
// GLTFLoader returns as a Mesh carrying the node's name, with the accessor's vertex order and index untouched
// (streamed frames address vertices by that order).
function collectParts(root) {
  const parts = new Map();
  for (const child of root.children) {
    if (child.isMesh) parts.set(child.name, child);
  }
  return parts;
}
