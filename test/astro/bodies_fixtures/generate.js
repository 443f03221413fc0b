// Writes test/data/bodies/astronomy_engine.json: the IAU rotation elements (RotationAxis) and the
// barycentric states (BaryState) of Mars and the Moon from the npm package astronomy-engine,
// the reference the body models are checked against (docs/bodies.md). Run from this directory:
//   npm ci && node generate.js
// Every time given to astronomy-engine is a TDB day count since J2000.0 passed through
// AstroTime.FromTerrestrialTime (never a JS Date: a Date brings its own Delta T).
'use strict';
const fs = require('fs');
const path = require('path');
const Astronomy = require('astronomy-engine');

const kVersion = JSON.parse(fs.readFileSync(
    path.join(__dirname, 'node_modules', 'astronomy-engine', 'package.json'), 'utf8')).version;

// TDB day count of a UTC calendar instant, without a JS Date: Julian day number (Fliegel and
// Van Flandern), TAI - UTC = 37 s (every epoch here is after 2017-01-01), TT = TAI + 32.184 s,
// TDB - TT from its two largest periodic terms (Astronomical Almanac; < 30 us error).
function tdbDaysFromUtc(y, mo, d, h, mi, s) {
  if (y < 2017) throw new Error('epochs must be after 2017-01-01 (TAI - UTC = 37 s)');
  const a = Math.floor((14 - mo) / 12), yy = y + 4800 - a, mm = mo + 12 * a - 3;
  const jdn = d + Math.floor((153 * mm + 2) / 5) + 365 * yy + Math.floor(yy / 4) -
              Math.floor(yy / 100) + Math.floor(yy / 400) - 32045;
  const ttDays = (jdn - 2451545) + (h - 12) / 24 + mi / 1440 + (s + 37 + 32.184) / 86400;
  const g = (357.53 + 0.98560028 * ttDays) * Math.PI / 180;
  return ttDays + (0.001657 * Math.sin(g) + 0.000014 * Math.sin(2 * g)) / 86400;
}

function rotation(body, tdbDays) {
  const a = Astronomy.RotationAxis(body, Astronomy.AstroTime.FromTerrestrialTime(tdbDays));
  return {ra_deg: a.ra * 15, dec_deg: a.dec, w_deg: a.spin};  // RotationAxis ra is in hours
}

function state(body, tdbDays) {
  const s = Astronomy.BaryState(body, Astronomy.AstroTime.FromTerrestrialTime(tdbDays));
  return {pos_au: [s.x, s.y, s.z], vel_au_per_day: [s.vx, s.vy, s.vz]};
}

function entry(body, tdbDays) {
  return Object.assign({tdb_days: tdbDays}, rotation(body, tdbDays), state(body, tdbDays),
                       {sun_pos_au: state(Astronomy.Body.Sun, tdbDays).pos_au});
}

// 2000-2050: 300 epochs, a regular grid with a deterministic irrational offset.
const kSpanDays = 18262.5;
const grid = [];
for (let k = 0; k < 300; ++k) grid.push(kSpanDays * ((k + (0.5 * Math.SQRT2) % 1) / 300));

// The end-to-end epochs (UTC), each with a second entry 60 s later for the rotation rate.
const kEpochs = {  // inside the built-in leap-second table (2017-01-01 to its expiry in 2026)
  mars: ['2018-08-01T02:00:00', '2020-02-14T17:30:00', '2021-05-21T09:15:00',
         '2023-01-29T22:45:00', '2025-08-08T12:00:00'],
  moon: ['2019-05-18T04:00:00', '2022-10-01T19:20:00', '2024-02-11T07:40:00'],
};

function epochEntries(body, utcList) {
  return utcList.map((utc) => {
    const m = /^(\d+)-(\d+)-(\d+)T(\d+):(\d+):(\d+)$/.exec(utc).slice(1).map(Number);
    const tdb = tdbDaysFromUtc(...m);
    return {utc: utc + 'Z', at: entry(body, tdb), later: entry(body, tdb + 60 / 86400)};
  });
}

const out = {
  source: `astronomy-engine ${kVersion} (npm), RotationAxis and BaryState (EQJ, au, au/day)`,
  mars: {grid: grid.map((d) => entry(Astronomy.Body.Mars, d)),
         epochs: epochEntries(Astronomy.Body.Mars, kEpochs.mars)},
  moon: {grid: grid.map((d) => entry(Astronomy.Body.Moon, d)),
         epochs: epochEntries(Astronomy.Body.Moon, kEpochs.moon)},
};
const file = path.join(__dirname, '..', '..', 'data', 'bodies', 'astronomy_engine.json');
fs.writeFileSync(file, JSON.stringify(out, null, 1) + '\n');
console.log(`wrote ${file}`);
