#!/usr/bin/env python3
"""haptictwin-program from the command line (docs/program.md).

Records sessions with haptictwin-run and haptictwin-batch, makes their programs and checks the
outputs against their sidecar (every sha256, the numbers of the report), then every bad input
of issue 17: each exits 2, names the file, line or joint, and publishes nothing (no output, no
staging file). With `ros2`, delivers a program to the DDS test peer (ros2_trajectory_peer)
and checks that the peer got the program CSV's names, positions and times.

Usage: program_app_test.py app --program P --run R --batch B --models DIR
       program_app_test.py ros2 --program P --run R --models DIR --peer ros2_trajectory_peer
       (ros2: in a DDS test domain, tests/dds_test_domain.sh)
"""
import argparse
import csv
import glob
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml  # PyYAML (python3-yaml): what `ros2 topic pub` parses a message's YAML with

TIMEOUT_S = 60  # one command; each takes well under a second here
MAX_ARG_BYTES = 128 * 1024  # Linux's MAX_ARG_STRLEN: one command-line argument
# Python recomputing a velocity or acceleration with the same IEEE operations as the program
# (docs/program.md, "The check") gets the same double; a different order of at most 4 rounded
# operations moves it by at most 4 half-ulps (relative 4 * 2^-53): the bound allowed below.
RECOMPUTE_REL = 4 * 2.0 ** -53
STEM_FILES = [".csv", ".yaml", ".goal.yaml", ".png", ".png.gp", ".png.dat", ".json"]
FAILED = []


def check(cond, what):
    if not cond:
        FAILED.append(what)
        print("FAIL: " + what)


def run(cmd, cwd, expect=0):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT_S)
    if expect is not None and p.returncode != expect:
        print("$ " + " ".join(cmd) + "\n" + p.stdout + p.stderr)
        check(False, "%s exited %d, expected %d" % (" ".join(cmd), p.returncode, expect))
    return p


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def partials(d):
    return glob.glob(os.path.join(d, "**", ".*haptictwin-partial*"), recursive=True)


def check_program(d, stem, report, plot=True):
    """The outputs of `stem` exist, match their sidecar, and the report shows its numbers."""
    sidecar = json.load(open(os.path.join(d, stem + ".json")))
    outputs = sidecar["outputs"]
    roles = {"csv", "yaml", "goal_yaml"} | ({"png", "png_gp", "png_dat"} if plot else set())
    check(set(outputs) == roles, "%s: outputs %s" % (stem, sorted(outputs)))
    for role, f in outputs.items():
        path = os.path.join(d, f["path"])
        check(os.path.isfile(path), "%s missing" % path)
        check(os.path.isfile(path) and sha256(path) == f["sha256"], "%s: sha256" % path)
    check(sha256(os.path.join(d, sidecar["source"]["path"])) == sidecar["source"]["sha256"],
          "%s: the source's sha256" % stem)
    m = re.search(r"waypoints  (\d+) of (\d+) rows", report)
    check(m is not None and int(m.group(1)) == sidecar["waypoints"] and
          int(m.group(2)) == sidecar["source"]["rows"], "%s: report's waypoints" % stem)
    m = re.search(r"duration   (\S+) s before, (\S+) s after", report)
    check(m is not None and float(m.group(1)) == float("%.9g" % sidecar["duration_before_s"]) and
          float(m.group(2)) == float("%.9g" % sidecar["duration_after_s"]),
          "%s: report's durations" % stem)
    m = re.search(r"retimed    (\d+) of (\d+) segments", report)
    factors = sidecar["segment_factor"]
    check(m is not None and int(m.group(1)) == sum(1 for f in factors if f != 1.0) and
          int(m.group(2)) == len(factors), "%s: report's retimed segments" % stem)
    check(len(factors) == sidecar["waypoints"] - 1 and all(f >= 1.0 for f in factors),
          "%s: a factor >= 1 per segment" % stem)
    for joint, c in sidecar["check_after"].items():
        check(c["velocity"]["count"] == 0 and c["acceleration"]["count"] == 0,
              "%s: %s above a limit after retiming" % (stem, joint))
    for joint, c in sidecar["check_before"].items():
        v = c["velocity"]
        if v["count"]:
            check(("%d segment%s above" % (v["count"], "" if v["count"] == 1 else "s")) in report and
                  (":%d)" % v["source_line"]) in report, "%s: report of %s" % (stem, joint))
    with open(os.path.join(d, stem + ".csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == sidecar["waypoints"], "%s: CSV rows" % stem)
    check("check after: within every limit" in report, "%s: report's check after" % stem)
    check(not partials(d), "staging files left: %s" % partials(d))
    return sidecar


def check_yaml_oracle(d, stem):
    """An oracle independent of the program's code: STEM.yaml parsed with PyYAML, every segment's
    velocity and every point's acceleration recomputed from its positions and {sec, nanosec} with
    docs/program.md's definitions, each within the limit the sidecar records."""
    sidecar = json.load(open(os.path.join(d, stem + ".json")))
    path = os.path.join(d, stem + ".yaml")
    text = open(path).read()
    check(("$(cat %s.yaml)" % stem) in text.splitlines()[0], "%s: the comment names the file" % path)
    msg = yaml.safe_load(text)
    names = msg["joint_names"]
    check(names == sidecar["joint_names"] and all(type(n) is str for n in names),
          "%s: joint names %r" % (path, names))
    start_ns = round(sidecar["start_time_s"] * 1e9)
    t_ns, q = [], []
    for k, pt in enumerate(msg["points"]):
        ok = all(type(x) is float for x in pt["positions"]) and len(pt["positions"]) == len(names)
        check(ok, "%s: point %d: positions %r not all floats" % (path, k, pt["positions"]))
        d_ = pt["time_from_start"]
        t_ns.append(d_["sec"] * 1000000000 + d_["nanosec"] - start_ns)
        q.append(pt["positions"])
    check(len(q) == sidecar["waypoints"] and t_ns[0] == 0, "%s: points" % path)
    checked = 0
    for j, name in enumerate(names):
        lim = sidecar["limits"][name]
        vmax, amax = lim["max_velocity"], lim["max_acceleration"]
        v = [(q[k + 1][j] - q[k][j]) / ((t_ns[k + 1] - t_ns[k]) * 1e-9) for k in range(len(q) - 1)]
        for k, vk in enumerate(v):
            check(abs(vk) <= vmax * (1 + RECOMPUTE_REL),
                  "%s: %s segment %d at %r, above %r" % (path, name, k, vk, vmax))
            checked += 1
        if amax <= 0:
            continue
        vv = [0.0] + v + [0.0]  # at rest before the first and after the last point
        dur = [0] + [t_ns[k + 1] - t_ns[k] for k in range(len(q) - 1)] + [0]
        for k in range(len(q)):
            a_k = (vv[k + 1] - vv[k]) / (0.5 * (dur[k] + dur[k + 1]) * 1e-9)
            check(abs(a_k) <= amax * (1 + RECOMPUTE_REL),
                  "%s: %s point %d at %r, above %r" % (path, name, k, a_k, amax))
            checked += 1
    return checked


def refused(d, cmd, stem, *needles, code=2):
    """`cmd` exits `code`, its message holds every needle, and nothing of `stem` exists."""
    p = run(cmd, d, expect=code)
    for n in needles:
        check(n in p.stderr, "%s: message lacks %r: %s" % (" ".join(cmd), n, p.stderr.strip()))
    for ext in STEM_FILES:
        check(not os.path.exists(os.path.join(d, stem + ext)), "%s%s was written" % (stem, ext))
    check(not partials(d), "staging files left: %s" % partials(d))
    return p


def rewrite_csv(src, dst, edit):
    with open(src) as f:
        lines = f.read().splitlines()
    lines = edit(lines)
    with open(dst, "w") as f:
        f.write("\n".join(lines) + "\n")


def app_tests(a, d):
    prog = [a.program]
    # A haptictwin-run default session (with its wrench log, for batch), model from its JSON.
    run([a.run, "--plot", "false", "--wrench-log", "wrench.csv"], d)
    p = run(prog + ["haptictwin-run.csv"], d)
    check("model      panda (builtin:panda)" in p.stdout and "from haptictwin-run.json" in p.stdout,
          "model from the session's JSON: " + p.stdout[:300])
    sidecar = check_program(d, "haptictwin-run.program", p.stdout)
    check(sidecar["model"]["model_file"] == "builtin:panda", "sidecar model")
    check(sidecar["tolerance"] == 1e-3 and sidecar["start_time_s"] == 2.0, "sidecar defaults")

    # A batch output: its sidecar names the model (builtin:scara).
    run([a.batch, "--model", "scara", "--input", "wrench.csv", "--output", "scara.csv"], d)
    p = run(prog + ["scara.csv", "-o", "out/scara", "--plot", "false"], d)
    check("model      scara (builtin:scara)" in p.stdout and "from scara.json" in p.stdout,
          "batch: model from its sidecar")
    check_program(d, "out/scara", p.stdout, plot=False)

    # A node-style CSV: the node's columns appended (a text column among them) and a sidecar as
    # the node writes it (model_file, model_sha256, "summary", "node").
    rewrite_csv(os.path.join(d, "haptictwin-run.csv"), os.path.join(d, "node.csv"),
                lambda ls: [ls[0] + ",wall_time_s,cycle,node_state"] +
                [l + ",%d.5,%d,running" % (i, i) for i, l in enumerate(ls[1:])])
    run_json = json.load(open(os.path.join(d, "haptictwin-run.json")))
    json.dump({"model_file": "builtin:panda", "model_sha256": sidecar["model"]["model_sha256"],
               "settings": {}, "summary": run_json, "node": {"cycles": 1}},
              open(os.path.join(d, "node.json"), "w"))
    p = run(prog + ["--input", "node.csv", "--plot", "false"], d)
    check_program(d, "node.program", p.stdout, plot=False)

    # A URDF session: a joint without <limit velocity> (a continuous joint without <limit>) is
    # refused naming it and --max-velocity.
    with open(os.path.join(a.models, "scara.urdf")) as f:
        urdf = f.read()
    nolimit = urdf.replace('<joint name="scara_joint4" type="revolute">',
                           '<joint name="scara_joint4" type="continuous">').replace(
        '<limit lower="-3.14" upper="3.14" effort="10" velocity="25"/>', '')
    check(nolimit.count("velocity=") == urdf.count("velocity=") - 1, "the URDF edit applies")
    open(os.path.join(d, "nolimit.urdf"), "w").write(nolimit)
    # Recorded by batch on the URDF: its sidecar has the URDF's sha256.
    run([a.batch, "--urdf", "nolimit.urdf", "--input", "wrench.csv", "--output", "u.csv"], d)
    refused(d, prog + ["u.csv"], "u.program", "scara_joint4", "nolimit.urdf", "--max-velocity")
    p = run(prog + ["u.csv", "--max-velocity", "1.5", "--plot", "false"], d)
    check("from u.json" in p.stdout, "the URDF from the batch sidecar")
    check(re.search(r"scara_joint4 +max velocity 1.5 rad/s \(--max-velocity\)", p.stdout) is not None,
          "--max-velocity used: " + p.stdout)
    check_program(d, "u.program", p.stdout, plot=False)
    for f in glob.glob(os.path.join(d, "u.program.*")):
        os.remove(f)
    # The URDF changed since the recording: refused naming it.
    with open(os.path.join(d, "nolimit.urdf"), "a") as f:
        f.write("<!-- edited -->\n")
    refused(d, prog + ["u.csv", "--max-velocity", "1.5"], "u.program", "nolimit.urdf",
            "has changed", "--urdf")

    # Bad session CSVs (model given): each names the file, line, column or joint.
    src = os.path.join(d, "haptictwin-run.csv")
    header = open(src).readline().rstrip("\n").split(",")
    j3 = header.index("q_panda_joint3")

    def drop_column(ls):
        return [",".join(f for i, f in enumerate(l.split(",")) if i != j3) for l in ls]

    rewrite_csv(src, os.path.join(d, "missing.csv"), drop_column)
    refused(d, prog + ["missing.csv", "--model", "panda"], "missing.program", "missing.csv:1",
            "q_panda_joint3")

    def backwards(ls):
        ls[5], ls[6] = ls[6], ls[5]
        return ls

    rewrite_csv(src, os.path.join(d, "backwards.csv"), backwards)
    refused(d, prog + ["backwards.csv", "--model", "panda"], "backwards.program",
            "backwards.csv:7", "does not increase (line 6")

    def nan(ls):
        f = ls[10].split(",")
        f[2] = "nan"
        ls[10] = ",".join(f)
        return ls

    rewrite_csv(src, os.path.join(d, "nan.csv"), nan)
    refused(d, prog + ["nan.csv", "--model", "panda"], "nan.program", "nan.csv:11",
            "q_panda_joint2")

    def foreign(ls):
        ls[0] = ls[0].replace("q_panda_joint1,", "q_panda_jiont1,")
        return ls

    rewrite_csv(src, os.path.join(d, "foreign.csv"), foreign)
    refused(d, prog + ["foreign.csv", "--model", "panda"], "foreign.program", "foreign.csv:1",
            "q_panda_jiont1", "q_panda_joint1")

    # No model given and no JSON beside the CSV.
    shutil.copy(src, os.path.join(d, "alone.csv"))
    refused(d, prog + ["alone.csv"], "alone.program", "alone.json", "--model")

    # A bad joint_limits YAML: named with its line.
    open(os.path.join(d, "bad.yaml"), "w").write(
        "joint_limits:\n  panda_joint1:\n    has_velocity_limits: true\n"
        "    max_velocity: [1\n")
    refused(d, prog + ["haptictwin-run.csv", "--joint-limits", "bad.yaml", "-o", "y"], "y",
            "bad.yaml:")
    open(os.path.join(d, "limits.yaml"), "w").write(
        "joint_limits:\n  panda_joint1:\n    has_velocity_limits: true\n"
        "    max_velocity: 0.5\n    has_acceleration_limits: true\n    max_acceleration: 2\n")
    p = run(prog + ["haptictwin-run.csv", "--joint-limits", "limits.yaml", "-o", "lim"], d)
    check(re.search(r"panda_joint1 +max velocity 0.5 rad/s \(limits.yaml:\d+\), max acceleration "
                    r"2 rad/s\^2 \(limits.yaml:\d+\)", p.stdout) is not None,
          "limits from the YAML: " + p.stdout)
    s = check_program(d, "lim", p.stdout)
    check(s["duration_after_s"] > s["duration_before_s"], "slower limits lengthen the program")
    # A YAML velocity above the URDF's (2.175 rad/s) is not used: the report's note says so.
    open(os.path.join(d, "fast.yaml"), "w").write(
        "joint_limits:\n  panda_joint1:\n    has_velocity_limits: true\n    max_velocity: 5\n")
    p = run(prog + ["haptictwin-run.csv", "--joint-limits", "fast.yaml", "-o", "fastlim",
                    "--plot", "false"], d)
    s = json.load(open(os.path.join(d, "fastlim.json")))
    note = s["limits"]["panda_joint1"]["note"]
    check(note != "" and ("note       panda_joint1: " + note) in p.stdout and
          "fast.yaml" in note and s["limits"]["panda_joint1"]["max_velocity"] == 2.175,
          "the note of a YAML limit above the URDF's: %r, %s" % (note, p.stdout[:600]))

    # An output that is an input: refused before any work, the input untouched.
    before = sha256(src)
    refused(d, prog + ["haptictwin-run.csv", "-o", "haptictwin-run"], "no-such-stem",
            "haptictwin-run.csv", "destroy")
    check(sha256(src) == before, "the input is untouched")
    # A target that is not a regular file (a directory where the YAML goes): refused before any
    # work, naming it; a missing output directory is created (out/ above).
    os.mkdir(os.path.join(d, "dir.yaml"))
    refused(d, prog + ["haptictwin-run.csv", "-o", "dir"], "dir-none", "dir.yaml", "directory")
    check(not os.path.exists(os.path.join(d, "dir.csv")), "nothing beside the refused target")
    # --config as for the other apps: tolerance 0 keeps every row.
    open(os.path.join(d, "program.ini"), "w").write("tolerance = 0\nplot = false\n")
    p = run(prog + ["scara.csv", "--config", "program.ini", "-o", "every"], d)
    s = check_program(d, "every", p.stdout, plot=False)
    check(s["waypoints"] == s["source"]["rows"] and s["tolerance"] == 0, "tolerance 0: every row")
    # A bad option value names the option and its range.
    refused(d, prog + ["haptictwin-run.csv", "--velocity-scale", "1.5", "-o", "v"], "v",
            "--velocity-scale", "(0, 1]")

    # The YAML's comment names its file; a YAML above one argument's 128 KiB is warned of.
    first = open(os.path.join(d, "haptictwin-run.program.goal.yaml")).readline()
    check("$(cat haptictwin-run.program.goal.yaml)" in first, "goal YAML comment: " + first)
    p = run(prog + ["haptictwin-run.csv", "--tolerance", "0", "--plot", "false", "-o", "big"], d)
    for ext in (".yaml", ".goal.yaml"):
        size = os.path.getsize(os.path.join(d, "big" + ext))
        check(size > MAX_ARG_BYTES, "big%s is %d bytes, not above 128 KiB" % (ext, size))
        check(("warning    big%s is %d bytes" % (ext, size)) in p.stdout and
              "--ros2-publish" in p.stdout, "no warning for big%s: %s" % (ext, p.stdout))
    small = run(prog + ["scara.csv", "--plot", "false", "-o", "small"], d)
    check(os.path.getsize(os.path.join(d, "small.yaml")) <= MAX_ARG_BYTES and
          "warning" not in small.stdout, "a warning for a small YAML: " + small.stdout)

    # --scale, --base or --tip without --model/--urdf: refused (it would drop the session's model).
    for opt, val in (("--scale", "2"), ("--base", "panda_link0"), ("--tip", "panda_link7")):
        refused(d, prog + ["haptictwin-run.csv", opt, val, "-o", "mo"], "mo", opt,
                "give --model or --urdf too, or leave them out to use the session's model")
    p = run(prog + ["haptictwin-run.csv", "--model", "panda", "--scale", "2", "-o", "mo"], d)
    check("scale 2" in p.stdout, "--scale with --model: " + p.stdout[:300])

    # The hint about the session's model only on a column error, not on a NaN or a time.
    for name in ("missing", "foreign", "nan", "backwards"):
        shutil.copy(os.path.join(d, "haptictwin-run.json"), os.path.join(d, name + ".json"))
        p = refused(d, prog + [name + ".csv"], name + ".program", name + ".csv:")
        hinted = "the model panda is from %s.json" % name in p.stderr
        check(hinted == (name in ("missing", "foreign")),
              "%s: the model hint %s: %s" % (name, "missing" if not hinted else "wrong",
                                            p.stderr.strip()))

    # Chaining: a program's CSV, and a batch job's waypoints CSV, without --model.
    p = run(prog + ["haptictwin-run.program.csv", "--plot", "false", "-o", "chain"], d)
    check("model      panda (builtin:panda)" in p.stdout and
          "from haptictwin-run.program.json" in p.stdout, "chained program: " + p.stdout[:300])
    if p.returncode == 0:
        check_program(d, "chain", p.stdout, plot=False)
    run([a.batch, "--model", "scara", "--input", "wrench.csv", "--output", "wp.csv",
         "--waypoint-tolerance", "0.001"], d)
    p = run(prog + ["wp.waypoints.csv", "--plot", "false"], d)
    check("model      scara (builtin:scara)" in p.stdout and "from wp.json" in p.stdout,
          "batch waypoints: " + p.stdout[:300])
    if p.returncode == 0:
        check_program(d, "wp.waypoints.program", p.stdout, plot=False)

    # A relative URDF: beside the session's JSON first; a different same-named one in the
    # working directory is refused naming both.
    os.mkdir(os.path.join(d, "sub"))
    shutil.copy(os.path.join(a.models, "scara.urdf"), os.path.join(d, "sub", "robot.urdf"))
    run([a.batch, "--urdf", "robot.urdf", "--input", "../wrench.csv", "--output", "s.csv"],
        os.path.join(d, "sub"))
    open(os.path.join(d, "robot.urdf"), "w").write(nolimit)
    refused(d, prog + ["sub/s.csv", "-o", "rel"], "rel", "sub/robot.urdf",
            "working directory (robot.urdf)", "--urdf sub/robot.urdf")
    p = run(prog + ["sub/s.csv", "--urdf", "sub/robot.urdf", "-o", "rel", "--plot", "false"], d)
    check("(sub/robot.urdf)" in p.stdout, "--urdf: " + p.stdout[:300])
    for f in glob.glob(os.path.join(d, "rel.*")):
        os.remove(f)
    os.remove(os.path.join(d, "robot.urdf"))
    p = run(prog + ["sub/s.csv", "-o", "rel", "--plot", "false"], d)
    check("model      scara (sub/robot.urdf)" in p.stdout and "from sub/s.json" in p.stdout,
          "the URDF beside the JSON: " + p.stdout[:300])

    # The independent oracle on docs/program.md's worked example.
    run([a.run, "--duration", "10", "-o", "session.csv", "--plot", "false"], d)
    p = run(prog + ["session.csv", "--joint-limits",
                    os.path.join(a.models, "..", "examples", "panda_joint_limits.yaml"),
                    "--acceleration-scale", "0.5", "-o", "session.program", "--plot", "false"], d)
    check("not the acceleration commanded" in
          json.load(open(os.path.join(d, "session.program.json")))["acceleration_model"],
          "the sidecar's acceleration_model")
    n = check_yaml_oracle(d, "session.program")
    check(n > 1000, "the oracle checked %d values" % n)


def ros2_tests(a, d):
    run([a.run, "--duration", "3", "--plot", "false"], d)
    # No subscriber: the delivery fails (exit 1) after the files are written.
    run([a.program, "haptictwin-run.csv", "--plot", "false", "--ros2-publish",
         "--ros2-match-timeout", "1", "-o", "nobody"], d, expect=1)
    check(os.path.isfile(os.path.join(d, "nobody.json")),
          "a failed delivery leaves the program on disk")
    topic = "/joint_trajectory_controller/joint_trajectory"
    peer = subprocess.Popen([a.peer, "--topic", topic, "--output", "got.json", "--timeout", "60"],
                            cwd=d, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        check(peer.stdout.readline().strip() == "ready", "the peer is ready")
        p = run([a.program, "haptictwin-run.csv", "--plot", "false", "--start-time", "1.5",
                 "--ros2-publish", "--ros2-match-timeout", "30", "--ros2-ack-timeout", "30"], d)
        check(re.search(r"ros2 +%s \(DDS rt%s, .*\), domain %s: 1 subscriber, acknowledged" %
                        (topic, topic, os.environ.get("ROS_DOMAIN_ID", "")), p.stdout) is not None,
              "report: " + p.stdout)
        peer.communicate(timeout=TIMEOUT_S)
        check(peer.returncode == 0, "the peer exited %s" % peer.returncode)
    finally:
        if peer.poll() is None:
            peer.kill()
            peer.wait()
    got = json.load(open(os.path.join(d, "got.json")))
    with open(os.path.join(d, "haptictwin-run.program.csv")) as f:
        rows = list(csv.reader(f))
    names = [c[2:] for c in rows[0] if c.startswith("q_")]
    check(got["joint_names"] == names, "joint names %s" % got["joint_names"])
    points = got["points"]
    check(len(points) == len(rows) - 1, "%d points for %d rows" % (len(points), len(rows) - 1))
    for k, (pt, row) in enumerate(zip(points, rows[1:])):
        # time_s is the program's whole ns as a double (shortest round trip): exact back to ns.
        t_ns = 1500000000 + round(float(row[0]) * 1e9)
        got_ns = pt["time_from_start"]["sec"] * 1000000000 + pt["time_from_start"]["nanosec"]
        check(got_ns == t_ns, "point %d: time_from_start %d ns, the CSV's %d" % (k, got_ns, t_ns))
        check(pt["positions"] == [float(x) for x in row[1:1 + len(names)]],
              "point %d: positions" % k)
        check(pt["velocities"] == [] and pt["accelerations"] == [], "point %d: position-only" % k)
        if FAILED:
            break


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", choices=["app", "ros2"])
    ap.add_argument("--program", required=True)
    ap.add_argument("--run", required=True)
    ap.add_argument("--batch")
    ap.add_argument("--models", required=True)
    ap.add_argument("--peer")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="program-test-")
    try:
        (app_tests if a.scenario == "app" else ros2_tests)(a, d)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    if FAILED:
        print("%d failed" % len(FAILED))
        return 1
    print("program %s ok" % a.scenario)
    return 0


if __name__ == "__main__":
    sys.exit(main())
