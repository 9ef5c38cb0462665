#!/usr/bin/python3
"""Format lint, run as a ctest: every C++ file of the tree follows .clang-format.

The formatter is pinned to clang-format 14 (Debian 12's): another major version formats some
constructs differently, so its verdict would not be this project's. scripts/install-deps.sh
--tests installs it, and scripts/test.sh calls that.

Usage: check_format.py ROOT        lint the tree at ROOT (exit 1 when a file differs)
       check_format.py --self-check  prove on a scratch file that the lint can fail
To fix a tree: clang-format-14 -i $(git ls-files '*.cc' '*.h')
"""

import os
import shutil
import subprocess
import sys
import tempfile

SOURCE_EXTS = (".h", ".cc")
SCANNED_DIRS = ("core", "sim", "server", "client", "bench", "tests", "tools")
WANTED_MAJOR = "14"


def find_clang_format():
    for name in ("clang-format-" + WANTED_MAJOR, "clang-format"):
        path = shutil.which(name)
        if not path:
            continue
        version = subprocess.run([path, "--version"], capture_output=True, text=True).stdout
        if f"version {WANTED_MAJOR}." in version:
            return path
    return None


def sources(root):
    for top in SCANNED_DIRS:
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if name.endswith(SOURCE_EXTS):
                    yield os.path.join(folder, name)


def unformatted(clang_format, root, files):
    """The files clang-format would change, each with its first complaint."""
    bad = []
    # One process per chunk of files keeps the lint at a few seconds.
    for i in range(0, len(files), 64):
        chunk = files[i:i + 64]
        run = subprocess.run([clang_format, "--dry-run", f"--style=file:{root}/.clang-format"]
                             + chunk, capture_output=True, text=True)
        seen = set()
        for line in run.stderr.splitlines():
            # "PATH:LINE:COL: warning: code should be clang-formatted ..."
            parts = line.split(":", 3)
            if len(parts) == 4 and "warning:" in parts[3] and parts[0] not in seen:
                seen.add(parts[0])
                bad.append(f"{os.path.relpath(parts[0], root)}:{parts[1]}: first difference")
        if run.returncode != 0 and not seen:
            bad.append(f"clang-format failed: {run.stderr.strip()[:300]}")
    return bad


def self_check(clang_format):
    """A scratch tree with the project's .clang-format, one tidy file and one untidy one: the
    lint must flag exactly the untidy one."""
    here = os.path.dirname(os.path.abspath(__file__))
    style = os.path.join(here, "..", "..", ".clang-format")
    with tempfile.TemporaryDirectory() as root:
        shutil.copy(style, os.path.join(root, ".clang-format"))
        os.makedirs(os.path.join(root, "core"))
        tidy = os.path.join(root, "core", "tidy.cc")
        untidy = os.path.join(root, "core", "untidy.h")
        with open(tidy, "w") as f:
            f.write("int Add(int a, int b) { return a + b; }\n")
        with open(untidy, "w") as f:
            f.write("int  Add( int a,int b ){return a+b;}\n")
        bad = unformatted(clang_format, root, list(sources(root)))
        if len(bad) == 1 and bad[0].startswith("core/untidy.h:"):
            print("self-check passed: the untidy file was flagged, the tidy one was not")
            return 0
        print("self-check FAILED: flagged", bad)
        return 1


def main(argv):
    clang_format = find_clang_format()
    if clang_format is None:
        print(f"check_format: needs clang-format {WANTED_MAJOR} "
              f"(scripts/install-deps.sh --tests, or apt-get install clang-format-{WANTED_MAJOR})")
        return 1
    if argv[1:] == ["--self-check"]:
        return self_check(clang_format)
    if len(argv) != 2:
        print(__doc__)
        return 2
    root = os.path.abspath(argv[1])
    files = list(sources(root))
    bad = unformatted(clang_format, root, files)
    if bad:
        print(f"{len(bad)} of {len(files)} C++ files do not follow .clang-format:")
        for line in bad:
            print("  ", line)
        print("fix: clang-format-14 -i FILE... (or git clang-format for changed lines only)")
        return 1
    print(f"{len(files)} C++ files follow .clang-format")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
