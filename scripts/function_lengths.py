#!/usr/bin/env python3
"""The length of every C++ function body under the given folders, and those over a limit.

    scripts/function_lengths.py [--limit 80] [--top N] DIR|FILE ...

A function is a brace block at namespace or class scope that follows a parameter list: `) {`, `) const {`,
`) override {`, `) -> T {`, a constructor's initialiser list, `PYBIND11_MODULE(...) {`. Its length is the
number of lines from its first line (the line of its name) to its closing brace; lambdas and local classes
inside it count towards it. Brace blocks after `=` (tables, initialiser lists) are data, not functions, and
so are namespace, class, struct, union and enum bodies. Comments, string and character literals (raw strings
included) are skipped before the braces are matched. Exits 1 when a function is over the limit.
"""
import argparse
import os
import re
import sys

EXTENSIONS = (".cpp", ".hpp", ".h", ".cc")


def strip(text):
    """The text with comments and literals blanked (newlines kept, so line numbers stay)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # a digit separator (1'000)
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j + 1]))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;{}()]*$")
FUNCTION_TAIL = re.compile(
    r"\)\s*(const|override|final|noexcept|mutable|&|&&|\s)*(->\s*[\w:<>,\s*&]+)?\s*$"
    r"|\)\s*:\s*[\w:]+\s*[({].*$")  # a constructor's initialiser list (tail starts at its parameter list)


def functions(path):
    """(name line, end line, header text) of every function body in the file."""
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    result = []
    stack = []  # (kind, start line, header)
    last = 0  # the end of the previous statement or block, where a header starts
    line = 1
    parens = 0  # inside a parameter list, `{}` and `;` belong to the header (default arguments, for headers)
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c in "()":
            parens += 1 if c == "(" else -1
        elif parens > 0:
            continue
        elif c in ";":
            last = i + 1
        elif c == "{":
            header = text[last:i]
            in_code = any(k == "function" or k == "other" for k, _, _ in stack)
            if in_code:
                kind = "other"
            elif SCOPE.search(header) and "(" not in header.split("=")[0][-1:]:
                kind = "scope"
            elif header.rstrip().endswith("=") or re.search(r"=\s*$", header) or not header.strip():
                kind = "other"
            elif FUNCTION_TAIL.search(header) or re.search(r"\)\s*$", header):
                kind = "function"
            else:
                kind = "other"
            # the first line of the header that holds code
            lead = header[: len(header) - len(header.lstrip())]
            first = line - header.count("\n") + lead.count("\n")
            stack.append((kind, first, " ".join(header.split())))
            last = i + 1
        elif c == "}":
            if stack:
                kind, first, header = stack.pop()
                if kind == "function":
                    result.append((first, line, header))
            last = i + 1
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="+")
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("--top", type=int, default=0, help="also list the N longest functions")
    args = parser.parse_args()
    rows = []
    for p in args.paths:
        files = [p] if os.path.isfile(p) else [
            os.path.join(d, f) for d, _, fs in os.walk(p) for f in fs if f.endswith(EXTENSIONS)]
        for f in sorted(files):
            for first, end, header in functions(f):
                rows.append((end - first + 1, f, first, header))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    over = [r for r in rows if r[0] > args.limit]
    for length, f, first, header in over:
        print("%s:%d: %d lines (over %d): %s" % (f, first, length, args.limit, header[:100]))
    if args.top:
        for length, f, first, header in rows[: args.top]:
            print("%5d  %s:%d  %s" % (length, f, first, header[:90]))
    print("%d functions, %d over %d lines" % (len(rows), len(over), args.limit))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
