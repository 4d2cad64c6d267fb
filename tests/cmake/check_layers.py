#!/usr/bin/env python3
"""The include graph of lib/ against the layers of lib/cmake/layers.txt.

Every file under lib/include/lookahead/<layer>/ and lib/src/<layer>/ may include
"lookahead/<other>/..." only when <other> is its own layer or a layer listed above it
(lower in the stack), and may not include a header its target forbids (e.g. nlohmann/ in the
core). A file's layer is its folder unless a `file` line of layers.txt names it. A folder
that layers.txt does not list is an error too: a new layer gets its line first.

Usage: check_layers.py LIB_DIR  (exit 0 when the graph holds, 1 listing every violation).
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def read_layers(path):
    order, target_of, file_layer, forbidden = [], {}, {}, []
    for line in open(path, encoding="utf-8"):
        fields = line.split()
        if not fields or fields[0].startswith("#"):
            continue
        if fields[0] == "file":
            file_layer[fields[1]] = fields[2]
        elif fields[0] == "forbid":
            forbidden.append((fields[1], fields[2]))
        else:
            order.append(fields[0])
            target_of[fields[0]] = fields[1]
    return order, target_of, file_layer, forbidden


def lib_files(lib):
    for base in (os.path.join(lib, "include", "lookahead"), os.path.join(lib, "src")):
        for directory, _, names in os.walk(base):
            for name in sorted(names):
                if name.endswith((".h", ".cc")):
                    path = os.path.join(directory, name)
                    rel = os.path.relpath(path, base).replace(os.sep, "/")
                    if "/" in rel:
                        yield path, rel


def violations(lib):
    order, target_of, file_layer, forbidden = read_layers(
        os.path.join(lib, "cmake", "layers.txt"))
    rank = {layer: i for i, layer in enumerate(order)}
    found = []
    for path, rel in lib_files(lib):
        layer = file_layer.get(os.path.splitext(rel)[0], rel.split("/")[0])
        if layer not in rank:
            found.append(f"{path}: folder '{layer}' is no layer of lib/cmake/layers.txt")
            continue
        for number, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            header = match.group(1)
            for target, prefix in forbidden:
                if target_of[layer] == target and header.startswith(prefix):
                    found.append(f"{path}:{number}: includes {header}, which target "
                                 f"lookahead_{target} may not include")
            parts = header.split("/")
            if parts[0] != "lookahead" or len(parts) < 3:
                continue
            included = file_layer.get(os.path.splitext("/".join(parts[1:]))[0], parts[1])
            if included not in rank:
                found.append(f"{path}:{number}: includes {header} of no declared layer")
            elif rank[included] > rank[layer]:
                found.append(f"{path}:{number}: layer '{layer}' includes {header} of the "
                             f"higher layer '{included}'")
    return found


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print("usage: check_layers.py LIB_DIR", file=sys.stderr)
        return 2
    found = violations(sys.argv[1])
    for message in found:
        print(message, file=sys.stderr)
    if found:
        print(f"check_layers: {len(found)} upward or forbidden include(s)", file=sys.stderr)
        return 1
    print("check_layers: the include graph of lib/ follows lib/cmake/layers.txt")
    return 0


if __name__ == "__main__":
    sys.exit(main())
