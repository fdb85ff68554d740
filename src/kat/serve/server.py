"""``kat serve``: a warm process that runs workflow jobs in forks of itself.

It imports what the jobs import, sets up numba's target context and loads the cached kernels
(kat.serve.warm; again after each job, which on a cold cache compiled and cached more), then, per request
on its Unix socket (:mod:`kat.serve.protocol`), forks a child that takes the client's working directory,
environment, umask, stdin, stdout and stderr (file descriptors passed over the socket), runs the client's
script as ``python SCRIPT ARGS`` would, and exits with its status, which goes back to the client.

Fork-safety: the server never starts a thread (numba's threading layer, a thread pool, BLAS's or
pyarrow's allocator threads); it checks it has one OS thread before it serves. It seeds nothing: each
job seeds its own generators, as in a fresh process. A stale server never runs new code: the socket's
name carries the code version and every request's version is checked against the one loaded.

The server watches each client's connection: when the client dies (Snakemake killed, Ctrl-C, a job
timeout), it kills the job's process group at once, so no orphan writes outputs afterwards; a job also
dies with the server (``PR_SET_PDEATHSIG``). It exits when the process given as ``parent`` exits (the
Snakemake that started it), on SIGTERM/SIGINT, or after ``idle_timeout`` seconds without a job.
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import os
import runpy
import selectors
import signal
import socket
import sys
import threading
import time
import traceback
from collections.abc import Callable
from pathlib import Path

from kat.serve import client, protocol
from kat.serve.warm import load_cached_kernels, preload

PR_SET_PDEATHSIG = 1


def prepare_environment() -> None:
    """Environment the server needs before its imports: no allocator background thread in pyarrow
    (jemalloc's), and one BLAS/OpenMP thread as Snakemake gives a ``threads: 1`` job (unless set)."""
    os.environ.setdefault("JE_ARROW_MALLOC_CONF", "background_thread:false")
    for name in protocol.ONE_THREAD:
        os.environ.setdefault(name, "1")


def os_threads() -> int:
    """This process's OS threads (Linux: /proc; elsewhere the Python threads)."""
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return threading.active_count()


def _exit_code(code: object) -> int:
    """The exit status ``python SCRIPT`` gives for ``SystemExit(code)``."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


class Server:
    """The listening socket, the running jobs (child pid -> client connection) and the event loop."""

    def __init__(self, path: Path, version: str, parent: int | None = None,
                 idle_timeout: float | None = None, verbose: bool = False,
                 reload: Callable[[], int] | None = None) -> None:
        self.path, self.version, self.parent = path, version, parent
        self.reload = reload  # loads newly cached kernels, returns how many (None: never)
        self.idle_timeout, self.verbose = idle_timeout, verbose
        self.env = protocol.startup_env(os.environ)
        self.jobs: dict[int, socket.socket | None] = {}
        self.selector = selectors.DefaultSelector()
        self.stopping = False
        self.last_activity = time.monotonic()
        self.listener: socket.socket | None = None
        self.inode: int | None = None

    def log(self, message: str) -> None:
        if self.verbose:
            print(f"kat serve [{time.strftime('%H:%M:%S')}] {message}", file=sys.stderr, flush=True)

    # set-up and shut-down

    def listen(self) -> None:
        """Bind a fresh socket and move it onto ``path`` (atomically: a server still on the old one keeps
        its jobs, new clients reach this one)."""
        folder = self.path.parent
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        info = folder.stat()
        if info.st_uid != os.getuid() or info.st_mode & 0o077:
            raise SystemExit(f"kat serve: {folder} must belong to you with mode 0700 (others could "
                             "impersonate the server)")
        tmp = folder / f".{self.path.name}.{os.getpid()}"
        tmp.unlink(missing_ok=True)
        self.listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.listener.bind(str(tmp))
        os.chmod(tmp, 0o600)
        self.listener.listen(64)
        os.replace(tmp, self.path)
        self.inode = self.path.stat().st_ino
        self.listener.setblocking(False)
        self.selector.register(self.listener, selectors.EVENT_READ, "accept")
        # a signal only writes a byte to this pipe: the loop does the work
        self._wake_r, self._wake_w = os.pipe()
        os.set_blocking(self._wake_r, False)
        os.set_blocking(self._wake_w, False)
        signal.set_wakeup_fd(self._wake_w)
        for sig in (signal.SIGCHLD, signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
            signal.signal(sig, self._on_signal)
        self.selector.register(self._wake_r, selectors.EVENT_READ, "wake")
        if self.parent and hasattr(os, "pidfd_open"):
            try:
                self.selector.register(os.pidfd_open(self.parent), selectors.EVENT_READ, "parent")
                self.parent = None  # watched by its pidfd, not polled
            except OSError:
                pass

    def _on_signal(self, signum: int, _frame) -> None:
        if signum != signal.SIGCHLD:
            self.stopping = True

    def close(self) -> None:
        """Kill the running jobs' process groups, reap them, remove the socket if it is still ours."""
        for pid in list(self.jobs):
            self._kill(pid)
        while self.jobs:
            try:
                pid, status = os.waitpid(-1, 0)
            except ChildProcessError:
                break
            self._finished(pid, status)
        try:
            if self.inode is not None and self.path.stat().st_ino == self.inode:
                self.path.unlink()
        except OSError:
            pass
        if self.listener is not None:
            self.listener.close()

    # the loop

    def serve_forever(self) -> None:
        """Answer requests until stopped (signal, parent gone, idle timeout)."""
        while not self.stopping:
            for key, _ in self.selector.select(timeout=1.0):
                if key.data == "accept":
                    self._accept()
                elif key.data == "wake":
                    self._drain_wakeups()
                elif key.data == "parent":
                    self.log("the parent process exited")
                    self.stopping = True
                else:
                    self._client_readable(key.fileobj, key.data)
            self._reap()
            if self.parent is not None and not _alive(self.parent):
                self.stopping = True
            idle = time.monotonic() - self.last_activity
            if self.idle_timeout and not self.jobs and idle > self.idle_timeout:
                self.log(f"idle for {idle:.0f} s")
                self.stopping = True

    def _drain_wakeups(self) -> None:
        try:
            while os.read(self._wake_r, 512):
                pass
        except BlockingIOError:
            pass

    def _accept(self) -> None:
        try:
            conn, _ = self.listener.accept()
        except BlockingIOError:
            return
        self.last_activity = time.monotonic()
        fds: list[int] = []
        try:
            conn.setblocking(True)
            conn.settimeout(10)
            request, fds = protocol.receive(conn, max_fds=3)
            reason = self._refusal(request, fds)
            if reason:
                self.log(f"refused: {reason}")
                protocol.send(conn, {"accepted": False, "reason": reason})
                conn.close()
                return
            pid = self._fork(request, fds, conn)
        except (OSError, EOFError, ValueError) as exc:
            self.log(f"a request failed: {exc!r}")
            conn.close()
            return
        finally:
            for fd in fds:
                os.close(fd)
        self.jobs[pid] = conn
        self.selector.register(conn, selectors.EVENT_READ, pid)
        self.log(f"job {pid}: {' '.join(request['argv'])}")
        try:
            protocol.send(conn, {"accepted": True, "pid": pid})
        except OSError:  # the client is gone already (killed as soon as its job printed): so is its job
            self.log(f"job {pid}: its client went away before the job was confirmed, killing it")
            self._kill(pid)
            self._forget(pid)

    def _refusal(self, request: dict, fds: list[int]) -> str | None:
        """Why this server must not run the request (None: it may)."""
        if request.get("version") != self.version:
            return "it runs other code than this job's (the source changed since it started)"
        if request.get("executable") != sys.executable:
            return f"it runs {sys.executable}, the job {request.get('executable')}"
        theirs = protocol.startup_env(request.get("env", {}))
        differ = sorted(k for k in set(theirs) | set(self.env) if theirs.get(k) != self.env.get(k))
        if differ:
            return f"the job's start-up environment differs: {', '.join(differ)}"
        if len(fds) != 3:
            return "the job's stdin, stdout and stderr did not arrive"
        if self.stopping:
            return "it is shutting down"
        return None

    def _client_readable(self, conn: socket.socket, pid: int) -> None:
        """A client's connection is readable only when it closed: its process died, so the job dies."""
        try:
            data = conn.recv(64)
        except OSError:
            data = b""
        if data:
            return
        self.log(f"job {pid}: its client went away, killing it")
        self._kill(pid)
        self._forget(pid)

    def _forget(self, pid: int) -> None:
        conn = self.jobs.get(pid)
        if conn is not None:
            self.selector.unregister(conn)
            conn.close()
            self.jobs[pid] = None

    def _kill(self, pid: int) -> None:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(pid, signal.SIGKILL)

    def _reap(self) -> None:
        """Collect the finished jobs. A finished job's group is killed before its leader is reaped (the
        unreaped leader keeps the group's id from being reused), so nothing it started outlives it."""
        while self.jobs:
            try:
                info = os.waitid(os.P_ALL, 0, os.WEXITED | os.WNOHANG | os.WNOWAIT)
            except ChildProcessError:
                return
            if info is None:
                return
            self._kill(info.si_pid)
            pid, status = os.waitpid(info.si_pid, 0)
            self._finished(pid, status)

    def _finished(self, pid: int, status: int) -> None:
        code = os.waitstatus_to_exitcode(status)
        conn = self.jobs.pop(pid, None)
        self.last_activity = time.monotonic()
        self.log(f"job {pid}: exit status {code}")
        if conn is not None:
            self.selector.unregister(conn)
            with contextlib.suppress(OSError):
                protocol.send(conn, {"status": code})
            conn.close()
        self.refresh_kernels()

    def refresh_kernels(self) -> None:
        """Load the kernels the finished jobs added to numba's cache (on a cold cache the server started
        with few, and each job would otherwise load every kernel it calls itself, ~0.5 s a job); stop
        serving if that started a thread, which forking must not copy."""
        if self.reload is None:
            return
        loaded = self.reload()
        if loaded:
            self.log(f"{loaded} more cached kernels loaded")
            if os_threads() != 1:
                self.log("loading kernels started a thread; not serving any more")
                self.stopping = True

    # the child

    def _fork(self, request: dict, fds: list[int], conn: socket.socket) -> int:
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        server = os.getpid()
        pid = os.fork()
        if pid:
            with contextlib.suppress(OSError):  # also done by the child: whichever runs first
                os.setpgid(pid, pid)
            return pid
        status = 1
        try:
            self._become_job(request, fds, conn, server)
            status = run_script(request["argv"])
        except BaseException:  # the set-up itself failed: say why on the job's stderr
            traceback.print_exc()
        finally:
            os._exit(status)

    def _become_job(self, request: dict, fds: list[int], conn: socket.socket, server: int) -> None:
        """In the child: leave the server's state, take the client's."""
        signal.set_wakeup_fd(-1)
        for sig in (signal.SIGCHLD, signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        os.setpgid(0, 0)
        if sys.platform.startswith("linux"):
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() != server:  # the server died before the line above
            os._exit(1)
        self.selector.close()
        self.listener.close()
        os.close(self._wake_r)
        os.close(self._wake_w)
        for other in self.jobs.values():
            if other is not None:
                other.close()
        conn.close()
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
        for fd in fds:
            if fd > 2:
                os.close(fd)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        os.umask(int(request["umask"]))
        client.IN_SERVER = True


def run_script(argv: list[str]) -> int:
    """Run ``argv[0]`` as ``python argv[0] argv[1:]`` would (as ``__main__``, its folder first on
    sys.path) and return its exit status, having flushed its output and run its exit handlers."""
    sys.argv = list(argv)
    sys.path[0] = os.path.dirname(argv[0])
    try:
        runpy.run_path(argv[0], run_name="__main__")
        status = 0
    except SystemExit as exc:
        status = _exit_code(exc.code)
    except BaseException:
        traceback.print_exc()
        status = 1
    try:
        atexit._run_exitfuncs()
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
    except Exception:  # a closed or broken stream: the status still counts
        pass
    return status


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def serve(path: Path | None = None, parent: int | None = None, idle_timeout: float | None = 1800.0,
          verbose: bool = False) -> int:
    """Preload, check fork-safety, listen on ``path`` (default: this code version's socket), print
    ``ready <path>`` on stdout and answer jobs until stopped. Returns the exit status."""
    prepare_environment()
    version = protocol.code_version()
    kernels = preload()
    if protocol.code_version() != version:
        print("kat serve: the kat source changed while loading; not serving", file=sys.stderr)
        return 1
    threads = os_threads()
    if threads != 1:
        print(f"kat serve: {threads} OS threads after preloading (forking would copy a process with "
              "running threads); not serving", file=sys.stderr)
        return 1
    server = Server(Path(path) if path else protocol.socket_path(version), version, parent, idle_timeout,
                    verbose, reload=load_cached_kernels)
    try:
        server.listen()
        print(f"ready {server.path}", flush=True)
        server.log(f"pid {os.getpid()}, code version {version[:12]}, {kernels} cached kernels loaded")
        server.serve_forever()
    finally:
        server.close()
    return 0
