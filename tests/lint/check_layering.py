#!/usr/bin/python3
"""Layering lint, run as a ctest.

Fails when
  - a file under core/ or sim/ includes gRPC or protobuf (grpcpp/, grpc/, grpc++/,
    google/protobuf/, any *.pb.h): those layers stay transport-free;
  - a file outside core/grounding/vlm/ (and outside tests/, which talk real HTTP to live
    servers) includes curl/: only the VLM backend speaks HTTP;
  - a C++ file that includes an absl header also names std::string_view: on Debian 12's
    abseil (20220623) absl::string_view is a different type, so the two must not be mixed;
  - a file includes a project header of a higher layer (LAYERS below, lowest first): the
    layers form a DAG, and dependencies point down only.

Usage: check_layering.py ROOT        lint the tree at ROOT (exit 1 on violations)
       check_layering.py --self-check  prove on a scratch tree that every rule can fail
"""

import fnmatch
import os
import re
import sys
import tempfile

SOURCE_EXTS = (".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx", ".inc")
SCANNED_DIRS = ("core", "sim", "server", "client", "proto", "bench", "tests", "tools")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)
TRANSPORT = re.compile(r"^(grpcpp/|grpc/|grpc\+\+/|google/protobuf/)|\.pb\.h$")
STD_STRING_VIEW = re.compile(r"\bstd::string_view\b")
# The layers, lowest first. A file may include headers of its own layer and of lower ones. The
# most specific pattern names a file's layer (a folder, or a file-name pattern such as the
# service mains). tests/ and bench/ sit above all of them and are not checked.
LAYERS = [
    ("util", ["core/util", "core/registry", "core/image"]),
    ("task", ["core/task"]),
    ("ports and formats", ["core/successor", "core/pddl", "core/eval"]),
    ("search and grounding", ["core/search", "core/grounding"]),
    ("planner", ["core/planner"]),
    ("execution", ["core/execution"]),
    # With the worlds' data files (sim/data/), built in as sim/sym_sim_data.h.
    ("world interface", ["sim/world", "sim/render", "sim/render3d", "sim/data",
                         "sim/sym_sim_data.h"]),
    ("pddl worlds", ["sim/pddl", "sim/generators"]),
    ("worlds", ["sim/bullet", "sim/sprite", "sim/viplan"]),
    ("composite worlds", ["sim/kitchen"]),
    ("simulator", ["sim/*"]),
    ("contracts", ["proto", "symbolizer/v1"]),
    ("typed clients", ["client/*"]),
    ("server plumbing", ["server/common"]),
    ("services", ["server/simulator", "server/grounding", "server/execution"]),
    ("planner service", ["server/planner"]),
    # The application layer: what a user runs (CLI, evaluation, service mains, the embedded
    # all-in-one), wiring the layers below together.
    ("application", ["server/embedded", "server/*/*_main.cc", "server/grounding/grounder_flags*",
                     "client/cli", "client/eval"]),
]


def layer_of(rel):
    """(index, name) of the layer `rel` belongs to, or None outside the layered folders."""
    best = None
    for index, (name, patterns) in enumerate(LAYERS):
        for pattern in patterns:
            if "*" in pattern:
                if not fnmatch.fnmatchcase(rel, pattern) and not (
                        pattern.endswith("/*") and os.path.dirname(rel) == pattern[:-2]):
                    continue
                specificity = (pattern.count("/"), len(pattern), 1)
            elif under(rel, pattern):
                specificity = (pattern.count("/"), len(pattern), 0)
            else:
                continue
            if best is None or specificity > best[0]:
                best = (specificity, index, name)
    return None if best is None else (best[1], best[2])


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
    here = layer_of(rel)
    for inc in includes if here is not None else []:
        there = layer_of(inc)
        if there is not None and there[0] > here[0]:
            problems.append(f"{rel}: includes {inc}; the {here[1]} layer must not depend on the "
                            f"{there[1]} layer above it")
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
        "core/task/bad_upward.h": '#include "core/search/search.h"\n',
        "sim/world/bad_upward.cc": '#include "sim/simulator.h"\n',
        "client/bad_upward.cc": '#include "server/common/metrics.h"\n',
        "server/planner/bad_upward.cc": '#include "server/embedded/embedded_services.h"\n',
        # Allowed: gRPC in server/, curl in the VLM backend and tests, std::string_view
        # without absl, forbidden text inside comments.
        "server/c/good_grpc.cc": '#include <grpcpp/grpcpp.h>\n',
        "core/grounding/vlm/good_curl.cc": '#include <curl/curl.h>\n',
        "tests/x/good_curl_test.cc": '#include <curl/curl.h>\n',
        "sim/b/good_view.cc": '#include <string_view>\nstd::string_view s;\n',
        "core/a/good_comment.cc": '// #include <grpcpp/grpcpp.h>\n/* std::string_view */\n'
                                  '#include "absl/strings/str_cat.h"\n',
        # Allowed: includes downward, and the application layer wiring everything.
        "core/search/good_down.cc": '#include "core/task/task.h"\n',
        "server/planner/planner_main.cc": '#include "server/embedded/embedded_services.h"\n',
        "client/cli/good_app.cc": '#include "server/embedded/embedded_services.h"\n',
        "server/planner/good_down.cc": '#include "client/channel.h"\n',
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
