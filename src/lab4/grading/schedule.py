"""Where the runs go: N at a time on this machine (--jobs), or to a Dask distributed cluster
(--scheduler tcp://HOST:PORT), whose workers run lab4.grading.run.execute_run, the sandbox
included, each on its own machine (which needs the package and bubblewrap, not the submissions:
a run's files travel in its spec). Either way the records come back as the runs end, in any
order; the grader sorts the rows.
"""
import concurrent.futures
import re
import threading

from lab4.grading.run import execute_run, sandbox_here

CONNECT_TIMEOUT_S = 5.0
ADDRESS = re.compile(r'^(?:(?:tcp|tls)://)?(?:\[[0-9a-fA-F:.]+\]|[^\s/:\[\]]+):(\d{1,5})$')   # [tcp://]HOST:PORT


class ScheduleError(Exception):
    """A cluster that cannot be used; the message is one line."""


class LocalRuns(object):
    """`jobs` runs at a time, each in its own sandboxed process (the threads only wait on them)."""

    def __init__(self, jobs):
        self.jobs = jobs
        self.stop = threading.Event()
        self._running = 0
        self._lock = threading.Lock()

    def describe(self):
        return '--jobs %d on this machine' % self.jobs

    def sandboxes(self, wanted):
        """{machine: (mode, why)} of the sandbox the runs get."""
        return {'this machine': sandbox_here(wanted)}

    def running(self):
        return self._running

    def run(self, specs, on_record):
        """Run every (key, spec); on_record(key, record) in this thread as each ends. On Ctrl-C the
        runs going on are stopped (their sandboxes killed) before KeyboardInterrupt goes on."""
        pool = concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs)
        futures = {pool.submit(self._one, spec): key for key, spec in specs}
        try:
            for future in concurrent.futures.as_completed(futures):
                record = future.result()
                if record is not None:
                    on_record(futures[future], record)
        finally:
            self.stop.set()
            pool.shutdown(wait=True, cancel_futures=True)

    def _one(self, spec):
        if self.stop.is_set():
            return None
        with self._lock:
            self._running += 1
        try:
            return execute_run(spec, self.stop)
        finally:
            with self._lock:
                self._running -= 1


class DaskRuns(object):
    """The runs as tasks of a Dask distributed cluster."""

    def __init__(self, address):
        address_ok = ADDRESS.match(address)
        if not address_ok or not 0 < int(address_ok.group(1)) < 65536:
            raise ScheduleError('--scheduler %s: not a scheduler address (tcp://HOST:PORT, e.g. tcp://10.0.0.5:8786)'
                                % address)
        try:
            from distributed import Client
        except ImportError:
            raise ScheduleError('--scheduler needs Dask distributed (Debian package python3-distributed)')
        try:
            self.client = Client(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as err:
            raise ScheduleError('--scheduler %s: no Dask scheduler answers there within %g s (%s)'
                                % (address, CONNECT_TIMEOUT_S, str(err).splitlines()[0] if str(err) else type(err).__name__))
        try:
            self.client.wait_for_workers(1, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as err:
            self.close()
            raise ScheduleError('--scheduler %s: the scheduler has no workers (%s)' % (address, type(err).__name__))
        self.address = address
        self._running = 0

    def describe(self):
        workers = self.client.scheduler_info()['workers']
        threads = sum(w.get('nthreads', 1) for w in workers.values())
        return '--scheduler %s: %d workers, %d threads' % (self.address, len(workers), threads)

    def sandboxes(self, wanted):
        try:
            found = self.client.run(sandbox_here, wanted)
        except Exception as err:         # a worker without the package: its import error, in one line
            raise ScheduleError('--scheduler %s: a worker cannot run the grader (%s: %s); each worker needs '
                                'the lab4 package on its PYTHONPATH' % (self.address, type(err).__name__, err))
        return {address: tuple(v) for address, v in found.items()}

    def running(self):
        return self._running

    def run(self, specs, on_record):
        """Submit every (key, spec); on_record(key, record) as each ends. A run whose worker failed
        (not the submission: the machinery) ends the grading with one line; the runs still queued
        are cancelled (those going on finish on their workers)."""
        from distributed import as_completed
        futures = {}
        for key, spec in specs:
            futures[self.client.submit(execute_run, spec, pure=False)] = key
        self._running = len(futures)
        try:
            for future in as_completed(list(futures), loop=self.client.loop):
                self._running -= 1
                try:
                    record = future.result()
                except Exception as err:     # the worker's exception, whatever it is: one line
                    raise ScheduleError('run %s start %d of %s failed on a worker: %s: %s'
                                        % (futures[future][1], futures[future][2], futures[future][0],
                                           type(err).__name__, str(err).splitlines()[0] if str(err) else ''))
                on_record(futures[future], record)
        finally:
            self.client.cancel([f for f in futures if not f.done()])

    def close(self):
        self.client.close()
