"""Clean stills of the catalog scenes for the README: one frame per scene in the clean look, with object
names and a scale bar, into docs/img/<scene>.png.

    python docs/stills.py            # writes docs/img/*.png (about 10-40 kB each)

The same picture as `boxpush2d scenes show SCENE --png FILE --size 560 --scale-bar`.
"""

from __future__ import annotations

from pathlib import Path

import cv2

from boxpush2d.render.frames import FrameRenderer, get_look
from boxpush2d.scenes import catalog, catalog_names

OUT = Path(__file__).resolve().parent / "img"
SIZE = (560, 560)  # [px] each still fits in this box at its scene's aspect ratio


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    look = get_look("clean").but(names=True, scale_bar=True)
    for name in catalog_names():
        img = FrameRenderer(catalog(name), SIZE, look).draw()
        ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 9])
        if not ok:
            raise OSError(f"could not encode {name}")
        (OUT / f"{name}.png").write_bytes(buf.tobytes())
        print(f"{OUT / name}.png {img.shape[1]}x{img.shape[0]} {len(buf) // 1024} kB")


if __name__ == "__main__":
    main()
