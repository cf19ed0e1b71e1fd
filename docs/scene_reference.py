"""Write the scene schema reference into the README (between its scene-reference markers).

python docs/scene_reference.py          # rewrite README.md
python docs/scene_reference.py --check  # exit 1 when README.md is out of date
"""

from __future__ import annotations

import sys
from pathlib import Path

from boxpush2d.scenes.reference import replace_section

README = Path(__file__).resolve().parent.parent / "README.md"

if __name__ == "__main__":
    text = README.read_text()
    new = replace_section(text)
    if "--check" in sys.argv[1:]:
        sys.exit(0 if new == text else 1)
    README.write_text(new)
    print(f"wrote {README}")
