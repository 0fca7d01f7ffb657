// The section of a closed triangle mesh by the midsagittal plane y = 0 (EMA mm), as flat regions to fill: the
// head view's cap of a rigid part (head_view.js), drawn once instead of by the stencil passes every frame.
//
// Every triangle with vertices on both sides of the plane (y < 0 and y >= 0: a vertex in the plane counts as on
// the kept side, so no triangle is cut twice) crosses it along one segment between two of its edges. A point
// where an edge crosses is named by the edge's two vertex indices, and on a closed surface each edge belongs to
// two triangles, one on each side of it, so the segments chain into closed loops; following the triangles' winding
// (the edge a segment leaves by is the edge the next triangle's segment starts from), all loops run the same way
// round the solid. A loop inside an odd number of others bounds a hole.

// positions: #V by 3 (x, y, z), index: #F by 3 vertex indices, counter-clockwise seen from outside. Returns the
// section as [{outer, holes}], each loop an array of [x, z] points (not repeating its first), outer loops with the
// loops directly inside them as holes; [] when the mesh does not reach the plane. Throws for a surface that is
// open where the plane cuts it (a loop that does not close).
export function midsagittalSection(positions, index) {
  const below = (v) => positions[3 * v + 1] < 0;
  const next = new Map(); // crossing edge key → the crossing edge key the section goes on to
  const point = new Map(); // crossing edge key → [x, z]
  for (let t = 0; t < index.length; t += 3) {
    // A triangle with a repeated vertex (a pole's) has no area, and its two copies of one edge would link the
    // edge's point to itself.
    if (index[t] === index[t + 1] || index[t + 1] === index[t + 2] || index[t + 2] === index[t]) continue;
    let leave = null;
    let enter = null;
    for (let k = 0; k < 3; k++) {
      const a = index[t + k];
      const b = index[t + ((k + 1) % 3)];
      if (below(a) === below(b)) continue;
      const key = a < b ? `${a} ${b}` : `${b} ${a}`;
      if (!point.has(key)) point.set(key, crossing(positions, a, b));
      if (below(a)) enter = key;
      else leave = key;
    }
    if (leave !== null) next.set(enter, leave);
  }
  const loops = [];
  const visited = new Set();
  for (const start of next.keys()) {
    if (visited.has(start)) continue;
    const loop = [];
    for (let key = start; !visited.has(key); key = next.get(key)) {
      if (!next.has(key)) throw new Error(`section: the surface is open at edge ${key}`);
      visited.add(key);
      loop.push(point.get(key));
    }
    if (loop.length >= 3) loops.push(loop);
  }
  return nest(loops);
}

// The point in y = 0 on the edge between vertices a and b (on opposite sides of it), as [x, z].
function crossing(positions, a, b) {
  const ya = positions[3 * a + 1];
  const s = ya / (ya - positions[3 * b + 1]);
  return [0, 2].map((d) => positions[3 * a + d] + s * (positions[3 * b + d] - positions[3 * a + d]));
}

// Loops grouped as regions: a loop inside an even number of others is an outer boundary, its holes the loops
// inside it and one level deeper.
function nest(loops) {
  const inside = (i, j) => i !== j && contains(loops[j], loops[i][0]);
  const depth = loops.map((_, i) => loops.filter((_, j) => inside(i, j)).length);
  return loops.flatMap((outer, j) => (depth[j] % 2 !== 0 ? [] : [{
    outer,
    holes: loops.filter((_, i) => depth[i] === depth[j] + 1 && inside(i, j)),
  }]));
}

// Is point p ([x, z]) inside the polygon loop (even-odd rule)?
function contains(loop, [px, pz]) {
  let inside = false;
  for (let i = 0, j = loop.length - 1; i < loop.length; j = i++) {
    const [xi, zi] = loop[i];
    const [xj, zj] = loop[j];
    if ((zi > pz) !== (zj > pz) && px < xj + ((pz - zj) * (xi - xj)) / (zi - zj)) inside = !inside;
  }
  return inside;
}
