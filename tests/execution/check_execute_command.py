#!/usr/bin/python3
"""ctest driver of `symbolizer execute` (the binary, embedded services): a faithful run reaches
the goal without a replan; a seeded slip run and a seeded knock run in bullet-blocks replan and
still truly reach the goal, the latter writing a GIF of the true trajectory; bad flags exit 2."""

import argparse
import os
import subprocess
import sys
import tempfile

BULLET_PROBLEM = """(define (problem blocks-4-2) (:domain blocks)
  (:objects red blue green yellow - block)
  (:init (ontable red) (ontable blue) (on green red) (on yellow blue) (clear green)
         (clear yellow) (handempty))
  (:goal (and (on red blue) (on blue green) (on green yellow))))
"""


def execute(cli, args):
    run = subprocess.run([cli, "execute"] + args, capture_output=True, text=True, timeout=240)
    return run.returncode, run.stdout, run.stderr


def gif_frames(path):
    """Image descriptors (0x2C after a graphic control extension) in a GIF: its frame count."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(b"GIF89a"):
        return 0
    return data.count(b"\x21\xf9\x04")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--data", required=True)
    args = parser.parse_args()
    blocks = ["--domain", args.data + "/blocks.pddl",
              "--problem", args.data + "/blocks/problem5.pddl"]
    failures = []

    code, out, err = execute(args.cli, blocks)
    if code != 0 or "replans: 0" not in out or "goal truly holds: yes" not in out:
        failures.append("faithful run: exit %d\n%s%s" % (code, out, err))

    code, out, err = execute(args.cli, blocks + ["--disturbances", "slip=0.3,noise=0.1",
                                                 "--seed", "3"])
    if (code != 0 or "[slip:" not in out or "replanned (SOLVED" not in out
            or "GOAL_REACHED" not in out or "goal truly holds: yes" not in out):
        failures.append("slip run: exit %d\n%s%s" % (code, out, err))

    with tempfile.TemporaryDirectory() as tmp:
        problem = os.path.join(tmp, "bullet.pddl")
        gif = os.path.join(tmp, "run.gif")
        with open(problem, "w") as f:
            f.write(BULLET_PROBLEM)
        code, out, err = execute(args.cli, [
            "--world", "bullet-blocks", "--problem", problem, "--disturbances", "knock=0.2",
            "--seed", "1", "--world_options", '{"width": 96, "height": 96}', "--gif", gif])
        executed = [int(line.split()[2].rstrip(",")) for line in out.splitlines()
                    if line.startswith("actions executed:")]
        # In bullet-blocks a knock is a push Bullet simulates, not a re-laid scene.
        if (code != 0 or "by an impulse]" not in out or "replanned" not in out
                or "goal truly holds: yes" not in out or not executed):
            failures.append("knock run: exit %d\n%s%s" % (code, out, err))
        elif gif_frames(gif) != executed[0] + 1:
            failures.append("knock run: GIF has %d frames for %d actions"
                            % (gif_frames(gif), executed[0]))

    for bad in (["--disturbances", "slip=3"], ["--disturbances", "wind=0.1"],
                ["--grounding", "psychic"], ["--compare", "some"]):
        code, out, err = execute(args.cli, blocks + bad)
        if code != 2 or "symbolizer execute:" not in err:
            failures.append("%s: exit %d, stderr %s" % (bad, code, err))

    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print("symbolizer execute: %d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
