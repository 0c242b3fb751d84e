#!/usr/bin/env python3
"""Move libdomain into folders that show its layers (issue 14 item 6), with `git mv`.

  scripts/dev/relayout.py            apply (idempotent: a second run changes nothing)
  scripts/dev/relayout.py --check    say what would move / be rewritten, change nothing;
                                     exit 1 if anything would

Layout (docs/architecture.md, "Layout"): libdomain/src/<folder>/ and
libdomain/include/semireg/domain/<folder>/ for <folder> in
  core       errors, progress sink, version, warning codes, memory budget, small helpers
  mesh       TriMesh, SurfacePoint, validation + repair, topology, components, adjacency
  io         mesh readers / writers, atomic output files, input files
  query      surface queries (Embree), Metro distance, fold statistics, QEM simplification
  decompose  the paper's §3 stages, one file pair each, and the decomposition driver
  dump       the --dump-dir panels and the PNG writer
The folders are folders only: every name stays in namespace semireg::domain.

What it does, in order (nothing is changed when a check fails):
  1. every file in libdomain/src and libdomain/include/semireg/domain must have a folder: from
     LAYOUT below, or the folder of its partner (x.cpp goes where x.hpp goes and vice versa).
     A file with neither stops the script with its name: add it to LAYOUT (or run with
     --place STEM=FOLDER).
  2. `git mv` of every file not yet in its folder;
  3. #include rewriting in every tracked C/C++ file of the tree (also files this script has
     never seen): "semireg/domain/x.hpp" -> "semireg/domain/<folder>/x.hpp", and a private
     header of libdomain/src ("x.hpp", "<folder>/x.hpp") -> "<folder>/x.hpp" (libdomain/src is
     an include directory of the libdomain targets, the fuzz targets and the sanitizer tests);
  4. path rewriting in CMake files (src/x.cpp in libdomain/CMakeLists.txt, libdomain/src/x.cpp
     anywhere) and in docs, scripts and bench (libdomain/src/x, semireg/domain/x.hpp);
  5. clang-format -i (twice) on the C++ files whose includes changed: the include blocks are
     sorted again (scripts/check_format.sh stays green).
"""
import argparse
import pathlib
import re
import subprocess
import sys

FOLDERS = ("core", "mesh", "io", "query", "decompose", "dump")

# Stem (file name without extension) -> folder; the .hpp, .cpp (and .cpp.in) of a stem go
# together, public header and source alike.
LAYOUT = {
    # core: used by every layer, depends on nothing of ours
    "error": "core",
    "progress": "core",
    "version": "core",
    "warning": "core",
    "memory_budget": "core",
    "helpers": "core",
    "option_spec": "core",
    "position_key": "core",
    # mesh: the mesh type and what is computed from connectivity alone
    "mesh": "mesh",
    "surface_point": "mesh",
    "validate": "mesh",
    "topology": "mesh",
    "components": "mesh",
    "mesh_graph": "mesh",
    # io: files
    "mesh_io": "io",
    "io_detail": "io",
    "io_obj": "io",
    "io_off": "io",
    "io_ply": "io",
    "io_stl": "io",
    "atomic_file": "io",
    "input_file": "io",
    # query: measuring and querying a mesh
    "surface_query": "query",
    "compare": "query",
    "mesh_quality": "query",
    "simplify": "query",
    "creases": "query",  # sharp-feature detection; simplify (QEM) keeps what it finds
    # decompose: paper §3 (and §5's zoom lens)
    "cut": "decompose",
    "cut_graph": "decompose",
    "parameterize": "decompose",
    "abf": "decompose",
    "shape_image": "decompose",
    "quantize": "decompose",
    "masked_blur": "decompose",
    "edge_curves": "decompose",
    "zoom_lens": "decompose",
    "uv_cells": "decompose",
    "flat_domain": "decompose",
    "simplify_curves": "decompose",
    "triangulate": "decompose",
    "base_mesh": "decompose",
    "decompose": "decompose",
    "decompose_observer": "decompose",
    "decompose_options": "decompose",
    "decompose_size": "decompose",
    "base_shape": "decompose",
    "crease_alignment": "decompose",
    # dump: drawing (the only image-writer users)
    "decomposition_dumps": "dump",
    "image_io": "dump",
    "png_plugin": "dump",
}

SRC = pathlib.PurePosixPath("libdomain/src")
INC = pathlib.PurePosixPath("libdomain/include/semireg/domain")
CXX = (".cpp", ".hpp", ".h", ".cc", ".cxx", ".in")
TEXT = (".md", ".sh", ".py", ".txt", ".cmake")


def stem(name):
    return name.split(".")[0]


def git(root, *args, capture=True):
    r = subprocess.run(["git", "-C", str(root), *args], check=True, text=True,
                       stdout=subprocess.PIPE if capture else None)
    return r.stdout if capture else ""


def tracked(root):
    return [pathlib.PurePosixPath(p) for p in git(root, "ls-files", "-z").split("\0") if p]


def plan_moves(files):
    """(old, new) for every libdomain file not in its folder; raises on files without one."""
    moves, unknown = [], []
    by_dir = {}
    for f in files:
        for base in (SRC, INC):
            try:
                rel = f.relative_to(base)
            except ValueError:
                continue
            by_dir.setdefault(base, []).append(rel)
    for base, rels in by_dir.items():
        for rel in rels:
            parts = rel.parts
            if len(parts) == 2 and parts[0] in FOLDERS:
                continue  # already moved
            if len(parts) != 1:
                continue  # some other sub-folder: not ours to judge
            folder = LAYOUT.get(stem(parts[0]))
            if folder is None:
                unknown.append(str(base / rel))
                continue
            moves.append((base / rel, base / folder / parts[0]))
    if unknown:
        raise SystemExit("relayout: these files have no folder (add their stem to LAYOUT in "
                         "scripts/dev/relayout.py or pass --place STEM=FOLDER; FOLDER one of " +
                         ", ".join(FOLDERS) + "):\n  " +
                         "\n  ".join(sorted(unknown)))
    return moves


def header_maps(files_after):
    """Public header name -> path below semireg/domain/; private header name -> path below src."""
    public, private = {}, {}
    for f in files_after:
        if f.suffix not in (".hpp", ".h"):
            continue
        for base, table in ((INC, public), (SRC, private)):
            try:
                rel = f.relative_to(base)
            except ValueError:
                continue
            if len(rel.parts) == 2 and rel.parts[0] in FOLDERS:
                table[rel.name] = str(rel)
    return public, private


FOLDER_RE = "(?:(?:" + "|".join(FOLDERS) + ")/)?"


def rewrite_includes(path, text, public, private, own_dir_headers):
    """The text with libdomain includes at their new paths."""
    def pub(m):
        name = m.group(3)
        if name not in public:
            return m.group(0)
        return f"{m.group(1)}semireg/domain/{public[name]}{m.group(4)}"

    text = re.sub(r'(#\s*include\s*["<])semireg/domain/(' + FOLDER_RE + r')([\w.]+)([">])', pub,
                  text)
    in_src = str(path).startswith(str(SRC) + "/")
    # Private headers resolve through the libdomain/src include directory; elsewhere only
    # where the file's own folder does not hold a header of that name.
    if in_src or path.parts[0] in ("fuzz", "tests"):
        def priv(m):
            folder, name = m.group(2), m.group(3)
            if name not in private:
                return m.group(0)
            if not in_src and not folder and name in own_dir_headers:
                return m.group(0)
            return f'{m.group(1)}{private[name]}"'

        text = re.sub(r'(#\s*include\s*")(' + FOLDER_RE + r')([\w.]+\.hpp)"', priv, text)
    return text


def rewrite_paths(path, text, src_new, inc_new):
    """CMake lists, docs, scripts: libdomain/src/x, src/x (in libdomain/CMakeLists.txt) and
    semireg/domain/x.hpp at their new paths; paths already in a folder are left as they are."""
    def full(m):
        table = src_new if m.group(1).endswith("src/") else inc_new
        return table.get(m.group(3), m.group(0))

    text = re.sub(r"(libdomain/src/|libdomain/include/semireg/domain/)(" + FOLDER_RE +
                  r")([\w.]+\.(?:cpp|hpp|h|in))\b", full, text)
    if str(path) == "libdomain/CMakeLists.txt":
        def local(m):
            new = src_new.get(m.group(2))
            return str(pathlib.PurePosixPath(new).relative_to("libdomain")) if new else m.group(0)

        text = re.sub(r"(?<![\w.])src/(" + FOLDER_RE + r")([\w.]+\.(?:cpp|in))\b", local, text)

    def header(m):
        new = inc_new.get(m.group(3))
        return m.group(1) + str(pathlib.PurePosixPath(new).relative_to(INC.parent.parent)) \
            if new else m.group(0)

    return re.sub(r"(^|[^\w/])semireg/domain/(" + FOLDER_RE + r")([\w.]+\.hpp)\b", header, text,
                  flags=re.M)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="report only; exit 1 if anything would change")
    ap.add_argument("--place", action="append", default=[], metavar="STEM=FOLDER",
                    help="the folder of a file stem LAYOUT does not know (repeatable), e.g. "
                         "--place creases=mesh")
    args = ap.parse_args()
    for item in args.place:
        name, _, folder = item.partition("=")
        if folder not in FOLDERS:
            raise SystemExit(f"relayout: --place {item}: the folder must be one of " + ", ".join(FOLDERS))
        LAYOUT[name] = folder
    root = pathlib.Path(git(pathlib.Path(__file__).resolve().parent, "rev-parse",
                            "--show-toplevel").strip())
    files = tracked(root)
    moves = plan_moves(files)
    new_of = {str(a): str(b) for a, b in moves}
    after = [pathlib.PurePosixPath(new_of.get(str(f), str(f))) for f in files]
    # file name -> its path after the move (the same for files moved by an earlier run)
    src_new, inc_new = {}, {}
    for f in after:
        for base, table in ((SRC, src_new), (INC, inc_new)):
            try:
                rel = f.relative_to(base)
            except ValueError:
                continue
            if len(rel.parts) == 2 and rel.parts[0] in FOLDERS:
                table[rel.name] = str(f)
    public, private = header_maps(after)

    changes = []  # (path, new text)
    old_of = {b: a for a, b in new_of.items()}
    for f in after:
        p = root / old_of.get(str(f), str(f))  # read where it is now, write where it goes
        if not p.is_file() or f == pathlib.PurePosixPath("scripts/dev/relayout.py"):
            continue
        is_cxx = f.suffix in CXX
        is_text = f.suffix in TEXT or f.name == "CMakeLists.txt"
        if not (is_cxx or is_text):
            continue
        text = p.read_text(errors="surrogateescape")
        new = text
        if is_cxx:
            own = {q.name for q in p.parent.iterdir()}
            new = rewrite_includes(f, new, public, private, own)
        if is_text or f.suffix == ".in":
            new = rewrite_paths(f, new, src_new, inc_new)
        if new != text:
            changes.append((f, new))

    real_moves = [(a, b) for a, b in moves if a != b]
    if args.check:
        for a, b in real_moves:
            print(f"move {a} -> {b}")
        for f, _ in changes:
            print(f"rewrite {f}")
        print(f"relayout --check: {len(real_moves)} moves, {len(changes)} files to rewrite")
        return 1 if real_moves or changes else 0

    for a, b in real_moves:
        (root / b).parent.mkdir(parents=True, exist_ok=True)
        git(root, "mv", str(a), str(b))
    for f, new in changes:
        (root / f).write_text(new, errors="surrogateescape")
    formatted = [str(f) for f, _ in changes if f.suffix in (".cpp", ".hpp", ".h", ".cc")]
    if formatted:
        for _ in range(2):  # clang-format 14 settles some comment alignment on the second pass
            subprocess.run(["clang-format", "-i", *formatted], cwd=root, check=True)
    print(f"relayout: {len(real_moves)} files moved, {len(changes)} files rewritten"
          f" ({len(formatted)} clang-formatted)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
