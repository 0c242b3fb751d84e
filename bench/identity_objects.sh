#!/usr/bin/env bash
# Machine-code identity of two builds (issue 14: a move or a re-layout must not change the code):
# every object file of libdomain, libmultires and tools in NEW_BUILD is paired with the object
# of the same target and file name in OLD_BUILD (the folders under src/ may differ) and compared
# after objcopy drops local symbols (the source file name) and .comment: disassembly with
# relocations, every section's bytes, the symbol table. Identical objects, identically linked
# (same CMake source order), make the same libraries and tool: the same bases and hierarchies
# on every input, without running them. bench/identity_outputs.sh checks outputs instead.
#   bench/identity_objects.sh OLD_BUILD NEW_BUILD     exit 1 when an object differs or is unpaired
set -euo pipefail
old=${1:?old build dir}
new=${2:?new build dir}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
key() { sed -E 's|^(.*\.dir)/.*/([^/]+\.o)$|\1/\2|; s|^(.*\.dir)/([^/]+\.o)$|\1/\2|'; }
(cd "$old" && find libdomain libmultires tools -name '*.o' | sort) > "$tmp/old.list"
(cd "$new" && find libdomain libmultires tools -name '*.o' | sort) > "$tmp/new.list"
declare -A old_of
while read -r o; do old_of["$(echo "$o" | key)"]=$o; done < "$tmp/old.list"
same=0 differ=0 unpaired=0
normalise() {  # OBJ OUT_PREFIX
  objcopy --discard-all --remove-section=.comment "$1" "$2.o"
  objdump -d -r --no-show-raw-insn "$2.o" | tail -n +4 > "$2.dis"
  objdump -s "$2.o" | tail -n +4 > "$2.sec"
  nm "$2.o" > "$2.nm"
}
while read -r n; do
  k=$(echo "$n" | key)
  o=${old_of[$k]:-}
  if [ -z "$o" ]; then echo "unpaired: $n"; unpaired=$((unpaired + 1)); continue; fi
  normalise "$old/$o" "$tmp/a"
  normalise "$new/$n" "$tmp/b"
  if cmp -s "$tmp/a.dis" "$tmp/b.dis" && cmp -s "$tmp/a.sec" "$tmp/b.sec" &&
     cmp -s "$tmp/a.nm" "$tmp/b.nm"; then
    same=$((same + 1))
  else
    echo "differs: $n (old $o)"; differ=$((differ + 1))
  fi
done < "$tmp/new.list"
echo "identity_objects: $same identical, $differ differ, $unpaired without a partner"
[ "$differ" -eq 0 ] && [ "$unpaired" -eq 0 ]
