#!/usr/bin/env python3
"""Guards the unity build of the test executables.

The files of one test executable compile as one translation unit, so their anonymous
namespaces merge: a file-scope helper of one file is visible in the others. A name declared at
file scope in one file and used in another file of the same executable is reported, because it
either fails to compile or, worse, silently wins overload resolution over the function the other
file meant (e.g. a local LogGrid(double, double, int) over lookahead::LogGrid).

Usage: unity_name_clashes.py GROUPS_FILE, where each line is "<executable> <source>;<source>...".
Exit status 1 and one line per clash if any; 0 otherwise.
"""
import re
import sys

# A declaration that starts in column 0: a type, an alias, or a function/variable name.
DECLARATION = re.compile(
    r"^(?:template <[^\n]*>\n)?"
    r"(?![\s]|TEST|INSTANTIATE|return|using namespace|namespace|#|//|\}|static_assert)"
    r"(?:(?:struct|class|enum class|enum|union) (\w+)"
    r"|using (\w+) ="
    r"|(?:inline |static |constexpr |const |\[\[nodiscard\]\] )*"
    r"[\w:<>,\*&]+(?:<[^\n]*?>)?(?: const)?[ \*&]+(\w+)\s*(?:\(|=|\{|;|\[))",
    re.M)


def file_scope_names(text):
    names = set()
    for match in DECLARATION.finditer(text):
        name = match.group(1) or match.group(2) or match.group(3)
        if name and name not in ("main", "operator"):
            names.add(name)
    return names


def clashes(sources):
    texts = {path: open(path, encoding="utf-8").read() for path in sources}
    for path, text in texts.items():
        for name in sorted(file_scope_names(text)):
            # A use not through '.', '->' or '::' (members and qualified names are unaffected).
            use = re.compile(r"(?<![.>:\w])%s\b" % re.escape(name))
            for other, other_text in texts.items():
                if other != path and use.search(other_text):
                    yield f"{name}: declared at file scope in {path}, also used in {other}"


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    found = []
    for line in open(argv[1], encoding="utf-8"):
        group, _, sources = line.strip().partition(" ")
        files = [s for s in sources.split(";") if s]
        found += [f"{group}: {clash}" for clash in clashes(files)]
    for clash in found:
        print(clash)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
