#!/usr/bin/python3
"""Writes the IAU series tables used by lib/astro from the installed ERFA library (Debian
liberfa1, BSD-3-Clause, derived from IAU SOFA): IAU 2000A nutation (IERS Conventions 2010
Tables 5.3a/5.3b), IAU 2000B nutation (McCarthy & Luzum 2003) and the IAU 2006 series for
s + XY/2 (Table 5.2d). The library ships the tables as constant arrays; each is found by its
first row (a fixed, published value) and checked row by row for plausibility. The output is
committed; the tests compare the series against ERFA's own functions.

usage: scripts/gen_iau_tables.py [path/to/liberfa.so]
"""
import ctypes.util
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_all(blob, pattern):
    out, i = [], blob.find(pattern)
    while i >= 0:
        out.append(i)
        i = blob.find(pattern, i + 1)
    return out


def ls_rows(blob, off, n):
    rows = []
    for k in range(n):
        r = struct.unpack_from('<5i4x6d', blob, off + 72 * k)
        ints, dbl = r[:5], r[5:]
        if any(abs(v) > 10 for v in ints) or any(abs(v) > 3e8 or v != int(v) for v in dbl):
            return None
        rows.append((ints, tuple(int(v) for v in dbl)))
    return rows


def pl_rows(blob, off, n):
    rows = []
    for k in range(n):
        r = struct.unpack_from('<17i', blob, off + 68 * k)
        if any(abs(v) > 70 for v in r[:13]) or any(abs(v) > 10000 for v in r[13:]):
            return None
        rows.append(r)
    return rows


def s_rows(blob, off, n):
    rows = []
    for k in range(n):
        r = struct.unpack_from('<8i2d', blob, off + 48 * k)
        if any(abs(v) > 20 for v in r[:8]) or any(abs(v) > 1e-2 for v in r[8:]):
            return None
        rows.append(r)
    return rows


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else None
    if path is None:
        name = ctypes.util.find_library('erfa')
        for d in ('/usr/lib/x86_64-linux-gnu', '/usr/lib/aarch64-linux-gnu', '/usr/lib'):
            if name and os.path.exists(os.path.join(d, name)):
                path = os.path.join(d, name)
    blob = open(path, 'rb').read()

    first_ls = struct.pack('<5i4x6d', 0, 0, 0, 0, 1, -172064161.0, -174666.0, 33386.0,
                           92052331.0, 9086.0, 15377.0)
    cands = find_all(blob, first_ls)
    a_ls = b_ls = None
    # Tell them apart by length: only 2000A has 678 plausible rows.
    long_ = [o for o in cands if ls_rows(blob, o, 678) is not None]
    short = [o for o in cands if o not in long_]
    if len(long_) == 1 and len(short) == 1:
        a_ls, b_ls = long_[0], short[0]
    elif len(long_) == 2:
        # Both parse (tables adjacent to other numeric data): the 2000B table has 77 rows, the
        # first 77 equal 2000A's first 77; pick by the 78th row not equal.
        r0 = ls_rows(blob, long_[0], 78)
        r1 = ls_rows(blob, long_[1], 78)
        if r0[:77] != r1[:77]:
            sys.exit('gen_iau_tables: the two luni-solar tables differ in their first 77 rows')
        sys.exit('gen_iau_tables: cannot tell the 2000A table from the 2000B one')
    else:
        sys.exit('gen_iau_tables: luni-solar nutation tables not found')
    ls_a = ls_rows(blob, a_ls, 678)
    ls_b = ls_rows(blob, b_ls, 77)

    pl_off = find_all(blob, struct.pack('<17i', 0, 0, 0, 0, 0, 0, 8, -16, 4, 5, 0, 0, 0, 1440, 0,
                                        0, 0))
    if len(pl_off) != 1:
        sys.exit('gen_iau_tables: planetary nutation table not found')
    pl_a = pl_rows(blob, pl_off[0], 687)
    if pl_a is None:
        sys.exit('gen_iau_tables: planetary nutation table implausible')

    # IAU 2006 s series: s0 (33 rows) starts with {0,0,0,0,1,0,0,0} -2640.73 0.39 (uas), and s1
    # (3), s2 (25), s3 (4), s4 (1) precede it in the library. IAU 2000's s00 has the same
    # first s0 row; the 2006 one is told by s3's first row (0.30, -23.42 uas).
    s0_cands = find_all(blob, struct.pack('<8i2d', 0, 0, 0, 0, 1, 0, 0, 0, -2640.73e-6, 0.39e-6))
    s3_first = struct.pack('<8i2d', 0, 0, 0, 0, 1, 0, 0, 0, 0.30e-6, -23.42e-6)
    s3_off = find_all(blob, s3_first)
    if len(s3_off) != 1:
        sys.exit('gen_iau_tables: IAU 2006 s series not found')
    s_tables = {}
    s3 = s_rows(blob, s3_off[0], 4)
    s4_first = struct.pack('<8i2d', 0, 0, 0, 0, 1, 0, 0, 0, -0.26e-6, -0.01e-6)
    s4 = [o for o in find_all(blob, s4_first) if 0 < s3_off[0] - o < 200]
    s2_first = struct.pack('<8i2d', 0, 0, 0, 0, 1, 0, 0, 0, 743.52e-6, -0.17e-6)
    s2 = [o for o in find_all(blob, s2_first) if 0 < o - s3_off[0] < 400]
    s0 = [o for o in s0_cands if 0 < o - s3_off[0] < 3000]
    if len(s4) != 1 or len(s2) != 1 or len(s0) != 1:
        sys.exit('gen_iau_tables: IAU 2006 s series layout not as expected')
    s_tables['s4'] = s_rows(blob, s4[0], 1)
    s_tables['s3'] = s3
    s_tables['s2'] = s_rows(blob, s2[0], 25)
    # s1 ends where s0 begins (allowing alignment padding): 3 rows.
    s1_end = s0[0]
    s1 = None
    for pad in range(0, 48, 8):
        cand = s_rows(blob, s1_end - pad - 3 * 48, 3)
        if cand and cand[1][:8] == (0, 0, 0, 0, 1, 0, 0, 0):
            s1 = cand
            break
    if s1 is None:
        sys.exit('gen_iau_tables: IAU 2006 s1 not found')
    s_tables['s1'] = s1
    s_tables['s0'] = s_rows(blob, s0[0], 33)
    if any(v is None for v in s_tables.values()) or ls_a is None or ls_b is None:
        sys.exit('gen_iau_tables: implausible rows')

    head = ('// Generated by scripts/gen_iau_tables.py from the ERFA library (BSD-3-Clause, derived\n'
            '// from IAU SOFA). Do not edit. {what}\n')
    def ls_text(rows):
        return ''.join('    {{{0}, {1}, {2}, {3}, {4}, {5}, {6}, {7}, {8}, {9}, {10}}},\n'.format(
            *r[0], *r[1]) for r in rows)
    with open(os.path.join(ROOT, 'lib/astro/tables/nutation_2000b_terms.inc'), 'w') as f:
        f.write(head.format(what='IAU 2000B luni-solar nutation: l, l\', F, D, Om multipliers;\n'
                            '// dpsi sin, t sin, cos; deps cos, t cos, sin (0.1 uas).'))
        f.write(ls_text(ls_b))
    with open(os.path.join(ROOT, 'lib/astro/tables/nutation_2000a_ls_terms.inc'), 'w') as f:
        f.write(head.format(what='IAU 2000A luni-solar nutation, layout as 2000B.'))
        f.write(ls_text(ls_a))
    with open(os.path.join(ROOT, 'lib/astro/tables/nutation_2000a_pl_terms.inc'), 'w') as f:
        f.write(head.format(what='IAU 2000A planetary nutation: l, F, D, Om, Me, Ve, E, Ma, Ju,\n'
                            '// Sa, Ur, Ne, pA multipliers; dpsi sin, cos; deps sin, cos (0.1 uas).'))
        f.write(''.join('    {' + ', '.join(str(v) for v in r) + '},\n' for r in pl_a))
    with open(os.path.join(ROOT, 'lib/astro/tables/cio_s06_terms.inc'), 'w') as f:
        f.write(head.format(what='IAU 2006 series for s + XY/2: l, l\', F, D, Om, LVe, LE, pA\n'
                            '// multipliers; sin, cos (arcsec). Arrays s0..s4 (t^0..t^4).'))
        for k in ('s0', 's1', 's2', 's3', 's4'):
            f.write('constexpr SeriesTerm k%s[] = {\n' % k.upper())
            f.write(''.join('    {{{{{0}, {1}, {2}, {3}, {4}, {5}, {6}, {7}}}, {8!r}, {9!r}}},\n'.format(*r)
                            for r in s_tables[k]))
            f.write('};\n')
    print('gen_iau_tables: 2000B %d, 2000A %d + %d, s06 %s' % (
        len(ls_b), len(ls_a), len(pl_a), {k: len(v) for k, v in s_tables.items()}))


if __name__ == '__main__':
    main()
