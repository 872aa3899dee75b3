#!/usr/bin/env python3
"""haptictwin-node --device ros2 against haptictwin-ros2-peer over Cyclone DDS (docs/ros2.md).

Usage: ros2_end_to_end_test.py SCENARIO --node NODE --peer PEER --batch BATCH
Scenarios: closed-loop (10 s, replayed bit for bit in batch), reliable, best-effort-pose,
silent-sensor, wrong-frame, sigterm, driver-lost, unreachable, wire-names (tshark). Run under tests/dds_test_domain.sh
(ROS_DOMAIN_ID of this process's own, CYCLONEDDS_URI = the loopback configuration); prints
"ros2 <scenario> ok" on success, exits 77 when a capture is not permitted (ctest: skipped).
Every wait is bounded; nothing is asserted about how fast anything was.
"""
import argparse
import csv
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77
# Twin placement given to both ends: a translation and a yaw, so /tf is checked through X_HR.
X_HR = "0.02,0.01,0,0,0,0.05"
# Tests that are not about the watchdogs set them to this (s): no stall of this shared VM trips
# them (a freeze zeroes the twin's velocity, and the replay would differ), a dead peer still ends
# the session (as tests/test_node_loopback.cpp does).
HANG_TIMEOUT = "5"


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


class Run:
    def __init__(self, args, workdir):
        self.a = args
        self.dir = workdir
        self.procs = []

    def path(self, name):
        return os.path.join(self.dir, name)

    def spawn(self, cmd, log):
        out = open(self.path(log), "w")
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, cwd=self.dir)
        p.log = log
        self.procs.append(p)
        return p

    def log(self, p):
        with open(self.path(p.log)) as f:
            return f.read()

    def wait(self, p, timeout_s, what):
        try:
            return p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            raise Failure(f"{what} still running after {timeout_s} s:\n{self.log(p)}")

    def wait_for_line(self, p, text, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if text in self.log(p):
                return
            if p.poll() is not None:
                break
            time.sleep(0.05)
        raise Failure(f"'{text}' not printed within {timeout_s} s:\n{self.log(p)}")

    def wait_for_rendering(self, node, steps, timeout_s):
        """Until the node's partial CSV holds `steps` rendered rows (after its header and initial
        row): what the node did, not a time that a slowed start-up could outlast."""
        partial = self.path("run.csv.partial")
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if node.poll() is not None:
                raise Failure(f"haptictwin-node ended before {steps} steps:\n{self.log(node)}")
            if os.path.exists(partial):
                with open(partial, "rb") as f:
                    if sum(1 for _ in f) >= steps + 2:
                        return
            time.sleep(0.05)
        raise Failure(f"haptictwin-node did not render {steps} steps within {timeout_s} s:\n"
                      f"{self.log(node)}")

    def kill_all(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()

    def peer(self, extra, bound_s=60):
        return self.spawn([self.a.peer, "--report", self.path("peer.json"), "--X_HR", X_HR,
                           "--duration", str(bound_s)] + extra, "peer.log")

    def node(self, extra):
        return self.spawn([self.a.node, "--device", "ros2", "--output", self.path("run.csv"),
                           "--X_HR", X_HR] + extra, "node.log")

    def finish(self, node, peer, node_timeout_s):
        rc = self.wait(node, node_timeout_s, "haptictwin-node")
        check(rc == 0, f"haptictwin-node exited {rc}:\n{self.log(node)}")
        # The peer ends itself 1 s after the last target (--exit-after-silence).
        rc = self.wait(peer, 20, "haptictwin-ros2-peer")
        report = load_json(self.path("peer.json"))
        check(rc == 0, f"the peer's checks failed (exit {rc}): {json.dumps(report['checks'])}"
                       f"\n{self.log(peer)}")
        return load_json(self.path("run.json")), report


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def column(header, rows, name):
    i = header.index(name)
    return [r[i] for r in rows]


def check_twin_topics(report):
    """The peer saw the twin: JointState, /tf and the description all checked and passed."""
    for key in ("twin_joint_states", "tf", "description", "targets"):
        c = report["checks"][key]
        check(c["passed"] > 0 and c["failed"] == 0, f"peer check {key}: {c}")


def check_replay(run, summary):
    """The node's wrench log replayed in batch gives the node's joint trajectory bit for bit."""
    rc = subprocess.run([run.a.batch, "--input", run.path("run.wrench.csv"), "--output",
                         run.path("replay.csv"), "--model", "panda", "--dt", "0.001", "--X_HR",
                         X_HR], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=120)
    check(rc.returncode == 0, f"haptictwin-batch exited {rc.returncode}: {rc.stdout.decode()}")
    h, rows = read_csv(run.path("run.csv"))
    hr, replay = read_csv(run.path("replay.csv"))
    check(len(replay) == len(rows), f"replay has {len(replay)} rows, the node's CSV {len(rows)}")
    # Every column both write, by name: the joints and every other state the replay recomputes.
    shared = [c for c in h if c in hr]
    q_columns = [c for c in shared if c.startswith("q_") or c.startswith("qd_")]
    check(len(q_columns) == 14, f"joint columns shared: {q_columns}")
    check(len(shared) == len(hr), f"replay columns not in the node's CSV: "
                                  f"{[c for c in hr if c not in h]}")
    for name in shared:
        a, b = column(h, rows, name), column(hr, replay, name)
        differing = sum(x != y for x, y in zip(a, b))
        check(differing == 0, f"{name}: {differing} rows differ between the node and the replay")
    check(summary["node"]["replay_exact"] is True, "the node's JSON says replay_exact false")


def check_session_whole(run, summary):
    """CSV rows = the steps the JSON records (+ the initial row); the sidecar names the files."""
    node = summary["node"]
    steps = node["rendering_cycles"]
    _, rows = read_csv(run.path("run.csv"))
    check(len(rows) == steps + 1, f"{len(rows)} CSV rows for {steps} steps (+1 initial row)")
    check(node["rows_written"] == steps, f"rows_written {node['rows_written']}, steps {steps}")
    check(node["records_dropped"] == 0, f"records_dropped {node['records_dropped']}")
    _, log_rows = read_csv(run.path("run.wrench.csv"))
    check(len(log_rows) == steps, f"{len(log_rows)} wrench log rows for {steps} steps (one each)")
    with open(run.path("run.wrench.csv"), "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    check(summary["input_sha256"] == digest, "the sidecar's input_sha256 is not the wrench log's")
    check(sorted(summary["outputs"]) == sorted(run.path(f) for f in
                                               ("run.csv", "run.wrench.csv", "run.json")),
          f"outputs {summary['outputs']}")


def twin_travel(run):
    h, rows = read_csv(run.path("run.csv"))
    x, y = column(h, rows, "p_RE_x"), column(h, rows, "p_RE_y")
    return max(math.hypot(float(a) - float(x[0]), float(b) - float(y[0])) for a, b in zip(x, y))


def quiet_watchdogs():
    return ["--watchdog", HANG_TIMEOUT, "--ros2-max-pose-age", HANG_TIMEOUT]


def closed_loop(run):
    peer = run.peer(["--setpoint-timeout", HANG_TIMEOUT])
    node = run.node(["--duration", "10"] + quiet_watchdogs())
    summary, report = run.finish(node, peer, 120)
    n = summary["node"]
    check(n["rendering_cycles"] == 10000, f"rendering_cycles {n['rendering_cycles']}")
    check(n["freezes"] == 0, f"{n['freezes']} freezes (bit-exact replay needs none)")
    check(summary["summary"]["allocations_per_step"] == 0,
          f"allocations on the loop's thread: {summary['summary']['allocations_per_step']}"
          " per step")
    check(n["link"]["sent"] > 0 and report["received"]["targets"] > 0,
          f"targets sent {n['link']['sent']}, received {report['received']['targets']}")
    check(n["link"]["received"] > 0, "the node took no wrench")
    check(twin_travel(run) > 0.05, f"the hand moved the twin only {twin_travel(run)} m")
    check_twin_topics(report)
    check_session_whole(run, summary)
    check_replay(run, summary)


def short_loop(run, peer_extra, node_extra):
    peer = run.peer(["--setpoint-timeout", HANG_TIMEOUT] + peer_extra)
    node = run.node(["--duration", "3"] + quiet_watchdogs() + node_extra)
    summary, report = run.finish(node, peer, 90)
    n = summary["node"]
    check(n["rendering_cycles"] == 3000, f"rendering_cycles {n['rendering_cycles']}")
    check(n["link"]["received"] > 0 and n["link"]["poses_received"] > 0,
          f"link {n['link']}")
    check(twin_travel(run) > 0.005, f"the hand moved the twin only {twin_travel(run)} m")
    check_twin_topics(report)
    return summary, report


def reliable(run):
    short_loop(run, ["--wrench-reliability", "reliable"], [])


def best_effort_pose(run):
    short_loop(run, ["--wrench-reliability", "best-effort", "--pose-source", "pose"],
               ["--ros2-pose-source", "pose"])


def silent_sensor(run):
    peer = run.peer(["--silent-at", "1.5", "--silent-for", "0.5"])
    node = run.node(["--duration", "4"])
    summary, report = run.finish(node, peer, 90)
    n = summary["node"]
    # The silence is [1.5, 2) s after the grip by the peer's clock: the wrenches on either side
    # of it are at least its length apart.
    check(report["sent"]["silent_skipped"] > 0 and report["sent"]["longest_wrench_gap_s"] >= 0.5,
          f"peer sent {report['sent']}")
    check(n["freezes"] > 0 and n["watchdog_trips"] > 0,
          f"freezes {n['freezes']}, watchdog_trips {n['watchdog_trips']}")
    # --duration counts twin time: 4000 steps means rendering resumed after the silence.
    check(n["rendering_cycles"] == 4000, f"rendering_cycles {n['rendering_cycles']}")


def wrong_frame(run):
    count, force = 20, 500.0
    peer = run.peer(["--wrong-frame-at", "1.5", "--wrong-frame-count", str(count),
                     "--wrong-frame-force", str(force)])
    node = run.node(["--duration", "4"])
    summary, report = run.finish(node, peer, 90)
    wrong = summary["node"]["link"]["wrong_frame"]
    check(report["sent"]["wrong_frame"] == count, f"peer sent {report['sent']}")
    check(0 < wrong <= count, f"wrong_frame {wrong} of {count} sent")
    # Each wrong sample carries +500 N: had one been taken, a raw reading would show it.
    h, rows = read_csv(run.path("run.csv"))
    fx, fy, fz = (column(h, rows, f"f_raw_F_H_{a}") for a in "xyz")
    biggest = max(math.sqrt(float(a) ** 2 + float(b) ** 2 + float(c) ** 2)
                  for a, b, c in zip(fx, fy, fz))
    check(biggest < force / 2, f"a raw reading of {biggest} N: a wrong-frame sample was taken")


def sigterm(run):
    peer = run.peer(["--setpoint-timeout", HANG_TIMEOUT])
    node = run.node(["--duration", "0"] + quiet_watchdogs())
    run.wait_for_rendering(node, 501, 60)
    node.send_signal(signal.SIGTERM)
    summary, _ = run.finish(node, peer, 30)
    check(summary["node"]["rendering_cycles"] > 500,
          f"only {summary['node']['rendering_cycles']} steps before SIGTERM")
    check_session_whole(run, summary)
    check_replay(run, summary)


def driver_lost(run):
    """A driver that dies after some rendering: the device ends its session after
    --reconnect-timeout with no wrench, the node ends by itself at --connect-timeout with exit 1,
    "device_lost" in its JSON, and the recording up to the loss kept.
    The driver is stopped once the node has rendered, by what the node wrote: CI saw a peer that
    lived a fixed time outlasted by the node's start-up restarts on a busy machine."""
    peer = run.peer(["--setpoint-timeout", HANG_TIMEOUT])
    node = run.node(["--duration", "0", "--connect-timeout", "2"])
    run.wait_for_rendering(node, 200, 60)
    peer.send_signal(signal.SIGTERM)  # the driver goes; its checks so far are reported
    rc = run.wait(peer, 20, "haptictwin-ros2-peer")
    check(rc == 0, f"the peer's checks failed (exit {rc}):\n{run.log(peer)}")
    # Bound: the peer is gone, so reconnect (1 s) + connect (2 s) timeouts, plus this VM's stalls.
    rc = run.wait(node, 30, "haptictwin-node after the driver died")
    check(rc == 1, f"haptictwin-node exited {rc}, not 1:\n{run.log(node)}")
    check("the device was lost after" in run.log(node), f"no loss said:\n{run.log(node)}")
    summary = load_json(run.path("run.json"))
    check(summary["node"]["device_lost"] is True, "the node's JSON says device_lost false")
    check(summary["node"]["rendering_cycles"] >= 200,
          f"only {summary['node']['rendering_cycles']} steps before the loss")
    check_session_whole(run, summary)


def unreachable(run):
    """A twin placed where the UR16e cannot reach its flange pose (docs/ros2.md, docs/fit.md): with
    the joint-states pose source the node knows the haptic robot's model, checks the twin's
    initial flange pose with its IK before anything starts, and refuses (exit 2) with the numbers
    and the fix; no participant, no file."""
    X_HR_far = "0.6,0,0.3,0,0,3.1416"
    node = run.spawn([run.a.node, "--device", "ros2", "--output", run.path("run.csv"),
                      "--model", "excavator", "--X_HR", X_HR_far, "--duration", "1"],
                     "node.log")
    rc = run.wait(node, 60, "haptictwin-node with an unreachable twin")
    log = run.log(node)
    check(rc == 2, f"haptictwin-node exited {rc}, not 2:\n{log}")
    for said in ("initial flange pose X_HF* = (", "is not reachable", "--X_HR",
                 "haptictwin-fit --search"):
        check(said in log, f"'{said}' not said:\n{log}")
    check(not os.path.exists(run.path("run.csv")) and not os.path.exists(run.path("run.json")),
          f"files written: {os.listdir(run.dir)}")


# What ROS 2 expects on the wire (rmw_cyclonedds): topic "rt/<name>", type
# "<pkg>::msg::dds_::<Type>_".
EXPECTED_WIRE = {
    "rt/force_torque_sensor_broadcaster/wrench": "geometry_msgs::msg::dds_::WrenchStamped_",
    "rt/cartesian_motion_controller/target_frame": "geometry_msgs::msg::dds_::PoseStamped_",
    "rt/joint_states": "sensor_msgs::msg::dds_::JointState_",
    "rt/haptictwin/joint_states": "sensor_msgs::msg::dds_::JointState_",
    "rt/tf": "tf2_msgs::msg::dds_::TFMessage_",
    "rt/haptictwin/robot_description": "std_msgs::msg::dds_::String_",
}


def wire_names(run):
    domain = int(os.environ["ROS_DOMAIN_ID"])
    first_port = 7400 + 250 * domain  # RTPS: PB + DG * domain, every port of it below + 250
    capture = run.path("discovery.pcapng")
    if shutil.which("tshark") is None:
        raise Failure("tshark is not installed (tools/install-deps.sh installs it)")
    # Stopped by SIGINT once both processes ended, so the capture covers their whole session
    # however slowly a busy machine starts them (a fixed -a duration once ended it too early);
    # -a duration bounds it if this script dies.
    tshark = run.spawn(["tshark", "-i", "lo", "-f",
                        f"udp portrange {first_port}-{first_port + 249}", "-a", "duration:120",
                        "-w", capture], "tshark.log")
    deadline = time.monotonic() + 10
    while "Capturing on" not in run.log(tshark):
        if tshark.poll() is not None or time.monotonic() > deadline:
            text = run.log(tshark)
            if "ermission" in text or "not permitted" in text:
                print(f"ros2 wire-names skipped: tshark may not capture on lo here: {text}")
                sys.exit(SKIP)
            raise Failure(f"tshark did not start capturing:\n{text}")
        time.sleep(0.05)
    # The peer's own topics are renamed, so every expected name on the wire is the node's.
    renamed = []
    for option in ("wrench-topic", "joint-state-topic", "target-topic", "twin-joint-state-topic",
                   "tf-topic", "description-topic"):
        renamed += [f"--{option}", "/wiretest/" + option.replace("-", "_")]
    peer = run.peer(renamed + ["--expect-twin", "false", "--exit-after-silence", "0"], 6)
    node = run.node(["--duration", "1", "--connect-timeout", "3"])
    run.wait(node, 30, "haptictwin-node")  # fails to connect (no sample): its exit code is 1
    rc = run.wait(peer, 20, "haptictwin-ros2-peer")
    check(rc == 0, f"haptictwin-ros2-peer exited {rc}:\n{run.log(peer)}")
    tshark.send_signal(signal.SIGINT)  # flushes and closes the capture file
    run.wait(tshark, 30, "tshark")
    out = subprocess.run(["tshark", "-r", capture, "-Y", "rtps", "-T", "fields", "-e",
                          "rtps.param.topicName", "-e", "rtps.param.typeName"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60)
    check(out.returncode == 0, f"tshark -r: {out.stderr.decode()}")
    seen = set()
    for line in out.stdout.decode().splitlines():
        fields = line.split("\t")
        if len(fields) != 2 or not fields[0]:
            continue
        topics, types = fields[0].split(","), fields[1].split(",")
        check(len(topics) == len(types), f"a packet with topics {topics} and types {types}")
        seen.update(zip(topics, types))
    check(any(t.startswith("rt/wiretest/") for t, _ in seen),
          f"the peer's endpoints are not in the capture (decoding failed?): {sorted(seen)}")
    for topic, type_name in EXPECTED_WIRE.items():
        check((topic, type_name) in seen,
              f"{topic} with type {type_name} not announced; seen: {sorted(seen)}")


SCENARIOS = {
    "closed-loop": closed_loop,
    "reliable": reliable,
    "best-effort-pose": best_effort_pose,
    "silent-sensor": silent_sensor,
    "wrong-frame": wrong_frame,
    "sigterm": sigterm,
    "driver-lost": driver_lost,
    "unreachable": unreachable,
    "wire-names": wire_names,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", choices=sorted(SCENARIOS))
    ap.add_argument("--node", required=True)
    ap.add_argument("--peer", required=True)
    ap.add_argument("--batch", required=True)
    ap.add_argument("--keep", help="keep the run's files in this directory")
    args = ap.parse_args()
    for tool in ("node", "peer", "batch"):  # the processes run in the work directory
        setattr(args, tool, os.path.abspath(getattr(args, tool)))
    domain = os.environ.get("ROS_DOMAIN_ID", "")
    if not domain.isdigit() or not 100 <= int(domain) < 200 or "CYCLONEDDS_URI" not in os.environ:
        print("run under tests/dds_test_domain.sh: a test domain in [100, 200) of this process's "
              "own and the loopback CYCLONEDDS_URI (never the default domain)", file=sys.stderr)
        return 2
    workdir = args.keep or tempfile.mkdtemp(prefix="ros2-" + args.scenario + "-")
    os.makedirs(workdir, exist_ok=True)
    run = Run(args, workdir)
    try:
        SCENARIOS[args.scenario](run)
    except Failure as e:
        print(f"ros2 {args.scenario} FAILED (domain {domain}, files in {workdir}): {e}")
        return 1
    finally:
        run.kill_all()
    print(f"ros2 {args.scenario} ok (domain {domain})")
    if not args.keep:
        shutil.rmtree(workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
