#!/usr/bin/env python3
"""examples/haptictwin-batch.sbatch on a real Slurm (issue 19, docs/batch.md "On a Slurm cluster").

Starts munged, slurmctld and slurmd for one local node in a temporary directory
(tests/slurm_local.py), then:
  1. submits the shipped script, unchanged, as an array of 4 tasks over a 16-job sweep; every
     task must complete, --merge-reports must say complete (exit 0), and every output must be
     byte-identical to a single-process run of the same manifest (the sidecars: equal but for
     their wall times);
  2. submits it again into a fresh directory and cancels one task (scancel) once it has
     published its first job; the merge must name that shard missing (exit 1). Re-submitted with
     --skip-done, only that shard's unpublished jobs run (the others are `done`, their files
     untouched: same inode and mtime) and the merge is complete; re-running that one task alone
     (HAPTICTWIN_SHARDS) finds all of its jobs done, and so does the script submitted without
     --array (the whole manifest, shard 0/1, on 2 threads).
The script's usage errors are checked first, without Slurm. Exit 77 (skipped) only when Slurm or
munge is not installed. The daemons are stopped on every path, SIGTERM and SIGINT included.

Usage: slurm_array_test.py <source dir> <build dir>
"""
import filecmp
import hashlib
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slurm_local  # noqa: E402

SHARDS = 4
JOBS = 16  # the sweep below: 4 robots x 2 d-cart-p x 2 waypoint tolerances
# One job should take about 1 s of CPU, long enough to cancel a task between its jobs. A job
# replays DURATION_S of wrench log; docs/performance.md measures about 100 simulated s per CPU
# s for a Panda writing every row, more with output-every (140 at 10): so 100 s is about 1 s
# (measured here with output-every 50: 1.15 s for the Panda, 1.0 s for the UR16e).
DURATION_S = 100
SIM_S_PER_CPU_S = 100
CPU_S = JOBS * DURATION_S / SIM_S_PER_CPU_S  # the whole sweep, once
CORES = os.cpu_count() or 1
# A whole array (or the single-process run): its CPU time spread over the cores, 10 times over
# for a busy machine, plus Slurm's own latencies (scheduling each task, starting its step).
WAIT_S = 10 * CPU_S / min(CORES, SHARDS) + 60
COMMAND_S = 30        # one command that runs no job (haptictwin-run of the log, a merge, --list)
# The whole test at most: 7 waits for an array or a run (the reference, part 1, part 2's first
# publication, its cancelled array, its re-run, the task alone, the plain job), 14 commands,
# the cluster's start and stop. CMake's TIMEOUT for SlurmArray is above it.
BOUND_S = (7 * WAIT_S + 14 * COMMAND_S + slurm_local.IDLE_WITHIN_S + 10 +
           slurm_local.STOP_WITHIN_S * 4 + slurm_local.KILL_WAIT_S + 15)
WALL_TIME_KEYS = {"wall_time_s", "steps_per_s"}  # in a sidecar's summary: differ run to run
KILLED = 1            # the task cancelled in part 2

MANIFEST = """\
# 16 jobs over a recorded wrench log: tests/slurm_array_test.py
[sweep replays]
vary robot = panda | scara | excavator | ur16e
vary d-cart-p = 25 | 50
vary waypoint-tolerance = 0 | 0.002
name = {robot}-d{d-cart-p}-w{waypoint-tolerance.index}
output = out/{robot}/d{d-cart-p}-w{waypoint-tolerance.index}.csv
input = %s
output-every = 50
"""


class Failure(Exception):
    pass


def say(text):
    print(text, flush=True)


def stop_on_signal(number, frame):
    raise SystemExit("interrupted by %s" % signal.Signals(number).name)


def run(argv, cwd, env=None, timeout=COMMAND_S, expect=(0,)):
    """Runs argv; its output is printed when its exit status is not one of `expect`."""
    result = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True,
                            timeout=timeout)
    if expect is not None and result.returncode not in expect:
        raise Failure("%s (in %s): exit %d, expected %s\n%s%s" % (
            " ".join(argv), cwd, result.returncode, " or ".join(map(str, expect)),
            result.stdout, result.stderr))
    return result


def stem(path):
    return path[:-4] if path.endswith(".csv") else path


def job_files(directory, output):
    """The files a published job left: its CSV, its waypoints when there are any, its sidecar."""
    files = [output, stem(output) + ".json"]
    if os.path.exists(os.path.join(directory, stem(output) + ".waypoints.csv")):
        files.append(stem(output) + ".waypoints.csv")
    return files


def published(directory, output):
    """True when the job's sidecar vouches for its CSV (docs/batch.md: the completion marker)."""
    try:
        with open(os.path.join(directory, stem(output) + ".json")) as f:
            sidecar = json.load(f)
        with open(os.path.join(directory, output), "rb") as f:
            return sidecar.get("output_sha256") == hashlib.sha256(f.read()).hexdigest()
    except (OSError, ValueError):
        return False


def without_wall_times(value):
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k not in WALL_TIME_KEYS}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


def compare_outputs(reference, other, what):
    """Every file under reference/out is in other/out, and the reverse: CSVs byte for byte,
    sidecars equal without their wall times."""
    def listing(root):
        found = set()
        for base, _, names in os.walk(os.path.join(root, "out")):
            found.update(os.path.relpath(os.path.join(base, n), root) for n in names)
        return found
    ours, theirs = listing(reference), listing(other)
    if ours != theirs:
        raise Failure("%s: the files differ from the single-process run's: only there %s, only "
                      "here %s" % (what, sorted(ours - theirs), sorted(theirs - ours)))
    for path in sorted(ours):
        a, b = os.path.join(reference, path), os.path.join(other, path)
        if path.endswith(".json"):
            with open(a) as fa, open(b) as fb:
                left, right = without_wall_times(json.load(fa)), without_wall_times(json.load(fb))
            if left != right:
                keys = sorted(k for k in set(left) | set(right) if left.get(k) != right.get(k))
                raise Failure("%s: sidecar %s differs from the single-process run's in %s" %
                              (what, path, keys))
        elif not filecmp.cmp(a, b, shallow=False):
            raise Failure("%s: %s is not byte-identical to the single-process run's" % (what,
                                                                                     path))
    say("%s: all %d files are identical to the single-process run's (CSVs and waypoints byte "
        "for byte, sidecars but for %s)" % (what, len(ours), ", ".join(sorted(WALL_TIME_KEYS))))


class Test:
    def __init__(self, source, build, root):
        self.source, self.bin, self.root = source, os.path.join(build, "bin"), root
        self.batch = os.path.join(self.bin, "haptictwin-batch")
        self.script = os.path.join(source, "examples", "haptictwin-batch.sbatch")
        self.manifest = os.path.join(root, "jobs.ini")
        self.cluster = slurm_local.LocalSlurm(os.path.join(root, "slurm"), say)
        self.env = dict(self.cluster.env, HAPTICTWIN_BIN=self.bin)
        self.env.pop("HAPTICTWIN_SHARDS", None)  # the script's default unless a step sets it

    # --- inputs ---------------------------------------------------------------------------------
    def make_inputs(self):
        log = os.path.join(self.root, "session_wrench.csv")
        say("recording a %d s wrench log (about %.1f s of CPU per job: %d simulated s per CPU s, "
            "docs/performance.md)" % (DURATION_S, DURATION_S / SIM_S_PER_CPU_S, SIM_S_PER_CPU_S))
        run([os.path.join(self.bin, "haptictwin-run"), "--wrench-log", log, "--duration",
             str(DURATION_S), "-o", os.path.join(self.root, "session.csv"), "--record-every",
             "1000", "--plot", "false"], self.root)
        with open(self.manifest, "w") as f:
            f.write(MANIFEST % log)
        listing = run([self.batch, "--manifest", self.manifest, "--list"], self.root).stdout
        rows = [line.split("\t") for line in listing.splitlines()]
        if rows[0] != ["index", "name", "output", "defined_at"] or len(rows) != JOBS + 1:
            raise Failure("--list of the sweep: expected its header and %d jobs, got:\n%s" %
                          (JOBS, listing))
        self.outputs = [row[2] for row in rows[1:]]  # by job index
        say("the sweep expands to %d jobs (--list), %d per shard; bounds: %d s per array, %d s "
            "per command" % (JOBS, JOBS // SHARDS, WAIT_S, COMMAND_S))

    def shard_jobs(self, shard):
        return list(range(shard, JOBS, SHARDS))

    # --- Slurm ----------------------------------------------------------------------------------
    def submit(self, work, options=(), args=(), array="0-%d" % (SHARDS - 1), cpus=1,
               reports="reports"):
        """Submits the shipped script as a user would (array None: a plain job); returns the
        job id."""
        argv = ["sbatch", "--parsable", "--cpus-per-task=%d" % cpus, "--chdir=" + work]
        if array is None:
            argv += ["--output=" + os.path.join(work, "slurm-%j.out")]
        else:
            argv += ["--array=" + array, "--output=" + os.path.join(work, "slurm-%A_%a.out")]
        argv += list(options) + [self.script, self.manifest, reports] + list(args)
        say("$ " + " ".join(argv))
        job = run(argv, work, self.env).stdout.strip().split(";")[0]
        say("submitted %sjob %s" % ("" if array is None else "array ", job))
        return job

    def wait_tasks(self, job, tasks, work):
        """{task: (state, exit code)} once every task in `tasks` has finished, within WAIT_S."""
        end = time.monotonic() + WAIT_S
        while time.monotonic() < end:
            finished = self.cluster.finished_tasks(job)
            if all(t in finished for t in tasks):
                say("job %s: %s" % (job, ", ".join("task %s %s (exit %s)" % (
                    "-" if t is None else t, finished[t][0], finished[t][1])
                    for t in sorted(finished, key=lambda t: -1 if t is None else t))))
                return finished
            time.sleep(0.2)
        raise Failure("job %s: tasks %s not finished within %d s (finished: %s)\n%s" % (
            job, tasks, WAIT_S, self.cluster.finished_tasks(job), task_outputs(work)))

    def expect_completed(self, job, tasks, work):
        finished = self.wait_tasks(job, tasks, work)
        bad = {t: s for t, s in finished.items() if t in tasks and s != ("COMPLETED", "0:0")}
        if bad:
            raise Failure("job %s: tasks not COMPLETED with exit 0: %s\n%s" % (
                job, bad, task_outputs(work)))

    def merge(self, work, expect):
        result = run([self.batch, "--manifest", self.manifest, "--merge-reports", "reports",
                      "--report", "merged.json"], work, timeout=COMMAND_S, expect=(expect,))
        with open(os.path.join(work, "merged.json")) as f:
            merged = json.load(f)
        say("merge: exit %d: %s" % (result.returncode,
                                    (result.stdout.strip().splitlines() or [""])[-1]))
        return result, merged

    def report(self, work, shard):
        with open(os.path.join(work, "reports", "shard-%d.json" % shard)) as f:
            return {r["index"]: r["status"] for r in json.load(f)["results"]}

    # --- the parts ------------------------------------------------------------------------------
    def usage_errors(self):
        """The script's own refusals, run with bash as Slurm would (no cluster needed)."""
        env = dict(os.environ, HAPTICTWIN_BIN=self.bin, SLURM_ARRAY_TASK_ID="1",
                   SLURM_ARRAY_TASK_COUNT="2", SLURM_ARRAY_TASK_MIN="1",
                   SLURM_ARRAY_TASK_MAX="2")
        for name in ("SLURM_JOB_ID", "HAPTICTWIN_SHARDS"):
            env.pop(name, None)
        cases = [
            ([], env, "usage: sbatch"),
            ([self.manifest, "reports"], env, "the array's tasks are 1-2, not 0-1"),
            ([self.manifest, "reports"], dict(env, HAPTICTWIN_BIN="/nonexistent",
                                              HAPTICTWIN_SHARDS="3"),
             "/nonexistent/haptictwin-batch: not found or not executable"),
        ]
        for args, case_env, message in cases:
            result = run(["bash", self.script] + args, self.root, case_env, expect=(2,))
            if message not in result.stderr:
                raise Failure("the script with %s: expected '%s' on stderr, got: %s" % (
                    args, message, result.stderr))
            say("the script refuses %s: %s" % (args or "no arguments", result.stderr.strip()))

    def single_process(self):
        work = os.path.join(self.root, "single")
        os.mkdir(work)
        say("the reference: the same manifest in one process (--threads %d)" % CORES)
        run([self.batch, "--manifest", self.manifest, "--threads", str(CORES)], work,
            timeout=WAIT_S)
        return work

    def whole_array(self, reference):
        work = os.path.join(self.root, "array")
        os.mkdir(work)
        say("\n== part 1: the array of %d tasks" % SHARDS)
        job = self.submit(work)
        self.expect_completed(job, range(SHARDS), work)
        result, merged = self.merge(work, 0)
        if not merged.get("complete") or merged.get("counts", {}).get("ok") != JOBS:
            raise Failure("merge of the whole array: not complete with %d ok: %s" % (
                JOBS, result.stdout))
        compare_outputs(reference, work, "the array's outputs")

    def killed_task(self, reference):
        work = os.path.join(self.root, "killed")
        os.mkdir(work)
        say("\n== part 2: task %d cancelled after its first published job, then --skip-done" %
            KILLED)
        job = self.submit(work)
        mine = [self.outputs[i] for i in self.shard_jobs(KILLED)]
        end = time.monotonic() + WAIT_S
        while not any(published(work, o) for o in mine):
            if time.monotonic() > end:
                raise Failure("task %d published no job within %d s\n%s" % (KILLED, WAIT_S,
                                                                            task_outputs(work)))
            time.sleep(0.05)
        say("task %d published its first job: $ scancel %s_%d" % (KILLED, job, KILLED))
        self.cluster.check_call(["scancel", "%s_%d" % (job, KILLED)])
        finished = self.wait_tasks(job, range(SHARDS), work)
        if finished[KILLED][0] != "CANCELLED":
            raise Failure("task %d: %s, expected CANCELLED: it finished before its cancel took "
                          "effect (are the jobs shorter than about 1 s?)" % (KILLED,
                                                                             finished[KILLED]))
        others = {t: s for t, s in finished.items() if t != KILLED and s != ("COMPLETED", "0:0")}
        if others:
            raise Failure("the other tasks did not all complete: %s\n%s" % (others,
                                                                            task_outputs(work)))
        done = [i for i in range(JOBS) if published(work, self.outputs[i])]
        unpublished = [i for i in self.shard_jobs(KILLED) if i not in done]
        if not unpublished:
            raise Failure("task %d published all its jobs before its cancel took effect" % KILLED)
        say("published: %d of %d jobs; task %d's jobs %s were not" % (len(done), JOBS, KILLED,
                                                                     unpublished))
        result, merged = self.merge(work, 1)
        line = "%d of %d shards reported (missing: %d)" % (SHARDS - 1, SHARDS, KILLED)
        if line not in result.stdout or merged["shards"]["missing"] != [KILLED] or \
                merged["complete"] or "--shard %d/%d --skip-done" % (KILLED, SHARDS) not in \
                result.stderr:
            raise Failure("the merge should name shard %d missing ('%s') and say how to re-run "
                          "it:\n%s%s" % (KILLED, line, result.stdout, result.stderr))
        stamps = {path: stamp(work, path) for i in done for path in job_files(work,
                                                                              self.outputs[i])}

        say("re-submitting the whole array with --skip-done")
        job = self.submit(work, args=["--skip-done"])
        self.expect_completed(job, range(SHARDS), work)
        for shard in range(SHARDS):
            statuses = self.report(work, shard)
            expected = {i: ("ok" if i in unpublished else "done") for i in self.shard_jobs(shard)}
            if statuses != expected:
                raise Failure("shard %d's report after --skip-done: %s, expected %s" % (
                    shard, statuses, expected))
        touched = [path for path, before in stamps.items() if stamp(work, path) != before]
        if touched:
            raise Failure("--skip-done rewrote the files of done jobs: %s" % touched)
        say("only jobs %s ran again; the %d files of the %d done jobs are untouched (inode, "
            "mtime)" % (unpublished, len(stamps), len(done)))
        result, merged = self.merge(work, 0)
        if not merged.get("complete"):
            raise Failure("the merge after --skip-done is not complete:\n" + result.stdout)
        compare_outputs(reference, work, "the outputs after the re-run")

        say("re-running task %d alone: --array=%d --export=ALL,HAPTICTWIN_SHARDS=%d" % (
            KILLED, KILLED, SHARDS))
        job = self.submit(work, ["--export=ALL,HAPTICTWIN_SHARDS=%d" % SHARDS],
                          ["--skip-done"], array=str(KILLED))
        self.expect_completed(job, [KILLED], work)
        statuses = self.report(work, KILLED)
        if set(statuses.values()) != {"done"} or sorted(statuses) != self.shard_jobs(KILLED):
            raise Failure("task %d alone with --skip-done: %s, expected all of %s done" % (
                KILLED, statuses, self.shard_jobs(KILLED)))
        say("task %d alone: its jobs %s all done" % (KILLED, sorted(statuses)))

        cpus = min(2, CORES)
        say("the whole manifest as one plain job (no --array) on %d CPUs, with --skip-done" %
            cpus)
        job = self.submit(work, args=["--skip-done"], array=None, cpus=cpus,
                          reports="whole")
        self.expect_completed(job, [None], work)
        with open(os.path.join(work, "whole", "shard-0.json")) as f:
            whole = json.load(f)
        statuses = {r["index"]: r["status"] for r in whole["results"]}
        if whole["shard"] != {"index": 0, "count": 1} or whole["threads"] != cpus or \
                statuses != {i: "done" for i in range(JOBS)}:
            raise Failure("the plain job's report: shard %s, %s threads, statuses %s; expected "
                          "shard 0/1, %d threads, all %d jobs done" % (
                              whole["shard"], whole["threads"], statuses, cpus, JOBS))
        say("the plain job ran shard 0/1 on %d threads: all %d jobs done" % (cpus, JOBS))


def stamp(directory, path):
    info = os.stat(os.path.join(directory, path))
    return info.st_ino, info.st_mtime_ns


def task_outputs(work):
    text = []
    for name in sorted(os.listdir(work)):
        if name.startswith("slurm-") and name.endswith(".out"):
            with open(os.path.join(work, name), errors="replace") as f:
                text.append("--- %s\n%s" % (name, f.read()[-3000:]))
    return "\n".join(text)


def main():
    source, build = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    missing = slurm_local.missing_binaries()
    if missing:
        say("skipped: %s not installed; install them with tools/install-deps.sh (Debian: "
            "apt-get install slurm-wlm munge)" % ", ".join(missing))
        return 77
    if os.geteuid() != 0:
        say("FAIL: the local Slurm needs root (slurmd starts each job as its user): run ctest "
            "-L slurm as root, as CI does")
        return 1
    signal.signal(signal.SIGTERM, stop_on_signal)
    signal.signal(signal.SIGINT, stop_on_signal)
    start = time.monotonic()
    say("every step is bounded in time; the whole test takes at most %d s" % BOUND_S)
    with tempfile.TemporaryDirectory(prefix="haptictwin-slurm-") as root:
        os.chmod(root, 0o711)  # searchable by all, as munged wants the path to its socket
        test = Test(source, build, root)
        try:
            test.usage_errors()
            test.make_inputs()
            reference = test.single_process()
            test.cluster.start()
            test.whole_array(reference)
            test.killed_task(reference)
        except (Failure, RuntimeError, subprocess.SubprocessError, OSError, KeyError,
                ValueError) as e:  # a report or a listing not as expected included
            say("FAIL: %s" % e)
            say("the daemons' logs:\n" + test.cluster.logs())
            return 1
        finally:
            test.cluster.stop()
    say("slurm array ok (%.0f s)" % (time.monotonic() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
