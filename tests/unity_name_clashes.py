#!/usr/bin/env python3
"""Guards the unity builds (the test executables, the libraries).

The files of one target compile in batches, each one translation unit, so their anonymous
namespaces merge: a file-scope helper of one file is visible in the others. A name declared at
file scope in one file and used in another file of the same executable is reported, because it
either fails to compile or, worse, silently wins overload resolution over the function the other
file meant (e.g. a local LogGrid(double, double, int) over lookahead::LogGrid). Every file of
a target is checked against every other, whatever batch CMake puts it in.

Usage: unity_name_clashes.py GROUPS_FILE..., where each line is "<target> <source>;<source>...".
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


def anonymous_namespace_text(text):
    """The lines inside the file's column-0 `namespace {` ... `}  // namespace` blocks."""
    inside, lines = False, []
    for line in text.split("\n"):
        if line.startswith("namespace {"):
            inside = True
        elif inside and line.startswith("}  // namespace") and line.strip() == "}  // namespace":
            inside = False
        elif inside:
            lines.append(line)
    return "\n".join(lines)


def file_scope_names(text):
    """Names declared at file scope in the anonymous namespace (only those merge)."""
    names = set()
    for match in DECLARATION.finditer(anonymous_namespace_text(text)):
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
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    found = []
    for groups_file in argv[1:]:
        for line in open(groups_file, encoding="utf-8"):
            group, _, sources = line.strip().partition(" ")
            files = [s for s in sources.split(";") if s]
            found += [f"{group}: {clash}" for clash in clashes(files)]
    for clash in found:
        print(clash)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
