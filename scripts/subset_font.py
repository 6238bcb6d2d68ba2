#!/usr/bin/env python3
"""Makes assets/fonts/UbuntuLightDerivativeGaborLab.ttf, the app's text font: egui's Ubuntu Light
cut down to the characters gabor-lab draws, so that the browser's download is smaller (the whole
font is 171 kB of it gzipped; this one about 75 kB).

    pip install fonttools
    python3 scripts/subset_font.py PATH/TO/epaint_default_fonts-0.37.0/fonts/Ubuntu-Light.ttf

Kept: ASCII, Latin-1 and Latin Extended-A (European file names), Greek (the papers' symbols),
general punctuation, super- and subscripts, letterlike symbols, arrows, mathematical operators,
the box and geometric shapes the font has, and every other character a string of src/ uses
(tests/it/ui_glyphs.rs checks that none is missing). The kerning and shaping tables and the
hinting stay. Under the Ubuntu Font Licence 1.0 (assets/fonts/UFL.txt), a modified version keeps
the original's name with "derivative X" appended: "Ubuntu Light derivative gabor-lab".
"""

import pathlib
import re
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "assets" / "fonts" / "UbuntuLightDerivativeGaborLab.ttf"
RANGES = [(0x20, 0x7E), (0xA0, 0x17F), (0x370, 0x3FF), (0x2000, 0x22FF), (0x2500, 0x25FF)]
FAMILY = "Ubuntu Light derivative gabor-lab"


def characters_in_sources():
    """Every non-ASCII character of the Rust sources' string literals (a superset: comments too)."""
    found = set()
    for path in (ROOT / "src").rglob("*.rs"):
        for literal in re.findall(r'"((?:[^"\\]|\\.)*)"', path.read_text(encoding="utf-8")):
            found.update(ord(c) for c in literal if ord(c) > 0x7E)
    return found


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    font = TTFont(sys.argv[1])
    unicodes = {c for lo, hi in RANGES for c in range(lo, hi + 1)} | characters_in_sources()
    options = subset.Options()
    options.layout_features = ["*"]
    options.name_IDs = ["*"]
    options.hinting = True
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=sorted(unicodes))
    subsetter.subset(font)
    names = font["name"]
    for record in names.names:
        if record.nameID in (1, 4, 16):
            names.setName(FAMILY, record.nameID, record.platformID, record.platEncID, record.langID)
        elif record.nameID == 3:
            names.setName(f"{FAMILY}: {record.toUnicode()}", 3, record.platformID, record.platEncID, record.langID)
        elif record.nameID == 6:
            names.setName("UbuntuLight-derivative-gabor-lab", 6, record.platformID, record.platEncID, record.langID)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    font.save(OUT)
    print(f"{OUT.relative_to(ROOT)}: {len(font.getBestCmap())} characters, {OUT.stat().st_size} bytes")


if __name__ == "__main__":
    main()
