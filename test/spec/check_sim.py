#!/usr/bin/python3
"""dss simulate output vs DESIGN §4 field names and an independent ERFA forward model; id-only lookup."""
import os
import atexit, shutil, tempfile
import json, math, subprocess, sys
import numpy as np, erfa
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from synth import *
DSS = os.environ['DSS']  # the dss binary under test (set by ctest)
W = tempfile.mkdtemp(prefix='dss-spec-') + '/'
atexit.register(shutil.rmtree, W, True)
R = []
def check(n, ok, d=''):
    R.append(ok); print(('PASS ' if ok else 'FAIL ') + n + ('  -- ' + d if d else ''))
common = ['--config', W + 'cfg0.json', '--lat-deg', '43.6577', '--lon-deg', '-79.3788', '--h-m', '0', '--start', '2021-06-01T04:12:00Z',
          '--duration-s', '10', '--rate-hz', '1', '--plan', 'headings', '--headings-deg', '0', '90', '--tilt-deg', '3',
          '--sigma-star-arcsec', '0', '--sigma-incl-arcsec', '0', '--seed', '3']
open(W + 'cfg0.json', 'w').write('{}')
subprocess.run([DSS, 'simulate', '--log', W + 'sim.jsonl', '--truth', W + 'sim_truth.json'] + common, check=True, capture_output=True)
subprocess.run([DSS, 'simulate', '--log', W + 'sim_ids.jsonl', '--truth', W + 'sim_truth2.json', '--ids-only'] + common, check=True, capture_output=True)
lines = [json.loads(l) for l in open(W + 'sim.jsonl')]
# field names
allowed_top = {'t', 'stars', 'incl', 'q_si', 'orientation'}
probs = []
for l in lines:
    if not {'t', 'stars', 'incl'} <= set(l): probs.append('missing top keys %s' % set(l))
    for s in l['stars']:
        if not {'id', 'v', 'ra', 'dec'} <= set(s): probs.append('star keys %s' % set(s))
    if not {'x_deg', 'y_deg', 'temp_c'} <= set(l['incl']): probs.append('incl keys %s' % set(l['incl']))
check('M1 simulate log uses the §4 field names (t, stars[id,v,ra,dec,pmra,pmdec,plx,mag], incl{x_deg,y_deg,temp_c}, q_si, orientation)',
      not probs, '; '.join(probs[:3]) + ' top keys: %s' % sorted(lines[0].keys()))
# independent forward model: elevation of each star from v and the inclinometer vs ERFA atco13
worst = 0.0
for l in lines:
    tx, ty = math.radians(l['incl']['x_deg']), math.radians(l['incl']['y_deg'])
    nx = np.array([0, math.cos(tx), -math.sin(tx)]); ny = np.array([math.cos(ty), 0, math.sin(ty)])
    g = np.cross(nx, ny); g /= np.linalg.norm(g)
    y, mo, d, hh, mm, ss = parse_iso(l['t'])
    u1, u2 = erfa.dtf2d('UTC', y, mo, d, hh, mm, ss)
    for s in l['stars']:
        dec = math.radians(s['dec'])
        aob, zob, *_ = erfa.atco13(math.radians(s['ra']), dec, s.get('pmra', 0) * MAS2R / math.cos(dec), s.get('pmdec', 0) * MAS2R,
                                   s.get('plx', 0) / 1000, 0, u1, u2, 0, math.radians(-79.3788), math.radians(43.6577), 0.0, 0, 0, 0, 10, 0, 0.55)
        el_erfa = math.pi / 2 - zob
        el_v = math.asin(-np.dot(s['v'], g))
        worst = max(worst, abs(el_v - el_erfa) / AS2R)
check('M2 simulate (noise 0, no atmosphere) star elevations from v and incl (eq. 7 normals) agree with ERFA atco13', worst < 0.05,
      'worst |d elevation| = %.4f arcsec' % worst)
for name in ('sim.jsonl', 'sim_ids.jsonl'):
    p = subprocess.run([DSS, 'solve', '--log', W + name, '--config', W + 'cfg0.json'], capture_output=True, text=True)
    fx = [json.loads(x) for x in p.stdout.splitlines()]
    errs = [ne_error_m(f['lat_deg'], f['lon_deg'], 43.6577, -79.3788) for f in fx if f.get('valid')]
    ok = len(errs) == len(lines) and all(math.hypot(*e) < 1 for e in errs)
    check('M3 dss solve on %s (%s) recovers the site < 1 m' % (name, 'stars by id only -> built-in catalog' if 'ids' in name else 'ra/dec given'), ok,
          'max err %.3f m; %s' % (max(math.hypot(*e) for e in errs) if errs else -1, p.stderr.strip().splitlines()[-2][:200]))
# heading of the headings plan (0 and 90 deg)
p = subprocess.run([DSS, 'solve', '--log', W + 'sim.jsonl'], capture_output=True, text=True)
hd = sorted(set(round(json.loads(x).get('heading_deg', -1) % 360, 3) for x in p.stdout.splitlines()))
check('M4 heading_deg of the simulate "headings 0 90" plan with 3 deg tilt', len(hd) == 2 and abs(((hd[0] + 180) % 360) - 180) < 0.05 and abs(hd[1] - 90) < 0.05, str(hd))
# M5: a record giving ra/dec is used as it stands even when its id is a real catalog id
ids = [s['id'] for s in lines[0]['stars']]
ln, tr = frame("2021-06-01T04:12:00.250Z", Site(43.6577, -79.3788), psi_deg=30, seed=1, nstars=min(10, len(ids)))
for s, i in zip(ln['stars'], ids):
    s['id'] = i
open(W + 'm5.jsonl', 'w').write(json.dumps(ln) + '\n')
p = subprocess.run([DSS, 'solve', '--log', W + 'm5.jsonl'], capture_output=True, text=True)
f = json.loads(p.stdout)
e = ne_error_m(f['lat_deg'], f['lon_deg'], 43.6577, -79.3788) if f.get('valid') else (1e9, 0)
check('M5 ra/dec given with a real catalog id: the given ra/dec are used (site recovered)', math.hypot(*e) < 3, 'err %s m' % (e,))
# M6: conjugate q_si gives a different heading (the scalar-first Hamilton R(q) = C_SI reading is the one accepted)
q = ln['q_si']; ln['q_si'] = [q[0], -q[1], -q[2], -q[3]]
open(W + 'm6.jsonl', 'w').write(json.dumps(ln) + '\n')
p = subprocess.run([DSS, 'solve', '--log', W + 'm6.jsonl'], capture_output=True, text=True)
f2 = json.loads(p.stdout)
check('M6 conjugated q_si does not give the same heading (info: the tool reads q_si as R(q)=C_SI)', abs(((f2.get('heading_deg', 0) - 30) + 180) % 360 - 180) > 1,
      'heading with q: %.6f, with conj(q): %s' % (f['heading_deg'], f2.get('heading_deg')))
print('%d/%d PASS' % (sum(R), len(R)))
sys.exit(0 if all(R) else 1)
