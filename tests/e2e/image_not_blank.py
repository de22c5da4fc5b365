# Checks that a rendered map is not blank: enough pixels differ from the white background, and
# they carry many colours of the colour map (a field that reached the renderer), not one.
# Usage: /usr/bin/python3 image_not_blank.py IMAGE.png MIN_FRACTION MIN_COLOURS
import sys

import numpy as np
from PIL import Image

png, min_fraction, min_colours = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
rgb = np.asarray(Image.open(png).convert("RGB")).reshape(-1, 3).astype(int)
drawn = rgb[np.abs(rgb - 255).max(axis=1) > 8]
fraction = len(drawn) / len(rgb)
colours = len(np.unique(drawn // 8, axis=0))  # 32 levels per channel: shades of the map, not noise
print(f"{png}: {100 * fraction:.1f} % of the pixels drawn, {colours} distinct colours")
if fraction < min_fraction or colours < min_colours:
    sys.exit(f"{png}: blank (needs {100 * min_fraction:.0f} % drawn and {min_colours} colours)")
