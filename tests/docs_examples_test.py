#!/usr/bin/env python3
"""Runs the example commands of README.md and docs/ as written (issue 22).

The commands are the lines of the ```sh blocks of each document, taken from the markdown
itself, so this test cannot drift from the docs. They run in document order, README first, in
a temporary directory laid out like a checkout (build/ and the tracked top-level source entries
symlinked, never an untracked or ignored one such as a user's outputs or link.key; ../shared
linked where it exists), so that later commands use earlier outputs as a user's would. A
command that would write through a link into the source fails. On Ctrl-C or SIGTERM every
started process group is killed and the temporary directory removed; a fixed port that a
command binds (--serve PORT, the device process's UDP port) must be free before it starts.
Each must exit 0 (or the code its comment documents, '# exits N') and leave the outputs it names (-o, --output, --output-dir, --wrench-log, a
manifest's outputs). An ```ini or ```bash block whose first line is '# examples/NAME' (a
script's second, after its '#!' line) must be the text of that shipped file; ```bash blocks are
not run (the Slurm script and its submissions: tests/slurm_array_test.py runs them on a real
Slurm).

A command that cannot run unattended follows one of the RULES below, printed when it applies.

Usage: docs_examples_test.py <source dir> <build dir> [document...]
"""
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

DOCUMENTS = ["README.md", "docs/batch.md", "docs/contact.md", "docs/experiments.md", "docs/fit.md",
             "docs/node.md",
             "docs/program.md", "docs/ros2.md", "docs/visual.md"]
TIMEOUT_S = 300      # one command; the whole test takes about 3 minutes on 2 busy cores
BACKGROUND_EXIT_S = 30  # a background device process (--exit-on-stop) after its node stopped
STARTUP_S = 60       # until an interrupted command's first output, or a served page answers
CTRL_C_AFTER_S = 5   # a session interrupted as a user would: ramp and tare take about 2 s
DEVICE_PORT = 47000  # haptictwin-device-sim's UDP port without --listen (docs/node.md)
# The top-level entries of a checkout, when the source is not a git checkout (a tarball): the
# test checks this list against `git ls-files` whenever it can.
TRACKED_TOP = [".ci", ".clang-format", ".gitignore", "CMakeLists.txt", "README.md", "apps",
               "bench", "cmake", "docs", "examples", "fuzz", "include", "meshes", "models",
               "ros2", "src", "tests", "tools", "web"]
STARTED = []         # every Process, killed by process group on any exit (kill_started)

RULES = {
    "setup": "the set-up and test commands are what CI runs (.ci/run); not run from a test",
    "shared": "needs ../shared (the paper's URDF corpus), absent here",
    "bench": "a benchmark: a timing measurement of a minute or more on a quiet machine, run by "
             "hand (docs/performance.md), not by this test",
    "help": "--help: exit 0 and a non-empty listing",
    "background": "'&': started in the background; it must exit 0 after the next command "
                  "(--exit-on-stop)",
    "ctrl-c": "'Ctrl-C': interrupted with SIGINT after %d s (it prints only when it stops); a "
              "clean stop exits 0" % CTRL_C_AFTER_S,
    "serve": "--serve PORT: http://127.0.0.1:PORT/ must answer 200 with the page, then the app "
             "is interrupted with SIGINT (the node stops cleanly, exit 0; the other apps do not "
             "catch SIGINT and end by it, as on a user's Ctrl-C)",
    "no-web": "--serve needs the built browser view (web/dist, built by tools/install-deps.sh), "
              "absent here",
    "visualize": "--visualize: on a virtual display (Xvfb); alive 3 s after its first output, "
                 "then interrupted with SIGINT (the node stops cleanly, exit 0; the other apps "
                 "end by it)",
    "no-display": "--visualize needs a display, and Xvfb is not installed",
    "repeat": "the same command ran already",
    "exit-code": "'# exits N': the exit code the document gives (haptictwin-fit's 1 for a robot "
                 "that does not fit), not 0",
}


def blocks(text, lang):
    """(line number, lines) of each ```lang block, indented ones (in a list) included."""
    out, current, start = [], None, 0
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if current is None and stripped == "```" + lang:
            current, start = [], number + 1
        elif current is not None and stripped == "```":
            out.append((start, current))
            current = None
        elif current is not None:
            current.append(line)
    return out


def commands(start, lines):
    """(line number, command) of a sh block: '\\' continuations joined, comment lines skipped."""
    out, pending, at = [], "", start
    for offset, line in enumerate(lines):
        if not pending:
            at = start + offset
            if not line.strip() or line.strip().startswith("#"):
                continue
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        out.append((at, (pending + line).strip()))
        pending = ""
    return out


def split_comment(command):
    """The command without its trailing comment, and the comment."""
    at = command.find(" #")
    while at >= 0:
        head = command[:at]
        if head.count('"') % 2 == 0 and head.count("'") % 2 == 0:
            return head.rstrip(), command[at + 2:].strip()
        at = command.find(" #", at + 1)
    return command, ""


def named_outputs(words, cwd):
    """The files and directories a command says it writes."""
    outputs = []
    # haptictwin-program's and haptictwin-fit's -o is a stem: its sidecar, <stem>.json, is the
    # file it ends with.
    stem_tools = ("haptictwin-program", "haptictwin-fit")
    stem_suffix = ".json" if words and words[0].endswith(stem_tools) else ""
    for flag, value in zip(words, words[1:]):
        if flag in ("-o", "--output", "--output-dir", "--wrench-log"):
            outputs.append(value + (stem_suffix if flag in ("-o", "--output") else ""))
        if flag == "--manifest" and "--shard" not in words:
            with open(os.path.join(cwd, value), encoding="utf-8") as manifest:
                outputs += re.findall(r"^output\s*=\s*(\S+)", manifest.read(), re.M)
    return outputs


class Process:
    """A started command whose merged output is collected line by line."""

    def __init__(self, argv, cwd, env):
        self.popen = subprocess.Popen(argv, cwd=cwd, env=env, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, errors="replace",
                                      start_new_session=True)
        STARTED.append(self)
        self.lines = []
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.popen.stdout:
            self.lines.append(line)

    def wait_for_output(self, seconds):
        end = time.monotonic() + seconds
        while not self.lines and self.popen.poll() is None and time.monotonic() < end:
            time.sleep(0.05)
        return bool(self.lines)

    def interrupt(self):
        # The app itself, not the bash or xvfb-run above it: as a terminal's Ctrl-C would.
        os.killpg(self.popen.pid, signal.SIGINT)

    def finish(self, seconds):
        try:
            rc = self.popen.wait(seconds)
        except subprocess.TimeoutExpired:
            os.killpg(self.popen.pid, signal.SIGKILL)
            rc = "killed after %d s" % seconds
        self.reader.join(5)
        return rc

    def tail(self):
        return "".join(self.lines[-15:])


def kill_started():
    """Kills the process group of every started command still running (a device process holding
    its port, a --serve app), so that no child outlives the test."""
    for process in STARTED:
        if process.popen.poll() is None:
            try:
                os.killpg(process.popen.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            process.popen.wait()


def bound_ports(words):
    """(port, "TCP" or "UDP") of each fixed port that the command binds."""
    ports = []
    for flag, value in zip(words, words[1:]):
        if flag == "--serve" and value.rsplit(":", 1)[-1] not in ("", "0"):
            ports.append((int(value.rsplit(":", 1)[-1]), "TCP"))
        if flag == "--listen":
            ports.append((int(value.rsplit(":", 1)[-1]), "UDP"))
    if any(w.endswith("haptictwin-device-sim") for w in words) and "--listen" not in words:
        ports.append((DEVICE_PORT, "UDP"))
    return ports


def port_problem(port, kind):
    """"" when 127.0.0.1:port is free for `kind`; otherwise what holds it, and how to free it."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM if kind == "TCP" else socket.SOCK_DGRAM)
    try:
        if kind == "TCP":
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the apps do
        sock.bind(("127.0.0.1", port))
        return ""
    except OSError as e:
        holder = "another process"
        if shutil.which("ss"):
            listing = subprocess.run(["ss", "-Hlnp" + ("t" if kind == "TCP" else "u"),
                                      "sport = :%d" % port], capture_output=True, text=True)
            users = re.findall(r"users:\(\((.*?)\)\)", listing.stdout)
            if users:
                holder = "; ".join(users)
        return ("%s port %d is in use (%s) by %s: the docs' command needs it; stop that process "
                "and run the test again" % (kind, port, e.strerror, holder))
    finally:
        sock.close()


def fetch(port, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            with urllib.request.urlopen("http://127.0.0.1:%d/" % port, timeout=5) as page:
                return page.status, page.read().decode("utf-8", "replace")
        except OSError:
            time.sleep(0.2)
    return None, ""


class Runner:
    def __init__(self, source, checkout, env):
        self.source, self.cwd, self.env = source, checkout, env
        self.failures, self.ran, self.skipped = [], 0, 0
        self.background = []
        self.seen = {}
        self.xvfb, self.display_name = None, ""
        self.has_shared = os.path.isdir(os.path.join(checkout, "..", "shared"))
        self.has_web = bool(env.get("HAPTICTWIN_WEB_DIR")) or os.path.isfile(
            os.path.join(source, "web", "dist", "index.html"))

    def say(self, where, command, verdict):
        print("%s: %s\n    %s" % (where, command, verdict), flush=True)

    def fail(self, where, command, why, tail=""):
        self.failures.append("%s: %s: %s" % (where, command, why))
        self.say(where, command, "FAIL: " + why + ("\n" + tail if tail else ""))

    def skip(self, where, command, rule):
        self.skipped += 1
        self.say(where, command, "skipped: " + RULES[rule])

    def argv(self, command):
        return ["bash", "-c", "set -o pipefail; " + command]

    def run(self, where, command):
        bare, comment = split_comment(command)
        words = shlex.split(bare)
        key = " ".join(words)
        inside = self.outputs_in_source(words)
        if inside:
            return self.fail(where, command, "its output %s is in the source tree (a link to %s "
                             "in this checkout): the docs' outputs belong in the user's "
                             "directory" % (inside[0], self.source))
        if "tools/install-deps.sh" in bare:
            return self.skip(where, command, "setup")
        if "../shared" in bare and not self.has_shared:
            return self.skip(where, command, "shared")
        if re.search(r"\./build/bin/bench_|(^|[ ;&])(\./)?bench/bench_", bare):
            return self.skip(where, command, "bench")
        busy = "; ".join(filter(None, (port_problem(p, k) for p, k in bound_ports(words))))
        if bare.endswith("&"):  # a device process serves each node that follows it: always
            if busy:
                return self.fail(where, command, busy)
            self.say(where, command, "started: " + RULES["background"])
            self.background.append((where, command,
                                    Process(self.argv(bare[:-1]), self.cwd, self.env)))
            return
        if key in self.seen:
            self.skipped += 1
            return self.say(where, command, "skipped: %s (%s)" % (RULES["repeat"],
                                                                self.seen[key]))
        self.seen[key] = where
        start = time.monotonic()
        serve = re.search(r"--serve (\d+)", bare)
        visualize = "--visualize" in words
        if serve and not self.has_web:
            return self.skip(where, command, "no-web")
        if visualize and not self.display():
            return self.skip(where, command, "no-display")
        if busy:  # checked last: a skipped command binds nothing
            return self.fail(where, command, busy)
        self.ran += 1
        env = dict(self.env, DISPLAY=self.display()) if visualize else self.env
        process = Process(self.argv(bare), self.cwd, env)
        rules = []
        ok_codes = (0,)
        if "--help" in words:
            rules.append("help")
        if serve:
            rules.append("serve")
            status, page = fetch(int(serve.group(1)), STARTUP_S)
            if status != 200 or "<html" not in page.lower():
                process.interrupt()
                process.finish(TIMEOUT_S)
                return self.fail(where, command, "http://127.0.0.1:%s/ answered %s" %
                                 (serve.group(1), status), process.tail())
            if visualize:
                time.sleep(3)
            process.interrupt()
            if "haptictwin-node" not in bare:
                ok_codes = (0, -signal.SIGINT, 128 + signal.SIGINT)
        elif visualize or "Ctrl-C" in comment:
            rules.append("visualize" if visualize else "ctrl-c")
            if not visualize:
                time.sleep(CTRL_C_AFTER_S)
            elif not process.wait_for_output(STARTUP_S):
                process.interrupt()
                return self.fail(where, command, "no output within %d s" % STARTUP_S)
            else:
                time.sleep(3)
            if process.popen.poll() is not None:
                return self.fail(where, command, "ended before its interruption (exit %s)" %
                                 process.finish(0), process.tail())
            process.interrupt()
            if visualize and "haptictwin-node" not in bare:
                ok_codes = (0, -signal.SIGINT, 128 + signal.SIGINT)
        documented = re.search(r"\bexits (\d+)\b", comment)
        if documented:
            rules.append("exit-code")
            ok_codes = (int(documented.group(1)),)
        rc = process.finish(TIMEOUT_S)
        if rc not in ok_codes:
            return self.fail(where, command, "exit %s" % rc, process.tail())
        if "help" in rules and not process.lines:
            return self.fail(where, command, "--help printed nothing")
        for path in named_outputs(words, self.cwd):
            if not os.path.exists(os.path.join(self.cwd, path)):
                return self.fail(where, command, "its output %s does not exist" % path,
                                 process.tail())
        verdict = "ok (%.1f s)" % (time.monotonic() - start)
        if rules:
            verdict += "; " + "; ".join(RULES[r] for r in rules)
        self.say(where, command, verdict)
        self.reap()

    def outputs_in_source(self, words):
        """The named outputs that would be written through a link into the source tree."""
        try:
            outputs = named_outputs(words, self.cwd)
        except OSError:
            return []  # a manifest not there yet: the command itself says so
        linked = []
        for path in outputs:
            real = os.path.realpath(os.path.join(self.cwd, path))
            if real == self.source or real.startswith(self.source + os.sep):
                linked.append(path)
        return linked

    def display(self):
        """A virtual X display, started at the first --visualize; "" without Xvfb."""
        if self.xvfb is None:
            self.xvfb, self.display_name = False, ""
            if shutil_which("Xvfb"):
                read, write = os.pipe()
                self.xvfb = subprocess.Popen(
                    ["Xvfb", "-displayfd", str(write), "-screen", "0", "1280x1024x24"],
                    pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                os.close(write)
                with os.fdopen(read) as number:
                    self.display_name = ":" + number.readline().strip()
        return self.display_name

    def close(self):
        self.reap()
        if self.xvfb:
            self.xvfb.terminate()
            self.xvfb.wait(10)

    def reap(self):
        for where, command, process in self.background:
            rc = process.finish(BACKGROUND_EXIT_S)
            if rc != 0:
                self.fail(where, command, "background process: exit %s" % rc, process.tail())
        self.background = []


def shutil_which(name):
    return any(os.access(os.path.join(d, name), os.X_OK)
               for d in os.environ.get("PATH", "").split(os.pathsep))


def shipped_file(lines):
    """The shipped file that a block names: its first line is '# examples/NAME...', or its second
    after a '#!' line (a script, which must start with its interpreter); None otherwise."""
    header = lines[1:2] if lines and lines[0].startswith("#!") else lines[:1]
    named = re.match(r"# (examples/[\w.-]+)", header[0]) if header else None
    return named.group(1) if named else None


def check_shipped_files(source, document, text, failures):
    """An ```ini or ```bash block that names a shipped file (shipped_file) is its text."""
    for start, lines in blocks(text, "ini") + blocks(text, "bash"):
        name = shipped_file(lines)
        if not name:
            continue
        with open(os.path.join(source, name), encoding="utf-8") as shipped:
            if shipped.read() != "\n".join(lines) + "\n":
                failures.append("%s:%d: the block is not the text of %s" % (document, start, name))
                print("%s:%d: FAIL: the block is not the text of %s" % (document, start, name))
            else:
                print("%s:%d: the block is the text of %s" % (document, start, name))


def tracked_top_entries(source):
    """The top-level entries of the repository: git's tracked files when the source is a git
    checkout (then TRACKED_TOP must match them), TRACKED_TOP otherwise. Never an untracked or
    ignored entry: a user's outputs (haptictwin-run.csv, out/) or secrets (link.key)."""
    try:
        listing = subprocess.run(["git", "-C", source, "ls-files", "-z"], capture_output=True,
                                 check=True).stdout.decode("utf-8", "replace")
    except (OSError, subprocess.CalledProcessError):
        return [e for e in TRACKED_TOP if os.path.lexists(os.path.join(source, e))]
    tracked = sorted({path.split("/", 1)[0] for path in listing.split("\0") if path})
    if tracked and tracked != sorted(TRACKED_TOP):
        raise SystemExit("TRACKED_TOP in %s differs from git ls-files' top-level entries %s: "
                         "update it" % (__file__, tracked))
    return tracked or [e for e in TRACKED_TOP if os.path.lexists(os.path.join(source, e))]


def make_checkout(source, build, root):
    checkout = os.path.join(root, "haptictwin")
    os.mkdir(checkout)
    for entry in tracked_top_entries(source):
        if entry != "build":
            os.symlink(os.path.join(source, entry), os.path.join(checkout, entry))
    os.symlink(build, os.path.join(checkout, "build"))
    shared = os.path.join(source, "..", "shared")
    if os.path.isdir(shared):
        os.symlink(os.path.realpath(shared), os.path.join(root, "shared"))
    return checkout


def stop_on_signal(number, frame):
    # Unwinds main: run_documents' finally kills the started process groups, then main's
    # with-block removes the temporary directory.
    raise SystemExit("interrupted by %s" % signal.Signals(number).name)


def main():
    source, build = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    documents = sys.argv[3:] or DOCUMENTS
    signal.signal(signal.SIGINT, stop_on_signal)
    signal.signal(signal.SIGTERM, stop_on_signal)
    with tempfile.TemporaryDirectory(prefix="haptictwin-docs-") as root:
        runner = run_documents(source, build, root, documents)
    print("\n%d commands run, %d skipped (each with its rule above)" % (runner.ran,
                                                                      runner.skipped))
    if runner.failures:
        print("FAILED:\n  " + "\n  ".join(runner.failures))
        return 1
    print("docs examples ok")
    return 0


def run_documents(source, build, root, documents):
    runner = Runner(source, make_checkout(source, build, root), dict(os.environ))
    try:
        for document in documents:
            with open(os.path.join(source, document), encoding="utf-8") as f:
                text = f.read()
            check_shipped_files(source, document, text, runner.failures)
            for start, lines in blocks(text, "sh"):
                for at, command in commands(start, lines):
                    runner.run("%s:%d" % (document, at), command)
            runner.reap()
    finally:
        kill_started()  # after an interruption; at the end every command has ended already
        runner.close()
    return runner


if __name__ == "__main__":
    sys.exit(main())
