#!/usr/bin/python3
"""Layering lint, run as a ctest.

Fails when
  - a file under core/ or sim/ includes gRPC or protobuf (grpcpp/, grpc/, grpc++/,
    google/protobuf/, any *.pb.h): those layers stay transport-free;
  - a file outside core/grounding/vlm/ (and outside tests/, which talk real HTTP to live
    servers) includes curl/: only the VLM backend speaks HTTP;
  - a C++ file that includes an absl header also names std::string_view: on Debian 12's
    abseil (20220623) absl::string_view is a different type, so the two must not be mixed.

Usage: check_layering.py ROOT        lint the tree at ROOT (exit 1 on violations)
       check_layering.py --self-check  prove on a scratch tree that every rule can fail
"""

import os
import re
import sys
import tempfile

SOURCE_EXTS = (".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx", ".inc")
SCANNED_DIRS = ("core", "sim", "server", "client", "proto", "bench", "tests", "tools")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)
TRANSPORT = re.compile(r"^(grpcpp/|grpc/|grpc\+\+/|google/protobuf/)|\.pb\.h$")
STD_STRING_VIEW = re.compile(r"\bstd::string_view\b")
LINE_COMMENT = re.compile(r"//[^\n]*")
BLOCK_COMMENT = re.compile(r"/\*.*?\*/", re.DOTALL)


def under(path, prefix):
    return path == prefix or path.startswith(prefix + "/")


def check_file(rel, text):
    """Violations of one file, as 'path: message' strings. `rel` uses forward slashes."""
    problems = []
    code = BLOCK_COMMENT.sub("", LINE_COMMENT.sub("", text))
    includes = INCLUDE.findall(code)
    for inc in includes:
        if (under(rel, "core") or under(rel, "sim")) and TRANSPORT.search(inc):
            problems.append(f"{rel}: includes <{inc}>; core/ and sim/ must not use gRPC or protobuf")
        if inc.startswith("curl/") and not (under(rel, "core/grounding/vlm") or under(rel, "tests")):
            problems.append(f"{rel}: includes <{inc}>; only core/grounding/vlm/ may use libcurl")
    if any(inc.startswith("absl/") for inc in includes) and STD_STRING_VIEW.search(code):
        problems.append(f"{rel}: mixes std::string_view with absl; use absl::string_view")
    return problems


def check_tree(root):
    problems = []
    for top in SCANNED_DIRS:
        base = os.path.join(root, top)
        for dirpath, dirnames, filenames in os.walk(base):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for name in sorted(filenames):
                if not name.endswith(SOURCE_EXTS):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                # The lint's own fixtures quote the forbidden lines on purpose.
                if under(rel, "tests/lint"):
                    continue
                with open(path, encoding="utf-8", errors="replace") as f:
                    problems.extend(check_file(rel, f.read()))
    return problems


def self_check():
    """Builds a scratch tree with one violation per rule plus clean files; every rule must fire
    exactly where planted and nowhere else."""
    files = {
        "core/a/bad_grpc.h": '#include <grpcpp/grpcpp.h>\n',
        "core/a/bad_proto.cc": '#include "google/protobuf/message.h"\n',
        "sim/b/bad_pb.cc": '#include "proto/planning/v1/common.pb.h"\n',
        "sim/b/bad_grpc_c.cc": '#  include <grpc/grpc.h>\n',
        "server/c/bad_curl.cc": '#include <curl/curl.h>\n',
        "core/a/bad_view.cc": '#include "absl/strings/str_cat.h"\nstd::string_view s;\n',
        # Allowed: gRPC in server/, curl in the VLM backend and tests, std::string_view
        # without absl, forbidden text inside comments.
        "server/c/good_grpc.cc": '#include <grpcpp/grpcpp.h>\n',
        "core/grounding/vlm/good_curl.cc": '#include <curl/curl.h>\n',
        "tests/x/good_curl_test.cc": '#include <curl/curl.h>\n',
        "sim/b/good_view.cc": '#include <string_view>\nstd::string_view s;\n',
        "core/a/good_comment.cc": '// #include <grpcpp/grpcpp.h>\n/* std::string_view */\n'
                                  '#include "absl/strings/str_cat.h"\n',
    }
    expected_bad = sorted(p for p in files if "/bad_" in p)
    with tempfile.TemporaryDirectory() as root:
        for rel, text in files.items():
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        problems = check_tree(root)
    flagged = sorted({p.split(":", 1)[0] for p in problems})
    if flagged != expected_bad:
        print("self-check FAILED")
        print("  expected violations in:", expected_bad)
        print("  reported violations in:", flagged)
        for p in problems:
            print("   ", p)
        return 1
    print(f"self-check ok: {len(expected_bad)} planted violations found, clean files passed")
    return 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-check":
        return self_check()
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__)
        return 2
    problems = check_tree(argv[1])
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} layering violation(s)")
        return 1
    print("layering ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
