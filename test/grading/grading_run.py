"""For the lab4.grading tests, imported as a sibling module: run specs and a sandboxed run of a
controller given as files, as lab4.grading.command plans them."""
import os
import shutil
import socket

from lab4.grading.limits import DEFAULT
from lab4.grading.run import execute_run

HOSTILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'hostile')
# Short limits: a hostile run is over in seconds (the stall limit leaves room for a loaded machine).
TEST_LIMITS = DEFAULT._replace(stall_s=4.0, wall_s=90.0, memory_mb=768, output_mb=1, processes=16)


def spec(files, controller, world='task1', start=13, max_time=60.0, limits=TEST_LIMITS, sandbox='auto',
         my_robot=None, robot='auto'):
    return {'submission': 'test', 'files': files, 'controller': controller, 'my_robot': my_robot,
            'world': {'ref': world}, 'start': start, 'robot': robot, 'max_time': max_time, 'seed': 0,
            'noise': 'default', 'limits': limits._asdict(), 'sandbox': sandbox}


def run_files(files, controller='controller.py', **kwargs):
    """The record of one sandboxed run of `controller` among `files` ({name: bytes})."""
    return execute_run(spec(files, controller, **kwargs))


def hostile(name, extra=None, **kwargs):
    """The record of a run of test/grading/hostile/NAME.py (plus `extra` files beside it)."""
    with open(os.path.join(HOSTILE, name + '.py'), 'rb') as f:
        files = {'controller.py': f.read()}
    files.update(extra or {})
    return run_files(files, **kwargs)


def run_processes(inside):
    """PIDs of processes running the sandboxed entry (a run's, or one it forked) or the trusted simulator of a run whose
    folder is under `inside` (other graders may be running on the machine)."""
    pids = []
    for name in os.listdir('/proc'):
        if name.isdigit():
            try:
                with open('/proc/%s/cmdline' % name, 'rb') as f:
                    line = f.read()
                if (b'lab4.grading.run_entry' in line or b'lab4.grading.sim_host' in line) and inside.encode() in line:
                    pids.append(int(name))
            except OSError:
                pass
    return pids


def free_port():
    """A TCP port of 127.0.0.1 that nothing listens on (now)."""
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def bubblewrap_possible():
    """'' when bubblewrap is installed and the kernel lets an unprivileged user make user
    namespaces (a run's sandbox then must start: a broken bwrap command line fails the tests
    instead of skipping them), else why not."""
    if shutil.which('bwrap') is None:
        return 'bwrap is not installed'
    for knob, bad in (('/proc/sys/user/max_user_namespaces', '0'), ('/proc/sys/kernel/unprivileged_userns_clone', '0'),
                      ('/proc/sys/kernel/apparmor_restrict_unprivileged_userns', '1')):
        try:
            with open(knob) as f:
                if f.read().strip() == bad:
                    return 'user namespaces are off here (%s = %s)' % (knob, bad)
        except OSError:
            pass
    return ''
