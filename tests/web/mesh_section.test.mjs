// The midsagittal section of a closed mesh (web/js/mesh_section.js), read by node without a browser: on
// triangulated tori and spheres whose sections are known, the loops close, lie on the surface's cut and enclose
// the area of the exact section to within the tessellation's error (stated per case), with holes where the
// section has them.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { midsagittalSection } from '../../web/js/mesh_section.js';

// A closed surface from a parametric map over a u × v grid, both periodic (a torus) or v from pole to pole (a
// sphere: the poles' rings collapse to points, their triangles degenerate but still close the surface).
// Counter-clockwise seen from outside.
function grid(nu, nv, at, { poles = false } = {}) {
  const positions = [];
  const rows = poles ? nv + 1 : nv;
  for (let j = 0; j < rows; j++) for (let i = 0; i < nu; i++) positions.push(...at((2 * Math.PI * i) / nu, poles ? (Math.PI * j) / nv : (2 * Math.PI * j) / nv));
  const index = [];
  const id = (i, j) => (poles ? j : j % nv) * nu + (i % nu);
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) index.push(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1));
  }
  if (poles) weld(positions, index);
  return { positions: Float32Array.from(positions), index };
}

// Points at the same place become one vertex (a pole's ring), so that its edges are shared.
function weld(positions, index) {
  const first = new Map();
  const remap = [];
  for (let v = 0; v < positions.length / 3; v++) {
    const key = positions.slice(3 * v, 3 * v + 3).map((c) => c.toFixed(9)).join();
    if (!first.has(key)) first.set(key, v);
    remap.push(first.get(key));
  }
  for (let k = 0; k < index.length; k++) index[k] = remap[index[k]];
}

// A torus of radii R (to the tube's centre) and r about an axis through centre.
function torus(R, r, axis, centre = [0, 0, 0], n = [96, 48]) {
  return grid(n[0], n[1], (u, v) => {
    const ring = [(R + r * Math.cos(v)) * Math.cos(u), (R + r * Math.cos(v)) * Math.sin(u), r * Math.sin(v)];
    const p = axis === 'y' ? [ring[0], ring[2], ring[1]] : ring; // the axis along y or z
    return p.map((c, d) => c + centre[d]);
  });
}

function sphere(radius, centre, n = [96, 48]) {
  return grid(n[0], n[1], (u, v) => [radius * Math.sin(v) * Math.cos(u), radius * Math.sin(v) * Math.sin(u), radius * Math.cos(v)]
    .map((c, d) => c + centre[d]), { poles: true });
}

function area(loop) {
  let a = 0;
  for (let i = 0, j = loop.length - 1; i < loop.length; j = i++) a += loop[j][0] * loop[i][1] - loop[i][0] * loop[j][1];
  return Math.abs(a) / 2;
}

const regionArea = ({ outer, holes }) => area(outer) - holes.reduce((s, h) => s + area(h), 0);

test('a torus lying across the plane (axis along y) is cut in a ring: one outer loop, one hole', () => {
  const { positions, index } = torus(20, 6, 'y', [-30, 0.3, -10]);
  const section = midsagittalSection(positions, index);
  assert.equal(section.length, 1);
  assert.equal(section[0].holes.length, 1);
  // The plane is 0.3 mm off the tube's middle circle: the ring's radii are those of the torus's widest and
  // narrowest circles at that height, sqrt(r² − 0.3²) from R. The 96-gon inscribed in a circle has 0.07 % less area.
  const half = Math.sqrt(36 - 0.09);
  const want = Math.PI * ((20 + half) ** 2 - (20 - half) ** 2);
  const got = regionArea(section[0]);
  assert.ok(Math.abs(got - want) / want < 0.005, `ring area ${got.toFixed(1)} mm², want ${want.toFixed(1)}`);
  for (const [x, z] of section[0].outer) assert.ok(Math.abs(Math.hypot(x + 30, z + 10) - (20 + half)) < 0.1, `outer point ${x}, ${z}`);
  for (const [x, z] of section[0].holes[0]) assert.ok(Math.abs(Math.hypot(x + 30, z + 10) - (20 - half)) < 0.1, `hole point ${x}, ${z}`);
});

test('a torus standing across the plane (axis along z) is cut in two discs, and a sphere in one', () => {
  const two = midsagittalSection(...Object.values(torus(20, 6, 'z')));
  assert.equal(two.length, 2);
  for (const region of two) {
    assert.equal(region.holes.length, 0);
    // Each disc is a cut of the tube (radius 6) across the tessellation's rings: within 2 % of π r².
    assert.ok(Math.abs(regionArea(region) - Math.PI * 36) / (Math.PI * 36) < 0.02, `disc area ${regionArea(region)}`);
  }
  const one = midsagittalSection(...Object.values(sphere(10, [5, -4, 2])));
  assert.equal(one.length, 1);
  const want = Math.PI * (100 - 16); // the small circle 4 mm from the centre
  assert.ok(Math.abs(regionArea(one[0]) - want) / want < 0.02, `sphere section ${regionArea(one[0])}, want ${want}`);
});

test('a mesh that does not reach the plane has no section; one open where the plane cuts it throws', () => {
  assert.deepEqual(midsagittalSection(...Object.values(sphere(5, [0, -20, 0]))), []);
  const { positions, index } = torus(20, 6, 'y');
  const y = (t, k) => positions[3 * index[t + k] + 1];
  const cut = index.findIndex((_, t) => t % 3 === 0 && Math.min(y(t, 0), y(t, 1), y(t, 2)) < 0 && Math.max(y(t, 0), y(t, 1), y(t, 2)) >= 0);
  assert.ok(cut >= 0);
  assert.throws(() => midsagittalSection(positions, [...index.slice(0, cut), ...index.slice(cut + 3)]), /open at edge/);
});
