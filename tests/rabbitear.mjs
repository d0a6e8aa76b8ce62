// Rabbit Ear (npm rabbit-ear, an origami library independent of Foldlings and of Origami
// Simulator) reads a FOLD export and builds its topology from it (`populate`: vertices_faces,
// edges_faces, faces_faces): it must keep the file's faces, find every face counter-clockwise
// (`makeFacesWinding`), give each fold two faces and each border one, and agree with itself.
// (Its own fold of the crease pattern, makeVerticesCoordsFolded, is not compared: it turns a
// face about the first two vertices it shares with its parent, which is not a fold when two
// faces meet along several pieces, as the backdrop and the base do beside every pop-up.)
//   RABBIT_EAR_DIR=DIR node tests/rabbitear.mjs FILE.fold
// Prints one JSON line; exit 0 agrees, 1 disagrees, 2 cannot read it. RABBIT_EAR_DIR: the
// folder whose node_modules holds rabbit-ear.
import fs from 'fs';
import { createRequire } from 'module';
const require = createRequire(process.env.RABBIT_EAR_DIR ? process.env.RABBIT_EAR_DIR + '/' : import.meta.url);
const ear = require('rabbit-ear');

const path = process.argv[2];
let fold;
try { fold = JSON.parse(fs.readFileSync(path, 'utf8')); } catch (e) { console.log(JSON.stringify({ file: path, error: String(e) })); process.exit(2); }
const frame = (fold.file_frames || []).find(f => (f.frame_classes || []).includes('foldedForm'));
if (!frame) { console.log(JSON.stringify({ file: path, error: 'no foldedForm frame' })); process.exit(2); }
const want = frame.vertices_coords;

const g = ear.graph.populate(structuredClone({
  vertices_coords: fold.vertices_coords, edges_vertices: fold.edges_vertices,
  edges_assignment: fold.edges_assignment, edges_foldAngle: fold.edges_foldAngle,
  faces_vertices: fold.faces_vertices,
}));
const problems = [];
if (g.faces_vertices.length !== fold.faces_vertices.length) problems.push(`faces: ${g.faces_vertices.length} for the file's ${fold.faces_vertices.length}`);
const winding = ear.graph.makeFacesWinding(g);
const cw = winding.filter(w => !w).length;
if (cw) problems.push(`${cw} faces run clockwise`);
g.edges_faces.forEach((fs, e) => {
  const n = fs.filter(f => f != null).length;
  const a = g.edges_assignment[e];
  const expect = a === 'M' || a === 'V' ? 2 : 1;
  if (n !== expect && problems.length < 10) problems.push(`edge ${e} (${a}) has ${n} faces, not ${expect}`);
});

// faces_faces is symmetric: two faces are neighbours of each other or of neither.
g.faces_faces.forEach((ns, f) => ns.forEach(n => {
  if (n != null && !g.faces_faces[n].includes(f) && problems.length < 10) problems.push(`face ${f} neighbours ${n}, not back`);
}));
// Every edge's faces hold both its ends.
g.edges_faces.forEach((fs, e) => fs.forEach(f => {
  if (f != null && !g.edges_vertices[e].every(v => g.faces_vertices[f].includes(v)) && problems.length < 10) problems.push(`edge ${e} is given face ${f}, which does not hold it`);
}));
const ok = problems.length === 0;
console.log(JSON.stringify({ file: path, agrees: ok, faces: g.faces_vertices.length, edges: g.edges_vertices.length, problems }));
process.exit(ok ? 0 : 1);
