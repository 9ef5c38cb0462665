#!/usr/bin/env bash
# Prints the Debian packages that provide the shared libraries the given binaries load, one per
# line. The Dockerfile's build stage runs it so the slim runtime stage installs exactly those
# packages (no -dev packages, no compilers), whatever the library package names are.
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: $0 BINARY..." >&2; exit 2; }
libs="$(for bin in "$@"; do
  ldd "$bin" | awk '/=> \// { print $3 } /^[[:space:]]*\/[^ ]+ \(/ { print $1 }'
done | sort -u)"
# dpkg's database may list a library under /lib or /usr/lib (merged /usr) and under its
# symlink or its real name: ask for every spelling at once (one dpkg call; unknown ones are
# simply not matched).
candidates="$(for lib in $libs; do
  real="$(readlink -f "$lib")"
  for p in "$lib" "$real"; do
    echo "$p"
    case "$p" in
      /usr/*) echo "${p#/usr}" ;;
      *) echo "/usr$p" ;;
    esac
  done
done | sort -u)"
# dpkg -S exits 1 when any spelling is unknown, which is expected here.
# shellcheck disable=SC2086
{ dpkg -S $candidates 2>/dev/null || true; } | sed 's/: \/.*$//' | tr ',' '\n' | sed 's/^ *//; s/:.*$//' | sort -u
