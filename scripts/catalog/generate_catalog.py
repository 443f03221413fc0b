#!/usr/bin/python3
"""Generates the built-in star catalog table from KStars' stars.dat.

stars.dat (Debian package kstars-data, usr/share/kstars/stars.dat) is a fixed-column text file
derived from Hipparcos and Tycho (J2000.0, ICRS), one star a line, sorted by magnitude:

    064508.92 -164258.0 -000546.0-001223.100379.2 -1.4400.01A0 1            , alp CMa, Sirius
    cols  0-8   RA   hhmmss.ss          (0.01 s of time   = 150 mas * cos(dec) on the sky)
          10-18 Dec  sddmmss.s          (0.1 arcsec       = 100 mas)
          20-28 pmRA mu_alpha cos(delta), mas/yr, s000000.0   (0.1 mas/yr)
          29-37 pmDec mas/yr, s000000.0                       (0.1 mas/yr)
          38-44 parallax, mas, 00000.0                        (0.1 mas)
          46-50 V magnitude, e.g. -1.44 or 00.03              (0.01 mag)
          51-   B-V, spectral type, multiplicity flag, variability, names (not used)

Every value is converted exactly to integers (0.01 s of RA, 0.1" of Dec, 0.1 mas/yr, 0.1 mas,
0.01 mag) and packed as described in lib/catalog/packed_star.hpp (motions and parallaxes too large
for the record go to an exception table, exactly); ids follow lib/catalog/catalog.hpp. A malformed line
or a value the packing cannot hold stops the generator with the line number.

Usage: generate_catalog.py STARS_DAT OUT_CPP --vmax V --variant NAME
"""

import argparse
import re
import sys

MAS_PER_CELL = 36000  # 0.01 degree
ZONES = 18000
RA_CELLS = 36000
BANDS = 180
CELLS_PER_BAND = 100
DEC_OFFSET_MAS = 324_000_000
RA_FULL_MAS = 1_296_000_000

LINE = re.compile(
    r"(?P<rah>\d\d)(?P<ram>\d\d)(?P<ras>\d\d)\.(?P<rasf>\d\d) "
    r"(?P<decsign>[+-])(?P<decd>\d\d)(?P<decm>\d\d)(?P<decs>\d\d)\.(?P<decsf>\d) "
    r"(?P<pmra>[+-]\d{6}\.\d)(?P<pmdec>[+-]\d{6}\.\d)(?P<plx>\d{5}\.\d) "
    r"(?P<mag>[ +-]?\d{1,2}\.\d\d)"
)


class CatalogError(Exception):
    pass


def tenths(text):
    """'-000546.0' -> -5460, exactly."""
    sign = -1 if text[0] == "-" else 1
    digits = text.lstrip("+-").replace(".", "")
    return sign * int(digits)


def hundredths(text):
    text = text.strip()
    sign = -1 if text.startswith("-") else 1
    whole, frac = text.lstrip("+-").split(".")
    return sign * (int(whole) * 100 + int(frac))


def parse(path):
    stars = []
    with open(path, "r", encoding="latin-1") as f:
        for lineno, line in enumerate(f, start=1):
            if line.startswith("#") or not line.strip():
                continue
            m = LINE.match(line)
            if not m:
                raise CatalogError(f"{path}:{lineno}: malformed star line: {line.rstrip()!r}")
            g = m.groupdict()
            h, mi, s, sf = int(g["rah"]), int(g["ram"]), int(g["ras"]), int(g["rasf"])
            # A dozen lines carry seconds rounded up to "60.00" (e.g. kap Cas, 003260.00): the
            # value is still exact as a sum, so it is accepted and carried.
            if h > 23 or mi > 59 or s > 60 or (s == 60 and sf != 0):
                raise CatalogError(f"{path}:{lineno}: RA out of range")
            ra_cs = ((h * 60 + mi) * 60 + s) * 100 + sf  # centiseconds of time
            ra_mas = (ra_cs * 150) % RA_FULL_MAS
            dd, dm, ds, dsf = int(g["decd"]), int(g["decm"]), int(g["decs"]), int(g["decsf"])
            if dd > 90 or dm > 59 or ds > 59:
                raise CatalogError(f"{path}:{lineno}: Dec out of range")
            dec_mas = ((dd * 60 + dm) * 60 + ds) * 1000 + dsf * 100
            if g["decsign"] == "-":
                dec_mas = -dec_mas
            if abs(dec_mas) > DEC_OFFSET_MAS:
                raise CatalogError(f"{path}:{lineno}: |Dec| > 90 deg")
            stars.append(
                dict(
                    line=lineno,
                    ra_mas=ra_mas,
                    dec_mas=dec_mas,
                    pmra=tenths(g["pmra"]),
                    pmdec=tenths(g["pmdec"]),
                    plx=tenths(g["plx"]),
                    mag=hundredths(g["mag"]),
                )
            )
    if not stars:
        raise CatalogError(f"{path}: no stars")
    return stars


def zone_of(dec_mas):
    return min((dec_mas + DEC_OFFSET_MAS) // MAS_PER_CELL, ZONES - 1)


def make_id(zone, ra_cell, rank):
    return (((zone // CELLS_PER_BAND) * RA_CELLS + ra_cell) * CELLS_PER_BAND + zone % CELLS_PER_BAND) * 4 + rank


def assign_ids(stars):
    """Rank within each 0.01 deg cell, brightest first, over the whole source (so every table
    built from it gives a star the same id)."""
    cells = {}
    for st in stars:
        st["zone"] = zone_of(st["dec_mas"])
        st["ra_cell"] = st["ra_mas"] // MAS_PER_CELL
        cells.setdefault((st["zone"], st["ra_cell"]), []).append(st)
    for key, members in cells.items():
        if len(members) > 4:
            lines = ", ".join(str(s["line"]) for s in members)
            raise CatalogError(f"more than 4 stars in one 0.01 deg cell (lines {lines})")
        members.sort(key=lambda s: (s["mag"], s["ra_mas"], s["dec_mas"], s["line"]))
        for rank, st in enumerate(members):
            st["rank"] = rank
            st["id"] = make_id(st["zone"], st["ra_cell"], rank)


# Bit fields of the 96-bit record (lib/catalog/packed_star.hpp): name -> (offset, width).
FIELDS = dict(ra=(0, 24), dec=(24, 23), rank=(47, 2), vmag=(49, 11), pmra=(60, 13), pmdec=(73, 13), plx=(86, 10))
MOTION_ESCAPE = -(1 << (FIELDS["pmra"][1] - 1))


def fits_signed(v, field):
    half = 1 << (FIELDS[field][1] - 1)
    return -half <= v < half


def motion_fits(st):
    """In-record motion: mu_alpha may not take the escape value itself."""
    return (MOTION_ESCAPE < st["pmra"] < -MOTION_ESCAPE and fits_signed(st["pmdec"], "pmdec")
            and 0 <= st["plx"] < (1 << FIELDS["plx"][1]))


def put(record, field, value):
    offset, width = FIELDS[field]
    assert 0 <= value < (1 << width), (field, value)
    return record | (value << offset)


def pack(st):
    """The record's three words; motion_fits(st) false means escaped motion (exception table)."""
    mag = st["mag"] + 500
    if not 0 <= mag < (1 << FIELDS["vmag"][1]):
        raise CatalogError(f"line {st['line']}: magnitude {st['mag'] / 100} out of range")
    if not 0 <= st["plx"] < (1 << 32) or not all(-(1 << 31) <= st[k] < (1 << 31) for k in ("pmra", "pmdec")):
        raise CatalogError(f"line {st['line']}: motion or parallax does not fit 32 bits")
    ra_units, dec_units = st["ra_mas"] // 150, (st["dec_mas"] + DEC_OFFSET_MAS) // 100
    if st["ra_mas"] % 150 or st["dec_mas"] % 100:
        raise CatalogError(f"line {st['line']}: position finer than the source's 0.01 s / 0.1 arcsec")
    r = put(0, "ra", ra_units)
    r = put(r, "dec", dec_units)
    r = put(r, "rank", st["rank"])
    r = put(r, "vmag", mag)
    if motion_fits(st):
        r = put(r, "pmra", st["pmra"] & 0x1FFF)
        r = put(r, "pmdec", st["pmdec"] & 0x1FFF)
        r = put(r, "plx", st["plx"])
    else:
        r = put(r, "pmra", MOTION_ESCAPE & 0x1FFF)
    return (r & 0xFFFFFFFF, (r >> 32) & 0xFFFFFFFF, (r >> 64) & 0xFFFFFFFF)


def write_table(stars, out_path, vmax, variant, source):
    import hashlib

    with open(source, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    stars = sorted(stars, key=lambda s: s["id"])
    band_start = []
    i = 0
    for b in range(BANDS + 1):
        while i < len(stars) and stars[i]["zone"] // CELLS_PER_BAND < b:
            i += 1
        band_start.append(i)
    band_start[BANDS] = len(stars)
    max_pm = 0
    for st in stars:
        max_pm = max(max_pm, (st["pmra"] ** 2 + st["pmdec"] ** 2) ** 0.5 / 10.0)
    rows = []
    exceptions = []
    for index, st in enumerate(stars):
        w = pack(st)
        rows.append("{{0x%08Xu, 0x%08Xu, 0x%08Xu}}," % w)
        if not motion_fits(st):
            exceptions.append("{%du, %d, %d, %du}," % (index, st["pmra"], st["pmdec"], st["plx"]))
    text = [
        "// Generated by scripts/catalog/generate_catalog.py from KStars' stars.dat. Do not edit.",
        f"// Variant {variant}: {len(stars)} stars with V <= {vmax:.2f}.",
        f"// Source stars.dat sha256 {digest}.",
        '#include "catalog/catalog_table.hpp"',
        "",
        "namespace dss::catalog::table {",
        "",
        f"extern const std::uint32_t kCount = {len(stars)}u;",
        f"extern const float kMagLimit = {vmax:.2f}f;",
        f"extern const std::uint32_t kMaxProperMotionMasPerYr = {int(max_pm) + 1}u;",
        "extern const std::uint32_t kBandStart[packed::kBands + 1] = {",
    ]
    for k in range(0, len(band_start), 12):
        text.append("  " + " ".join(f"{v}u," for v in band_start[k : k + 12]))
    text.append("};")
    text.append("extern const packed::Star kStars[] = {")
    text.extend(rows)
    text.append("};")
    text.append(f"extern const std::uint32_t kMotionExceptionCount = {len(exceptions)}u;")
    # An array needs one element even when no star is escaped; kMotionExceptionCount bounds it.
    text.append("extern const MotionException kMotionExceptions[] = {")
    text.extend(exceptions if exceptions else ["{0u, 0, 0, 0u},"])
    text.append("};")
    text.append("")
    text.append("}  // namespace dss::catalog::table")
    text.append("")
    tmp = out_path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(text))
    import os

    os.replace(tmp, out_path)
    return len(stars), len(exceptions)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stars_dat")
    ap.add_argument("out_cpp")
    ap.add_argument("--vmax", type=float, required=True, help="keep stars with V <= VMAX")
    ap.add_argument("--variant", required=True, help="name written into the table's comment")
    args = ap.parse_args()
    try:
        stars = parse(args.stars_dat)
        assign_ids(stars)
        limit = round(args.vmax * 100)
        kept = [s for s in stars if s["mag"] <= limit]
        n, n_exc = write_table(kept, args.out_cpp, args.vmax, args.variant, args.stars_dat)
    except (CatalogError, OSError) as e:
        print(f"generate_catalog: {e}", file=sys.stderr)
        return 1
    print(
        f"generate_catalog: {args.variant}: {n} of {len(stars)} stars with V <= {args.vmax:.2f}, "
        f"{n * 12} bytes of records + {(BANDS + 1) * 4} bytes of band index + "
        f"{n_exc * 16} bytes of motion exceptions ({n_exc} stars)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
