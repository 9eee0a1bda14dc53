#!/usr/bin/env bash
# Fails when include/islets.h differs from what cbindgen generates from ffi/src now.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
"$root/c_tests/gen_header.sh" "$tmp"
if ! diff -u "$root/include/islets.h" "$tmp"; then
    echo "check_header: include/islets.h is stale: run c_tests/gen_header.sh and commit it" >&2
    exit 1
fi
echo "check_header: include/islets.h is fresh"

# Every function must document "# Returns" and "# Safety", every struct field and enum
# value must have a doc comment.
awk '
    /\/\*\*/ { doc = ""; indoc = 1 }
    indoc { doc = doc $0 "\n"; if ($0 ~ /\*\//) { indoc = 0; last_doc_line = NR } ; next }
    /^(typedef )?(struct|enum) [a-z_]+( \{|$)/ { inbody = 1 }
    inbody && /^}/ { inbody = 0 }
    inbody && /^ +[A-Za-z].*[;,]$/ {
        if (last_doc_line != NR - 1) { printf "undocumented member, line %d: %s\n", NR, $0; bad = 1 }
    }
    /^[a-z].*[ *]islets_[a-z_]+\(/ {
        if (last_doc_line < NR - 1 || doc !~ /# Returns/ || doc !~ /# Safety/) {
            printf "function without # Returns and # Safety, line %d: %s\n", NR, $0; bad = 1
        }
    }
    END { exit bad }
' "$root/include/islets.h" || { echo "check_header: undocumented items in include/islets.h" >&2; exit 1; }
echo "check_header: every function, field and status is documented"
