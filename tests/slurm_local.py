"""A real one-node Slurm cluster in a temporary directory, for tests (tests/slurm_array_test.py).

munged, slurmctld and slurmd run as this user (root: slurmd must start the jobs), with their
configuration, key, state, spool, logs, pid files and sockets under one directory, on 127.0.0.1
and ports chosen free. Every Slurm command must run with `env` (SLURM_CONF). No systemd or
cgroups are needed (proctrack/linuxproc, task/none), so it runs in a container. stop() cancels
every job and stops the daemons by their pids, whatever state the cluster is in; a daemon also
dies with the test process (PR_SET_PDEATHSIG).
"""
import ctypes
import os
import re
import shutil
import signal
import socket
import subprocess
import time

DAEMONS = ("munged", "slurmctld", "slurmd")
CLIENTS = ("sbatch", "squeue", "scontrol", "scancel", "sinfo", "srun")
IDLE_WITHIN_S = 60    # from start until the node is idle (it takes about 2 s)
STOP_WITHIN_S = 20    # a daemon after SIGTERM, before SIGKILL
KILL_WAIT_S = 5       # Slurm's KillWait: a cancelled job's SIGTERM before its SIGKILL


def missing_binaries():
    """The Slurm and munge programs that are not installed."""
    found = {name: shutil.which(name) or shutil.which(name, path="/usr/sbin:/usr/bin")
             for name in DAEMONS + CLIENTS + ("mungekey",)}
    return [name for name, path in found.items() if not path]


def free_port():
    """A TCP port free on 127.0.0.1 now (bound to 0, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def program(name):
    return shutil.which(name) or shutil.which(name, path="/usr/sbin:/usr/bin")


class LocalSlurm:
    def __init__(self, root, say=print):
        self.root, self.say = root, say
        self.dirs = {d: os.path.join(root, d) for d in ("etc", "munge", "socket", "state",
                                                        "spool", "log", "run")}
        self.conf = os.path.join(self.dirs["etc"], "slurm.conf")
        self.munge_socket = os.path.join(self.dirs["socket"], "munge.socket")
        self.jobcomp = os.path.join(self.dirs["log"], "jobcomp.txt")
        self.pids = {}      # daemon name -> pid (from its pid file, or the started process)
        self.started = {}   # daemon name -> Popen
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        for name in ("SLURM_JOB_ID", "SLURM_JOBID"):  # not a step of an outer allocation
            self.env.pop(name, None)

    # --- up -------------------------------------------------------------------------------------
    def start(self):
        # munged refuses a key that others could read and directories that others could write,
        # and wants every directory down to its socket searchable by all (any user's client
        # connects): 0700 for the key's directory, 0711 (search only) for the socket's and ours.
        os.makedirs(self.root, mode=0o711, exist_ok=True)
        os.chmod(self.root, 0o711)
        for d in self.dirs.values():
            os.makedirs(d, mode=0o711 if d == self.dirs["socket"] else 0o700, exist_ok=True)
        closed = [d for d in ancestors(self.root) if not os.stat(d).st_mode & 0o001]
        if closed:
            raise RuntimeError("munged needs every directory down to its socket searchable by "
                               "all, and %s is not (chmod o+x, or use another temporary "
                               "directory)" % closed[0])
        key = os.path.join(self.dirs["munge"], "munge.key")
        self.check_call([program("mungekey"), "--create", "--keyfile", key])
        self.launch("munged", [program("munged"), "--foreground",
                               "--socket", self.munge_socket, "--key-file", key,
                               "--pid-file", os.path.join(self.dirs["run"], "munged.pid"),
                               "--log-file", os.path.join(self.dirs["log"], "munged.log"),
                               "--seed-file", os.path.join(self.dirs["munge"], "munged.seed")])
        self.wait_for(lambda: os.path.exists(self.munge_socket), 10, "munged's socket")
        self.write_conf()
        self.launch("slurmctld", [program("slurmctld"), "-D", "-f", self.conf])
        self.launch("slurmd", [program("slurmd"), "-D", "-f", self.conf, "-N", "node0"])
        self.wait_for(self.node_idle, IDLE_WITHIN_S, "node0 idle in sinfo")
        self.say("local Slurm up: slurmctld on 127.0.0.1:%d, slurmd on 127.0.0.1:%d, "
                 "configuration %s" % (self.ctld_port, self.slurmd_port, self.conf))

    def write_conf(self):
        self.ctld_port, self.slurmd_port = free_port(), free_port()
        while self.slurmd_port == self.ctld_port:
            self.slurmd_port = free_port()
        cpus = os.cpu_count() or 1
        with open("/proc/meminfo") as meminfo:
            memory_mb = int(re.search(r"MemTotal:\s+(\d+)", meminfo.read()).group(1)) // 1024
        log, run = self.dirs["log"], self.dirs["run"]
        lines = [
            "ClusterName=haptictwin-test",
            "SlurmctldHost=%s(127.0.0.1)" % socket.gethostname().split(".")[0],
            "SlurmctldPort=%d" % self.ctld_port,
            "SlurmdPort=%d" % self.slurmd_port,
            "SlurmUser=%s" % user_name(),
            "SlurmdUser=root",
            "AuthType=auth/munge",
            "AuthInfo=socket=%s" % self.munge_socket,
            "CredType=cred/munge",
            "StateSaveLocation=%s" % self.dirs["state"],
            "SlurmdSpoolDir=%s" % self.dirs["spool"],
            "SlurmctldLogFile=%s/slurmctld.log" % log,
            "SlurmdLogFile=%s/slurmd.log" % log,
            "SlurmctldPidFile=%s/slurmctld.pid" % run,
            "SlurmdPidFile=%s/slurmd.pid" % run,
            "SlurmctldDebug=info",
            "SlurmdDebug=info",
            # Without systemd or cgroups (a container): processes tracked by their parentage.
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            # Each finished job and array task, with its state and exit code: there is no
            # slurmdbd, so no sacct.
            "JobCompType=jobcomp/filetxt",
            "JobCompLoc=%s" % self.jobcomp,
            "MpiDefault=none",
            "SwitchType=switch/none",
            "PropagateResourceLimits=NONE",
            "MailProg=/bin/true",
            # One CPU per task, so that tasks of 1 CPU share the node whatever its topology.
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_CPU",
            "SlurmdParameters=config_overrides",
            "ReturnToService=2",
            "KillWait=%d" % KILL_WAIT_S,
            "MinJobAge=600",
            "NodeName=node0 NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=%d RealMemory=%d "
            "State=UNKNOWN" % (cpus, memory_mb),
            "PartitionName=test Nodes=node0 Default=YES MaxTime=INFINITE State=UP",
        ]
        with open(self.conf, "w") as f:
            f.write("\n".join(lines) + "\n")

    def launch(self, name, argv):
        out = open(os.path.join(self.dirs["log"], name + ".out"), "w")
        self.started[name] = subprocess.Popen(argv, env=self.env, stdout=out,
                                              stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                              start_new_session=True, preexec_fn=die_with_parent)
        out.close()
        self.pids[name] = self.started[name].pid

    def node_idle(self):
        for name, process in self.started.items():
            if process.poll() is not None:
                raise RuntimeError("%s exited with %s while starting" % (name,
                                                                         process.returncode))
        listing = self.run(["sinfo", "--noheader", "--nodes=node0", "--format=%T"])
        return listing.returncode == 0 and listing.stdout.strip() == "idle"

    def wait_for(self, condition, seconds, what):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if condition():
                return
            time.sleep(0.2)
        raise RuntimeError("no %s within %d s" % (what, seconds))

    # --- use ------------------------------------------------------------------------------------
    def run(self, argv, **kwargs):
        kwargs.setdefault("capture_output", True)
        kwargs.setdefault("timeout", 60)
        return subprocess.run(argv, env=self.env, text=True, **kwargs)

    def check_call(self, argv, **kwargs):
        result = self.run(argv, **kwargs)
        if result.returncode != 0:
            raise RuntimeError("%s: exit %d: %s%s" % (" ".join(argv), result.returncode,
                                                      result.stdout, result.stderr))
        return result.stdout

    def finished_tasks(self, job_id):
        """{array task id: (JobState, ExitCode)} of the finished tasks of array job `job_id`
        ({None: ...} once a job that is not an array has finished), from the job completion log
        (written when each job or task ends)."""
        tasks = {}
        try:
            with open(self.jobcomp) as f:
                records = f.read().splitlines()
        except FileNotFoundError:
            return tasks
        for record in records:
            fields = dict(re.findall(r"(\w+)=(\S*)", record))
            state = (fields.get("JobState"), fields.get("ExitCode"))
            if fields.get("ArrayJobId") == str(job_id) and "ArrayTaskId" in fields:
                tasks[int(fields["ArrayTaskId"])] = state
            elif fields.get("JobId") == str(job_id) and "ArrayTaskId" not in fields:
                tasks[None] = state
        return tasks

    def logs(self):
        """The daemons' logs, for a failure."""
        text = []
        names = os.listdir(self.dirs["log"]) if os.path.isdir(self.dirs["log"]) else []
        for name in sorted(names):
            with open(os.path.join(self.dirs["log"], name), errors="replace") as f:
                lines = f.readlines()
            text.append("--- %s (last 40 lines)\n%s" % (name, "".join(lines[-40:])))
        return "\n".join(text)

    # --- down -----------------------------------------------------------------------------------
    def stop(self):
        if self.started.get("slurmctld") and self.started["slurmctld"].poll() is None:
            try:
                self.run(["scancel", "--full", "--user", user_name()], timeout=15)
                # The jobs' processes end before slurmd goes: its slurmstepd would outlive it.
                self.wait_for(lambda: not self.run(["squeue", "--noheader"]).stdout.strip(),
                              KILL_WAIT_S + 15, "empty queue after scancel")
            except (subprocess.SubprocessError, OSError, RuntimeError) as e:
                self.say("stopping the local Slurm: %s" % e)
        for name in ("slurmd", "slurmctld", "munged"):  # the reverse of their start
            process = self.started.get(name)
            if process is None or process.poll() is not None:
                continue
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(STOP_WITHIN_S)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def ancestors(path):
    """The directories above `path`, from / down."""
    parts, path = [], os.path.dirname(os.path.abspath(path))
    while True:
        parts.append(path)
        if path == os.path.dirname(path):
            return parts[::-1]
        path = os.path.dirname(path)


def die_with_parent():
    """In a daemon before its exec: killed when the test process ends, even by SIGKILL (ctest's
    timeout before CMake 3.27), so that no daemon outlives the test."""
    libc = ctypes.CDLL(None, use_errno=True)
    PR_SET_PDEATHSIG = 1
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def user_name():
    import pwd
    return pwd.getpwuid(os.getuid()).pw_name


