#!/usr/bin/env python3
"""Converts the Yale Bright Star Catalogue that Debian's xplanet ships into terrell's star list.

    apt-get install xplanet      # /usr/share/xplanet/stars/BSC
    python3 data/scenes/stars/bsc_to_csv.py /usr/share/xplanet/stars/BSC data/scenes/stars/bsc5.csv

The input (xplanet's copy of the Bright Star Catalogue, 5th revised edition, Hoffleit & Warren
1991, from VizieR V/50) has one star a line: Dec (degrees), RA (hours), V magnitude, "name",
HR number, HD, SAO, J2000 positions; '#' lines are comments. It has no colour index and no
spectral type, so the temperatures are:

  * for the 31 brightest or best-known stars below (BRIGHT), a rounded effective temperature from
    the literature, checked against the catalogue's name for that HR number;
  * for every other star, a synthetic one: a spectral class drawn with the approximate shares of
    the naked-eye sky (CLASS_SHARES), then a temperature uniform in log T within that class's
    range, both from a hash of the HR number alone, so the list is the same on every run.
    The colours of faint stars are thus right in their mix, not star by star.

The output (docs/scene-format.md 3, "Star lists") has the columns
hr,name,ra_deg,dec_deg,vmag,temperature_k, sorted by HR number; terrell ignores hr and name.
Standard-library Python; the converted file is committed, so nothing needs xplanet to build or
test.
"""
import hashlib
import math
import sys

# HR number: (Bayer/Flamsteed name as the catalogue spells it, common name, T_eff in K, rounded).
BRIGHT = {
    2491: ("Alp CMa", "Sirius", 9900),
    2326: ("Alp Car", "Canopus", 7400),
    5340: ("Alp Boo", "Arcturus", 4300),
    5459: ("Alp1Cen", "Rigil Kentaurus", 5800),
    7001: ("Alp Lyr", "Vega", 9600),
    1708: ("Alp Aur", "Capella", 5000),
    1713: ("Bet Ori", "Rigel", 12100),
    2943: ("Alp CMi", "Procyon", 6500),
    472: ("Alp Eri", "Achernar", 15000),
    2061: ("Alp Ori", "Betelgeuse", 3600),
    5267: ("Bet Cen", "Hadar", 25000),
    7557: ("Alp Aql", "Altair", 7700),
    1457: ("Alp Tau", "Aldebaran", 3900),
    6134: ("Alp Sco", "Antares", 3400),
    5056: ("Alp Vir", "Spica", 22400),
    2990: ("Bet Gem", "Pollux", 4700),
    8728: ("Alp PsA", "Fomalhaut", 8600),
    7924: ("Alp Cyg", "Deneb", 8500),
    4853: ("Bet Cru", "Mimosa", 27000),
    5460: ("Alp2Cen", "Toliman", 5300),
    4730: ("Alp1Cru", "Acrux", 28000),
    3982: ("Alp Leo", "Regulus", 12500),
    2618: ("Eps CMa", "Adhara", 22000),
    6527: ("Lam Sco", "Shaula", 25000),
    1790: ("Gam Ori", "Bellatrix", 22000),
    1852: ("Del Ori", "Mintaka", 29500),
    1903: ("Eps Ori", "Alnilam", 27000),
    1948: ("Zet Ori", "Alnitak", 29000),
    2004: ("Kap Ori", "Saiph", 26000),
    424: ("Alp UMi", "Polaris", 6000),
    3685: ("Bet Car", "Miaplacidus", 9000),
}

# (class, share of naked-eye stars, T range in K): approximate shares of the Bright Star
# Catalogue's spectral classes, approximate temperature ranges of each class (dwarfs and giants).
CLASS_SHARES = [
    ("O", 0.01, 30000, 45000),
    ("B", 0.20, 10000, 30000),
    ("A", 0.22, 7500, 10000),
    ("F", 0.12, 6000, 7500),
    ("G", 0.14, 5200, 6000),
    ("K", 0.27, 3900, 5200),
    ("M", 0.04, 2600, 3900),
]


def uniform(hr, salt):
    """A number in [0, 1) from the HR number alone."""
    digest = hashlib.sha256(f"{salt}:{hr}".encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2.0**64


def synthetic_temperature(hr):
    u = uniform(hr, "class") * sum(s for _, s, _, _ in CLASS_SHARES)
    for _, share, lo, hi in CLASS_SHARES:
        if u < share:
            break
        u -= share
    return math.exp(math.log(lo) + uniform(hr, "temperature") * (math.log(hi) - math.log(lo)))


def convert(lines):
    stars = {}
    for n, line in enumerate(lines, 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        head, name, tail = text.split('"')
        dec, ra_hours, vmag = (float(x) for x in head.split())
        hr = int(tail.split()[0])
        if not (-90 <= dec <= 90 and 0 <= ra_hours < 24 and -2 < vmag < 9):
            raise SystemExit(f"line {n}: out of range: {text}")
        if hr in stars:
            raise SystemExit(f"line {n}: HR {hr} twice")
        if hr in BRIGHT:
            bayer, common, kelvin = BRIGHT[hr]
            if bayer not in name:
                raise SystemExit(f"line {n}: HR {hr} is '{name}', expected {bayer} ({common})")
            label = common
        else:
            kelvin = round(synthetic_temperature(hr), -1)
            label = " ".join(name.split())
        stars[hr] = (label.replace(",", " "), ra_hours * 15.0, dec, vmag, kelvin)
    missing = [hr for hr in BRIGHT if hr not in stars]
    if missing:
        raise SystemExit(f"stars of BRIGHT not in the catalogue: HR {missing}")
    return stars


def main(argv):
    if len(argv) != 3:
        raise SystemExit("usage: bsc_to_csv.py /usr/share/xplanet/stars/BSC OUT.csv")
    with open(argv[1], encoding="latin-1") as f:
        stars = convert(f)
    with open(argv[2], "w", encoding="ascii", newline="\n") as out:
        out.write("# The Yale Bright Star Catalogue, 5th revised ed. (Hoffleit & Warren 1991), from the copy\n"
                  "# Debian's xplanet ships; J2000 positions and V magnitudes. Temperatures: literature\n"
                  "# values for the named stars, synthetic for the others (data/scenes/stars/bsc_to_csv.py).\n")
        out.write("hr,name,ra_deg,dec_deg,vmag,temperature_k\n")
        for hr in sorted(stars):
            label, ra, dec, vmag, kelvin = stars[hr]
            out.write(f"{hr},{label},{ra:.4f},{dec:.4f},{vmag:.2f},{kelvin:.0f}\n")
    print(f"{argv[2]}: {len(stars)} stars")


if __name__ == "__main__":
    main(sys.argv)
