// hexnav export's GeoJSON of a flown, imported QGroundControl plan (tests/geo/run.sh makes it).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { getIssues } from '@placemarkio/check-geojson';

const dir = process.env.HEXNAV_GEO_DIR;
if (!dir) throw new Error('HEXNAV_GEO_DIR is not set: run tests/geo/run.sh');
const text = readFileSync(join(dir, 'mission.geojson'), 'utf8');
const doc = JSON.parse(text);
const plan = JSON.parse(readFileSync(join(dir, 'source.plan'), 'utf8'));
const byKind = (kind) => doc.features.filter((f) => f.properties.kind === kind);

// Twice the signed area of a ring in (lon, lat): > 0 counter-clockwise (RFC 7946's right-hand rule).
const area2 = (ring) => ring.slice(0, -1).reduce((a, p, i) => a + p[0] * ring[i + 1][1] - ring[i + 1][0] * p[1], 0);
const inside = ([x, y], ring) => {
  let c = false;
  for (let i = 0; i + 1 < ring.length; ++i) {
    const [ax, ay] = ring[i];
    const [bx, by] = ring[i + 1];
    if ((ay > y) !== (by > y) && x < ax + ((y - ay) * (bx - ax)) / (by - ay)) c = !c;
  }
  return c;
};
const positions = (g) => (g.type === 'Point' ? [g.coordinates] : g.type === 'LineString' ? g.coordinates : g.coordinates.flat());
// Problems our own checks find (the validator checks structure, not winding or ranges).
const problems = (d) => {
  const out = [];
  for (const f of d.features) {
    for (const [lon, lat] of positions(f.geometry)) {
      if (!(lon >= -180 && lon <= 180 && lat >= -90 && lat <= 90)) out.push(`${f.properties.name}: [${lon}, ${lat}] out of range`);
    }
    if (f.geometry.type === 'Polygon') {
      const ring = f.geometry.coordinates[0];
      if (JSON.stringify(ring[0]) !== JSON.stringify(ring.at(-1))) out.push(`${f.properties.name}: ring not closed`);
      if (!(area2(ring) > 0)) out.push(`${f.properties.name}: exterior ring not counter-clockwise`);
    }
  }
  return out;
};

test('mission.geojson is valid RFC 7946 for @placemarkio/check-geojson', () => {
  assert.deepEqual(getIssues(text), []);
  assert.equal(doc.type, 'FeatureCollection');
});

test('rings are closed and counter-clockwise, positions in range; the checks catch a clockwise ring', () => {
  assert.deepEqual(problems(doc), []);
  const spoiled = structuredClone(doc);
  const poly = spoiled.features.find((f) => f.geometry.type === 'Polygon');
  poly.geometry.coordinates[0].reverse();
  assert.equal(problems(spoiled).length, 1);
});

test('positions are [longitude, latitude]: the start is at the plan\'s home, the goal at its last waypoint', () => {
  const [homeLat, homeLon] = plan.mission.plannedHomePosition;
  const [start] = byKind('start');
  // The start is the centre of the home's cell (100 m cells: within 0.001 deg).
  assert.ok(Math.abs(start.geometry.coordinates[0] - homeLon) < 0.001, `start lon ${start.geometry.coordinates[0]} vs ${homeLon}`);
  assert.ok(Math.abs(start.geometry.coordinates[1] - homeLat) < 0.001, `start lat ${start.geometry.coordinates[1]} vs ${homeLat}`);
  const last = plan.mission.items.filter((i) => i.command === 16).at(-1);
  const [goal] = byKind('goal');
  assert.ok(Math.abs(goal.geometry.coordinates[0] - last.params[5]) < 0.001);
  assert.ok(Math.abs(goal.geometry.coordinates[1] - last.params[4]) < 0.001);
});

test('the flown trajectory lies inside the inclusion fence and outside every exclusion polygon', () => {
  const [area] = byKind('flight_area');
  const obstacles = byKind('obstacle');
  const [trajectory] = byKind('trajectory');
  assert.ok(trajectory.geometry.coordinates.length > 100);
  assert.equal(obstacles.length, 3);  // two polygons, one circle
  for (const p of trajectory.geometry.coordinates) {
    assert.ok(inside(p, area.geometry.coordinates[0]), `trajectory point ${p} outside the flight area`);
    for (const o of obstacles) assert.ok(!inside(p, o.geometry.coordinates[0]), `trajectory point ${p} inside ${o.properties.name}`);
  }
  // The check is not vacuous: a point outside the area fails it.
  assert.ok(!inside([plan.geoFence.polygons[0].polygon[0][1] - 0.01, plan.geoFence.polygons[0].polygon[0][0]], area.geometry.coordinates[0]));
});

test('plan.plan is a QGroundControl plan whose waypoints end at the goal', () => {
  const out = JSON.parse(readFileSync(join(dir, 'plan.plan'), 'utf8'));
  assert.equal(out.fileType, 'Plan');
  assert.equal(out.version, 1);
  const items = out.mission.items;
  assert.ok(items.length >= 1);
  for (const i of items) assert.equal(i.command, 16);
  const [goal] = byKind('goal');
  assert.ok(Math.abs(items.at(-1).params[5] - goal.geometry.coordinates[0]) < 1e-7);
  assert.ok(Math.abs(items.at(-1).params[4] - goal.geometry.coordinates[1]) < 1e-7);
  assert.equal(out.geoFence.polygons.length, 3);
  assert.equal(out.geoFence.circles.length, 1);
});

test('mission.kml is KML 2.2 with lon,lat,alt coordinates', () => {
  const kml = readFileSync(join(dir, 'mission.kml'), 'utf8');
  assert.match(kml, /<kml xmlns="http:\/\/www.opengis.net\/kml\/2.2">/);
  const [start] = byKind('start');
  const m = kml.match(/<name>start<\/name><Point><altitudeMode>relativeToGround<\/altitudeMode><coordinates>([-0-9.]+),([-0-9.]+),([0-9.]+)</);
  assert.ok(m);
  assert.ok(Math.abs(Number(m[1]) - start.geometry.coordinates[0]) < 1e-7);
  assert.ok(Math.abs(Number(m[2]) - start.geometry.coordinates[1]) < 1e-7);
});
