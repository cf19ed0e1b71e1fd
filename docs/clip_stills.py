"""Stills of the animation clips for the README: `boxpush2d animate SCENE --seed 0` with the shipped
policies (the clean look, with trails), and three frames of each clip's MP4 read back from the file: its first, its
middle and its last, into docs/img/clip_<scene>_<first|middle|last>.png.

    python docs/clip_stills.py       # about a minute; writes docs/img/clip_*.png

The clips themselves are not kept (out/clip_stills/<scene>/animation.mp4 is scratch).
"""

from __future__ import annotations

import sys
from pathlib import Path

import cv2

from boxpush2d.animate.run import VIDEO_FILE, animate_main
from boxpush2d.render.frames import get_look

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "img"
SCENES = ("living_room", "library", "storeroom")  # the catalog's rooms for animation
SIZE = (360, 360)  # [px] the clip's frame box: each fits its scene's aspect ratio in it


def frames_of(video: Path) -> dict[str, object]:
    """The first, middle and last frames of an MP4, decoded from the file (BGR arrays)."""
    cap = cv2.VideoCapture(str(video))
    count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    picked = {"first": 0, "middle": count // 2, "last": count - 1}
    out = {}
    for name, k in picked.items():
        cap.set(cv2.CAP_PROP_POS_FRAMES, k)
        ok, frame = cap.read()
        if not ok:
            raise OSError(f"{video}: cannot read frame {k} of {count}")
        out[name] = frame
    cap.release()
    return out


def main(scratch: Path = ROOT / "out" / "clip_stills") -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for scene in SCENES:
        look = get_look("clean").but(trails=True)
        result = animate_main(scene, out=scratch / scene, seed=0, html=False, size=SIZE, look=look, echo=lambda _: None)
        print(result.summary())
        for name, frame in frames_of(scratch / scene / VIDEO_FILE).items():
            ok, buf = cv2.imencode(".png", frame, [cv2.IMWRITE_PNG_COMPRESSION, 9])
            if not ok:
                raise OSError(f"could not encode {scene} {name}")
            (OUT / f"clip_{scene}_{name}.png").write_bytes(buf.tobytes())


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "clip_stills")
