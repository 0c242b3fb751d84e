#!/usr/bin/env python3
"""Function lengths in the project's C++ sources (issue 14 item 3: none over 150 lines in
libdomain / libmultires).

A brace-matching scanner, no compiler: comments, string and character literals are blanked, then
every `{` at namespace or class scope whose head (the text since the previous `;`, `{` or `}`)
looks like a function signature opens a function body; lambdas and local classes inside a body
count towards the function that holds them. A length is the number of lines from the line the
signature starts on to the closing brace, both included (what a reader scrolls through).

  bench/function_lengths.py                      top 25 over libdomain/ and libmultires/
  bench/function_lengths.py --top 0 tools tests  every function under tools/ and tests/
  bench/function_lengths.py --max 150            exit 1 when a function is longer than 150 lines
"""
import argparse
import pathlib
import re
import sys

CONTAINER = re.compile(r"\b(namespace|class|struct|union)\b")
NOT_FUNCTION = re.compile(r"\benum\b|=\s*$|^\s*(return|throw)\b|\b(if|for|while|switch|catch)\s*\(")
NAME = re.compile(r"((?:[A-Za-z_~][\w]*\s*::\s*)*(?:operator\s*[^\s(]+|operator\s*\(\s*\)|[A-Za-z_~]\w*))\s*(?:<[^()]*>)?\s*\($")


def blank(text):
    """Comments and literals replaced by spaces (newlines kept, so line numbers stay)."""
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
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def strip_preprocessor(text):
    return re.sub(r"(?m)^[ \t]*#.*(?:\\\n.*)*$", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def function_name(head):
    """The declarator name of a function head, or None when the head is no function."""
    flat = " ".join(head.split())
    if not flat or NOT_FUNCTION.search(flat):
        return None
    depth, first_paren = 0, None
    for k, ch in enumerate(flat):  # the parameter list: the first '(' at template depth 0
        if ch == "<":
            depth += 1
        elif ch == ">" and depth > 0:
            depth -= 1
        elif ch == "(" and depth == 0:
            first_paren = k
            break
    if first_paren is None:
        return None
    m = NAME.search(flat[: first_paren + 1])
    if not m:
        return None
    # after the parameter list: qualifiers, a trailing return type or a constructor's init list
    return re.sub(r"\s+", "", m.group(1))


def scan(path):
    raw = path.read_text(errors="replace")
    text = strip_preprocessor(blank(raw))
    results = []
    stack = []  # per open brace: 'c' container, 'f' function body, 'o' other block at scope
    head_start = 0
    line_of = [0]
    for ch in text:
        line_of.append(line_of[-1] + (ch == "\n"))
    in_init = False
    i = 0
    while i < len(text):
        ch = text[i]
        if ch == "{":
            if not all(s == "c" for s in stack):
                stack.append("b")  # inside a body or an initialiser: no bookkeeping
            else:
                head = text[head_start:i]
                prev = head.rstrip()[-1:] if head.strip() else ""
                has_params = function_name(head)
                ctor_init = has_params and re.search(r"\)\s*:(?!:)", " ".join(head.split()))
                if ctor_init and (prev.isalnum() or prev in "_>"):
                    # a member initialiser `x_{...}` inside a constructor's init list
                    stack.append("i")
                elif has_params and not CONTAINER.search(head.split("(")[0]):
                    stack.append(("f", has_params, head_start + len(head) - len(head.lstrip())))
                elif CONTAINER.search(head) or re.match(r"\s*extern\b", head):
                    stack.append("c")
                else:
                    stack.append("o")
                if stack[-1] != "i":
                    head_start = i + 1
        elif ch == "}":
            top = stack.pop() if stack else "c"
            if isinstance(top, tuple):
                _, name, start = top
                first, last = line_of[start] + 1, line_of[i] + 1
                results.append((last - first + 1, name, path, first))
            if top not in ("i", "b"):
                head_start = i + 1
        elif ch == ";" and all(s == "c" for s in stack):
            head_start = i + 1
        i += 1
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="*", default=["libdomain", "libmultires"])
    ap.add_argument("--top", type=int, default=25, help="rows to print (0: all)")
    ap.add_argument("--max", type=int, default=None, help="fail when a function is longer")
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    files = []
    for p in args.paths:
        base = (root / p) if not pathlib.Path(p).is_absolute() else pathlib.Path(p)
        if base.is_file():
            files.append(base)
        else:
            files += sorted(f for f in base.rglob("*") if f.suffix in (".cpp", ".hpp", ".in", ".h"))
    rows = []
    for f in files:
        rows += scan(f)
    rows.sort(key=lambda r: (-r[0], str(r[2]), r[3]))
    shown = rows if args.top == 0 else rows[: args.top]
    print(f"{'lines':>5}  function  (file:line)")
    for length, name, path, line in shown:
        try:
            rel = path.relative_to(root)
        except ValueError:
            rel = path
        print(f"{length:5d}  {name}  ({rel}:{line})")
    over = [r for r in rows if args.max is not None and r[0] > args.max]
    print(f"{len(rows)} functions in {len(files)} files; longest {rows[0][0] if rows else 0} lines"
          + (f"; {len(over)} over {args.max}" if args.max is not None else ""))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
