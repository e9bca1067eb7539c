#!/usr/bin/env python3
"""Fails on an #include that runs up the layers of src/ (docs/architecture.md).

A layer may include only itself and the layers before it in LAYERS (simd at the
bottom); include/coray/coray.h, the public header, is below every layer. Prints every
upward include as file:line and exits 1 if there is any.
"""
import re
import sys
from pathlib import Path

LAYERS = ["simd", "math", "accel", "texture", "material", "light", "image", "render", "io", "capi", "cli"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/[^"]+"')


def main(root: Path) -> int:
    rank = {name: i for i, name in enumerate(LAYERS)}
    bad = []
    for layer in LAYERS:
        for path in sorted((root / "src" / layer).rglob("*")):
            if path.suffix not in (".h", ".cpp", ".in"):
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m or m.group(1) == "coray":
                    continue
                target = m.group(1)
                if target not in rank:
                    bad.append(f"{path.relative_to(root)}:{number}: includes {target}/, which is not a layer")
                elif rank[target] > rank[layer]:
                    bad.append(f"{path.relative_to(root)}:{number}: {layer}/ includes {target}/, a layer above it")
    for b in bad:
        print(b)
    print(f"layers: {len(bad)} upward include(s)" if bad else "layers: every include runs down (" + " < ".join(LAYERS) + ")")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1]))
