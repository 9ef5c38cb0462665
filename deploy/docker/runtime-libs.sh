#!/usr/bin/env bash
# Copies every shared library the given binaries load (their whole ldd closure) into OUTDIR,
# each under the name the loader asks for (its soname), symlinks resolved. The Dockerfile's
# build stage runs it; its libs stage then drops what the runtime base already has, so the
# image carries exactly the libraries the services load and none of the packages' other
# dependencies.
set -euo pipefail
[ $# -gt 1 ] || { echo "usage: $0 OUTDIR BINARY..." >&2; exit 2; }
out="$1"
shift
mkdir -p "$out"
for bin in "$@"; do
  if ldd "$bin" | grep "not found"; then
    echo "$0: $bin: libraries missing" >&2
    exit 1
  fi
  # "libfoo.so.1 => /usr/lib/.../libfoo.so.1 (0x...)": the soname and where it resolved.
  ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// { print $1, $3 }'
done | sort -u | while read -r soname path; do
  cp -L "$path" "$out/$soname"
done
echo "$0: $(find "$out" -type f | wc -l) libraries, $(du -sh "$out" | cut -f1)" >&2
